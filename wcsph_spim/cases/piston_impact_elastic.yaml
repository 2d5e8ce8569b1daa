# piston_impact.yaml with the piston an elastic solid: an aluminium plate 2 m x 0.1 m whose nodes are
# all held to the carrier (1 m/s down), so that its nodes form the wall as case 3's plates do, with
# no bending to blur the exact answer rho0 U V (U = V/2 + sqrt(c0^2 + V^2/4)). The fluid's wall lies
# half a node spacing below the lowest nodes; start_gap_m 0 puts it on the water (docs/CASES.md).
name: piston_impact_elastic
description: Elastic piston (nodes held) started at 1 m/s into still water; the pressure behind the front is rho0 U V
fluid:
  density_kg_per_m3: 1000.0
  sound_speed_m_per_s: 50.0
  gravity_m_per_s2: 0.0
  artificial_viscosity_alpha: 0.08
  density_diffusion: {delta: 0.1, hydrostatic_correction: true}
  free_surface_threshold: 0.8
  blocks:
    - {x_min_m: -1.5, x_max_m: 1.5, y_min_m: -1.0, y_max_m: 0.0}
tank: {x_min_m: -1.5, x_max_m: 1.5, y_min_m: -1.0, y_max_m: 0.5}
solids:
  - name: piston
    mesh: {kind: plate, length_m: 2.0, thickness_m: 0.1, origin_m: [-1.0, 0.0]}   # nodes dx apart
    material: {density_kg_per_m3: 2700.0, youngs_modulus_Pa: 70.0e9, poisson_ratio: 0.3, model: plane_strain}
    supports:
      - {kind: clamped, nodes: all}
    carrier_velocity_m_per_s: [0.0, -1.0]
    start_gap_m: 0.0
discretisation:
  dx_m: 0.01
time:
  end_time_s: 0.012
probes:
  - {kind: solid_pressure, name: mid, solid: piston, x_m: 0.0, y_m: 0.0, measure: fluid}
  - {kind: solid_pressure, name: mid_load, solid: piston, x_m: 0.0, y_m: 0.0, measure: load}
output:
  probe_interval_s: 0.0005
  field_interval_s: 0.0005
