# L2 design motion, spectrum II (inland active fault: short, pulse-like), surface ground G2.
# The standard's own waves cannot be shipped: this is railquake's piecewise fit of their 5 %
# acceleration response spectrum (design/parameters.md, "Ground motion", tag [D]; good to about
# 10-15 %, not the standard's formula). Log-log interpolation between the points makes each
# segment the power law of parameters.md: ramp from the PGA at 0.02 s to the plateau at
# 0.28 s, plateau to 0.58 s, Sa ~ 1/T to 4 s, Sa ~ 1/T^2 beyond (the last segment
# continues past 10 s).
#   railquake motion synth models/motions/l2_spectrum_II_g2.yaml --seed 1 --out out/wave.csv
name: L2 spectrum II, G2 (railquake fit)
description: >-
  Target for spectrum-compatible synthesis; strong motion (5-95 % Arias) of the standard
  wave about 10 s (10.5-20 s).
standard_pga_gal: 1029
target:
  damping: 0.05
  unit: gal
  periods: [0.02, 0.28, 0.58, 4, 10.0]
  sa: [1029, 2597, 2597, 376.6, 60.25]
record:
  duration: 40.96
  dt: 0.01
# Jennings-type: ((t - t0) / (tb - t0))^2 rising, 1 until tc, exp(-decay (t - tc)) after.
envelope: {t0: 8.0, tb: 10.5, tc: 12.5, decay: 0.2}
matching:
  band: [0.1, 5.0]
  tolerance: 0.10
