# Running direction (paper Fig. 13): the fragility of the model line for a train running in
# +x (forward) and in -x (reverse). The wave passage keeps its direction on the ground (+x,
# the block at the smallest x hit first: wave_passage.h "with_train" names the +x wave), so
# the reverse train runs against the wave. Whole line, both spectra.
#   railquake study run studies/direction.yaml --out studies/results/direction
study: fragility
name: running direction (forward vs reverse), model line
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
  - {name: forward}
  - {name: reverse, train: {direction: reverse}}
