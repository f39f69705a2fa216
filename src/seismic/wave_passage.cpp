#include "railquake/seismic/wave_passage.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

#include "railquake/seismic/time_function.h"
#include "number_text.h"

namespace railquake {
namespace {

using seismic_detail::number_text;

// f(t - delay). The same f is evaluated at the same shifted time, so value and rate equal
// f's at t - delay bit for bit.
class Delayed final : public TimeFunction {
 public:
  Delayed(std::shared_ptr<const TimeFunction> f, double delay) : f_(std::move(f)), delay_(delay) {}
  double value(double t) const override { return f_->value(t - delay_); }
  double rate(double t) const override { return f_->rate(t - delay_); }
  std::string describe() const override {
    return "delayed by " + number_text(delay_) + " s: " + f_->describe();
  }

 private:
  std::shared_ptr<const TimeFunction> f_;
  double delay_;
};

}  // namespace

const char* to_string(WaveDirection d) {
  switch (d) {
    case WaveDirection::none: return "none";
    case WaveDirection::with_train: return "with_train";
    case WaveDirection::against_train: return "against_train";
  }
  return "unknown";
}

bool WavePassage::IsValid(std::string* error) const {
  const std::string problem = [&]() -> std::string {
    if (!std::isfinite(vs) || !(vs > 0.0))
      return "wave passage vs must be > 0 m/s and finite, got " + number_text(vs);
    if (!std::isfinite(incidence_deg) || incidence_deg < 0.0 || incidence_deg > 90.0)
      return "wave passage incidence_deg must be in [0, 90], got " + number_text(incidence_deg);
    if (direction != WaveDirection::none && direction != WaveDirection::with_train &&
        direction != WaveDirection::against_train)
      return "wave passage direction is not one of none, with_train, against_train (value " +
             std::to_string(static_cast<int>(direction)) + ")";
    return "";
  }();
  if (error != nullptr) *error = problem;
  return problem.empty();
}

double WavePassage::slowness() const {
  // Apparent speed along the line Vs / sin(phi) (model.md sec. 6, paper Eq. 8).
  return std::sin(incidence_deg * std::numbers::pi / 180.0) / vs;
}

std::vector<double> arrival_delays(const std::vector<double>& block_x, const WavePassage& w) {
  if (std::string e; !w.IsValid(&e)) throw std::invalid_argument(e);
  for (std::size_t i = 0; i < block_x.size(); ++i)
    if (!std::isfinite(block_x[i]))
      throw std::invalid_argument("arrival_delays: block_x[" + std::to_string(i) +
                                  "] is not finite (" + number_text(block_x[i]) + ")");
  std::vector<double> delays(block_x.size(), 0.0);
  if (block_x.empty() || w.direction == WaveDirection::none) return delays;
  const auto [lo, hi] = std::minmax_element(block_x.begin(), block_x.end());
  const double x_min = *lo, x_max = *hi, s = w.slowness();
  for (std::size_t i = 0; i < block_x.size(); ++i)
    delays[i] = w.direction == WaveDirection::with_train ? (block_x[i] - x_min) * s
                                                         : (x_max - block_x[i]) * s;
  return delays;
}

std::shared_ptr<const TimeFunction> make_delayed(std::shared_ptr<const TimeFunction> f,
                                                 double delay) {
  if (!f) throw std::invalid_argument("make_delayed: the time function is null");
  if (!std::isfinite(delay))
    throw std::invalid_argument("make_delayed: delay must be finite, got " + number_text(delay));
  return std::make_shared<Delayed>(std::move(f), delay);
}

}  // namespace railquake
