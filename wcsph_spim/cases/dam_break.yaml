# Dam break of Koshizuka & Oka (1996): water column L = 1 m wide, 2L high, in a tank 4L wide.
# Reference: surge front x/L against t sqrt(2 g / L), experiment (reference/ header).
name: dam_break
description: Koshizuka & Oka (1996) dam break, column 1 m x 2 m in a 4 m tank; surge front vs experiment
fluid:
  density_kg_per_m3: 1000.0
  sound_speed_m_per_s: 70.0          # 10 x sqrt(2 g 2L) = 63 m/s
  gravity_m_per_s2: 9.81
  artificial_viscosity_alpha: 0.1   # as PySPH dam_break_2d
  density_diffusion: {delta: 0.1, hydrostatic_correction: true}
  free_surface_threshold: 0.8
  blocks:
    - {x_min_m: 0.0, x_max_m: 1.0, y_min_m: 0.0, y_max_m: 2.0}
tank: {x_min_m: 0.0, x_max_m: 4.0, y_min_m: 0.0, y_max_m: 3.0}
discretisation:
  dx_m: 0.02
  smoothing_length_ratio: 1.3
time:
  end_time_s: 0.7                    # t sqrt(2g/L) = 3.1
  cfl: 0.25
probes:
  - {kind: front_position, name: front}
  - {kind: pressure, name: bottom, x_m: 2.0, y_m: 0.02}    # one dx above the bottom, mid-tank
output:
  probe_interval_s: 0.005
  field_interval_s: 0.05
references:
  - column: front_x_m
    file: ../reference/dam_break_front_koshizuka_oka_1996.csv
    label: Koshizuka & Oka 1996 experiment
    time_scale_s: 0.22576           # t = T / sqrt(2 g / L), L = 1 m
    value_scale: 1.0                # x = Z L
    window_s: [0.1129, 0.5644]      # 0.5 <= t sqrt(2g/L) <= 2.5
