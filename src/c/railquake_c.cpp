// The C API (include/railquake/c/railquake.h) over railquake::Problem: every entry point
// catches every exception and turns it into a status and the thread's last message.
#include "railquake/c/railquake.h"

#include <algorithm>
#include <exception>
#include <new>
#include <span>
#include <string>

#include "railquake/problem/problem.h"

struct rq_problem {
  railquake::Problem problem;
};

namespace {

thread_local std::string last_error;

rq_status fail(rq_status s, const std::string& message) {
  last_error = message;
  return s;
}

template <class F>
rq_status guard(F&& f) {
  try {
    return f();
  } catch (const railquake::ProblemError& e) {
    return fail(static_cast<rq_status>(static_cast<int>(e.code())), e.what());
  } catch (const std::bad_alloc&) {
    return fail(RQ_EVALUATION_FAILED, "out of memory");
  } catch (const std::exception& e) {
    return fail(RQ_INTERNAL, std::string("internal error: ") + e.what());
  } catch (...) {
    return fail(RQ_INTERNAL, "internal error: an unknown exception");
  }
}

rq_status null_argument(const char* call) { return fail(RQ_BAD_ARGUMENT, std::string(call) + ": a null pointer"); }

std::span<const double> in(const rq_problem* p, const double* v) {
  return {v, static_cast<std::size_t>(p->problem.size())};
}
std::span<double> out(const rq_problem* p, double* v) { return {v, static_cast<std::size_t>(p->problem.size())}; }

rq_status status_of(railquake::EvalStatus s, const char* call) {
  if (s == railquake::EvalStatus::ok) return RQ_OK;
  if (s == railquake::EvalStatus::recoverable)
    return fail(RQ_RECOVERABLE, std::string(call) + ": a component rejected the state (recoverable: shorten the step)");
  return fail(RQ_EVALUATION_FAILED, std::string(call) + ": a component failed");
}

}  // namespace

extern "C" {

const char* rq_last_error(void) { return last_error.c_str(); }

rq_status rq_problem_open(const char* path_or_name, rq_problem** result) {
  if (!path_or_name || !result) return null_argument("rq_problem_open");
  *result = nullptr;
  return guard([&] {
    *result = new rq_problem{railquake::Problem::open(path_or_name)};
    return RQ_OK;
  });
}

void rq_problem_free(rq_problem* p) { delete p; }

rq_status rq_problem_reset(rq_problem* p) {
  if (!p) return null_argument("rq_problem_reset");
  return guard([&] {
    p->problem.reset();
    return RQ_OK;
  });
}

const char* rq_name(const rq_problem* p) { return p ? p->problem.name().c_str() : nullptr; }
int64_t rq_size(const rq_problem* p) { return p ? p->problem.size() : 0; }
double rq_t0(const rq_problem* p) { return p ? p->problem.t0() : 0.0; }
double rq_t_end(const rq_problem* p) { return p ? p->problem.t_end() : 0.0; }

rq_status rq_initial_values(const rq_problem* p, double* y0, double* yp0, double* ids) {
  if (!p) return null_argument("rq_initial_values");
  const auto copy = [](std::span<const double> from, double* to) {
    if (to) std::copy(from.begin(), from.end(), to);
  };
  copy(p->problem.y0(), y0);
  copy(p->problem.yp0(), yp0);
  copy(p->problem.ids(), ids);
  return RQ_OK;
}

rq_status rq_residual(rq_problem* p, double t, const double* y, const double* yp, double* F) {
  if (!p || !y || !yp || !F) return null_argument("rq_residual");
  return guard([&] { return status_of(p->problem.residual(t, in(p, y), in(p, yp), out(p, F)), "rq_residual"); });
}

int64_t rq_nnz(const rq_problem* p) { return p ? p->problem.nnz() : 0; }
uint64_t rq_pattern_epoch(const rq_problem* p) { return p ? p->problem.pattern_epoch() : 0; }

rq_status rq_jacobian_pattern(const rq_problem* p, int64_t* col_ptr, int64_t* row_index) {
  if (!p || !col_ptr || !row_index) return null_argument("rq_jacobian_pattern");
  std::copy(p->problem.col_ptr().begin(), p->problem.col_ptr().end(), col_ptr);
  std::copy(p->problem.row_index().begin(), p->problem.row_index().end(), row_index);
  return RQ_OK;
}

rq_status rq_jacobian(rq_problem* p, double t, const double* y, const double* yp, double cj, double* values) {
  if (!p || !y || !yp || !values) return null_argument("rq_jacobian");
  return guard([&] {
    std::span<double> v(values, static_cast<std::size_t>(p->problem.nnz()));
    return status_of(p->problem.jacobian(t, in(p, y), in(p, yp), cj, v), "rq_jacobian");
  });
}

int rq_num_roots(const rq_problem* p) { return p ? p->problem.num_roots() : 0; }

rq_status rq_roots(rq_problem* p, double t, const double* y, const double* yp, double* g) {
  if (!p || !y || !yp || (!g && p->problem.num_roots() > 0)) return null_argument("rq_roots");
  return guard([&] {
    p->problem.roots(t, in(p, y), in(p, yp), std::span<double>(g, static_cast<std::size_t>(p->problem.num_roots())));
    return RQ_OK;
  });
}

rq_status rq_accept_step(rq_problem* p, double t, const double* y, const double* yp, int* restart,
                         int* pattern_changed) {
  if (!p || !y || !yp) return null_argument("rq_accept_step");
  return guard([&] {
    const railquake::StepEffects e = p->problem.accept_step(t, in(p, y), in(p, yp));
    if (restart) *restart = e.restart ? 1 : 0;
    if (pattern_changed) *pattern_changed = e.pattern_changed ? 1 : 0;
    return RQ_OK;
  });
}

int rq_num_observables(const rq_problem* p) {
  return p ? static_cast<int>(p->problem.observable_names().size()) : 0;
}

const char* rq_observable_name(const rq_problem* p, int i) {
  if (!p || i < 0 || i >= rq_num_observables(p)) return nullptr;
  return p->problem.observable_names()[static_cast<std::size_t>(i)].c_str();
}

rq_status rq_observe(rq_problem* p, double t, const double* y, const double* yp, double* values) {
  if (!p || !y || !yp || (!values && rq_num_observables(p) > 0)) return null_argument("rq_observe");
  return guard([&] {
    p->problem.observe(t, in(p, y), in(p, yp), std::span<double>(values, p->problem.observable_names().size()));
    return RQ_OK;
  });
}

rq_status rq_rhs(rq_problem* p, double t, const double* y, double* yp) {
  if (!p || !y || !yp) return null_argument("rq_rhs");
  return guard([&] {
    p->problem.rhs(t, in(p, y), out(p, yp));
    return RQ_OK;
  });
}

rq_status rq_rhs_jacobian(rq_problem* p, double t, const double* y, double* J) {
  if (!p || !y || !J) return null_argument("rq_rhs_jacobian");
  return guard([&] {
    Eigen::MatrixXd m;
    p->problem.rhs_jacobian(t, in(p, y), m);
    std::copy(m.data(), m.data() + m.size(), J);
    return RQ_OK;
  });
}

}  // extern "C"
