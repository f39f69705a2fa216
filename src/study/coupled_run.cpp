#include "railquake/study/coupled_run.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <variant>

#include "railquake/system/assembler.h"
#include "railquake/system/system.h"

namespace railquake {

const char* to_string(RailModel m) { return m == RailModel::beam ? "beam" : "deck"; }

CoupledRunOptions::CoupledRunOptions() {
  // Chosen by benchmarks/bench_train.cpp (8-car train, prescribed rails): rtol 1e-4 without
  // event location gives the maxima of wheel lateral displacement to 0.1 %.
  ida.rtol = 1e-4;
  ida.atol = 1e-7;
  // A 5 s window of the 8-car train normally takes 11 000-22 000 steps; a run that needs
  // 150 000 has a wheel chattering in a non-smooth contact state (the step falls to 1e-8 s)
  // and is better run with Newmark (study/pga_limit.h runs it again so).
  ida.max_steps = 150'000;
  ida.output_interval = 0.01;
  newmark.step = 2e-4;
  newmark.output_interval = 0.01;
  newmark.max_halvings = 6;
  precursor.rtol = 1e-4;  // the line-response study's setting (block maxima to ~0.1 %)
  precursor.atol = 1e-7;
  precursor.max_steps = 5'000'000;
  precursor.output_interval = 0.1;
}

bool CoupledRunOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) { if (error) *error = m; return false; };
  std::string why;
  if (cars < 1 || cars > 16) return fail("cars = " + std::to_string(cars) + " must be in 1..16");
  if (!(speed >= 0.0) || !std::isfinite(speed)) return fail("speed must be >= 0 and finite");
  if (heading != 1 && heading != -1) return fail("heading must be +1 or -1");
  if (!(lead_time >= 0.0) || !(tail_time >= 0.0) || !(lead_time + tail_time > 0.0) ||
      !std::isfinite(lead_time + tail_time))
    return fail("lead_time and tail_time must be >= 0 with a positive sum");
  if (!(section_margin >= 0.0) || !std::isfinite(section_margin)) return fail("section_margin must be >= 0");
  if (!(run_length > 0.0) || !std::isfinite(run_length)) return fail("run_length must be > 0");
  if (!vehicle.IsValid(&why)) return fail("vehicle: " + why);
  if (!deck.IsValid(&why)) return fail("deck: " + why);
  if (!viaduct.IsValid(&why)) return fail("viaduct: " + why);
  if (post_derailment && !post.IsValid(&why)) return fail("post_derailment: " + why);
  if (!monitor.IsValid(&why)) return fail("monitor: " + why);
  IdaOptions i = ida;
  i.t_start = 0.0;
  i.t_end = 1.0;
  if (!i.IsValid(&why)) return fail("ida: " + why);
  NewmarkOptions n = newmark;
  n.t_start = 0.0;
  n.t_end = 1.0;
  if (!n.IsValid(&why)) return fail("newmark: " + why);
  if (post_derailment && rails == RailModel::beam)
    return fail("post_derailment with rails: beam is not supported (the post-derailment contact follows the deck)");
  return true;
}

namespace {

// Watches the coupled run: the derailment monitor, the post-derailment contacts (deviation,
// forces), the time series, and the early stop.
class CoupledObserver final : public Observer {
 public:
  CoupledObserver(Assembler& a, const TrainHandles& h, const VehicleParameters& vehicle, const CoupledCase& c,
                  const DerailmentMonitorOptions& mo, const DeckRails* deck, const Viaduct& viaduct)
      : a_(a), h_(h), c_(c), monitor_(a, monitored_wheels(h), monitored_cars(h, vehicle), mo), deck_(deck),
        viaduct_(viaduct), verdicts_(h.cars.size()), zeros_(static_cast<std::size_t>(a.size()), 0.0) {}

  bool on_output(double t, std::span<const double> y, std::span<const double> yp) override {
    if (c_.series_car < 0) return true;
    if (!series_.empty() && t < series_.back().t + c_.series_interval - 1e-9) return true;
    const CarHandles& car = h_.cars.at(static_cast<std::size_t>(c_.series_car));
    SeriesSample s;
    s.t = t;
    s.body_y = y[a_.q_index(car.body.dof[body_y])];
    s.body_roll = y[a_.q_index(car.body.dof[body_roll])];
    std::vector<double> q(y.begin(), y.begin() + a_.num_dofs());
    try {
      const double xc = 0.5 * (car.wheels[0]->path().x(t) + car.wheels[7]->path().x(t));
      s.deck_under_body = deck_ ? deck_->displacement(q, xc) : viaduct_.deck_lateral(q, xc);
    } catch (const std::exception&) {
      s.deck_under_body = 0.0;
    }
    for (const WheelRailContact* w : car.wheels) {
      const WheelRailState st = w->state(a_.local_state(*w, t, y, yp));
      s.wheel_lateral.push_back(st.lateral_displacement);
      s.wheel_rise.push_back(st.rise);
    }
    series_.push_back(std::move(s));
    return true;
  }

  bool on_step(double t, std::span<const double> y) override {
    if (!monitor_.on_step(t, y)) return false;
    const auto& events = monitor_.car_derailments();
    for (std::size_t k = 0; k < h_.cars.size(); ++k) {
      CarVerdict& v = verdicts_[k];
      const CarHandles& car = h_.cars[k];
      for (int w = 0; w < 8; ++w) {
        if (car.wheels[w]->derailed()) v.switched = true;
        const PostDerailmentContact* p = car.post[w];
        if (!p || !p->active()) continue;
        const PostDerailmentState st = p->state(a_.local_state(*p, t, y, zeros_));
        v.max_surface_force = std::max(v.max_surface_force, st.surface_force);
        v.max_guide_force = std::max(v.max_guide_force, st.guide_force);
        if (st.guide_force > 0.0 && v.guide_hit_at < 0.0) v.guide_hit_at = t;
        v.max_rail_force = std::max(v.max_rail_force, st.rail_force);
        if (st.past_guide && !v.deviated) {
          v.deviated = true;
          v.deviated_at = t;
        }
      }
      v.derailed = events[k].derailed;
    }
    if (!c_.stop_when_settled) return true;
    for (std::size_t k = 0; k < h_.cars.size(); ++k) {
      if (!c_.watch.empty() && !c_.watch[k]) continue;
      if (!verdicts_[k].derailed) return true;
      if (c_.watch_deviation && !verdicts_[k].deviated) return true;
    }
    settled_ = true;
    return false;
  }

  const DerailmentMonitor& monitor() const { return monitor_; }
  std::vector<CarVerdict>& verdicts() { return verdicts_; }
  std::vector<SeriesSample>& series() { return series_; }
  bool settled() const { return settled_; }

 private:
  Assembler& a_;
  const TrainHandles& h_;
  const CoupledCase& c_;
  DerailmentMonitor monitor_;
  const DeckRails* deck_;
  const Viaduct& viaduct_;
  std::vector<CarVerdict> verdicts_;
  std::vector<SeriesSample> series_;
  std::vector<double> zeros_;
  bool settled_ = false;
};

}  // namespace

CoupledRunResult run_coupled(const CoupledCase& c, const CoupledRunOptions& o) {
  const auto wall0 = std::chrono::steady_clock::now();
  std::string why;
  if (!o.IsValid(&why)) throw std::invalid_argument("coupled run: " + why);
  if (!c.line || !c.ground) throw std::invalid_argument("coupled run: the line and the ground motion are required");
  if (!c.watch.empty() && static_cast<int>(c.watch.size()) != o.cars)
    throw std::invalid_argument("coupled run: watch has " + std::to_string(c.watch.size()) + " entries for " +
                                std::to_string(o.cars) + " cars");
  if (!std::isfinite(c.dominance_time) || !std::isfinite(c.x_front_at_dominance))
    throw std::invalid_argument("coupled run: dominance time and train position must be finite");
  CoupledRunResult out;
  const double t_d = c.dominance_time;
  const double t_s = std::max(0.0, t_d - o.lead_time), t_e = t_d + o.tail_time;
  out.t_start = t_s;
  out.t_end = t_e;
  const double Lc = o.vehicle.car_length;
  const double h = o.heading;
  auto front = [&](double t) { return c.x_front_at_dominance + h * o.speed * (t - t_d); };
  // Extent of the train over the run.
  double lo = 1e300, hi = -1e300;
  for (double t : {t_s, t_e}) {
    const double xf = front(t);
    const double a = xf + h * 0.5 * Lc, b = xf - h * ((o.cars - 1) * Lc + 0.5 * Lc);
    lo = std::min({lo, a, b});
    hi = std::max({hi, a, b});
  }
  const Line& line = *c.line;
  const double xa = std::max(line.x_start(), lo - o.section_margin);
  const double xb = std::min(line.x_end(), hi + o.section_margin);
  Line section = extract_section(line, xa, xb, o.run_length);
  // A train near an end of the line runs beyond it during the lead or tail: the pre-/post-run
  // (the averages of the structures nearby, standing for the line beyond) is lengthened to
  // carry it, by at most its own length (a train that needs more is rejected below).
  const double short_by = std::max(lo - o.section_margin < section.x_start() ? section.x_start() - (lo - o.section_margin) : 0.0,
                                   hi + o.section_margin > section.x_end() ? hi + o.section_margin - section.x_end() : 0.0);
  if (short_by > 0.0 && short_by <= o.run_length) section = extract_section(line, xa, xb, o.run_length + short_by);
  out.x_section_start = section.x_start();
  out.x_section_end = section.x_end();
  if (lo < section.x_start() + 1.0 || hi > section.x_end() - 1.0)
    throw std::invalid_argument("coupled run: the train (" + std::to_string(lo) + " .. " + std::to_string(hi) +
                                " m) leaves the modelled section (" + std::to_string(section.x_start()) + " .. " +
                                std::to_string(section.x_end()) + " m)");

  // 1. The structure alone up to t_s.
  System s0;
  Viaduct v0(s0, section, o.viaduct, c.ground);
  Assembler a0(s0);
  std::vector<double> y0(static_cast<std::size_t>(a0.size())), yp0(y0.size());
  a0.initial_state(y0, yp0);
  if (t_s > 0.0) {
    IdaOptions po = o.precursor;
    po.t_start = 0.0;
    po.t_end = t_s;
    out.precursor = IdaIntegrator(po).run(a0, y0, yp0);
    if (!out.precursor.ok()) {
      out.summary = out.precursor;
      out.summary.message = "structure before the coupled run: " + out.precursor.message;
      return out;
    }
  }

  // 2. The coupled system: structure, rails, train.
  System s;
  Viaduct v(s, section, o.viaduct, c.ground);
  std::unique_ptr<DeckRails> deck;
  std::unique_ptr<RailTrack> track;
  TrainRails rails;
  rails.prescribed = std::make_shared<PrescribedRails>(PrescribedRailsSpec{});
  if (o.rails == RailModel::deck) {
    deck = std::make_unique<DeckRails>(v, o.deck);
    rails.deck = deck.get();
  } else {
    RailTrackOptions to = o.track;
    const double sp = to.fastener_spacing;
    to.x_start = section.x_start();
    const double n = std::floor((section.x_end() - section.x_start()) / sp);
    to.x_end = to.x_start + n * sp;
    track = std::make_unique<RailTrack>(s, "rail", to, [&](double x, int, TrackDirection d) {
      return d == TrackDirection::lateral ? v.deck_lateral(x) : DeckPoint{};
    });
    rails.track = track.get();
  }
  if (o.post_derailment) rails.post_derailment = &o.post;
  TrainSpec spec;
  spec.cars = o.cars;
  spec.speed = o.speed;
  spec.heading = o.heading;
  spec.x_front = front(t_s);
  spec.t0 = t_s;
  const TrainHandles train = build_train(s, o.vehicle, spec, rails);
  Assembler a(s);
  out.dofs = a.num_dofs();
  std::vector<double> y(static_cast<std::size_t>(a.size())), yp(y.size());
  a.initial_state(y, yp);

  // 3. The train's static equilibrium on the track of a still structure (the same section,
  //    rails and train without the earthquake; DOFs matched by name): the wheels at their
  //    static compression and, on rail beams, the rails at their static deflection.
  {
    System s1;
    Viaduct v1(s1, section, o.viaduct, nullptr);
    std::unique_ptr<DeckRails> deck1;
    std::unique_ptr<RailTrack> track1;
    TrainRails rails1 = rails;
    if (deck) {
      deck1 = std::make_unique<DeckRails>(v1, o.deck);
      rails1.deck = deck1.get();
    } else {
      track1 = std::make_unique<RailTrack>(s1, "rail", track->options(), [&](double x, int, TrackDirection d) {
        return d == TrackDirection::lateral ? v1.deck_lateral(x) : DeckPoint{};
      });
      rails1.track = track1.get();
    }
    const TrainHandles h1 = build_train(s1, o.vehicle, spec, rails1);
    Assembler a1(s1);
    std::vector<double> y1(static_cast<std::size_t>(a1.size())), yp1(y1.size());
    a1.initial_state(y1, yp1);
    StaticOptions so = train_static_options();
    so.time = t_s;
    const RunSummary st = solve_train_static(a1, o.vehicle, h1, y1, yp1, so);
    if (!st.ok()) {
      out.summary = st;
      out.summary.message = "static equilibrium of the train: " + st.message;
      return out;
    }
    for (DofId d = 0; d < a1.num_dofs(); ++d) {
      const auto d2 = s.find_dof(s1.dof_name(d));
      if (!d2) throw std::logic_error("coupled run: DOF '" + s1.dof_name(d) + "' not in the coupled system");
      y[a.q_index(*d2)] = y1[a1.q_index(d)];
    }
  }
  // 4. The structure's state at t_s.
  for (int i = 0; i < v.num_blocks(); ++i) {
    if (!v.has_dofs(i)) continue;
    for (DofId d0 : {v0.lateral_dof(i), v0.yaw_dof(i)}) {
      if (d0 < 0) continue;
      const DofId d = *s.find_dof(s0.dof_name(d0));
      y[a.q_index(d)] = y0[a0.q_index(d0)];
      y[a.v_index(d)] = y0[a0.v_index(d0)];
    }
    v.support(i)->copy_history(*v0.support(i));
  }
  std::vector<double> q(static_cast<std::size_t>(a.num_dofs())), qv(q.size());
  for (DofId d = 0; d < a.num_dofs(); ++d) {
    q[static_cast<std::size_t>(d)] = y[a.q_index(d)];
    qv[static_cast<std::size_t>(d)] = y[a.v_index(d)];
  }
  auto rail_at = [&](const std::vector<double>& u, double x) {
    return deck ? deck->displacement(u, x) : v.deck_lateral(u, x);
  };
  auto rail_slope = [&](const std::vector<double>& u, double x) {
    if (deck) return deck->slope(u, x);
    // The deck line is linear within a row: a one-sided difference inside the row.
    const double a = std::max(section.x_start(), x - 0.05), b = std::min(section.x_end(), x + 0.05);
    return (v.deck_lateral(u, b) - v.deck_lateral(u, a)) / (b - a);
  };
  // Rail beams start on the deck (their fasteners unloaded laterally).
  if (track) {
    for (int r = 0; r < 2; ++r) {
      const BeamLine& bl = track->line(r, TrackDirection::lateral);
      for (int k = 0; k < bl.num_nodes(); ++k) {
        const double x = bl.x_start() + k * bl.element_length();
        const DofId w = bl.deflection_dof(k), th = bl.rotation_dof(k);
        if (w >= 0) {
          y[a.q_index(w)] = rail_at(q, x);
          y[a.v_index(w)] = rail_at(qv, x);
        }
        if (th >= 0) {
          y[a.q_index(th)] = rail_slope(q, x);
          y[a.v_index(th)] = rail_slope(qv, x);
        }
      }
    }
  }
  // The train moved rigidly with the deck under each body (vehicle y = heading * line y).
  auto place = [&](const BodyDofs& b, double x) {
    const DofId dy = b.dof[body_y], dpsi = b.dof[body_yaw];
    if (dy >= 0) {
      y[a.q_index(dy)] += h * rail_at(q, x);
      y[a.v_index(dy)] = h * rail_at(qv, x);
    }
    if (dpsi >= 0) {
      y[a.q_index(dpsi)] += rail_slope(q, x);
      y[a.v_index(dpsi)] = rail_slope(qv, x);
    }
  };
  const VehicleParameters& p = o.vehicle;
  for (std::size_t k = 0; k < train.cars.size(); ++k) {
    const CarHandles& car = train.cars[k];
    const double xc = spec.x_front - h * static_cast<double>(k) * Lc;
    place(car.body, xc);
    for (int j = 0; j < 2; ++j) {
      const double xt = j == 0 ? p.truck_half_distance : -p.truck_half_distance;
      place(car.trucks[j], xc + h * xt);
      for (int w = 0; w < 2; ++w) {
        const double xw = w == 0 ? p.half_wheelbase : -p.half_wheelbase;
        place(car.wheelsets[2 * j + w], xc + h * (xt + xw));
      }
    }
  }
  for (DofId d = 0; d < a.num_dofs(); ++d) yp[a.q_index(d)] = y[a.v_index(d)];

  // 5. The coupled run.
  DerailmentMonitorOptions mo = o.monitor;
  mo.stop_at_derailment = false;
  CoupledObserver obs(a, train, o.vehicle, c, mo, deck.get(), v);
  IntegratorOptions chosen = choose_integrator(o.integrator, o.ida, o.newmark);
  std::visit([&](auto& options) { options.t_start = t_s, options.t_end = t_e; }, chosen);
  out.summary = run_integrator(chosen, a, y, yp, &obs);
  out.stopped_early = obs.settled();
  const auto& events = obs.monitor().car_derailments();
  const auto& maxima = obs.monitor().wheel_maxima();
  const auto& wheels = obs.monitor().wheels();
  out.cars = obs.verdicts();
  for (std::size_t k = 0; k < train.cars.size(); ++k) {
    CarVerdict& cv = out.cars[k];
    cv.x_at_dominance = c.x_front_at_dominance - h * static_cast<double>(k) * Lc;
    cv.derailed = events[k].derailed;
    cv.derailed_at = events[k].derailed ? events[k].time : -1.0;
    cv.mode = events[k].mode;
    cv.criterion = events[k].criterion;
    cv.mechanism = events[k].mechanism;
    cv.max_rise = -1.0;
    for (std::size_t w = 0; w < wheels.size(); ++w) {
      if (wheels[w].car != static_cast<int>(k)) continue;
      cv.max_lateral_displacement = std::max(cv.max_lateral_displacement, maxima[w].lateral_displacement);
      cv.max_rise = std::max(cv.max_rise, maxima[w].rise);
    }
  }
  out.series = std::move(obs.series());
  out.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return out;
}

}  // namespace railquake
