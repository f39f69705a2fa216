#include "railquake/integrators/integrator_choice.h"

#include <algorithm>
#include <cstddef>

namespace railquake {

const std::vector<std::string>& integrator_names() {
  static const std::vector<std::string> names = {"ida", "newmark"};
  return names;
}

const char* to_string(IntegratorMethod m) {
  return integrator_names()[static_cast<std::size_t>(m)].c_str();
}

bool parse_integrator_method(const std::string& name, IntegratorMethod* m) {
  const auto& names = integrator_names();
  const auto it = std::find(names.begin(), names.end(), name);
  if (it == names.end()) return false;
  *m = static_cast<IntegratorMethod>(it - names.begin());
  return true;
}

std::ostream& operator<<(std::ostream& out, IntegratorMethod m) { return out << to_string(m); }

IntegratorOptions choose_integrator(IntegratorMethod m, const IdaOptions& ida, const NewmarkOptions& newmark) {
  if (m == IntegratorMethod::newmark) return newmark;
  return ida;
}

IntegratorMethod method_of(const IntegratorOptions& o) {
  return std::holds_alternative<NewmarkOptions>(o) ? IntegratorMethod::newmark : IntegratorMethod::ida;
}

RunSummary run_integrator(const IntegratorOptions& o, Assembler& assembler, std::span<double> y,
                          std::span<double> yp, Observer* observer) {
  if (const auto* nm = std::get_if<NewmarkOptions>(&o)) return NewmarkIntegrator(*nm).run(assembler, y, yp, observer);
  return IdaIntegrator(std::get<IdaOptions>(o)).run(assembler, y, yp, observer);
}

}  // namespace railquake
