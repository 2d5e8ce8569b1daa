# Still water column in a tank: pressure must settle to rho0 g depth (NUMERICS.md section 1).
name: hydrostatic_tank
description: Still 1 m water column in a 1 m wide tank; pressure settles to rho0 g depth
fluid:
  density_kg_per_m3: 1000.0
  sound_speed_m_per_s: 50.0          # 10 x sqrt(2 g H) = 44 m/s
  gravity_m_per_s2: 9.81
  artificial_viscosity_alpha: 0.1   # damps the square lattice's one-off rearrangement (t ~ 2 s)
  density_diffusion: {delta: 0.1, hydrostatic_correction: true}
  free_surface_threshold: 0.8
  blocks:
    - {x_min_m: 0.0, x_max_m: 1.0, y_min_m: 0.0, y_max_m: 1.0}
tank: {x_min_m: 0.0, x_max_m: 1.0, y_min_m: 0.0, y_max_m: 1.5}
discretisation:
  dx_m: 0.02
  smoothing_length_ratio: 1.3
time:
  end_time_s: 5.0
  cfl: 0.25
probes:
  - {kind: pressure, name: bottom, x_m: 0.5, y_m: 0.02}     # one dx above the bottom, mid-tank
  - {kind: kinetic_energy, name: fluid}
  - {kind: pressure, name: depth_0p75m, x_m: 0.5, y_m: 0.25}
  - {kind: pressure, name: depth_0p50m, x_m: 0.5, y_m: 0.50}
  - {kind: pressure, name: depth_0p25m, x_m: 0.5, y_m: 0.75}
output:
  probe_interval_s: 0.01
  field_interval_s: 0.5
