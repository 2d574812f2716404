#include "asvnav/io/montecarlo_output.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>

#include "asvnav/analysis/whiteness.h"
#include "asvnav/core/error.h"
#include "asvnav/core/units.h"
#include "asvnav/io/csv_writer.h"

namespace asvnav::io {

namespace {

using eval::ChannelResult;
using eval::StudyResult;

// "m/s^2" -> "m_per_s2" for column names.
std::string unit_tag(const std::string& u) {
  std::string s;
  for (std::size_t i = 0; i < u.size(); ++i) {
    if (u[i] == '/')
      s += "_per_";
    else if (u[i] == '^')
      continue;
    else
      s += u[i];
  }
  return s;
}

// The name of a full estimator in tables and titles: "ekf" -> "EKF".
std::string label(const std::string& name) {
  std::string s = name;
  for (char& c : s)
    c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

// The file name prefix of a full estimator's CSVs and figures: none for the first (the EKF),
// "<name>_" for the others.
std::string file_prefix(const StudyResult& R, std::size_t e) {
  return e == 0 ? std::string() : R.estimators[e].name + "_";
}

// Mean over the epochs after the convergence time of the finite values of v.
double mean_after_convergence(const StudyResult& R, const std::vector<double>& v) {
  double s = 0;
  std::size_t n = 0;
  for (std::size_t k = 0; k < R.epochs; ++k)
    if (R.t_s[k] >= R.convergence_time_s && std::isfinite(v[k])) {
      s += v[k];
      ++n;
    }
  return n ? s / double(n) : NAN;
}

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

Json thu_terms_json(const eval::ThuTerms& t) {
  return Json{{"roll_m", t.roll_m},
              {"pitch_m", t.pitch_m},
              {"heading_m", t.heading_m},
              {"position_m", t.position_m},
              {"total_m", t.total_m}};
}

Json thu_json(const eval::ThuResult& t) {
  return Json{{"thu95", thu_terms_json(t.thu95)},
              {"thu99", thu_terms_json(t.thu99)},
              {"roll_error_p95_deg", rad2deg(t.roll_p95_rad)},
              {"pitch_error_p95_deg", rad2deg(t.pitch_p95_rad)},
              {"heading_error_p95_deg", rad2deg(t.heading_p95_rad)},
              {"horizontal_error_p95_m", t.horizontal_p95_m},
              {"roll_error_p99_deg", rad2deg(t.roll_p99_rad)},
              {"pitch_error_p99_deg", rad2deg(t.pitch_p99_rad)},
              {"heading_error_p99_deg", rad2deg(t.heading_p99_rad)},
              {"horizontal_error_p99_m", t.horizontal_p99_m},
              {"iho_s44_order", t.iho_order}};
}

Json states_json(const std::vector<ChannelResult>& ch) {
  Json a = Json::array();
  for (const auto& c : ch) {
    const auto& s = c.summary;
    a.push_back(Json{{"name", c.spec.name},
                     {"unit", c.spec.unit},
                     {"samples", s.samples},
                     {"mean_error", s.mean},
                     {"stddev", s.stddev},
                     {"rmse", s.rmse},
                     {"abs_error_p95", s.abs_p95},
                     {"abs_error_p99", s.abs_p99},
                     {"abs_error_max", s.abs_max},
                     {"predicted_sigma", s.predicted_sigma},
                     {"rmse_over_sigma", s.sigma_ratio}});
  }
  return a;
}

Json consistency_json(const std::vector<eval::ConsistencyResult>& v, const char* key) {
  Json a = Json::array();
  for (const auto& c : v)
    a.push_back(Json{{key, c.name},
                     {"dim", c.dim},
                     {"samples", c.samples},
                     {"fraction_inside", c.fraction_inside},
                     {"mean", c.overall_mean},
                     {"mean_bound_lo", c.overall_bounds.lo},
                     {"mean_bound_hi", c.overall_bounds.hi}});
  return a;
}

// One envelope CSV: t_s then, per channel, mean, stddev and the filter's sigma.
void envelope_csv(const std::string& path, const StudyResult& R,
                  const std::vector<const ChannelResult*>& chans) {
  std::vector<std::string> cols{"t_s"};
  for (const auto* c : chans) {
    const std::string u = unit_tag(c->spec.display_unit);
    cols.push_back(std::string(c->spec.name) + "_mean_" + u);
    cols.push_back(std::string(c->spec.name) + "_std_" + u);
    cols.push_back(std::string(c->spec.name) + "_pred_sigma_" + u);
  }
  CsvWriter w(path, cols);
  std::vector<double> row(cols.size());
  for (std::size_t k = 0; k < R.epochs; ++k) {
    std::size_t j = 0;
    row[j++] = R.t_s[k];
    for (const auto* c : chans) {
      const double f = c->spec.display_scale;
      row[j++] = c->mean[k] * f;
      row[j++] = c->stddev[k] * f;
      row[j++] = c->predicted_sigma[k] * f;
    }
    w.row(row);
  }
  w.close();
}

} // namespace

Json montecarlo_summary(const StudyResult& R, const MonteCarloMeta& m,
                        const std::vector<WhitenessRow>& whiteness) {
  Json j;
  j["runs"] = R.runs;
  j["scenario"] = m.scenario_name;
  j["duration_s"] = m.duration_s;
  j["seed"] = m.seed;
  j["wall_time_s"] = m.wall_time_s;
  j["eval_rate_hz"] = R.eval_rate_hz;
  j["convergence_time_s"] = R.convergence_time_s;
  j["depth_m"] = R.geometry.depth_m;
  j["swath_angle_deg"] = rad2deg(R.geometry.swath_angle_rad);
  Json names = Json::array();
  for (const auto& e : R.estimators)
    names.push_back(e.name);
  j["estimators"] = names;
  j["verdict_estimator"] = R.verdict_estimator().name;
  for (const auto& e : R.estimators) {
    j[e.name + "_thu95_m"] = e.thu.thu95.total_m;
    j[e.name + "_thu99_m"] = e.thu.thu99.total_m;
  }
  j["complementary_thu95_m"] = R.cf_thu.thu95.total_m;
  j["complementary_thu99_m"] = R.cf_thu.thu99.total_m;
  j["raw_thu95_m"] = R.raw_thu.thu95.total_m;
  j["raw_thu99_m"] = R.raw_thu.thu99.total_m;
  std::vector<std::pair<std::string, const eval::ThuResult*>> est;
  for (const auto& e : R.estimators)
    est.emplace_back(e.name, &e.thu);
  est.emplace_back("complementary", &R.cf_thu);
  est.emplace_back("raw", &R.raw_thu);
  for (const auto& [p, t] : est) {
    j[p + "_roll_error_p95_deg"] = rad2deg(t->roll_p95_rad);
    j[p + "_pitch_error_p95_deg"] = rad2deg(t->pitch_p95_rad);
    j[p + "_heading_error_p95_deg"] = rad2deg(t->heading_p95_rad);
    j[p + "_horizontal_error_p95_m"] = t->horizontal_p95_m;
    j[p + "_iho_s44_order"] = t->iho_order;
  }
  j["nees_fraction_inside"] = R.verdict_estimator().nees_fraction_inside;
  for (const auto& e : R.estimators)
    j[e.name + "_nees_fraction_inside"] = e.nees_fraction_inside;
  j["gnss_outages"] = R.outages;
  for (const auto& e : R.estimators) {
    j[e.name + "_outage_drift_p95_m"] = e.outage_drift_p95_m;
    j[e.name + "_outage_drift_max_m"] = e.outage_drift_max_m;
    j[e.name + "_outage_reconvergence_p95_s"] = e.outage_reconvergence_p95_s;
  }
  Json req = Json::array();
  for (const auto& c : R.requirements)
    req.push_back(Json{{"id", c.id},
                       {"description", c.description},
                       {"quantity", c.quantity},
                       {"value", c.value},
                       {"limit", c.limit},
                       {"comparison", c.at_least ? ">=" : "<="},
                       {"pass", c.pass}});
  j["requirements"] = req;
  j["all_requirements_pass"] = R.all_pass;
  j["thesis_reference"] = Json{{"ekf_thu99_m", 0.2892}, {"raw_thu99_m", 4.8212}};
  Json thu = Json::object();
  for (const auto& e : R.estimators)
    thu[e.name] = thu_json(e.thu);
  thu["complementary"] = thu_json(R.cf_thu);
  thu["raw"] = thu_json(R.raw_thu);
  for (const auto& e : R.estimators)
    thu[e.name + "_covariance_thu95_mean_m"] = mean_after_convergence(R, e.cov_thu95);
  j["thu"] = thu;
  for (const auto& e : R.estimators)
    j[e.name + "_states"] = states_json(e.channels);
  j["complementary_states"] = states_json(R.cf);
  j["raw_states"] = states_json(R.raw);
  j["nees"] = consistency_json(R.verdict_estimator().nees, "block");
  j["nis"] = consistency_json(R.verdict_estimator().nis, "sensor");
  for (const auto& e : R.estimators) {
    j[e.name + "_nees"] = consistency_json(e.nees, "block");
    if (!e.nis.empty()) // none of an estimator without innovations (the smoother)
      j[e.name + "_nis"] = consistency_json(e.nis, "sensor");
  }
  Json w = Json::array();
  for (const auto& r : whiteness)
    w.push_back(Json{{"residual", r.name},
                     {"samples", r.samples},
                     {"lags", r.lags},
                     {"acf_bound", r.acf_bound},
                     {"acf_fraction_outside", r.acf_fraction_outside},
                     {"ljung_box_q", r.ljung_box_q},
                     {"ljung_box_p", r.ljung_box_p},
                     {"jarque_bera", r.jarque_bera},
                     {"jarque_bera_p", r.jarque_bera_p},
                     {"white", r.white},
                     {"normal", r.normal}});
  j["whiteness"] = w;
  Json cnt = Json::object();
  for (const auto& [k, v] : R.counters)
    cnt[k] = v;
  j["counters"] = cnt;
  j["timing"] = Json{{"wall_time_s", m.wall_time_s},
                     {"threads", m.threads},
                     {"runs_wall_s", m.runs_wall_s},
                     {"statistics_wall_s", m.statistics_wall_s},
                     {"output_wall_s", m.output_wall_s},
                     {"simulation_cpu_s", R.timing.simulation_s},
                     {"sensors_encode_cpu_s", R.timing.sensors_s},
                     {"decode_cpu_s", R.timing.decode_s},
                     {"filter_cpu_s", R.timing.filter_s},
                     {"run_evaluation_cpu_s", R.timing.evaluation_s},
                     {"runs_thread_cpu_s", R.timing.run_cpu_s}};
  return j;
}

std::string montecarlo_console_tables(const StudyResult& R, const MonteCarloMeta& m) {
  std::string s;
  s += "Requirements (thesis 1.4), " + m.scenario_name + ", " + std::to_string(R.runs) + " runs, " +
       label(R.verdict_estimator().name) + ":\n\n";
  s += eval::requirement_table_markdown(R.requirements);
  s += "\nTHU (thesis eq. 1.3; depth " + fmt("%.4g", R.geometry.depth_m) + " m, swath " +
       fmt("%.4g", rad2deg(R.geometry.swath_angle_rad)) + " deg):\n\n";
  s += "| estimator | roll p95 [deg] | pitch p95 [deg] | heading p95 [deg] | horizontal p95 [m] | "
       "THU95 [m] | THU99 [m] | IHO S-44 order |\n|---|---:|---:|---:|---:|---:|---:|---|\n";
  std::vector<std::pair<std::string, const eval::ThuResult*>> est;
  for (const auto& e : R.estimators)
    est.emplace_back(label(e.name), &e.thu);
  est.emplace_back("complementary (+ raw GNSS position)", &R.cf_thu);
  est.emplace_back("raw sensors", &R.raw_thu);
  for (const auto& [name, t] : est)
    s += "| " + name + " | " + fmt("%.4f", rad2deg(t->roll_p95_rad)) + " | " +
         fmt("%.4f", rad2deg(t->pitch_p95_rad)) + " | " + fmt("%.4f", rad2deg(t->heading_p95_rad)) +
         " | " + fmt("%.4f", t->horizontal_p95_m) + " | " + fmt("%.4f", t->thu95.total_m) + " | " +
         fmt("%.4f", t->thu99.total_m) + " | " + t->iho_order + " |\n";
  s += "\nThesis 5.6.3 for comparison: THU99 0.2892 m filtered, 4.8212 m raw sensors.\n";
  return s;
}

void write_montecarlo_outputs(const std::string& dir, const StudyResult& R, MonteCarloMeta m,
                              const std::vector<WhitenessRow>& whiteness) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::string csv = dir + "/csv";
  make_dir(csv);
  make_dir(dir + "/figures");

  // Error envelopes, thesis fig. 5.4-5.9 plus the IMU biases and the attitude comparison.
  struct Fig {
    std::string name, title;
    std::vector<int> ekf;
  };
  const std::vector<Fig> figs = {
      {"error_translational_acceleration",
       "Translational acceleration error (thesis fig. 5.4)",
       {12, 13, 14}},
      {"error_angular_acceleration", "Angular acceleration error (thesis fig. 5.5)", {15, 16, 17}},
      {"error_translational_velocity", "Translational velocity error (thesis fig. 5.6)", {6, 7, 8}},
      {"error_angular_rate", "Angular rate error (thesis fig. 5.7)", {9, 10, 11}},
      {"error_position", "Position error in {n} (thesis fig. 5.8)", {0, 1, 2}},
      {"error_orientation", "Orientation error (thesis fig. 5.9)", {3, 4, 5}},
      {"error_gyro_bias", "Gyro bias error", {18, 19, 20}},
      {"error_accel_bias", "Accelerometer bias error", {21, 22, 23}},
  };
  Json manifest = Json::array();
  Json estimator_names = Json::array();
  for (const auto& e : R.estimators)
    estimator_names.push_back(e.name);
  for (std::size_t e = 0; e < R.estimators.size(); ++e) {
    const eval::EstimatorResult& E = R.estimators[e];
    for (const auto& f : figs) {
      std::vector<const ChannelResult*> ch;
      Json chans = Json::array();
      for (int c : f.ekf) {
        ch.push_back(&E.channels[c]);
        chans.push_back(Json{{"name", E.channels[c].spec.name},
                             {"unit", E.channels[c].spec.display_unit},
                             {"prefix", std::string(E.channels[c].spec.name)},
                             {"suffix", unit_tag(E.channels[c].spec.display_unit)}});
      }
      const std::string name = file_prefix(R, e) + f.name;
      envelope_csv(csv + "/" + name + ".csv", R, ch);
      manifest.push_back(Json{{"name", name},
                              {"title", e == 0 ? f.title : label(E.name) + ": " + f.title},
                              {"kind", "envelope"},
                              {"estimator", label(E.name)},
                              {"csv", "csv/" + name + ".csv"},
                              {"channels", chans}});
    }
  }

  // Attitude: the full estimators vs complementary vs raw (empirical 1 sigma over runs and
  // mean).
  {
    std::vector<std::pair<std::string, std::array<const ChannelResult*, 3>>> src;
    for (const auto& e : R.estimators)
      src.push_back({e.name,
                     {&e.channels[eval::ch::kRoll], &e.channels[eval::ch::kPitch],
                      &e.channels[eval::ch::kYaw]}});
    src.push_back({"complementary", {&R.cf[0], &R.cf[1], &R.cf[2]}});
    src.push_back(
        {"raw",
         {&R.raw[eval::ch::kRawRoll], &R.raw[eval::ch::kRawPitch], &R.raw[eval::ch::kRawYaw]}});
    std::vector<std::string> cols{"t_s"};
    const char* names[] = {"roll", "pitch", "yaw"};
    for (const auto& [est, chans] : src)
      for (const char* n : names) {
        cols.push_back(est + "_" + n + "_mean_deg");
        cols.push_back(est + "_" + n + "_std_deg");
      }
    CsvWriter w(csv + "/attitude_comparison.csv", cols);
    std::vector<double> row(cols.size());
    for (std::size_t k = 0; k < R.epochs; ++k) {
      std::size_t j = 0;
      row[j++] = R.t_s[k];
      for (const auto& [est, chans] : src)
        for (const ChannelResult* c : chans) {
          row[j++] = rad2deg(c->mean[k]);
          row[j++] = rad2deg(c->stddev[k]);
        }
      w.row(row);
    }
    w.close();
    std::string who;
    for (const auto& e : R.estimators)
      who += label(e.name) + ", ";
    manifest.push_back(
        Json{{"name", "attitude_comparison"},
             {"title", "Attitude error: " + who + "complementary filter, raw sensors"},
             {"kind", "comparison"},
             {"estimators", estimator_names},
             {"csv", "csv/attitude_comparison.csv"}});
  }

  // THU over time: each full estimator's empirical THU95, the complementary filter's and the
  // raw sensors', then each full estimator's THU95 and THU99 from its covariance.
  {
    std::vector<std::string> cols{"t_s"};
    std::vector<const std::vector<double>*> src;
    for (const auto& e : R.estimators) {
      cols.push_back(e.name + "_thu95_m");
      src.push_back(&e.thu.thu95_per_epoch);
    }
    cols.insert(cols.end(), {"complementary_thu95_m", "raw_thu95_m"});
    src.insert(src.end(), {&R.cf_thu.thu95_per_epoch, &R.raw_thu.thu95_per_epoch});
    for (const auto& e : R.estimators) {
      cols.push_back(e.name + "_covariance_thu95_m");
      cols.push_back(e.name + "_covariance_thu99_m");
      src.insert(src.end(), {&e.cov_thu95, &e.cov_thu99});
    }
    cols.push_back("limit_m");
    CsvWriter w(csv + "/thu_over_time.csv", cols);
    std::vector<double> row(cols.size());
    for (std::size_t k = 0; k < R.epochs; ++k) {
      std::size_t j = 0;
      row[j++] = R.t_s[k];
      for (const auto* v : src)
        row[j++] = (*v)[k];
      row[j++] = R.requirements.size() > 1 ? R.requirements[1].limit : 1.0;
      w.row(row);
    }
    w.close();
    manifest.push_back(Json{{"name", "thu_over_time"},
                            {"title", "THU95 per epoch (eq. 1.3)"},
                            {"kind", "thu"},
                            {"estimators", estimator_names},
                            {"csv", "csv/thu_over_time.csv"}});
  }

  // One row per run: its errors and its truth draw (to find a bad run and replay it alone with
  // `asvnav montecarlo --run I`).
  if (!R.run_columns.empty()) {
    CsvWriter w(csv + "/runs.csv", R.run_columns);
    for (const auto& row : R.run_rows)
      w.row(row);
    w.close();
  }

  // NEES and NIS.
  auto consistency_csv = [&](const std::string& name, const std::vector<eval::ConsistencyResult>& v,
                             const std::string& title) {
    std::vector<std::string> cols{"t_s"};
    for (const auto& c : v) {
      cols.push_back(c.name + "_mean");
      cols.push_back(c.name + "_lo");
      cols.push_back(c.name + "_hi");
    }
    CsvWriter w(csv + "/" + name + ".csv", cols);
    std::vector<double> row(cols.size());
    for (std::size_t k = 0; k < R.epochs; ++k) {
      std::size_t j = 0;
      row[j++] = R.t_s[k];
      for (const auto& c : v) {
        row[j++] = c.mean[k];
        row[j++] = c.lo[k];
        row[j++] = c.hi[k];
      }
      w.row(row);
    }
    w.close();
    Json series = Json::array();
    for (const auto& c : v)
      series.push_back(
          Json{{"name", c.name}, {"dim", c.dim}, {"fraction_inside", c.fraction_inside}});
    manifest.push_back(Json{{"name", name},
                            {"title", title},
                            {"kind", "consistency"},
                            {"csv", "csv/" + name + ".csv"},
                            {"series", series}});
  };
  for (std::size_t e = 0; e < R.estimators.size(); ++e) {
    const eval::EstimatorResult& E = R.estimators[e];
    const std::string who = e == 0 ? "" : label(E.name) + ": ";
    consistency_csv(file_prefix(R, e) + "nees", E.nees,
                    who + "Average NEES over runs with chi-square 95 % bounds");
    if (!E.nis.empty())
      consistency_csv(file_prefix(R, e) + "nis", E.nis,
                      who + "Average NIS per sensor with chi-square 95 % bounds");
  }

  // Residual autocorrelation (run 0) for the whiteness figure.
  if (!whiteness.empty()) {
    std::vector<std::string> cols{"lag"};
    std::size_t L = 0;
    for (const auto& r : whiteness) {
      cols.push_back(r.name + "_acf");
      L = std::max(L, r.acf.size());
    }
    cols.push_back("bound");
    CsvWriter w(csv + "/residual_acf.csv", cols);
    std::vector<double> row(cols.size());
    for (std::size_t l = 0; l < L; ++l) {
      std::size_t j = 0;
      row[j++] = double(l);
      for (const auto& r : whiteness)
        row[j++] = l < r.acf.size() ? r.acf[l] : NAN;
      row[j++] = whiteness[0].acf_bound;
      w.row(row);
    }
    w.close();
    manifest.push_back(Json{{"name", "residual_acf"},
                            {"title", "Residual autocorrelation, run 0 (thesis app. H)"},
                            {"kind", "acf"},
                            {"csv", "csv/residual_acf.csv"}});
  }
  write_json(dir + "/figures.json", manifest);

  // report.md
  std::string full;
  for (const auto& e : R.estimators)
    full += (full.empty() ? "" : ", ") + label(e.name);
  std::string md = "# Monte Carlo evaluation: " + m.scenario_name + "\n\n";
  md += std::to_string(R.runs) + " runs of " + fmt("%.4g", m.duration_s) + " s, base seed " +
        std::to_string(m.seed) +
        "; statistics over epochs t >= " + fmt("%.4g", R.convergence_time_s) + " s at " +
        fmt("%.4g", R.eval_rate_hz) +
        " Hz. Each run: truth simulation, sensor models, raw bytes, the live decode pipeline, "
        "then the " +
        full + ", the complementary filter and the raw sensors.\n\n";
  md += "## Requirements (thesis 1.4), " + label(R.verdict_estimator().name) + "\n\n" +
        eval::requirement_table_markdown(R.requirements);
  md += std::string("\nVerdict: ") + (R.all_pass ? "all requirements met." : "NOT all met.") + "\n";
  md += "\n## THU\n\n" +
        montecarlo_console_tables(R, m).substr(montecarlo_console_tables(R, m).find("| estimator"));
  md += "\nTHU95 terms of eq. 1.3 [m]:\n\n| estimator | roll | pitch | heading | position | total "
        "|\n|---|---:|---:|---:|---:|---:|\n";
  std::vector<std::pair<std::string, const eval::ThuResult*>> est;
  for (const auto& e : R.estimators)
    est.emplace_back(label(e.name), &e.thu);
  est.emplace_back("complementary", &R.cf_thu);
  est.emplace_back("raw sensors", &R.raw_thu);
  for (const auto& [name, t] : est)
    md += "| " + name + " | " + fmt("%.4f", t->thu95.roll_m) + " | " +
          fmt("%.4f", t->thu95.pitch_m) + " | " + fmt("%.4f", t->thu95.heading_m) + " | " +
          fmt("%.4f", t->thu95.position_m) + " | " + fmt("%.4f", t->thu95.total_m) + " |\n";
  for (const auto& E : R.estimators) {
    md += "\n## " + label(E.name) +
          " errors per state (after convergence, pooled over runs)\n\n"
          "| state | unit | mean | std | RMSE | filter sigma | RMSE / sigma | p95 abs | p99 abs "
          "|\n|---|---|---:|---:|---:|---:|---:|---:|---:|\n";
    for (const auto& c : E.channels) {
      const double f = c.spec.display_scale;
      const auto& s = c.summary;
      md += std::string("| ") + c.spec.name + " | " + c.spec.display_unit + " | " +
            fmt("%.4g", s.mean * f) + " | " + fmt("%.4g", s.stddev * f) + " | " +
            fmt("%.4g", s.rmse * f) + " | " + fmt("%.4g", s.predicted_sigma * f) + " | " +
            fmt("%.2f", s.sigma_ratio) + " | " + fmt("%.4g", s.abs_p95 * f) + " | " +
            fmt("%.4g", s.abs_p99 * f) + " |\n";
    }
  }
  for (const auto& E : R.estimators) {
    md += "\n## " + label(E.name) +
          " consistency (chi-square 95 % bounds for the average over runs)\n\n"
          "| quantity | dim | fraction of epochs inside | mean | bounds of the overall mean |\n"
          "|---|---:|---:|---:|---|\n";
    for (const auto* v : {&E.nees, &E.nis})
      for (const auto& c : *v)
        md += "| " + std::string(v == &E.nees ? "NEES " : "NIS ") + c.name + " | " +
              std::to_string(c.dim) + " | " + fmt("%.3f", c.fraction_inside) + " | " +
              fmt("%.3f", c.overall_mean) + " | [" + fmt("%.3f", c.overall_bounds.lo) + ", " +
              fmt("%.3f", c.overall_bounds.hi) + "] |\n";
  }
  if (!whiteness.empty()) {
    md += "\n## Residual whiteness, run 0 (thesis app. H)\n\n"
          "| residual | n | ACF outside 95 % bound | Ljung-Box Q | p | Jarque-Bera | p | white | "
          "normal |\n|---|---:|---:|---:|---:|---:|---:|---|---|\n";
    for (const auto& r : whiteness)
      md += "| " + r.name + " | " + std::to_string(r.samples) + " | " +
            fmt("%.3f", r.acf_fraction_outside) + " | " + fmt("%.4g", r.ljung_box_q) + " | " +
            fmt("%.3g", r.ljung_box_p) + " | " + fmt("%.4g", r.jarque_bera) + " | " +
            fmt("%.3g", r.jarque_bera_p) + " | " + (r.white ? "yes" : "no") + " | " +
            (r.normal ? "yes" : "no") + " |\n";
  }
  md += "\n## Figures\n\n";
  for (const auto& f : manifest)
    md += "![" + f["title"].get<std::string>() + "](figures/" + f["name"].get<std::string>() +
          ".png)\n\n";
  m.output_wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  md += "## Timing\n\n" + fmt("%.2f", m.wall_time_s) + " s wall on " + std::to_string(m.threads) +
        " threads. CPU seconds summed over runs: simulation " + fmt("%.2f", R.timing.simulation_s) +
        ", sensor models and encoding " + fmt("%.2f", R.timing.sensors_s) + ", decoding " +
        fmt("%.2f", R.timing.decode_s) + ", filters " + fmt("%.2f", R.timing.filter_s) +
        ", errors against truth " + fmt("%.2f", R.timing.evaluation_s) + "; statistics " +
        fmt("%.2f", m.statistics_wall_s) + " s wall.\n";
  write_text(dir + "/report.md", md);
  write_json(dir + "/summary.json", montecarlo_summary(R, m, whiteness));
}

std::vector<WhitenessRow> montecarlo_whiteness_rows(const std::vector<eval::ResidualSeries>& res) {
  std::vector<WhitenessRow> rows;
  for (const auto& r : res) {
    WhitenessRow w;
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

} // namespace asvnav::io
