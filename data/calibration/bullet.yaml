# Parameters of the bullet tissue backend (see docs/backends.md). Not the 2.0 mm of the other
# backends: Bullet's links cannot make the phantom's plate bending (docs/calibration.md).
backend: bullet
provenance: "kLST fitted by retractbench calibrate --backend bullet --measurements data/phantom/phantom-v1.csv --parameters data/phantom/handset-bullet.yaml with bullet_steps 3 in the start (equilibrium hold: nodes < 0.01 mm/s for 3 steps, 60-3000 steps, occlusion 6.0 mm): marker RMSE 3.93 -> 3.24 mm, grid 28 simulations (97 % of the gain), Ceres LM 7 iterations (3 %); shipped with bullet_steps 4 because at 3 a resting node jittered at 12.8 mm/s (BulletSoftBody.RestingNodesStayStill); this set replayed on equilibria: marker RMSE 3.198 mm (docs/calibration.md, The engine backends on equilibria)"
parameters:
  klst_stretch: 0.8563689108365703    # 1, [0.001, 1], calibrated: kLST of the material on the structural links (Bullet's linear stiffness coefficient: the share of a link's length error removed per solver pass)
  klst_shear: 0.3188745260268063    # 1, [0.001, 1], calibrated: kLST of the material on the diagonal links
  klst_bend: 0.02669151767774091    # 1, [0.001, 1], calibrated: kLST of the material on the bending links of btSoftBody::generateBendingConstraints (every pair of nodes up to bending_distance links apart)
  kdf: 0.05    # 1, [0.001, 1]: kDF, Bullet's dynamic friction coefficient against kidney and tumour (whose own friction is 1): a sliding contact removes this share of a node's tangential motion per pass; below kDF times the normal motion the node sticks
  kdp: 0.01    # 1, [0, 0.5]: kDP, Bullet's damping: every Bullet step ends with v = (x - x_start) / dt * (1 - kDP) (so its effect per second grows with bullet_steps)
  kkhr: 0    # 1, [0, 1]: kKHR, Bullet's contact hardness against static colliders: the share of a node's depth below the margin that a contact pushes back per pass (0: resting nodes stay still; above 0 they creep out to where contact is lost and fall back, docs/backends.md)
  bending_distance: 4    # 1, [2, 6]: distance of btSoftBody::generateBendingConstraints: a bending link joins every pair of nodes up to this many links apart (2: two-hop links only; longer links resist bending at the scale of a fold)
  piterations: 1    # 1, [1, 50]: piterations, Bullet's position-solver passes (links, then contacts) per Bullet step; above 1 resting nodes may creep (with stiffer links they did, docs/backends.md)
  bullet_steps: 4    # 1, [1, 64]: Bullet steps per environment step, each stepSimulation(step_s / bullet_steps, 0); the links' stiffness depends on it (not named substeps: calibrate resets a parameter of that name to the fewest a stability check accepts)
  margin_mm: 1.5    # mm, [0.1, 5]: collision margin of the soft body: nodes rest this far from kidney and tumour (half the flap's thickness puts its faces on them)
  sdf_voxel_mm: 2    # mm, [0.5, 10]: voxel size of Bullet's sparse signed-distance field of kidney and tumour
  nodes_x: 21    # 1, [5, 101]: lattice nodes along the flap's x extent
  nodes_y: 21    # 1, [5, 101]: lattice nodes along the flap's y extent
  step_s: 0.0041666667    # s, [0.001, 0.1]: simulated time per environment step
  settle_max_s: 4    # s, [0.1, 30]: longest simulated time for settling
