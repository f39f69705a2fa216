#include "railquake/track/rail_input.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace railquake {
namespace {

class Sine final : public LineFunction {
 public:
  Sine(double a, double wl, double ph) : a_(a), k_(2.0 * std::numbers::pi / wl), ph_(ph) {}
  double value(double x) const override { return a_ * std::sin(k_ * x + ph_); }
  double slope(double x) const override { return a_ * k_ * std::cos(k_ * x + ph_); }

 private:
  double a_, k_, ph_;
};

class Table final : public LineFunction {
 public:
  Table(std::vector<double> x, std::vector<double> v) : x_(std::move(x)), v_(std::move(v)) {}
  double value(double x) const override {
    if (x <= x_.front() || x >= x_.back()) return 0.0;
    const std::size_t i = segment(x);
    return v_[i] + (x - x_[i]) / (x_[i + 1] - x_[i]) * (v_[i + 1] - v_[i]);
  }
  double slope(double x) const override {
    if (x <= x_.front() || x >= x_.back()) return 0.0;
    const std::size_t i = segment(x);
    return (v_[i + 1] - v_[i]) / (x_[i + 1] - x_[i]);
  }

 private:
  std::size_t segment(double x) const {
    return static_cast<std::size_t>(std::upper_bound(x_.begin(), x_.end(), x) - x_.begin()) - 1;
  }
  std::vector<double> x_, v_;
};

double eval(const std::shared_ptr<const TimeFunction>& f, double t) { return f ? f->value(t) : 0.0; }
double rate(const std::shared_ptr<const TimeFunction>& f, double t) { return f ? f->rate(t) : 0.0; }

}  // namespace

std::shared_ptr<const LineFunction> make_sine_irregularity(double amplitude, double wavelength,
                                                           double phase) {
  if (!std::isfinite(amplitude) || !std::isfinite(phase))
    throw std::invalid_argument("irregularity amplitude and phase must be finite");
  if (!(wavelength > 0.0) || !std::isfinite(wavelength))
    throw std::invalid_argument("irregularity wavelength must be > 0");
  return std::make_shared<Sine>(amplitude, wavelength, phase);
}

std::shared_ptr<const LineFunction> make_table_irregularity(std::vector<double> x,
                                                            std::vector<double> value) {
  if (x.size() != value.size() || x.size() < 2)
    throw std::invalid_argument("irregularity table needs >= 2 points and equal lengths");
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(value[i]))
      throw std::invalid_argument("irregularity table entries must be finite");
    if (i > 0 && !(x[i] > x[i - 1]))
      throw std::invalid_argument("irregularity table x must be strictly increasing");
  }
  return std::make_shared<Table>(std::move(x), std::move(value));
}

RailPointMotion PrescribedRails::motion(RailSide side, double x, double t, double dx_dt) const {
  RailPointMotion m;
  m.y = eval(spec_.lateral, t);
  m.vy = rate(spec_.lateral, t);
  m.z = eval(spec_.vertical, t);
  m.vz = rate(spec_.vertical, t);
  const auto& ey = side == RailSide::left ? spec_.alignment_left : spec_.alignment_right;
  const auto& ez = side == RailSide::left ? spec_.level_left : spec_.level_right;
  if (ey) {
    m.y += ey->value(x);
    m.vy += ey->slope(x) * dx_dt;
  }
  if (ez) {
    m.z += ez->value(x);
    m.vz += ez->slope(x) * dx_dt;
  }
  return m;
}

}  // namespace railquake
