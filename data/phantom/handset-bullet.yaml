# Hand-set parameters of the bullet tissue backend (Bullet's classic soft-body solver): the start
# (and "before") of `retractbench calibrate --backend bullet`. Bullet's kLST and kDF have no
# physical unit and no conversion from a datasheet (docs/backends.md), so these are the values
# chosen by hand to pass the conformance suite and the scripted expert, not fitted to anything.
# Bending links up to 4 links apart (4 Bullet steps per environment step): the structure the
# phantom-v1 fits chose (docs/calibration.md, "The engine backends on equilibria").
backend: bullet
provenance: "hand-set (not calibrated): the values of data/calibration/bullet.yaml before any fit"
parameters:
  klst_stretch: 0.5
  klst_shear: 0.5
  klst_bend: 0.1
  kdf: 0.05
  kdp: 0.01
  kkhr: 0
  bending_distance: 4
  piterations: 1
  bullet_steps: 4
  margin_mm: 1.5
  sdf_voxel_mm: 2
  nodes_x: 21
  nodes_y: 21
  step_s: 0.0041666667
  settle_max_s: 4
