# Coupling check with an exact answer: a 2 m water column resting on an elastic plate that forms
# the tank bottom (1 m span, 0.05 m thick, clamped at both ends). Static mid-span deflection
# (Timoshenko, kappa = 5/6): w = q L^4/(384 D) + q L^2/(8 kappa G t), q = rho0 g H + rho_s g t
# (gravity acts on the plate too): about 5.3 mm. The fluid's wall lies half a node spacing
# (s/2 = 6.25 mm) above the plate's top nodes, so the water starts there. Damping on the plate lets it settle.
name: hydrostatic_plate
description: 2 m water column on a clamped elastic plate (tank bottom); static deflection vs Timoshenko
fluid:
  density_kg_per_m3: 1000.0
  sound_speed_m_per_s: 70.0
  gravity_m_per_s2: 9.81
  artificial_viscosity_alpha: 0.1
  density_diffusion: {delta: 0.1, hydrostatic_correction: true}
  free_surface_threshold: 0.8
  blocks:
    - {x_min_m: 0.0, x_max_m: 1.0, y_min_m: 0.00625, y_max_m: 2.00625}   # 2 m (80 cells) from the plate's fluid wall, s/2 above its nodes
tank: {x_min_m: 0.0, x_max_m: 1.0, y_min_m: -0.2, y_max_m: 2.5}
solids:
  - name: plate
    mesh: {kind: plate, length_m: 1.0, thickness_m: 0.05, origin_m: [0.0, -0.05], node_spacing_m: 0.0125}
    material: {density_kg_per_m3: 2700.0, youngs_modulus_Pa: 1.0e9, poisson_ratio: 0.0, model: plane_strain}
    supports:
      - {kind: clamped, nodes: left_end}
      - {kind: clamped, nodes: right_end}
    damping_per_s: 1000.0
    gravity_m_per_s2: 9.81
discretisation:
  dx_m: 0.025
time:
  end_time_s: 2.0
probes:
  - {kind: deflection, name: mid, solid: plate, x_m: 0.5, y_m: -0.025, direction: [0.0, -1.0]}
  - {kind: kinetic_energy, name: fluid}
  - {kind: solid_pressure, name: mid_water, solid: plate, x_m: 0.5, y_m: 0.0, measure: fluid}  # the water at the wall
  - {kind: solid_pressure, name: mid_load, solid: plate, x_m: 0.5, y_m: 0.0, measure: load}   # what the plate receives
output:
  probe_interval_s: 0.005
  field_interval_s: 0.5
