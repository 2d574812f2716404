// `asvnav thrust-table`: throttle lever angle -> thruster force from pull-test points (thesis
// app. C). Input CSV: lever_deg and force_N, or lever_deg and height_px with --scale-N-per-px
// (a digitised graph, eq. C.1). Output: the table in the vessel file's format (vessel.yaml),
// summary.json, figure.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <sstream>

#include "analysis_support.h"
#include "asvnav/analysis/thrust_table.h"
#include "asvnav/core/error.h"
#include "asvnav/io/numeric_table.h"
#include "asvnav/io/output.h"
#include "command.h"

namespace asvnav::app::thrust_table_command {
namespace {

struct ThrustArgs {
  std::string input, out;
  std::optional<double> scale;
  bool figures = true;
};

int run(const ThrustArgs& a) {
  if (!std::filesystem::exists(a.input))
    throw FileError("'" + a.input + "' does not exist");
  const auto table = io::NumericTable::read(a.input);
  const auto& lever = table.column_any({"lever_deg", "throttle_lever_deg"});
  std::vector<double> force;
  if (table.has("force_N")) {
    if (a.scale)
      throw UsageError("--scale-N-per-px applies to a height_px column, not force_N");
    force = table.column("force_N");
  } else if (table.has("height_px")) {
    if (!a.scale || !(*a.scale > 0.0))
      throw UsageError("a height_px column needs --scale-N-per-px > 0 (thesis eq. C.1)");
    for (double h : table.column("height_px"))
      force.push_back(h * *a.scale);
  } else {
    table.column_any({"force_N", "height_px"}); // throws naming the columns
  }
  const auto pts = analysis::thrust_table(lever, force);
  io::make_dir(a.out);
  std::ostringstream y;
  y << "# asvnav thrust-table " << a.input
    << " (thesis app. C)\nthruster:\n  throttle_lever_deg: [";
  for (std::size_t i = 0; i < pts.size(); ++i)
    y << (i ? ", " : "") << num(pts[i].lever_deg);
  y << "]\n  throttle_force_N: [";
  for (std::size_t i = 0; i < pts.size(); ++i)
    y << (i ? ", " : "") << num(pts[i].force_N);
  y << "]\n";
  io::write_text(a.out + "/vessel.yaml", y.str());
  io::Json s;
  s["command"] = "thrust-table";
  s["input"] = a.input;
  io::Json arr = io::Json::array();
  for (const auto& p : pts)
    arr.push_back({{"lever_deg", p.lever_deg},
                   {"force_N", p.force_N},
                   {"force_stderr_N", p.force_stderr_N},
                   {"pulls", p.pulls}});
  s["table"] = arr;
  double fmax = 0.0;
  for (const auto& p : pts)
    fmax = std::max(fmax, p.force_N);
  s["max_force_N"] = fmax;
  io::write_json(a.out + "/summary.json", s);
  {
    std::FILE* f = std::fopen((a.out + "/thrust_table.csv").c_str(), "wb");
    if (!f)
      throw FileError("cannot write into '" + a.out + "'");
    std::fprintf(f, "lever_deg,force_N,force_stderr_N,pulls\n");
    for (const auto& p : pts)
      std::fprintf(f, "%.9g,%.9g,%.9g,%zu\n", p.lever_deg, p.force_N, p.force_stderr_N, p.pulls);
    std::fclose(f);
  }
  write_config_used(
      a.out, "thrust-table",
      {{"input", a.input, true}, {"scale_N_per_px", a.scale ? num(*a.scale) : "null"}});
  if (a.figures)
    run_figure_script("plot_thrust.py", {a.out + "/thrust_table.csv", a.out + "/figures"});
  std::printf("thrust-table: %zu lever angles -> %s/vessel.yaml\n", pts.size(), a.out.c_str());
  return 0;
}

Registrar
    reg("thrust-table", "Throttle lever -> force table from pull tests (thesis app. C)",
        [](CLI::App& sub) {
          auto a = std::make_shared<ThrustArgs>();
          sub.add_option("file", a->input, "CSV: lever_deg with force_N or height_px")->required();
          sub.add_option("--out", a->out, "Output folder")->required();
          sub.add_option_function<double>(
              "--scale-N-per-px", [a](double v) { a->scale = v; },
              "Graph scale for height_px (eq. C.1: value / distance)");
          sub.add_flag("!--no-figures", a->figures, "Do not run the matplotlib script");
          return [a] { return run(*a); };
        });

} // namespace
} // namespace asvnav::app::thrust_table_command
