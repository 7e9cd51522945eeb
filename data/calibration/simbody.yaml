# Parameters of the simbody tissue backend (see docs/backends.md).
backend: simbody
provenance: "retractbench calibrate --backend simbody --measurements data/phantom/phantom-v1.csv --grid-levels 0 --search-evaluations 40 from the carried-over start (the former simbody backend's phantom-v1 fit on this backend; commit history of this file) (hold 60 steps, occlusion 6.0 mm): marker RMSE 2.05 -> 1.94 mm, 0 grid + 41 compass simulations, 6 LM iterations"
parameters:
  stretch_stiffness: 42.43276994118532    # N/m, [1, 5000], calibrated: spring constant of an interior structural link (membrane stiffness ~ E*t); border links get half
  shear_stiffness: 16.139964492877613    # N/m, [0.1, 5000], calibrated: spring constant of the diagonal links
  bend_stiffness: 0    # N/m, [0, 1000]: spring constant of the two-hop bending links (chord-length links: cloth-like, off by default; plate_bending replaces them); border links get half
  plate_bending: 7.018200672759141e-05    # N*m, [1e-07, 0.01], calibrated: flexural rigidity D of the plate-bending hinges (sheet_elasticity.h)
  link_damping: 0.003    # N*s/m, [0, 0.05]: damper along structural and shear links, on their relative speed (in the membrane's Force::Custom)
  global_damping: 1e-04    # N*s/m, [0, 0.01]: Simbody Force::GlobalDamper: force -global_damping * velocity on every node (drag; 1e-4 is 5/s on an interior node of the 21 x 21 flap, twice that on its half-mass border nodes)
  contact_stiffness: 60    # N/m, [1, 10000]: penalty stiffness against kidney and tumour of a node with a full cell of area (border nodes get their area's share)
  contact_damping: 0.01    # N*s/m, [0, 0.5]: normal damper while in contact, per full cell (only pushes, never pulls)
  friction: 1.2412571790838454    # 1, [0.01, 1.5], calibrated: Coulomb friction coefficient against kidney and tumour (regularised)
  slip_speed_mm_s: 5    # mm/s, [0.01, 100]: tangential speed at which friction reaches its Coulomb value (regularisation)
  contact_offset_mm: 1.5    # mm, [0, 5]: node-to-surface distance at which contact starts (half the flap thickness keeps the mid-surface off the kidney)
  nodes_x: 17    # 1, [5, 101]: lattice nodes along the flap's x extent
  nodes_y: 17    # 1, [5, 101]: lattice nodes along the flap's y extent
  step_s: 0.0041666667    # s, [0.001, 0.1]: simulated time per environment step
  substeps: 7    # 1, [1, 400]: integrator 0's fixed steps per environment step; also sets the friction cap's step
  integrator: 0    # 1, [0, 2]: 0: SimTK::SemiExplicitEulerIntegrator, fixed step step_s / substeps; 1: SimTK::SemiExplicitEuler2Integrator (error-controlled, uses accuracy); 2: SimTK::RungeKuttaMersonIntegrator (error-controlled, uses accuracy)
  accuracy: 0.001    # 1, [1e-08, 1]: accuracy of integrators 1 and 2 (Simbody's error norm: absolute, metres and m/s)
  settle_tolerance: 1e-06    # N, [1e-10, 0.0001]: LocalEnergyMinimizer convergence tolerance (its finest rung)
  settle_max_s: 1    # s, [0, 30]: longest simulated time of the dynamic check after energy minimisation
