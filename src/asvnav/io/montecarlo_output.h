#pragma once
// Outputs of `asvnav montecarlo`: summary.json, one CSV per figure (csv/), a figure manifest
// for python/plot_montecarlo.py, and report.md (DESIGN.md, "Interfaces that scripts rely on").
#include <string>
#include <vector>

#include "asvnav/eval/study.h"
#include "asvnav/io/output.h"

namespace asvnav::io {

/// Facts about the study that are not statistics.
struct MonteCarloMeta {
  std::string scenario_name;
  std::string scenario_file;
  double duration_s = 0.0;
  unsigned long long seed = 0;
  unsigned threads = 1;
  double wall_time_s = 0.0;       ///< whole command
  double runs_wall_s = 0.0;       ///< the parallel part (all runs)
  double statistics_wall_s = 0.0; ///< StudyAccumulator::finish
  double output_wall_s = 0.0;     ///< writing this folder (filled by write_montecarlo_outputs)
};

/// Whiteness of one residual sequence (thesis app. H).
struct WhitenessRow {
  std::string name;
  std::size_t samples = 0;
  double acf_fraction_outside = 0.0; ///< lags 1..L outside +-1.96/sqrt(n)
  double acf_bound = 0.0;
  int lags = 0;
  double ljung_box_q = 0.0, ljung_box_p = 0.0;
  double jarque_bera = 0.0, jarque_bera_p = 0.0;
  bool white = false;      ///< Ljung-Box p >= 0.05
  bool normal = false;     ///< Jarque-Bera p >= 0.05
  std::vector<double> acf; ///< lags 0..L (for the figure)
};

/// The whiteness table of a study's residuals (run 0's): each series with at least 50 samples,
/// L = min(20, n / 5) lags, white and normal at the 5 % level; a constant series has no row.
std::vector<WhitenessRow> montecarlo_whiteness_rows(const std::vector<eval::ResidualSeries>& res);

/// summary.json content (timing under "timing", and the top-level "wall_time_s"; everything
/// else is independent of the thread count).
Json montecarlo_summary(const eval::StudyResult& R, const MonteCarloMeta& m,
                        const std::vector<WhitenessRow>& whiteness);

/// Writes summary.json, csv/*.csv, figures.json and report.md into `dir` (which must exist).
/// `figures_made` says whether figures/*.png exist (report.md links them either way).
void write_montecarlo_outputs(const std::string& dir, const eval::StudyResult& R, MonteCarloMeta m,
                              const std::vector<WhitenessRow>& whiteness);

/// The requirement table and the THU table as printed on stdout.
std::string montecarlo_console_tables(const eval::StudyResult& R, const MonteCarloMeta& m);

} // namespace asvnav::io
