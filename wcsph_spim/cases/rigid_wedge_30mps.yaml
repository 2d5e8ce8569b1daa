# The wedge of case 3 (10 deg, 0.6 m half-breadth, 30 m/s, c0 1500 m/s, its 6 m x 2.2 m tank) made rigid,
# gravity off: the jet root passes x = 0.45 m (case 3's chine station C) at 1.68 ms (Wagner), where the
# similarity solution (Zhao & Faltinsen 1993) gives the peak rho V^2 Cp_max / 2 = 35.0 MPa (Cp_max 77.85 at
# z / (V t) = 0.5556). Set-up and measures: docs/CASES.md, "Rigid 10 deg wedge at 30 m/s".
name: rigid_wedge_30mps
description: Rigid 10 deg wedge at 30 m/s (case 3 made rigid), gravity off; C station load vs similarity
fluid:
  density_kg_per_m3: 1000.0
  sound_speed_m_per_s: 1500.0          # case 3's: real water (the jet runs at up to 2 c' = 534 m/s)
  gravity_m_per_s2: 0.0
  artificial_viscosity_alpha: 0.08
  density_diffusion: {delta: 0.1, hydrostatic_correction: false}
  free_surface_threshold: 0.8
  expected_max_speed_m_per_s: 267.0
  blocks:
    - {x_min_m: -3.0, x_max_m: 3.0, y_min_m: -2.2, y_max_m: 0.0}
tank: {x_min_m: -3.0, x_max_m: 3.0, y_min_m: -2.2, y_max_m: 0.5}
bodies:
  - name: wedge
    shape: {kind: wedge, deadrise_deg: 10.0, breadth_m: 1.2, side_height_m: 0.05}
    motion: {kind: prescribed, velocity_m_per_s: [0.0, -30.0]}
    start_gap_m: 0.0
discretisation:
  dx_m: 0.01
  refinement:                          # the outer half of the right face, where the jet root passes C
    - {dx_m: 0.000625, x_min_m: 0.30, x_max_m: 0.62, y_min_m: -0.03, y_max_m: 0.05}
  smoothing_length_ratio: 1.3
time:
  end_time_s: 0.0021
probes:
  - {kind: body_motion, name: body, body: wedge}
  # C's station on the face, read as the load over a 2h window and as the water's Shepard pressure
  - {kind: body_pressure, name: C_load, body: wedge, x_m: 0.45, y_m: 0.079348, measure: load}
  - {kind: body_pressure, name: C, body: wedge, x_m: 0.45, y_m: 0.079348, measure: fluid}
  - kind: surface_profile
    name: outer_right
    body: wedge
    start_m: [0.3, 0.052898]
    end_m: [0.6, 0.105796]
    windows: 61                        # windows of 4.9 mm
    self_similar:
      window_s: [0.0012, 0.0021]
      bin_width: 0.01
      reference_file: ../reference/wedge_similarity_zhao_faltinsen_1993.csv
      reference_label: Zhao & Faltinsen 1993 similarity solution
output:
  probe_interval_s: 5.0e-6
  field_interval_s: 0.0005
