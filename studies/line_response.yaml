# Structure alone under L2 spectrum I and II at one PGA (paper Fig. 10, its structure rows):
# the whole model line (models/line_6300.csv) with wave passage in the train's direction.
#   railquake line-response studies/line_response.yaml --out out/line_response
study: line_response
name: model line under L2 spectrum I and II at 800 gal
line: ../models/line_6300.csv
motions:
  - {name: spectrum_I, synthesis: ../models/motions/l2_spectrum_I_g2.yaml, seed: 1, pga_gal: 800}
  - {name: spectrum_II, synthesis: ../models/motions/l2_spectrum_II_g2.yaml, seed: 1, pga_gal: 800}
structure: {law: trilinear, yaw: true}
wave: {vs: 400, incidence_deg: 30, direction: with_train}
ida: {rtol: 1.0e-4, atol: 1.0e-7}
