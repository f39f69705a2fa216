#include "railquake/contact/post_derailment.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <ceres/jet.h>

namespace railquake {
namespace {

double value_of(double x) { return x; }
template <int N>
double value_of(const ceres::Jet<double, N>& x) { return x.a; }

// A convex piece of the wheel outline in the rail frame, counter-clockwise.
template <class T>
struct Piece {
  static constexpr int kMax = 5;
  std::array<T, kMax> e, h;
  int n = 0;
};

// Range of coordinate X over P ∩ {lo <= Y <= hi} (P convex, vertices X[i], Y[i]): the
// extremes are at vertices inside the strip or where edges cross its lines. false: empty.
template <class T>
bool range_in_strip(const T* X, const T* Y, int n, double lo, double hi, T& xmin, T& xmax) {
  bool found = false;
  auto take = [&](const T& x) {
    if (!found) {
      xmin = x;
      xmax = x;
      found = true;
      return;
    }
    if (value_of(x) < value_of(xmin)) xmin = x;
    if (value_of(x) > value_of(xmax)) xmax = x;
  };
  for (int i = 0; i < n; ++i) {
    const double yi = value_of(Y[i]);
    if (yi >= lo && yi <= hi) take(X[i]);
  }
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    const double ya = value_of(Y[i]), yb = value_of(Y[j]);
    for (double c : {lo, hi}) {
      if (!std::isfinite(c)) continue;
      if ((ya - c) * (yb - c) < 0.0) take(X[i] + (c - Y[i]) * (X[j] - X[i]) / (Y[j] - Y[i]));
    }
  }
  return found;
}

constexpr double kInf = std::numeric_limits<double>::infinity();

enum Group : int { surface_group = 0, rail_group = 1, guide_group = 2 };

// One obstacle box in the rail frame with its contact law.
struct Box {
  double e0, e1, h0, h1;
  double kv, kl, cv, cl;
  double extra_rate = 0.0;  // added to the vertical penetration rate (sleeper sag)
  Group group;
};

std::string number(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}

}  // namespace

bool PostDerailmentParameters::IsValid(std::string* error) const {
  auto fail = [&](const char* field, double value, const std::string& rule) {
    if (error) *error = std::string(field) + " = " + number(value) + " " + rule;
    return false;
  };
  auto positive = [](double x) { return x > 0.0 && std::isfinite(x); };
  auto non_negative = [](double x) { return x >= 0.0 && std::isfinite(x); };
#define RQ_POSITIVE(f) \
  if (!positive(f)) return fail(#f, f, "must be > 0 and finite")
#define RQ_NON_NEGATIVE(f) \
  if (!non_negative(f)) return fail(#f, f, "must be >= 0 and finite")
  RQ_POSITIVE(nominal_radius);
  RQ_POSITIVE(contact_half_distance);
  if (!(tread_gradient >= 0.0 && tread_gradient < 0.2))
    return fail("tread_gradient", tread_gradient, "must be in [0, 0.2)");
  RQ_POSITIVE(flange_height);
  if (!(flange_angle > 0.0 && flange_angle < 1.5707963267948966))
    return fail("flange_angle", flange_angle, "must be in (0, pi/2) rad");
  RQ_NON_NEGATIVE(flange_clearance);
  RQ_POSITIVE(rail_head_width);
  const double e_root = -(0.5 * rail_head_width + flange_clearance);
  if (!(flange_height > -tread_gradient * e_root))
    return fail("flange_height", flange_height,
                "must exceed tread_gradient (rail_head_width / 2 + flange_clearance) = " +
                    number(-tread_gradient * e_root) + " (the tip lies below the flange root)");
  const double e_tip = e_root - (flange_height + tread_gradient * e_root) / std::tan(flange_angle);
  if (!(flange_back_offset > -e_tip) || !std::isfinite(flange_back_offset))
    return fail("flange_back_offset", flange_back_offset,
                "must exceed the flange tip's face end, " + number(-e_tip) +
                    " m inside the contact point (the flange tip needs a width)");
  if (!(wheel_width > flange_back_offset) || !std::isfinite(wheel_width))
    return fail("wheel_width", wheel_width,
                "must exceed flange_back_offset = " + number(flange_back_offset) +
                    " (the outer face lies outside the nominal contact point)");
  RQ_POSITIVE(outline_height);
  if (!(nominal_radius > outline_height))
    return fail("outline_height", outline_height, "must be below nominal_radius = " + number(nominal_radius));
  if (surface != TrackSurface::flat && surface != TrackSurface::sleepers)
    return fail("surface", static_cast<double>(surface), "must be flat or sleepers");
  if (!(surface_depth > flange_height) || !std::isfinite(surface_depth))
    return fail("surface_depth", surface_depth,
                "must exceed flange_height = " + number(flange_height) + " (the surface lies below the flange tip)");
  if (surface == TrackSurface::sleepers) {
    RQ_POSITIVE(sleeper_spacing);
    if (!(sleeper_width > 0.0 && sleeper_width < sleeper_spacing))
      return fail("sleeper_width", sleeper_width, "must be in (0, sleeper_spacing = " + number(sleeper_spacing) + ")");
    RQ_NON_NEGATIVE(ballast_depth);
    if (!std::isfinite(first_sleeper_x)) return fail("first_sleeper_x", first_sleeper_x, "must be finite");
  }
  if (guide != GuideDevice::none && guide != GuideDevice::external && guide != GuideDevice::internal)
    return fail("guide", static_cast<double>(guide), "must be none, external or internal");
  // The external guide's geometry also defines past_guide without a guide.
  RQ_POSITIVE(guide_height);
  RQ_POSITIVE(external_guide_gap);
  RQ_POSITIVE(internal_guide_gap);
  RQ_POSITIVE(guide_width);
  RQ_POSITIVE(surface_stiffness);
  RQ_POSITIVE(rail_vertical_stiffness);
  RQ_POSITIVE(rail_lateral_stiffness);
  RQ_POSITIVE(guide_stiffness);
  if (!(damping_ratio >= 0.0 && damping_ratio < 1.0))
    return fail("damping_ratio", damping_ratio, "must be in [0, 1)");
  RQ_POSITIVE(damping_mass);
  RQ_NON_NEGATIVE(damping_onset_depth);
  RQ_NON_NEGATIVE(friction);
  RQ_POSITIVE(slip_speed);
  RQ_NON_NEGATIVE(corner_blend);
  RQ_POSITIVE(max_penetration);
#undef RQ_POSITIVE
#undef RQ_NON_NEGATIVE
  return true;
}

PostDerailmentGeometry PostDerailmentGeometry::from(const PostDerailmentParameters& p) {
  PostDerailmentGeometry g;
  g.rail_half_width = 0.5 * p.rail_head_width;
  g.e_root = -(g.rail_half_width + p.flange_clearance);
  g.h_root = p.tread_gradient * g.e_root;
  g.h_tip = -p.flange_height;  // below the nominal contact point (see the header)
  g.e_tip = g.e_root - (g.h_root - g.h_tip) / std::tan(p.flange_angle);
  g.e_back = -p.flange_back_offset;
  g.e_out = p.wheel_width - p.flange_back_offset;
  g.h_out = p.tread_gradient * g.e_out;
  g.h_top = p.outline_height;
  g.flange_radius = p.nominal_radius - g.h_tip;
  g.tread_radius = p.nominal_radius - std::min(g.h_root, g.h_out);
  g.surface_h = -p.surface_depth;
  g.guide_h0 = g.surface_h;
  g.guide_h1 = g.surface_h + p.guide_height;
  if (p.guide == GuideDevice::internal) {
    g.guide_e1 = -(g.rail_half_width + p.internal_guide_gap);
    g.guide_e0 = g.guide_e1 - p.guide_width;
    g.past_guide_e = g.guide_e0;
  } else {
    g.guide_e0 = g.rail_half_width + p.external_guide_gap;
    g.guide_e1 = g.guide_e0 + p.guide_width;
    g.past_guide_e = g.guide_e1;
  }
  return g;
}

PostDerailmentContact::PostDerailmentContact(WheelsetDofs w, int side, WheelPath path,
                                             PostDerailmentParameters params,
                                             std::shared_ptr<const RailInput> rails,
                                             const DeckRails* deck)
    : Component({w.y, w.z, w.roll, w.yaw}, 0), side_(side), path_(path), p_(std::move(params)),
      rails_(std::move(rails)), deck_(deck) {
  if (side != 1 && side != -1) throw std::invalid_argument("post-derailment contact: side must be +1 (left) or -1 (right)");
  if (w.y < 0 || w.z < 0 || w.roll < 0 || w.yaw < 0)
    throw std::invalid_argument("post-derailment contact: needs the wheelset's y, z, roll and yaw DOFs");
  if (!(path.speed >= 0.0) || !std::isfinite(path.speed) || !std::isfinite(path.x0) ||
      !std::isfinite(path.t0))
    throw std::invalid_argument("post-derailment contact: wheel speed must be >= 0, x0 and t0 finite");
  if (path.heading != 1 && path.heading != -1)
    throw std::invalid_argument("post-derailment contact: heading must be +1 or -1");
  if (!rails_) throw std::invalid_argument("post-derailment contact: needs a rail input");
  std::string why;
  if (!p_.IsValid(&why)) throw std::invalid_argument("post-derailment parameters: " + why);
  g_ = PostDerailmentGeometry::from(p_);
  if (deck_) {
    follower_ = DeckFollower(deck_, x_at(path_.t0));  // std::out_of_range off the line
    std::vector<DofId> d = {dofs()[0], dofs()[1], dofs()[2], dofs()[3]};
    const DeckRails::Piece& pc = follower_.piece();
    d.insert(d.end(), pc.dofs.begin(), pc.dofs.begin() + pc.count);
    set_dofs(std::move(d));
  }
}

void PostDerailmentContact::update_piece(double t) {
  if (!follower_.active()) return;
  if (!follower_.update(x_at(t))) return;
  std::vector<DofId> d = {dofs()[0], dofs()[1], dofs()[2], dofs()[3]};
  const DeckRails::Piece& pc = follower_.piece();
  d.insert(d.end(), pc.dofs.begin(), pc.dofs.begin() + pc.count);
  set_dofs(std::move(d));
}

void PostDerailmentContact::accept_step(const LocalState& s) {
  // The sides the pushes took at this accepted step (the state of the old deck piece, with
  // the DOFs s was gathered for), then the piece.
  push_sides_ = active_ ? state(s).push_sides : std::array<int, 4>{};
  update_piece(s.t);
  memo_.clear();
}
void PostDerailmentContact::reset_to_time(double t) {
  push_sides_ = {};
  update_piece(t);
  memo_.clear();
}

RailPointMotion PostDerailmentContact::rail(double t) const {
  const double x = x_at(t);
  // As WheelRailContact::rail(): the vehicle's left rail is the line's left running in +x.
  const RailSide line_side = (side_ * path_.heading) > 0 ? RailSide::left : RailSide::right;
  RailPointMotion m = rails_->motion(line_side, x, t, path_.heading * path_.speed);
  m.y *= path_.heading;
  m.vy *= path_.heading;
  return m;
}

void PostDerailmentContact::deck_shape(double t, double* n, double* dn) const {
  follower_.shape(x_at(t), n, dn);
}

template <class T>
EvalStatus PostDerailmentContact::evaluate(double t, const T* q, const T* v, std::array<T, 4>& Q,
                                           PostDerailmentState* out) const {
  using std::cos;
  using std::max;
  using std::min;
  using std::sin;
  using std::sqrt;
  using std::tanh;
  const double s = side_, b = p_.contact_half_distance, r0 = p_.nominal_radius;
  const double V = path_.speed, x = x_at(t), dxdt = path_.heading * V;
  const RailPointMotion rmp = rail(t);
  T yR(rmp.y), zR(rmp.z), vyR(rmp.vy), vzR(rmp.vz);
  int n_deck = 0;
  if (follower_.active()) {
    std::array<double, DeckRails::kMaxTerms> n{}, dn{};
    deck_shape(t, n.data(), dn.data());
    n_deck = follower_.piece().count;
    for (int k = 0; k < n_deck; ++k) {  // line y -> vehicle y: times heading
      const double heading = path_.heading;
      yR += heading * n[k] * q[4 + k];
      vyR += heading * (n[k] * v[4 + k] + dxdt * dn[k] * q[4 + k]);
    }
  }
  const T& y = q[0];
  const T& z = q[1];
  const T& roll = q[2];
  const T& yaw = q[3];
  const T eta = s * (y - yR);
  const T c_roll = cos(roll), s_roll = sin(roll);
  const T rise = z + s * b * s_roll + r0 * (1.0 - c_roll) - zR;  // of the nominal contact point

  // The two convex pieces, turned with the wheelset by its exact roll (as the running
  // contact's contact point, wheel_rail_contact.h): a wheel point at (e, h) in the rail
  // frame sits at r = (s (b + e), h - r0) from the axle; R(roll) r - r moves it.
  const PostDerailmentGeometry& g = g_;
  auto make_piece = [&](std::initializer_list<std::array<double, 2>> pts) {
    Piece<T> P;
    for (const auto& pt : pts) {
      const double ry = s * (b + pt[0]), rz = pt[1] - r0;
      const T dy = c_roll * ry - s_roll * rz - ry, dz = s_roll * ry + c_roll * rz - rz;
      P.e[P.n] = pt[0] + eta + s * dy;
      P.h[P.n] = pt[1] + z - zR + dz;
      ++P.n;
    }
    return P;
  };
  const Piece<T> tread = make_piece({{g.e_root, g.h_root}, {g.e_out, g.h_out}, {g.e_out, g.h_top}, {g.e_root, g.h_top}});
  const Piece<T> flange = make_piece({{g.e_back, g.h_tip}, {g.e_tip, g.h_tip}, {g.e_root, g.h_root},
                                      {g.e_root, g.h_top}, {g.e_back, g.h_top}});
  const std::array<const Piece<T>*, 2> pieces{&flange, &tread};
  const std::array<double, 2> radius{g.flange_radius, g.tread_radius};

  for (T& Qi : Q) Qi = T(0.0);
  std::array<double, 3> normal{0.0, 0.0, 0.0}, depth{0.0, 0.0, 0.0};
  double surface_signed = -kInf;
  double worst_depth = 0.0;
  std::array<int, 4>* sides = out ? &out->push_sides : nullptr;  // filled for state() only
  const double mu = p_.friction, vreg = p_.slip_speed;

  // A force (Fe, Fh) in the rail frame at the rail-frame point (ec, hc) on the wheel.
  auto apply = [&](const T& Fe, const T& Fh, const T& ec, const T& hc) {
    const T dy = yR - y + s * (b + ec);
    const T dz = zR - r0 + hc - z;
    const T Fy = s * Fe;
    Q[0] += Fy;
    Q[1] += Fh;
    Q[2] += dy * Fh - dz * Fy;
  };
  // Velocity of the wheel's material point at (ec, hc) relative to the track, rail frame.
  auto velocity = [&](const T& ec, const T& hc, T& ve, T& vh) {
    const T dy = yR - y + s * (b + ec);
    const T dz = zR - r0 + hc - z;
    ve = s * (v[0] - v[2] * dz - vyR);
    vh = v[1] + v[2] * dy - vzR;
  };

  // The damper grows in with the depth, tanh(d / damping_onset_depth), so that the force is
  // continuous at first touch (0: the plain Kelvin-Voigt law, which jumps to c d').
  auto onset = [&](const T& d) {
    return p_.damping_onset_depth > 0.0 ? T(tanh(d / p_.damping_onset_depth)) : T(1.0);
  };
  auto contact = [&](const Piece<T>& P, const Box& B, bool record_signed) {
    T hmin, hmax;
    if (!range_in_strip(P.h.data(), P.e.data(), P.n, B.e0, B.e1, hmin, hmax)) return;
    const T dv = B.h1 - hmin;
    if (record_signed) surface_signed = std::max(surface_signed, value_of(dv));
    if (value_of(dv) <= 0.0) return;
    T emin, emax;
    if (!range_in_strip(P.e.data(), P.h.data(), P.n, B.h0, B.h1, emin, emax)) return;
    const T dlp = B.e1 - emin, dlm = emax - B.e0;
    if (value_of(dlp) <= 0.0 || value_of(dlm) <= 0.0) return;
    // The side kept from first touch (rail and guide; the surface is a half-space), else
    // the side of the smaller depth.
    const int pair = B.group == surface_group ? -1 : (&P == pieces[0] ? 0 : 2) + (B.group == guide_group ? 1 : 0);
    const int kept = pair >= 0 ? push_sides_[static_cast<std::size_t>(pair)] : 0;
    const bool outwards = kept != 0 ? kept > 0 : value_of(dlp) <= value_of(dlm);
    const T dl = outwards ? dlp : dlm;
    const double dmin = std::min(value_of(dv), value_of(dl));
    depth[B.group] = std::max(depth[B.group], dmin);
    worst_depth = std::max(worst_depth, dmin);
    T wv;
    if (p_.corner_blend > 0.0) {
      wv = 0.5 * (1.0 + tanh((dl - dv) / p_.corner_blend));
    } else {
      wv = T(value_of(dv) <= value_of(dl) ? 1.0 : 0.0);
    }
    const double wv0 = value_of(wv);
    if (pair >= 0 && sides) (*sides)[static_cast<std::size_t>(pair)] = wv0 < 1.0 ? (outwards ? 1 : -1) : 0;
    if (wv0 > 0.0) {  // vertical push, at the middle of P's part below the top
      T a, c;
      range_in_strip(P.e.data(), P.h.data(), P.n, -kInf, B.h1, a, c);
      const T lo = value_of(a) > B.e0 ? a : T(B.e0);
      const T hi = value_of(c) < B.e1 ? c : T(B.e1);
      const T ec = 0.5 * (lo + hi), hc = T(B.h1);
      T ve, vh;
      velocity(ec, hc, ve, vh);
      const T rate = -vh + B.extra_rate;
      T N = B.kv * dv + B.cv * onset(dv) * rate;
      if (value_of(N) > 0.0) {
        N = wv * N;
        const T slide = ve - s * V * yaw;  // s (y' - roll' dz - y_R' - V yaw)
        const T Fe = -mu * N * tanh(slide / vreg);
        apply(Fe, N, ec, hc);
        normal[B.group] += value_of(N);
      }
    }
    if (wv0 < 1.0) {  // lateral push, at the middle of P's part beyond the face
      const T wl = 1.0 - wv;
      T a, c;
      if (outwards) {
        range_in_strip(P.h.data(), P.e.data(), P.n, -kInf, B.e1, a, c);
      } else {
        range_in_strip(P.h.data(), P.e.data(), P.n, B.e0, kInf, a, c);
      }
      const T lo = value_of(a) > B.h0 ? a : T(B.h0);
      const T hi = value_of(c) < B.h1 ? c : T(B.h1);
      const T hc = 0.5 * (lo + hi), ec = T(outwards ? B.e1 : B.e0);
      T ve, vh;
      velocity(ec, hc, ve, vh);
      const double dir = outwards ? 1.0 : -1.0;
      const T rate = -dir * ve;
      T N = B.kl * dl + B.cl * onset(dl) * rate;
      if (value_of(N) > 0.0) {
        N = wl * N;
        const T Fh = -mu * N * tanh(vh / vreg);
        apply(dir * N, Fh, ec, hc);
        normal[B.group] += value_of(N);
      }
    }
  };

  const double zeta = p_.damping_ratio, mref = p_.damping_mass;
  auto damping = [&](double k) { return 2.0 * zeta * std::sqrt(k * mref); };
  constexpr double kFar = 1.0e3;  // m: "unbounded" extents of the surface box

  // Track surface.
  const double ks = p_.surface_stiffness, cs = damping(ks);
  if (p_.surface == TrackSurface::flat) {
    const Box B{-kFar, kFar, g.surface_h - kFar, g.surface_h, ks, ks, cs, cs, 0.0, surface_group};
    for (const Piece<T>* P : pieces) contact(*P, B, true);
  } else {
    const double sp = p_.sleeper_spacing, half = 0.5 * p_.sleeper_width;
    const double reach = std::max(g.flange_radius, g.tread_radius);
    const long k0 = static_cast<long>(std::floor((x - reach - p_.first_sleeper_x) / sp)) - 1;
    const long k1 = static_cast<long>(std::ceil((x + reach - p_.first_sleeper_x) / sp)) + 1;
    for (long k = k0; k <= k1; ++k) {
      const double c = p_.first_sleeper_x + static_cast<double>(k) * sp;
      // Sleeper k's top, then the crib after it.
      const std::array<std::array<double, 3>, 2> intervals{{{c - half, c + half, g.surface_h},
                                                            {c + half, c + sp - half, g.surface_h - p_.ballast_depth}}};
      for (const auto& iv : intervals) {
        double dx = 0.0, ddx_dt = 0.0;
        if (x < iv[0]) {
          dx = iv[0] - x;
          ddx_dt = -dxdt;
        } else if (x > iv[1]) {
          dx = x - iv[1];
          ddx_dt = dxdt;
        }
        for (int i = 0; i < 2; ++i) {
          const double R = radius[static_cast<std::size_t>(i)];
          if (dx >= 0.99 * R) continue;  // out of the disc's reach
          const double root = std::sqrt(R * R - dx * dx);
          const double sag = R - root, dsag_dt = dx / root * ddx_dt;
          const double top = iv[2] - sag;
          const Box B{-kFar, kFar, top - kFar, top, ks, ks, cs, cs, -dsag_dt, surface_group};
          contact(*pieces[static_cast<std::size_t>(i)], B, true);
        }
      }
    }
  }
  // Rail.
  {
    const double kv = p_.rail_vertical_stiffness, kl = p_.rail_lateral_stiffness;
    const Box B{-g.rail_half_width, g.rail_half_width, g.surface_h, 0.0, kv, kl, damping(kv), damping(kl), 0.0, rail_group};
    for (const Piece<T>* P : pieces) contact(*P, B, false);
  }
  // Guide.
  if (p_.guide != GuideDevice::none) {
    const double k = p_.guide_stiffness, c = damping(k);
    const Box B{g.guide_e0, g.guide_e1, g.guide_h0, g.guide_h1, k, k, c, c, 0.0, guide_group};
    for (const Piece<T>* P : pieces) contact(*P, B, false);
  }
  Q[3] = T(0.0);  // no longitudinal force: no yaw moment

  // Non-physical penetration: the integrator must retry. A state query still reports.
  if (!out && worst_depth > p_.max_penetration) return EvalStatus::recoverable;
  if (out) {
    out->x = x;
    out->eta = value_of(eta);
    out->rise = value_of(rise);
    out->surface_force = normal[surface_group];
    out->rail_force = normal[rail_group];
    out->guide_force = normal[guide_group];
    out->surface_penetration = surface_signed;
    out->rail_penetration = depth[rail_group];
    out->guide_penetration = depth[guide_group];
    out->lateral_force = value_of(Q[0]);
    out->vertical_force = value_of(Q[1]);
    out->lateral_force_outward = s * value_of(Q[0]);
    out->on_surface = normal[surface_group] > 0.0;
    out->on_rail = normal[rail_group] > 0.0;
    out->on_guide = normal[guide_group] > 0.0;
    double inner = kInf, outer = -kInf;
    for (const Piece<T>* P : pieces)
      for (int i = 0; i < P->n; ++i) {
        inner = std::min(inner, value_of(P->e[i]));
        outer = std::max(outer, value_of(P->e[i]));
      }
    out->past_guide = p_.guide == GuideDevice::internal ? outer < g.past_guide_e : inner > g.past_guide_e;
  }
  return EvalStatus::ok;
}

EvalStatus PostDerailmentContact::DoResidual(const LocalState& s, LocalVector r) const {
  if (!active_) return EvalStatus::ok;  // r is zero
  const int n = num_dofs();
  std::array<double, kMaxLocal> q{}, v{};
  std::array<double, 4> Q{};
  for (int i = 0; i < n; ++i) {
    q[i] = s.q[i];
    v[i] = s.v[i];
  }
  const EvalStatus st = evaluate(s.t, q.data(), v.data(), Q, nullptr);
  if (st != EvalStatus::ok) return st;
  for (int i = 0; i < 4; ++i) r[i] = -Q[i];  // F_v = ... - f_ext
  if (follower_.active()) {
    // The wheel pushes the track with -Q_y (vehicle) = -heading Q_y (line): row k gets
    // minus n_k times that.
    std::array<double, DeckRails::kMaxTerms> nk{}, dn{};
    deck_shape(s.t, nk.data(), dn.data());
    for (int k = 0; k < n - 4; ++k) r[4 + k] = path_.heading * nk[k] * Q[0];
  }
  return EvalStatus::ok;
}

template <int N>
EvalStatus PostDerailmentContact::jacobian_n(const LocalState& s, LocalMatrix J) const {
  using J_t = ceres::Jet<double, N>;
  const int n = num_dofs();
  std::array<J_t, kMaxLocal> q, v;
  std::array<J_t, 4> Q;
  for (int i = 0; i < n; ++i) {
    q[i] = J_t(s.q[i], i);
    v[i] = J_t(s.v[i], n + i);
  }
  const EvalStatus st = evaluate(s.t, q.data(), v.data(), Q, nullptr);
  if (st != EvalStatus::ok) return st;
  for (int i = 0; i < 4; ++i)
    for (int k = 0; k < 2 * n; ++k) J(i, k) = -Q[i].v[k];
  if (follower_.active()) {
    std::array<double, DeckRails::kMaxTerms> nk{}, dn{};
    deck_shape(s.t, nk.data(), dn.data());
    for (int i = 0; i < n - 4; ++i)
      for (int k = 0; k < 2 * n; ++k) J(4 + i, k) = path_.heading * nk[i] * Q[0].v[k];
  }
  return EvalStatus::ok;
}

EvalStatus PostDerailmentContact::DoJacobian(const LocalState& s, double, LocalMatrix J) const {
  if (!active_) return EvalStatus::ok;  // J is zero
  return follower_.active() ? jacobian_n<2 * kMaxLocal>(s, J) : jacobian_n<8>(s, J);
}

PostDerailmentState PostDerailmentContact::state(const LocalState& s) const {
  if (const PostDerailmentState* known = memo_.find(s)) return *known;
  const int n = num_dofs();
  std::array<double, kMaxLocal> q{}, v{};
  std::array<double, 4> Q{};
  for (int i = 0; i < n; ++i) {
    q[i] = s.q[i];
    v[i] = s.v[i];
  }
  PostDerailmentState out;
  evaluate(s.t, q.data(), v.data(), Q, &out);
  memo_.store(s, out);
  return out;
}

}  // namespace railquake
