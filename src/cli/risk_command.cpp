#include "risk_command.h"

#include <memory>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli_support.h"
#include "command_registry.h"
#include "railquake/base/json.h"
#include "railquake/io/results_writer.h"  // json_number
#include "railquake/analysis/risk.h"
#include "railquake/integrators/run_summary.h"
#include "railquake/io/model_file.h"
#include "railquake/version.h"
#include "railquake/io/risk_file.h"

namespace railquake::cli {
namespace {

constexpr double kGalPerMs2 = 100.0;

// One (variant, motion) of the curves, with its event tree when its derailment is fitted.
struct MotionRisk {
  const RiskCurves* curves = nullptr;
  std::optional<EventTreeRisk> tree;
};

// The units of one (variant, motion) of the units file.
struct UnitGroup {
  std::string variant, motion;
  std::vector<const UnitLimitRow*> rows;  // in file order
  std::vector<UnitRisk> risks;            // of the rows with a result, in the same order
  int without_result = 0;
  LineRisk total;
};

std::string label(const std::string& variant, const std::string& motion) {
  return variant.empty() ? motion : "variant '" + variant + "', " + motion;
}

// A JSON number with 10 significant digits; null for what JSON cannot hold.
std::string num(double x) { return json_number(x, 10); }

// A CSV number; empty for infinity (no limit), as the units file writes it.
std::string cell(double x) { return std::isfinite(x) ? num(x) : std::string(); }

void print_pattern(const char* name, const PatternRisk* p, bool with_loss) {
  if (p == nullptr) {
    std::printf("  %-20s %12s  %12s  %12s  %12s\n", name, "n/a", "n/a", "n/a", "n/a");
    return;
  }
  char loss[32] = "n/a";
  if (with_loss) std::snprintf(loss, sizeof loss, "%.4e", p->expected_loss);
  std::printf("  %-20s %12.4e  %12.4e  %12.4e  %12s\n", name, p->frequency, p->probability, p->expected_cars, loss);
}

void print_motion(const MotionRisk& m, const RiskStudy& st) {
  const RiskCurves& c = *m.curves;
  std::printf("\n%s (%s fits): derailment median %.1f gal zeta %.4f", label(c.variant, c.motion).c_str(),
              c.fit.c_str(), c.derailment.theta * kGalPerMs2, c.derailment.beta);
  if (c.deviation) {
    std::printf(", deviation median %.1f gal zeta %.4f\n", c.deviation->theta * kGalPerMs2, c.deviation->beta);
  } else {
    std::printf(", deviation: none (%s)\n", c.message.c_str());
  }
  const EventTreeRisk& r = *m.tree;
  std::printf("  earthquakes with PGA >= %.0f gal: %.4e /year", st.hazard.pga.front() * kGalPerMs2,
              r.earthquake_frequency);
  if (st.options.extrapolate) {
    std::printf("; derailments from PGA below it (extrapolated): %.3e /year", r.below_table_frequency);
  }
  std::printf("\n  %-20s %12s  %12s  %12s  %12s\n", "pattern", "lambda [1/yr]", "P (annual)", "cars [1/yr]",
              "loss [1/yr]");
  print_pattern("safe", &r.safe, true);
  print_pattern("derailment only", r.derailment_only ? &*r.derailment_only : nullptr, true);
  print_pattern("deviation", r.deviation ? &*r.deviation : nullptr, true);
  print_pattern("derailment (all)", &r.derailment, r.expected_annual_loss.has_value());
  if (r.expected_annual_loss) {
    std::printf("  expected annual loss: %.4e (per damaged car: safe %g, derailment %g, deviation %g)\n",
                *r.expected_annual_loss, st.options.costs.safe, st.options.costs.derailment,
                st.options.costs.deviation);
  } else {
    std::printf("  expected annual loss: n/a (no deviation curve)\n");
  }
}

std::string pattern_json(const PatternRisk& p, bool with_loss) {
  return "{\"frequency\": " + num(p.frequency) + ", \"probability\": " + num(p.probability) +
         ", \"expected_cars\": " + num(p.expected_cars) +
         ", \"expected_loss\": " + (with_loss ? num(p.expected_loss) : std::string("null")) + "}";
}

std::string curve_json(const LognormalFragility& f) {
  return "{\"median_gal\": " + num(f.theta * kGalPerMs2) + ", \"zeta\": " + num(f.beta) + "}";
}

std::string risk_json(const RiskStudy& st, const std::vector<MotionRisk>& motions, const std::vector<UnitGroup>& groups) {
  std::ostringstream s;
  const RiskOptions& o = st.options;
  s << "{\n  \"railquake\": \"" << kVersion << "\",\n  \"risk\": \"line\",\n  \"file\": \"" << json_escape(st.file)
    << "\",\n  \"hazard\": \"" << json_escape(st.hazard_file) << "\",\n  \"hazard_points\": " << st.hazard.pga.size()
    << ",\n  \"hazard_pga_gal\": [" << num(st.hazard.pga.front() * kGalPerMs2) << ", "
    << num(st.hazard.pga.back() * kGalPerMs2) << "],\n  \"fragility\": \"" << json_escape(st.fragility_file)
    << "\",\n  \"units_file\": \"" << json_escape(st.units_file) << "\",\n  \"extrapolate\": "
    << (o.extrapolate ? "true" : "false") << ",\n  \"expected_running_cars\": " << num(o.expected_running_cars)
    << ",\n  \"existing_probability\": " << num(o.existing_probability) << ",\n  \"costs\": {\"safe\": "
    << num(o.costs.safe) << ", \"derailment\": " << num(o.costs.derailment) << ", \"deviation\": "
    << num(o.costs.deviation) << "},\n  \"motions\": [";
  for (std::size_t k = 0; k < motions.size(); ++k) {
    const RiskCurves& c = *motions[k].curves;
    s << (k ? "," : "") << "\n    {\"variant\": \"" << json_escape(c.variant) << "\", \"motion\": \""
      << json_escape(c.motion) << "\", \"fit\": \"" << c.fit << "\", \"message\": \"" << json_escape(c.message)
      << "\", \"computed\": " << (motions[k].tree ? "true" : "false");
    if (motions[k].tree) {
      const EventTreeRisk& r = *motions[k].tree;
      const bool loss = r.expected_annual_loss.has_value();
      s << ",\n     \"curves\": {\"derailment\": " << curve_json(c.derailment)
        << ", \"deviation\": " << (c.deviation ? curve_json(*c.deviation) : std::string("null")) << "},"
        << "\n     \"earthquake_frequency\": " << num(r.earthquake_frequency)
        << ", \"below_table_frequency\": " << num(r.below_table_frequency)
        << ",\n     \"patterns\": {\"safe\": " << pattern_json(r.safe, true)
        << ",\n                  \"derailment_only\": "
        << (r.derailment_only ? pattern_json(*r.derailment_only, true) : std::string("null"))
        << ",\n                  \"deviation\": "
        << (r.deviation ? pattern_json(*r.deviation, true) : std::string("null"))
        << "},\n     \"derailment_all\": " << pattern_json(r.derailment, loss)
        << ",\n     \"expected_annual_loss\": " << (loss ? num(*r.expected_annual_loss) : std::string("null"));
    }
    s << "}";
  }
  s << "\n  ],\n  \"units\": [";
  for (std::size_t k = 0; k < groups.size(); ++k) {
    const UnitGroup& g = groups[k];
    s << (k ? "," : "") << "\n    {\"variant\": \"" << json_escape(g.variant) << "\", \"motion\": \""
      << json_escape(g.motion) << "\", \"units\": " << g.rows.size() << ", \"without_result\": " << g.without_result
      << ", \"expected_derailed_cars\": " << num(g.total.expected_derailed_cars)
      << ", \"expected_deviated_cars\": " << num(g.total.expected_deviated_cars) << "}";
  }
  s << (groups.empty() ? "]\n}\n" : "\n  ]\n}\n");
  return s.str();
}

std::string risk_units_csv(const std::vector<UnitGroup>& groups) {
  std::ostringstream s;
  s << "variant,motion,unit,x_centre_m,pga_l_derailment_gal,pga_l_deviation_gal,failed,"
       "derailment_frequency_per_year,deviation_frequency_per_year,expected_derailed_cars_per_year,"
       "expected_deviated_cars_per_year\n";
  for (const UnitGroup& g : groups) {
    std::size_t next = 0;  // the next of g.risks
    for (const UnitLimitRow* row : g.rows) {
      const RiskUnit& u = row->limits;
      s << g.variant << "," << g.motion << "," << u.unit << "," << num(u.x) << ",";
      if (row->failed) {
        s << ",,1,,,,\n";
        continue;
      }
      const UnitRisk& r = g.risks[next++];
      s << cell(u.pga_derailment * kGalPerMs2) << "," << cell(u.pga_deviation * kGalPerMs2) << ",0,"
        << num(r.derailment_frequency) << "," << num(r.deviation_frequency) << "," << num(r.expected_derailed_cars)
        << "," << num(r.expected_deviated_cars) << "\n";
    }
  }
  return s.str();
}

std::vector<UnitGroup> unit_groups(const RiskStudy& st) {
  std::vector<UnitGroup> groups;
  std::map<std::pair<std::string, std::string>, std::size_t> index;
  for (const UnitLimitRow& row : st.units) {
    const auto key = std::make_pair(row.variant, row.motion);
    auto it = index.find(key);
    if (it == index.end()) {
      it = index.emplace(key, groups.size()).first;
      groups.push_back({row.variant, row.motion, {}, {}, 0, {}});
    }
    groups[it->second].rows.push_back(&row);
  }
  for (UnitGroup& g : groups) {
    std::vector<RiskUnit> with_result;
    for (const UnitLimitRow* row : g.rows) {
      if (row->failed) {
        ++g.without_result;
      } else {
        with_result.push_back(row->limits);
      }
    }
    g.risks = unit_risks(st.hazard, with_result, st.options);
    g.total = line_total(g.risks);
  }
  return groups;
}

}  // namespace

void register_risk_command(CommandRegistry& r) {
  auto args = std::make_shared<RiskArguments>();
  RiskArguments& a = *args;
  CLI::App* risk = r.add("risk", "Seismic risk: a hazard curve x the fragility curves (event tree)",
                         [args] { return run_risk_command(*args); });
  risk->add_option("RISK", a.file, "Risk file (YAML, see studies/risk.yaml)")->required();
  risk->add_option("--out", a.out_dir, "Directory for risk.json and risk_units.csv (optional)");
}

int run_risk_command(const RiskArguments& a) {
  return run_guarded([&] {
    const RiskStudy st = load_risk_study(a.file);
    const RiskOptions& o = st.options;
    std::printf("railquake %s: risk '%s'\n", kVersion, st.file.c_str());
    std::printf("hazard: %s, %zu points %.0f-%.0f gal (%.3e to %.3e /year), %s\n", st.hazard_file.c_str(),
                st.hazard.pga.size(), st.hazard.pga.front() * kGalPerMs2, st.hazard.pga.back() * kGalPerMs2,
                st.hazard.annual_frequency.front(), st.hazard.annual_frequency.back(),
                o.extrapolate ? "the end power laws extended beyond"
                              : "truncated (none below the first point, the top point for all above)");
    std::printf("fragility: %s, %zu curve set(s); expected running cars %g, vehicle existing probability %g\n",
                st.fragility_file.empty() ? "given in the risk file" : st.fragility_file.c_str(), st.curves.size(),
                o.expected_running_cars, o.existing_probability);

    int missing = 0;
    std::vector<MotionRisk> motions;
    for (const RiskCurves& c : st.curves) {
      MotionRisk m;
      m.curves = &c;
      if (!c.derailment_fitted) {
        std::cerr << "railquake: error: " << label(c.variant, c.motion) << ": no risk: " << c.message << "\n";
        ++missing;
      } else {
        if (!c.deviation) {
          std::cerr << "railquake: warning: " << label(c.variant, c.motion) << ": " << c.message
                    << ": only the safe and all-derailment frequencies, no loss\n";
        }
        m.tree = event_tree_risk(st.hazard, c.derailment, c.deviation, o);
        print_motion(m, st);
      }
      motions.push_back(m);
    }

    const std::vector<UnitGroup> groups = unit_groups(st);
    if (!groups.empty()) {
      std::printf("\nunits (%s): lambda(PGA_L) x existing probability %g per unit; no limit counts 0\n",
                  st.units_file.c_str(), o.existing_probability);
      for (const UnitGroup& g : groups) {
        std::printf("  %s: %zu units (%d without a result): derailed cars %.4e /year, deviated cars %.4e /year\n",
                    label(g.variant, g.motion).c_str(), g.rows.size(), g.without_result,
                    g.total.expected_derailed_cars, g.total.expected_deviated_cars);
      }
    }

    if (!a.out_dir.empty()) {
      if (!make_directory(a.out_dir)) return kExitBadInput;
      const auto json = std::filesystem::path(a.out_dir) / "risk.json";
      const auto csv = std::filesystem::path(a.out_dir) / "risk_units.csv";
      std::vector<std::pair<std::filesystem::path, std::string>> files{{json, risk_json(st, motions, groups)}};
      if (!groups.empty()) files.emplace_back(csv, risk_units_csv(groups));
      if (!write_texts(files)) return kExitFailure;
      std::cout << "results: " << json.string() << (groups.empty() ? "" : ", " + csv.string()) << "\n";
    }
    return missing == 0 ? 0 : 1;
  });
}

}  // namespace railquake::cli
