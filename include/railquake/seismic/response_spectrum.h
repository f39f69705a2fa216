// Elastic response spectrum of a ground motion: for each period T the linear oscillator
//   u'' + 2 zeta w u' + w^2 u = -a_g(t),  w = 2 pi / T,  from rest,
// is solved EXACTLY for the piecewise-linear a_g (the closed-form recurrence of Nigam and
// Jennings 1969), on sub-steps of each sample interval short enough that the peak between
// sub-steps is found to about 2 (2 pi / points_per_period)^4 / 384 relative (3e-6 at the
// default 40), and past the record's end for free vibration long enough to catch the last peak.
// PEER's published spectra read the same exact map only at the sub-step points, with 10
// sub-steps per period and no free vibration: they are below the true peak by up to about
// 2 % at short periods (measured on two records of shared/data). peer_spectrum_options()
// reproduces PEER's procedure (to 2e-6 on those records); the default is the exact peak.
//   SD = max |u|, PSV = w SD, PSA = w^2 SD (pseudo-spectral values, as PEER reports them).
#pragma once

#include <string>
#include <vector>

#include "railquake/seismic/ground_motion.h"

namespace railquake {

struct SpectrumOptions {
  double damping = 0.05;  // ratio of critical, in [0, 1)
  // Sub-steps: at least this many per oscillator period (and never longer than dt); the
  // peak between sub-steps is taken from the cubic Hermite interpolant of (u, u').
  int points_per_period = 40;  // >= 8
  // Take the peak between sub-steps from the cubic Hermite interpolant of (u, u'); false
  // reads |u| at the sub-step points only (PEER's way).
  bool interpolate_peak = true;
  // Free vibration after the record's end: this many periods (the peak of a lightly damped
  // oscillator can come after the shaking stops).
  double free_vibration_periods = 1.0;  // >= 0
  bool IsValid(std::string* error) const;
};

struct SpectrumPoint {
  double period = 0.0;  // s
  double sd = 0.0;      // m
  double psv = 0.0;     // m/s
  double psa = 0.0;     // m/s^2
};

// PEER's procedure: 10 points per period, no interpolation, no free vibration.
SpectrumOptions peer_spectrum_options(double damping = 0.05);

// periods > 0. std::invalid_argument on invalid options or periods.
std::vector<SpectrumPoint> response_spectrum(const GroundMotion& motion,
                                             const std::vector<double>& periods,
                                             const SpectrumOptions& options = {});

// n periods spaced evenly in log between t_min and t_max (inclusive).
std::vector<double> log_spaced_periods(double t_min, double t_max, int n);

// The exact one-step map of the oscillator over a step h for input linear in the step:
//   [u, v]_{n+1} = A [u, v]_n + B [a_n, a_{n+1}]   (row-major 2x2 each).
// Exposed for tests and for users who need the oscillator itself.
struct OscillatorStep {
  double a[4];
  double b[4];
};
OscillatorStep oscillator_step(double period, double damping, double h);

}  // namespace railquake
