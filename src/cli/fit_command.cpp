#include "fit_command.h"

#include <memory>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>

#include <CLI/CLI.hpp>

#include "cli_support.h"
#include "command_registry.h"
#include "cli_validators.h"
#include "railquake/base/json.h"
#include "railquake/io/results_writer.h"  // json_number
#include "railquake/analysis/fragility.h"
#include "railquake/integrators/run_summary.h"
#include "railquake/io/model_file.h"
#include "railquake/version.h"
#include "railquake/io/fragility_counts_file.h"

namespace railquake::cli {
namespace {

void print(const char* what, const LognormalFit& f, bool bootstrap) {
  std::printf("%s: median %.6g, zeta %.6g, log-likelihood %.6g, R^2 %.4f, %s\n", what, f.theta, f.beta,
              f.log_likelihood, f.r_squared, f.converged ? "converged" : "NOT converged");
  if (f.theta_high > 0.0)
    std::printf("  95%% (curvature): median %.6g-%.6g, zeta %.6g-%.6g\n", f.theta_low, f.theta_high, f.beta_low, f.beta_high);
  if (bootstrap) {
    if (f.theta_boot_high > 0.0)
      std::printf("  95%% (bootstrap): median %.6g-%.6g, zeta %.6g-%.6g\n", f.theta_boot_low, f.theta_boot_high,
                  f.beta_boot_low, f.beta_boot_high);
    else
      std::printf("  95%% (bootstrap): none (fewer than 2 usable draws)\n");
    std::printf("  bootstrap draws: %d used, %d left out (no finite fit or not converged)\n", f.bootstrap_used,
                f.bootstrap_dropped);
  }
}

// A JSON number with 10 significant digits; null for what JSON cannot hold.
std::string num(double x) { return json_number(x, 10); }
std::string interval(double lo, double hi) { return json_interval(lo, hi, 10); }

std::string json(const LognormalFit& f) {
  std::ostringstream s;
  s << "{\"median\": " << num(f.theta) << ", \"zeta\": " << num(f.beta) << ", \"log_likelihood\": "
    << num(f.log_likelihood) << ", \"r_squared\": " << num(f.r_squared)
    << ", \"converged\": " << (f.converged ? "true" : "false")
    << ", \"median_95\": " << interval(f.theta_low, f.theta_high) << ", \"zeta_95\": " << interval(f.beta_low, f.beta_high)
    << ", \"median_95_bootstrap\": " << interval(f.theta_boot_low, f.theta_boot_high)
    << ", \"zeta_95_bootstrap\": " << interval(f.beta_boot_low, f.beta_boot_high)
    << ", \"bootstrap_used\": " << f.bootstrap_used << ", \"bootstrap_dropped\": " << f.bootstrap_dropped
    << ", \"iterations\": " << f.iterations << ", \"message\": \"" << json_escape(f.message) << "\"}";
  return s.str();
}

}  // namespace

void register_fit_command(CommandRegistry& r) {
  auto args = std::make_shared<FitArguments>();
  FitArguments& a = *args;
  CLI::App* fit = r.add("fit", "Lognormal fragility fit of counts (im,n,failures CSV)",
                        [args] { return run_fit_command(*args); });
  fit->add_option("COUNTS", a.counts, "CSV with the header im,n,failures")->required();
  fit->add_option("--bootstrap", a.bootstrap, "Parametric bootstrap samples (0 = none)")->check(CLI::Range(0, 100000))->capture_default_str();
  fit->add_option("--seed", a.seed, "Seed of the bootstrap")->check(seed_value())->capture_default_str();
  fit->add_option("--out", a.out_dir, "Directory for fit.json (optional)");
}

int run_fit_command(const FitArguments& a) {
  return run_guarded([&] {
    const FragilityCounts counts = load_fragility_counts(a.counts);
    FragilityFitOptions o;
    o.bootstrap_samples = a.bootstrap;
    o.seed = a.seed;
    const LognormalFit ml = fit_maximum_likelihood(counts, o);
    const LognormalFit ls = fit_least_squares(counts, o);
    std::printf("%s: %zu levels, %d cases\n", a.counts.c_str(), counts.im.size(), [&] {
      int n = 0;
      for (int c : counts.cases) n += c;
      return n;
    }());
    print("maximum likelihood (binomial)", ml, a.bootstrap > 0);
    print("least squares on the fractions", ls, a.bootstrap > 0);
    if (!a.out_dir.empty()) {
      if (!make_directory(a.out_dir)) return kExitBadInput;
      const auto path = std::filesystem::path(a.out_dir) / "fit.json";
      std::ostringstream j;
      j << "{\n  \"railquake\": \"" << kVersion << "\",\n  \"counts\": \"" << json_escape(a.counts)
        << "\",\n  \"maximum_likelihood\": " << json(ml) << ",\n  \"least_squares\": " << json(ls) << "\n}\n";
      if (!write_text(path, j.str())) return kExitFailure;
      std::cout << "results: " << path.string() << "\n";
    }
    return ml.converged && ls.converged ? 0 : 1;
  });
}

}  // namespace railquake::cli
