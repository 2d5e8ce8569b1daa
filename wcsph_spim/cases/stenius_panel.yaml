# Case 2 of the paper: elastic glass-fibre panel, inclined 10 deg, entering at a constant 4 m/s
# (Stenius, Rosen, Battley & Allen 2013). Set-up: docs/CASES.md, case 2 ([choice] items are
# parameters here). No measured curve exists; the paper reports that the deflection at A rises
# fast, then slower, peaks near 0.02 s and falls.
name: stenius_panel
description: Elastic GFRP panel, 10 deg, 9.5 mm, clamped to a carrier at 4 m/s (Stenius et al. 2013); deflection at A
fluid:
  density_kg_per_m3: 1000.0
  sound_speed_m_per_s: 400.0          # [choice] >= 10 x the wetting speed 35.6 m/s
  gravity_m_per_s2: 9.81
  artificial_viscosity_alpha: 0.08
  density_diffusion: {delta: 0.1, hydrostatic_correction: true}
  free_surface_threshold: 0.8
  expected_max_speed_m_per_s: 35.6    # symmetric-Wagner wetting speed (pi/2) V cot(beta)
  blocks:
    - {x_min_m: 0.0, x_max_m: 2.4, y_min_m: -0.5, y_max_m: 0.0}
tank: {x_min_m: 0.0, x_max_m: 2.4, y_min_m: -0.5, y_max_m: 0.3}   # [choice] 2.4 m x 0.5 m: the jet off the upper edge (40-50 m/s) must not reach the right wall within 40 ms
solids:
  - name: panel
    mesh: {kind: plate, length_m: 0.5, thickness_m: 0.0095, inclination_deg: 10.0, origin_m: [0.4, 0.0]}
    material: {density_kg_per_m3: 1956.03, youngs_modulus_Pa: 20.78e9, poisson_ratio: 0.259, model: plane_strain}
    supports:                          # [choice] both ends clamped to the carrier
      - {kind: clamped, nodes: left_end}
      - {kind: clamped, nodes: right_end}
    carrier_velocity_m_per_s: [0.0, -4.0]
    start_gap_m: 0.0                   # the lower edge touches the water at t = 0
discretisation:
  dx_m: 0.002375                       # [paper] thickness / 4
time:
  end_time_s: 0.04
probes:
  - {kind: deflection, name: A, solid: panel, x_m: 0.645377, y_m: 0.048090,      # mid-span, mid-surface
     direction: [-0.173648, 0.984808]}                                            # into the panel
  - {kind: solid_energy, name: panel, solid: panel}
output:
  probe_interval_s: 1.0e-4
  field_interval_s: 0.005
