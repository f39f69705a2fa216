// The clock of every CPU time the project reports (run summaries, study cases, benchmarks).
#pragma once

namespace railquake {

// CPU time consumed by the calling thread so far [s] (CLOCK_THREAD_CPUTIME_ID).
double thread_cpu_seconds();

}  // namespace railquake
