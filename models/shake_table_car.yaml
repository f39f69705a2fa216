# One car on a shaken track: the default Shinkansen-type car (models/vehicle_shinkansen.yaml,
# the defaults of shared/design/parameters.md) running at 270 km/h [P] on rigid rails that
# are moved laterally as a whole, as a shake table would: a 1 Hz harmonic of 60 mm,
# 6 cycles, with a one-cycle cosine ramp up and down (so the rail velocity starts and ends
# at zero: no velocity jump at t = 0).
#
# Peak rail acceleration: (2 pi 1 Hz)^2 x 0.060 m = 2.37 m/s^2 (237 gal) [D]. 1 Hz lies
# between the car's lower-centre rolling mode (below about 0.7 Hz) and its upper-centre
# rolling mode (above about 1.3 Hz) [P]: which mode the response follows is what the
# derailment monitor reports (summary.json "train.derailment").
#
# The run starts from static equilibrium (static_start defaults to true with a train).
# t_end = 8 s: the 6 s of shaking and 2 s of free response after it.
name: shake table car
description: >
  One default car at 270 km/h on rails shaken laterally by a ramped 1 Hz, 60 mm harmonic
  (6 cycles, 1-cycle ramps); derailment monitor on all 8 wheels.

train:
  vehicle: vehicle_shinkansen.yaml   # relative to this file
  cars: 1
  speed_kmh: 270                     # [P] 75 m/s
  direction: forward
  rails:
    lateral: {ramped_harmonic: {amplitude: 0.060, frequency_hz: 1.0, cycles: 6, ramp_cycles: 1}}
  monitor:
    lateral_limit: 0.070             # [P] Japanese displacement-limit standard
    rise_limit: 0.030                # [P] flange height
    mode_window: 1.0                 # one period of the input
    stop_at_derailment: false

integrator:
  method: ida
  t_end: 8.0
  output_interval: 0.005
  ida:
    rtol: 1.0e-4
    max_order: 2
    error_test: displacements_only

outputs:
  interval: 0.01
  wheels: true                       # each wheel's lateral displacement and rise
