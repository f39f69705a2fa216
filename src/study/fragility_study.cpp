#include "railquake/io/results_writer.h"  // json_number
#include "railquake/base/json.h"
#include "railquake/study/fragility_study.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>
#include <random>
#include <sstream>
#include <stdexcept>
#include <filesystem>
#include <thread>

#include "../io/integrator_section.h"
#include "../io/yaml_schema.h"
#include "railquake/integrators/run_summary.h"
#include "railquake/io/line_file.h"
#include "railquake/io/model_file.h"
#include "railquake/io/vehicle_file.h"
#include "railquake/seismic/motion_processing.h"

namespace railquake {

bool FragilityStudy::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) { if (error) *error = m; return false; };
  std::string why;
  if (motions.empty()) return fail("no motions");
  if (!run.IsValid(&why)) return fail("run: " + why);
  if (!search.IsValid(&why)) return fail("search: " + why);
  if (bootstrap_samples < 0 || bootstrap_samples == 1) return fail("bootstrap must be 0 or >= 2");
  if (!(expected_running_cars > 0.0) || !std::isfinite(expected_running_cars))
    return fail("expected_running_cars must be > 0");
  for (const StudyVariant& v : effective_variants()) {
    const std::string in = v.name.empty() ? std::string() : " (variant '" + v.name + "')";
    if (!v.run.IsValid(&why)) return fail("run" + in + ": " + why);
    const int n = static_cast<int>(plan_sub_cases(line, v.run.vehicle.car_length, v.run.cars, v.run.heading).size());
    for (int k : sub_cases)
      if (k < 0 || k >= n) return fail("sub case " + std::to_string(k) + " is not in 0.." + std::to_string(n - 1) + in);
  }
  for (std::size_t i = 0; i < sub_cases.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (sub_cases[i] == sub_cases[j]) return fail("sub case " + std::to_string(sub_cases[i]) + " is listed twice");
  for (std::size_t i = 0; i < variants.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (variants[i].name == variants[j].name) return fail("variant name '" + variants[i].name + "' is used twice");
  for (std::size_t i = 0; i < motions.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (motions[i].name == motions[j].name) return fail("motion name '" + motions[i].name + "' is used twice");
  return true;
}

std::string SeriesOutput::stem() const {
  std::ostringstream s;
  if (!variant.empty()) s << variant << "_";
  s << motion << "_sc" << sub_case << "_";
  if (pga > 0.0)
    s << std::lround(pga * 100.0) << "gal";
  else
    s << "asloaded";
  s << "_car" << car;
  return s.str();
}

std::vector<StudyVariant> FragilityStudy::effective_variants() const {
  if (!variants.empty()) return variants;
  return {StudyVariant{"", run, ""}};
}

FragilityCounts count_limits(const std::vector<UnitLimit>& units, const std::vector<double>& levels, bool deviation) {
  FragilityCounts c;
  for (double x : levels) {
    int n = 0, z = 0;
    for (const UnitLimit& u : units) {
      if (u.failed || (deviation && u.deviation_failed)) continue;
      ++n;
      const double lim = deviation ? u.pga_deviation : u.pga_derailment;
      if (lim <= x * (1.0 + 1e-12)) ++z;
    }
    if (n == 0) continue;
    c.im.push_back(x);
    c.cases.push_back(n);
    c.failures.push_back(z);
  }
  return c;
}

namespace {

bool fittable(const FragilityCounts& c, std::string* why) {
  int fail = 0, survive = 0;
  for (std::size_t j = 0; j < c.im.size(); ++j) {
    fail += c.failures[j];
    survive += c.cases[j] - c.failures[j];
  }
  if (c.im.size() < 2) { *why = "fewer than 2 levels"; return false; }
  if (fail == 0) { *why = "no unit fails at any level"; return false; }
  if (survive == 0) { *why = "every unit fails at every level"; return false; }
  if (std::string s = fragility_counts_separation(c); !s.empty()) { *why = s; return false; }
  return true;
}

// Percentile by R's type 7.
double percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  const double h = p * static_cast<double>(v.size() - 1);
  const auto i = static_cast<std::size_t>(std::floor(h));
  if (i + 1 >= v.size()) return v.back();
  return v[i] + (h - static_cast<double>(i)) * (v[i + 1] - v[i]);
}

void fit_curve(const FragilityStudy& st, const std::vector<UnitLimit>& units, const std::vector<double>& levels,
               double pgv_per_pga, bool deviation, FragilityCurve& out) {
  out.state = deviation ? "deviation" : "derailment";
  out.counts = count_limits(units, levels, deviation);
  out.pgv.clear();
  for (double x : out.counts.im) out.pgv.push_back(x * pgv_per_pga);
  std::string why;
  if (!fittable(out.counts, &why)) {
    out.fitted = false;
    out.message = why;
    return;
  }
  out.mle = fit_maximum_likelihood(out.counts);
  out.lsq = fit_least_squares(out.counts);
  out.fitted = true;
  out.median_pgv = out.mle.theta * pgv_per_pga;
  // Bootstrap over evaluation units (mt19937_64, the study's seed; deviation on its own stream).
  if (st.bootstrap_samples >= 2) {
    std::mt19937_64 rng(st.seed + (deviation ? 0x9e3779b97f4a7c15ULL : 0ULL));
    std::vector<UnitLimit> valid;
    for (const UnitLimit& u : units)
      if (!u.failed && !(deviation && u.deviation_failed)) valid.push_back(u);
    std::vector<double> th, be;
    std::vector<UnitLimit> draw(valid.size());
    for (int b = 0; b < st.bootstrap_samples; ++b) {
      for (auto& d : draw) d = valid[static_cast<std::size_t>(rng() % valid.size())];
      const FragilityCounts c = count_limits(draw, levels, deviation);
      std::string w;
      bool used = false;
      if (fittable(c, &w)) {
        try {
          const LognormalFit f = fit_maximum_likelihood(c);
          if (f.converged) {
            th.push_back(f.theta);
            be.push_back(f.beta);
            used = true;
          }
        } catch (const std::exception&) {
        }
      }
      // A resample with no finite fit, or one that did not converge, is left out: counted.
      ++(used ? out.mle.bootstrap_used : out.mle.bootstrap_dropped);
    }
    if (th.size() >= 2) {
      out.mle.theta_boot_low = percentile(th, 0.025);
      out.mle.theta_boot_high = percentile(th, 0.975);
      out.mle.beta_boot_low = percentile(be, 0.025);
      out.mle.beta_boot_high = percentile(be, 0.975);
    }
  }
}

}  // namespace

void compose_fragility(const FragilityStudy& st, FragilityMotionResult& r) {
  r.units.clear();
  for (const SubCaseResult& s : r.sub_cases)
    for (const UnitLimit& u : s.units) r.units.push_back(u);
  std::sort(r.units.begin(), r.units.end(), [](const UnitLimit& a, const UnitLimit& b) { return a.unit < b.unit; });
  r.failed_units = 0;
  r.deviation_failed_units = 0;
  for (const UnitLimit& u : r.units) {
    r.failed_units += u.failed ? 1 : 0;
    r.deviation_failed_units += u.deviation_failed ? 1 : 0;
  }
  std::vector<double> levels;
  for (int k = 0; k < st.search.num_levels(); ++k) levels.push_back(st.search.level(k));
  const double pgv_per_pga = r.pga > 0.0 ? r.pgv / r.pga : 0.0;
  fit_curve(st, r.units, levels, pgv_per_pga, false, r.derailment);
  if (st.search.deviation) fit_curve(st, r.units, levels, pgv_per_pga, true, r.deviation);
  if (r.derailment.fitted && r.deviation.fitted) {
    try {
      const JointFit j = fit_non_crossing(r.derailment.counts, r.deviation.counts);
      r.derailment.joint = j.lower;
      r.deviation.joint = j.upper;
    } catch (const std::exception& e) {
      r.deviation.message = std::string("joint fit: ") + e.what();
    }
  }
}

namespace {

std::string limit_text(double x) {
  if (std::isinf(x)) return "";
  std::ostringstream s;
  s.precision(10);
  s << x * 100.0;  // gal
  return s.str();
}

// A JSON number with 10 significant digits; null for what JSON cannot hold.
std::string num(double x) { return json_number(x, 10); }
// An interval in the output's unit (scale), or null where it was not computed.
std::string interval(double lo, double hi, double scale) { return json_interval(lo * scale, hi * scale, 10); }

void fit_json(std::ostringstream& s, const LognormalFit& f, double to_gal) {
  s << "{\"median\": " << num(f.theta * to_gal) << ", \"zeta\": " << num(f.beta) << ", \"log_likelihood\": "
    << num(f.log_likelihood) << ", \"r_squared\": " << num(f.r_squared)
    << ", \"median_ci\": " << interval(f.theta_low, f.theta_high, to_gal)
    << ", \"zeta_ci\": " << interval(f.beta_low, f.beta_high, 1.0)
    << ", \"median_boot_ci\": " << interval(f.theta_boot_low, f.theta_boot_high, to_gal)
    << ", \"zeta_boot_ci\": " << interval(f.beta_boot_low, f.beta_boot_high, 1.0)
    << ", \"bootstrap_used\": " << f.bootstrap_used << ", \"bootstrap_dropped\": " << f.bootstrap_dropped
    << ", \"converged\": " << (f.converged ? "true" : "false") << "}";
}

void curve_json(std::ostringstream& s, const FragilityCurve& c, double running_cars) {
  s << "{\"state\": \"" << c.state << "\", \"fitted\": " << (c.fitted ? "true" : "false") << ", \"message\": \""
    << json_escape(c.message) << "\"";
  if (c.fitted) {
    s << ", \"mle_gal\": ";
    fit_json(s, c.mle, 100.0);
    s << ", \"lsq_gal\": ";
    fit_json(s, c.lsq, 100.0);
    if (c.joint.theta > 0.0) {
      s << ", \"joint_gal\": ";
      fit_json(s, c.joint, 100.0);
    }
    s << ", \"median_pgv_m_s\": " << c.median_pgv;
  }
  s << ", \"levels\": [";
  for (std::size_t j = 0; j < c.counts.im.size(); ++j) {
    const double p = static_cast<double>(c.counts.failures[j]) / c.counts.cases[j];
    s << (j ? ", " : "") << "{\"pga_gal\": " << c.counts.im[j] * 100.0 << ", \"pgv_m_s\": " << c.pgv[j]
      << ", \"n\": " << c.counts.cases[j] << ", \"failures\": " << c.counts.failures[j] << ", \"fraction\": " << p
      << ", \"expected_damaged_cars\": " << expected_damaged_cars(p, running_cars) << "}";
  }
  s << "]}";
}

}  // namespace

std::string fragility_units_csv(const std::vector<FragilityMotionResult>& results) {
  std::ostringstream s;
  s.precision(10);
  s << "variant,motion,unit,x_centre_m,pga_l_derailment_gal,pga_l_deviation_gal,safe_derailment_gal,mode,max_surface_force_kn,failed\n";
  for (const auto& r : results)
    for (const auto& u : r.units)
      s << r.variant << "," << r.name << "," << u.unit << "," << u.x_centre << "," << limit_text(u.pga_derailment) << ","
        << limit_text(u.pga_deviation) << "," << u.safe_derailment * 100.0 << "," << to_string(u.mode) << ","
        << u.max_surface_force * 1e-3 << "," << u.failure_code() << "\n";
  return s.str();
}

std::string fragility_counts_csv(const std::vector<FragilityMotionResult>& results) {
  std::ostringstream s;
  s.precision(10);
  s << "variant,motion,state,pga_gal,pgv_m_s,n,failures,fraction\n";
  for (const auto& r : results)
    for (const FragilityCurve* c : {&r.derailment, &r.deviation})
      for (std::size_t j = 0; j < c->counts.im.size(); ++j)
        s << r.variant << "," << r.name << "," << c->state << "," << c->counts.im[j] * 100.0 << "," << c->pgv[j] << "," << c->counts.cases[j]
          << "," << c->counts.failures[j] << ","
          << static_cast<double>(c->counts.failures[j]) / c->counts.cases[j] << "\n";
  return s.str();
}

std::string fragility_runs_csv(const std::vector<FragilityMotionResult>& results) {
  std::ostringstream s;
  s.precision(10);
  s << "variant,motion,sub_case,pga_gal,ok,stopped_early,steps,derailed_cars,deviated_cars,wall_s,integrator,message\n";
  for (const auto& r : results)
    for (const auto& sc : r.sub_cases)
      for (const auto& run : sc.runs) {
        std::string msg = run.ida_failure.empty() ? run.message : "IDA: " + run.ida_failure + (run.message.empty() ? "" : "; " + run.message);
        std::replace(msg.begin(), msg.end(), ',', ';');
        std::replace(msg.begin(), msg.end(), '\n', ' ');
        s << r.variant << "," << r.name << "," << sc.sub_case.index << "," << run.pga * 100.0 << "," << (run.ok ? 1 : 0) << ","
          << (run.stopped_early ? 1 : 0) << "," << run.steps << "," << run.derailed << "," << run.deviated << ","
          << run.wall_seconds << "," << run.integrator << "," << msg << "\n";
      }
  return s.str();
}

std::string fragility_json(const FragilityStudy& st, const std::vector<FragilityMotionResult>& results,
                           double wall_seconds, int jobs) {
  std::ostringstream s;
  s.precision(10);
  s << "{\n  \"study\": \"fragility\",\n  \"name\": \"" << json_escape(st.name) << "\",\n  \"file\": \""
    << json_escape(st.file) << "\",\n  \"source_hash\": \"" << std::hex << st.source_hash << std::dec
    << "\",\n  \"line\": \"" << json_escape(st.line_file) << "\",\n  \"units\": "
    << num_units(st.line, st.run.vehicle.car_length) << ",\n  \"cars\": " << st.run.cars << ",\n  \"speed_m_s\": "
    << st.run.speed << ",\n  \"heading\": " << st.run.heading << ",\n  \"rails\": \"" << to_string(st.run.rails)
    << "\",\n  \"integrator\": \"" << to_string(st.run.integrator) << "\",\n  \"variants\": [";
  for (std::size_t v = 0; v < st.variants.size(); ++v) s << (v ? ", " : "") << "\"" << json_escape(st.variants[v].name) << "\"";
  s << "],\n  \"search\": \""
    << to_string(st.search.method) << "\",\n  \"step_gal\": " << st.search.step * 100.0 << ",\n  \"jobs\": " << jobs
    << ",\n  \"expected_running_cars\": " << st.expected_running_cars << ",\n  \"wall_seconds\": " << wall_seconds << ",\n  \"motions\": [\n";
  for (std::size_t k = 0; k < results.size(); ++k) {
    const auto& r = results[k];
    long runs = 0;
    double sub_wall = 0.0;
    for (const auto& sc : r.sub_cases) {
      runs += static_cast<long>(sc.runs.size());
      sub_wall = std::max(sub_wall, sc.wall_seconds);
    }
    s << "    {\"variant\": \"" << json_escape(r.variant) << "\", \"name\": \"" << json_escape(r.name) << "\", \"pga_gal\": " << r.pga * 100.0 << ", \"pgv_m_s\": " << r.pgv
      << ", \"dominance_time_s\": " << r.dominance_time << ", \"sub_cases\": " << r.sub_cases.size()
      << ", \"runs\": " << runs << ", \"failed_units\": " << r.failed_units
      << ", \"deviation_failed_units\": " << r.deviation_failed_units
      << ", \"sum_of_sub_case_wall_s\": " << r.wall_seconds << ", \"longest_sub_case_wall_s\": " << sub_wall
      << ",\n     \"derailment\": ";
    curve_json(s, r.derailment, st.expected_running_cars);
    s << ",\n     \"deviation\": ";
    curve_json(s, r.deviation, st.expected_running_cars);
    s << "}" << (k + 1 < results.size() ? "," : "") << "\n";
  }
  s << "  ]\n}\n";
  return s.str();
}

}  // namespace railquake

// ---- The study file ---------------------------------------------------------------------

namespace railquake {

using io_detail::Bound;
using io_detail::MapReader;
using io_detail::SchemaContext;

FragilityStudy parse_fragility_study(const std::string& text, const std::string& file) {
  const SchemaContext ctx(file);
  const YAML::Node doc = io_detail::load_single_document(ctx, text, "study file");
  const MapReader top(ctx, doc, "the study file",
                      {"study", "name", "description", "line", "motions", "train", "structure", "wave", "rails",
                       "post_derailment", "run", "search", "sub_cases", "fit", "variants", "outputs"});
  top.choice("study", {"fragility"});
  FragilityStudy st;
  st.file = file;
  st.source_hash = fnv1a64(text);
  st.name = top.string_or("name", st.name);
  auto relative = [&](const std::string& p) {
    std::filesystem::path lp(p);
    if (lp.is_relative()) lp = std::filesystem::path(file).parent_path() / lp;
    return lp.lexically_normal().string();
  };
  st.line_file = relative(top.string("line"));
  const std::string line_text =
      io_detail::read_file_bytes(st.line_file, "line file '" + st.line_file + "'", &ctx, top.value_location("line"));
  st.line = load_line(st.line_file);
  std::string file_hashes = "line fnv1a64:" + std::to_string(fnv1a64(line_text)) + "\n";

  {
    const std::vector<YAML::Node> nodes = top.sequence("motions");
    auto named = io_detail::read_named_motions(top, "motions");
    for (std::size_t i = 0; i < named.size(); ++i) {
      FragilityMotion fm{named[i].first, std::move(named[i].second), YAML::Dump(nodes[i])};
      for (const std::string& f : {fm.spec.record, fm.spec.synthesis})
        if (!f.empty()) fm.input_text += "\nfile fnv1a64:" + std::to_string(fnv1a64(io_detail::read_file_bytes(f, "motion file '" + f + "'")));
      st.motions.push_back(std::move(fm));
    }
  }

  // The sections of the model, for the base model and (on a copy) for each variant: a key
  // a variant does not name keeps the base model's value.
  auto read_model = [&](const MapReader& m, CoupledRunOptions& run) {
    if (m.has("train")) {
      const MapReader t = m.open("train", "the train section", {"cars", "speed_kmh", "direction", "vehicle"});
      t.integer_into("cars", run.cars, 1, 16);
      double kmh = run.speed * 3.6;
      t.number_into("speed_kmh", kmh, Bound::non_negative);
      if (kmh > kMaxTrainSpeedKmh) t.fail("speed_kmh", "speed_kmh must be at most 1000 (km/h), got " + std::to_string(kmh), "range");
      run.speed = kmh / 3.6;
      run.heading = t.choice_or("direction", run.heading < 0 ? "reverse" : "forward", {"forward", "reverse"}) == "reverse" ? -1 : 1;
      if (t.has("vehicle")) {
        const std::string vf = relative(t.string("vehicle"));
        const std::string vtext = io_detail::read_file_bytes(vf, "vehicle file '" + vf + "'", &ctx, t.value_location("vehicle"));
        run.vehicle = parse_vehicle(vtext, vf);
        file_hashes += "vehicle " + vf + " fnv1a64:" + std::to_string(fnv1a64(vtext)) + "\n";
      }
    }
    io_detail::read_structure_sections(m, run.viaduct);
    if (m.has("rails")) {
      const MapReader r = m.open("rails", "the rails section", {"model", "transition_m", "window_margin_m", "window_block_m", "error_test"});
      run.rails = r.choice_or("model", run.rails == RailModel::beam ? "beam" : "deck", {"deck", "beam"}) == "beam" ? RailModel::beam : RailModel::deck;
      r.number_into("transition_m", run.deck.transition_length, Bound::non_negative);
      r.number_into("window_margin_m", run.rail_window_margin, Bound::non_negative);
      r.number_into("window_block_m", run.rail_window_block, Bound::positive);
      r.boolean_into("error_test", run.rail_error_test);
      if (run.rails != RailModel::beam && (r.has("window_margin_m") || r.has("window_block_m")))
        r.fail(r.has("window_margin_m") ? "window_margin_m" : "window_block_m",
               "a rail window needs model: beam (deck rails have no rail DOFs to window)", "rule");
      if (run.rails != RailModel::beam && r.has("error_test"))
        r.fail("error_test", "error_test needs model: beam (deck rails have no rail DOFs to test)", "rule");
    }
    if (m.has("post_derailment")) {
      const MapReader p = m.open("post_derailment", "the post_derailment section",
                                 {"enabled", "guide", "guide_height_mm", "surface", "surface_stiffness_kn_mm"});
      p.boolean_into("enabled", run.post_derailment);
      const char* guide_now = run.post.guide == GuideDevice::none ? "none" : run.post.guide == GuideDevice::internal ? "internal" : "external";
      const std::string g = p.choice_or("guide", guide_now, {"external", "internal", "none"});
      run.post.guide = g == "none" ? GuideDevice::none : g == "internal" ? GuideDevice::internal : GuideDevice::external;
      double hmm = run.post.guide_height * 1e3;
      p.number_into("guide_height_mm", hmm, Bound::positive);
      run.post.guide_height = hmm * 1e-3;
      run.post.surface = p.choice_or("surface", run.post.surface == TrackSurface::sleepers ? "sleepers" : "flat", {"flat", "sleepers"}) == "sleepers"
                             ? TrackSurface::sleepers : TrackSurface::flat;
      double k = run.post.surface_stiffness * 1e-6;
      p.number_into("surface_stiffness_kn_mm", k, Bound::positive);
      run.post.surface_stiffness = k * 1e6;
    }
    if (m.has("run")) {
      const MapReader r = m.open("run", "the run section",
                                 {"lead_s", "tail_s", "integrator", "rtol", "atol", "newmark_step_s", "section_margin_m",
                                  "max_steps", "fallback", "ida", "newmark"});
      r.number_into("lead_s", run.lead_time, Bound::non_negative);
      r.number_into("tail_s", run.tail_time, Bound::non_negative);
      // A coupled window longer than an hour is no earthquake (1e300 passed and 'study
      // plan' printed a negative wall time).
      if (run.lead_time > 3600.0) r.fail("lead_s", "lead_s must be at most 3600 s", "range");
      if (run.tail_time > 3600.0) r.fail("tail_s", "tail_s must be at most 3600 s", "range");
      parse_integrator_method(r.choice_or("integrator", to_string(run.integrator), integrator_names()), &run.integrator);
      // rtol, atol, max_steps and newmark_step_s are the short forms of ida.rtol, ida.atol,
      // ida.max_steps and newmark.step: one of the two, not both.
      for (const auto& [flat, section, key] : {std::tuple{"rtol", "ida", "rtol"}, std::tuple{"atol", "ida", "atol"},
                                               std::tuple{"max_steps", "ida", "max_steps"},
                                               std::tuple{"newmark_step_s", "newmark", "step"}}) {
        if (r.has(flat) && r.has(section) && r.open(section, std::string("the ") + section + " section",
                                                    section == std::string("ida") ? io_detail::ida_section_keys()
                                                                                  : io_detail::newmark_section_keys())
                                                 .has(key)) {
          r.fail(flat, std::string(flat) + " and " + section + "." + key + " say the same: give one", "duplicate");
        }
      }
      r.number_into("rtol", run.ida.rtol, Bound::positive);
      r.number_into("atol", run.ida.atol, Bound::positive);
      r.number_into("newmark_step_s", run.newmark.step, Bound::positive);
      r.number_into("section_margin_m", run.section_margin, Bound::non_negative);
      r.integer_into("max_steps", run.ida.max_steps, 1, 1'000'000'000);
      io_detail::read_ida_section(r, run.ida);
      io_detail::read_newmark_section(r, run.newmark);
      run.newmark_after_ida_failure =
          r.choice_or("fallback", run.newmark_after_ida_failure ? "newmark" : "none", {"newmark", "none"}) == "newmark";
    }
  };
  read_model(top, st.run);
  if (top.has("variants")) {
    const std::vector<YAML::Node> items = top.sequence("variants");
    if (items.empty()) top.fail("variants", "variants must not be empty", "empty-list");
    for (std::size_t i = 0; i < items.size(); ++i) {
      const std::string what = "variants[" + std::to_string(i) + "]";
      const MapReader v(ctx, items[i], what, {"name", "train", "structure", "wave", "rails", "post_derailment", "run"},
                        top.item_location("variants", items[i]));
      StudyVariant sv;
      sv.name = v.string("name");
      const bool word = !sv.name.empty() && std::all_of(sv.name.begin(), sv.name.end(), [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
      });
      if (!word) v.fail("name", "a variant name must be letters, digits, '_' or '-'", "name");
      for (const StudyVariant& o : st.variants)
        if (o.name == sv.name) v.fail("name", "variant name '" + sv.name + "' is used twice", "duplicate");
      sv.run = st.run;
      read_model(v, sv.run);
      if (std::string e; !sv.run.IsValid(&e)) v.fail("name", "invalid variant '" + sv.name + "': " + e, "study-option");
      sv.input_text = YAML::Dump(items[i]);
      st.variants.push_back(std::move(sv));
    }
  }
  if (top.has("search")) {
    const MapReader s = top.open("search", "the search section",
                                 {"method", "pga_min_gal", "pga_max_gal", "step_gal", "deviation"});
    st.search.method = s.choice_or("method", "bracketing", {"bracketing", "stepwise"}) == "stepwise" ? PgaSearch::stepwise : PgaSearch::bracketing;
    double lo = st.search.pga_min * 100, hi = st.search.pga_max * 100, step = st.search.step * 100;
    s.number_into("pga_min_gal", lo, Bound::positive);
    s.number_into("pga_max_gal", hi, Bound::positive);
    s.number_into("step_gal", step, Bound::positive);
    st.search.pga_min = lo / 100;
    st.search.pga_max = hi / 100;
    st.search.step = step / 100;
    s.boolean_into("deviation", st.search.deviation);
    if (std::string e; !st.search.IsValid(&e)) s.fail("step_gal", "invalid search: " + e, "search-option");
  }
  if (top.has("sub_cases")) {
    // Each item checked where it stands: in range for every variant's plan, and once only
    // (a repeated sub case would be run and counted twice). An empty list is refused: it
    // would otherwise mean "all", the opposite of what it says.
    const std::vector<YAML::Node> items = top.sequence("sub_cases");
    const std::vector<long long> ks = top.integer_list("sub_cases", 0, 100000);
    if (ks.empty())
      top.fail("sub_cases", "'sub_cases' is an empty list; leave the key out to run every sub case", "empty-list");
    for (std::size_t i = 0; i < ks.size(); ++i) {
      const SourceLocation at = top.item_location("sub_cases", items[i]);
      for (std::size_t j = 0; j < i; ++j)
        if (ks[j] == ks[i])
          ctx.fail(at, "sub case " + std::to_string(ks[i]) + " is listed twice in 'sub_cases' (items " +
                           std::to_string(j) + " and " + std::to_string(i) + ")", "duplicate");
      for (const StudyVariant& v : st.effective_variants()) {
        const auto n = static_cast<long long>(plan_sub_cases(st.line, v.run.vehicle.car_length, v.run.cars, v.run.heading).size());
        if (ks[i] >= n)
          ctx.fail(at, "sub case " + std::to_string(ks[i]) + " is not in 0.." + std::to_string(n - 1) +
                           (v.name.empty() ? std::string() : " (variant '" + v.name + "')"), "range");
      }
      st.sub_cases.push_back(static_cast<int>(ks[i]));
    }
  }
  if (top.has("fit")) {
    const MapReader f = top.open("fit", "the fit section", {"bootstrap", "seed", "expected_running_cars"});
    f.integer_into("bootstrap", st.bootstrap_samples, 0, 100000);
    long long seed = static_cast<long long>(st.seed);
    f.integer_into("seed", seed, 0, 9007199254740991LL);
    st.seed = static_cast<std::uint64_t>(seed);
    f.number_into("expected_running_cars", st.expected_running_cars, Bound::positive);
  }
  if (top.has("outputs")) {
    const MapReader o = top.open("outputs", "the outputs section", {"figures", "series"});
    o.boolean_into("figures", st.figures);
    const std::vector<YAML::Node> items = o.sequence("series");
    for (std::size_t i = 0; i < items.size(); ++i) {
      const std::string what = "outputs.series[" + std::to_string(i) + "]";
      const MapReader r(ctx, items[i], what, {"variant", "motion", "sub_case", "pga_gal", "car"},
                        o.item_location("series", items[i]));
      SeriesOutput so;
      so.variant = r.string_or("variant", "");
      const auto vs = st.effective_variants();
      const auto v = std::find_if(vs.begin(), vs.end(), [&](const StudyVariant& x) { return x.name == so.variant; });
      if (v == vs.end()) r.fail(r.has("variant") ? "variant" : "motion", "no variant '" + so.variant + "' in the study", "reference");
      so.motion = r.string("motion");
      if (std::none_of(st.motions.begin(), st.motions.end(), [&](const FragilityMotion& m) { return m.name == so.motion; }))
        r.fail("motion", "no motion '" + so.motion + "' in the study", "reference");
      const int n = static_cast<int>(plan_sub_cases(st.line, v->run.vehicle.car_length, v->run.cars, v->run.heading).size());
      so.sub_case = static_cast<int>(r.integer("sub_case", 0, n - 1));
      double gal = 0.0;
      r.number_into("pga_gal", gal, Bound::positive);
      so.pga = gal / 100.0;
      r.integer_into("car", so.car, 1, v->run.cars);
      st.series.push_back(so);
    }
  }
  for (const char* key : {"train", "structure", "wave", "rails", "post_derailment", "run", "search"})
    if (top.has(key)) st.input_text += std::string(key) + ": " + YAML::Dump(top.node()[key]) + "\n";
  st.input_text += file_hashes;
  if (std::string e; !st.IsValid(&e)) ctx.fail(top.location(), "invalid study: " + e, "study-option");
  return st;
}

FragilityStudy load_fragility_study(const std::string& path) {
  return parse_fragility_study(io_detail::read_file_bytes(path, "study file"), path);
}

}  // namespace railquake
