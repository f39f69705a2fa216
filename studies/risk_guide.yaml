# How the guide device changes the risk: the hazard (ILLUSTRATIVE: models/hazard/
# example_hazard.csv is a made-up power law, not a site's hazard) times the fragility of each
# guide variant of studies/guide_height.yaml (run it first, into studies/results/guide_height).
#   railquake risk studies/risk_guide.yaml --out studies/results/risk_guide
risk: line
hazard: ../models/hazard/example_hazard.csv
fragility: results/guide_height/fragility.json
units: results/guide_height/fragility_units.csv
expected_running_cars: 3.674
existing_probability: 0.0148
costs: {derailment: 1.0, deviation: 10.0}
extrapolate: true
