// Shared helpers for the tests: an observer that records chosen entries of y.
#pragma once

#include <random>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "railquake/integrators/observer.h"
#include "railquake/system/assembler.h"

namespace railquake::testing {

// Local state of component c over local vectors y = [q, v, z], yp likewise (which must
// outlive it).
inline LocalState local_state(const Component& c, double t, const Eigen::VectorXd& y, const Eigen::VectorXd& yp) {
  const auto nd = static_cast<std::size_t>(c.num_dofs()), nz = static_cast<std::size_t>(c.num_internal());
  std::span<const double> a(y.data(), static_cast<std::size_t>(y.size())),
      b(yp.data(), static_cast<std::size_t>(yp.size()));
  LocalState s;
  s.t = t;
  s.q = a.subspan(0, nd);
  s.v = a.subspan(nd, nd);
  s.z = a.subspan(2 * nd, nz);
  s.qp = b.subspan(0, nd);
  s.vp = b.subspan(nd, nd);
  s.zp = b.subspan(2 * nd, nz);
  return s;
}

class Recorder final : public Observer {
 public:
  explicit Recorder(std::vector<Assembler::Index> indices) : indices_(std::move(indices)) {}
  bool on_output(double t, std::span<const double> y, std::span<const double>) override {
    times.push_back(t);
    std::vector<double> row;
    for (auto i : indices_) row.push_back(y[i]);
    values.push_back(std::move(row));
    return true;
  }
  std::vector<double> times;
  std::vector<std::vector<double>> values;  // per output time, per recorded index

 private:
  std::vector<Assembler::Index> indices_;
};

// n uniform values in [-scale, scale] from a fixed seed (reproducible test states).
inline Eigen::VectorXd random_vector(int n, double scale, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = scale * u(gen);
  return v;
}

// Initial y, y' of an assembler's system.
struct State {
  std::vector<double> y, yp;
  explicit State(const Assembler& a)
      : y(static_cast<std::size_t>(a.size())), yp(static_cast<std::size_t>(a.size())) {
    a.initial_state(y, yp);
  }
};

}  // namespace railquake::testing
