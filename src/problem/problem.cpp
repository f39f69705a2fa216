#include "railquake/problem/problem.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>

#include <Eigen/Sparse>
#include <Eigen/LU>
#include <Eigen/SparseLU>

#include "railquake/base/error.h"
#include "railquake/contact/ground_point_contact.h"
#include "railquake/integrators/observer.h"
#include "railquake/io/line_file.h"
#include "railquake/io/model_file.h"
#include "railquake/io/motion_spec.h"
#include "railquake/io/problem_entry_file.h"
#include "railquake/structure/block_support.h"
#include "railquake/study/coupled_run.h"
#include "railquake/study/model_run.h"
#include "railquake/study/pga_limit.h"
#include "railquake/system/assembler.h"
#include "railquake/vehicle/derailment_monitor.h"

#ifndef RAILQUAKE_PROBLEMS_DIR
#define RAILQUAKE_PROBLEMS_DIR ""
#endif

namespace railquake {

using Code = ProblemError::Code;

struct Problem::Instance {
  // Owners first: the assembler (declared after them) is destroyed before the system it
  // points into.
  std::shared_ptr<Model> model;
  std::shared_ptr<const Line> line;
  std::shared_ptr<const GroundMotion> ground;
  std::shared_ptr<CoupledStart> coupled;
  std::unique_ptr<Assembler> own_assembler;
  Assembler* a = nullptr;

  std::vector<double> y0, yp0, ids;
  double t0 = 0.0, t1 = 0.0;
  IdaOptions ida;  // the file's integrator sections: what solve() starts from
  NewmarkOptions newmark;
  std::vector<std::string> names;
  // The observables in groups that share one evaluation (a wheel's contact state gives its
  // four): each writes its `count` values, in the order of `names`.
  using Fill = std::function<void(double, std::span<const double>, std::span<const double>, double*)>;
  struct Group {
    std::size_t count;
    Fill fill;
  };
  std::vector<Group> groups;
  void observe(double t, std::span<const double> y, std::span<const double> yp, double* out) const {
    for (const Group& g : groups) {
      g.fill(t, y, yp, out);
      out += g.count;
    }
  }
  bool has_algebraic = false;
};

namespace {

std::string lower_extension(const std::string& path) {
  std::string e = std::filesystem::path(path).extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return e;
}

// The observables every problem source shares: the recorded DOFs, the wheels of a train,
// the blocks' support displacement and the ground contacts' normal forces.
void add_common_observables(Problem::Instance& in, const std::vector<std::string>& dofs, const TrainHandles* train) {
  Assembler& a = *in.a;
  const System& sys = a.system();
  auto add = [&in](std::vector<std::string> names, Problem::Instance::Fill fill) {
    in.groups.push_back({names.size(), std::move(fill)});
    in.names.insert(in.names.end(), names.begin(), names.end());
  };
  for (const std::string& name : dofs) {
    const auto d = sys.find_dof(name);
    if (!d) continue;
    const auto i = static_cast<std::size_t>(a.q_index(*d));
    add({name}, [i](double, std::span<const double> y, std::span<const double>, double* out) { *out = y[i]; });
  }
  if (train) {
    for (const MonitoredWheel& w : monitored_wheels(*train)) {
      const WheelRailContact* c = w.contact;
      add({w.label + ".lateral", w.label + ".rise", w.label + ".normal_force", w.label + ".lateral_force"},
          [&a, c](double t, std::span<const double> y, std::span<const double> yp, double* out) {
            const WheelRailState st = c->state(a.local_state(*c, t, y, yp));
            out[0] = st.lateral_displacement;
            out[1] = st.rise;
            out[2] = st.normal_force;
            out[3] = st.lateral_force;
          });
    }
  }
  int blocks = 0, contacts = 0;
  for (const auto& comp : sys.components()) {
    const Component* c = comp.get();
    if (const auto* b = dynamic_cast<const BlockSupport*>(c)) {
      const std::string label = b->name().empty() ? "block_support" + std::to_string(blocks) : b->name();
      ++blocks;
      add({label + ".relative_displacement"}, [&a, b](double t, auto y, auto yp, double* out) {
        *out = b->relative_displacement(a.local_state(*b, t, y, yp));
      });
    } else if (const auto* g = dynamic_cast<const GroundPointContact*>(c)) {
      const std::string label = g->name().empty() ? "ground_contact" + std::to_string(contacts) : g->name();
      ++contacts;
      add({label + ".normal_force"}, [&a, g](double t, auto y, auto yp, double* out) {
        *out = g->normal_force(a.local_state(*g, t, y, yp));
      });
    }
  }
}

// Names are keys (Python's observe() returns a dict): a repeated one gets "#2", "#3", ...
void make_names_unique(std::vector<std::string>& names) {
  std::map<std::string, int> seen;
  for (std::string& n : names) {
    const int k = ++seen[n];
    if (k > 1) n += "#" + std::to_string(k);
  }
}

std::unique_ptr<Problem::Instance> build_from_model(const std::string& path, const std::string& text) {
  auto in = std::make_unique<Problem::Instance>();
  in->model = std::make_shared<Model>(parse_model(text, path));
  Model& m = *in->model;
  in->own_assembler = std::make_unique<Assembler>(m.system);
  in->a = in->own_assembler.get();
  const auto n = static_cast<std::size_t>(in->a->size());
  in->y0.assign(n, 0.0);
  in->yp0.assign(n, 0.0);
  in->a->initial_state(in->y0, in->yp0);
  if (m.static_start) {
    const RunSummary s = model_static_start(m, *in->a, in->y0, in->yp0);
    if (!s.ok()) throw ProblemError(Code::evaluation_failed, path + ": the static start failed: " + s.message);
  }
  in->t0 = m.ida.t_start;
  in->t1 = m.ida.t_end;
  in->ida = m.ida;
  in->newmark = m.newmark;
  add_common_observables(*in, m.outputs.dofs, m.train ? &m.train->handles : nullptr);
  return in;
}

std::unique_ptr<Problem::Instance> build_from_entry(const std::string& path, const std::string& text) {
  CoupledRunOptions o;
  const ProblemEntry e = parse_problem_entry(text, path, o.ida, o.newmark);
  o.cars = e.cars;
  o.speed = e.speed;
  o.lead_time = e.lead_time;
  o.tail_time = e.tail_time;
  o.integrator = e.method;
  o.ida = e.ida;
  o.newmark = e.newmark;
  auto in = std::make_unique<Problem::Instance>();
  in->line = std::make_shared<const Line>(load_line(e.line));
  in->ground = std::make_shared<const GroundMotion>(load_motion(e.motion));
  std::vector<SubCase> plan;
  try {
    // Units of the car length, as the fragility study plans them (railquake coupled too).
    plan = plan_sub_cases(*in->line, o.vehicle.car_length, o.cars, o.heading);
  } catch (const std::invalid_argument& x) {
    throw ProblemError(Code::bad_input, path + ": " + x.what());
  }
  if (e.sub_case >= static_cast<int>(plan.size()))
    throw ProblemError(Code::bad_input, path + ": sub_case " + std::to_string(e.sub_case) + " is not in the plan (0.." +
                                            std::to_string(plan.size() - 1) + ")");
  CoupledCase c;
  c.line = in->line.get();
  c.ground = in->ground.get();
  c.dominance_time = dominance_time_of(e.motion, *in->ground);
  c.x_front_at_dominance = plan[static_cast<std::size_t>(e.sub_case)].x_front_at_dominance;
  try {
    in->coupled = std::make_shared<CoupledStart>(prepare_coupled(c, o));
  } catch (const std::invalid_argument& x) {
    throw ProblemError(Code::bad_input, path + ": " + x.what());
  }
  if (!in->coupled->ok)
    throw ProblemError(Code::evaluation_failed, path + ": the start of the coupled run failed: " + in->coupled->failure.message);
  in->a = in->coupled->assembler.get();
  in->y0 = in->coupled->y;
  in->yp0 = in->coupled->yp;
  in->t0 = in->coupled->t_start;
  in->t1 = in->coupled->t_end;
  in->ida = e.ida;
  in->newmark = e.newmark;
  std::vector<std::string> dofs;
  for (const CarHandles& car : in->coupled->train().cars) {
    dofs.push_back(in->a->system().dof_name(car.body.dof[body_y]));
    dofs.push_back(in->a->system().dof_name(car.body.dof[body_roll]));
  }
  add_common_observables(*in, dofs, &in->coupled->train());
  return in;
}

using SparseMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

// The assembler's CSC values as an Eigen matrix (the pattern's explicit zeros kept).
SparseMatrix to_sparse(const Assembler& a, const std::vector<double>& values) {
  const auto n = static_cast<int>(a.size());
  std::vector<Eigen::Triplet<double, int>> t;
  t.reserve(values.size());
  for (int j = 0; j < n; ++j)
    for (auto p = a.col_ptr()[j]; p < a.col_ptr()[j + 1]; ++p)
      t.emplace_back(static_cast<int>(a.row_index()[p]), j, values[static_cast<std::size_t>(p)]);
  SparseMatrix m(n, n);
  m.setFromTriplets(t.begin(), t.end());
  return m;
}

double max_abs(std::span<const double> v) {
  double m = 0.0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

// The iteration matrix split by linearity in cj: dF/dy = J(0) into dy, dF/dy' = J(1) - J(0)
// into dyp, at (t, y, yp), in the assembler's pattern.
void split_jacobian(Assembler& a, double t, std::span<const double> y, std::span<const double> yp,
                    std::vector<double>& dy, std::vector<double>& dyp, const char* call) {
  dy.resize(static_cast<std::size_t>(a.nnz()));
  dyp.resize(dy.size());
  if (a.jacobian(t, y, yp, 0.0, dy) == EvalStatus::fatal || a.jacobian(t, y, yp, 1.0, dyp) == EvalStatus::fatal)
    throw ProblemError(Code::evaluation_failed,
                       std::string(call) + ": the Jacobian could not be evaluated at t = " + std::to_string(t));
  for (std::size_t k = 0; k < dyp.size(); ++k) dyp[k] -= dy[k];
}

// y' (differential components) and y (algebraic ones) from F(t0, y, y') = 0: Newton on the
// mixed matrix whose column k is dF/dy'_k (differential) or dF/dy_k (algebraic).
void make_consistent(Problem::Instance& in) {
  Assembler& a = *in.a;
  const auto n = static_cast<std::size_t>(a.size());
  std::vector<double> F(n);
  if (a.residual(in.t0, in.y0, in.yp0, F) != EvalStatus::ok)
    throw ProblemError(Code::evaluation_failed, "the residual is not defined at the initial state");
  const double tol = 1e-9 * (1.0 + max_abs(F));
  std::vector<double> j0, j1;
  for (int it = 0; it < 6 && max_abs(F) > tol; ++it) {
    split_jacobian(a, in.t0, in.y0, in.yp0, j0, j1, "consistent initial values");
    const SparseMatrix dy = to_sparse(a, j0);
    SparseMatrix mixed = to_sparse(a, j1);
    for (int j = 0; j < static_cast<int>(n); ++j)
      if (in.ids[static_cast<std::size_t>(j)] == 0.0) mixed.col(j) = dy.col(j);
    mixed.makeCompressed();
    Eigen::SparseLU<SparseMatrix> lu;
    lu.compute(mixed);
    if (lu.info() != Eigen::Success)
      throw ProblemError(Code::evaluation_failed, "consistent initial values: the matrix dF/dy' is singular");
    const Eigen::VectorXd d = lu.solve(Eigen::Map<const Eigen::VectorXd>(F.data(), static_cast<Eigen::Index>(n)));
    for (std::size_t k = 0; k < n; ++k) (in.ids[k] != 0.0 ? in.yp0[k] : in.y0[k]) -= d[static_cast<Eigen::Index>(k)];
    if (a.residual(in.t0, in.y0, in.yp0, F) != EvalStatus::ok)
      throw ProblemError(Code::evaluation_failed, "consistent initial values: the residual is not defined");
  }
  if (!(max_abs(F) <= tol))
    throw ProblemError(Code::evaluation_failed, "consistent initial values: |F| = " + std::to_string(max_abs(F)) +
                                                    " after 6 Newton steps");
}

std::unique_ptr<Problem::Instance> finish(std::unique_ptr<Problem::Instance> in) {
  const auto n = static_cast<std::size_t>(in->a->size());
  in->ids.assign(n, 1.0);
  in->a->differential_mask(in->ids);
  make_names_unique(in->names);
  in->has_algebraic = std::any_of(in->ids.begin(), in->ids.end(), [](double v) { return v == 0.0; });
  in->a->reset_to_time(in->t0);
  make_consistent(*in);
  return in;
}

// Opens through the file readers: their ModelError keeps its file:line:column.
template <class F>
std::unique_ptr<Problem::Instance> guarded(F&& f) {
  try {
    return finish(f());
  } catch (const ProblemError&) {
    throw;
  } catch (const ModelError& e) {
    throw ProblemError(Code::bad_input, e.what());
  } catch (const std::invalid_argument& e) {
    throw ProblemError(Code::bad_input, e.what());
  } catch (const std::exception& e) {
    throw ProblemError(Code::evaluation_failed, e.what());
  }
}

void check_finite(std::span<const double> v, const char* what, const char* call) {
  for (std::size_t k = 0; k < v.size(); ++k)
    if (!std::isfinite(v[k]))
      throw ProblemError(Code::bad_argument,
                         std::string(call) + ": " + what + "[" + std::to_string(k) + "] is not finite");
}

void set_option(IntegratorOptions& o, const std::string& name, double v) {
  auto integer = [&](long lo, long hi) {
    if (!(v == std::floor(v)) || v < static_cast<double>(lo) || v > static_cast<double>(hi))
      throw ProblemError(Code::bad_argument, "option " + name + " must be an integer in " + std::to_string(lo) + ".." +
                                                 std::to_string(hi));
    return static_cast<long>(v);
  };
  auto boolean = [&] {
    if (v != 0.0 && v != 1.0) throw ProblemError(Code::bad_argument, "option " + name + " must be true or false");
    return v != 0.0;
  };
  if (!std::isfinite(v)) throw ProblemError(Code::bad_argument, "option " + name + " is not finite");
  const bool done = std::visit(
      [&](auto& x) {
        using T = std::decay_t<decltype(x)>;
        if (name == "t_end") return x.t_end = v, true;
        if (name == "output_interval") return x.output_interval = v, true;
        if constexpr (std::is_same_v<T, IdaOptions>) {
          if (name == "rtol") return x.rtol = v, true;
          if (name == "atol") return x.atol = v, true;
          if (name == "max_order") return x.max_order = static_cast<int>(integer(1, 5)), true;
          if (name == "max_step") return x.max_step = v, true;
          if (name == "initial_step") return x.initial_step = v, true;
          if (name == "min_step") return x.min_step = v, true;
          if (name == "max_steps") return x.max_steps = integer(1, 2'000'000'000), true;
          if (name == "stall_steps") return x.stall_steps = integer(0, 2'000'000'000), true;
          if (name == "stall_advance") return x.stall_advance = v, true;
          if (name == "event_location") return x.event_location = boolean(), true;
          if (name == "restart_at_events") return x.restart_at_events = boolean(), true;
        } else {
          if (name == "step") return x.step = v, true;
          if (name == "beta") return x.beta = v, true;
          if (name == "gamma") return x.gamma = v, true;
          if (name == "hht_alpha") return x.hht_alpha = v, true;
          if (name == "force_tolerance") return x.force_tolerance = v, true;
          if (name == "displacement_tolerance") return x.displacement_tolerance = v, true;
          if (name == "max_iterations") return x.max_iterations = static_cast<int>(integer(1, 10'000)), true;
          if (name == "modified_newton") return x.modified_newton = boolean(), true;
          if (name == "max_halvings") return x.max_halvings = static_cast<int>(integer(0, 60)), true;
        }
        return false;
      },
      o);
  if (!done)
    throw ProblemError(Code::bad_argument, "'" + name + "' is not an option of " + to_string(method_of(o)) +
                                               " (problem.h SolveRequest lists them)");
}

// Records the run on its output grid: state and observables.
class Recorder final : public Observer {
 public:
  Recorder(Problem::Instance& in, ProblemSolution& s) : in_(in), s_(s) {}
  bool on_output(double t, std::span<const double> y, std::span<const double> yp) override {
    s_.t.push_back(t);
    s_.y.emplace_back(y.begin(), y.end());
    std::vector<double> o(in_.names.size());
    in_.observe(t, y, yp, o.data());
    s_.observables.push_back(std::move(o));
    return true;
  }

 private:
  Problem::Instance& in_;
  ProblemSolution& s_;
};

}  // namespace

std::string Problem::catalogue_dir() {
  if (const char* env = std::getenv("RAILQUAKE_PROBLEMS"); env && *env) return env;
  return RAILQUAKE_PROBLEMS_DIR;
}

std::vector<std::string> Problem::catalogue() {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(catalogue_dir(), ec)) {
    if (!e.is_directory()) continue;
    if (std::filesystem::exists(e.path() / "model.yaml") || std::filesystem::exists(e.path() / "problem.yaml"))
      names.push_back(e.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

Problem Problem::open(const std::string& path_or_name) {
  std::string path = path_or_name;
  const std::string ext = lower_extension(path_or_name);
  const bool is_path = ext == ".yaml" || ext == ".yml" || path_or_name.find('/') != std::string::npos;
  if (path_or_name.empty()) throw ProblemError(Code::bad_argument, "no problem named: the path or name is empty");
  if (!is_path) {
    const std::filesystem::path dir = std::filesystem::path(catalogue_dir()) / path_or_name;
    if (std::filesystem::exists(dir / "model.yaml")) {
      path = (dir / "model.yaml").string();
    } else if (std::filesystem::exists(dir / "problem.yaml")) {
      path = (dir / "problem.yaml").string();
    } else {
      std::string known;
      for (const std::string& n : catalogue()) known += (known.empty() ? "" : ", ") + n;
      throw ProblemError(Code::bad_input, "'" + path_or_name + "' is neither a file nor a problem of the catalogue " +
                                              catalogue_dir() + " (" + (known.empty() ? "empty" : known) + ")");
    }
  }
  // Read once, under every reader's rules (a pipe or /dev/zero is refused, not read); the
  // builder parses these bytes at open, reset() and solve().
  std::string text;
  try {
    text = read_problem_file(path);
  } catch (const ModelError& e) {
    throw ProblemError(Code::bad_input, e.what());
  }
  const bool entry = is_problem_entry_text(text);
  Builder build = [path, text = std::move(text), entry] {
    return guarded([&] { return entry ? build_from_entry(path, text) : build_from_model(path, text); });
  };
  std::string name = std::filesystem::path(path).filename() == "model.yaml" ||
                             std::filesystem::path(path).filename() == "problem.yaml"
                         ? std::filesystem::path(path).parent_path().filename().string()
                         : std::filesystem::path(path).stem().string();
  return Problem(std::move(name), path, std::move(build));
}

Problem::Problem(std::string name, std::string source, Builder build)
    : name_(std::move(name)), source_(std::move(source)), build_(std::move(build)), instance_(build_()) {}

const std::string& Problem::name() const { return name_; }
const std::string& Problem::source() const { return source_; }
Problem::Index Problem::size() const { return instance_->a->size(); }
double Problem::t0() const { return instance_->t0; }
double Problem::t_end() const { return instance_->t1; }
std::span<const double> Problem::y0() const { return instance_->y0; }
std::span<const double> Problem::yp0() const { return instance_->yp0; }
std::span<const double> Problem::ids() const { return instance_->ids; }
Assembler& Problem::assembler() { return *instance_->a; }

void Problem::check_sizes(double t, std::span<const double> y, std::span<const double> yp, const char* what) const {
  const auto n = static_cast<std::size_t>(size());
  if (y.size() != n || yp.size() != n)
    throw ProblemError(Code::bad_argument, std::string(what) + ": y and y' must have size " + std::to_string(n) +
                                               ", got " + std::to_string(y.size()) + " and " +
                                               std::to_string(yp.size()));
  if (!std::isfinite(t)) throw ProblemError(Code::bad_argument, std::string(what) + ": t is not finite");
  check_finite(y, "y", what);
  check_finite(yp, "y'", what);
}

EvalStatus Problem::residual(double t, std::span<const double> y, std::span<const double> yp, std::span<double> F) {
  check_sizes(t, y, yp, "residual");
  if (F.size() != y.size())
    throw ProblemError(Code::bad_argument, "residual: F must have size " + std::to_string(y.size()));
  return instance_->a->residual(t, y, yp, F);
}

EvalStatus Problem::jacobian(double t, std::span<const double> y, std::span<const double> yp, double cj,
                             std::span<double> values) {
  check_sizes(t, y, yp, "jacobian");
  if (!std::isfinite(cj)) throw ProblemError(Code::bad_argument, "jacobian: cj is not finite");
  if (static_cast<Index>(values.size()) != nnz())
    throw ProblemError(Code::bad_argument, "jacobian: values must have size nnz = " + std::to_string(nnz()));
  return instance_->a->jacobian(t, y, yp, cj, values);
}

const std::vector<Problem::Index>& Problem::col_ptr() const { return instance_->a->col_ptr(); }
const std::vector<Problem::Index>& Problem::row_index() const { return instance_->a->row_index(); }
Problem::Index Problem::nnz() const { return instance_->a->nnz(); }
std::uint64_t Problem::pattern_epoch() const { return instance_->a->pattern_generation(); }
int Problem::num_roots() const { return instance_->a->num_roots(); }

void Problem::roots(double t, std::span<const double> y, std::span<const double> yp, std::span<double> g) {
  check_sizes(t, y, yp, "roots");
  if (static_cast<int>(g.size()) != num_roots())
    throw ProblemError(Code::bad_argument, "roots: g must have size num_roots = " + std::to_string(num_roots()));
  instance_->a->roots(t, y, yp, g);
}

StepEffects Problem::accept_step(double t, std::span<const double> y, std::span<const double> yp) {
  check_sizes(t, y, yp, "accept_step");
  StepEffects e;
  e.pattern_changed = instance_->a->accept_step(t, y, yp);
  e.restart = instance_->a->take_restart_request();
  return e;
}

void Problem::reset() {
  instance_ = build_();
  mass_.reset();
}

const std::vector<std::string>& Problem::observable_names() const { return instance_->names; }

void Problem::observe(double t, std::span<const double> y, std::span<const double> yp, std::span<double> values) {
  check_sizes(t, y, yp, "observe");
  if (values.size() != instance_->names.size())
    throw ProblemError(Code::bad_argument, "observe: values must have size " + std::to_string(instance_->names.size()));
  instance_->observe(t, y, yp, values.data());
}

// The factorisation of dF/dy' for the explicit form, kept while its values do not change
// (a constant mass matrix: every problem without finite rotations; a rigid body's changes
// with its orientation and is refactorised).
struct Problem::MassFactor {
  std::vector<double> values;  // dF/dy' in the assembler's pattern
  std::uint64_t epoch = ~0ull;
  Eigen::PartialPivLU<Eigen::MatrixXd> dense;
  Eigen::SparseLU<SparseMatrix> sparse;
  bool use_dense = true;
  std::vector<double> j0, j1;
};

namespace {

// dF/dy (in f.j0) and dF/dy' (f.j1) at (t, y, yp); refactorises dF/dy' when it changed.
void factor_mass(Problem::MassFactor& f, Assembler& a, double t, std::span<const double> y,
                 std::span<const double> yp) {
  split_jacobian(a, t, y, yp, f.j0, f.j1, "rhs");
  if (f.epoch == a.pattern_generation() && f.values == f.j1) return;
  f.values = f.j1;
  f.epoch = a.pattern_generation();
  const SparseMatrix m = to_sparse(a, f.j1);
  f.use_dense = a.size() <= 400;
  bool singular = false;
  if (f.use_dense) {
    f.dense.compute(Eigen::MatrixXd(m));
    singular = !(std::abs(f.dense.determinant()) > 0.0);
  } else {
    f.sparse.compute(m);
    singular = f.sparse.info() != Eigen::Success;
  }
  if (singular) {
    f.epoch = ~0ull;
    throw ProblemError(Code::evaluation_failed, "rhs: dF/dy' is singular at t = " + std::to_string(t));
  }
}

template <class Rhs>
auto solve_mass(const Problem::MassFactor& f, const Rhs& b) {
  return f.use_dense ? Eigen::MatrixXd(f.dense.solve(b)) : Eigen::MatrixXd(f.sparse.solve(b));
}

}  // namespace

void Problem::rhs(double t, std::span<const double> y, std::span<double> yp) {
  if (instance_->has_algebraic)
    throw ProblemError(Code::not_available, "rhs: the problem has algebraic components (ids == 0): dF/dy' is singular");
  const auto n = static_cast<std::size_t>(size());
  if (y.size() != n || yp.size() != n)
    throw ProblemError(Code::bad_argument, "rhs: y and y' must have size " + std::to_string(n));
  if (!std::isfinite(t)) throw ProblemError(Code::bad_argument, "rhs: t is not finite");
  check_finite(y, "y", "rhs");
  Assembler& a = *instance_->a;
  if (!mass_) mass_ = std::make_unique<MassFactor>();
  // q' = v exactly (F_q = q' - v): components that read the rates of q (contact damping,
  // friction on a slip rate) then see the consistent ones from the start.
  std::fill(yp.begin(), yp.end(), 0.0);
  for (int d = 0; d < a.num_dofs(); ++d)
    yp[static_cast<std::size_t>(a.q_index(d))] = y[static_cast<std::size_t>(a.v_index(d))];
  std::vector<double> F(n);
  const auto evaluate = [&] {
    const EvalStatus st = a.residual(t, y, yp, F);
    if (st == EvalStatus::fatal)
      throw ProblemError(Code::evaluation_failed, "rhs: the residual failed at t = " + std::to_string(t));
    if (st == EvalStatus::recoverable)
      throw ProblemError(Code::recoverable, "rhs: " + a.last_rejecting_component() + " rejected the state at t = " +
                                                std::to_string(t) + " (recoverable: retry with a shorter step)");
  };
  evaluate();
  const double tol = 1e-9 * (1.0 + max_abs(F));
  // F is linear in v' and z' for every component (mass matrices, rate laws): one Newton
  // step is exact up to roundoff; the residual after it is checked, and more steps taken
  // (each with a fresh dF/dy') where some component is not.
  constexpr int kMaxNewton = 8;
  for (int it = 0; it < kMaxNewton; ++it) {
    factor_mass(*mass_, a, t, y, yp);
    const Eigen::MatrixXd d = solve_mass(*mass_, Eigen::Map<const Eigen::VectorXd>(F.data(), static_cast<Eigen::Index>(n)));
    for (std::size_t k = 0; k < n; ++k) yp[k] -= d(static_cast<Eigen::Index>(k), 0);
    evaluate();
    if (max_abs(F) <= tol) return;
  }
  throw ProblemError(Code::evaluation_failed, "rhs: F(t, y, y') = 0 not solved for y' (|F| = " +
                                                  std::to_string(max_abs(F)) + " after " + std::to_string(kMaxNewton) + " Newton steps)");
}

void Problem::rhs_jacobian(double t, std::span<const double> y, Eigen::MatrixXd& J) {
  const auto n = static_cast<std::size_t>(size());
  std::vector<double> yp(n);
  rhs(t, y, yp);
  factor_mass(*mass_, *instance_->a, t, y, yp);
  J = -solve_mass(*mass_, Eigen::MatrixXd(to_sparse(*instance_->a, mass_->j0)));
}

IntegratorOptions Problem::integrator_options(const SolveRequest& r) const {
  IntegratorMethod m;
  const bool hht = r.integrator == "hht";
  if (hht) {
    m = IntegratorMethod::newmark;
  } else if (!parse_integrator_method(r.integrator, &m)) {
    throw ProblemError(Code::bad_argument, "integrator '" + r.integrator + "' is not one of ida, newmark, hht");
  }
  IntegratorOptions o = choose_integrator(m, instance_->ida, instance_->newmark);
  std::visit([&](auto& x) { x.t_start = instance_->t0, x.t_end = instance_->t1; }, o);
  if (hht) std::get<NewmarkOptions>(o).hht_alpha = -0.05;
  for (const auto& [name, value] : r.options) set_option(o, name, value);
  std::string why;
  const bool valid = std::visit([&](auto& x) { return x.IsValid(&why); }, o);
  if (!valid) throw ProblemError(Code::bad_argument, std::string("invalid ") + to_string(m) + " options: " + why);
  return o;
}

ProblemSolution Problem::solve(const SolveRequest& request) const {
  const IntegratorOptions o = integrator_options(request);
  std::unique_ptr<Instance> fresh = build_();
  ProblemSolution s;
  Recorder rec(*fresh, s);
  std::vector<double> y = fresh->y0, yp = fresh->yp0;
  s.summary = run_integrator(o, *fresh->a, y, yp, &rec);
  return s;
}

Problem::Problem(Problem&&) noexcept = default;
Problem& Problem::operator=(Problem&&) noexcept = default;
Problem::~Problem() = default;

}  // namespace railquake
