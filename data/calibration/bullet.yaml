# Parameters of the bullet tissue backend: Bullet's classic soft-body solver (docs/backends.md).
# Hand-set values, not fitted to any measurement: they pass the conformance suite and the
# scripted expert, nothing more. `retractbench calibrate --backend bullet` replaces them.
backend: bullet
provenance: "hand-set (not calibrated): kLST 0.5 / 0.5 / 0.1, kDF 0.05 chosen by hand so that the conformance suite and the expert pass; see docs/backends.md"
parameters:
  klst_stretch: 0.5
  klst_shear: 0.5
  klst_bend: 0.1
  kdf: 0.05
  kdp: 0.01
  kkhr: 0
  piterations: 1
  bullet_steps: 4
  margin_mm: 1.5
  sdf_voxel_mm: 2
  nodes_x: 21
  nodes_y: 21
  step_s: 0.0041666667
  settle_max_s: 4
