# Parameters of the simbody tissue backend (see docs/backends.md).
backend: simbody
provenance: "hand-set until calibrated: stretch, shear, plate bending and friction carried over from the fit of the former simbody backend (our own Euler loop, 21 x 21) to phantom-120kpa-seed3 (its provenance: retractbench calibrate --backend simbody --measurements data/phantom/phantom-120kpa-seed3.csv --parameters data/phantom/handset-simbody.yaml (hold 60 steps, occlusion 6.0 mm): marker RMSE 1.92 to 1.64 mm, 81 grid + 119 compass simulations, 7 LM iterations); not refitted on this backend (Simbody integrator and forces, 17 x 17, link damping 0.003 N s/m, GlobalDamper 1e-4 N s/m, substeps from the stability check), where it replays at 2.050 mm marker RMSE"
parameters:
  stretch_stiffness: 1097.7978664524508    # N/m, [1, 5000], calibrated: spring constant of an interior structural link (membrane stiffness ~ E*t); border links get half
  shear_stiffness: 102.73437974850145    # N/m, [0.1, 5000], calibrated: spring constant of the diagonal links
  bend_stiffness: 0    # N/m, [0, 1000]: spring constant of the two-hop bending links (chord-length links: cloth-like, off by default; plate_bending replaces them); border links get half
  plate_bending: 0.00022720477658388463    # N*m, [1e-07, 0.01], calibrated: flexural rigidity D of the plate-bending hinges (sheet_elasticity.h)
  link_damping: 0.003    # N*s/m, along structural and shear links
  global_damping: 1.0e-4   # N*s/m, Simbody GlobalDamper on every node
  contact_stiffness: 60    # N/m, [1, 10000]: penalty stiffness against kidney and tumour of a node with a full cell of area (border nodes get their area's share)
  contact_damping: 0.01    # N*s/m, [0, 0.5]: normal damper while in contact, per full cell (only pushes, never pulls)
  friction: 0.2560257766371089    # 1, [0.01, 1.5], calibrated: Coulomb friction coefficient against kidney and tumour (regularised)
  slip_speed_mm_s: 5    # mm/s, [0.01, 100]: tangential speed at which friction reaches its Coulomb value (regularisation)
  contact_offset_mm: 1.5    # mm, [0, 5]: node-to-surface distance at which contact starts (half the flap thickness keeps the mid-surface off the kidney)
  nodes_x: 17    # 1, [5, 101]: lattice nodes along the flap's x extent
  nodes_y: 17    # 1, [5, 101]: lattice nodes along the flap's y extent
  step_s: 0.0041666667    # s, [0.001, 0.1]: simulated time per environment step
  substeps: 27    # 1, [1, 400]: fixed Simbody integrator steps per environment step (the stability check's minimum for this set)
  integrator: 0    # SimTK::SemiExplicitEulerIntegrator, fixed step step_s / substeps
  accuracy: 0.001
  settle_tolerance: 1e-06    # N, [1e-10, 0.0001]: LocalEnergyMinimizer convergence tolerance (its finest rung)
  settle_max_s: 1    # s, [0, 30]: longest simulated time of the dynamic check after energy minimisation
