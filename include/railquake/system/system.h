// A system: named mechanical DOFs and the components that act on them. It owns the
// components; it knows nothing of global state indices (that is the assembler's job).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "railquake/system/component.h"

namespace railquake {

class System {
 public:
  System() = default;
  System(System&&) = default;
  System& operator=(System&&) = default;

  // Adds a DOF with its initial displacement and velocity. Names must be unique
  // (std::invalid_argument otherwise).
  DofId add_dof(std::string name, double initial_displacement = 0.0,
                double initial_velocity = 0.0);
  int num_dofs() const { return static_cast<int>(dof_names_.size()); }
  const std::string& dof_name(DofId d) const { return dof_names_.at(d); }
  std::optional<DofId> find_dof(const std::string& name) const;
  void set_initial(DofId d, double displacement, double velocity);
  double initial_displacement(DofId d) const { return q0_.at(d); }
  double initial_velocity(DofId d) const { return v0_.at(d); }
  // Takes the DOF (its q and its v) out of the integrator's local error test (IDA: IDASetId +
  // IDASetSuppressAlg; Newmark has none). Its accuracy is then held only by the Newton
  // convergence test and through the DOFs that are in the test and feel it. For DOFs whose
  // own time history no result reads, only their effect on others: rail beams under the
  // wheels (CoupledRunOptions::rail_error_test). Every DOF is in the test by default.
  void exclude_from_error_test(DofId d);
  bool in_error_test(DofId d) const { return error_tested_.at(d) != 0; }

  // Takes ownership. Every DOF it names must exist (std::invalid_argument otherwise).
  Component& add_component(std::unique_ptr<Component> c);
  template <class C, class... Args>
  C& add(Args&&... args) {
    auto c = std::make_unique<C>(std::forward<Args>(args)...);
    C& ref = *c;
    add_component(std::move(c));
    return ref;
  }
  const std::vector<std::unique_ptr<Component>>& components() const { return components_; }
  int num_internal() const;

 private:
  std::vector<std::string> dof_names_;
  std::unordered_map<std::string, DofId> dof_index_;
  std::vector<double> q0_, v0_;
  std::vector<char> error_tested_;
  std::vector<std::unique_ptr<Component>> components_;
};

}  // namespace railquake
