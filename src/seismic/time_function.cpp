#include "railquake/seismic/time_function.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace railquake {
namespace {

class Constant final : public TimeFunction {
 public:
  explicit Constant(double c) : c_(c) {}
  double value(double) const override { return c_; }
  double rate(double) const override { return 0.0; }
  std::string describe() const override { return "constant " + std::to_string(c_); }

 private:
  double c_;
};

class Harmonic final : public TimeFunction {
 public:
  Harmonic(double a, double f, double phase, double start)
      : a_(a), w_(2.0 * std::numbers::pi * f), phase_(phase), start_(start) {}
  double value(double t) const override {
    return t < start_ ? 0.0 : a_ * std::sin(w_ * (t - start_) + phase_);
  }
  double rate(double t) const override {
    return t < start_ ? 0.0 : a_ * w_ * std::cos(w_ * (t - start_) + phase_);
  }
  std::string describe() const override {
    std::ostringstream s;
    s << "harmonic amplitude " << a_ << " omega " << w_ << " phase " << phase_;
    return s.str();
  }

 private:
  double a_, w_, phase_, start_;
};

class RampedHarmonic final : public TimeFunction {
 public:
  RampedHarmonic(double a, double f, double cycles, double ramp)
      : a_(a), w_(2.0 * std::numbers::pi * f), T_(cycles / f), Tr_(ramp / f) {}
  double value(double t) const override {
    if (t <= 0.0 || t >= T_) return 0.0;
    return a_ * envelope(t) * std::sin(w_ * t);
  }
  double rate(double t) const override {
    if (t <= 0.0 || t >= T_) return 0.0;
    return a_ * (envelope_rate(t) * std::sin(w_ * t) + envelope(t) * w_ * std::cos(w_ * t));
  }
  std::string describe() const override {
    std::ostringstream s;
    s << "ramped harmonic amplitude " << a_ << " omega " << w_ << " duration " << T_;
    return s.str();
  }

 private:
  double envelope(double t) const {
    if (Tr_ > 0.0 && t < Tr_) return 0.5 * (1.0 - std::cos(std::numbers::pi * t / Tr_));
    if (Tr_ > 0.0 && t > T_ - Tr_) return 0.5 * (1.0 - std::cos(std::numbers::pi * (T_ - t) / Tr_));
    return 1.0;
  }
  double envelope_rate(double t) const {
    const double k = std::numbers::pi / Tr_;
    if (Tr_ > 0.0 && t < Tr_) return 0.5 * k * std::sin(k * t);
    if (Tr_ > 0.0 && t > T_ - Tr_) return -0.5 * k * std::sin(k * (T_ - t));
    return 0.0;
  }
  double a_, w_, T_, Tr_;
};

class Table final : public TimeFunction {
 public:
  Table(std::vector<double> t, std::vector<double> v) : t_(std::move(t)), v_(std::move(v)) {}
  double value(double t) const override {
    if (t <= t_.front()) return v_.front();
    if (t >= t_.back()) return v_.back();
    const std::size_t i = segment(t);
    const double s = (t - t_[i]) / (t_[i + 1] - t_[i]);
    return v_[i] + s * (v_[i + 1] - v_[i]);
  }
  double rate(double t) const override {
    if (t < t_.front() || t >= t_.back()) return 0.0;
    const std::size_t i = segment(t);
    return (v_[i + 1] - v_[i]) / (t_[i + 1] - t_[i]);
  }
  std::string describe() const override {
    return "table of " + std::to_string(t_.size()) + " points";
  }

 private:
  std::size_t segment(double t) const {
    auto it = std::upper_bound(t_.begin(), t_.end(), t);
    return static_cast<std::size_t>(it - t_.begin()) - 1;
  }
  std::vector<double> t_, v_;
};

}  // namespace

std::shared_ptr<const TimeFunction> make_constant(double c) {
  if (!std::isfinite(c)) throw std::invalid_argument("constant must be finite");
  return std::make_shared<Constant>(c);
}

std::shared_ptr<const TimeFunction> make_harmonic(double amplitude, double frequency_hz,
                                                  double phase, double start) {
  if (!std::isfinite(amplitude) || !std::isfinite(frequency_hz) || !std::isfinite(phase) ||
      !std::isfinite(start))
    throw std::invalid_argument("harmonic parameters must be finite");
  if (frequency_hz < 0.0) throw std::invalid_argument("harmonic frequency_hz must be >= 0");
  return std::make_shared<Harmonic>(amplitude, frequency_hz, phase, start);
}

std::shared_ptr<const TimeFunction> make_ramped_harmonic(double amplitude, double frequency_hz,
                                                         double cycles, double ramp_cycles) {
  if (!std::isfinite(amplitude)) throw std::invalid_argument("ramped harmonic amplitude must be finite");
  if (!(frequency_hz > 0.0) || !std::isfinite(frequency_hz))
    throw std::invalid_argument("ramped harmonic frequency_hz must be > 0");
  if (!(ramp_cycles >= 0.0) || !std::isfinite(ramp_cycles))
    throw std::invalid_argument("ramped harmonic ramp_cycles must be >= 0");
  if (!(cycles > 2.0 * ramp_cycles) || !std::isfinite(cycles))
    throw std::invalid_argument("ramped harmonic cycles must exceed 2 ramp_cycles");
  return std::make_shared<RampedHarmonic>(amplitude, frequency_hz, cycles, ramp_cycles);
}

std::shared_ptr<const TimeFunction> make_table(std::vector<double> times,
                                               std::vector<double> values) {
  if (times.size() != values.size())
    throw std::invalid_argument("table times and values must have the same length");
  if (times.size() < 2) throw std::invalid_argument("table needs at least 2 points");
  for (std::size_t i = 0; i < times.size(); ++i) {
    if (!std::isfinite(times[i]) || !std::isfinite(values[i]))
      throw std::invalid_argument("table entries must be finite");
    if (i > 0 && !(times[i] > times[i - 1]))
      throw std::invalid_argument("table times must be strictly increasing");
  }
  return std::make_shared<Table>(std::move(times), std::move(values));
}

}  // namespace railquake
