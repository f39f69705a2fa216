#include "study_command.h"

#include "cli_support.h"
#include "command_registry.h"
#include "study_report.h"

#include <memory>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <thread>

#include <CLI/CLI.hpp>

#include "railquake/study/study_engine.h"
#include "railquake/version.h"

namespace railquake::cli {

std::filesystem::path study_out_dir(const StudyArguments& a) {
  if (!a.out_dir.empty()) return a.out_dir;
  return std::filesystem::path("out") / std::filesystem::path(a.study).stem();
}

FragilityStudy load_study_for(const StudyArguments& a) {
  FragilityStudy st = load_fragility_study(a.study);
  if (!a.sub_cases.empty()) {
    st.sub_cases = a.sub_cases;
    if (std::string why; !st.IsValid(&why)) throw std::invalid_argument("--sub-cases: " + why);
  }
  return st;
}

namespace {


int threads_of(int jobs) { return jobs > 0 ? jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency())); }

std::string hms(double s) {
  char buf[32];
  const long t = static_cast<long>(s + 0.5);
  std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", t / 3600, t / 60 % 60, t % 60);
  return buf;
}

int plan(const StudyArguments& a) {
  const FragilityStudy st = load_study_for(a);
  const auto store_path = study_out_dir(a) / "study.sqlite";
  std::unique_ptr<StudyStore> store;
  if (std::filesystem::exists(store_path)) store = std::make_unique<StudyStore>(store_path.string());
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
  const StudyEstimate e = estimate_study(st, store.get());
  const int jobs = threads_of(a.jobs);
  std::printf("%d case(s), %d to run; about %.1f coupled runs per case at %.1f s each (%s): %.2f core-hours, "
              "about %s wall on %d thread(s)\n",
              e.cases, e.pending, e.runs_per_case, e.seconds_per_run,
              e.measured ? "measured in this store" : "estimated: 1.2 s per simulated second of 8 cars, Release",
              e.core_seconds / 3600.0, hms(e.core_seconds / std::min(jobs, std::max(1, e.pending))).c_str(), jobs);
  return kExitOk;
}

int status(const StudyArguments& a) {
  const FragilityStudy st = load_study_for(a);
  const auto store_path = study_out_dir(a) / "study.sqlite";
  if (!std::filesystem::exists(store_path)) {
    std::cout << "no store at " << store_path.string() << ": nothing has run (" << plan_study(st).size()
              << " case(s) planned)\n";
    return kExitOk;
  }
  StudyStore store(store_path.string(), StudyStore::Mode::read_only);  // status changes nothing
  std::map<CaseState, int> count;
  double wall = 0.0;
  const auto rows = study_status(st, store);
  for (const CaseStatusRow& r : rows) {
    ++count[r.state];
    if (r.state == CaseState::done || r.state == CaseState::failed) wall += r.stored->wall_seconds;
  }
  std::printf("%s: %zu case(s): %d done, %d failed, %d interrupted, %d stale, %d missing; %.0f s of case wall time stored\n",
              store_path.string().c_str(), rows.size(), count[CaseState::done], count[CaseState::failed],
              count[CaseState::running], count[CaseState::stale], count[CaseState::missing], wall);
  for (const CaseStatusRow& r : rows)
    if (r.state == CaseState::failed || r.state == CaseState::running)
      std::printf("  %s  %s  %s\n", r.planned.key.c_str(), to_string(r.state), r.stored->reason.c_str());
  const StudyEstimate e = estimate_study(st, &store);
  if (e.pending > 0)
    std::printf("remaining: %d case(s), about %s on %d thread(s)\n", e.pending,
                hms(e.core_seconds / std::min(threads_of(a.jobs), e.pending)).c_str(), threads_of(a.jobs));
  return kExitOk;
}

// The progress line: live on a terminal, silent otherwise (--verbose: a line per run).
class Progress {
 public:
  explicit Progress(bool verbose) : tty_(isatty(STDERR_FILENO) == 1), verbose_(verbose) {}
  void operator()(const FragilityProgress& p) {
    if (p.run) {
      if (verbose_) {
        clear();
        std::fprintf(stderr, "    %s%s%s sub case %d: %.0f gal: %s%s, %d derailed, %d deviated%s, %ld steps, %.1f s\n",
                     p.variant.c_str(), p.variant.empty() ? "" : " ", p.motion.c_str(), p.sub_case, 100 * p.run->pga,
                     p.run->ok ? "ok" : p.run->message.c_str(),
                     p.run->ida_failure.empty() ? "" : " (IDA failed, run again with Newmark)", p.run->derailed,
                     p.run->deviated, p.run->stopped_early ? " (stopped early)" : "", p.run->steps, p.run->wall_seconds);
      }
      return;
    }
    const int computed = p.done - p.reused;
    const double rem = computed > 0 ? p.elapsed / computed * (p.total - p.done) : 0.0;
    char line[200];
    std::snprintf(line, sizeof line, "cases %d/%d done (%d from the store), %d failed, %s elapsed, ~%s remaining",
                  p.done, p.total, p.reused, p.failures, hms(p.elapsed).c_str(), computed > 0 ? hms(rem).c_str() : "?");
    if (tty_) {
      std::fprintf(stderr, "\r\033[K%s", line);
      live_ = true;
    } else if (verbose_) {
      std::fprintf(stderr, "  %s\n", line);
    }
  }
  void clear() {
    if (live_) std::fprintf(stderr, "\r\033[K");
    live_ = false;
  }
  ~Progress() {
    if (live_) std::fprintf(stderr, "\n");
  }

 private:
  bool tty_, verbose_, live_ = false;
};

int run(const StudyArguments& a) {
  const FragilityStudy st = load_study_for(a);
  const auto out = study_out_dir(a);
  if (!make_directory(out)) return kExitBadInput;
  StudyStore store((out / "study.sqlite").string(), StudyStore::Mode::run);
  StudyRunOptions o;
  o.jobs = threads_of(a.jobs);
  o.retry_failed = a.retry_failed;
  const auto pending = pending_cases(st, store, a.retry_failed);
  std::cout << "railquake " << kVersion << ": study '" << st.name << "' (" << st.file << "): "
            << plan_study(st).size() << " case(s), " << pending.size() << " to run, on " << o.jobs
            << " thread(s); store " << store.path() << "\n"
            << std::flush;
  StudyRunSummary sum;
  {
    Progress progress(a.verbose);
    sum = run_study(st, store, o, std::ref(progress));
  }
  store.set_meta("last_run_wall_s", std::to_string(sum.wall_seconds));
  store.set_meta("last_run_jobs", std::to_string(o.jobs));
  std::printf("ran %d case(s) in %.1f s on %d thread(s), %d from the store, %d failed\n", sum.computed, sum.wall_seconds,
              o.jobs, sum.reused, sum.failed);
  const int series = write_series_outputs(st, store, out, a.plot);
  const int rc = write_study_report(st, store, out, a.plot);
  return rc != kExitOk ? rc : (sum.failed > 0 || series != kExitOk ? kExitFailure : kExitOk);
}

int report(const StudyArguments& a) {
  const FragilityStudy st = load_study_for(a);
  const auto out = study_out_dir(a);
  const auto path = out / "study.sqlite";
  if (!std::filesystem::exists(path)) {
    std::cerr << "railquake: error: no store at " << path.string() << " (run `railquake study run " << a.study
              << "` first)\n";
    return kExitBadInput;
  }
  StudyStore store(path.string());
  return write_study_report(st, store, out, a.plot);
}

}  // namespace

void register_study_commands(CommandRegistry& registry) {
  auto args = std::make_shared<StudyArguments>();
  StudyArguments& a = *args;
  auto run_it = [args] { return run_study_command(*args); };
  CLI::App* s = registry.add("study", "A study: plan its cases, run them into its store, status, report", run_it);
  s->require_subcommand(1);
  auto common = [&](CLI::App* c) {
    c->add_option("STUDY", a.study, "Study file (YAML, e.g. studies/fragility.yaml)")->required();
    c->add_option("--out", a.out_dir, "Output directory with the store study.sqlite (default: out/<study name>)");
    c->add_option("--sub-cases", a.sub_cases, "Only these sub cases (e.g. --sub-cases 8 9 10), instead of the file's");
  };
  CLI::App* p = s->add_subcommand("plan", "Print the cases and an estimate of their cost");
  common(p);
  p->add_option("--jobs", a.jobs, "Threads to estimate for (default: all cores)")->check(CLI::Range(1, 1024));
  p->callback([&] { a.command = "plan"; });
  CLI::App* r = s->add_subcommand("run", "Run the cases the store lacks, then report");
  common(r);
  r->add_option("--jobs", a.jobs, "Threads (default: all cores)")->check(CLI::Range(1, 1024));
  r->add_flag("--retry-failed", a.retry_failed, "Run failed cases again");
  r->add_flag("--verbose", a.verbose, "A line per coupled run on stderr");
  r->add_flag("!--no-plot", a.plot, "Do not make the figures");
  r->callback([&] { a.command = "run"; });
  CLI::App* t = s->add_subcommand("status", "What the store holds: done, failed, interrupted, stale, missing");
  common(t);
  t->add_option("--jobs", a.jobs, "Threads to estimate the remaining time for")->check(CLI::Range(1, 1024));
  t->callback([&] { a.command = "status"; });
  CLI::App* q = s->add_subcommand("report", "Compose, fit and write the tables and figures from the store");
  common(q);
  q->add_flag("!--no-plot", a.plot, "Do not make the figures");
  q->callback([&] { a.command = "report"; });

  CLI::App* f = registry.add("fragility", "Run a fragility study (the same as `railquake study run`)", run_it);
  f->add_option("STUDY", a.study, "Study file (YAML, e.g. studies/fragility.yaml)")->required();
  f->add_option("--out", a.out_dir, "Output directory with the store (default: out/<study name>)");
  f->add_option("--sub-cases", a.sub_cases, "Only these sub cases, instead of the file's");
  f->add_option("--jobs", a.jobs, "Threads (default: all cores)")->check(CLI::Range(1, 1024));
  f->add_flag("--retry-failed", a.retry_failed, "Run failed cases again");
  f->add_flag("--verbose", a.verbose, "A line per coupled run on stderr");
  f->add_flag("!--no-plot", a.plot, "Do not make the figures");
  f->callback([&] { a.command = "run"; });
}

int run_study_command(const StudyArguments& a) {
  return run_guarded([&] {
    try {
      if (a.command == "run") {
        int code = 0;
        if (run_study_under_mpi(a, &code)) return code;
        return run(a);
      }
      if (a.command == "plan") return plan(a);
      if (a.command == "status") return status(a);
      return report(a);
    } catch (const StoreError& e) {
      std::cerr << "railquake: error: " << e.what() << "\n";
      return kExitFailure;
    }
  });
}

}  // namespace railquake::cli
