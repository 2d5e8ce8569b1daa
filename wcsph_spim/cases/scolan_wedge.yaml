# Case 3 of the paper: elastic aluminium wedge entering at a constant 30 m/s (Scolan 2004).
# Set-up: docs/CASES.md, case 3. Reference: the semi-analytical solution (the paper's) and
# other methods' results, digitized (pressures in units of 1e7 Pa).
name: scolan_wedge
description: Elastic 10 deg aluminium wedge at 30 m/s (Scolan 2004); keel and chine pressures, mid-span deflection
fluid:
  density_kg_per_m3: 1000.0
  sound_speed_m_per_s: 1500.0          # [paper]
  gravity_m_per_s2: 9.81
  artificial_viscosity_alpha: 0.08     # [paper]
  density_diffusion: {delta: 0.1, hydrostatic_correction: true}
  free_surface_threshold: 0.8
  expected_max_speed_m_per_s: 267.0    # Wagner wetting speed c' (the jet root)
  blocks:
    - {x_min_m: -3.0, x_max_m: 3.0, y_min_m: -2.2, y_max_m: 0.0}
tank: {x_min_m: -3.0, x_max_m: 3.0, y_min_m: -2.2, y_max_m: 0.5}   # [lit] 6 m x 2.2 m
solids:
  - name: wedge
    # nodes 5 mm apart at every fluid dx (8 layers through the 40 mm plate): B at 2.2 ms is 8.38 /
    # 9.18 / 9.34 / 9.37 mm with s = 20 / 10 / 5 / 2.5 mm at fluid dx = 0.02 (VALIDATION.md), so the
    # solid is converged at 5 mm and the dx sweep varies the fluid alone
    mesh: {kind: wedge_plates, deadrise_deg: 10.0, plate_length_m: 0.6093, thickness_m: 0.04, node_spacing_m: 0.005}
    material: {density_kg_per_m3: 2700.0, youngs_modulus_Pa: 67.5e9, poisson_ratio: 0.34, model: plane_strain}
    # clamped at the keel and chine sections, as the semi-analytical reference and our plate check
    # (clamped_plate_vibration.yaml) are. CASES.md's [lit] "within one dx of those sections" (sets
    # keel_band, chine_band) shortens the free span by 2 dx: B error 30.4 % with the bands against
    # 19.5 % with the sections at dx = 0.02, 20.9 % against 14.6 % at dx = 0.01 (VALIDATION.md)
    supports:
      - {kind: clamped, nodes: keel}
      - {kind: clamped, nodes: chine}
    carrier_velocity_m_per_s: [0.0, -30.0]
    start_gap_m: 0.0                   # the wedge touches the water at t = 0
discretisation:
  dx_m: 0.01                           # [paper] 0.02 / 0.01 / 0.005
time:
  end_time_s: 0.0025
probes:
  - {kind: solid_pressure, name: A, solid: wedge, x_m: 0.0, y_m: 0.0, measure: fluid} # keel, outer surface
  - {kind: deflection, name: B, solid: wedge, x_m: 0.29655, y_m: 0.07260,          # right mid-span, mid-surface
     direction: [-0.173648, 0.984808]}                                              # inward normal
  - {kind: solid_pressure, name: C, solid: wedge, x_m: 0.45, y_m: 0.079348, measure: fluid} # outer surface, x = 0.45 m
  # the same two points measured as the load the plate's nodes receive over a 2h window, per unit length
  # (the pressure the structure feels; the water's first row next to the plate reads higher: VALIDATION.md)
  - {kind: solid_pressure, name: A_load, solid: wedge, x_m: 0.0, y_m: 0.0, measure: load, face: outer_face}
  - {kind: solid_pressure, name: C_load, solid: wedge, x_m: 0.45, y_m: 0.079348, measure: load, face: outer_face}
  # the design envelope: the load along the right plate's outer face, keel to chine, in windows of 10 mm
  - {kind: surface_profile, name: right_plate, solid: wedge, face: outer_face, start_m: [0.0, 0.0],
     end_m: [0.600044, 0.105803], windows: 61}
output:
  probe_interval_s: 1.0e-5
  field_interval_s: 2.5e-4
references:
  - {column: B_deflection_m, file: ../reference/case3_deflection_B_analytical.csv, label: semi-analytical (Scolan-type), window_s: [0.0003, 0.0022]}
  - {column: C_pressure_Pa, file: ../reference/case3_pressure_C_analytical.csv, label: semi-analytical (Scolan-type), value_scale: 1.0e7}
  - {column: A_pressure_Pa, file: ../reference/case3_pressure_A_analytical.csv, label: semi-analytical (Scolan-type), value_scale: 1.0e7, window_s: [0.0002, 0.001]}
  - {column: C_load_pressure_Pa, file: ../reference/case3_pressure_C_analytical.csv, label: semi-analytical (Scolan-type), value_scale: 1.0e7}
  - {column: A_load_pressure_Pa, file: ../reference/case3_pressure_A_analytical.csv, label: semi-analytical (Scolan-type), value_scale: 1.0e7, window_s: [0.0002, 0.001]}
  - {column: B_deflection_m, file: ../reference/case3_deflection_B_fourey2010_sphfem.csv, label: Fourey 2010 SPH-FEM}
  - {column: B_deflection_m, file: ../reference/case3_deflection_B_li2015_sphfem.csv, label: Li 2015 SPH-FEM}
  - {column: C_pressure_Pa, file: ../reference/case3_pressure_C_khayyer2018_isphsph.csv, label: Khayyer 2018 ISPH-SPH, value_scale: 1.0e7}
  - {column: C_pressure_Pa, file: ../reference/case3_pressure_C_oger2010_sph.csv, label: Oger 2010 SPH, value_scale: 1.0e7}
  - {column: A_pressure_Pa, file: ../reference/case3_pressure_A_khayyer2018_isphsph.csv, label: Khayyer 2018 ISPH-SPH, value_scale: 1.0e7, window_s: [0.0002, 0.001]}
  - {column: A_pressure_Pa, file: ../reference/case3_pressure_A_oger2010_sph.csv, label: Oger 2010 SPH, value_scale: 1.0e7, window_s: [0.0002, 0.001]}
