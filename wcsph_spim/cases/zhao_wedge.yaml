# Case 1 of the paper: rigid 30 deg wedge in free fall (Zhao, Faltinsen & Aarsnes 1996).
# Set-up: docs/CASES.md, case 1. Reference: measured force (0.20 m section, x5 per metre) and
# drop velocity read by eye (+-250 N, +-0.05 m/s), and the generalized Wagner free-fall theory.
name: zhao_wedge
description: Rigid 30 deg wedge, 241 kg/m, free fall from 6.15 m/s (Zhao et al. 1996); force and velocity vs experiment
fluid:
  density_kg_per_m3: 1000.0
  sound_speed_m_per_s: 200.0          # [choice] >= 10 x the spray-root speed 16.7 m/s
  gravity_m_per_s2: 9.81
  artificial_viscosity_alpha: 0.08    # the paper's value for water entry
  density_diffusion: {delta: 0.1, hydrostatic_correction: true}
  free_surface_threshold: 0.8
  expected_max_speed_m_per_s: 16.7    # spray-root speed (pi/2) V cot(beta)
  blocks:
    - {x_min_m: -1.0, x_max_m: 1.0, y_min_m: -1.0, y_max_m: 0.0}
tank: {x_min_m: -1.0, x_max_m: 1.0, y_min_m: -1.0, y_max_m: 0.5}    # [choice] 2 m x 1 m
bodies:
  - name: wedge
    shape: {kind: wedge, deadrise_deg: 30.0, breadth_m: 0.5, side_height_m: 0.15}
    motion: {kind: free_fall, mass_kg_per_m: 241.0, initial_velocity_y_m_per_s: -6.15}
    start_gap_m: 0.0
discretisation:
  dx_m: 0.005                         # the paper's
  smoothing_length_ratio: 1.3
time:
  end_time_s: 0.03
  cfl: 0.25
probes:
  - {kind: body_motion, name: body, body: wedge}
  - {kind: tank_force, name: tank}
  # the design envelope: the load along the right face, keel to chine, in windows of 2.5 mm
  - {kind: surface_profile, name: right_face, body: wedge, start_m: [0.0, 0.0], end_m: [0.25, 0.144338], windows: 115}
output:
  probe_interval_s: 1.0e-4
  field_interval_s: 0.005
references:
  - column: body_force_y_N_per_m
    file: ../reference/case1_zhao1996_force_eyeball.csv
    label: Zhao 1996 measured force (per metre, from the 0.20 m section)
    value_scale: 5.0
  - column: body_velocity_y_m_per_s
    file: ../reference/case1_zhao1996_velocity_eyeball.csv
    label: Zhao 1996 measured drop velocity
    value_scale: -1.0
  - column: body_force_y_N_per_m
    file: ../reference/case1_theory_gw_freefall_M241perm.csv
    label: generalized Wagner free-fall theory
    value_column: 4
    window_s: [0.0, 0.015]
