# Phase difference of the ground motion along the line (paper Fig. 14): none (every block
# moves together), positive (the wave travels with the train, +x) and negative (against
# it, -x), at Vs 400 m/s and 30 deg incidence. Whole line, both spectra.
#   railquake study run studies/phase.yaml --out studies/results/phase
study: fragility
name: phase difference (none, positive, negative), model line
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
variants:
  - {name: positive}
  - {name: none, wave: {direction: none}}
  - {name: negative, wave: {direction: against_train}}
