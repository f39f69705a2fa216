// Processing of a ground motion: baseline correction, band-pass filtering, scaling,
// resampling, and the intensity measures (PGA, PGV, PGD, Arias intensity, 5-95 % duration).
// Every function returns a new motion and appends one line saying what it did to
// GroundMotion::processing; none changes its argument.
#pragma once

#include <string>

#include "railquake/seismic/ground_motion.h"

namespace railquake {

// Polynomial baseline correction (the displacement-fit method, e.g. Boore 2005, with end
// conditions): the displacement u(t) of the record (integrate()) is fitted in least
// squares by p(t) = sum_{k=2..degree} c_k (t/T)^k (T = duration; no constant or linear term,
// so the motion still starts from rest) subject to p(T) = u(T) and p'(T) = v(T); the
// corrected acceleration is a - p''. The corrected record's velocity and displacement then
// end at zero up to the integration of p'' between samples (O(dt^2) of p'''' ).
struct BaselineOptions {
  int degree = 6;             // 3..10 (degree 3 has two free coefficients and two constraints)
  bool remove_mean = true;    // subtract the mean of the whole record first (NIED's practice)
  // Empty when valid, else what is wrong (names the option).
  bool IsValid(std::string* error) const;
};
GroundMotion baseline_correct(const GroundMotion& motion, const BaselineOptions& options = {});

// Zero-phase Butterworth filter: `order` poles per edge (bilinear transform with
// pre-warping), run forward then backward (so the amplitude response is the square of
// the analogue prototype's, |H|^2 = 1 / (1 + (f/f_high)^(2 order)) per edge, and the phase
// is zero). Zero-padded at both ends by `padding` seconds (default: 1.5 order / low_hz, or
// 1.5 order / high_hz without a high-pass) and cut back to the record's length.
struct BandPassOptions {
  double low_hz = 0.0;   // high-pass corner; 0 = none
  double high_hz = 0.0;  // low-pass corner; 0 = none; < the Nyquist frequency
  int order = 4;         // 1..8
  double padding = -1.0; // s; < 0 = the default above
  bool IsValid(std::string* error) const;  // needs at least one corner, low < high when both
};
GroundMotion band_pass(const GroundMotion& motion, const BandPassOptions& options);

// Multiplied so that max |a| = pga (m/s^2, > 0). std::invalid_argument for a zero record.
GroundMotion scale_to_pga(const GroundMotion& motion, double pga);
GroundMotion scale(const GroundMotion& motion, double factor);

// Resampled at a finer step dt_new <= dt by evaluating the piecewise-linear acceleration
// (the record's own model, so nothing is added or lost); the last sample is at or before
// the original end. std::invalid_argument for dt_new > dt or dt_new <= 0.
GroundMotion resample(const GroundMotion& motion, double dt_new);

struct IntensityMeasures {
  double pga = 0.0;       // m/s^2, max |a| over the samples
  double pga_time = 0.0;  // s
  double pgv = 0.0;       // m/s, max |v| (integrate())
  double pgd = 0.0;       // m, max |u|
  double arias = 0.0;     // m/s, pi / (2 g) * integral of a^2 dt (exact for linear pieces)
  double t05 = 0.0;       // s, time at 5 % of the Arias intensity (interpolated)
  double t95 = 0.0;       // s, at 95 %
  double d5_95() const { return t95 - t05; }
};
IntensityMeasures intensity_measures(const GroundMotion& motion);

}  // namespace railquake
