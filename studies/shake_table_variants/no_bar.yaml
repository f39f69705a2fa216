# Shake-table study (issues 3, 15): one default car on track shaken laterally, per frequency
# the smallest amplitude at which the car derails (a wheel's lateral displacement relative
# to its rail over 70 mm, a wheel climbing over its rail, or the car overturning): a sweep
# of 8 amplitudes, then bisection to 1 mm in the lowest derailing bracket; standing and at 270 km/h.
# Run:  ./build/release/railquake shake-table studies/shake_table_variants/no_bar.yaml --out out/shake_table_no_bar --jobs 2
# The default shake-table study (studies/shake_table.yaml) on a variant car: no_bar.
study: shake_table
name: shake_table_no_bar
description: >
  Full-scale shake-table check of the vehicle model: limit amplitude and derailment mode
  against frequency, 0.5-3.0 Hz.
vehicle: ../../models/variants/vehicle_no_bar.yaml
speeds_kmh: [0, 270]
frequencies_hz: {from: 0.5, to: 3.0, step: 0.25}
input:
  cycles: 10          # ramps included: 2 up, 6 at full amplitude, 2 down
  ramp_cycles: 2
  settle_time: 1.0    # watched after the shaking stops [s]
search:
  amplitude_min: 0.0
  amplitude_max: 0.30 # [m]; beyond, the table's acceleration is far above any design motion
  resolution: 0.001   # [m]
  sweep_points: 8     # amplitudes 0, 43, ..., 300 mm first; bisection in the lowest derailing bracket
ida:
  rtol: 1.0e-4        # maxima within 0.1 % of rtol 1e-6 (tests/slow/vehicle_integrators_test.cpp)
  atol: 1.0e-7
  max_order: 2
  error_test: displacements_only
  event_location: false  # 11x faster on trains at equal maxima (benchmarks/bench_train.cpp)
  min_step: 1.0e-10   # a case that needs smaller steps fails with its reason
  max_steps: 400000
monitor:
  lateral_limit: 0.070
  rise_limit: 0.030
  mode_window: 1.0
