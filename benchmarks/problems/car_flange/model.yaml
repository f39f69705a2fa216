# One car on track shaken in the flange regime: the default Shinkansen-type car
# (models/vehicle_shinkansen.yaml) at 270 km/h on rigid rails moved laterally as a whole by
# a 1.5 Hz harmonic of 60 mm, 10 cycles with 2-cycle cosine ramps, then 1 s of free
# response (7.67 s). Peak rail acceleration (2 pi 1.5)^2 0.060 = 5.33 m/s^2. The flanges
# touch the rail every half cycle (wheel lateral displacement up to about 40 mm), no wheel
# derails (the limit amplitude at 1.5 Hz is 117 mm: studies/results/shake_table.csv).
# What makes it hard: 8 profile contacts switching between tread and flange, creep forces
# saturating, stoppers and damper knees (hundreds of root functions), 31 DOFs plus internal
# variables. The same problem as bench_integrators --problem car.
name: car_flange
description: >
  One car at 270 km/h, rails shaken laterally 1.5 Hz / 60 mm (10 cycles, 2-cycle ramps) and
  1 s after: flange contacts every half cycle, no derailment.
train:
  vehicle: ../../../models/vehicle_shinkansen.yaml
  cars: 1
  speed_kmh: 270
  rails:
    lateral: {ramped_harmonic: {amplitude: 0.060, frequency_hz: 1.5, cycles: 10, ramp_cycles: 2}}
integrator:
  method: ida
  t_end: 7.67
  output_interval: 0.002
  ida: {rtol: 1.0e-4, atol: 1.0e-7, max_order: 2, error_test: displacements_only, max_steps: 3000000}
  newmark: {step: 2.0e-4, max_halvings: 6}
outputs:
  interval: 0.002
  wheels: true
