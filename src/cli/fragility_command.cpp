#include "fragility_command.h"

#include "cli_support.h"
#include "command_registry.h"
#include "cli_validators.h"

#include <memory>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>

#include <CLI/CLI.hpp>

#include "railquake/base/json.h"
#include "railquake/io/model_file.h"
#include "railquake/seismic/motion_processing.h"
#include "railquake/study/fragility_study.h"
#include "railquake/version.h"

namespace railquake::cli {
namespace {


int coupled(const FragilityArguments& a) {
  // A bad study file throws a located ModelError: run_guarded reports it (exit 2).
  const FragilityStudy st = load_fragility_study(a.study);
  SeriesOutput o;
  o.variant = a.variant;
  o.motion = a.motion;
  o.sub_case = a.sub_case;
  o.pga = a.pga_gal / 100.0;
  o.car = a.car;
  return write_coupled_output(st, o, a.out_dir, "coupled", a.plot, a.leaders);
}

}  // namespace

int write_coupled_output(const FragilityStudy& st, const SeriesOutput& o, const std::filesystem::path& dir,
                         const std::string& stem, bool plot, bool leaders) {
  const std::vector<StudyVariant> variants = st.effective_variants();
  const StudyVariant* v = nullptr;
  for (const auto& x : variants)
    if (x.name == o.variant) v = &x;
  const FragilityMotion* m = nullptr;
  for (const auto& fm : st.motions)
    if (fm.name == o.motion) m = &fm;
  if (!v || !m) {
    std::cerr << "railquake: error: " << (v ? "motion '" + o.motion : "variant '" + o.variant) << "' is not in "
              << st.file << "\n";
    return kExitBadInput;
  }
  CoupledRunOptions run = v->run;
  run.ida.count_leaders = leaders;
  const auto plan = plan_sub_cases(st.line, run.vehicle.car_length, run.cars, run.heading);
  if (o.sub_case < 0 || o.sub_case >= static_cast<int>(plan.size())) {
    std::cerr << "railquake: error: sub case " << o.sub_case << " is not in 0.." << plan.size() - 1 << "\n";
    return kExitBadInput;
  }
  if (o.car < 1 || o.car > run.cars) {
    std::cerr << "railquake: error: car " << o.car << " is not in 1.." << run.cars << "\n";
    return kExitBadInput;
  }
  if (!make_directory(dir)) return kExitBadInput;
  const GroundMotion base = load_motion(m->spec);
  const IntensityMeasures im = intensity_measures(base);
  const double pga = o.pga > 0.0 ? o.pga : im.pga;
  const GroundMotion g = scale(base, pga / im.pga);
  const SubCase& sc = plan[static_cast<std::size_t>(o.sub_case)];
  CoupledCase cc;
  cc.line = &st.line;
  cc.ground = &g;
  cc.dominance_time = dominance_time_of(m->spec, base);
  cc.x_front_at_dominance = sc.x_front_at_dominance;
  cc.series_car = o.car - 1;  // one car's series keeps the file small; every car's verdict is written
  const CoupledRunResult r = run_coupled(cc, run);
  std::printf("sub case %d (units %d-%d), %s at %.0f gal (PGV %.3f m/s), dominance time %.2f s, run %.2f-%.2f s, "
              "section %.0f-%.0f m, %d DOFs\n",
              sc.index, sc.first_unit, sc.first_unit + run.cars - 1, m->name.c_str(), 100 * pga,
              im.pgv * pga / im.pga, cc.dominance_time, r.t_start, r.t_end, r.x_section_start, r.x_section_end, r.dofs);
  std::printf("%s: %s, %ld steps, wall %.2f s (structure before: %ld steps)\n", r.summary.integrator.c_str(),
              to_string(r.summary.reason), static_cast<long>(r.summary.steps), r.wall_seconds,
              static_cast<long>(r.precursor.steps));
  std::cout << r.summary.report();
  std::printf("car  unit  max_lateral_mm  max_rise_mm  derailed_at_s  mode  guide_hit_at_s  deviated_at_s  max_surface_kN  max_guide_kN\n");
  for (std::size_t k = 0; k < r.cars.size(); ++k) {
    const CarVerdict& v = r.cars[k];
    std::printf("%zu  %d  %.1f  %.1f  %s  %s  %s  %s  %.0f  %.0f\n", k + 1, sc.car_unit[k], 1e3 * v.max_lateral_displacement,
                1e3 * v.max_rise, v.derailed ? std::to_string(v.derailed_at).c_str() : "-", to_string(v.mode),
                v.guide_hit_at >= 0.0 ? std::to_string(v.guide_hit_at).c_str() : "-", v.deviated ? std::to_string(v.deviated_at).c_str() : "-", 1e-3 * v.max_surface_force,
                1e-3 * v.max_guide_force);
  }
  std::ostringstream s;
  s.precision(8);
  s << "t_s,body_y_m,body_roll_rad,deck_under_body_m";
  for (int w = 0; w < 8; ++w) s << ",wheel" << w + 1 << "_lateral_m";
  for (int w = 0; w < 8; ++w) s << ",wheel" << w + 1 << "_rise_m";
  s << "\n";
  for (const auto& p : r.series) {
    s << p.t << "," << p.body_y << "," << p.body_roll << "," << p.deck_under_body;
    for (double x : p.wheel_lateral) s << "," << x;
    for (double x : p.wheel_rise) s << "," << x;
    s << "\n";
  }
  const auto series = dir / (stem + "_series.csv");
  if (!write_text(series, s.str())) return kExitFailure;
  // The run's verdicts and counters (the figure marks the moments of derailment and of
  // hitting the guide from them).
  std::ostringstream j;
  j.precision(10);
  auto t_or_null = [](bool b, double t) { return b ? std::to_string(t) : std::string("null"); };
  j << "{\n  \"railquake\": \"" << kVersion << "\",\n  \"study\": \"" << json_escape(st.file)
    << "\",\n  \"variant\": \"" << json_escape(v->name) << "\",\n  \"motion\": \"" << json_escape(m->name) << "\",\n  \"sub_case\": " << sc.index
    << ",\n  \"pga_gal\": " << 100 * pga << ",\n  \"pgv_m_s\": " << im.pgv * pga / im.pga
    << ",\n  \"dominance_time_s\": " << cc.dominance_time << ",\n  \"t_start_s\": " << r.t_start
    << ",\n  \"t_end_s\": " << r.t_end << ",\n  \"dofs\": " << r.dofs << ",\n  \"series_car\": " << o.car
    << ",\n  \"summary\": " << r.summary.to_json() << ",\n  \"wall_s\": " << r.wall_seconds << ",\n  \"cars\": [";
  for (std::size_t k = 0; k < r.cars.size(); ++k) {
    const CarVerdict& v = r.cars[k];
    j << (k ? "," : "") << "\n    {\"car\": " << k + 1 << ", \"unit\": " << sc.car_unit[k]
      << ", \"max_lateral_m\": " << v.max_lateral_displacement << ", \"max_rise_m\": " << v.max_rise
      << ", \"derailed_at_s\": " << t_or_null(v.derailed, v.derailed_at) << ", \"mode\": \"" << to_string(v.mode)
      << "\", \"guide_hit_at_s\": " << t_or_null(v.guide_hit_at >= 0.0, v.guide_hit_at)
      << ", \"deviated_at_s\": " << t_or_null(v.deviated, v.deviated_at)
      << ", \"max_surface_force_n\": " << v.max_surface_force << ", \"max_guide_force_n\": " << v.max_guide_force
      << ", \"max_rail_force_n\": " << v.max_rail_force << "}";
  }
  j << "\n  ]\n}\n";
  const auto json = dir / (stem + ".json");
  if (!write_text(json, j.str())) return kExitFailure;
  std::cout << "series (car " << o.car << "): " << series.string() << "; verdicts: " << json.string() << "\n";
  if (plot && run_figure_script("plot_coupled.py", {series.string(), json.string(), (dir / stem).string()}))
    std::cout << "figure: " << (dir / stem).string() << ".png, .svg\n";
  return r.summary.ok() ? kExitOk : kExitFailure;
}


void register_coupled_command(CommandRegistry& r) {
  auto args = std::make_shared<FragilityArguments>();
  FragilityArguments& a = *args;
  CLI::App* c = r.add("coupled", "One coupled run of a fragility study's sub case, with time series",
                      [args] { return run_fragility_command(*args); });
  c->add_option("STUDY", a.study, "Study file (YAML)")->required();
  c->add_option("--motion", a.motion, "Motion name in the study")->required();
  c->add_option("--variant", a.variant, "Variant name in the study (default: the base model)");
  c->add_option("--sub-case", a.sub_case, "Sub case index")->capture_default_str();
  c->add_option("--pga-gal", a.pga_gal, "PGA to scale the motion to [gal] (default: as loaded)")
      ->check(finite_positive("gal"));
  c->add_option("--car", a.car, "Car whose time series is written (1 = front)")->capture_default_str();
  c->add_option("--out", a.out_dir, "Output directory (created)")->capture_default_str();
  c->add_flag("!--no-plot", a.plot, "Do not make the figure");
  c->add_flag("--leaders", a.leaders,
              "Count which entries of the state set IDA's steps and failed its Newton iterations (in the report "
              "and the JSON summary)");
}

int run_fragility_command(const FragilityArguments& a) {
  return run_guarded([&] { return coupled(a); });
}

}  // namespace railquake::cli
