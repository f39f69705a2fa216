#include "motion_command.h"

#include "cli_support.h"
#include "command_registry.h"
#include "cli_validators.h"

#include <memory>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include <CLI/CLI.hpp>

#include "railquake/base/json.h"
#include "railquake/integrators/run_summary.h"
#include "railquake/io/record_reader.h"
#include "railquake/io/synthesis_file.h"
#include "railquake/seismic/dominance.h"
#include "railquake/seismic/motion_processing.h"
#include "railquake/seismic/response_spectrum.h"
#include "railquake/seismic/synthesis.h"
#include "railquake/version.h"

namespace railquake::cli {
namespace {


std::string number(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.10g", x);
  return buffer;
}

// 17 significant digits: the wave file reads back to the same doubles.
std::string exact(double x) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.17g", x);
  return buffer;
}

// The figure script, run with Debian's python (where python3-matplotlib lives).
bool plot(const std::vector<std::string>& arguments) {
  return run_figure_script("plot_motion.py", arguments);
}

GroundMotion read(const MotionArguments& a) {
  RecordReadOptions o;
  o.format = *parse_record_format(a.format);  // CLI11 checked the choice
  if (!a.units.empty()) o.unit = parse_acceleration_unit(a.units);
  return read_record(a.file, o);
}

std::string spectrum_csv(const std::vector<SpectrumPoint>& s, const std::vector<double>* target,
                         double band_min, double band_max) {
  std::ostringstream csv;
  csv << "period_s,sd_m,psv_m_s,psa_m_s2,psa_g" << (target ? ",target_psa_m_s2,band_min_s,band_max_s" : "") << "\n";
  for (std::size_t i = 0; i < s.size(); ++i) {
    csv << number(s[i].period) << "," << number(s[i].sd) << "," << number(s[i].psv) << ","
        << number(s[i].psa) << "," << number(s[i].psa / kStandardGravity);
    if (target) csv << "," << number((*target)[i]) << "," << number(band_min) << "," << number(band_max);
    csv << "\n";
  }
  return csv.str();
}

std::string measures_json(const IntensityMeasures& m) {
  std::ostringstream j;
  j << "{\"pga_m_s2\": " << number(m.pga) << ", \"pga_g\": " << number(m.pga / kStandardGravity)
    << ", \"pga_gal\": " << number(100.0 * m.pga) << ", \"pga_time_s\": " << number(m.pga_time)
    << ", \"pgv_m_s\": " << number(m.pgv) << ", \"pgd_m\": " << number(m.pgd)
    << ", \"arias_m_s\": " << number(m.arias) << ", \"t05_s\": " << number(m.t05)
    << ", \"t95_s\": " << number(m.t95) << ", \"d5_95_s\": " << number(m.d5_95()) << "}";
  return j.str();
}

std::string strings_json(const std::vector<std::string>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", \"" : "\"") + json_escape(v[i]) + "\"";
  return s + "]";
}

std::string motion_json(const GroundMotion& g) {
  std::ostringstream j;
  j << "\"name\": \"" << json_escape(g.name) << "\", \"source\": \"" << json_escape(g.source)
    << "\", \"format\": \"" << json_escape(g.format) << "\", \"source_unit\": \"" << to_string(g.source_unit)
    << "\", \"npts\": " << g.size() << ", \"dt_s\": " << number(g.dt) << ", \"duration_s\": " << number(g.duration());
  if (g.header_pga) j << ", \"header_pga_m_s2\": " << number(*g.header_pga);
  j << ", \"processing\": " << strings_json(g.processing);
  return j.str();
}

void print_measures(const IntensityMeasures& m) {
  std::printf("  PGA %.4g m/s2 (%.4g g, %.4g gal) at %.3f s\n", m.pga, m.pga / kStandardGravity, 100.0 * m.pga, m.pga_time);
  std::printf("  PGV %.4g m/s, PGD %.4g m, Arias %.4g m/s, 5-95%% %.2f-%.2f s (%.2f s)\n", m.pgv, m.pgd, m.arias, m.t05, m.t95, m.d5_95());
}

int info(const MotionArguments& a) {
  const GroundMotion raw = read(a);
  GroundMotion g = raw;
  if (a.pga_gal) g = scale_to_pga(g, 0.01 * *a.pga_gal);
  if (a.baseline) {
    BaselineOptions b;
    b.degree = a.baseline_degree;
    g = baseline_correct(g, b);
  }
  if (!a.band_pass.empty()) {
    BandPassOptions f;
    f.low_hz = a.band_pass[0];
    f.high_hz = a.band_pass[1];
    g = band_pass(g, f);
  }
  const IntensityMeasures as_read = intensity_measures(raw), m = intensity_measures(g);
  DominanceOptions d;
  if (!a.dominance_band.empty()) {
    d.low_hz = a.dominance_band[0];
    d.high_hz = a.dominance_band[1];
  }
  if (a.dominance_window > 0.0) d.window = a.dominance_window;
  const DominanceResult dom = dominance_time(g, d);

  std::printf("%s: %s, %zu samples at dt %.6g s (%.2f s), source unit %s\n", a.file.c_str(), g.format.c_str(), g.size(), g.dt, g.duration(), to_string(g.source_unit));
  if (raw.header_pga) std::printf("  header peak %.6g gal; as read %.6g gal\n", 100.0 * *raw.header_pga, 100.0 * as_read.pga);
  for (const std::string& p : g.processing) std::printf("  processing: %s\n", p.c_str());
  print_measures(m);
  std::printf("  dominance time %.2f s (window %.2f-%.2f s, band %.2g-%.2g Hz, %.0f%% of the band's energy)\n", dom.time, dom.window_start, dom.window_end, d.low_hz, d.high_hz, 100.0 * dom.energy_share);

  const std::filesystem::path out(a.out_dir);
  if (!make_directory(out)) return kExitBadInput;
  std::ostringstream j;
  j << "{\n  \"railquake\": \"" << kVersion << "\",\n  " << motion_json(g) << ",\n  \"as_read\": "
    << measures_json(as_read) << ",\n  \"processed\": " << measures_json(m)
    << ",\n  \"dominance\": {\"time_s\": " << number(dom.time) << ", \"window_start_s\": " << number(dom.window_start)
    << ", \"window_end_s\": " << number(dom.window_end) << ", \"energy_share\": " << number(dom.energy_share)
    << ", \"band_hz\": [" << number(d.low_hz) << ", " << number(d.high_hz) << "], \"window_s\": " << number(d.window)
    << ", \"definition\": \"centre of the window with the largest integral of the band-passed acceleration squared\"}\n}\n";
  const std::filesystem::path json = out / (g.name + "_info.json");
  if (!write_text(json, j.str())) return kExitFailure;
  std::cout << "results: " << json.string() << "\n";
  return kExitOk;
}

int spectrum(const MotionArguments& a) {
  const GroundMotion g = read(a);
  SpectrumOptions o = a.peer_procedure ? peer_spectrum_options(a.damping) : SpectrumOptions{};
  o.damping = a.damping;
  const std::vector<double> periods = log_spaced_periods(a.t_min, a.t_max, a.points);
  const std::vector<SpectrumPoint> s = response_spectrum(g, periods, o);
  const std::filesystem::path out(a.out_dir);
  if (!make_directory(out)) return kExitBadInput;
  const std::filesystem::path csv = out / (g.name + "_spectrum.csv");
  if (!write_text(csv, spectrum_csv(s, nullptr, 0.0, 0.0))) return kExitFailure;
  std::size_t peak = 0;
  for (std::size_t i = 0; i < s.size(); ++i) if (s[i].psa > s[peak].psa) peak = i;
  std::printf("%s: %d-point %.0f%%-damped spectrum %.3g-%.3g s%s; peak PSA %.4g g at %.3g s\n", a.file.c_str(), a.points, 100.0 * a.damping, a.t_min, a.t_max, a.peer_procedure ? " (PEER's procedure)" : "", s[peak].psa / kStandardGravity, s[peak].period);
  std::cout << "results: " << csv.string() << "\n";
  if (a.plot && plot({"spectrum", csv.string(), (out / (g.name + "_spectrum")).string(), "--title", g.name}))
    std::cout << "figure: " << (out / (g.name + "_spectrum")).string() << ".png, .svg\n";
  return kExitOk;
}

int synth(const MotionArguments& a) {
  SynthesisFile f = load_synthesis_file(a.file);
  f.options.seed = *a.seed;
  const SynthesisResult r = synthesise(f.target, f.options);
  const std::filesystem::path wave(a.out_file);
  const std::filesystem::path dir = wave.parent_path().empty() ? std::filesystem::path(".") : wave.parent_path();
  if (!make_directory(dir)) return kExitBadInput;
  const std::filesystem::path stem = dir / wave.stem();

  std::ostringstream w;
  w << "time (s),acceleration (m/s2)\n";
  for (std::size_t i = 0; i < r.motion.size(); ++i) w << exact(r.motion.time(i)) << "," << exact(r.motion.acceleration[i]) << "\n";
  const std::string spectrum_path = stem.string() + "_spectrum.csv", json_path = stem.string() + ".json";
  if (!write_text(wave, w.str()) ||
      !write_text(spectrum_path, spectrum_csv(r.spectrum, &r.target, f.options.band_min, f.options.band_max)))
    return kExitFailure;
  const IntensityMeasures m = intensity_measures(r.motion);
  std::ostringstream j;
  j << "{\n  \"railquake\": \"" << kVersion << "\",\n  \"target_file\": \"" << json_escape(f.file)
    << "\",\n  \"target_hash\": \"" << std::hex << f.source_hash << std::dec << "\",\n  \"target\": \""
    << json_escape(f.name) << "\",\n  \"seed\": " << f.options.seed << ",\n  \"iterations\": " << r.iterations
    << ",\n  \"within_tolerance\": " << (r.converged ? "true" : "false") << ",\n  \"max_deviation\": " << number(r.max_deviation)
    << ",\n  \"worst_period_s\": " << number(r.worst_period) << ",\n  \"band_s\": [" << number(f.options.band_min) << ", "
    << number(f.options.band_max) << "],\n  \"tolerance\": " << number(f.options.tolerance) << ",\n  \"control_periods\": "
    << f.options.control_points << ",\n  ";
  if (f.standard_pga) j << "\"standard_pga_gal\": " << number(100.0 * *f.standard_pga) << ",\n  ";
  j << motion_json(r.motion) << ",\n  \"measures\": " << measures_json(m) << "\n}\n";
  if (!write_text(json_path, j.str())) return kExitFailure;

  std::printf("%s, seed %llu: %d iteration(s), max |Sa/target - 1| = %.3f over %.3g-%.3g s (at %.3g s) %s\n", f.name.c_str(), static_cast<unsigned long long>(f.options.seed), r.iterations, r.max_deviation, f.options.band_min, f.options.band_max, r.worst_period, r.converged ? "within the tolerance" : "OUTSIDE the tolerance");
  print_measures(m);
  if (f.standard_pga) std::printf("  (the standard wave's own PGA: %.0f gal; studies scale by PGA)\n", 100.0 * *f.standard_pga);
  std::cout << "results: " << wave.string() << ", " << spectrum_path << ", " << json_path << "\n";
  if (a.plot && plot({"synth", wave.string(), spectrum_path, stem.string(), "--title", f.name + ", seed " + std::to_string(f.options.seed)}))
    std::cout << "figure: " << stem.string() << ".png, .svg\n";
  if (!r.converged) {
    std::cerr << "railquake: error: the synthesised wave is outside the tolerance " << f.options.tolerance
              << " (max deviation " << r.max_deviation << " at " << r.worst_period << " s); written anyway\n";
    return kExitFailure;
  }
  return kExitOk;
}

const CLI::Validator kPositive(
    [](std::string& s) -> std::string {
      try {
        std::size_t used = 0;
        const double x = std::stod(s, &used);
        if (used == s.size() && std::isfinite(x) && x > 0.0) return "";
      } catch (const std::exception&) {
      }
      return "must be a finite number > 0, got '" + s + "'";
    },
    "X>0");

}  // namespace

void register_motion_command(CommandRegistry& r) {
  auto args = std::make_shared<MotionArguments>();
  MotionArguments& a = *args;
  CLI::App* motion = r.add("motion", "Ground motions: records, spectra, synthesis",
                           [args] { return run_motion_command(*args); });
  motion->require_subcommand(1);
  auto record_options = [&](CLI::App* c) {
    c->add_option("FILE", a.file, "Record: PEER AT2, K-NET/KiK-net ASCII, two-column text")->required();
    c->add_option("--format", a.format, "Record format")->check(CLI::IsMember({"auto", "at2", "knet", "two-column"}))->capture_default_str();
    c->add_option("--units", a.units, "Acceleration unit of a two-column file")->check(CLI::IsMember({"g", "gal", "m/s2"}));
    c->add_option("--out", a.out_dir, "Output directory (created)")->capture_default_str();
  };
  CLI::App* info_cmd = motion->add_subcommand("info", "PGA, PGV, PGD, Arias, 5-95% duration, dominance time");
  record_options(info_cmd);
  info_cmd->add_flag("!--no-baseline", a.baseline, "PGV/PGD without the baseline correction");
  info_cmd->add_option("--baseline-degree", a.baseline_degree, "Degree of the baseline polynomial")->check(CLI::Range(3, 10))->capture_default_str();
  info_cmd->add_option("--band-pass", a.band_pass, "Band-pass LOW HIGH Hz (0 = that edge off)")->expected(2);
  info_cmd->add_option("--pga-gal", a.pga_gal, "Scale to this PGA first")->check(kPositive);
  info_cmd->add_option("--dominance-band", a.dominance_band, "Band LOW HIGH Hz of the dominance time (default 0.4 2.5)")->expected(2);
  info_cmd->add_option("--dominance-window", a.dominance_window, "Window of the dominance time, s (default 4)")->check(kPositive);
  info_cmd->callback([&] { a.command = "info"; });

  CLI::App* spectrum_cmd = motion->add_subcommand("spectrum", "Elastic response spectrum (CSV and figure)");
  record_options(spectrum_cmd);
  spectrum_cmd->add_option("--damping", a.damping, "Damping ratio")->check(finite_in(0.0, 0.99))->capture_default_str();
  spectrum_cmd->add_option("--t-min", a.t_min, "Shortest period, s")->check(kPositive)->capture_default_str();
  spectrum_cmd->add_option("--t-max", a.t_max, "Longest period, s")->check(kPositive)->capture_default_str();
  spectrum_cmd->add_option("--points", a.points, "Log-spaced periods")->check(CLI::Range(2, 100000))->capture_default_str();
  spectrum_cmd->add_flag("--peer-procedure", a.peer_procedure, "PEER's procedure (10 points per period, peak at the points)");
  spectrum_cmd->add_flag("!--no-plot", a.plot, "Do not make the figure");
  spectrum_cmd->callback([&] { a.command = "spectrum"; });

  CLI::App* synth_cmd = motion->add_subcommand("synth", "Spectrum-compatible accelerogram from a target file");
  synth_cmd->add_option("TARGET", a.file, "Synthesis target file (YAML, e.g. models/motions/l2_spectrum_II_g2.yaml)")->required();
  synth_cmd->add_option("--seed", a.seed, "Seed of the random phases")->check(seed_value())->required();
  synth_cmd->add_option("--out", a.out_file, "Wave file to write (CSV; beside it _spectrum.csv, .json, .png)")->required();
  synth_cmd->add_flag("!--no-plot", a.plot, "Do not make the figure");
  synth_cmd->callback([&] { a.command = "synth"; });
}

int run_motion_command(const MotionArguments& a) {
  return run_guarded([&] {
    if (a.command == "spectrum" && !(a.t_max > a.t_min)) {
      std::cerr << "railquake: error: --t-max (" << a.t_max << ") must exceed --t-min (" << a.t_min << ")\n";
      return kExitBadInput;
    }
    if (a.command == "info") return info(a);
    if (a.command == "spectrum") return spectrum(a);
    return synth(a);
  });
}

}  // namespace railquake::cli
