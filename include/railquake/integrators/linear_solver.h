// Choice of linear solver for the Newton iterations of every integrator.
#pragma once

#include <string>

namespace railquake {

enum class LinearSolverKind { klu, dense };
const char* to_string(LinearSolverKind k);
bool parse_linear_solver(const std::string& s, LinearSolverKind& out);

}  // namespace railquake
