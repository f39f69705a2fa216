// The compiled part of the Python module `railquake` (src/python/railquake/__init__.py is
// the rest): railquake::Problem with numpy arrays in and out. Every ProblemError becomes
// the Python exception of its code (railquake.InputError, ArgumentError, NotAvailableError,
// EvaluationError and its RecoverableError; all railquake.Error) with the library's message; no C++ exception
// reaches the interpreter otherwise.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "railquake/base/cpu_time.h"
#include "railquake/problem/problem.h"
#include "railquake/version.h"

namespace py = pybind11;
using railquake::Problem;
using railquake::ProblemError;

namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

// A 1-D array of n doubles as a span (the array keeps its buffer alive).
std::span<const double> vector_of(const Array& a, std::size_t n, const char* what, const char* call) {
  if (a.ndim() != 1 || static_cast<std::size_t>(a.shape(0)) != n)
    throw ProblemError(ProblemError::Code::bad_argument,
                       std::string(call) + ": " + what + " must be a 1-D array of size " + std::to_string(n) +
                           ", got shape (" +
                           [&] {
                             std::string s;
                             for (py::ssize_t k = 0; k < a.ndim(); ++k) s += (k ? ", " : "") + std::to_string(a.shape(k));
                             return s;
                           }() +
                           ")");
  return {a.data(), n};
}

Array new_array(std::size_t n) { return Array(static_cast<py::ssize_t>(n)); }

std::size_t size_of(const Problem& p) { return static_cast<std::size_t>(p.size()); }

py::dict summary_dict(const railquake::RunSummary& s) {
  py::dict d;
  d["integrator"] = s.integrator;
  d["reason"] = std::string(to_string(s.reason));
  d["ok"] = s.ok();
  d["message"] = s.message;
  d["solver_flag"] = s.solver_flag;
  d["t_start"] = s.t_start;
  d["t_final"] = s.t_final;
  d["steps"] = s.steps;
  d["residual_evaluations"] = s.residual_evaluations;
  d["rejected_residuals"] = s.rejected_residuals;
  d["jacobian_evaluations"] = s.jacobian_evaluations;
  d["linear_setups"] = s.linear_setups;
  d["forced_setups"] = s.forced_setups;
  d["nonlinear_iterations"] = s.nonlinear_iterations;
  d["nonlinear_failures"] = s.nonlinear_failures;
  d["step_solve_failures"] = s.step_solve_failures;
  d["error_test_failures"] = s.error_test_failures;
  d["root_stops"] = s.root_stops;
  d["restarts"] = s.restarts;
  d["pattern_rebuilds"] = s.pattern_rebuilds;
  d["coupling_changes"] = s.coupling_changes;
  d["step_halvings"] = s.step_halvings;
  d["last_step"] = s.last_step;
  d["wall_seconds"] = s.wall_seconds;
  d["cpu_seconds"] = s.cpu_seconds;
  return d;
}

}  // namespace

PYBIND11_MODULE(_railquake, m) {
  m.doc() = "railquake problems (residual, iteration matrix, roots, observables) for any integrator";
  m.attr("__version__") = railquake::kVersion;

  py::object base = py::reinterpret_borrow<py::object>(PyExc_Exception);
  static py::exception<ProblemError> error(m, "Error", base.ptr());
  static py::exception<ProblemError> input_error(m, "InputError", error.ptr());
  static py::exception<ProblemError> argument_error(m, "ArgumentError", error.ptr());
  static py::exception<ProblemError> not_available(m, "NotAvailableError", error.ptr());
  static py::exception<ProblemError> evaluation_error(m, "EvaluationError", error.ptr());
  static py::exception<ProblemError> recoverable_error(m, "RecoverableError", evaluation_error.ptr());
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ProblemError& e) {
      using C = ProblemError::Code;
      switch (e.code()) {
        case C::bad_input: input_error(e.what()); break;
        case C::bad_argument: argument_error(e.what()); break;
        case C::not_available: not_available(e.what()); break;
        case C::evaluation_failed: evaluation_error(e.what()); break;
        case C::recoverable: recoverable_error(e.what()); break;
      }
    }
  });

  py::class_<Problem>(m, "_Problem")
      .def(py::init([](const std::string& path_or_name) { return Problem::open(path_or_name); }), py::arg("path_or_name"))
      .def_static("catalogue", &Problem::catalogue)
      .def_static("catalogue_dir", &Problem::catalogue_dir)
      .def_property_readonly("name", &Problem::name)
      .def_property_readonly("source", &Problem::source)
      .def_property_readonly("n", [](const Problem& p) { return p.size(); })
      .def_property_readonly("t0", &Problem::t0)
      .def_property_readonly("t_end", &Problem::t_end)
      .def_property_readonly("y0", [](const Problem& p) { auto s = p.y0(); return Array(static_cast<py::ssize_t>(s.size()), s.data()); })
      .def_property_readonly("yp0", [](const Problem& p) { auto s = p.yp0(); return Array(static_cast<py::ssize_t>(s.size()), s.data()); })
      .def_property_readonly("ids", [](const Problem& p) { auto s = p.ids(); return Array(static_cast<py::ssize_t>(s.size()), s.data()); })
      .def_property_readonly("num_roots", &Problem::num_roots)
      .def_property_readonly("observable_names", &Problem::observable_names)
      .def_property_readonly("nnz", &Problem::nnz)
      .def_property_readonly("pattern_epoch", &Problem::pattern_epoch)
      .def("residual_status", [](Problem& p, double t, const Array& y, const Array& yp) {
        const std::size_t n = size_of(p);
        Array F = new_array(n);
        const auto s = p.residual(t, vector_of(y, n, "y", "residual"), vector_of(yp, n, "yp", "residual"),
                                  {F.mutable_data(), n});
        return py::make_tuple(F, static_cast<int>(s));
      })
      .def("jacobian_values", [](Problem& p, double t, const Array& y, const Array& yp, double cj) {
        const std::size_t n = size_of(p);
        Array v = new_array(static_cast<std::size_t>(p.nnz()));
        const auto s = p.jacobian(t, vector_of(y, n, "y", "jacobian"), vector_of(yp, n, "yp", "jacobian"), cj,
                                  {v.mutable_data(), static_cast<std::size_t>(p.nnz())});
        return py::make_tuple(v, static_cast<int>(s));
      })
      .def("pattern", [](const Problem& p) {
        py::array_t<std::int64_t> cp(static_cast<py::ssize_t>(p.col_ptr().size()), p.col_ptr().data());
        py::array_t<std::int64_t> ri(static_cast<py::ssize_t>(p.row_index().size()), p.row_index().data());
        return py::make_tuple(cp, ri);
      })
      .def("roots", [](Problem& p, double t, const Array& y, const Array& yp) {
        const std::size_t n = size_of(p);
        Array g = new_array(static_cast<std::size_t>(p.num_roots()));
        p.roots(t, vector_of(y, n, "y", "roots"), vector_of(yp, n, "yp", "roots"),
                {g.mutable_data(), static_cast<std::size_t>(p.num_roots())});
        return g;
      })
      .def("accept_step", [](Problem& p, double t, const Array& y, const Array& yp) {
        const std::size_t n = size_of(p);
        const auto e = p.accept_step(t, vector_of(y, n, "y", "accept_step"), vector_of(yp, n, "yp", "accept_step"));
        py::dict d;
        d["restart"] = e.restart;
        d["pattern_changed"] = e.pattern_changed;
        return d;
      })
      .def("observe_values", [](Problem& p, double t, const Array& y, const Array& yp) {
        const std::size_t n = size_of(p), m = p.observable_names().size();
        Array v = new_array(m);
        p.observe(t, vector_of(y, n, "y", "observe"), vector_of(yp, n, "yp", "observe"), {v.mutable_data(), m});
        return v;
      })
      .def("rhs", [](Problem& p, double t, const Array& y) {
        const std::size_t n = size_of(p);
        Array yp = new_array(n);
        p.rhs(t, vector_of(y, n, "y", "rhs"), {yp.mutable_data(), n});
        return yp;
      })
      .def("rhs_jacobian", [](Problem& p, double t, const Array& y) {
        const std::size_t n = size_of(p);
        Eigen::MatrixXd J;
        p.rhs_jacobian(t, vector_of(y, n, "y", "rhs_jacobian"), J);
        // Eigen is column-major: the transpose of a row-major view, copied.
        py::array_t<double, py::array::f_style> out({static_cast<py::ssize_t>(n), static_cast<py::ssize_t>(n)});
        std::copy(J.data(), J.data() + J.size(), out.mutable_data());
        return out;
      })
      .def("reset", &Problem::reset)
      // The C++ side of benchmarks/external/python_overhead.py: `calls` evaluations of
      // residual | jacobian | rhs at (t, y, yp) from C++, thread CPU seconds per call.
      .def("_cpp_seconds_per_call", [](Problem& p, const std::string& call, double t, const Array& y, const Array& yp,
                                       double cj, int calls) {
        const std::size_t n = size_of(p);
        const auto ys = vector_of(y, n, "y", "_cpp_seconds_per_call");
        const auto yps = vector_of(yp, n, "yp", "_cpp_seconds_per_call");
        std::vector<double> out(std::max<std::size_t>(n, static_cast<std::size_t>(p.nnz())));
        if (call != "residual" && call != "jacobian" && call != "rhs")
          throw ProblemError(ProblemError::Code::bad_argument, "unknown call " + call);
        py::gil_scoped_release release;
        const double c0 = railquake::thread_cpu_seconds();
        for (int k = 0; k < calls; ++k) {
          if (call == "residual") p.residual(t, ys, yps, {out.data(), n});
          else if (call == "jacobian") p.jacobian(t, ys, yps, cj, {out.data(), static_cast<std::size_t>(p.nnz())});
          else p.rhs(t, ys, {out.data(), n});
        }
        return (railquake::thread_cpu_seconds() - c0) / calls;
      })
      .def("solve_raw", [](const Problem& p, const std::string& integrator, const std::vector<std::pair<std::string, double>>& options) {
        railquake::SolveRequest r{integrator, options};
        railquake::ProblemSolution s;
        {
          py::gil_scoped_release release;
          s = p.solve(r);
        }
        const std::size_t k = s.t.size(), n = size_of(p), m = p.observable_names().size();
        Array t(static_cast<py::ssize_t>(k), s.t.data());
        py::array_t<double> y({static_cast<py::ssize_t>(k), static_cast<py::ssize_t>(n)});
        py::array_t<double> o({static_cast<py::ssize_t>(k), static_cast<py::ssize_t>(m)});
        for (std::size_t i = 0; i < k; ++i) {
          std::copy(s.y[i].begin(), s.y[i].end(), y.mutable_data() + i * n);
          std::copy(s.observables[i].begin(), s.observables[i].end(), o.mutable_data() + i * m);
        }
        return py::make_tuple(t, y, o, summary_dict(s.summary));
      });
}
