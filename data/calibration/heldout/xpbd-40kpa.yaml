# Parameters of the xpbd tissue backend (see docs/backends.md).
backend: xpbd
provenance: "retractbench calibrate --backend bullet --measurements data/phantom/phantom-40kpa-seed2.csv --parameters data/phantom/handset-bullet.yaml (hold 60 steps, occlusion 6.0 mm): marker RMSE 3.68 -> 1.60 mm, 81 grid + 90 compass simulations, 0 LM iterations; made when the xpbd backend was named bullet (the same physics, bit for bit)"
parameters:
  stretch_stiffness: 105.00000000000006    # N/m, [1, 5000], calibrated: XPBD spring constant of an interior structural link (membrane stiffness ~ E*t); border links get half
  shear_stiffness: 22.694692206392666    # N/m, [0, 5000], calibrated: XPBD spring constant of the diagonal links
  plate_bending: 7.711054127039705e-05    # N*m, [0, 0.01], calibrated: flexural rigidity D of the plate-bending hinges (sheet_elasticity.h)
  friction: 0.2973017787506802    # 1, [0, 1.5], calibrated: friction against kidney and tumour: a contact removes a node's sliding up to friction times its normal correction (position-based Coulomb)
  damping: 0.05    # 1, [0, 0.99]: kDP, velocity damping per collision step (dt-dependent; fixed, not calibrated)
  nodes_x: 21    # 1, [5, 101]: lattice nodes along the flap's x extent
  nodes_y: 21    # 1, [5, 101]: lattice nodes along the flap's y extent
  step_s: 0.0041666667    # s, [0.001, 0.1]: simulated time per environment step
  substeps: 1    # 1, [1, 20]: collision steps (Bullet's contact detection, then our XPBD solve) per environment step
  xpbd_substeps: 8    # 1, [1, 200]: XPBD substeps per collision step (Macklin et al. 2019); contacts are found once per collision step
  xpbd_iterations: 1    # 1, [1, 200]: Gauss-Seidel sweeps per XPBD substep (alternating direction) of membrane, bending and contacts
  margin_mm: 2    # mm, [0.1, 5]: soft-body collision margin: half the 3 mm flap plus 0.5 mm
  sdf_voxel_mm: 2    # mm, [0.5, 10]: sparse signed-distance voxel size
  settle_max_s: 4    # s, [0.1, 30]: longest simulated time for settling
