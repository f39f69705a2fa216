// The one way to choose an integrator: the method (its names in one table), the chosen
// method's options as a variant, and one function that runs whichever it holds. Every file
// kind reads the choice and the `ida:` / `newmark:` sections with the same reader
// (io/integrator_section.h, one schema: models/README.md "Integrator options"), and every
// run (a model, a coupled sub case, a shake-table or line-response case) goes through
// run_integrator.
#pragma once

#include <ostream>
#include <span>
#include <string_view>
#include <string>
#include <variant>
#include <vector>

#include "railquake/integrators/ida.h"
#include "railquake/integrators/newmark.h"

namespace railquake {

enum class IntegratorMethod { ida = 0, newmark = 1 };

// The names of the methods in files and on the command line, in enum order.
const std::vector<std::string>& integrator_names();
const char* to_string(IntegratorMethod m);
// false (m untouched) for a name not in integrator_names().
bool parse_integrator_method(const std::string& name, IntegratorMethod* m);
// A method equals its name (m == "newmark"), and prints as it.
inline bool operator==(IntegratorMethod m, std::string_view name) { return name == to_string(m); }
std::ostream& operator<<(std::ostream& out, IntegratorMethod m);

// The chosen method's options.
using IntegratorOptions = std::variant<IdaOptions, NewmarkOptions>;
IntegratorOptions choose_integrator(IntegratorMethod m, const IdaOptions& ida, const NewmarkOptions& newmark);
IntegratorMethod method_of(const IntegratorOptions& o);

// Runs the integrator the options hold (IdaIntegrator or NewmarkIntegrator) from (y, yp).
RunSummary run_integrator(const IntegratorOptions& o, Assembler& assembler, std::span<double> y,
                          std::span<double> yp, Observer* observer = nullptr);

}  // namespace railquake
