# Parameters of the simbody tissue backend (see docs/backends.md).
backend: simbody
provenance: "retractbench calibrate --backend simbody --measurements data/phantom/phantom-120kpa-seed3.csv --parameters data/phantom/handset-simbody.yaml (equilibrium hold: nodes < 0.01 mm/s for 3 steps, 60-3000 steps, occlusion 6.0 mm): marker RMSE 1.84 -> 1.74 mm; cost 519.2 -> 474.9 (0 of 16 holds capped); grid 82 simulations, cost 519.2 -> 489.5 (67 % of the gain); Ceres LM 10 iterations (6 successful), 59 simulations, cost 489.5 -> 474.9 (33 % of the gain); Function tolerance reached. |cost_change|/cost: 5.649528e-05 <= 1.000000e-04; sd of ln(value): stretch_stiffness 0.071, shear_stiffness 0.0452, plate_bending 0.0379, friction 177; correlations: stretch_stiffness/shear_stiffness 0.32 stretch_stiffness/plate_bending 0.88 stretch_stiffness/friction -0.03 shear_stiffness/plate_bending 0.30 shear_stiffness/friction 0.25 plate_bending/friction 0.04"
parameters:
  stretch_stiffness: 658.5922881700872    # N/m, [1, 5000], calibrated: spring constant of an interior structural link (membrane stiffness ~ E*t); border links get half
  shear_stiffness: 78.01233658345697    # N/m, [0, 5000], calibrated: spring constant of the diagonal links
  bend_stiffness: 0    # N/m, [0, 1000]: spring constant of the two-hop bending links (chord-length links: cloth-like, off by default; plate_bending replaces them); border links get half
  plate_bending: 0.00018894326094734856    # N*m, [0, 0.01], calibrated: flexural rigidity D of the plate-bending hinges (sheet_elasticity.h)
  link_damping: 0.001    # N*s/m, [0, 0.05]: damper along structural and shear links, on their relative speed
  mass_damping: 5    # 1/s, [0, 100]: damping force per node = -mass_damping * mass * velocity (air/viscous drag)
  contact_stiffness: 60    # N/m, [1, 10000]: penalty stiffness against kidney and tumour of a node with a full cell of area (border nodes get their area's share)
  contact_damping: 0.01    # N*s/m, [0, 0.5]: normal damper while in contact, per full cell (only pushes, never pulls)
  friction: 1.2845533662548554    # 1, [0, 1.5], calibrated: Coulomb friction coefficient against kidney and tumour (regularised)
  slip_speed_mm_s: 5    # mm/s, [0.01, 100]: tangential speed at which friction reaches its Coulomb value (regularisation)
  contact_offset_mm: 1.5    # mm, [0, 5]: node-to-surface distance at which contact starts (half the flap thickness keeps the mid-surface off the kidney)
  nodes_x: 21    # 1, [5, 101]: lattice nodes along the flap's x extent
  nodes_y: 21    # 1, [5, 101]: lattice nodes along the flap's y extent
  step_s: 0.0041666667    # s, [0.001, 0.1]: simulated time per environment step
  substeps: 27    # 1, [1, 400]: integration steps per environment step (fixed-step integrators)
  integrator: 0    # 1, [0, 4]: 0: semi-explicit Euler, udot = F/m with F evaluated by the force subsystem on the State's q and u, no realisation (fastest; the same bits as 4); 1: semi-explicit Euler, udot from realize(Acceleration); 2: SimTK::SemiExplicitEulerIntegrator (fixed step); 3: SimTK::SemiExplicitEuler2Integrator (error-controlled, uses accuracy); 4: semi-explicit Euler, udot = F/m read from realize(Dynamics)
  accuracy: 0.01    # 1, [1e-06, 1]: relative accuracy of integrator 3
  settle_tolerance: 1e-06    # N, [1e-10, 0.0001]: LocalEnergyMinimizer convergence tolerance (its finest rung)
  settle_max_s: 1    # s, [0, 30]: longest simulated time of the dynamic check after energy minimisation
