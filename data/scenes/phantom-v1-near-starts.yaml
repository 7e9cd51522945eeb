# phantom-v1 with the start box moved over the tumour, for one thing only: recording the
# demonstrations data/demos/expert-35-near.csv (docs/experiments.md), whose episodes start within
# the expert's hover band instead of 0-24 mm above it. Same scene otherwise, so the same name:
# demonstration files name the scene whose states they hold.
# phantom-v1: the kidney phantom of Pore et al. (ISMR 2021), as retractbench models it.
# Lengths in millimetres, angles in degrees, mass density in kg/m^3. Frame: z up, origin at the
# kidney centre. Every key is required; see docs/formats.md for the meaning of each.
name: phantom-v1

kidney:                       # rigid ellipsoid
  centre_mm: [0, 0, 0]
  semi_axes_mm: [55, 30, 25]

tumour:                       # rigid sphere; its centroid is q in the state
  centre_mm: [15, 0, 26]
  radius_mm: 7

fat:                          # the flap covering the tumour
  x_range_mm: [-25, 45]
  y_range_mm: [-30, 30]
  thickness_mm: 3
  density_kg_m3: 1070         # silicone phantom (Ecoflex-like, SG 1.07)
  attachment: x_min           # pinned edge: x_min | x_max | y_min | y_max

target_mm: [-20, 0, 65]       # p_T: retract the grasped fat here

camera:
  position_mm: [90, 0, 70]
  look_at_mm: [15, 0, 26]     # q
  up: [0, 0, 1]
  width_px: 256
  height_px: 256
  vertical_fov_deg: 40

training_starts:              # over the tumour (x 15, y 0), inside the hover band (42-50 mm)
  min_mm: [5, -10, 45]
  max_mm: [25, 10, 48]

evaluation_grid:              # the paper's 49 starts above the fat
  x_range_mm: [-25, 45]
  y_range_mm: [-30, 30]
  z_mm: 50
  nx: 7
  ny: 7

validation_grid:              # starts for choosing among suite variants (docs/experiments.md):
  x_range_mm: [-19.1666667, 39.1666667]  # the 6 x 6 midpoints of the evaluation grid's cells,
  y_range_mm: [-25, 25]       # half a cell (5.8 mm in x, 5 mm in y) from every evaluation start
  z_mm: 50
  nx: 6
  ny: 6

workspace:                    # the PSM's reachable box; motion is clamped to it
  min_mm: [-60, -50, 0]
  max_mm: [80, 50, 90]

task:                         # the MDP of the paper, Sec. III-IV
  step_mm: 0.5                # tip displacement per action unit and axis
  grasp_distance_mm: 2        # the gripper closes within this distance of the fat surface
  capture_radius_mm: 4        # fat within this radius of the grasp point follows the tip
  success_distance_mm: 2      # grasped and within this of p_T: success (terminal)
  max_steps: 2500             # truncation
  tear_strain: 1.0            # largest link strain above this counts as a tear (recorded only)
  slip_strain: 12             # above this the grasp slips free (keeps every backend bounded)

exposure:                     # tumour-exposure (TE) metric, see docs/exposure.md
  roi_radius_px: 40           # circular region of interest around the projected tumour centre
  hsv_lower: [45, 100, 60]    # tumour colour, OpenCV 8-bit HSV: H in [0, 179], S and V in [0, 255]
  hsv_upper: [75, 255, 255]   # a lower H above the upper H wraps through red (H = 0)
