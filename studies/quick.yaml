# The main job (the README's first command): a reduced fragility study on the shipped model
# line, a few minutes on 2 cores: 4 sub cases (32 evaluation units, 1800-2600 m: the
# stretch of the paper's sub case 11), both L2 spectra, 300-1500 gal in 200 gal steps.
#   railquake study run studies/quick.yaml --out out/quick
# The model is studies/fragility.yaml's; only the sub cases and the PGA grid are fewer.
study: fragility
name: quick fragility study (model line, sub cases 8-11)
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
search: {method: bracketing, pga_min_gal: 300, pga_max_gal: 1500, step_gal: 200, deviation: true}
sub_cases: [8, 9, 10, 11]
fit: {bootstrap: 100, seed: 1, expected_running_cars: 3.674}
# One run written with its time series beside the store (out/quick/series/): car 1 of sub
# case 10 under spectrum I at 900 gal (the paper's Fig. 8 kind).
outputs: {series: [{motion: spectrum_I, sub_case: 10, pga_gal: 900, car: 1}]}
