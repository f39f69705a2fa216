#include "study_report.h"

#include "cli_support.h"
#include "command_registry.h"
#include "fragility_command.h"

#include <algorithm>
#include <map>
#include <memory>
#include <cstdio>
#include <iostream>
#include <string>
#include <thread>

#include "railquake/study/fragility_engine.h"

namespace railquake::cli {

int write_study_report(const FragilityStudy& st, const CaseStore& store, const std::filesystem::path& out, bool plot) {
  if (!make_directory(out)) return kExitBadInput;
  const ComposedStudy c = compose_study(st, store);
  double wall = 0.0;
  int jobs = 0;
  if (auto w = store.meta("last_run_wall_s")) wall = std::stod(*w);
  if (auto j = store.meta("last_run_jobs")) jobs = std::stoi(*j);
  const auto units = out / "fragility_units.csv", counts = out / "fragility_counts.csv", runs = out / "fragility_runs.csv",
             json = out / "fragility.json";
  if (!write_texts({{units, fragility_units_csv(c.results)},
                    {counts, fragility_counts_csv(c.results)},
                    {runs, fragility_runs_csv(c.results)},
                    {json, fragility_json(st, c.results, wall, jobs)}}))
    return kExitFailure;
  int failed = 0, deviation_failed = 0;
  std::cout << "variant  motion  state  median_gal (95% curvature; bootstrap)  zeta  R2(lsq)  median_lsq_gal  zeta_lsq  "
               "median_pgv_m_s\n";
  for (const auto& r : c.results) {
    failed += r.failed_units;
    deviation_failed += r.deviation_failed_units;
    const std::string v = r.variant.empty() ? "-" : r.variant;
    for (const FragilityCurve* k : {&r.derailment, &r.deviation}) {
      if (k->state.empty()) continue;
      if (!k->fitted) {
        std::printf("%s  %s  %s  not fitted: %s\n", v.c_str(), r.name.c_str(), k->state.c_str(), k->message.c_str());
        continue;
      }
      std::printf("%s  %s  %s  %.0f (%.0f-%.0f; %.0f-%.0f)  %.3f  %.3f  %.0f  %.3f  %.3f\n", v.c_str(), r.name.c_str(),
                  k->state.c_str(), 100 * k->mle.theta, 100 * k->mle.theta_low, 100 * k->mle.theta_high,
                  100 * k->mle.theta_boot_low, 100 * k->mle.theta_boot_high, k->mle.beta, k->lsq.r_squared,
                  100 * k->lsq.theta, k->lsq.beta, k->median_pgv);
    }
  }
  std::printf("%d unit(s) without a result, %d with a derailment limit but no deviation limit; %zu case(s) missing "
              "from the store\n", failed, deviation_failed, c.missing.size());
  for (std::size_t k = 0; k < c.missing.size() && k < 10; ++k) std::printf("  missing: %s\n", c.missing[k].c_str());
  std::cout << "results: " << units.string() << ", " << counts.string() << ", " << runs.string() << ", "
            << json.string() << "\n";
  if (plot && st.figures && run_figure_script("plot_fragility.py", {units.string(), counts.string(), json.string(),
                                                        (out / "fragility").string()}))
    std::cout << "figures: " << (out / "fragility").string() << ".png, .svg, " << (out / "fragility").string()
              << "_pga_l.png, .svg" << (st.variants.size() > 1 ? ", _variants.png, .svg" : "") << "\n";
  return failed == 0 && deviation_failed == 0 && c.missing.empty() ? 0 : 1;
}

int write_series_outputs(const FragilityStudy& st, CaseStore& store, const std::filesystem::path& out, bool plot) {
  int rc = 0;
  const auto variants = st.effective_variants();
  for (const SeriesOutput& o : st.series) {
    std::string variant_text, motion_text;
    for (const auto& v : variants)
      if (v.name == o.variant) variant_text = v.input_text;
    for (const auto& m : st.motions)
      if (m.name == o.motion) motion_text = m.input_text;
    const std::string stem = o.stem();
    const std::string hash = hash_hex(fnv1a64(railquake_code_identity() + "\nstudy:" + st.input_text + "\nvariant:" +
                                              variant_text + "\nmotion:" + motion_text + "\nseries:" + stem));
    const auto dir = out / "series";
    if (store.meta("series:" + stem) == hash && std::filesystem::exists(dir / (stem + ".json"))) {
      std::cout << "series " << stem << ": from the store\n";
      continue;
    }
    std::cout << "series " << stem << ":\n" << std::flush;
    const int r = write_coupled_output(st, o, dir, stem, plot && st.figures);
    if (r == 0)
      store.set_meta("series:" + stem, hash);
    else
      rc = 1;
  }
  return rc;
}

namespace {

FragilityStudy load_study_for(const StudyArguments& a) {
  FragilityStudy st = load_fragility_study(a.study);
  if (!a.sub_cases.empty()) {
    st.sub_cases = a.sub_cases;
    if (std::string why; !st.IsValid(&why)) throw std::invalid_argument("--sub-cases: " + why);
  }
  return st;
}

void print_fragility_plan(const FragilityStudy& st, const CaseStore* store, int jobs) {
  const auto variants = st.effective_variants();
  std::cout << "study '" << st.name << "' (" << st.file << "): " << variants.size() << " variant(s) x "
            << st.motions.size() << " motion(s) x sub cases; search " << to_string(st.search.method) << " "
            << 100 * st.search.pga_min << "-" << 100 * st.search.pga_max << " gal step " << 100 * st.search.step << " ("
            << st.search.num_levels() << " levels)\n";
  std::map<std::string, CaseState> state;
  if (store)
    for (const CaseStatusRow& r : study_status(st, *store)) state[r.planned.key] = r.state;
  std::cout << "case  variant  motion  sub_case  units  cars  window_s  input_hash  store\n";
  for (const StudyCase& c : plan_study(st)) {
    const CoupledRunOptions& run = variants[c.variant].run;
    const auto sc = plan_sub_cases(st.line, run.vehicle.car_length, run.cars, run.heading)[static_cast<std::size_t>(c.sub_case)];
    std::printf("%s  %s  %s  %d  %d-%d  %d  %.1f  %s  %s\n", c.key.c_str(), variants[c.variant].name.empty() ? "-" : variants[c.variant].name.c_str(),
                st.motions[c.motion].name.c_str(), c.sub_case, sc.first_owned, sc.first_owned + sc.owned_units - 1,
                run.cars, run.lead_time + run.tail_time, c.input_hash.c_str(),
                state.count(c.key) ? to_string(state[c.key]) : "missing");
  }
  const StudyEstimate e = estimate_study(st, store);
  std::printf("%d case(s), %d to run; about %.1f coupled runs per case at %.1f s each (%s): %.2f core-hours, "
              "about %s wall on %d thread(s)\n",
              e.cases, e.pending, e.runs_per_case, e.seconds_per_run,
              e.measured ? "measured in this store" : "estimated: 1.2 s per simulated second of 8 cars, Release",
              e.core_seconds / 3600.0, hms(e.core_seconds / std::min(jobs, std::max(1, e.pending))).c_str(), jobs);
}

void print_fragility_remaining(const FragilityStudy& st, const CaseStore& store, int jobs) {
  const StudyEstimate e = estimate_study(st, &store);
  if (e.pending > 0)
    std::printf("remaining: %d case(s), about %s on %d thread(s)\n", e.pending,
                hms(e.core_seconds / std::min(jobs, e.pending)).c_str(), jobs);
}

}  // namespace

CliStudy load_fragility_cli_study(const StudyArguments& a) {
  auto kind = std::make_unique<FragilityKind>(load_study_for(a));
  const FragilityStudy* st = &kind->study();  // lives as long as the CliStudy holds the kind
  CliStudy s;
  s.kind = std::move(kind);
  s.print_plan = [st](const CaseStore* store, int jobs) { print_fragility_plan(*st, store, jobs); };
  s.print_remaining = [st](const CaseStore& store, int jobs) { print_fragility_remaining(*st, store, jobs); };
  s.report = [st](CaseStore& store, const std::filesystem::path& out, bool plot) {
    return write_study_report(*st, store, out, plot);
  };
  s.after_run = [st](CaseStore& store, const std::filesystem::path& out, bool plot) {
    return write_series_outputs(*st, store, out, plot);
  };
  return s;
}

}  // namespace railquake::cli
