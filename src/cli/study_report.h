// Internal to the CLI: the report of a study from its store (tables, fits, figures), shared
// by `railquake study run`, `study report` and the MPI runner.
#pragma once

#include <filesystem>

#include "railquake/study/study_engine.h"
#include "study_command.h"

namespace railquake::cli {

// OUT/fragility_units.csv, _counts.csv, _runs.csv, fragility.json and the figures; the fit
// table on stdout. 0, or 1 when cases are missing or a unit has no result or writing failed.
int write_study_report(const FragilityStudy& st, const StudyStore& store, const std::filesystem::path& out, bool plot);
std::filesystem::path study_out_dir(const StudyArguments& a);
// The study's outputs.series runs (OUT/series/<stem>_series.csv, <stem>.json, the figure),
// each skipped when the store records it done with the same input hash (meta "series:<stem>")
// and its files exist. 0, or 1 when one failed.
int write_series_outputs(const FragilityStudy& st, StudyStore& store, const std::filesystem::path& out, bool plot);

}  // namespace railquake::cli
