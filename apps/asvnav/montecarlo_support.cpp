#include "montecarlo_support.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "analysis_support.h"
#include "asvnav/analysis/whiteness.h"
#include "asvnav/core/error.h"

namespace asvnav::app {

namespace {

std::vector<io::WhitenessRow> whiteness_rows(const std::vector<eval::ResidualSeries>& res) {
  std::vector<io::WhitenessRow> rows;
  for (const auto& r : res) {
    io::WhitenessRow w;
    w.name = r.name;
    w.samples = r.values.size();
    if (r.values.size() < 50)
      continue;
    const std::size_t L = std::min<std::size_t>(20, r.values.size() / 5);
    try {
      const auto rep = analysis::whiteness(r.values, {L}, L);
      w.lags = static_cast<int>(L);
      w.acf.push_back(1.0);
      w.acf.insert(w.acf.end(), rep.acf.begin(), rep.acf.end());
      w.acf_bound = rep.acf_bound;
      w.acf_fraction_outside = rep.acf_outside_fraction;
      w.ljung_box_q = rep.ljung_box.at(0).q;
      w.ljung_box_p = rep.ljung_box.at(0).p;
      w.jarque_bera = rep.jarque_bera.statistic;
      w.jarque_bera_p = rep.jarque_bera.p;
      w.white = w.ljung_box_p >= 0.05;
      w.normal = w.jarque_bera_p >= 0.05;
    } catch (const DomainError&) {
      continue; // constant or too short: no test
    }
    rows.push_back(std::move(w));
  }
  return rows;
}

std::string find_plot_script() {
  for (const std::string& p :
       {std::string("python/plot_montecarlo.py"), python_dir() + "/plot_montecarlo.py"})
    if (::access(p.c_str(), R_OK) == 0)
      return p;
  return {};
}

} // namespace

void run_montecarlo_figures(const std::string& out) {
  const std::string script = find_plot_script();
  if (script.empty()) {
    std::fprintf(stderr, "montecarlo: python/plot_montecarlo.py not found, no figures\n");
    return;
  }
  const std::string cmd = "/usr/bin/python3 '" + script + "' '" + out + "' >/dev/null";
  if (std::system(cmd.c_str()) != 0)
    std::fprintf(stderr, "montecarlo: figure script failed (%s); CSVs are in %s/csv\n", cmd.c_str(),
                 out.c_str());
}

void write_study_outputs(const std::string& out, const eval::StudyResult& R,
                         io::MonteCarloMeta meta, std::chrono::steady_clock::time_point t_start,
                         bool no_figures, bool quiet) {
  const auto whiteness = whiteness_rows(R.residuals);
  meta.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  io::write_montecarlo_outputs(out, R, meta, whiteness);
  if (!no_figures)
    run_montecarlo_figures(out);
  if (!quiet)
    std::fputs(io::montecarlo_console_tables(R, meta).c_str(), stdout);
  std::printf("\nreport: %s/report.md (summary.json, figures/, csv/)\n", out.c_str());
}

} // namespace asvnav::app
