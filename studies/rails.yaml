# Rail beams against deck rails (issue 19, target 3): the quick study's four sub cases (8-11,
# units 64-95) and both L2 spectra, its PGA grid and search, for the derailment fragility,
# once on rails that follow the deck (the study default) and once on JIS 60 rail beams on
# discrete fasteners in a window that moves with the train (20 m of rail beyond the end
# wheels, 10 m steps; track/rail_track.h). Post-derailment is off in both (it follows the
# deck, so rail beams do not support it), so no deviation limit is searched.
#   railquake study run studies/rails.yaml --out studies/results/rails
study: fragility
name: rail beams against deck rails (model line, sub cases 8-11)
line: ../models/line_6300.csv
motions:
  - {name: spectrum_I, synthesis: ../models/motions/l2_spectrum_I_g2.yaml, seed: 1}
  - {name: spectrum_II, synthesis: ../models/motions/l2_spectrum_II_g2.yaml, seed: 1}
train: {cars: 8, speed_kmh: 270, direction: forward}
structure: {law: trilinear, yaw: true}
wave: {vs: 400, incidence_deg: 30, direction: with_train}
rails: {model: deck, transition_m: 3.4}
post_derailment: {enabled: false}
run: {lead_s: 2, tail_s: 3, integrator: ida, rtol: 1.0e-4, atol: 1.0e-7}
search: {method: bracketing, pga_min_gal: 300, pga_max_gal: 1500, step_gal: 200, deviation: false}
sub_cases: [8, 9, 10, 11]
fit: {bootstrap: 100, seed: 1, expected_running_cars: 3.674}
variants:
  - {name: deck}
  - {name: beam_window, rails: {model: beam, window_margin_m: 20, window_block_m: 10}}
