# Fryba's moving-force beam (Fryba, Vibration of Solids and Structures under Moving Loads,
# 3rd ed., sec. 1.3): a simply supported Euler-Bernoulli beam crossed by a constant force at
# constant speed, from rest, the force entering at x = 0 at t = 0. The JIS 60 rail section
# (EI = 6.3654e6 N m^2, mu = 60.8 kg/m), undamped, span L = 25 m in 40 elements, P = 56.4 kN,
# speed parameter a = omega / omega_1 = 0.5 (omega_1 = (pi / L)^2 sqrt(EI / mu) = 5.1095 rad/s,
# c = a omega_1 L / pi = 20.330 m/s), over the whole crossing t = L / c = 1.22970 s.
# The same problem as benchmarks/bench_work_precision.cpp; Fryba's series (eq. 1.30) is its
# closed form at midspan (node 20: DOF beam.w20).
name: fryba
description: >
  Simply supported 25 m JIS 60 beam (40 elements, 82 DOFs) crossed by 56.4 kN at 20.33 m/s
  (speed parameter 0.5), undamped, over the crossing.
components:
  - type: beam_line
    name: beam
    element_length: 0.625
    elements: 40
    EI: 6.3654e6
    mass_per_length: 60.8
    pinned_nodes: [0, 40]
  - type: moving_force
    beam: beam
    x0: 0
    speed: 20.33016618079591
    force: 56400
    window_elements: 41          # the whole beam: the pattern never changes
integrator:
  method: ida
  t_end: 1.22969973672007
  output_interval: 0.0019214058386251095   # T_1 / 640
  ida: {rtol: 1.0e-6, atol: 1.0e-9, max_order: 2}
  newmark: {step: 0.0019214058386251095}
outputs:
  dofs: [beam.w10, beam.w20, beam.w30]
