# Parameters of the xpbd tissue backend (see docs/backends.md).
backend: xpbd
provenance: "retractbench calibrate --backend bullet --measurements data/phantom/phantom-40kpa-seed2.csv --parameters data/phantom/handset-bullet.yaml (equilibrium hold: nodes < 0.01 mm/s for 3 steps, 60-3000 steps, occlusion 6.0 mm): marker RMSE 3.65 -> 1.59 mm; cost 1092.0 -> 422.2 (0 of 16 holds capped); grid 82 simulations, cost 1092.0 -> 490.3 (90 % of the gain); Ceres LM 15 iterations (8 successful), 79 simulations, cost 490.3 -> 422.2 (10 % of the gain); Maximum number of iterations reached. Number of iterations: 15.; sd of ln(value): stretch_stiffness 0.0846, shear_stiffness 0.0367, plate_bending 0.025, friction 0.00649; correlations: stretch_stiffness/shear_stiffness -0.09 stretch_stiffness/plate_bending 0.29 stretch_stiffness/friction 0.09 shear_stiffness/plate_bending -0.23 shear_stiffness/friction 0.27 plate_bending/friction 0.10"
parameters:
  stretch_stiffness: 111.76418842929773    # N/m, [1, 5000], calibrated: XPBD spring constant of an interior structural link (membrane stiffness ~ E*t); border links get half
  shear_stiffness: 23.035414747691224    # N/m, [0, 5000], calibrated: XPBD spring constant of the diagonal links
  plate_bending: 7.399270499930249e-05    # N*m, [0, 0.01], calibrated: flexural rigidity D of the plate-bending hinges (sheet_elasticity.h)
  friction: 0.32888746550854014    # 1, [0, 1.5], calibrated: friction against kidney and tumour: a contact removes a node's sliding up to friction times its normal correction (position-based Coulomb)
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
