# Parameters of the xpbd tissue backend (see docs/backends.md).
backend: xpbd
provenance: "retractbench calibrate --backend bullet --measurements data/phantom/phantom-120kpa-seed3.csv --parameters data/phantom/handset-bullet.yaml (equilibrium hold: nodes < 0.01 mm/s for 3 steps, 60-3000 steps, occlusion 6.0 mm): marker RMSE 3.16 -> 1.68 mm; cost 942.3 -> 465.2 (0 of 16 holds capped); grid 82 simulations, cost 942.3 -> 470.0 (99 % of the gain); Ceres LM 9 iterations (2 successful), 26 simulations, cost 470.0 -> 465.2 (1 % of the gain); Function tolerance reached. |cost_change|/cost: 3.815669e-05 <= 1.000000e-04; sd of ln(value): stretch_stiffness 0.0655, shear_stiffness 0.0751, plate_bending 0.0351, friction 0.402; correlations: stretch_stiffness/shear_stiffness 0.79 stretch_stiffness/plate_bending -0.16 stretch_stiffness/friction 0.01 shear_stiffness/plate_bending -0.71 shear_stiffness/friction -0.06 plate_bending/friction 0.11"
parameters:
  stretch_stiffness: 209.3639659012901    # N/m, [1, 5000], calibrated: XPBD spring constant of an interior structural link (membrane stiffness ~ E*t); border links get half
  shear_stiffness: 280.7082004321632    # N/m, [0, 5000], calibrated: XPBD spring constant of the diagonal links
  plate_bending: 0.00019208625539796228    # N*m, [0, 0.01], calibrated: flexural rigidity D of the plate-bending hinges (sheet_elasticity.h)
  friction: 0.10283743912241447    # 1, [0, 1.5], calibrated: friction against kidney and tumour: a contact removes a node's sliding up to friction times its normal correction (position-based Coulomb)
  damping: 0.05    # 1, [0, 0.99]: kDP, velocity damping per Bullet step (dt-dependent; fixed, not calibrated)
  nodes_x: 21    # 1, [5, 101]: lattice nodes along the flap's x extent
  nodes_y: 21    # 1, [5, 101]: lattice nodes along the flap's y extent
  step_s: 0.0041666667    # s, [0.001, 0.1]: simulated time per environment step
  substeps: 1    # 1, [1, 20]: Bullet steps per environment step
  xpbd_substeps: 8    # 1, [1, 200]: XPBD substeps per Bullet step (Macklin et al. 2019); contacts are found once per Bullet step
  xpbd_iterations: 1    # 1, [1, 200]: Gauss-Seidel sweeps per XPBD substep (alternating direction) of membrane, bending and contacts
  margin_mm: 2    # mm, [0.1, 5]: soft-body collision margin: half the 3 mm flap plus 0.5 mm
  sdf_voxel_mm: 2    # mm, [0.5, 10]: sparse signed-distance voxel size
  settle_max_s: 4    # s, [0.1, 30]: longest simulated time for settling
