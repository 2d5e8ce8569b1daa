# A rigid 30 deg wedge entering still water at a constant 5 m/s, gravity off: the flow is
# self-similar, and the face pressure Cp = 2 p / (rho V^2) against z / (V t) has one exact answer,
# the similarity solution of Zhao & Faltinsen (1993, JFM 246), peak Cp 6.927 at z / (V t) = 0.4243
# (as tabulated by Iafrati 2013, arXiv:1212.6699, Table 1). Set-up and measures: docs/CASES.md,
# "Wedge similarity". The wedge of case 1 (0.5 m breadth) wets its chine at 18.4 ms (Wagner).
name: wedge_similarity
description: Rigid 30 deg wedge at constant 5 m/s, gravity off; face pressure profile vs the similarity solution
fluid:
  density_kg_per_m3: 1000.0
  sound_speed_m_per_s: 200.0          # [choice] as case 1; p_max / (rho c0^2) = 0.2 %
  gravity_m_per_s2: 0.0               # the similarity solution has no gravity
  artificial_viscosity_alpha: 0.08
  density_diffusion: {delta: 0.1, hydrostatic_correction: false}
  free_surface_threshold: 0.8
  expected_max_speed_m_per_s: 13.6    # spray-root speed (pi/2) V cot(beta)
  blocks:
    - {x_min_m: -1.0, x_max_m: 1.0, y_min_m: -1.0, y_max_m: 0.0}
tank: {x_min_m: -1.0, x_max_m: 1.0, y_min_m: -1.0, y_max_m: 0.5}
bodies:
  - name: wedge
    shape: {kind: wedge, deadrise_deg: 30.0, breadth_m: 0.5, side_height_m: 0.15}
    motion: {kind: prescribed, velocity_m_per_s: [0.0, -5.0]}
    start_gap_m: 0.0
discretisation:
  dx_m: 0.005
  refinement:                         # the water the faces and their jet roots pass through by 12.5 ms
    - {dx_m: 0.00125, x_min_m: -0.22, x_max_m: 0.22, y_min_m: -0.085, y_max_m: 0.05}
  smoothing_length_ratio: 1.3
time:
  end_time_s: 0.0125
  cfl: 0.25
probes:
  - {kind: body_motion, name: body, body: wedge}
  - kind: surface_profile             # keel to chine, windows of 1.25 mm
    name: right_face
    body: wedge
    start_m: [0.0, 0.0]
    end_m: [0.25, 0.144338]
    windows: 231
    self_similar:
      window_s: [0.005, 0.0125]       # the last 60 % of the run
      bin_width: 0.01
      reference_file: ../reference/wedge_similarity_zhao_faltinsen_1993.csv
      reference_label: Zhao & Faltinsen 1993 similarity solution
  - kind: surface_profile
    name: left_face
    body: wedge
    start_m: [0.0, 0.0]
    end_m: [-0.25, 0.144338]
    windows: 231
    self_similar:
      window_s: [0.005, 0.0125]
      bin_width: 0.01
      reference_file: ../reference/wedge_similarity_zhao_faltinsen_1993.csv
      reference_label: Zhao & Faltinsen 1993 similarity solution
output:
  probe_interval_s: 2.0e-5           # [choice] the water's pressure noise decorrelates within dx / c0 = 6 us
  field_interval_s: 0.0025
