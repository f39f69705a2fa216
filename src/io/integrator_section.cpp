#include "integrator_section.h"

#include "railquake/integrators/linear_solver.h"

namespace railquake::io_detail {

namespace {

constexpr long long kMaxSteps = 10'000'000'000LL;  // a sanity cap, far past any run here
constexpr long long kMaxCount = 100'000'000;       // iterations, halvings

const std::vector<std::string> kLinearSolvers = {"klu", "dense"};

void read_linear_solver(const MapReader& o, LinearSolverKind& kind) {
  if (o.has("linear_solver")) parse_linear_solver(o.choice("linear_solver", kLinearSolvers), kind);
}

}  // namespace

const std::vector<std::string>& ida_section_keys() {
  static const std::vector<std::string> keys = {"rtol", "atol", "max_order", "max_step",
                                                "initial_step", "min_step", "max_steps",
                                                "stall_steps", "stall_advance",
                                                "event_location", "restart_at_events", "error_test",
                                                "linear_solver", "reduced_newton_system"};
  return keys;
}

const std::vector<std::string>& newmark_section_keys() {
  static const std::vector<std::string> keys = {
      "step", "beta", "gamma", "hht_alpha", "force_tolerance", "displacement_tolerance",
      "max_iterations", "modified_newton", "max_halvings", "linear_solver"};
  return keys;
}

bool read_ida_section(const MapReader& parent, IdaOptions& ida, KeyLocations* written) {
  if (!parent.has("ida")) return false;
  const MapReader o = parent.open("ida", "the ida section", ida_section_keys());
  o.number_into("rtol", ida.rtol, Bound::positive);
  o.number_into("atol", ida.atol, Bound::positive);
  o.integer_into("max_order", ida.max_order, 1, 5);
  o.number_into("max_step", ida.max_step, Bound::non_negative);
  o.number_into("initial_step", ida.initial_step, Bound::non_negative);
  o.number_into("min_step", ida.min_step, Bound::non_negative);
  o.integer_into("max_steps", ida.max_steps, 1, kMaxSteps);
  o.integer_into("stall_steps", ida.stall_steps, 0, kMaxSteps);
  o.number_into("stall_advance", ida.stall_advance, Bound::non_negative);
  o.boolean_into("event_location", ida.event_location);
  o.boolean_into("restart_at_events", ida.restart_at_events);
  if (o.has("error_test")) {
    ida.error_test = o.choice("error_test", {"all", "displacements_only"}) == "all" ? ErrorTestScope::all
                                                                                    : ErrorTestScope::displacements_only;
  }
  read_linear_solver(o, ida.linear_solver);
  o.boolean_into("reduced_newton_system", ida.reduced_newton_system);
  if (written) add_written_keys(o, ida_section_keys(), *written);
  return true;
}

bool read_newmark_section(const MapReader& parent, NewmarkOptions& nm, KeyLocations* written) {
  if (!parent.has("newmark")) return false;
  const MapReader o = parent.open("newmark", "the newmark section", newmark_section_keys());
  o.number_into("step", nm.step, Bound::positive);
  o.optional_number_into("beta", nm.beta);
  o.optional_number_into("gamma", nm.gamma);
  o.number_into("hht_alpha", nm.hht_alpha);
  o.number_into("force_tolerance", nm.force_tolerance, Bound::positive);
  o.number_into("displacement_tolerance", nm.displacement_tolerance, Bound::non_negative);
  o.integer_into("max_iterations", nm.max_iterations, 1, kMaxCount);
  o.boolean_into("modified_newton", nm.modified_newton);
  o.integer_into("max_halvings", nm.max_halvings, 0, kMaxCount);
  read_linear_solver(o, nm.linear_solver);
  if (written) add_written_keys(o, newmark_section_keys(), *written);
  return true;
}

}  // namespace railquake::io_detail
