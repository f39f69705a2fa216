#include "railquake/track/beam_line.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>

namespace railquake {

BeamLine::BeamLine(System& system, std::string name, double x_start, double element_length,
                   int num_elements, const BeamSection& section, const BeamSupports& supports)
    : name_(std::move(name)), x_start_(x_start), element_length_(element_length),
      num_elements_(num_elements) {
  if (num_elements < 1) throw std::invalid_argument("a beam line needs at least 1 element");
  if (!(element_length > 0.0) || !std::isfinite(element_length))
    throw std::invalid_argument("element_length must be > 0");
  const int nodes = num_elements + 1;
  auto has = [](const std::vector<int>& v, int i) {
    return std::find(v.begin(), v.end(), i) != v.end();
  };
  for (int n : supports.pinned_nodes)
    if (n < 0 || n >= nodes) throw std::invalid_argument("pinned node out of range");
  for (int n : supports.clamped_nodes)
    if (n < 0 || n >= nodes) throw std::invalid_argument("clamped node out of range");
  w_.assign(nodes, -1);
  r_.assign(nodes, -1);
  for (int i = 0; i < nodes; ++i) {
    const bool clamped = has(supports.clamped_nodes, i);
    if (!clamped && !has(supports.pinned_nodes, i))
      w_[i] = system.add_dof(name_ + ".w" + std::to_string(i));
    if (!clamped) r_[i] = system.add_dof(name_ + ".r" + std::to_string(i));
  }
  for (int e = 0; e < num_elements; ++e) {
    auto& el = system.add<BeamElement>(element_dofs(e), element_length, section);
    el.set_name(name_ + ".e" + std::to_string(e));
  }
}

std::array<DofId, 4> BeamLine::element_dofs(int e) const {
  return {w_.at(e), r_.at(e), w_.at(e + 1), r_.at(e + 1)};
}

int BeamLine::element_at(double x) const {
  const double s = (x - x_start_) / element_length_;
  if (s < 0.0 || s > num_elements_) return -1;
  return std::min(static_cast<int>(std::floor(s)), num_elements_ - 1);
}

double BeamLine::local_coordinate(int e, double x) const {
  return (x - x_start_) / element_length_ - e;
}

}  // namespace railquake
