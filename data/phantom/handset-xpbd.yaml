# Hand-set parameters of the xpbd tissue backend: the start (and "before") of
# `retractbench calibrate --backend xpbd`. Physical values of a soft silicone from its datasheet
# (E 70 kPa, nu 0.47, t 3 mm; unverified, see docs/calibration.md), not fitted to anything:
# E t = 210 N/m, shear a third of it, D = E t^3 / (12 (1 - nu^2)) = 2.0e-4 N m.
# Solver settings as shipped: 8 XPBD substeps of one sweep (16 sweeps in one step before issue 17).
backend: xpbd
provenance: "hand-set: soft-silicone datasheet values (E 70 kPa, nu 0.47, t 3 mm), not calibrated"
parameters:
  stretch_stiffness: 210
  shear_stiffness: 70
  plate_bending: 2.0e-4
  friction: 0.5
  damping: 0.05
  nodes_x: 21
  nodes_y: 21
  step_s: 0.0041666667
  substeps: 1
  xpbd_substeps: 8
  xpbd_iterations: 1
  margin_mm: 2.0
  sdf_voxel_mm: 2
  settle_max_s: 4
