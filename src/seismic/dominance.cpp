#include "railquake/seismic/dominance.h"

#include <cmath>
#include <cstddef>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "railquake/seismic/motion_processing.h"
#include "number_text.h"

namespace railquake {
namespace {

using seismic_detail::number_text;

}  // namespace

bool DominanceOptions::IsValid(std::string* error) const {
  const std::string problem = [&]() -> std::string {
    if (!std::isfinite(low_hz) || low_hz < 0.0)
      return "dominance low_hz must be >= 0 (0 = no high-pass), got " + number_text(low_hz);
    if (!std::isfinite(high_hz) || !(high_hz > low_hz))
      return "dominance high_hz must be finite and above low_hz (" + number_text(low_hz) + "), got " +
             number_text(high_hz);
    if (order < 1 || order > 8) return "dominance order must be in 1..8, got " + std::to_string(order);
    if (!std::isfinite(window) || !(window > 0.0))
      return "dominance window must be > 0 s and finite, got " + number_text(window);
    return "";
  }();
  if (error != nullptr) *error = problem;
  return problem.empty();
}

DominanceResult dominance_time(const GroundMotion& motion, const DominanceOptions& options) {
  if (std::string e; !options.IsValid(&e)) throw std::invalid_argument(e);
  motion.check();
  const double T = motion.duration();
  // The window may equal the duration up to round-off in how the user wrote it.
  if (options.window > T * (1.0 + 1e-12))
    throw std::invalid_argument("dominance window (" + number_text(options.window) +
                                " s) must not exceed the record's duration (" + number_text(T) + " s)");
  const double nyquist = 0.5 / motion.dt;
  if (!(options.high_hz < nyquist))
    throw std::invalid_argument("dominance high_hz (" + number_text(options.high_hz) +
                                ") must be below the Nyquist frequency " + number_text(nyquist) + " Hz");

  BandPassOptions bp;
  bp.low_hz = options.low_hz;
  bp.high_hz = options.high_hz;
  bp.order = options.order;
  const GroundMotion filtered = band_pass(motion, bp);
  const std::vector<double>& a = filtered.acceleration;
  const std::size_t n = a.size();
  const double dt = motion.dt;

  // Prefix sums of the exact per-interval integrals of a_bp^2 (piecewise-linear model):
  // any window's energy is a difference of two, so the sliding maximum is O(n).
  std::vector<double> cumulative(n, 0.0);
  for (std::size_t i = 0; i + 1 < n; ++i)
    cumulative[i + 1] = cumulative[i] + dt / 3.0 * (a[i] * a[i] + a[i] * a[i + 1] + a[i + 1] * a[i + 1]);
  const double total = cumulative.back();
  if (!(total > 0.0))
    throw std::invalid_argument("dominance: the record '" + motion.name + "' has no energy in " +
                                number_text(options.low_hz) + "-" + number_text(options.high_hz) + " Hz");

  // Window of m intervals (the nearest whole number of samples to `window`, at least 1).
  auto m = static_cast<std::size_t>(std::llround(options.window / dt));
  if (m < 1) m = 1;
  if (m > n - 1) m = n - 1;
  std::size_t best = 0;
  double best_energy = -1.0;
  for (std::size_t i = 0; i + m < n; ++i) {
    const double e = cumulative[i + m] - cumulative[i];
    if (e > best_energy) {  // first maximum on ties
      best_energy = e;
      best = i;
    }
  }

  DominanceResult r;
  r.window_start = motion.time(best);
  r.window_end = motion.time(best + m);
  r.time = 0.5 * (r.window_start + r.window_end);
  r.energy_share = best_energy / total;
  return r;
}

}  // namespace railquake
