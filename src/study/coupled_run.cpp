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
  // A stall ends such a run sooner: 20 000 steps that advance t by less than 0.02 s (a mean
  // step under 1e-6 s, where a normal run's is about 4e-4 s). In the full-line fragility
  // study (studies/results/fragility, 736 runs) every IDA run that succeeded took at most
  // 17 693 steps, so a check first made at step 20 000 changes none of them; the six that
  // failed spent their 150 000 steps creeping at steps down to 4e-16 s, 147 s of IDA before
  // the Newmark retry in one of them (benchmarks/README "The study's cost").
  ida.stall_steps = 20'000;
  ida.stall_advance = 0.02;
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
  if (!(rail_window_margin >= 0.0) || !std::isfinite(rail_window_margin))
    return fail("rail_window_margin must be >= 0 (0: rail beams over the whole section)");
  if (!(rail_window_block > 0.0) || !std::isfinite(rail_window_block)) return fail("rail_window_block must be > 0");
  if (rail_window_margin > 0.0 && rails != RailModel::beam)
    return fail("rail_window_margin > 0 needs rails = beam (deck rails have no rail DOFs to window)");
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
      const bool deviation = c_.watch_deviation && (c_.watch_deviation_cars.empty() || c_.watch_deviation_cars[k]);
      if (deviation && !verdicts_[k].deviated) return true;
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

namespace {

void check_case(const CoupledCase& c, const CoupledRunOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) throw std::invalid_argument("coupled run: " + why);
  if (!c.line || !c.ground) throw std::invalid_argument("coupled run: the line and the ground motion are required");
  if (!c.watch.empty() && static_cast<int>(c.watch.size()) != o.cars)
    throw std::invalid_argument("coupled run: watch has " + std::to_string(c.watch.size()) + " entries for " +
                                std::to_string(o.cars) + " cars");
  if (!c.watch_deviation_cars.empty() && static_cast<int>(c.watch_deviation_cars.size()) != o.cars)
    throw std::invalid_argument("coupled run: watch_deviation_cars has " + std::to_string(c.watch_deviation_cars.size()) +
                                " entries for " + std::to_string(o.cars) + " cars");
  if (!std::isfinite(c.dominance_time) || !std::isfinite(c.x_front_at_dominance))
    throw std::invalid_argument("coupled run: dominance time and train position must be finite");
}

// The coupled window around the dominance time, and where the train's front is at time t.
struct Window {
  double t_d = 0.0, t_s = 0.0, t_e = 0.0;
  double x_front_at_dominance = 0.0, heading = 1.0, speed = 0.0;
  double front(double t) const { return x_front_at_dominance + heading * speed * (t - t_d); }
};

Window window_of(const CoupledCase& c, const CoupledRunOptions& o) {
  Window w;
  w.t_d = c.dominance_time;
  w.t_s = std::max(0.0, w.t_d - o.lead_time);
  w.t_e = w.t_d + o.tail_time;
  w.x_front_at_dominance = c.x_front_at_dominance;
  w.heading = o.heading;
  w.speed = o.speed;
  return w;
}

// The section of the line the train covers over the window, with the margin.
Line coupled_section(const Line& line, const CoupledRunOptions& o, const Window& w) {
  const double Lc = o.vehicle.car_length;
  const double h = o.heading;
  // Extent of the train over the run.
  double lo = 1e300, hi = -1e300;
  for (double t : {w.t_s, w.t_e}) {
    const double xf = w.front(t);
    const double a = xf + h * 0.5 * Lc, b = xf - h * ((o.cars - 1) * Lc + 0.5 * Lc);
    lo = std::min({lo, a, b});
    hi = std::max({hi, a, b});
  }
  const double xa = std::max(line.x_start(), lo - o.section_margin);
  const double xb = std::min(line.x_end(), hi + o.section_margin);
  Line section = extract_section(line, xa, xb, o.run_length);
  // A train near an end of the line runs beyond it during the lead or tail: the pre-/post-run
  // (the averages of the structures nearby, standing for the line beyond) is lengthened to
  // carry it, by at most its own length (a train that needs more is rejected below).
  const double short_by = std::max(lo - o.section_margin < section.x_start() ? section.x_start() - (lo - o.section_margin) : 0.0,
                                   hi + o.section_margin > section.x_end() ? hi + o.section_margin - section.x_end() : 0.0);
  if (short_by > 0.0 && short_by <= o.run_length) section = extract_section(line, xa, xb, o.run_length + short_by);
  if (lo < section.x_start() + 1.0 || hi > section.x_end() - 1.0)
    throw std::invalid_argument("coupled run: the train (" + std::to_string(lo) + " .. " + std::to_string(hi) +
                                " m) leaves the modelled section (" + std::to_string(section.x_start()) + " .. " +
                                std::to_string(section.x_end()) + " m)");
  return section;
}

// The structure alone, from rest at t = 0 to the window's start.
struct Precursor {
  System system;
  std::unique_ptr<Viaduct> viaduct;
  std::unique_ptr<Assembler> assembler;
  std::vector<double> y, yp;
};

// false with out.summary set when the precursor failed.
bool run_precursor(Precursor& p, const Line& section, const CoupledCase& c, const CoupledRunOptions& o, double t_s,
                   CoupledRunResult& out) {
  p.viaduct = std::make_unique<Viaduct>(p.system, section, o.viaduct, c.ground);
  p.assembler = std::make_unique<Assembler>(p.system);
  p.y.assign(static_cast<std::size_t>(p.assembler->size()), 0.0);
  p.yp.assign(p.y.size(), 0.0);
  p.assembler->initial_state(p.y, p.yp);
  if (t_s > 0.0) {
    IdaOptions po = o.precursor;
    po.t_start = 0.0;
    po.t_end = t_s;
    out.precursor = IdaIntegrator(po).run(*p.assembler, p.y, p.yp);
    if (!out.precursor.ok()) {
      out.summary = out.precursor;
      out.summary.message = "structure before the coupled run: " + out.precursor.message;
      return false;
    }
  }
  return true;
}

}  // namespace

// Structure, rails and train in one system: the shaken one (ground set) and the still copy
// the train's statics are solved on (ground null) are built by this one function, so their
// DOFs match by name.
struct CoupledModel {
  System system;
  std::unique_ptr<Viaduct> viaduct;
  std::unique_ptr<DeckRails> deck;
  std::unique_ptr<RailTrack> track;
  TrainRails rails;
  TrainHandles train;
};

namespace {


void build_coupled_model(CoupledModel& m, const Line& section, const CoupledRunOptions& o, const GroundMotion* ground,
                         const TrainSpec& spec) {
  m.viaduct = std::make_unique<Viaduct>(m.system, section, o.viaduct, ground);
  const Viaduct& v = *m.viaduct;
  m.rails.prescribed = std::make_shared<PrescribedRails>(PrescribedRailsSpec{});
  if (o.rails == RailModel::deck) {
    m.deck = std::make_unique<DeckRails>(v, o.deck);
    m.rails.deck = m.deck.get();
  } else {
    RailTrackOptions to = o.track;
    const double sp = to.fastener_spacing;
    to.x_start = section.x_start();
    const double n = std::floor((section.x_end() - section.x_start()) / sp);
    to.x_end = to.x_start + n * sp;
    if (o.rail_window_margin > 0.0) {
      // The wheels' extent at t0, and the window that holds it plus the margins while the
      // train moves (RailWindowOptions: length = extent + block, lower one block down when
      // running in -x; one spacing more for the snap of lower to a node).
      const VehicleParameters& p = o.vehicle;
      const double h = spec.heading, reach = p.truck_half_distance + p.half_wheelbase;
      const double a = spec.x_front + h * reach, b = spec.x_front - h * ((spec.cars - 1) * p.car_length + reach);
      const double lo = std::min(a, b) - o.rail_window_margin, hi = std::max(a, b) + o.rail_window_margin;
      to.window.block = o.rail_window_block;
      to.window.length = (hi - lo) + o.rail_window_block + sp;
      to.window.velocity = h * spec.speed;
      to.window.lower = spec.heading > 0 ? lo : lo - o.rail_window_block;
      to.window.t0 = spec.t0;
    }
    m.track = std::make_unique<RailTrack>(m.system, "rail", to, [&v](double x, int, TrackDirection d) {
      return d == TrackDirection::lateral ? v.deck_lateral(x) : DeckPoint{};
    });
    m.rails.track = m.track.get();
    if (!o.rail_error_test)
      for (int rail : {0, 1})
        for (TrackDirection d : {TrackDirection::lateral, TrackDirection::vertical})
          for (int node = 0; node < m.track->num_nodes(); ++node) {
            m.system.exclude_from_error_test(m.track->deflection_dof(rail, d, node));
            const DofId r = m.track->rotation_dof(rail, d, node);
            if (r >= 0) m.system.exclude_from_error_test(r);
          }
  }
  if (o.post_derailment) m.rails.post_derailment = &o.post;
  m.train = build_train(m.system, o.vehicle, spec, m.rails);
}

// The train's static equilibrium on the track of a still structure (the same section, rails
// and train without the earthquake; DOFs matched by name) into y of the shaken model: the
// wheels at their static compression and, on rail beams, the rails at their static
// deflection. false with out.summary set when it failed.
bool static_start(const CoupledModel& shaken, const Assembler& a, std::vector<double>& y, const Line& section,
                  const CoupledRunOptions& o, const TrainSpec& spec, double t_s, CoupledRunResult& out) {
  CoupledModel still;
  build_coupled_model(still, section, o, nullptr, spec);
  Assembler a1(still.system);
  std::vector<double> y1(static_cast<std::size_t>(a1.size())), yp1(y1.size());
  a1.initial_state(y1, yp1);
  StaticOptions so = train_static_options();
  so.time = t_s;
  const RunSummary st = solve_train_static(a1, o.vehicle, still.train, y1, yp1, so);
  if (!st.ok()) {
    out.summary = st;
    out.summary.message = "static equilibrium of the train: " + st.message;
    return false;
  }
  for (DofId d = 0; d < a1.num_dofs(); ++d) {
    const auto d2 = shaken.system.find_dof(still.system.dof_name(d));
    if (!d2) throw std::logic_error("coupled run: DOF '" + still.system.dof_name(d) + "' not in the coupled system");
    y[a.q_index(*d2)] = y1[a1.q_index(d)];
  }
  return true;
}

// The structure's state at t_s (displacements, velocities, hysteresis) from the precursor.
void copy_structure_state(const Precursor& p, CoupledModel& m, const Assembler& a, std::vector<double>& y) {
  const Viaduct& v0 = *p.viaduct;
  Viaduct& v = *m.viaduct;
  for (int i = 0; i < v.num_blocks(); ++i) {
    if (!v.has_dofs(i)) continue;
    for (DofId d0 : {v0.lateral_dof(i), v0.yaw_dof(i)}) {
      if (d0 < 0) continue;
      const DofId d = *m.system.find_dof(p.system.dof_name(d0));
      y[a.q_index(d)] = p.y[p.assembler->q_index(d0)];
      y[a.v_index(d)] = p.y[p.assembler->v_index(d0)];
    }
    v.support(i)->copy_history(*v0.support(i));
  }
}

// The rails (beams: on the deck, their fasteners unloaded laterally) and the train moved
// rigidly with the deck under each body (vehicle y = heading * line y), then y' = v.
void place_on_deck(const CoupledModel& m, const Assembler& a, const Line& section, const CoupledRunOptions& o,
                   const TrainSpec& spec, std::vector<double>& y, std::vector<double>& yp) {
  std::vector<double> q(static_cast<std::size_t>(a.num_dofs())), qv(q.size());
  for (DofId d = 0; d < a.num_dofs(); ++d) {
    q[static_cast<std::size_t>(d)] = y[a.q_index(d)];
    qv[static_cast<std::size_t>(d)] = y[a.v_index(d)];
  }
  const Viaduct& v = *m.viaduct;
  const DeckRails* deck = m.deck.get();
  auto rail_at = [&](const std::vector<double>& u, double x) {
    return deck ? deck->displacement(u, x) : v.deck_lateral(u, x);
  };
  auto rail_slope = [&](const std::vector<double>& u, double x) {
    if (deck) return deck->slope(u, x);
    // The deck line is linear within a row: a one-sided difference inside the row.
    const double xa = std::max(section.x_start(), x - 0.05), xb = std::min(section.x_end(), x + 0.05);
    return (v.deck_lateral(u, xb) - v.deck_lateral(u, xa)) / (xb - xa);
  };
  if (m.track) {
    for (int r = 0; r < 2; ++r) {
      for (int k = 0; k < m.track->num_nodes(); ++k) {
        const double x = m.track->node_x(k);
        const DofId w = m.track->deflection_dof(r, TrackDirection::lateral, k);
        const DofId th = m.track->rotation_dof(r, TrackDirection::lateral, k);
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
  const double h = o.heading;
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
  const double Lc = p.car_length;
  for (std::size_t k = 0; k < m.train.cars.size(); ++k) {
    const CarHandles& car = m.train.cars[k];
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
}

// The coupled run over the window, watched, and the verdict of every car.
void run_window(CoupledModel& m, Assembler& a, const CoupledCase& c, const CoupledRunOptions& o, const Window& w,
                std::vector<double>& y, std::vector<double>& yp, CoupledRunResult& out) {
  DerailmentMonitorOptions mo = o.monitor;
  mo.stop_at_derailment = false;
  CoupledObserver obs(a, m.train, o.vehicle, c, mo, m.deck.get(), *m.viaduct);
  IntegratorOptions chosen = choose_integrator(o.integrator, o.ida, o.newmark);
  std::visit([&](auto& options) { options.t_start = w.t_s, options.t_end = w.t_e; }, chosen);
  out.summary = run_integrator(chosen, a, y, yp, &obs);
  out.stopped_early = obs.settled();
  const auto& events = obs.monitor().car_derailments();
  const auto& maxima = obs.monitor().wheel_maxima();
  const auto& wheels = obs.monitor().wheels();
  out.cars = obs.verdicts();
  for (std::size_t k = 0; k < m.train.cars.size(); ++k) {
    CarVerdict& cv = out.cars[k];
    cv.x_at_dominance = c.x_front_at_dominance - o.heading * static_cast<double>(k) * o.vehicle.car_length;
    cv.derailed = events[k].derailed;
    cv.derailed_at = events[k].derailed ? events[k].time : -1.0;
    cv.mode = events[k].mode;
    cv.criterion = events[k].criterion;
    cv.mechanism = events[k].mechanism;
    cv.max_rise = -1.0;
    for (std::size_t wh = 0; wh < wheels.size(); ++wh) {
      if (wheels[wh].car != static_cast<int>(k)) continue;
      cv.max_lateral_displacement = std::max(cv.max_lateral_displacement, maxima[wh].lateral_displacement);
      cv.max_rise = std::max(cv.max_rise, maxima[wh].rise);
    }
  }
  out.series = std::move(obs.series());
}

}  // namespace

CoupledStart prepare_coupled(const CoupledCase& c, const CoupledRunOptions& o) {
  check_case(c, o);
  CoupledStart st;
  const Window w = window_of(c, o);
  st.t_start = w.t_s;
  st.t_end = w.t_e;
  const Line section = coupled_section(*c.line, o, w);
  st.x_section_start = section.x_start();
  st.x_section_end = section.x_end();
  CoupledRunResult out;

  // 1. The structure alone up to t_s.
  Precursor precursor;
  const bool precursor_ok = run_precursor(precursor, section, c, o, w.t_s, out);
  st.precursor = out.precursor;
  if (!precursor_ok) {
    st.failure = out.summary;
    return st;
  }

  // 2. The coupled system: structure, rails, train.
  TrainSpec spec;
  spec.cars = o.cars;
  spec.speed = o.speed;
  spec.heading = o.heading;
  spec.x_front = w.front(w.t_s);
  spec.t0 = w.t_s;
  st.model = std::make_shared<CoupledModel>();
  CoupledModel& model = *st.model;
  build_coupled_model(model, section, o, c.ground, spec);
  st.assembler = std::make_shared<Assembler>(model.system);
  Assembler& a = *st.assembler;
  st.y.assign(static_cast<std::size_t>(a.size()), 0.0);
  st.yp.assign(st.y.size(), 0.0);
  a.initial_state(st.y, st.yp);

  // 3. The train's statics on the still copy; 4. the structure's state at t_s; the rails
  //    and the train on the moved deck.
  if (!static_start(model, a, st.y, section, o, spec, w.t_s, out)) {
    st.failure = out.summary;
    return st;
  }
  copy_structure_state(precursor, model, a, st.y);
  place_on_deck(model, a, section, o, spec, st.y, st.yp);
  st.ok = true;
  return st;
}

System& CoupledStart::system() { return model->system; }
const TrainHandles& CoupledStart::train() const { return model->train; }

CoupledRunResult run_coupled(const CoupledCase& c, const CoupledRunOptions& o) {
  const auto wall0 = std::chrono::steady_clock::now();
  CoupledStart st = prepare_coupled(c, o);
  CoupledRunResult out;
  out.t_start = st.t_start;
  out.t_end = st.t_end;
  out.x_section_start = st.x_section_start;
  out.x_section_end = st.x_section_end;
  out.precursor = st.precursor;
  if (!st.ok) {
    out.summary = st.failure;
    if (st.assembler) out.dofs = st.assembler->num_dofs();
    return out;
  }
  out.dofs = st.assembler->num_dofs();

  // 5. The coupled run.
  run_window(*st.model, *st.assembler, c, o, window_of(c, o), st.y, st.yp, out);
  out.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return out;
}

}  // namespace railquake
