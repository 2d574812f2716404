#pragma once
// What `asvnav montecarlo` and `asvnav montecarlo-merge` share: the outputs of a study
// (summary.json, csv/, figures/, report.md and the tables on stdout), written the same way
// whether the study ran in one process or was merged from shards.
#include <chrono>
#include <string>

#include "asvnav/eval/study.h"
#include "asvnav/io/montecarlo_output.h"

namespace asvnav::app {

/// Writes the outputs of study `R` into `out` (which must exist): whiteness of the residuals,
/// summary.json, csv/, report.md, figures/*.png unless `no_figures`, the tables on stdout unless
/// `quiet`. `meta.wall_time_s` is set to the time from `t_start` to the end of the whiteness tests.
void write_study_outputs(const std::string& out, const eval::StudyResult& R,
                         io::MonteCarloMeta meta, std::chrono::steady_clock::time_point t_start,
                         bool no_figures, bool quiet);

/// Runs python/plot_montecarlo.py on `out` (a message on stderr if it is absent or fails).
void run_montecarlo_figures(const std::string& out);

} // namespace asvnav::app
