# One car rocking to derailment: the default car at 270 km/h on rails shaken laterally by a
# 1.0 Hz harmonic of 130 mm (10 cycles, 2-cycle ramps), above the car's limit amplitude at
# 1 Hz (114.5 mm, lower-centre rolling, mechanism rocking: studies/results/shake_table.csv).
# The body rolls about its lower centre (up to 0.16 rad), the wheels of one side lift off
# by up to 118 mm, the car rocks on the other side's flanges, lands, and after several
# such cycles a wheel's lateral displacement relative to its rail passes 70 mm at 6.98 s
# (`railquake run`: criterion lateral, mode lower_centre_rolling, mechanism rocking, IDA
# rtol 1e-4). The run continues one more second past the derailment (stop_at_derailment
# false), the wheel off its rail.
# What makes it hard: large roll, wheels lifting off and landing (contact loss and impact),
# a flange riding over the rail head; the step size falls by orders of magnitude there.
name: car_derailment
description: >
  One car at 270 km/h, rails shaken 1.0 Hz / 130 mm: lower-centre rolling, a wheel climbs
  over its rail; the run continues past the derailment.
train:
  vehicle: ../../../models/vehicle_shinkansen.yaml
  cars: 1
  speed_kmh: 270
  rails:
    lateral: {ramped_harmonic: {amplitude: 0.130, frequency_hz: 1.0, cycles: 10, ramp_cycles: 2}}
  monitor: {stop_at_derailment: false}
integrator:
  method: ida
  t_end: 8.0
  output_interval: 0.002
  ida: {rtol: 1.0e-4, atol: 1.0e-7, max_order: 2, error_test: displacements_only, min_step: 1.0e-10, max_steps: 3000000}
  newmark: {step: 2.0e-4, max_halvings: 6}
outputs:
  interval: 0.002
  wheels: true
