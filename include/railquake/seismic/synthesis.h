// Spectrum-compatible accelerograms (model.md section 6): the standard's L2 waves cannot be
// shipped, so railquake makes waves that match a target 5 % acceleration response spectrum.
//
// Method, in two stages:
// Stage 1 (SIMQKE, Gasparini and Vanmarcke 1976): a stationary signal
//   s(t) = sum_k A_k cos(2 pi f_k t + phi_k) on the FFT frequencies f_k = k / (N dt), with
//   phases phi_k uniform in [0, 2 pi) from the seed (mt19937_64, the top 53 bits of one draw
//   per frequency: the same on every platform) and initial amplitudes from the target by the
//   white-noise relation of the oscillator's variance, G(w) = 4 zeta Sa(w)^2 / (pi w r^2);
//   a(t) = E(t) s(t) with the Jennings-type envelope E; baseline correction; then each A_k
//   is multiplied by target / computed at its period (interpolated in log period), for
//   fourier_iterations rounds. On its own this stalls at 15-40 % on a short record
//   (spectrum II: its strong motion is 10 s), so:
// Stage 2 (time-domain wavelets: Lilhanand and Tseng 1988, Abrahamson 1992's RspMatch, the
//   tapered cosine of Al Atik and Abrahamson 2010 times E): each round takes the control
//   periods off by more than half the match tolerance, worst first and a factor >= 1.15
//   apart, puts one wavelet at each so that its oscillator's response peaks where the
//   current peak is, and fits their amplitudes to the wanted change at every control period
//   in least squares (C b = du, C_ij = oscillator i's response at its peak time to wavelet j;
//   periods already within the match tolerance weigh 0.3), then corrects the baseline.
// It stops when every control period in the band is within match_tolerance, or after
// max_iterations in all; it returns the best wave met (the smallest max deviation in the
// band), baseline-corrected, with how far it is from the target.
// Measured (benchmarks/results/motion.csv, tests/slow/synthesis_l2_test.cpp): spectrum II,
// seeds 1-4: 0.047-0.086 at the 200 control periods, 0.04-0.08 at PEER's 69 periods in
// 0.1-5 s; on a 400-point grid in the band up to 12 % (the spectrum of a 10 s strong motion
// is rough between control periods 3 % apart).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "railquake/seismic/ground_motion.h"
#include "railquake/seismic/motion_processing.h"
#include "railquake/seismic/response_spectrum.h"

namespace railquake {

// A target pseudo-acceleration spectrum as a table, interpolated linearly in log-log (so a
// power law between two points is exact); below the first period it is held at its first
// value (Sa -> PGA as T -> 0), beyond the last it continues the last segment's power law.
struct TargetSpectrum {
  std::string name;
  double damping = 0.05;
  std::vector<double> periods;  // s, > 0, strictly increasing, >= 2 points
  std::vector<double> sa;       // m/s^2, > 0
  bool IsValid(std::string* error) const;
  double value(double period) const;
};

// E(t) = 0 for t < t0; ((t - t0) / (tb - t0))^2 rising to 1 at tb; 1 until tc;
// exp(-decay (t - tc)) after (Jennings, Housner and Tsai 1968 shape; parameters.md).
struct Envelope {
  double t0 = 0.0, tb = 0.0, tc = 0.0;
  double decay = 0.0;  // 1/s, > 0
  bool IsValid(std::string* error) const;  // 0 <= t0 < tb <= tc
  double value(double t) const;
};

struct SynthesisOptions {
  double duration = 0.0;  // s; N = round(duration / dt) samples
  double dt = 0.01;       // s
  Envelope envelope;
  std::uint64_t seed = 1;
  // The band where the match is required and checked, and its tolerance (relative).
  double band_min = 0.1, band_max = 5.0;  // s
  double tolerance = 0.10;
  // The iteration aims at match_tolerance on the control periods, tighter than `tolerance`
  // so that the spectrum between control periods stays inside it.
  double match_tolerance = 0.05;
  int control_points = 200;  // log-spaced control periods over [control_min, control_max]
  double control_min = 0.02, control_max = 10.0;  // s, wider than the band (edges converge)
  int fourier_iterations = 8;  // stage 1 (Fourier amplitudes), then wavelets up to the cap
  int max_iterations = 100;     // all iterations together
  double peak_factor = 2.5;  // r of step 1 (only the start; the iteration corrects the level)
  BaselineOptions baseline;
  SpectrumOptions spectrum;  // damping: the target's is used
  bool IsValid(std::string* error) const;  // also band inside the control range, control_min >= 2 dt (Nyquist)
};

struct SynthesisResult {
  GroundMotion motion;          // m/s^2, format "synthetic", processing says how it was made
  int iterations = 0;
  bool converged = false;       // max_deviation <= tolerance
  double max_deviation = 0.0;   // max |Sa / target - 1| over the control periods in the band
  double worst_period = 0.0;    // where
  std::vector<SpectrumPoint> spectrum;  // of the result at the control periods
  std::vector<double> target;           // target at the control periods (m/s^2)
};

// std::invalid_argument on invalid target or options.
SynthesisResult synthesise(const TargetSpectrum& target, const SynthesisOptions& options);

}  // namespace railquake
