#include "study_command.h"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <thread>

#include <CLI/CLI.hpp>

#include "cli_support.h"
#include "command_registry.h"
#include "railquake/study/study_engine.h"
#include "railquake/version.h"

namespace railquake::cli {

std::filesystem::path study_out_dir(const StudyArguments& a) {
  if (!a.out_dir.empty()) return a.out_dir;
  return std::filesystem::path("out") / std::filesystem::path(a.study).stem();
}

namespace {

int threads_of(int jobs) { return jobs > 0 ? jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency())); }

int plan(const StudyArguments& a) {
  const CliStudy s = load_cli_study(a);
  const auto store_path = study_out_dir(a) / "study.sqlite";
  std::unique_ptr<CaseStore> store;
  if (std::filesystem::exists(store_path)) store = std::make_unique<CaseStore>(store_path.string());
  if (s.print_plan) {
    s.print_plan(store.get(), threads_of(a.jobs));
    return kExitOk;
  }
  std::map<std::string, CaseState> state;
  if (store)
    for (const CaseRow& r : case_rows(*s.kind, *store)) state[r.planned.key] = r.state;
  std::cout << s.kind->kind() << " study '" << s.kind->name() << "' (" << s.kind->file() << ")\n"
            << "case  input_hash  store\n";
  const auto cases = s.kind->plan();
  for (const PlannedCase& c : cases)
    std::printf("%s  %s  %s\n", c.key.c_str(), c.input_hash.c_str(), state.count(c.key) ? to_string(state[c.key]) : "missing");
  std::printf("%zu case(s)\n", cases.size());
  return kExitOk;
}

int status(const StudyArguments& a) {
  const CliStudy s = load_cli_study(a);
  const auto store_path = study_out_dir(a) / "study.sqlite";
  if (!std::filesystem::exists(store_path)) {
    std::cout << "no store at " << store_path.string() << ": nothing has run (" << s.kind->plan().size()
              << " case(s) planned)\n";
    return kExitOk;
  }
  CaseStore store(store_path.string(), CaseStore::Mode::read_only);  // status changes nothing
  store.claim_kind(s.kind->kind());  // read-only: only checks
  std::map<CaseState, int> count;
  double wall = 0.0;
  const auto rows = case_rows(*s.kind, store);
  for (const CaseRow& r : rows) {
    ++count[r.state];
    if (r.state == CaseState::done || r.state == CaseState::failed) wall += r.stored->wall_seconds;
  }
  std::printf("%s: %zu case(s): %d done, %d failed, %d interrupted, %d stale, %d missing; %.0f s of case wall time stored\n",
              store_path.string().c_str(), rows.size(), count[CaseState::done], count[CaseState::failed],
              count[CaseState::running], count[CaseState::stale], count[CaseState::missing], wall);
  for (const CaseRow& r : rows)
    if (r.state == CaseState::failed || r.state == CaseState::running)
      std::printf("  %s  %s  %s\n", r.planned.key.c_str(), to_string(r.state), r.stored->reason.c_str());
  if (s.print_remaining) s.print_remaining(store, threads_of(a.jobs));
  return kExitOk;
}

// The progress line: live on a terminal, silent otherwise (--verbose: a line per run).
class Progress {
 public:
  explicit Progress(bool verbose) : tty_(isatty(STDERR_FILENO) == 1), verbose_(verbose) {}
  void operator()(const StudyProgress& p) {
    if (p.note) {
      if (verbose_) {
        clear();
        std::fprintf(stderr, "%s\n", p.note->c_str());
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
  CliStudy s = load_cli_study(a);
  const auto out = study_out_dir(a);
  if (!make_directory(out)) return kExitBadInput;
  CaseStore store((out / "study.sqlite").string(), CaseStore::Mode::run);
  StudyRunOptions o;
  o.jobs = threads_of(a.jobs);
  o.retry_failed = a.retry_failed;
  open_study(*s.kind, store);
  const auto pending = pending_cases(*s.kind, store, a.retry_failed);
  std::cout << "railquake " << kVersion << ": study '" << s.kind->name() << "' (" << s.kind->file() << "): "
            << s.kind->plan().size() << " case(s), " << pending.size() << " to run, on " << o.jobs
            << " thread(s); store " << store.path() << "\n"
            << std::flush;
  StudyRunSummary sum;
  {
    Progress progress(a.verbose);
    sum = run_study(*s.kind, store, o, std::ref(progress));
  }
  store.set_meta("last_run_wall_s", std::to_string(sum.wall_seconds));
  store.set_meta("last_run_jobs", std::to_string(o.jobs));
  std::printf("ran %d case(s) in %.1f s on %d thread(s), %d from the store, %d failed\n", sum.computed, sum.wall_seconds,
              o.jobs, sum.reused, sum.failed);
  const int extra = s.after_run ? s.after_run(store, out, a.plot) : kExitOk;
  const int rc = s.report(store, out, a.plot);
  return rc != kExitOk ? rc : (sum.failed > 0 || extra != kExitOk ? kExitFailure : kExitOk);
}

int report(const StudyArguments& a) {
  const CliStudy s = load_cli_study(a);
  const auto out = study_out_dir(a);
  const auto path = out / "study.sqlite";
  if (!std::filesystem::exists(path)) {
    std::cerr << "railquake: error: no store at " << path.string() << " (run `railquake study run " << a.study
              << "` first)\n";
    return kExitBadInput;
  }
  CaseStore store(path.string());
  store.claim_kind(s.kind->kind());
  s.kind->create_tables(store);
  return s.report(store, out, a.plot);
}

}  // namespace

void register_study_commands(CommandRegistry& registry) {
  auto args = std::make_shared<StudyArguments>();
  StudyArguments& a = *args;
  auto run_it = [args] { return run_study_command(*args); };
  CLI::App* s = registry.add("study", "A study: plan its cases, run them into its store, status, report", run_it);
  s->require_subcommand(1);
  auto common = [&](CLI::App* c) {
    c->add_option("STUDY", a.study, "Study file (YAML; study: fragility, shake_table or line_response)")->required();
    c->add_option("--out", a.out_dir, "Output directory with the store study.sqlite (default: out/<study name>)");
    c->add_option("--sub-cases", a.sub_cases, "Fragility: only these sub cases (e.g. --sub-cases 8 9 10), instead of the file's");
  };
  CLI::App* p = s->add_subcommand("plan", "Print the cases and an estimate of their cost");
  common(p);
  p->add_option("--jobs", a.jobs, "Threads to estimate for (default: all cores)")->check(CLI::Range(1, 1024));
  p->callback([&] { a.command = "plan"; });
  CLI::App* r = s->add_subcommand("run", "Run the cases the store lacks, then report");
  common(r);
  r->add_option("--jobs", a.jobs, "Threads (default: all cores)")->check(CLI::Range(1, 1024));
  r->add_flag("--retry-failed", a.retry_failed, "Run failed cases again");
  r->add_flag("--verbose", a.verbose, "A line per run of a case on stderr");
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
