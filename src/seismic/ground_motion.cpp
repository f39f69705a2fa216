#include "railquake/seismic/ground_motion.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "railquake/seismic/time_function.h"

namespace railquake {

double metres_per_second2(AccelerationUnit unit) {
  switch (unit) {
    case AccelerationUnit::g: return kStandardGravity;
    case AccelerationUnit::gal: return 0.01;
    case AccelerationUnit::m_per_s2: return 1.0;
  }
  return 1.0;
}

const char* to_string(AccelerationUnit unit) {
  switch (unit) {
    case AccelerationUnit::g: return "g";
    case AccelerationUnit::gal: return "gal";
    case AccelerationUnit::m_per_s2: return "m/s2";
  }
  return "?";
}

std::optional<AccelerationUnit> parse_acceleration_unit(std::string_view text) {
  std::string s;
  for (char c : text) {
    if (!std::isspace(static_cast<unsigned char>(c)))
      s += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  if (s == "g") return AccelerationUnit::g;
  if (s == "gal" || s == "cm/s2" || s == "cm/s^2" || s == "cm/s/s" || s == "cm/sec2" ||
      s == "cm/sec/sec")
    return AccelerationUnit::gal;
  if (s == "m/s2" || s == "m/s^2" || s == "m/s/s" || s == "mps2") return AccelerationUnit::m_per_s2;
  return std::nullopt;
}

void GroundMotion::check() const {
  if (!(dt > 0.0) || !std::isfinite(dt)) {
    throw std::invalid_argument("ground motion '" + name + "': dt must be finite and > 0, got " +
                                std::to_string(dt));
  }
  if (acceleration.size() < 2) {
    throw std::invalid_argument("ground motion '" + name + "' needs at least 2 samples, has " +
                                std::to_string(acceleration.size()));
  }
  for (std::size_t i = 0; i < acceleration.size(); ++i) {
    if (!std::isfinite(acceleration[i])) {
      throw std::invalid_argument("ground motion '" + name + "': sample " + std::to_string(i) +
                                  " is not finite");
    }
  }
}

MotionIntegrals integrate(const GroundMotion& motion) {
  motion.check();
  const std::vector<double>& a = motion.acceleration;
  const double h = motion.dt;
  MotionIntegrals out;
  out.velocity.assign(a.size(), 0.0);
  out.displacement.assign(a.size(), 0.0);
  for (std::size_t i = 0; i + 1 < a.size(); ++i) {
    const double v = out.velocity[i];
    out.velocity[i + 1] = v + 0.5 * h * (a[i] + a[i + 1]);
    out.displacement[i + 1] = out.displacement[i] + h * v + h * h * (2.0 * a[i] + a[i + 1]) / 6.0;
  }
  return out;
}

const char* to_string(MotionQuantity q) {
  switch (q) {
    case MotionQuantity::acceleration: return "acceleration";
    case MotionQuantity::velocity: return "velocity";
    case MotionQuantity::displacement: return "displacement";
  }
  return "?";
}

namespace {

// The piecewise-linear acceleration and its exact integrals; on [t_i, t_i + s]:
//   a = a_i + m s, v = v_i + a_i s + m s^2 / 2, u = u_i + v_i s + a_i s^2 / 2 + m s^3 / 6.
class MotionFunction final : public TimeFunction {
 public:
  MotionFunction(const GroundMotion& motion, MotionQuantity quantity, double scale)
      : name_(motion.name), quantity_(quantity), scale_(scale), dt_(motion.dt),
        a_(motion.acceleration) {
    MotionIntegrals in = integrate(motion);
    v_ = std::move(in.velocity);
    u_ = std::move(in.displacement);
    end_ = motion.duration();
  }

  double value(double t) const override { return scale_ * evaluate(t, quantity_); }
  double rate(double t) const override {
    switch (quantity_) {
      case MotionQuantity::displacement: return scale_ * evaluate(t, MotionQuantity::velocity);
      case MotionQuantity::velocity: return scale_ * evaluate(t, MotionQuantity::acceleration);
      case MotionQuantity::acceleration: {
        if (t < 0.0 || t >= end_) return 0.0;
        const std::size_t i = index(t);
        return scale_ * (a_[i + 1] - a_[i]) / dt_;
      }
    }
    return 0.0;
  }
  std::string describe() const override {
    std::ostringstream s;
    s << "ground " << to_string(quantity_) << " of '" << name_ << "' (" << a_.size()
      << " samples at dt " << dt_ << " s) x " << scale_;
    return s.str();
  }

 private:
  std::size_t index(double t) const {
    const double k = std::floor(t / dt_);
    const std::size_t last = a_.size() - 2;
    return k <= 0.0 ? 0 : std::min(static_cast<std::size_t>(k), last);
  }
  double evaluate(double t, MotionQuantity q) const {
    if (t <= 0.0) return 0.0;
    if (t >= end_) {
      const double tail = t - end_;
      switch (q) {
        case MotionQuantity::acceleration: return 0.0;
        case MotionQuantity::velocity: return v_.back();
        case MotionQuantity::displacement: return u_.back() + v_.back() * tail;
      }
    }
    const std::size_t i = index(t);
    const double s = t - dt_ * static_cast<double>(i);
    const double m = (a_[i + 1] - a_[i]) / dt_;
    switch (q) {
      case MotionQuantity::acceleration: return a_[i] + m * s;
      case MotionQuantity::velocity: return v_[i] + s * (a_[i] + 0.5 * m * s);
      case MotionQuantity::displacement:
        return u_[i] + s * (v_[i] + s * (0.5 * a_[i] + m * s / 6.0));
    }
    return 0.0;
  }

  std::string name_;
  MotionQuantity quantity_;
  double scale_, dt_, end_ = 0.0;
  std::vector<double> a_, v_, u_;
};

}  // namespace

std::shared_ptr<const TimeFunction> make_motion_function(const GroundMotion& motion,
                                                         MotionQuantity quantity, double scale) {
  motion.check();
  if (!std::isfinite(scale)) throw std::invalid_argument("motion function: scale must be finite");
  return std::make_shared<MotionFunction>(motion, quantity, scale);
}

}  // namespace railquake
