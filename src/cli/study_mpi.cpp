// `railquake study run` under mpirun: rank 0 plans, holds the store (its one writer) and
// hands out cases one at a time to whichever rank asks (dynamic distribution); ranks 1..n-1
// run them (the kind's run_case, study/study_kind.h, one case at a time each) and send the
// finished case back as text (encode_outcome: exact doubles). Every kind the same way. A
// case's result does not depend on the rank that ran it, so the store is the same as with
// threads. Rank 0 does not run cases itself: with -np 2 one rank works.
//
// Messages (MPI_COMM_WORLD): worker -> 0: kReady (empty) once, then kResult (the outcome's
// text); 0 -> worker: kWork (the case's index in the kind's plan) or kStop.
#include "study_command.h"

#include <memory>
#include <cstdlib>
#include <iostream>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "cli_support.h"
#include "command_registry.h"
#include "railquake/study/study_engine.h"

#ifdef RAILQUAKE_HAVE_MPI
// The C API only (Open MPI's and MPICH's mpi.h pull in their deprecated C++ bindings).
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>
#endif

namespace railquake::cli {
namespace {

// The number of processes the launcher started (mpirun of Open MPI or MPICH, PMIx, an srun
// step of Slurm); 1 when not launched as several processes.
int launched_size() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE", "SLURM_STEP_NUM_TASKS"})
    if (const char* s = std::getenv(v)) return std::max(1, std::atoi(s));
  return 1;
}

}  // namespace

#ifndef RAILQUAKE_HAVE_MPI

bool run_study_under_mpi(const StudyArguments&, int* exit_code) {
  if (launched_size() <= 1) return false;
  std::cerr << "railquake: error: started by mpirun with " << launched_size()
            << " ranks, but this railquake was built without MPI (install libopenmpi-dev and reconfigure); "
               "every rank would run the whole study\n";
  *exit_code = 2;
  return true;
}

#else

namespace {

constexpr int kReady = 1, kResult = 2, kWork = 3, kStop = 4;

void send_text(const std::string& s, int to, int tag) {
  MPI_Send(s.data(), static_cast<int>(s.size()), MPI_CHAR, to, tag, MPI_COMM_WORLD);
}

std::string receive_text(MPI_Status* st) {
  MPI_Probe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, st);
  int n = 0;
  MPI_Get_count(st, MPI_CHAR, &n);
  std::string s(static_cast<std::size_t>(n), '\0');
  MPI_Recv(s.data(), n, MPI_CHAR, st->MPI_SOURCE, st->MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return s;
}

int writer(CliStudy& study, const StudyArguments& a, int size) {
  StudyKind& kind = *study.kind;
  const auto out = study_out_dir(a);
  if (!make_directory(out)) return kExitBadInput;
  CaseStore store((out / "study.sqlite").string(), CaseStore::Mode::run);
  open_study(kind, store);
  const std::vector<PlannedCase> plan = kind.plan();
  std::map<std::string, std::size_t> index;
  for (std::size_t i = 0; i < plan.size(); ++i) index[plan[i].key] = i;
  const std::vector<PlannedCase> work = pending_cases(kind, store, a.retry_failed);
  std::cout << "railquake: study '" << kind.name() << "': " << plan.size() << " case(s), " << work.size()
            << " to run on " << size - 1 << " MPI worker rank(s); store " << store.path() << "\n"
            << std::flush;
  const double t0 = MPI_Wtime();
  kind.prepare(store, work);  // what the cases share, in the store (the workers load their own copies)
  std::size_t next = 0;
  int active = size - 1, computed = 0;
  while (active > 0) {
    MPI_Status s;
    const std::string text = receive_text(&s);
    if (s.MPI_TAG == kResult) {
      const SentOutcome o = decode_outcome(text);
      commit_case(kind, store, plan.at(index.at(o.key)), o.outcome, o.worker);
      ++computed;
      if (a.verbose)
        std::cerr << "  " << o.key << " " << to_string(o.outcome.status) << " on " << o.worker << " (" << computed << "/"
                  << work.size() << ")\n";
    }
    if (next < work.size()) {
      const PlannedCase& c = work[next];
      mark_case_running(kind, store, c, "rank " + std::to_string(s.MPI_SOURCE));
      send_text(std::to_string(index.at(c.key)), s.MPI_SOURCE, kWork);
      ++next;
    } else {
      send_text("", s.MPI_SOURCE, kStop);
      --active;
    }
  }
  const double wall = MPI_Wtime() - t0;
  store.set_meta("last_run_wall_s", std::to_string(wall));
  store.set_meta("last_run_jobs", std::to_string(size - 1));
  int all_failed = 0;
  for (const CaseRow& r : case_rows(kind, store)) all_failed += r.state == CaseState::failed ? 1 : 0;
  std::printf("ran %d case(s) in %.1f s on %d MPI worker rank(s), %zu from the store, %d failed\n", computed, wall,
              size - 1, plan.size() - work.size(), all_failed);
  const int extra = study.after_run ? study.after_run(store, out, a.plot) : 0;
  const int rc = study.report(store, out, a.plot);
  return rc != 0 ? rc : (all_failed > 0 || extra != 0 ? 1 : 0);
}

int worker(const StudyKind& kind, int rank) {
  char host[MPI_MAX_PROCESSOR_NAME];
  int len = 0;
  MPI_Get_processor_name(host, &len);
  const std::string name = "rank " + std::to_string(rank) + " " + std::string(host, static_cast<std::size_t>(len));
  const std::vector<PlannedCase> plan = kind.plan();
  send_text("", 0, kReady);
  for (;;) {
    MPI_Status s;
    const std::string text = receive_text(&s);
    if (s.MPI_TAG == kStop) return 0;
    const PlannedCase& c = plan.at(std::stoul(text));
    CaseContext context;
    context.worker = name;
    send_text(encode_outcome(c.key, name, run_guarded_case(kind, c, context)), 0, kResult);
  }
}

}  // namespace

bool run_study_under_mpi(const StudyArguments& a, int* exit_code) {
  if (launched_size() <= 1) return false;
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  int rc = 0;
  try {
    // Every rank reads the study (the same file, the same plan); a bad file is reported once.
    std::optional<CliStudy> st;
    try {
      st = load_cli_study(a);
    } catch (const std::exception& e) {
      if (rank == 0) std::cerr << e.what() << "\n";
      rc = 2;
    }
    if (rc == 0) rc = rank == 0 ? writer(*st, a, size) : worker(*st->kind, rank);
  } catch (const std::exception& e) {
    std::cerr << "railquake: error (rank " << rank << "): " << e.what() << "\n";
    MPI_Abort(MPI_COMM_WORLD, 1);
  }
  MPI_Finalize();
  *exit_code = rc;
  return true;
}

#endif

}  // namespace railquake::cli
