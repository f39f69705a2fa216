#include "railquake/analysis/modal.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>
#include <unordered_set>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>

namespace railquake {

const char* to_string(ModalStatus s) {
  switch (s) {
    case ModalStatus::completed: return "completed";
    case ModalStatus::invalid_options: return "invalid_options";
    case ModalStatus::evaluation_failure: return "evaluation_failure";
    case ModalStatus::singular_system: return "singular_system";
    case ModalStatus::eigensolver_failure: return "eigensolver_failure";
  }
  return "unknown";
}

const char* to_string(ModeKind k) {
  switch (k) {
    case ModeKind::oscillatory: return "oscillatory";
    case ModeKind::non_oscillatory: return "non_oscillatory";
    case ModeKind::zero: return "zero";
  }
  return "unknown";
}

bool ModalOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) { if (error) *error = m; return false; };
  if (!(max_frequency_hz > 0.0))  // NaN fails too; +inf is allowed (no cutoff)
    return fail("max_frequency_hz (" + std::to_string(max_frequency_hz) + ") must be > 0");
  if (zero_eigenvalue_threshold &&
      (!(*zero_eigenvalue_threshold >= 0.0) || !std::isfinite(*zero_eigenvalue_threshold)))
    return fail("zero_eigenvalue_threshold (" + std::to_string(*zero_eigenvalue_threshold) +
                ") must be finite and >= 0");
  if (growth_rate_threshold &&
      (!(*growth_rate_threshold >= 0.0) || !std::isfinite(*growth_rate_threshold)))
    return fail("growth_rate_threshold (" + std::to_string(*growth_rate_threshold) +
                ") must be finite and >= 0");
  if (!(symmetry_tolerance > 0.0 && symmetry_tolerance < 1.0))
    return fail("symmetry_tolerance (" + std::to_string(symmetry_tolerance) +
                ") must be in (0, 1)");
  std::unordered_set<std::string> seen;
  for (const std::string& d : dofs) {
    if (d.empty()) return fail("dofs: an empty DOF name");
    if (!seen.insert(d).second) return fail("dofs: '" + d + "' is listed twice");
  }
  return true;
}

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kTwoPi = 2.0 * std::numbers::pi;
using cd = std::complex<double>;

double max_abs(const Eigen::MatrixXd& X) { return X.size() ? X.cwiseAbs().maxCoeff() : 0.0; }

// max |X - X^T| / max |X| (0 for a zero matrix).
double asymmetry(const Eigen::MatrixXd& X) {
  const double scale = max_abs(X);
  if (scale == 0.0) return 0.0;
  return max_abs(X - X.transpose()) / scale;
}

std::string status_text(EvalStatus s) {
  return s == EvalStatus::fatal ? "fatal" : s == EvalStatus::recoverable ? "recoverable" : "ok";
}

// A pencil E x' + J x = 0 over some of the variables.
struct Pencil {
  Eigen::MatrixXd E, J;
  std::vector<int> origin;  // per column (variable): its position in the starting pencil
};

Eigen::MatrixXd take(const Eigen::MatrixXd& X, const std::vector<int>& rows,
                     const std::vector<int>& cols) {
  Eigen::MatrixXd Y(rows.size(), cols.size());
  for (std::size_t j = 0; j < cols.size(); ++j)
    for (std::size_t i = 0; i < rows.size(); ++i) Y(i, j) = X(rows[i], cols[j]);
  return Y;
}

// Exact elimination of the (row, column) pairs `elim_rows` x `elim_cols`, whose rows and
// columns of E are zero: with x_a = -J_aa^-1 J_ad x_d the pencil becomes
// E_dd x_d' + (J_dd - J_da J_aa^-1 J_ad) x_d = 0 (the Schur complement; no lambda appears in
// the eliminated equations, so nothing is approximated). Rows and columns kept are those
// not eliminated, in order; returns false when J_aa is singular (index > 1).
bool schur_eliminate(Pencil& p, const std::vector<int>& elim_rows,
                     const std::vector<int>& elim_cols) {
  const int n = static_cast<int>(p.E.rows());
  std::vector<char> row_out(n, 0), col_out(n, 0);
  for (int r : elim_rows) row_out[r] = 1;
  for (int c : elim_cols) col_out[c] = 1;
  std::vector<int> keep_rows, keep_cols;
  for (int i = 0; i < n; ++i) {
    if (!row_out[i]) keep_rows.push_back(i);
    if (!col_out[i]) keep_cols.push_back(i);
  }
  if (elim_rows.empty() && elim_cols.empty()) return true;
  const Eigen::MatrixXd Jaa = take(p.J, elim_rows, elim_cols);
  Eigen::FullPivLU<Eigen::MatrixXd> lu(Jaa);
  if (!lu.isInvertible()) return false;
  Eigen::MatrixXd Jdd = take(p.J, keep_rows, keep_cols);
  const Eigen::MatrixXd Jda = take(p.J, keep_rows, elim_cols);
  const Eigen::MatrixXd Jad = take(p.J, elim_rows, keep_cols);
  Jdd -= Jda * lu.solve(Jad);
  Pencil out;
  out.E = take(p.E, keep_rows, keep_cols);
  out.J = std::move(Jdd);
  // Kept rows and columns pair up in order (the callers eliminate equal counts); origin
  // follows the columns (the variables).
  for (int c : keep_cols) out.origin.push_back(p.origin[c]);
  p = std::move(out);
  return true;
}

// Parlett & Reinsch (1969) balancing by powers of 2 (Numerical Recipes 11.5 `balanc`,
// LAPACK dgebal without permutation): A <- D^-1 A D with row and column 1-norms equalised.
// It is exact in floating point and keeps the eigenvalues; it matters here because q and v
// rows differ by w^2 (1 vs 1e8 on a rail), which would otherwise cost digits in low modes.
Eigen::VectorXd balance(Eigen::MatrixXd& A) {
  const int n = static_cast<int>(A.rows());
  Eigen::VectorXd d = Eigen::VectorXd::Ones(n);
  constexpr double radix = 2.0, radix2 = radix * radix;
  for (int sweep = 0; sweep < 100; ++sweep) {
    bool done = true;
    for (int i = 0; i < n; ++i) {
      double c = A.col(i).cwiseAbs().sum() - std::abs(A(i, i));
      double r = A.row(i).cwiseAbs().sum() - std::abs(A(i, i));
      if (c == 0.0 || r == 0.0) continue;
      const double s = c + r;
      double f = 1.0, g = r / radix;
      while (c < g) { f *= radix; c *= radix2; }
      g = r * radix;
      while (c > g) { f /= radix; c /= radix2; }
      if ((c + r) / f < 0.95 * s) {
        done = false;
        d[i] *= f;
        A.row(i) /= f;
        A.col(i) *= f;
      }
    }
    if (done) break;
  }
  return d;
}

Eigen::VectorXd kinetic_share(const Eigen::VectorXcd& shape, const Eigen::VectorXd& mass_diag) {
  Eigen::VectorXd w(shape.size());
  double total = 0.0;
  for (Eigen::Index i = 0; i < shape.size(); ++i) {
    w[i] = std::norm(shape[i]) * std::max(mass_diag[i], 0.0);
    total += w[i];
  }
  if (!(total > 0.0)) {  // no positive mass on the shape: plain amplitude share
    for (Eigen::Index i = 0; i < shape.size(); ++i) w[i] = std::norm(shape[i]);
    total = w.sum();
  }
  if (total > 0.0) w /= total;
  return w;
}

}  // namespace

LinearisedSystem linearise(Assembler& a, double t, std::span<const double> y,
                           std::span<const double> yp, const ModalOptions& options) {
  LinearisedSystem L;
  auto fail = [&](ModalStatus s, std::string m) {
    L.status = s;
    L.message = std::move(m);
    return L;
  };
  std::string why;
  if (!options.IsValid(&why)) return fail(ModalStatus::invalid_options, why);
  const auto N = static_cast<std::size_t>(a.size());
  if (y.size() != N || yp.size() != N)
    return fail(ModalStatus::invalid_options,
                "state vectors have size " + std::to_string(y.size()) + " and " +
                    std::to_string(yp.size()) + ", the system has " + std::to_string(N));
  if (!std::isfinite(t)) return fail(ModalStatus::invalid_options, "t must be finite");

  const System& sys = a.system();
  const int nd_all = a.num_dofs();
  // Retained DOFs, in System order.
  std::vector<char> keep(nd_all, options.dofs.empty() ? 1 : 0);
  for (const std::string& name : options.dofs) {
    const auto d = sys.find_dof(name);
    if (!d) return fail(ModalStatus::invalid_options, "dofs: no DOF named '" + name + "'");
    keep[*d] = 1;
  }
  for (DofId d = 0; d < nd_all; ++d)
    if (keep[d]) {
      L.dof_ids.push_back(d);
      L.dof_names.push_back(sys.dof_name(d));
    }
  const int n = L.num_dofs();

  a.reset_to_time(t);
  // J0 = dF/dy. E = dF/dy' from two evaluations: J is linear in cj, so (J(s) - J(0)) / s is
  // E up to round-off eps (|J0| / s + |E|) per entry. s = 1 would lose digits of M where
  // C or K dominate an entry (stiffness-proportional damping on a rail: beta K ~ 1e5 vs
  // M ~ 10); s a power of two >= max|J0| / max|E| keeps E to full relative precision and
  // the division exact.
  Eigen::MatrixXd J0, J1, Js;
  EvalStatus st = a.jacobian_dense(t, y, yp, 0.0, J0);
  if (st == EvalStatus::ok) st = a.jacobian_dense(t, y, yp, 1.0, J1);
  if (st != EvalStatus::ok)
    return fail(ModalStatus::evaluation_failure,
                "the Jacobian returned " + status_text(st) + " at the linearisation state");
  Eigen::MatrixXd E = J1 - J0;
  const double ratio = max_abs(J0) / std::max(max_abs(E), std::numeric_limits<double>::min());
  if (ratio > 1.0) {
    const double s = std::exp2(std::ceil(std::log2(ratio)));
    st = a.jacobian_dense(t, y, yp, s, Js);
    if (st != EvalStatus::ok)
      return fail(ModalStatus::evaluation_failure,
                  "the Jacobian returned " + status_text(st) + " at the linearisation state");
    E = (Js - J0) / s;
  }
  if (!J0.allFinite() || !E.allFinite())
    return fail(ModalStatus::evaluation_failure, "the Jacobian has non-finite entries");

  // Positions kept: q and v of retained DOFs, then every internal variable.
  std::vector<int> pos;
  for (DofId d : L.dof_ids) pos.push_back(static_cast<int>(a.q_index(d)));
  for (DofId d : L.dof_ids) pos.push_back(static_cast<int>(a.v_index(d)));
  std::vector<double> mask(N);
  a.differential_mask(mask);
  std::vector<int> algebraic_local;       // positions (in pos) of algebraic internals
  std::vector<std::string> algebraic_names;
  const auto& comps = sys.components();
  for (std::size_t c = 0; c < comps.size(); ++c) {
    const std::string cname = comps[c]->name().empty()
                                  ? std::string(comps[c]->type_name()) + "#" + std::to_string(c)
                                  : comps[c]->name();
    for (int k = 0; k < comps[c]->num_internal(); ++k) {
      const auto zi = a.z_index(static_cast<int>(c), k);
      const std::string zname = cname + ".z" + std::to_string(k);
      if (mask[zi] == 0.0) {
        algebraic_local.push_back(static_cast<int>(pos.size()));
        algebraic_names.push_back(zname);
      } else {
        L.internal_names.push_back(zname);
      }
      pos.push_back(static_cast<int>(zi));
    }
  }
  Pencil p;
  p.E = take(E, pos, pos);
  p.J = take(J0, pos, pos);
  p.origin.resize(pos.size());
  for (std::size_t i = 0; i < pos.size(); ++i) p.origin[i] = static_cast<int>(i);

  // Algebraic internals: their rows and columns of E must vanish (index 1 in the sense of
  // IDA's id vector); then the exact Schur elimination.
  const double e_zero = 64.0 * kEps * max_abs(p.E);
  for (std::size_t k = 0; k < algebraic_local.size(); ++k) {
    const int i = algebraic_local[k];
    if (p.E.row(i).cwiseAbs().maxCoeff() > e_zero || p.E.col(i).cwiseAbs().maxCoeff() > e_zero)
      return fail(ModalStatus::singular_system,
                  "algebraic internal variable '" + algebraic_names[k] +
                      "' has a derivative term (its row or column of dF/dy' is not zero)");
  }
  if (!schur_eliminate(p, algebraic_local, algebraic_local)) {
    std::string names;
    for (const auto& s : algebraic_names) names += (names.empty() ? "" : ", ") + s;
    return fail(ModalStatus::singular_system,
                "the algebraic internal variables (" + names +
                    ") have a singular Jacobian block: the system is not index 1 there");
  }
  L.num_algebraic_eliminated = static_cast<int>(algebraic_local.size());
  L.E = std::move(p.E);
  L.J0 = std::move(p.J);

  L.M = L.E.block(n, n, n, n);
  L.C = L.J0.block(n, n, n, n);
  L.K = L.J0.block(n, 0, n, n);
  L.M_symmetric = asymmetry(L.M) <= options.symmetry_tolerance;
  L.C_symmetric = asymmetry(L.C) <= options.symmetry_tolerance;
  L.K_asymmetry = asymmetry(L.K);
  L.K_symmetric = L.K_asymmetry <= options.symmetry_tolerance;
  if (L.M_symmetric && n > 0) {
    const Eigen::MatrixXd Ms = 0.5 * (L.M + L.M.transpose());
    Eigen::LLT<Eigen::MatrixXd> llt(Ms);
    L.M_positive_definite = llt.info() == Eigen::Success;
  }
  return L;
}

ModalResult modal_analysis(Assembler& a, double t, std::span<const double> y,
                           std::span<const double> yp, const ModalOptions& options) {
  ModalResult R;
  R.linearised = linearise(a, t, y, yp, options);
  const LinearisedSystem& L = R.linearised;
  auto table = std::make_shared<DofTable>();
  table->ids = L.dof_ids;
  table->names = L.dof_names;
  R.dofs = table;
  auto fail = [&](ModalStatus s, std::string m) {
    R.status = s;
    R.message = std::move(m);
    R.max_real_part = std::numeric_limits<double>::quiet_NaN();
    return R;
  };
  if (!L.ok()) return fail(L.status, L.message);
  const int n = L.num_dofs(), m = L.num_internal();
  const int size = 2 * n + m;

  // Massless DOFs (or any other variable whose derivative appears nowhere, paired with an
  // equation that contains no derivative): Schur-eliminate those pairs exactly.
  Pencil p{L.E, L.J0, {}};
  p.origin.resize(size);
  for (int i = 0; i < size; ++i) p.origin[i] = i;
  const double e_zero = 64.0 * kEps * max_abs(p.E);
  std::vector<int> zero_rows, zero_cols;
  for (int i = 0; i < size; ++i) {
    if (p.E.row(i).cwiseAbs().maxCoeff() <= e_zero) zero_rows.push_back(i);
    if (p.E.col(i).cwiseAbs().maxCoeff() <= e_zero) zero_cols.push_back(i);
  }
  auto variable_name = [&](int i) {
    if (i < n) return "q of " + L.dof_names[i];
    if (i < 2 * n) return "v of " + L.dof_names[i - n];
    return L.internal_names[i - 2 * n];
  };
  if (zero_rows.size() != zero_cols.size()) {
    std::string which;
    for (int c : zero_cols) which += (which.empty() ? "" : ", ") + variable_name(c);
    return fail(ModalStatus::singular_system,
                "dF/dy' has " + std::to_string(zero_rows.size()) + " zero rows and " +
                    std::to_string(zero_cols.size()) + " zero columns (" + which +
                    "): not an index-1 system");
  }
  if (!zero_rows.empty() && !schur_eliminate(p, zero_rows, zero_cols)) {
    std::string which;
    for (int c : zero_cols) which += (which.empty() ? "" : ", ") + variable_name(c);
    return fail(ModalStatus::singular_system,
                "cannot eliminate " + which +
                    " (a massless DOF needs a damper on it: on springs only it is index 2)");
  }
  Eigen::MatrixXd A;
  if (p.E.size() > 0) {  // (Eigen's LU asserts on an empty matrix)
    Eigen::FullPivLU<Eigen::MatrixXd> lu_e(p.E);
    if (!lu_e.isInvertible())
      return fail(ModalStatus::singular_system,
                  "dF/dy' is singular after eliminating the algebraic part (rank " +
                      std::to_string(lu_e.rank()) + " of " + std::to_string(p.E.rows()) + ")");
    A = -lu_e.solve(p.J);
  }
  const int na = static_cast<int>(A.rows());
  const Eigen::VectorXd D = balance(A);
  Eigen::VectorXcd lambda;
  Eigen::MatrixXcd V;
  if (na > 0) {
    Eigen::EigenSolver<Eigen::MatrixXd> es(A, true);
    if (es.info() != Eigen::Success)
      return fail(ModalStatus::eigensolver_failure, "Eigen::EigenSolver did not converge");
    lambda = es.eigenvalues();
    V = D.asDiagonal() * es.eigenvectors();  // back from the balanced coordinates
  }
  // A backward-stable eigensolver perturbs each simple eigenvalue by about eps ||A||:
  // 100x that separates "neutral" from "growing". A defective double root at 0 (a free rigid
  // body) is split by about sqrt(eps ||A||); 100x that is clear of it and far below any
  // physical mode.
  const double norm_a = na ? A.cwiseAbs().colwise().sum().maxCoeff() : 0.0;
  R.zero_threshold = options.zero_eigenvalue_threshold ? *options.zero_eigenvalue_threshold
                                                       : 100.0 * std::sqrt(kEps * norm_a);
  R.growth_rate_threshold = options.growth_rate_threshold ? *options.growth_rate_threshold
                                                          : 100.0 * kEps * norm_a;

  // Where q and z_d sit in the reduced state (q is never eliminated: E has I on it).
  std::vector<int> q_at(n, -1), z_at(m, -1);
  for (int k = 0; k < na; ++k) {
    const int o = p.origin[k];
    if (o < n) q_at[o] = k;
    else if (o >= 2 * n) z_at[o - 2 * n] = k;
  }
  const Eigen::VectorXd mass_diag = L.M.diagonal();

  for (int k = 0; k < na; ++k) {
    const std::complex<double> lam = lambda[k];
    R.eigenvalues.push_back(lam);
    const double mag = std::abs(lam);
    const bool is_zero = mag <= R.zero_threshold;
    if (is_zero) ++R.num_zero_eigenvalues;
    else R.max_real_part = std::max(R.max_real_part, lam.real());
    if (lam.imag() < 0.0) continue;  // the conjugate of a reported pair
    Mode mode;
    mode.eigenvalue = lam;
    mode.kind = is_zero ? ModeKind::zero
                        : lam.imag() > 0.0 ? ModeKind::oscillatory : ModeKind::non_oscillatory;
    mode.frequency_hz = mag / kTwoPi;
    if (mode.frequency_hz > options.max_frequency_hz) continue;
    mode.damped_frequency_hz = std::abs(lam.imag()) / kTwoPi;
    mode.damping_ratio = is_zero ? std::numeric_limits<double>::quiet_NaN() : -lam.real() / mag;
    Eigen::VectorXcd qpart(n), zpart(m);
    for (int i = 0; i < n; ++i) qpart[i] = V(q_at[i], k);
    for (int j = 0; j < m; ++j) zpart[j] = z_at[j] >= 0 ? V(z_at[j], k) : 0.0;
    Eigen::Index iq = 0, iz = 0;
    const double qmax = n ? qpart.cwiseAbs().maxCoeff(&iq) : 0.0;
    if (m) zpart.cwiseAbs().maxCoeff(&iz);
    // v = lambda q, so |q| max(1, |lambda|) is the mechanical part's size; 1e-10 of the
    // whole eigenvector is round-off level for a mechanical part that is really absent.
    const double xmax = V.col(k).cwiseAbs().maxCoeff();
    mode.internal_dominated = n == 0 || (m > 0 && qmax * std::max(1.0, mag) <= 1e-10 * xmax);
    const std::complex<double> pivot = mode.internal_dominated ? zpart[iz] : qpart[iq];
    mode.shape = qpart / pivot;
    mode.internal_shape = zpart / pivot;
    // x / x in complex arithmetic is 1 only to round-off: make the pivot exactly 1.
    if (mode.internal_dominated) mode.internal_shape[iz] = 1.0;
    else mode.shape[iq] = 1.0;
    if (mode.kind != ModeKind::oscillatory) {
      // A real eigenvalue has a real eigenvector: drop the round-off imaginary part.
      mode.shape = mode.shape.real().cast<std::complex<double>>();
      mode.internal_shape = mode.internal_shape.real().cast<std::complex<double>>();
    }
    mode.participation = kinetic_share(mode.shape, mass_diag);
    mode.dofs = table;
    R.modes.push_back(std::move(mode));
  }
  auto by_magnitude = [](std::complex<double> x, std::complex<double> y) {
    if (std::abs(x) != std::abs(y)) return std::abs(x) < std::abs(y);
    if (x.real() != y.real()) return x.real() < y.real();
    return x.imag() < y.imag();
  };
  std::sort(R.eigenvalues.begin(), R.eigenvalues.end(), by_magnitude);
  // std::sort on indices with the index as last key: deterministic like a stable sort, but
  // without std::stable_sort's temporary buffer (libstdc++ 12 allocates it with a nothrow
  // new that ASan reports as an alloc-dealloc mismatch in the sanitize build).
  {
    std::vector<std::size_t> order(R.modes.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](std::size_t i, std::size_t j) {
      const cd x = R.modes[i].eigenvalue, y = R.modes[j].eigenvalue;
      if (by_magnitude(x, y)) return true;
      if (by_magnitude(y, x)) return false;
      return i < j;
    });
    std::vector<Mode> sorted;
    sorted.reserve(order.size());
    for (std::size_t i : order) sorted.push_back(std::move(R.modes[i]));
    R.modes = std::move(sorted);
  }

  // Undamped modes.
  if (!options.compute_undamped) {
    R.undamped_note = "not requested";
  } else if (n == 0) {
    R.undamped_note = "no mechanical DOF retained";
  } else if (!L.M_symmetric) {
    R.undamped_note = "M is not symmetric: undamped modes skipped";
  } else if (!L.K_symmetric) {
    char buf[160];
    std::snprintf(buf, sizeof buf,
                  "K is not symmetric (max|K - K^T| / max|K| = %.3g, e.g. creep forces): "
                  "undamped modes skipped; the state-space modes are complete",
                  L.K_asymmetry);
    R.undamped_note = buf;
  } else if (!L.M_positive_definite) {
    R.undamped_note = "M is not positive definite (a massless DOF?): undamped modes skipped";
  } else {
    const Eigen::MatrixXd Ms = 0.5 * (L.M + L.M.transpose());
    const Eigen::MatrixXd Ks = 0.5 * (L.K + L.K.transpose());
    Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> gs(
        Ks, Ms, Eigen::ComputeEigenvectors | Eigen::Ax_lBx);
    if (gs.info() != Eigen::Success) {
      R.undamped_note = "the generalised symmetric eigensolver failed";
    } else {
      R.undamped_computed = true;
      R.undamped_note = "K phi = w^2 M phi (C ignored)";
      if (m > 0) R.undamped_note += "; differential internal variables held (instantaneous K)";
      if (L.num_algebraic_eliminated > 0)
        R.undamped_note += "; algebraic internal variables condensed (Schur complement)";
      for (int k = 0; k < n; ++k) {
        UndampedMode u;
        u.omega_squared = gs.eigenvalues()[k];
        u.frequency_hz = std::sqrt(std::max(u.omega_squared, 0.0)) / kTwoPi;
        if (u.frequency_hz > options.max_frequency_hz) continue;
        Eigen::VectorXd phi = gs.eigenvectors().col(k);
        Eigen::Index imax = 0;
        phi.cwiseAbs().maxCoeff(&imax);
        phi /= phi[imax];
        u.modal_mass = phi.dot(Ms * phi);
        u.modal_stiffness = phi.dot(Ks * phi);
        u.shape = std::move(phi);
        R.undamped_modes.push_back(std::move(u));
      }
    }
  }
  return R;
}

double max_real_part(Assembler& a, double t, std::span<const double> y,
                     std::span<const double> yp, const ModalOptions& options) {
  ModalOptions o = options;
  o.compute_undamped = false;
  const ModalResult r = modal_analysis(a, t, y, yp, o);
  return r.ok() ? r.max_real_part : std::numeric_limits<double>::quiet_NaN();
}

std::vector<DofParticipation> dominant_dofs(const Mode& mode, int k) {
  std::vector<DofParticipation> all;
  const auto n = mode.shape.size();
  for (Eigen::Index i = 0; i < n; ++i) {
    DofParticipation d;
    if (mode.dofs && i < static_cast<Eigen::Index>(mode.dofs->ids.size())) {
      d.dof = mode.dofs->ids[i];
      d.name = mode.dofs->names[i];
    } else {
      d.dof = static_cast<DofId>(i);
    }
    d.share = i < mode.participation.size() ? mode.participation[i] : 0.0;
    d.amplitude = std::abs(mode.shape[i]);
    all.push_back(std::move(d));
  }
  // Largest share first; ties in DOF order (std::sort with a total order, see above).
  std::sort(all.begin(), all.end(), [](const DofParticipation& x, const DofParticipation& y) {
    if (x.share != y.share) return x.share > y.share;
    return x.dof < y.dof;
  });
  if (k < 0) k = 0;
  if (static_cast<std::size_t>(k) < all.size()) all.resize(k);
  return all;
}

std::string ModalResult::report() const {
  std::ostringstream out;
  char buf[256];
  out << "Modal analysis: " << to_string(status);
  if (!message.empty()) out << " (" << message << ")";
  out << "\n";
  if (!ok()) return out.str();
  const LinearisedSystem& L = linearised;
  out << "  DOFs " << L.num_dofs() << ", differential internal variables " << L.num_internal()
      << ", algebraic eliminated " << L.num_algebraic_eliminated << "; M "
      << (L.M_symmetric ? "symmetric" : "NOT symmetric")
      << (L.M_positive_definite ? " positive definite" : "") << ", C "
      << (L.C_symmetric ? "symmetric" : "NOT symmetric") << ", K "
      << (L.K_symmetric ? "symmetric" : "NOT symmetric") << "\n";
  std::snprintf(buf, sizeof buf,
                "  eigenvalues %zu (zero: %d, threshold %.3g rad/s); max Re(lambda) %.6g 1/s "
                "(growth threshold %.3g): %s\n",
                eigenvalues.size(), num_zero_eigenvalues, zero_threshold, max_real_part,
                growth_rate_threshold, stable() ? "stable" : "UNSTABLE");
  out << buf;
  out << "   #  kind             f [Hz]      f_d [Hz]    zeta         Re(lambda)    "
         "Im(lambda)    dominant DOFs (kinetic share)\n";
  for (std::size_t i = 0; i < modes.size(); ++i) {
    const Mode& md = modes[i];
    char zeta[32] = "-";  // undefined for a zero eigenvalue
    if (!std::isnan(md.damping_ratio)) std::snprintf(zeta, sizeof zeta, "%.4g", md.damping_ratio);
    std::snprintf(buf, sizeof buf, "%4zu  %-15s  %-10.5g  %-10.5g  %-11s  %-12.5g  %-12.5g  ",
                  i + 1, to_string(md.kind), md.frequency_hz, md.damped_frequency_hz, zeta,
                  md.eigenvalue.real(), md.eigenvalue.imag());
    out << buf;
    if (md.internal_dominated) out << "[internal variables] ";
    bool first = true;
    for (const DofParticipation& d : dominant_dofs(md, 3)) {
      std::snprintf(buf, sizeof buf, "%s%s %.2f", first ? "" : ", ", d.name.c_str(), d.share);
      out << buf;
      first = false;
    }
    out << "\n";
  }
  out << "  undamped: " << undamped_note << "\n";
  if (undamped_computed) {
    out << "   #  f [Hz]      w^2 [1/s^2]   modal mass    dominant DOF\n";
    for (std::size_t i = 0; i < undamped_modes.size(); ++i) {
      const UndampedMode& u = undamped_modes[i];
      Eigen::Index imax = 0;
      u.shape.cwiseAbs().maxCoeff(&imax);
      std::snprintf(buf, sizeof buf, "%4zu  %-10.5g  %-12.5g  %-12.5g  %s\n", i + 1,
                    u.frequency_hz, u.omega_squared, u.modal_mass,
                    dofs ? dofs->names[imax].c_str() : "");
      out << buf;
    }
  }
  return out.str();
}

StabilityBoundary find_stability_boundary(const std::function<double(double)>& margin,
                                          double lo, double hi, double tolerance,
                                          int max_evaluations) {
  StabilityBoundary b;
  b.lo = lo;
  b.hi = hi;
  if (!margin) {
    b.message = "no margin function";
    return b;
  }
  if (!std::isfinite(lo) || !std::isfinite(hi) || !(lo < hi)) {
    b.message = "the bracket must be finite with lo < hi";
    return b;
  }
  if (!(tolerance > 0.0) || !std::isfinite(tolerance)) {
    b.message = "tolerance must be > 0";
    return b;
  }
  if (max_evaluations < 2) {
    b.message = "max_evaluations must be >= 2";
    return b;
  }
  b.margin_lo = margin(lo);
  b.margin_hi = margin(hi);
  b.evaluations = 2;
  if (std::isnan(b.margin_lo) || std::isnan(b.margin_hi)) {
    b.message = "the margin is NaN at an end of the bracket (analysis failed)";
    return b;
  }
  const bool unstable_lo = b.margin_lo > 0.0, unstable_hi = b.margin_hi > 0.0;
  if (unstable_lo == unstable_hi) {
    b.message = std::string("no stability change in the bracket: both ends ") +
                (unstable_lo ? "unstable" : "stable");
    return b;
  }
  while (b.hi - b.lo > tolerance) {
    if (b.evaluations >= max_evaluations) {
      b.parameter = 0.5 * (b.lo + b.hi);
      b.message = "max_evaluations reached before the tolerance";
      return b;
    }
    const double mid = 0.5 * (b.lo + b.hi);
    const double mm = margin(mid);
    ++b.evaluations;
    if (std::isnan(mm)) {
      b.parameter = mid;
      b.message = "the margin is NaN inside the bracket (analysis failed)";
      return b;
    }
    if ((mm > 0.0) == unstable_lo) {
      b.lo = mid;
      b.margin_lo = mm;
    } else {
      b.hi = mid;
      b.margin_hi = mm;
    }
  }
  b.found = true;
  b.parameter = 0.5 * (b.lo + b.hi);
  return b;
}

}  // namespace railquake
