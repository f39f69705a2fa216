#include "railquake/system/system.h"

#include <stdexcept>

namespace railquake {

DofId System::add_dof(std::string name, double initial_displacement, double initial_velocity) {
  if (name.empty()) throw std::invalid_argument("a DOF needs a name");
  if (dof_index_.count(name)) throw std::invalid_argument("duplicate DOF name '" + name + "'");
  const DofId id = num_dofs();
  dof_index_.emplace(name, id);
  dof_names_.push_back(std::move(name));
  q0_.push_back(initial_displacement);
  v0_.push_back(initial_velocity);
  error_tested_.push_back(1);
  return id;
}

std::optional<DofId> System::find_dof(const std::string& name) const {
  auto it = dof_index_.find(name);
  if (it == dof_index_.end()) return std::nullopt;
  return it->second;
}

void System::set_initial(DofId d, double displacement, double velocity) {
  q0_.at(d) = displacement;
  v0_.at(d) = velocity;
}

void System::exclude_from_error_test(DofId d) { error_tested_.at(d) = 0; }

Component& System::add_component(std::unique_ptr<Component> c) {
  if (!c) throw std::invalid_argument("null component");
  for (DofId d : c->dofs()) {
    if (d < 0 || d >= num_dofs()) {
      throw std::invalid_argument(std::string(c->type_name()) + " '" + c->name() +
                                  "' names DOF " + std::to_string(d) + ", which does not exist");
    }
  }
  components_.push_back(std::move(c));
  return *components_.back();
}

int System::num_internal() const {
  int n = 0;
  for (const auto& c : components_) n += c->num_internal();
  return n;
}

}  // namespace railquake
