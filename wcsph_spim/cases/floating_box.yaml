# A rigid box floating at its equilibrium draft: it must stay at rest, the fluid force balancing
# its weight (Archimedes: M = rho0 x immersed area).
name: floating_box
description: Rigid 0.4 m x 0.2 m box, 40 kg/m, floating at its 0.1 m draft; must stay at rest
fluid:
  density_kg_per_m3: 1000.0
  sound_speed_m_per_s: 40.0
  gravity_m_per_s2: 9.81
  artificial_viscosity_alpha: 0.1
  density_diffusion: {delta: 0.1, hydrostatic_correction: true}
  free_surface_threshold: 0.8
  blocks:
    - {x_min_m: -0.8, x_max_m: 0.8, y_min_m: -0.5, y_max_m: 0.0}
tank: {x_min_m: -0.8, x_max_m: 0.8, y_min_m: -0.5, y_max_m: 0.4}
bodies:
  - name: box
    shape: {kind: polygon, vertices_m: [[-0.2, 0.0], [0.2, 0.0], [0.2, 0.2], [-0.2, 0.2]]}
    motion: {kind: free_fall, mass_kg_per_m: 40.0, initial_velocity_y_m_per_s: 0.0}
    start_gap_m: -0.1                 # immersed 0.1 m: rho0 x 0.4 m x 0.1 m = 40 kg/m
discretisation:
  dx_m: 0.02
time:
  end_time_s: 2.0
probes:
  - {kind: body_motion, name: box, body: box}
  - {kind: kinetic_energy, name: fluid}
output:
  probe_interval_s: 0.005
  field_interval_s: 0.5
