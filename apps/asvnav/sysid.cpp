// `asvnav sysid`: hydrodynamic coefficients from one decay test (thesis app. B).
// Input: a CSV with a time column (t_s) and the decaying quantity: surge velocity [m/s] for
// surge, sway velocity [m/s], yaw rate, or roll / pitch angle / heave displacement (any unit:
// d and B do not depend on the amplitude's unit). Output: fit.csv, summary.json with standard
// errors, vessel.yaml (the coefficients in config/vessels/*.yaml format), figures.
// Or --recording DIR: the quantity decoded from a decay-test recording (sysid_recording.h).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>

#include "analysis_support.h"
#include "asvnav/analysis/sysid.h"
#include "asvnav/core/error.h"
#include "asvnav/io/numeric_table.h"
#include "asvnav/io/output.h"
#include "asvnav/io/vessel_config.h"
#include "command.h"
#include "sysid_recording.h"

namespace asvnav::app::sysid_command {
namespace {

struct SysidArgs {
  std::string input, out, axis, column, vessel = "config/vessels/falcon360t.yaml";
  std::string recording, stim300, gnss;
  double t_start = -1e300, t_end = 1e300;
  bool figures = true;
};

// The time column and the value column (--column, else the only one) of a CSV decay test;
// returns the value column's name.
std::string read_csv_series(const SysidArgs& a, std::vector<double>& t, std::vector<double>& y) {
  if (!std::filesystem::exists(a.input))
    throw FileError("'" + a.input + "' does not exist");
  const auto table = io::NumericTable::read(a.input);
  t = table.column_any({"t_s", "time_s", "t"});
  io::check_time_column(table, t, 0.0); // increasing; decay tests may have jitter
  std::string col = a.column;
  if (col.empty()) {
    for (const auto& n : table.names())
      if (n != "t_s" && n != "time_s" && n != "t") {
        if (!col.empty())
          throw UsageError(a.input + " has several value columns; choose one with --column");
        col = n;
      }
    if (col.empty())
      throw FileError(a.input + ": no value column besides the time column");
  }
  y = table.column(col);
  return col;
}

// fit.csv: each sample with the fitted decay and the residual.
void write_fit_csv(const std::string& out, analysis::DecayModel model,
                   const analysis::DecayFit& fit, const std::vector<double>& t,
                   const std::vector<double>& y) {
  std::FILE* f = std::fopen((out + "/fit.csv").c_str(), "wb");
  if (!f)
    throw FileError("cannot write into '" + out + "'");
  std::fprintf(f, "t_s,measured,fitted,residual\n");
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double m = analysis::decay_model(model, fit.params, t[i] - t[0]);
    std::fprintf(f, "%.9g,%.9g,%.9g,%.9g\n", t[i], y[i], m, y[i] - m);
  }
  std::fclose(f);
}

int run(const SysidArgs& a) {
  const auto model = analysis::model_for_axis(a.axis);
  if (a.input.empty() == a.recording.empty())
    throw UsageError("give either a CSV FILE or --recording DIR");
  std::vector<double> t_all, y_all;
  std::string col;
  io::Json rec_report;
  if (!a.recording.empty()) {
    if (!a.column.empty())
      throw UsageError("--column is for CSV input; a recording's channel follows from --axis");
    auto ds = decay_series_from_recording(a.recording, a.axis, a.stim300, a.gnss);
    t_all = std::move(ds.t_s);
    y_all = std::move(ds.y);
    col = ds.channel;
    rec_report = std::move(ds.report);
  } else {
    col = read_csv_series(a, t_all, y_all);
  }
  const std::string source = a.recording.empty() ? a.input : a.recording;
  std::vector<double> t, y;
  for (std::size_t i = 0; i < t_all.size(); ++i)
    if (t_all[i] >= a.t_start && t_all[i] <= a.t_end) {
      t.push_back(t_all[i]);
      y.push_back(y_all[i]);
    }
  if (t.size() < 15)
    throw UsageError("only " + std::to_string(t.size()) +
                     " samples in the selected time window; a decay fit needs at least 15");
  analysis::DecayFit fit;
  try {
    fit = analysis::fit_decay(model, t, y);
  } catch (const DomainError& e) {
    throw FileError(source + ": " + e.what());
  }
  const auto coefs = analysis::coefficients_for_axis(a.axis, fit);
  io::make_dir(a.out);
  write_fit_csv(a.out, model, fit, t, y);
  io::Json s;
  s["command"] = "sysid";
  s["axis"] = a.axis;
  s["input"] = source;
  s["input_kind"] = a.recording.empty() ? "csv" : "recording";
  s["column"] = col;
  if (!a.recording.empty())
    s["recording"] = rec_report;
  s["n"] = fit.n;
  s["t_start_s"] = t.front();
  s["t_end_s"] = t.back();
  s["rms_residual"] = fit.rms_residual;
  s["lm_status"] = fit.lm_status;
  s["method"] = "Eigen LevenbergMarquardt; stderr from s^2 (J^T J)^-1 at the solution";
  io::Json pj;
  for (std::size_t i = 0; i < fit.names.size(); ++i)
    pj[fit.names[i]] = {{"value", fit.params[static_cast<Eigen::Index>(i)]},
                        {"stderr", fit.stderr_of(fit.names[i])}};
  s["parameters"] = pj;
  io::Json cj;
  for (const auto& c : coefs)
    cj[c.key] = {{"value", c.value}, {"stderr", c.stderr_}};
  // vessel.yaml fragment in the vessel file's layout.
  std::ostringstream y_out;
  y_out << "# asvnav sysid --axis " << a.axis << " " << source << " (thesis app. B)\n";
  auto line = [&](const analysis::Coefficient& c) {
    y_out << "  " << c.key << ": " << num(c.value) << "  # stderr " << num(c.stderr_) << "\n";
  };
  if (a.axis == "heave") {
    // Heave is stored as stiffness and damping ratio; M_33 from the vessel file.
    const auto vp = io::load_vessel_file(a.vessel);
    const double M33 = vp.total_inertia()[2];
    const double B = coefs[1].value, sB = coefs[1].stderr_;
    const double w0 = std::sqrt(B);
    const double zeta = coefs[0].value / (2.0 * w0);
    const double k = B * M33;
    cj["heave_stiffness_N_per_m"] = {{"value", k}, {"stderr", sB * M33}};
    cj["heave_damping_ratio"] = {{"value", zeta}};
    cj["M33_kg"] = M33;
    y_out << "restoring:\n  heave_stiffness_N_per_m: " << num(k) << "  # stderr " << num(sB * M33)
          << " (M_33 " << num(M33) << " kg from " << a.vessel
          << ")\n  heave_damping_ratio: " << num(zeta) << "\n";
  } else {
    y_out << "damping:\n";
    line(coefs[0]);
    if (a.axis == "surge")
      line(coefs[1]);
    if (a.axis == "roll" || a.axis == "pitch") {
      y_out << "restoring:\n";
      line(coefs[1]);
    }
  }
  s["coefficients"] = cj;
  io::write_json(a.out + "/summary.json", s);
  io::write_text(a.out + "/vessel.yaml", y_out.str());
  write_config_used(a.out, "sysid",
                    {{"input", source, true},
                     {"input_kind", a.recording.empty() ? "csv" : "recording", true},
                     {"stim300", a.stim300, true},
                     {"gnss", a.gnss, true},
                     {"axis", a.axis, true},
                     {"column", col, true},
                     {"t_start_s", num(t.front())},
                     {"t_end_s", num(t.back())}});
  if (a.figures)
    run_figure_script("plot_sysid.py",
                      {a.out + "/fit.csv", a.out + "/summary.json", a.out + "/figures"});
  for (const auto& c : coefs)
    std::printf("%s = %.6g +- %.2g\n", c.key.c_str(), c.value, c.stderr_);
  return 0;
}

Registrar
    reg("sysid", "Hydrodynamic coefficients from a decay test (thesis app. B)", [](CLI::App& sub) {
      auto a = std::make_shared<SysidArgs>();
      sub.add_option("file", a->input, "CSV with t_s and the decaying quantity");
      sub.add_option("--recording", a->recording,
                     "Decay-test recording instead of a CSV (channel per axis: docs/cli.md)");
      sub.add_option("--stim300", a->stim300, "STIM300 sensor file for --recording");
      sub.add_option("--gnss", a->gnss, "GNSS sensor file for --recording");
      sub.add_option("--axis", a->axis, "surge, sway, yaw, roll, pitch or heave")->required();
      sub.add_option("--out", a->out, "Output folder")->required();
      sub.add_option("--column", a->column, "Value column (default: the only one)");
      sub.add_option("--t-start", a->t_start, "Start of the decay [s] (input off)");
      sub.add_option("--t-end", a->t_end, "End of the fitted window [s]");
      sub.add_option("--vessel", a->vessel, "Vessel file (heave: M_33)")->capture_default_str();
      sub.add_flag("!--no-figures", a->figures, "Do not run the matplotlib script");
      return [a] { return run(*a); };
    });

} // namespace
} // namespace asvnav::app::sysid_command
