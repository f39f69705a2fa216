# The paper's main result (Fig. 11 and 12): PGA_L of derailment and deviation per 25 m
# evaluation unit along the whole model line, and the fragility curves, for L2 spectrum I
# and II (surface ground G2, synthesised waves, seed 1).
#   railquake fragility studies/fragility.yaml --out studies/results/fragility
# The coupled window starts 2 s before the dominance time (tests/coupled_run_test.cpp: 2 s
# and 4 s agree within 0.4 mm of wheel lateral displacement) and ends 3 s after it. The PGA
# grid is 100-1500 gal in 100 gal steps (the bracketing search needs about 16 runs per sub
# case and motion at this step; 50 gal steps cost about 25 % more runs).
study: fragility
name: model line, 8-car train at 270 km/h, L2 spectrum I and II
line: ../models/line_6300.csv
motions:
  - {name: spectrum_I, synthesis: ../models/motions/l2_spectrum_I_g2.yaml, seed: 1}
  - {name: spectrum_II, synthesis: ../models/motions/l2_spectrum_II_g2.yaml, seed: 1}
train: {cars: 8, speed_kmh: 270, direction: forward}
structure: {law: trilinear, yaw: true}
wave: {vs: 400, incidence_deg: 30, direction: with_train}
rails: {model: deck, transition_m: 3.4}
post_derailment: {enabled: true, guide: external, guide_height_mm: 235, surface: flat, surface_stiffness_kn_mm: 150}
run: {lead_s: 2, tail_s: 3, integrator: ida, rtol: 1.0e-4, atol: 1.0e-7}
search: {method: bracketing, pga_min_gal: 100, pga_max_gal: 1500, step_gal: 100, deviation: true}
fit: {bootstrap: 200, seed: 1, expected_running_cars: 3.674}
