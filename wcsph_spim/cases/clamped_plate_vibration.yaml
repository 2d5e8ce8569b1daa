# The plate of case 3 (Scolan 2004) on its own: clamped at both ends, a uniform 1 MPa pressure
# applied suddenly on one face, no damping. Checks: mean mid-span deflection = static
# clamped-clamped value, oscillation at the first natural frequency, energy conserved.
name: clamped_plate_vibration
description: Case-3 aluminium plate, clamped-clamped, 1 MPa step load; ES-PIM solid only
solids:
  - name: plate
    mesh: {kind: plate, length_m: 0.6093, thickness_m: 0.04}
    material: {density_kg_per_m3: 2700.0, youngs_modulus_Pa: 67.5e9, poisson_ratio: 0.34, model: plane_strain}
    supports:
      - {kind: clamped, nodes: left_end}
      - {kind: clamped, nodes: right_end}
    loads:
      - {kind: pressure, face: top_face, pressure_Pa: 1.0e6}
discretisation:
  dx_m: 0.005                       # node spacing: 8 layers through the thickness
time:
  end_time_s: 0.01
probes:
  - {kind: deflection, name: mid, solid: plate, x_m: 0.30465, y_m: 0.02, direction: [0.0, -1.0]}
  - {kind: solid_energy, name: plate, solid: plate}
output:
  probe_interval_s: 1.0e-5
  field_interval_s: 1.0e-3
