# Hand-set parameters of the simbody tissue backend: the start (and "before") of
# `retractbench calibrate --backend simbody`. Physical values of a soft silicone from its datasheet
# (E 70 kPa, nu 0.47, t 3 mm; unverified, see docs/calibration.md), not fitted to anything:
# E t = 210 N/m, shear a third of it, D = E t^3 / (12 (1 - nu^2)) = 2.0e-4 N m. A sheet this
# stiff needs 14 fixed Simbody steps of 1/240 s on the 17 x 17 flap (the backend refuses fewer,
# saying how many). Damping and contact values are hand-set too.
backend: simbody
provenance: "hand-set: soft-silicone datasheet values (E 70 kPa, nu 0.47, t 3 mm), not calibrated"
parameters:
  stretch_stiffness: 210      # N/m, interior structural link (border links get half)
  shear_stiffness: 70         # N/m
  bend_stiffness: 0           # N/m, two-hop links (off: plate_bending replaces them)
  plate_bending: 2.0e-4       # N*m
  link_damping: 0.003    # N*s/m, along structural and shear links
  global_damping: 1.0e-4   # N*s/m, Simbody GlobalDamper on every node
  contact_stiffness: 60       # N/m, per full cell of area
  contact_damping: 0.01       # N*s/m, per full cell of area
  friction: 0.5               # 1
  slip_speed_mm_s: 5          # mm/s
  contact_offset_mm: 1.5      # mm
  nodes_x: 17
  nodes_y: 17
  step_s: 0.0041666667        # s (1/240, as Bullet)
  substeps: 14
  integrator: 0    # SimTK::SemiExplicitEulerIntegrator, fixed step step_s / substeps
  accuracy: 0.001
  settle_tolerance: 1.0e-6
  settle_max_s: 1             # s
