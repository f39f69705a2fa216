#include "railquake/contact/wheel_rail_contact.h"

#include <cmath>
#include <stdexcept>

#include <ceres/jet.h>

namespace railquake {
namespace {


double value_of(double x) { return x; }
template <int N>
double value_of(const ceres::Jet<double, N>& x) { return x.a; }
// f(x) given f and f' at value_of(x), carrying x's derivative part.
double lift(double f, double, double) { return f; }
template <int N>
ceres::Jet<double, N> lift(double f, double df, const ceres::Jet<double, N>& x) {
  return ceres::Jet<double, N>(f, df * x.v);
}

template <class T>
T constant(double c) { return T(c); }

// C1 smooth minimum of a and b over a blend width eps (quadratic: (a + b)/2 -
// ((a - b)^2 + eps^2) / (4 eps) while |a - b| < eps, the plain minimum beyond) and its
// weights wa = d/da, wb = d/db (wa + wb = 1).
template <class T>
T smooth_min(const T& a, const T& b, double eps, T& wa, T& wb) {
  const T x = a - b;
  if (value_of(x) >= eps) {
    wa = constant<T>(0.0);
    wb = constant<T>(1.0);
    return b;
  }
  if (value_of(x) <= -eps) {
    wa = constant<T>(1.0);
    wb = constant<T>(0.0);
    return a;
  }
  wa = 0.5 - x / (2.0 * eps);
  wb = 0.5 + x / (2.0 * eps);
  return 0.5 * (a + b) - (x * x + eps * eps) / (4.0 * eps);
}

}  // namespace

bool WheelRailParameters::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) { if (error) *error = m; return false; };
  auto positive = [](double x) { return x > 0.0 && std::isfinite(x); };
  if (!positive(nominal_radius)) return fail("nominal_radius must be > 0");
  if (!positive(contact_half_distance)) return fail("contact_half_distance must be > 0");
  if (!positive(hertz_G)) return fail("hertz_G must be > 0");
  if (!positive(reference_load)) return fail("reference_load must be > 0");
  if (!(f11 >= 0.0) || !(f22 >= 0.0) || !(f23 >= 0.0) || !std::isfinite(f11 + f22 + f23))
    return fail("creep coefficients f11, f22, f23 must be >= 0");
  if (!(friction >= 0.0) || !std::isfinite(friction)) return fail("friction must be >= 0");
  if (!positive(creep_speed_floor)) return fail("creep_speed_floor must be > 0");
  if (!(flange_clearance >= 0.0) || !std::isfinite(flange_clearance))
    return fail("flange_clearance must be >= 0");
  if (!(flange_angle > 0.0 && flange_angle < 1.5707963267948966))
    return fail("flange_angle must be in (0, pi/2) rad");
  if (!positive(flange_height)) return fail("flange_height must be > 0");
  if (!positive(rail_lateral_stiffness)) return fail("rail_lateral_stiffness must be > 0");
  if (!positive(max_compression)) return fail("max_compression must be > 0");
  if (!positive(flange_slip_speed)) return fail("flange_slip_speed must be > 0");
  if (!positive(flange_creep_fade)) return fail("flange_creep_fade must be > 0");
  if (!positive(rail_head_width)) return fail("rail_head_width must be > 0");
  if (!positive(flange_tip_rounding) || !(flange_tip_rounding < flange_height))
    return fail("flange_tip_rounding must be in (0, flange_height)");
  if (!geometry) return fail("geometry is missing");
  return true;
}

double WheelRailState::derailment_quotient(double min_vertical_force) const {
  if (!in_contact || vertical_force <= std::max(0.0, min_vertical_force)) return 0.0;
  return -lateral_force_outward / vertical_force;
}

WheelRailContact::WheelRailContact(WheelsetDofs w, int side, WheelPath path,
                                   WheelRailParameters params,
                                   std::shared_ptr<const RailInput> rails)
    : Component({w.y, w.z, w.roll, w.yaw}, 0), side_(side), path_(path), p_(std::move(params)),
      inv_reference_load_23_(1.0 / std::cbrt(p_.reference_load * p_.reference_load)),
      rails_(std::move(rails)) {
  if (side != 1 && side != -1) throw std::invalid_argument("wheel side must be +1 (left) or -1 (right)");
  if (w.y < 0 || w.z < 0 || w.roll < 0 || w.yaw < 0)
    throw std::invalid_argument("a wheel/rail contact needs the wheelset's y, z, roll and yaw DOFs");
  if (!(path.speed >= 0.0) || !std::isfinite(path.speed) || !std::isfinite(path.x0) ||
      !std::isfinite(path.t0))
    throw std::invalid_argument("wheel speed must be >= 0, x0 and t0 finite");
  if (path.heading != 1 && path.heading != -1) throw std::invalid_argument("heading must be +1 or -1");
  if (!rails_) throw std::invalid_argument("a wheel/rail contact needs a rail input");
  std::string why;
  if (!p_.IsValid(&why)) throw std::invalid_argument("wheel/rail parameters: " + why);
}

WheelRailContact::WheelRailContact(WheelsetDofs w, int side, WheelPath path,
                                   WheelRailParameters params,
                                   std::shared_ptr<const RailInput> rails, const RailTrack* track)
    : WheelRailContact(w, side, path, std::move(params), std::move(rails)) {
  if (!track) throw std::invalid_argument("a wheel/rail contact on a track needs the track");
  track_ = track;
  // The same side mapping as rail(): the vehicle's left is the line's left running in +x.
  track_rail_ = (side_ * path_.heading) > 0 ? 0 : 1;
  update_elements(path_.t0);
}

WheelRailContact::WheelRailContact(WheelsetDofs w, int side, WheelPath path,
                                   WheelRailParameters params,
                                   std::shared_ptr<const RailInput> rails, const DeckRails* deck)
    : WheelRailContact(w, side, path, std::move(params), std::move(rails)) {
  if (!deck) throw std::invalid_argument("a wheel/rail contact on deck rails needs the deck");
  deck_ = DeckFollower(deck, x_at(path_.t0));
  std::vector<DofId> d = {dofs()[0], dofs()[1], dofs()[2], dofs()[3]};
  d.insert(d.end(), deck_.piece().dofs.begin(), deck_.piece().dofs.begin() + deck_.piece().count);
  set_dofs(std::move(d));
}

WheelRailContact::RailElement WheelRailContact::find_element(TrackDirection d, double x) const {
  const RailTrack::RailSample smp = track_->sample(track_rail_, d, x);
  RailElement e;
  e.element = smp.element;
  e.dofs = smp.dofs;
  e.length = smp.length;
  e.x_left = smp.x_left;
  e.offset_a = smp.offset_a;
  e.offset_b = smp.offset_b;
  e.offset_t = smp.offset_t;
  for (std::size_t k = 0; k < 4; ++k) e.offset = e.offset || smp.offset_a[k] != 0.0 || smp.offset_b[k] != 0.0;
  for (DofId k : e.dofs)
    if (k < 0) throw std::invalid_argument("wheel/rail contact on a track: held rail DOFs are not supported");
  return e;
}

bool WheelRailContact::update_elements(double t) {
  if (!track_) return false;
  const double x = x_at(t);
  RailElement lat, vert;
  try {
    lat = find_element(TrackDirection::lateral, x);
    vert = find_element(TrackDirection::vertical, x);
  } catch (const std::out_of_range&) {
    // Off the track's ends: at construction an error, later keep extrapolating the last
    // element (the wheel has run off the modelled rail; the caller's model extent).
    if (lat_.element < 0) throw;
    return false;
  }
  if (lat.element == lat_.element && vert.element == vert_.element &&
      lat.dofs == lat_.dofs && vert.dofs == vert_.dofs) {
    // Same element: a window's offsets of its nodes cannot have changed (a node is
    // re-seated only behind the window's back, never under a wheel), but keep them current.
    lat_ = lat;
    vert_ = vert;
    return false;
  }
  lat_ = lat;
  vert_ = vert;
  std::vector<DofId> d = {dofs()[0], dofs()[1], dofs()[2], dofs()[3]};
  d.insert(d.end(), lat_.dofs.begin(), lat_.dofs.end());
  d.insert(d.end(), vert_.dofs.begin(), vert_.dofs.end());
  set_dofs(std::move(d));
  return true;
}

void WheelRailContact::accept_step(const LocalState& s) {
  if (switch_.enabled && !derailed_) {
    const WheelRailState st = state(s);
    const double tip_eta = p_.flange_clearance + p_.flange_height / std::tan(p_.flange_angle);
    const bool over = st.rise >= p_.flange_height && st.eta >= tip_eta;
    const bool inside = st.eta <= switch_.inward_eta;
    if (over || inside) {
      derailed_ = true;
      derailed_at_ = s.t;
      if (switch_.on_derail) switch_.on_derail(s.t);
      request_restart();
    }
  }
  update_elements(s.t);
  update_deck(s.t);
  memo_.clear();
}
void WheelRailContact::reset_to_time(double t) {
  update_elements(t);
  update_deck(t);
  memo_.clear();
}

void WheelRailContact::anticipated_dofs(std::vector<DofId>& out) const {
  if (deck_.active() && !derailed_) deck_.ahead(kDeckPiecesAhead, path_.heading, out);
  if (track_ && lat_.element >= 0) {
    // The rail elements the wheel enters next (kTrackElementsAhead ahead in its direction
    // of travel), so that crossing a rail node needs no pattern rebuild.
    const double x = lat_.x_left + 0.5 * lat_.length;
    for (int k = 1; k <= kTrackElementsAhead; ++k)
      for (TrackDirection d : {TrackDirection::lateral, TrackDirection::vertical}) {
        try {
          const RailTrack::RailSample smp = track_->sample(track_rail_, d, x + path_.heading * k * lat_.length);
          out.insert(out.end(), smp.dofs.begin(), smp.dofs.end());
        } catch (const std::out_of_range&) {
          // past the modelled rail's end: nothing to reserve there
        }
      }
  }
}

void WheelRailContact::update_deck(double t) {
  if (!deck_.active() || !deck_.update(x_at(t))) return;
  std::vector<DofId> d = {dofs()[0], dofs()[1], dofs()[2], dofs()[3]};
  d.insert(d.end(), deck_.piece().dofs.begin(), deck_.piece().dofs.begin() + deck_.piece().count);
  set_dofs(std::move(d));
}

RailPointMotion WheelRailContact::rail(double t) const {
  const double x = x_at(t);
  // The vehicle's left rail is the line's left when running in +x, its right otherwise.
  const RailSide line_side = (side_ * path_.heading) > 0 ? RailSide::left : RailSide::right;
  RailPointMotion m = rails_->motion(line_side, x, t, path_.heading * path_.speed);
  m.y *= path_.heading;  // into the vehicle frame (y to the vehicle's left)
  m.vy *= path_.heading;
  return m;
}

template <class T>
EvalStatus WheelRailContact::evaluate(double t, const T* q, const T* v, std::array<T, 4>& Q,
                                      WheelRailState* out) const {
  using std::cos;
  using std::sin;
  using std::sqrt;
  using std::tanh;
  const double s = side_, b = p_.contact_half_distance, r0 = p_.nominal_radius;
  const double V = path_.speed;
  const RailPointMotion rmp = rail(t);  // prescribed part (vehicle frame)
  struct {
    T y, z, vy, vz;
  } rm{T(rmp.y), T(rmp.z), T(rmp.vy), T(rmp.vz)};
  if (track_) {
    // The rail beam under the wheel, with the current elements' shape functions (also a
    // little outside them between two accepted steps: Hermite extrapolation).
    const double x = x_at(t), dxdt = path_.heading * V;
    auto add_beam = [&](const RailElement& e, int first, double sign, T& u, T& du) {
      const double xi = (x - e.x_left) / e.length;
      const Eigen::Vector4d n = BeamElement::shape(xi, e.length);
      const Eigen::Vector4d dn = BeamElement::shape_dx(xi, e.length);
      for (int k = 0; k < 4; ++k) {
        u += sign * n[k] * q[first + k];
        du += sign * (n[k] * v[first + k] + dxdt * dn[k] * q[first + k]);
      }
      if (e.offset)  // a moving window's re-seated nodes (RailTrack::RailSample)
        for (std::size_t k = 0; k < 4; ++k) {
          const double c = e.offset_a[k] + e.offset_b[k] * (t - e.offset_t[k]);
          u += sign * n[static_cast<Eigen::Index>(k)] * c;
          du += sign * (n[static_cast<Eigen::Index>(k)] * e.offset_b[k] + dxdt * dn[static_cast<Eigen::Index>(k)] * c);
        }
    };
    add_beam(lat_, 4, path_.heading, rm.y, rm.vy);  // line y -> vehicle y: times heading
    add_beam(vert_, 8, 1.0, rm.z, rm.vz);
  } else if (deck_.active()) {
    // The deck under the wheel (rails following it laterally), times heading into the
    // vehicle frame.
    const double x = x_at(t), dxdt = path_.heading * V, hd = path_.heading;
    std::array<double, DeckRails::kMaxTerms> n{}, dn{};
    deck_.shape(x, n.data(), dn.data());
    for (int k = 0; k < deck_.piece().count; ++k) {
      rm.y += hd * n[k] * q[4 + k];
      rm.vy += hd * (n[k] * v[4 + k] + dxdt * dn[k] * q[4 + k]);
    }
  }
  const T& y = q[0];
  const T& z = q[1];
  const T& roll = q[2];
  const T& yaw = q[3];

  // The contact point of the rolled wheelset (header): r = (0, s b, -r0) turned by the
  // exact roll, so eta, the rise, the flange overlap and the switch all see the same point.
  const T c_roll = cos(roll), s_roll = sin(roll);
  const T arm_y = s * b * c_roll + r0 * s_roll;           // lateral arm of the contact point
  const T arm_z = s * b * s_roll - r0 * c_roll;           // its height below (-) the axle
  const T y_c = y + arm_y - s * b;                         // lateral displacement of the point
  const T z_c = z + arm_z + r0;                            // vertical displacement of the point
  const T dy_c_droll = -s * b * s_roll + r0 * c_roll;      // d y_c / d roll = -arm_z
  const T dz_c_droll = arm_y;                              // d z_c / d roll
  const T vy_c = v[0] + dy_c_droll * v[2], vz_c = v[1] + dz_c_droll * v[2];

  const T eta = s * (y_c - rm.y);
  const ContactPoint g = p_.geometry->at(value_of(eta));
  const T dr = lift(g.radius_change, g.radius_change_slope, eta);
  const T a = lift(g.angle, g.angle_slope, eta);
  const T d = rm.z - z_c + dr;  // compression, Eq. 2-3
  const T dn = d * cos(a);
  // Non-physical penetration: the integrator must retry. A state query (out != nullptr:
  // outputs, root functions) still reports the state as it is.
  if (!out && value_of(dn) > p_.max_compression) return EvalStatus::recoverable;
  const bool contact = value_of(dn) > 0.0;
  // N = (dn / G)^1.5 as x sqrt(x), and below (N / N_ref)^(2/3) = x / N_ref^(2/3): the same
  // values without pow (the Hertz law and the creep scaling are the contact's hot path).
  const T xg = dn / p_.hertz_G;
  const T N = contact ? T(xg * sqrt(xg)) : constant<T>(0.0);

  // The flange against the rail head (header): penetrations of the three features, their
  // smooth minimum, and the normal force k delta along minus its gradient in (eta, h).
  const T h = -d;
  const T h_pos = value_of(h) > 0.0 ? h : constant<T>(0.0);
  const double af = p_.flange_angle, sa = std::sin(af), ca = std::cos(af);
  const double tip_eta = p_.flange_clearance + p_.flange_height / std::tan(af);
  const T dy = eta - (p_.flange_clearance + h_pos / std::tan(af));  // lateral overlap at the face
  const T pen_face = dy * sa, pen_tip = p_.flange_height - h, pen_edge = (tip_eta + p_.rail_head_width) - eta;
  const double eps = p_.flange_tip_rounding;
  T w_face, w_tip, w_edge;
  T pen = smooth_min(pen_face, pen_tip, eps, w_face, w_tip);
  T w_first, w_second;
  pen = smooth_min(pen, pen_edge, eps, w_first, w_second);
  w_face = w_first * w_face;
  w_tip = w_first * w_tip;
  w_edge = w_second;
  const bool flange = value_of(pen) > 0.0;
  T Fy_flange = constant<T>(0.0), Fz_flange = constant<T>(0.0), Qf = constant<T>(0.0), Nf = constant<T>(0.0);
  if (flange) {
    const double k = p_.rail_lateral_stiffness / (sa * sa);  // k delta on the face: lateral k_p dy
    const T grad_eta = w_face * sa - w_edge;
    // The face's normal (sin af, -cos af) also below h = 0 (the wheel pressed into the
    // rail by its Hertz compression, < 0.1 mm), where the gap u(h) is held at u(0).
    const T grad_h = -w_face * ca - w_tip;
    const T F_eta = -k * pen * grad_eta, F_h = -k * pen * grad_h;  // on the wheel, (eta, h)
    const T gnorm = sqrt(grad_eta * grad_eta + grad_h * grad_h);
    Nf = k * pen * gnorm;
    T fric_eta = constant<T>(0.0), fric_h = constant<T>(0.0);
    if (value_of(gnorm) > 1e-9 && p_.friction > 0.0) {
      // Tangent t = (-grad_h, grad_eta) / |grad| (up the face, along the crown); Coulomb
      // friction mu N_f against the sliding along t, regularised by tanh.
      const T t_eta = -grad_h / gnorm, t_h = grad_eta / gnorm;
      const T wt = s * (vy_c - rm.vy) * t_eta + (vz_c - rm.vz) * t_h;
      const T mag = p_.friction * Nf * tanh(wt / p_.flange_slip_speed);
      fric_eta = -mag * t_eta;
      fric_h = -mag * t_h;
    }
    Fy_flange = s * (F_eta + fric_eta);
    Fz_flange = F_h + fric_h;
    Qf = -F_eta;  // the rail's lateral (tilting) spring force, towards the track centre on the wheel
  }

  // Creep, with slip velocities (defined at V = 0 too).
  const T wx = -V * dr / r0 - s * b * v[3];
  const T wy = vy_c - rm.vy - V * yaw;
  const T wsp = v[3] - s * (V / r0) * sin(a);
  const double Ve = std::max(V, p_.creep_speed_floor);
  T Fx = constant<T>(0.0), Fy = constant<T>(0.0), u = constant<T>(0.0);
  if (contact) {
    const T scale = xg * inv_reference_load_23_;
    const T Fx_lin = -p_.f11 * scale * wx / Ve;
    // The lateral creep is withdrawn as the flange comes on: over the first
    // flange_creep_fade of lateral overlap (smoothstep of pen / sin af, C1), and it returns
    // as the flange force fades at the tip, so the law has no jump at either end.
    T creep_on = constant<T>(1.0);
    if (flange) {
      const T xi = pen / (sa * p_.flange_creep_fade);
      const T sm = value_of(xi) >= 1.0 ? constant<T>(1.0) : T(xi * xi * (3.0 - 2.0 * xi));
      creep_on = 1.0 - sm;
    }
    const T Fy_lin = -(p_.f22 * wy + p_.f23 * wsp) * scale / Ve * creep_on;
    const T F2 = Fx_lin * Fx_lin + Fy_lin * Fy_lin;
    T eps_sat = constant<T>(1.0);
    if (value_of(F2) > 1e-24 && p_.friction > 0.0) {
      u = sqrt(F2) / (p_.friction * N);
      eps_sat = value_of(u) <= 3.0 ? T(1.0 - u / 3.0 + u * u / 27.0) : T(1.0 / u);
    } else if (p_.friction == 0.0) {
      eps_sat = constant<T>(0.0);
    }
    Fx = eps_sat * Fx_lin;
    Fy = eps_sat * Fy_lin;
  }
  const T Fz = N * cos(a) + Fz_flange;
  const T Fy_total = Fy - s * N * sin(a) + Fy_flange;
  // Generalised forces of (Fx, Fy_total, Fz) at the contact point: the virtual work with
  // d y_c, d z_c (roll: their derivatives) and the yaw moment -arm_y Fx.
  Q[0] = Fy_total;
  Q[1] = Fz;
  Q[2] = dy_c_droll * Fy_total + dz_c_droll * Fz;
  Q[3] = -arm_y * Fx;
  if (out) {
    out->x = x_at(t);
    out->lateral_displacement = value_of(y_c) - value_of(rm.y);
    out->eta = value_of(eta);
    out->rise = value_of(h);
    out->normal_force = value_of(N);
    out->vertical_force = value_of(Fz);
    out->lateral_force = value_of(Fy_total);
    out->lateral_force_outward = s * value_of(Fy_total);
    out->creep_longitudinal = value_of(Fx);
    out->creep_lateral = value_of(Fy);
    out->flange_force = value_of(Qf);
    out->flange_normal_force = value_of(Nf);
    out->flange_penetration = value_of(pen);
    out->tip_on_crown_share = value_of(w_tip);
    out->saturation = value_of(u);
    out->normal_compression = value_of(dn);
    out->flange_overlap = value_of(dy);
    out->in_contact = contact;
    out->flange_contact = flange;
  }
  return EvalStatus::ok;
}

EvalStatus WheelRailContact::DoResidual(const LocalState& s, LocalVector r) const {
  const int n = num_dofs();
  std::array<double, 12> q{}, v{};
  std::array<double, 4> Q{};
  for (int i = 0; i < n; ++i) {
    q[i] = s.q[i];
    v[i] = s.v[i];
  }
  if (derailed_) return EvalStatus::ok;  // the post-derailment contact acts instead
  const EvalStatus st = evaluate(s.t, q.data(), v.data(), Q, nullptr);
  if (st != EvalStatus::ok) return st;
  for (int i = 0; i < 4; ++i) r[i] = -Q[i];  // F_v = ... - f_ext
  if (track_) {
    // The wheel pushes the rail with -Q_y (vehicle frame) = -heading Q_y (line y) and -Q_z:
    // rail row k gets -n_k times that.
    const double x = x_at(s.t);
    const Eigen::Vector4d nl = BeamElement::shape((x - lat_.x_left) / lat_.length, lat_.length);
    const Eigen::Vector4d nv = BeamElement::shape((x - vert_.x_left) / vert_.length, vert_.length);
    for (int k = 0; k < 4; ++k) {
      r[4 + k] = path_.heading * nl[k] * Q[0];
      r[8 + k] = nv[k] * Q[1];
    }
  } else if (deck_.active()) {
    const double x = x_at(s.t);
    std::array<double, DeckRails::kMaxTerms> n{}, dn{};
    deck_.shape(x, n.data(), dn.data());
    for (int k = 0; k < deck_.piece().count; ++k) r[4 + k] = path_.heading * n[k] * Q[0];
  }
  return EvalStatus::ok;
}

template <int N>
EvalStatus WheelRailContact::jacobian_n(const LocalState& s, LocalMatrix J) const {
  using J_t = ceres::Jet<double, N>;
  const int n = num_dofs();
  std::array<J_t, 12> q, v;
  std::array<J_t, 4> Q;
  for (int i = 0; i < n; ++i) {
    q[i] = J_t(s.q[i], i);
    v[i] = J_t(s.v[i], n + i);
  }
  if (derailed_) return EvalStatus::ok;
  const EvalStatus st = evaluate(s.t, q.data(), v.data(), Q, nullptr);
  if (st != EvalStatus::ok) return st;
  for (int i = 0; i < 4; ++i)
    for (int k = 0; k < 2 * n; ++k) J(i, k) = -Q[i].v[k];
  if (track_) {
    const double x = x_at(s.t);
    const Eigen::Vector4d nl = BeamElement::shape((x - lat_.x_left) / lat_.length, lat_.length);
    const Eigen::Vector4d nv = BeamElement::shape((x - vert_.x_left) / vert_.length, vert_.length);
    for (int i = 0; i < 4; ++i)
      for (int k = 0; k < 2 * n; ++k) {
        J(4 + i, k) = path_.heading * nl[i] * Q[0].v[k];
        J(8 + i, k) = nv[i] * Q[1].v[k];
      }
  } else if (deck_.active()) {
    const double x = x_at(s.t);
    std::array<double, DeckRails::kMaxTerms> nd{}, dnd{};
    deck_.shape(x, nd.data(), dnd.data());
    for (int i = 0; i < deck_.piece().count; ++i)
      for (int k = 0; k < 2 * n; ++k) J(4 + i, k) = path_.heading * nd[i] * Q[0].v[k];
  }
  return EvalStatus::ok;
}

EvalStatus WheelRailContact::DoJacobian(const LocalState& s, double, LocalMatrix J) const {
  return (track_ || deck_.active()) ? jacobian_n<24>(s, J) : jacobian_n<8>(s, J);
}

WheelRailState WheelRailContact::state(const LocalState& s) const {
  if (const WheelRailState* known = memo_.find(s)) return *known;
  const int n = num_dofs();
  std::array<double, kMaxLocal> q{}, v{};
  std::array<double, 4> Q{};
  for (int i = 0; i < n; ++i) {
    q[i] = s.q[i];
    v[i] = s.v[i];
  }
  WheelRailState out;
  evaluate(s.t, q.data(), v.data(), Q, &out);
  memo_.store(s, out);
  return out;
}

void WheelRailContact::roots(const LocalState& s, std::span<double> g) const {
  // From the same evaluation as the forces, so the event functions cannot drift from the law.
  if (derailed_) {  // switched off for good: inert event functions
    g[0] = g[1] = g[2] = 1.0;
    return;
  }
  const WheelRailState st = state(s);
  g[0] = st.normal_compression;
  g[1] = st.flange_penetration;
  g[2] = p_.flange_height - st.rise;
}

}  // namespace railquake
