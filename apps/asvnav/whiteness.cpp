// `asvnav whiteness FILE`: is a noise sequence white and normal? (thesis app. E).
// Autocorrelation with the white-noise bound, Ljung-Box / Box-Pierce, Jarque-Bera, skewness,
// kurtosis, histogram and normal probability plot; at the raw rate and after decimation or
// block averaging.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "analysis_support.h"
#include "asvnav/analysis/static_noise.h"
#include "asvnav/analysis/whiteness.h"
#include "asvnav/core/error.h"
#include "asvnav/io/numeric_table.h"
#include "asvnav/io/output.h"
#include "command.h"

namespace asvnav::app::whiteness_command {
namespace {

struct WhitenessArgs {
  std::string input, out, column;
  std::string lags = "1,5,10,20";
  std::size_t decimate = 0, average = 0, acf_lags = 0; // 0: auto
  bool figures = true;
};

io::Json portmanteau_json(const std::vector<analysis::PortmanteauResult>& v) {
  io::Json a = io::Json::array();
  for (const auto& r : v)
    a.push_back({{"lag", r.lag}, {"q", r.q}, {"df", r.df}, {"p", r.p}});
  return a;
}

io::Json report_json(const analysis::WhitenessReport& w) {
  io::Json j;
  j["n"] = w.n;
  j["mean"] = w.moments.mean;
  j["variance"] = w.moments.variance;
  j["acf"] = w.acf;
  j["acf_bound_95"] = w.acf_bound;
  j["acf_outside_bound_fraction"] = w.acf_outside_fraction;
  j["ljung_box"] = portmanteau_json(w.ljung_box);
  j["box_pierce"] = portmanteau_json(w.box_pierce);
  j["jarque_bera"] = {{"statistic", w.jarque_bera.statistic}, {"p", w.jarque_bera.p}};
  j["skewness"] = w.moments.skewness;
  j["kurtosis"] = w.moments.kurtosis;
  j["excess_kurtosis"] = w.moments.kurtosis - 3.0;
  return j;
}

struct Series {
  std::string name;
  std::vector<double> x;
  double dt_s;
};

// The rows of one series in acf.csv, histogram.csv (sqrt(n) bins, at most 80, over [min, max],
// with the counts of the fitted normal) and normal_probability.csv (at most 2000 order
// statistics, Blom plotting positions).
void write_series_tables(const Series& se, const analysis::WhitenessReport& w, std::FILE* facf,
                         std::FILE* fh, std::FILE* fq) {
  for (std::size_t k = 0; k < w.acf.size(); ++k)
    std::fprintf(facf, "%s,%zu,%.9g,%.9g,%.9g\n", se.name.c_str(), k + 1, (k + 1) * se.dt_s,
                 w.acf[k], w.acf_bound);
  const analysis::Histogram h = analysis::histogram(se.x);
  for (std::size_t b = 0; b < h.count.size(); ++b)
    std::fprintf(fh, "%s,%.9g,%.9g,%zu,%.9g\n", se.name.c_str(), h.lo[b], h.hi[b], h.count[b],
                 h.normal_count[b]);
  for (const auto& p : analysis::normal_probability_points(se.x))
    std::fprintf(fq, "%s,%.9g,%.9g\n", se.name.c_str(), p.normal_quantile, p.sample_quantile);
}

int run(const WhitenessArgs& a) {
  const auto lags = parse_size_list(a.lags, "--lags");
  if (!std::filesystem::exists(a.input))
    throw FileError("'" + a.input + "' does not exist");
  const auto table = io::NumericTable::read(a.input);
  std::string time_col;
  for (const char* n : {"t_s", "time_s", "t"})
    if (table.has(n))
      time_col = n;
  double dt = 1.0;
  if (!time_col.empty())
    dt = io::check_time_column(table, table.column(time_col), 1e-3);
  std::string col = a.column;
  if (col.empty()) {
    std::vector<std::string> data_cols;
    for (const auto& n : table.names())
      if (n != time_col)
        data_cols.push_back(n);
    if (data_cols.size() != 1) {
      std::string all;
      for (const auto& s : data_cols)
        all += (all.empty() ? "" : ", ") + s;
      throw UsageError(a.input + " has " + std::to_string(data_cols.size()) + " data columns (" +
                       all + "); choose one with --column");
    }
    col = data_cols[0];
  }
  std::vector<Series> series;
  series.push_back({"raw", table.column(col), dt});
  if (a.decimate > 1)
    series.push_back({"decimated_" + std::to_string(a.decimate),
                      analysis::decimate(series[0].x, a.decimate), dt * a.decimate});
  if (a.average > 1)
    series.push_back({"averaged_" + std::to_string(a.average),
                      analysis::block_average(series[0].x, a.average), dt * a.average});
  std::size_t max_lag_req = 0;
  for (auto l : lags)
    max_lag_req = std::max(max_lag_req, l);

  io::make_dir(a.out);
  io::Json s;
  s["command"] = "whiteness";
  s["input"] = a.input;
  s["column"] = col;
  s["sample_interval_s"] = dt;
  io::Json variants = io::Json::object();
  std::FILE* facf = std::fopen((a.out + "/acf.csv").c_str(), "wb");
  std::FILE* fh = std::fopen((a.out + "/histogram.csv").c_str(), "wb");
  std::FILE* fq = std::fopen((a.out + "/normal_probability.csv").c_str(), "wb");
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> g1(facf, &std::fclose), g2(fh, &std::fclose),
      g3(fq, &std::fclose);
  if (!facf || !fh || !fq)
    throw FileError("cannot write into '" + a.out + "'");
  std::fprintf(facf, "series,lag,lag_s,acf,bound\n");
  std::fprintf(fh, "series,bin_lo,bin_hi,count,normal_count\n");
  std::fprintf(fq, "series,normal_quantile,sample_quantile\n");
  std::size_t max_lag = 0;
  for (const auto& se : series) {
    // --acf-lags 0: 50 lags, or fewer for short series, but never fewer than the largest --lags.
    max_lag = a.acf_lags > 0 ? std::max(a.acf_lags, max_lag_req)
                             : std::max(max_lag_req, std::min<std::size_t>(50, se.x.size() / 2));
    const std::size_t need = max_lag + 1;
    if (se.x.size() < std::max<std::size_t>(need, 8))
      throw UsageError("series '" + se.name + "' has " + std::to_string(se.x.size()) +
                       " samples; lag " + std::to_string(max_lag) + " needs at least " +
                       std::to_string(std::max<std::size_t>(need, 8)) +
                       " (reduce --lags / --acf-lags or the decimation)");
    analysis::WhitenessReport w;
    try {
      w = analysis::whiteness(se.x, lags, max_lag);
    } catch (const DomainError& e) {
      throw FileError(a.input + ": series '" + se.name + "': " + e.what());
    }
    io::Json rj = report_json(w);
    rj["sample_interval_s"] = se.dt_s;
    variants[se.name] = rj;
    if (se.name == "raw") { // summary.json's top-level keys describe the raw series
      for (auto it = rj.begin(); it != rj.end(); ++it)
        s[it.key()] = it.value();
    }
    write_series_tables(se, w, facf, fh, fq);
  }
  s["variants"] = variants;
  g1.reset();
  g2.reset();
  g3.reset();
  io::write_json(a.out + "/summary.json", s);
  write_config_used(a.out, "whiteness",
                    {{"input", a.input, true},
                     {"column", col, true},
                     {"lags", "[" + a.lags + "]"},
                     {"acf_lags", std::to_string(max_lag)},
                     {"decimate", std::to_string(a.decimate)},
                     {"average", std::to_string(a.average)}});
  if (a.figures)
    run_figure_script("plot_whiteness.py", {a.out, a.out + "/figures"});
  std::printf("whiteness: %zu samples of '%s' -> %s\n", series[0].x.size(), col.c_str(),
              a.out.c_str());
  return 0;
}

Registrar reg("whiteness", "Autocorrelation, portmanteau and normality tests (thesis app. E)",
              [](CLI::App& sub) {
                auto a = std::make_shared<WhitenessArgs>();
                sub.add_option("file", a->input, "Text or CSV file (one series)")->required();
                sub.add_option("--out", a->out, "Output folder")->required();
                sub.add_option("--column", a->column, "Column of a CSV with several columns");
                sub.add_option("--lags", a->lags, "Ljung-Box / Box-Pierce lags, e.g. 1,5,10,20")
                    ->capture_default_str();
                sub.add_option("--acf-lags", a->acf_lags,
                               "Autocorrelation lags to report (default 50, fewer for short "
                               "series)");
                sub.add_option("--decimate", a->decimate, "Also test every N-th sample");
                sub.add_option("--average", a->average, "Also test means of blocks of N");
                sub.add_flag("!--no-figures", a->figures, "Do not run the matplotlib script");
                return [a] { return run(*a); };
              });

} // namespace
} // namespace asvnav::app::whiteness_command
