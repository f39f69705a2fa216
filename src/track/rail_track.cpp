#include "railquake/track/rail_track.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "railquake/track/beam_element.h"

namespace railquake {

namespace {

// Local DOF list of a fastener: the rail first, then the deck DOFs (duplicates summed,
// zero coefficients dropped), with the local coefficients [1, -c_1, -c_2, ...].
struct FastenerLayout {
  std::vector<DofId> dofs;
  std::vector<double> coefficients;
};

FastenerLayout layout(DofId rail, const DeckPoint& deck) {
  if (rail < 0) throw std::invalid_argument("fastener: rail DOF must be >= 0");
  FastenerLayout l;
  l.dofs.push_back(rail);
  l.coefficients.push_back(1.0);
  for (const auto& [dof, c] : deck.terms) {
    if (dof < 0)
      throw std::invalid_argument("fastener: deck DOF " + std::to_string(dof) +
                                  " must be >= 0 (the fixed ground is an empty DeckPoint)");
    if (dof == rail)
      throw std::invalid_argument("fastener: deck term on the rail DOF " + std::to_string(rail) +
                                  " itself");
    if (!std::isfinite(c)) throw std::invalid_argument("fastener: deck coefficient must be finite");
    const auto it = std::find(l.dofs.begin() + 1, l.dofs.end(), dof);
    if (it == l.dofs.end()) {
      l.dofs.push_back(dof);
      l.coefficients.push_back(-c);
    } else {
      l.coefficients[static_cast<std::size_t>(it - l.dofs.begin())] -= c;
    }
  }
  // Drop the terms that are (or sum to) zero: they carry no force and no Jacobian entry.
  FastenerLayout out;
  for (std::size_t i = 0; i < l.dofs.size(); ++i)
    if (i == 0 || l.coefficients[i] != 0.0) {
      out.dofs.push_back(l.dofs[i]);
      out.coefficients.push_back(l.coefficients[i]);
    }
  return out;
}

}  // namespace

Fastener::Fastener(DofId rail, DeckPoint deck, double stiffness, double damping)
    : Component({}, 0), k_(stiffness), c_(damping) {
  if (!(stiffness >= 0.0) || !std::isfinite(stiffness))
    throw std::invalid_argument("fastener: stiffness must be >= 0");
  if (!(damping >= 0.0) || !std::isfinite(damping))
    throw std::invalid_argument("fastener: damping must be >= 0");
  FastenerLayout l = layout(rail, deck);
  coefficients_ = std::move(l.coefficients);
  set_dofs(std::move(l.dofs));
}

void Fastener::relocate(const DeckPoint& deck) {
  FastenerLayout l = layout(rail_dof(), deck);
  coefficients_ = std::move(l.coefficients);
  set_dofs(std::move(l.dofs));
}

std::vector<std::pair<int, int>> Fastener::jacobian_structure() const {
  // Rows: every local DOF; columns: q where k != 0, v where c != 0 (the outer product of the
  // coefficients is dense among the fastener's own DOFs).
  const int nd = num_dofs();
  std::vector<std::pair<int, int>> s;
  s.reserve(static_cast<std::size_t>(2 * nd * nd));
  for (int i = 0; i < nd; ++i)
    for (int j = 0; j < nd; ++j) {
      if (k_ != 0.0) s.emplace_back(i, j);
      if (c_ != 0.0) s.emplace_back(i, nd + j);
    }
  return s;
}

EvalStatus Fastener::DoResidual(const LocalState& s, LocalVector r) const {
  const int nd = num_dofs();
  double d = 0.0, dv = 0.0;  // q_rail - u_deck, v_rail - v_deck
  for (int i = 0; i < nd; ++i) {
    d += coefficients_[i] * s.q[i];
    dv += coefficients_[i] * s.v[i];
  }
  if (a_ != 0.0 || b_ != 0.0) {
    d += a_ + b_ * (s.t - t_a_);
    dv += b_;
  }
  const double f = k_ * d + c_ * dv;  // on the rail row; -c_j f on deck row j
  for (int i = 0; i < nd; ++i) r[i] = coefficients_[i] * f;
  return EvalStatus::ok;
}

EvalStatus Fastener::DoJacobian(const LocalState&, double, LocalMatrix J) const {
  const int nd = num_dofs();
  for (int i = 0; i < nd; ++i)
    for (int j = 0; j < nd; ++j) {
      const double a = coefficients_[i] * coefficients_[j];
      J(i, j) = k_ * a;
      J(i, nd + j) = c_ * a;
    }
  return EvalStatus::ok;
}

WinklerFoundation::WinklerFoundation(std::array<DofId, 4> rail, double length,
                                     const DeckPoint& deck_i, const DeckPoint& deck_j,
                                     double stiffness_per_length, double damping_per_length)
    : Component({}, 0), k_(stiffness_per_length), c_(damping_per_length) {
  if (!(length > 0.0) || !std::isfinite(length))
    throw std::invalid_argument("winkler foundation: length must be > 0");
  if (!(k_ >= 0.0) || !std::isfinite(k_))
    throw std::invalid_argument("winkler foundation: stiffness per length must be >= 0");
  if (!(c_ >= 0.0) || !std::isfinite(c_))
    throw std::invalid_argument("winkler foundation: damping per length must be >= 0");
  std::vector<DofId> dofs;
  std::vector<int> shape;  // rail local DOF -> Hermite shape index (0..3)
  for (int a = 0; a < 4; ++a)
    if (rail[static_cast<std::size_t>(a)] >= 0) {
      const DofId d = rail[static_cast<std::size_t>(a)];
      if (std::find(dofs.begin(), dofs.end(), d) != dofs.end())
        throw std::invalid_argument("winkler foundation: rail DOF " + std::to_string(d) +
                                    " repeated");
      dofs.push_back(d);
      shape.push_back(a);
    }
  if (dofs.empty()) throw std::invalid_argument("winkler foundation: no free rail DOF");
  const std::size_t nr = dofs.size();
  // Deck DOFs with their coefficients at end i (a) and end j (b).
  std::vector<DofId> deck;
  std::vector<double> ca, cb;
  auto add = [&](const DeckPoint& p, bool at_i) {
    for (const auto& [dof, c] : p.terms) {
      if (dof < 0)
        throw std::invalid_argument("winkler foundation: deck DOF " + std::to_string(dof) +
                                    " must be >= 0 (the fixed ground is an empty DeckPoint)");
      if (std::find(dofs.begin(), dofs.end(), dof) != dofs.end())
        throw std::invalid_argument("winkler foundation: deck term on the rail DOF " +
                                    std::to_string(dof));
      if (!std::isfinite(c))
        throw std::invalid_argument("winkler foundation: deck coefficient must be finite");
      auto it = std::find(deck.begin(), deck.end(), dof);
      std::size_t m = static_cast<std::size_t>(it - deck.begin());
      if (it == deck.end()) {
        deck.push_back(dof);
        ca.push_back(0.0);
        cb.push_back(0.0);
      }
      (at_i ? ca : cb)[m] += c;
    }
  };
  add(deck_i, true);
  add(deck_j, false);
  std::vector<double> ea, eb;
  for (std::size_t m = 0; m < deck.size(); ++m)
    if (ca[m] != 0.0 || cb[m] != 0.0) {
      dofs.push_back(deck[m]);
      ea.push_back(ca[m]);
      eb.push_back(cb[m]);
    }
  const int n = static_cast<int>(dofs.size());
  // G = int_0^L g g^T dx by 4-point Gauss-Legendre on [0, 1] (exact to degree 7).
  const double r1 = std::sqrt(3.0 / 7.0 - 2.0 / 7.0 * std::sqrt(6.0 / 5.0));
  const double r2 = std::sqrt(3.0 / 7.0 + 2.0 / 7.0 * std::sqrt(6.0 / 5.0));
  const double w1 = (18.0 + std::sqrt(30.0)) / 36.0, w2 = (18.0 - std::sqrt(30.0)) / 36.0;
  const std::array<double, 4> xg{-r2, -r1, r1, r2}, wg{w2, w1, w1, w2};
  G_ = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd g(n);
  for (std::size_t p = 0; p < 4; ++p) {
    const double xi = 0.5 * (1.0 + xg[p]), w = 0.5 * wg[p] * length;
    const Eigen::Vector4d N = BeamElement::shape(xi, length);
    for (std::size_t l = 0; l < nr; ++l) g[static_cast<Eigen::Index>(l)] = N[shape[l]];
    for (std::size_t m = 0; m < ea.size(); ++m)
      g[static_cast<Eigen::Index>(nr + m)] = -((1.0 - xi) * ea[m] + xi * eb[m]);
    G_.noalias() += w * g * g.transpose();
  }
  set_dofs(std::move(dofs));
}

std::vector<std::pair<int, int>> WinklerFoundation::jacobian_structure() const {
  const int nd = num_dofs();
  std::vector<std::pair<int, int>> s;
  s.reserve(static_cast<std::size_t>(2 * nd * nd));
  for (int i = 0; i < nd; ++i)
    for (int j = 0; j < nd; ++j) {
      if (G_(i, j) == 0.0) continue;
      if (k_ != 0.0) s.emplace_back(i, j);
      if (c_ != 0.0) s.emplace_back(i, nd + j);
    }
  return s;
}

EvalStatus WinklerFoundation::DoResidual(const LocalState& s, LocalVector r) const {
  const int nd = num_dofs();
  const Eigen::Map<const Eigen::VectorXd> q(s.q.data(), nd), v(s.v.data(), nd);
  r.noalias() = G_ * (k_ * q + c_ * v);
  return EvalStatus::ok;
}

EvalStatus WinklerFoundation::DoJacobian(const LocalState&, double, LocalMatrix J) const {
  const int nd = num_dofs();
  J.leftCols(nd) = k_ * G_;
  J.middleCols(nd, nd) = c_ * G_;
  return EvalStatus::ok;
}

bool RailTrackOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  auto str = [](double x) { return std::to_string(x); };
  auto positive = [&](double x, const char* name) {
    if (x > 0.0 && std::isfinite(x)) return true;
    fail(std::string(name) + " (" + str(x) + ") must be > 0");
    return false;
  };
  auto non_negative = [&](double x, const char* name) {
    if (x >= 0.0 && std::isfinite(x)) return true;
    fail(std::string(name) + " (" + str(x) + ") must be >= 0");
    return false;
  };
  if (!std::isfinite(x_start) || !std::isfinite(x_end))
    return fail("x_start (" + str(x_start) + ") and x_end (" + str(x_end) + ") must be finite");
  if (!positive(fastener_spacing, "fastener_spacing")) return false;
  if (!(x_end > x_start))
    return fail("x_end (" + str(x_end) + ") must be > x_start (" + str(x_start) + ")");
  const double length = x_end - x_start, n = std::round(length / fastener_spacing);
  if (!(n >= 1.0) || n > 1e8 || std::abs(length - n * fastener_spacing) > 1e-9 * length)
    return fail("x_end (" + str(x_end) + ") must be x_start (" + str(x_start) +
                ") plus a whole number (1 .. 1e8) of fastener_spacing (" + str(fastener_spacing) +
                "), within 1e-9 relative");
  if (!positive(gauge, "gauge") || !positive(young_modulus, "young_modulus") ||
      !positive(inertia_lateral, "inertia_lateral") ||
      !positive(inertia_vertical, "inertia_vertical") ||
      !positive(mass_per_length, "mass_per_length") ||
      !non_negative(stiffness_damping, "stiffness_damping") ||
      !positive(fastener_lateral_stiffness, "fastener_lateral_stiffness") ||
      !positive(fastener_vertical_stiffness, "fastener_vertical_stiffness") ||
      !non_negative(fastener_lateral_damping, "fastener_lateral_damping") ||
      !non_negative(fastener_vertical_damping, "fastener_vertical_damping"))
    return false;
  if (support != RailSupport::discrete && support != RailSupport::winkler)
    return fail("support (" + std::to_string(static_cast<int>(support)) +
                ") must be discrete (0) or winkler (1)");
  const RailWindowOptions& w = window;
  if (!std::isfinite(w.length) || w.length < 0.0)
    return fail("window.length (" + str(w.length) + ") must be >= 0 (0: no window)");
  if (w.length > 0.0) {
    if (!std::isfinite(w.block) || !std::isfinite(w.lower) || !std::isfinite(w.velocity) ||
        !std::isfinite(w.t0))
      return fail("window.block (" + str(w.block) + "), lower (" + str(w.lower) + "), velocity (" +
                  str(w.velocity) + ") and t0 (" + str(w.t0) + ") must be finite");
    const double nodes = std::ceil(w.length / fastener_spacing - 1e-9) + 1.0;
    const double block_nodes = std::round(w.block / fastener_spacing);
    if (!(block_nodes >= 1.0) || block_nodes > nodes - 3.0)
      return fail("window.block (" + str(w.block) + ") must be at least one fastener_spacing (" +
                  str(fastener_spacing) + ") and at most window.length (" + str(w.length) +
                  ") minus two of them");
    if (nodes - 1.0 > n)
      return fail("window.length (" + str(w.length) + ") must be at most the track's length (" +
                  str(length) + ")");
    if (support != RailSupport::discrete)
      return fail("a rail window needs support discrete (winkler pieces are not relocated)");
  }
  return true;
}

// The window's own component: it steps the window on accepted steps. Its DOFs are the deck
// DOFs and every slot's (to read the state of the nodes it re-seats); it evaluates nothing.
class RailWindowComponent final : public Component {
 public:
  RailWindowComponent(RailTrack& track, std::vector<DofId> dofs) : Component(std::move(dofs), 0), track_(track) {
    DofId top = 0;
    for (DofId d : this->dofs()) top = std::max(top, d + 1);
    q_.assign(static_cast<std::size_t>(top), 0.0);
    v_.assign(q_.size(), 0.0);
  }
  std::string_view type_name() const override { return "rail_window"; }
  bool evaluates() const override { return false; }
  std::vector<std::pair<int, int>> jacobian_structure() const override { return {}; }
  bool keeps_step_history() const override { return true; }
  void accept_step(const LocalState& s) override {
    const int p0 = track_.window_p0_at(s.t);
    if (p0 == track_.window_p0_) return;
    for (int i = 0; i < num_dofs(); ++i) {
      q_[static_cast<std::size_t>(dofs()[i])] = s.q[i];
      v_[static_cast<std::size_t>(dofs()[i])] = s.v[i];
    }
    track_.move_window(p0, s.t, q_, v_);
  }
  void reset_to_time(double t) override {
    if (track_.window_p0_at(t) != track_.window_p0_)
      throw std::logic_error("rail window '" + name() + "': the window cannot jump to t = " + std::to_string(t) +
                             " without the state (it moves on accepted steps only)");
  }

 private:
  EvalStatus DoResidual(const LocalState&, LocalVector) const override { return EvalStatus::ok; }
  EvalStatus DoJacobian(const LocalState&, double, LocalMatrix) const override { return EvalStatus::ok; }
  RailTrack& track_;
  std::vector<double> q_, v_;  // by DofId
};

RailTrack::RailTrack(System& system, const std::string& name, const RailTrackOptions& options,
                     const DeckMap& deck)
    : options_(options) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("rail track '" + name + "': " + why);
  if (!deck) throw std::invalid_argument("rail track '" + name + "': no deck map");
  const RailTrackOptions& o = options_;
  num_elements_ = static_cast<int>(std::round((o.x_end - o.x_start) / o.fastener_spacing));
  if (o.window.length > 0.0) {
    build_window(system, name, deck);
    return;
  }
  lines_.reserve(4);
  for (int rail = 0; rail < 2; ++rail)
    for (TrackDirection dir : {TrackDirection::lateral, TrackDirection::vertical}) {
      const bool lat = dir == TrackDirection::lateral;
      const std::string line_name =
          name + (rail == 0 ? ".L" : ".R") + (lat ? ".y" : ".z");
      const BeamSection section{o.young_modulus * (lat ? o.inertia_lateral : o.inertia_vertical),
                                o.mass_per_length, 0.0, o.stiffness_damping};
      const BeamLine& beam = lines_.emplace_back(system, line_name, o.x_start,
                                                 o.fastener_spacing, num_elements_, section,
                                                 BeamSupports{});
      const double k = lat ? o.fastener_lateral_stiffness : o.fastener_vertical_stiffness;
      const double c = lat ? o.fastener_lateral_damping : o.fastener_vertical_damping;
      if (o.support == RailSupport::discrete) {
        for (int i = 0; i < beam.num_nodes(); ++i) {
          auto& f =
              system.add<Fastener>(beam.deflection_dof(i), deck(node_x(i), rail, dir), k, c);
          f.set_name(line_name + ".f" + std::to_string(i));
        }
      } else {
        std::vector<DeckPoint> points;
        points.reserve(static_cast<std::size_t>(beam.num_nodes()));
        for (int i = 0; i < beam.num_nodes(); ++i) points.push_back(deck(node_x(i), rail, dir));
        const double s = o.fastener_spacing;
        for (int e = 0; e < num_elements_; ++e) {
          auto& w = system.add<WinklerFoundation>(
              beam.element_dofs(e), s, points[static_cast<std::size_t>(e)],
              points[static_cast<std::size_t>(e + 1)], k / s, c / s);
          w.set_name(line_name + ".wf" + std::to_string(e));
        }
      }
    }
}

void RailTrack::build_window(System& system, const std::string& name, const DeckMap& deck) {
  const RailTrackOptions& o = options_;
  const double sp = o.fastener_spacing;
  deck_ = deck;
  window_slots_ = static_cast<int>(std::ceil(o.window.length / sp - 1e-9)) + 1;
  window_block_nodes_ = static_cast<int>(std::round(o.window.block / sp));
  const int N = window_slots_;
  // The start node: lower snapped down to a node and clamped to the track (k = 0 at t0).
  window_p_start_ = std::clamp(static_cast<int>(std::floor((o.window.lower - o.x_start) / sp + 1e-9)), 0,
                               num_elements_ + 1 - N);
  window_p0_ = window_p_start_;
  std::vector<DofId> deck_dofs;
  auto note_deck = [&](const DeckPoint& p) {
    for (const auto& [d, c] : p.terms)
      if (std::find(deck_dofs.begin(), deck_dofs.end(), d) == deck_dofs.end()) deck_dofs.push_back(d);
  };
  rings_.reserve(4);
  for (int rail = 0; rail < 2; ++rail)
    for (TrackDirection dir : {TrackDirection::lateral, TrackDirection::vertical}) {
      const bool lat = dir == TrackDirection::lateral;
      const std::string line_name = name + (rail == 0 ? ".L" : ".R") + (lat ? ".y" : ".z");
      const BeamSection section{o.young_modulus * (lat ? o.inertia_lateral : o.inertia_vertical),
                                o.mass_per_length, 0.0, o.stiffness_damping};
      Ring& g = rings_.emplace_back();
      g.rail = rail;
      g.direction = dir;
      g.offset.assign(static_cast<std::size_t>(N), NodeOffset{});
      for (int j = 0; j < N; ++j) {
        g.w.push_back(system.add_dof(line_name + ".w" + std::to_string(j)));
        g.r.push_back(system.add_dof(line_name + ".r" + std::to_string(j)));
      }
      for (int j = 0; j < N; ++j) {
        const int k = (j + 1) % N;
        auto& e = system.add<BeamElement>(std::array<DofId, 4>{g.w[j], g.r[j], g.w[k], g.r[k]}, sp,
                                          section);
        e.set_name(line_name + ".e" + std::to_string(j));
        g.elements.push_back(&e);
      }
      const double k = lat ? o.fastener_lateral_stiffness : o.fastener_vertical_stiffness;
      const double c = lat ? o.fastener_lateral_damping : o.fastener_vertical_damping;
      for (int j = 0; j < N; ++j) {
        auto& f = system.add<Fastener>(g.w[j], deck(node_x(j), rail, dir), k, c);
        f.set_name(line_name + ".f" + std::to_string(j));
        g.fasteners.push_back(&f);
      }
      // Every deck DOF a re-seated node may need, over the whole track.
      for (int p = 0; p <= num_elements_; ++p) note_deck(deck(o.x_start + p * sp, rail, dir));
      g.elements[static_cast<std::size_t>(slot_of(window_p0_ + N - 1))]->set_enabled(false);
    }
  for (const Ring& g : rings_) {
    deck_dofs.insert(deck_dofs.end(), g.w.begin(), g.w.end());
    deck_dofs.insert(deck_dofs.end(), g.r.begin(), g.r.end());
  }
  std::sort(deck_dofs.begin(), deck_dofs.end());
  auto& wc = system.add<RailWindowComponent>(*this, std::move(deck_dofs));
  wc.set_name(name + ".window");
}

int RailTrack::window_p0_at(double t) const {
  const RailWindowOptions& w = options_.window;
  const double travel = std::abs(w.velocity) * (t - w.t0);
  const double block = window_block_nodes_ * options_.fastener_spacing;
  const int k = travel > 0.0 ? static_cast<int>(std::floor(travel / block + 1e-12)) : 0;
  const int p = window_p_start_ + (w.velocity >= 0.0 ? k : -k) * window_block_nodes_;
  return std::clamp(p, 0, num_elements_ + 1 - window_slots_);
}

void RailTrack::move_window(int p0, double t, const std::vector<double>& q, const std::vector<double>& v) {
  const int N = window_slots_, old = window_p0_;
  const double sp = options_.fastener_spacing, x0 = options_.x_start;
  const double x_lo = x0, x_hi = x0 + num_elements_ * sp, h = 1e-3;
  auto value = [](const DeckPoint& p, const std::vector<double>& u) {
    double s = 0.0;
    for (const auto& [d, c] : p.terms) s += c * u[static_cast<std::size_t>(d)];
    return s;
  };
  // The nodes that enter the window (and leave it on the other side): one contiguous range
  // of physical nodes, the whole window when it moved by N or more.
  const int first = p0 > old ? std::max(p0, old + N) : p0;
  const int last = p0 > old ? p0 + N - 1 : std::min(p0 + N - 1, old - 1);
  for (Ring& g : rings_) {
    g.elements[static_cast<std::size_t>(slot_of(old + N - 1))]->set_enabled(true);
    for (int p = first; p <= last; ++p) {
      const std::size_t j = static_cast<std::size_t>(slot_of(p));
      const double x = x0 + p * sp;
      const DeckPoint at = deck_(x, g.rail, g.direction);
      const double xa = std::max(x_lo, x - h), xb = std::min(x_hi, x + h);
      const DeckPoint a = deck_(xa, g.rail, g.direction), b = deck_(xb, g.rail, g.direction);
      // The unloaded rail on the deck at x, as offsets on the slot's own (continuous) state.
      const std::size_t w = static_cast<std::size_t>(g.w[j]), r = static_cast<std::size_t>(g.r[j]);
      NodeOffset& o = g.offset[j];
      o.t = t;
      o.aw = value(at, q) - q[w];
      o.bw = value(at, v) - v[w];
      o.ar = (value(b, q) - value(a, q)) / (xb - xa) - q[r];
      o.br = (value(b, v) - value(a, v)) / (xb - xa) - v[r];
      g.fasteners[j]->relocate(at);
      g.fasteners[j]->set_rail_offset(o.aw, o.bw, o.t);
    }
    // The elements with a re-seated node (physical elements first - 1 .. last) take the
    // offsets of both their nodes.
    for (int pe = first - 1; pe <= last; ++pe) {
      const int e = slot_of(pe);
      const NodeOffset &l = g.offset[static_cast<std::size_t>(e)], &rr = g.offset[static_cast<std::size_t>(slot_of(e + 1))];
      // One time origin per element: the later one, each node's a carried to it.
      const double ta = std::max(l.t, rr.t);
      const Eigen::Vector4d av{l.aw + l.bw * (ta - l.t), l.ar + l.br * (ta - l.t), rr.aw + rr.bw * (ta - rr.t),
                               rr.ar + rr.br * (ta - rr.t)};
      g.elements[static_cast<std::size_t>(e)]->set_offsets(av, Eigen::Vector4d{l.bw, l.br, rr.bw, rr.br}, ta);
    }
    g.elements[static_cast<std::size_t>(slot_of(p0 + N - 1))]->set_enabled(false);
  }
  window_p0_ = p0;
  ++window_steps_;
}

double RailTrack::window_lower() const {
  return windowed() ? options_.x_start + window_p0_ * options_.fastener_spacing : options_.x_start;
}

const BeamLine& RailTrack::line(int rail, TrackDirection direction) const {
  if (rail != 0 && rail != 1) throw std::out_of_range("rail must be 0 (left) or 1 (right)");
  if (windowed())
    throw std::logic_error("a rail window's lines are rings: use deflection_dof / rotation_dof");
  return lines_.at(static_cast<std::size_t>(2 * rail + static_cast<int>(direction)));
}

int RailTrack::num_nodes() const { return windowed() ? window_slots_ : num_elements_ + 1; }

double RailTrack::node_x(int node) const {
  if (node < 0 || node >= num_nodes()) throw std::out_of_range("rail node out of range");
  if (!windowed()) return options_.x_start + node * options_.fastener_spacing;
  // The physical node p in [p0, p0 + N) with p mod N == node.
  const int p = window_p0_ + slot_of(node - window_p0_);
  return options_.x_start + p * options_.fastener_spacing;
}

const RailTrack::Ring& RailTrack::ring(int rail, TrackDirection d) const {
  if (rail != 0 && rail != 1) throw std::out_of_range("rail must be 0 (left) or 1 (right)");
  return rings_.at(static_cast<std::size_t>(2 * rail + static_cast<int>(d)));
}

DofId RailTrack::node_dof(int rail, TrackDirection d, int node, bool rotation) const {
  if (rail != 0 && rail != 1) throw std::out_of_range("rail must be 0 (left) or 1 (right)");
  if (node < 0 || node >= num_nodes()) throw std::out_of_range("rail node out of range");
  if (windowed()) return (rotation ? ring(rail, d).r : ring(rail, d).w)[static_cast<std::size_t>(node)];
  return rotation ? line(rail, d).rotation_dof(node) : line(rail, d).deflection_dof(node);
}

DofId RailTrack::deflection_dof(int rail, TrackDirection d, int node) const { return node_dof(rail, d, node, false); }

DofId RailTrack::rotation_dof(int rail, TrackDirection d, int node) const { return node_dof(rail, d, node, true); }

RailTrack::RailSample RailTrack::sample(int rail, TrackDirection d, double x) const {
  if (rail != 0 && rail != 1) throw std::out_of_range("rail must be 0 (left) or 1 (right)");
  const double sp = options_.fastener_spacing;
  const double x0 = windowed() ? window_lower() : options_.x_start;
  const double x1 = x0 + (windowed() ? window_slots_ - 1 : num_elements_) * sp;
  const double slack = 1e-9 * (options_.x_end - options_.x_start);
  if (!(x >= x0 - slack && x <= x1 + slack))
    throw std::out_of_range("x = " + std::to_string(x) + " is off the rail (" +
                            std::to_string(x0) + " .. " + std::to_string(x1) + ")" +
                            (windowed() ? " (its window now)" : ""));
  x = std::clamp(x, x0, x1);
  RailSample s;
  const int first = static_cast<int>(std::round((x0 - options_.x_start) / sp));
  const int span = static_cast<int>(std::round((x1 - x0) / sp));
  // Element of the grid from x0 (at an interior node the one that starts there, at x1 the last).
  const int local = std::min(static_cast<int>(std::floor((x - x0) / sp)), span - 1);
  s.element = first + local;
  s.length = sp;
  s.x_left = options_.x_start + s.element * sp;
  double xi = std::clamp((x - options_.x_start) / sp - s.element, 0.0, 1.0);
  if (xi < 1e-12) xi = 0.0;  // at a node: n = (1, 0, 0, 0) or (0, 0, 1, 0) exactly
  if (xi > 1.0 - 1e-12) xi = 1.0;
  const double L = sp;
  const Eigen::Vector4d n = BeamElement::shape(xi, L), dn = BeamElement::shape_dx(xi, L);
  if (windowed()) {
    const Ring& g = ring(rail, d);
    const std::size_t a = static_cast<std::size_t>(slot_of(s.element)), b = static_cast<std::size_t>(slot_of(s.element + 1));
    s.dofs = {g.w[a], g.r[a], g.w[b], g.r[b]};
    const NodeOffset &oa = g.offset[a], &ob = g.offset[b];
    s.offset_a = {oa.aw, oa.ar, ob.aw, ob.ar};
    s.offset_b = {oa.bw, oa.br, ob.bw, ob.br};
    s.offset_t = {oa.t, oa.t, ob.t, ob.t};
  } else {
    s.dofs = line(rail, d).element_dofs(s.element);
  }
  for (int k = 0; k < 4; ++k) {
    s.n[static_cast<std::size_t>(k)] = n[k];
    s.dn[static_cast<std::size_t>(k)] = dn[k];
  }
  return s;
}

namespace {

// sum_k c_k y[dofs_k], skipping held DOFs (-1) and zero weights (so that at a node the
// result is that node's DOF bit for bit, whatever the neighbours hold).
double combine(const std::vector<double>& y, const std::array<DofId, 4>& dofs,
               const std::array<double, 4>& c) {
  double u = 0.0;
  for (std::size_t k = 0; k < 4; ++k)
    if (dofs[k] >= 0 && c[k] != 0.0) u += c[k] * y.at(static_cast<std::size_t>(dofs[k]));
  return u;
}

}  // namespace

namespace {

double offset_at(const RailTrack::RailSample& s, std::size_t k, double t) {
  return s.offset_a[k] + s.offset_b[k] * (t - s.offset_t[k]);
}

double combine_at(const std::vector<double>& y, const RailTrack::RailSample& s, const std::array<double, 4>& c,
                  bool rate, double t) {
  double u = combine(y, s.dofs, c);
  for (std::size_t k = 0; k < 4; ++k)
    if (c[k] != 0.0) u += c[k] * (rate ? s.offset_b[k] : offset_at(s, k, t));
  return u;
}

void needs_time(const RailTrack& track) {
  if (track.windowed() && track.window_steps() > 0)
    throw std::logic_error("a rail window's re-seated nodes carry time-dependent offsets: give the time");
}

}  // namespace

double RailTrack::displacement(const std::vector<double>& q, int rail, TrackDirection d, double x) const {
  needs_time(*this);
  return displacement(q, rail, d, x, 0.0);
}

double RailTrack::slope(const std::vector<double>& q, int rail, TrackDirection d, double x) const {
  needs_time(*this);
  return slope(q, rail, d, x, 0.0);
}

double RailTrack::velocity(const std::vector<double>& v, int rail, TrackDirection d, double x) const {
  needs_time(*this);
  return velocity(v, rail, d, x, 0.0);
}

double RailTrack::displacement(const std::vector<double>& q, int rail, TrackDirection d, double x,
                               double t) const {
  const RailSample s = sample(rail, d, x);
  return combine_at(q, s, s.n, false, t);
}

double RailTrack::slope(const std::vector<double>& q, int rail, TrackDirection d, double x, double t) const {
  const RailSample s = sample(rail, d, x);
  return combine_at(q, s, s.dn, false, t);
}

double RailTrack::velocity(const std::vector<double>& v, int rail, TrackDirection d, double x, double t) const {
  const RailSample s = sample(rail, d, x);
  return combine_at(v, s, s.n, true, t);
}

}  // namespace railquake
