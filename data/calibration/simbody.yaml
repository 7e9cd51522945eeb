# Parameters of the simbody tissue backend (see docs/backends.md).
backend: simbody
provenance: "retractbench calibrate --backend simbody --measurements data/phantom/phantom-v1.csv --parameters data/phantom/handset-simbody.yaml (equilibrium hold: nodes < 0.01 mm/s for 3 steps, 60-3000 steps, occlusion 6.0 mm): marker RMSE 4.76 -> 1.95 mm; cost 1538.0 -> 524.7 (0 of 16 holds capped); grid 82 simulations, cost 1538.0 -> 537.0 (99 % of the gain); Ceres LM 1 iterations (2 successful), 17 simulations, cost 537.0 -> 524.7 (1 % of the gain); CPU budget of 480 s reached after 1 iterations (User callback returned SOLVER_TERMINATE_SUCCESSFULLY.); sd of ln(value): stretch_stiffness 0.0335, shear_stiffness 0.0318, plate_bending 0.0225, friction 120; correlations: stretch_stiffness/shear_stiffness 0.38 stretch_stiffness/plate_bending -0.21 stretch_stiffness/friction 0.08 shear_stiffness/plate_bending 0.33 shear_stiffness/friction 0.04 plate_bending/friction -0.01"
parameters:
  stretch_stiffness: 65.40847887363739    # N/m, [1, 5000], calibrated: spring constant of an interior structural link (membrane stiffness ~ E*t); border links get half
  shear_stiffness: 15.714584047536384    # N/m, [0.1, 5000], calibrated: spring constant of the diagonal links
  bend_stiffness: 0    # N/m, [0, 1000]: spring constant of the two-hop bending links (chord-length links: cloth-like, off by default; plate_bending replaces them); border links get half
  plate_bending: 5.8317176551720466e-05    # N*m, [1e-07, 0.01], calibrated: flexural rigidity D of the plate-bending hinges (sheet_elasticity.h)
  link_damping: 0.003    # N*s/m, [0, 0.05]: damper along structural and shear links, on their relative speed (in the membrane's Force::Custom)
  global_damping: 1e-04    # N*s/m, [0, 0.01]: Simbody Force::GlobalDamper: force -global_damping * velocity on every node (drag; 1e-4 is 5/s on an interior node of the 21 x 21 flap, twice that on its half-mass border nodes)
  contact_stiffness: 60    # N/m, [1, 10000]: penalty stiffness against kidney and tumour of a node with a full cell of area (border nodes get their area's share)
  contact_damping: 0.01    # N*s/m, [0, 0.5]: normal damper while in contact, per full cell (only pushes, never pulls)
  friction: 0.09173597341204266    # 1, [0.01, 1.5], calibrated: Coulomb friction coefficient against kidney and tumour (regularised)
  slip_speed_mm_s: 5    # mm/s, [0.01, 100]: tangential speed at which friction reaches its Coulomb value (regularisation)
  contact_offset_mm: 1.5    # mm, [0, 5]: node-to-surface distance at which contact starts (half the flap thickness keeps the mid-surface off the kidney)
  nodes_x: 17    # 1, [5, 101]: lattice nodes along the flap's x extent
  nodes_y: 17    # 1, [5, 101]: lattice nodes along the flap's y extent
  step_s: 0.0041666667    # s, [0.001, 0.1]: simulated time per environment step
  substeps: 8    # 1, [1, 400]: integrator 0's fixed steps per environment step; also sets the friction cap's step
  integrator: 0    # 1, [0, 2]: 0: SimTK::SemiExplicitEulerIntegrator, fixed step step_s / substeps; 1: SimTK::SemiExplicitEuler2Integrator (error-controlled, uses accuracy); 2: SimTK::RungeKuttaMersonIntegrator (error-controlled, uses accuracy)
  accuracy: 0.001    # 1, [1e-08, 1]: accuracy of integrators 1 and 2 (Simbody's error norm: absolute, metres and m/s)
  settle_tolerance: 1e-06    # N, [1e-10, 0.0001]: LocalEnergyMinimizer convergence tolerance (its finest rung)
  settle_max_s: 1    # s, [0, 30]: longest simulated time of the dynamic check after energy minimisation
