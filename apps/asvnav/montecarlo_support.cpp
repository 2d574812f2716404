#include "montecarlo_support.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <vector>

#include "analysis_support.h"

namespace asvnav::app {

namespace {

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
  const auto whiteness = io::montecarlo_whiteness_rows(R.residuals);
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
