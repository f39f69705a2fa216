// Internal to the CLI: the fragility study's report from its store (tables, fits, figures)
// and its series runs, shared by `railquake study run`, `study report` and the MPI runner
// through the fragility kind's CliStudy (load_fragility_cli_study).
#pragma once

#include <filesystem>

#include "study_command.h"
#include "railquake/study/case_store.h"
#include "railquake/study/fragility_study.h"

namespace railquake::cli {

// OUT/fragility_units.csv, _counts.csv, _runs.csv, fragility.json and the figures; the fit
// table on stdout. 0, or 1 when cases are missing or a unit has no result or writing failed.
int write_study_report(const FragilityStudy& st, const CaseStore& store, const std::filesystem::path& out, bool plot);
// The study's outputs.series runs (OUT/series/<stem>_series.csv, <stem>.json, the figure),
// each skipped when the store records it done with the same input hash (meta "series:<stem>")
// and its files exist. 0, or 1 when one failed.
int write_series_outputs(const FragilityStudy& st, CaseStore& store, const std::filesystem::path& out, bool plot);

}  // namespace railquake::cli
