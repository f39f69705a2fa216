# One coupled sub case of the model line (study/coupled_run.h): sub case 11 of the
# fragility study's plan (evaluation units 88-95; units of the car length, 25 m), 8 cars
# at 270 km/h, rails following the deck, the L2 spectrum II wave
# (models/motions/l2_spectrum_II_g2.yaml, seed 1) scaled to 300 gal, 10 s of strong
# motion (5 s either side of the dominance time). The structure alone is integrated from
# t = 0 to the window's start when the problem is opened (t0 is that time); the train
# starts in its static equilibrium on the moved deck. At 300 gal the flanges touch, no car
# derails. The same problem as bench_integrators --problem coupled.
# What makes it hard: about 500 DOFs (8 cars of 31, the viaduct blocks on tri-linear
# supports with history), 64 profile contacts, and the structure's slow modes beside the
# wheels' stiff contact (stiffness ratio about 1e6).
problem: coupled_sub_case
name: coupled_sub_case
description: >
  Sub case 11 of the model line: 8 cars at 270 km/h over units 88-95 during the L2
  spectrum II wave (seed 1) at 300 gal, 10 s around the dominance time.
line: ../../../models/line_6300.csv
motion: {synthesis: ../../../models/motions/l2_spectrum_II_g2.yaml, seed: 1, pga_gal: 300}
sub_case: 11
cars: 8
speed_kmh: 270
lead_time: 5
tail_time: 5
integrator:
  method: ida
  output_interval: 0.01
  ida: {rtol: 1.0e-4, atol: 1.0e-7, max_order: 2, max_steps: 3000000}
  newmark: {step: 2.0e-4, max_halvings: 6}
