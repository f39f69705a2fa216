# Seismic risk of the model line: the hazard curve times the fragility curves of the
# fragility study (studies/fragility.yaml), as an event tree per motion: safe, derailment
# without deviation, deviation; their annual frequencies and probabilities, the expected
# damaged cars per year (line totals and per 25 m evaluation unit) and the expected loss.
#   railquake risk studies/risk.yaml --out studies/results/risk
# The hazard is ILLUSTRATIVE (models/hazard/example_hazard.csv: a made-up power law, not a
# site's hazard), so the numbers show the method, not the risk of a real line.
risk: line
hazard: ../models/hazard/example_hazard.csv
fragility: results/fragility/fragility.json       # joint (non-crossing) fits where both exist
units: results/fragility/fragility_units.csv      # PGA_L per unit: per-unit risk
expected_running_cars: 3.674                      # parameters.md "Operation"
existing_probability: 0.0148                      # per 25 m unit, parameters.md "Operation"
costs: {derailment: 1.0, deviation: 10.0}         # per damaged car, relative units (illustrative)
extrapolate: true                                 # the end segments' power laws beyond 50-3000 gal
