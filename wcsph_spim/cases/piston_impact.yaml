# Wall check with an exact answer: a rigid piston 2 m wide started impulsively at V = 1 m/s into a
# 1 m water column at rest, gravity off. Behind the front, which runs down at U = V/2 + sqrt(c0^2 +
# V^2/4) (the jump of the linear equation of state p = c0^2 (rho - rho0)), the water moves with the
# piston at the uniform pressure rho0 U V = 1.0100 rho0 c0 V = 50.50 kPa, up to the wall. The piston's
# edges send relief inwards at c0: |x| < 0.3 m stays one-dimensional for 0.014 s, longer than the
# 0.010 s the front takes to cross the first half of the column. The same piston as an elastic
# solid's nodes: piston_impact_elastic.yaml (docs/CASES.md, "Piston impact").
name: piston_impact
description: Rigid piston started at 1 m/s into still water; the pressure behind the front is rho0 U V in every row
fluid:
  density_kg_per_m3: 1000.0
  sound_speed_m_per_s: 50.0
  gravity_m_per_s2: 0.0
  artificial_viscosity_alpha: 0.08     # case 3's
  density_diffusion: {delta: 0.1, hydrostatic_correction: true}
  free_surface_threshold: 0.8
  blocks:
    - {x_min_m: -1.5, x_max_m: 1.5, y_min_m: -1.0, y_max_m: 0.0}
tank: {x_min_m: -1.5, x_max_m: 1.5, y_min_m: -1.0, y_max_m: 0.5}
bodies:
  - name: piston
    shape: {kind: polygon, vertices_m: [[-1.0, 0.0], [1.0, 0.0], [1.0, 0.2], [-1.0, 0.2]]}
    motion: {kind: prescribed, velocity_m_per_s: [0.0, -1.0]}
    start_gap_m: 0.0
discretisation:
  dx_m: 0.01
time:
  end_time_s: 0.012
probes:
  - {kind: body_motion, name: piston, body: piston}
  # the water's reading just below the face, and the load the face receives over a 2h window
  - {kind: body_pressure, name: mid, body: piston, x_m: 0.0, y_m: -0.005, measure: fluid}
  - {kind: body_pressure, name: mid_load, body: piston, x_m: 0.0, y_m: 0.0, measure: load}
output:
  probe_interval_s: 0.0005
  field_interval_s: 0.0005
