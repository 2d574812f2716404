// `asvnav allan`: Allan deviation of a text file or of every STIM300 channel of a recording,
// with confidence intervals and IEEE Std 952 noise coefficients (thesis app. D).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "allan_channels.h"
#include "analysis_support.h"
#include "asvnav/analysis/allan.h"
#include "asvnav/core/error.h"
#include "asvnav/io/numeric_table.h"
#include "asvnav/io/output.h"
#include "command.h"

namespace asvnav::app::allan_command {
namespace {

struct AllanArgs {
  std::string input;
  std::string out;
  std::string data = "rate";
  std::optional<double> tau0;
  std::string taus = "octave";
  std::string column;
  std::string channel;
  std::string unit = "u";
  std::string sensors = "config/sensors/stim300.yaml";
  double confidence = 0.68268949213708585;
  unsigned threads = 2;
  bool figures = true;
};

io::Json coefficients_json(const analysis::NoiseCoefficients& c, const std::string& u) {
  io::Json j;
  auto opt = [](const std::optional<double>& v) { return v ? io::Json(*v) : io::Json(nullptr); };
  j["quantization"] = opt(c.quantization);
  j["quantization_tau_s"] = c.quantization_tau_s;
  j["quantization_slope"] = c.quantization_slope;
  j["quantization_rel_sigma"] = c.quantization_rel_sigma;
  j["random_walk"] = opt(c.random_walk);
  j["random_walk_tau_s"] = c.random_walk_tau_s;
  j["random_walk_slope"] = c.random_walk_slope;
  j["random_walk_rel_sigma"] = c.random_walk_rel_sigma;
  j["bias_instability_min"] = c.bias_instability_min;
  j["bias_instability_ieee"] = c.bias_instability_ieee;
  j["bias_instability_tau_s"] = c.tau_bias_instability_s;
  j["rate_random_walk"] = opt(c.rate_random_walk);
  j["rate_random_walk_tau_s"] = c.rate_random_walk_tau_s;
  j["rate_random_walk_slope"] = c.rate_random_walk_slope;
  j["rate_random_walk_rel_sigma"] = c.rate_random_walk_rel_sigma;
  j["units"] = {{"quantization", u + "*s"},
                {"random_walk", u + "*sqrt(s)"},
                {"bias_instability", u},
                {"rate_random_walk", u + "/sqrt(s)"}};
  return j;
}

// The channels of a text/CSV input and their Allan curves; returns the sample count. tau0 from
// the time column or --tau0.
std::size_t text_channels(const AllanArgs& a, analysis::AllanOptions& opt, double& tau0,
                          std::vector<ChannelInfo>& info,
                          std::vector<std::vector<analysis::AllanPoint>>& curves) {
  std::size_t n_samples = 0;
  if (!std::filesystem::exists(a.input))
    throw FileError("'" + a.input + "' does not exist");
  const auto table = io::NumericTable::read(a.input);
  std::vector<std::string> cols;
  std::optional<double> tau0_file;
  static const std::vector<std::string> kTimeNames = {"t_s", "time_s", "t"};
  std::string time_col;
  for (const auto& n : kTimeNames)
    if (table.has(n))
      time_col = n;
  if (!time_col.empty())
    tau0_file = io::check_time_column(table, table.column(time_col), 1e-3);
  if (!a.column.empty()) {
    table.column(a.column); // throws with the list of columns
    cols.push_back(a.column);
  } else {
    for (const auto& n : table.names())
      if (n != time_col)
        cols.push_back(n);
  }
  if (cols.empty())
    throw FileError(a.input + ": no data column besides the time column");
  if (tau0_file && a.tau0 && std::fabs(*tau0_file - *a.tau0) > 1e-6 * *a.tau0)
    throw UsageError("--tau0 " + num(*a.tau0) + " s disagrees with the time column's step " +
                     num(*tau0_file) + " s");
  if (!tau0_file && !a.tau0)
    throw UsageError("--tau0 SECONDS is required for a file without a time column");
  tau0 = tau0_file ? *tau0_file : *a.tau0;
  opt.tau0_s = tau0;
  for (const auto& c : cols) {
    std::vector<double> y = table.column(c);
    if (a.data == "phase") {
      if (y.size() < 9)
        throw UsageError(a.input + ": column '" + c + "' has " + std::to_string(y.size()) +
                         " phase values; an Allan deviation needs at least 9");
      y = analysis::phase_to_rate(y, tau0);
    }
    n_samples = y.size();
    ChannelInfo ci;
    ci.name = cols.size() == 1 && !a.channel.empty() ? a.channel
              : table.has_header()                   ? c
                                                     : (cols.size() == 1 ? "x" : "x" + c);
    ci.unit = a.unit;
    try {
      curves.push_back(analysis::allan_deviation(std::span<const double>(y), opt));
    } catch (const DomainError& e) {
      throw FileError(a.input + ": column '" + c + "': " + e.what());
    }
    info.push_back(ci);
  }
  return n_samples;
}

// allan.csv and allan_edf.csv.
void write_curves(const std::string& out, const std::vector<ChannelInfo>& info,
                  const std::vector<std::vector<analysis::AllanPoint>>& curves) {
  const std::string path = out + "/allan.csv";
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f)
    throw FileError("cannot write '" + path + "'");
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> guard(f, &std::fclose);
  std::fprintf(f, "channel,tau_s,n,adev,oadev,oadev_lo,oadev_hi\n");
  for (std::size_t k = 0; k < info.size(); ++k)
    for (const auto& p : curves[k])
      std::fprintf(f, "%s,%.9g,%zu,%.9g,%.9g,%.9g,%.9g\n", info[k].name.c_str(), p.tau_s, p.n,
                   p.adev, p.oadev, p.oadev_lo, p.oadev_hi);
  const std::string path2 = out + "/allan_edf.csv";
  std::FILE* g = std::fopen(path2.c_str(), "wb");
  if (!g)
    throw FileError("cannot write '" + path2 + "'");
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> guard2(g, &std::fclose);
  std::fprintf(g, "channel,tau_s,m,n_adev,alpha,alpha_identified,edf\n");
  for (std::size_t k = 0; k < info.size(); ++k)
    for (const auto& p : curves[k])
      std::fprintf(g, "%s,%.9g,%zu,%zu,%d,%d,%.9g\n", info[k].name.c_str(), p.tau_s, p.m, p.n_adev,
                   p.alpha, p.alpha_identified ? 1 : 0, p.edf);
}

int run(const AllanArgs& a) {
  if (a.data != "rate" && a.data != "phase")
    throw UsageError("--data must be rate or phase (got '" + a.data + "')");
  analysis::AllanOptions opt;
  opt.spacing = analysis::parse_tau_spacing(a.taus);
  opt.confidence = a.confidence;
  if (!(a.confidence > 0.0 && a.confidence < 1.0))
    throw UsageError("--confidence must be in (0, 1)");
  if (a.tau0 && !(*a.tau0 > 0.0))
    throw UsageError("--tau0 must be a positive number of seconds");
  if (a.threads == 0)
    throw UsageError("--threads must be at least 1");

  std::vector<ChannelInfo> info;
  std::vector<std::vector<analysis::AllanPoint>> curves;
  std::size_t n_samples = 0;
  double tau0 = 0.0;
  const bool is_recording = std::filesystem::is_directory(a.input);
  std::unique_ptr<RecordingChannels> src;
  if (is_recording) {
    if (a.data != "rate")
      throw UsageError("--data phase applies to text input; a recording holds rate samples");
    src = open_recording_channels(a.input, a.tau0);
    tau0 = src->tau0_s();
    info = src->channels();
    n_samples = src->samples();
    opt.tau0_s = tau0;
    curves = analysis::allan_deviation_parallel(
        info.size(), [&](std::size_t k) { return src->load(k); }, opt, a.threads);
  } else {
    n_samples = text_channels(a, opt, tau0, info, curves);
  }

  io::make_dir(a.out);
  write_curves(a.out, info, curves);
  // summary.json
  io::Json s;
  s["command"] = "allan";
  s["input"] = a.input;
  s["input_kind"] = is_recording ? "recording" : "text";
  s["data"] = a.data;
  s["tau0_s"] = tau0;
  s["taus"] = a.taus;
  s["confidence"] = a.confidence;
  s["edf_method"] = "Greenhall-Riley (2003), noise type by lag-1 ACF (Riley-Greenhall 2004)";
  s["n_samples"] = n_samples;
  if (src)
    s["recording"] = src->report();
  s["duration_s"] = static_cast<double>(n_samples) * tau0;
  io::Json chans = io::Json::object();
  for (std::size_t k = 0; k < info.size(); ++k) {
    const auto c = analysis::noise_coefficients(curves[k]);
    io::Json cj;
    cj["unit"] = info[k].unit;
    cj["kind"] = info[k].kind;
    cj["n_taus"] = curves[k].size();
    cj["coefficients"] = coefficients_json(c, info[k].unit);
    if (!info[k].kind.empty() && info[k].kind != "other")
      cj["datasheet_units"] = datasheet_comparison(info[k], c, a.sensors);
    chans[info[k].name] = cj;
  }
  s["channels"] = chans;
  io::write_json(a.out + "/summary.json", s);
  write_config_used(a.out, "allan",
                    {{"input", a.input, true},
                     {"data", a.data, true},
                     {"tau0_s", num(tau0)},
                     {"taus", a.taus, true},
                     {"confidence", num(a.confidence)},
                     {"threads", std::to_string(a.threads)},
                     {"sensors", a.sensors, true}});
  if (a.figures)
    run_figure_script("plot_allan.py",
                      {a.out + "/allan.csv", a.out + "/summary.json", a.out + "/figures"});
  std::printf("allan: %zu channel(s), %zu samples at tau0 = %g s -> %s\n", info.size(), n_samples,
              tau0, a.out.c_str());
  return 0;
}

Registrar reg("allan", "Allan deviation and IEEE 952 noise coefficients (thesis app. D)",
              [](CLI::App& sub) {
                auto a = std::make_shared<AllanArgs>();
                sub.add_option("input", a->input,
                               "Recording folder (every STIM300 channel) or a text/CSV file")
                    ->required();
                sub.add_option("--out", a->out, "Output folder")->required();
                sub.add_option("--data", a->data,
                               "rate (samples of a rate, NIST 'frequency') or phase (integrated)")
                    ->capture_default_str();
                sub.add_option_function<double>(
                    "--tau0", [a](double v) { a->tau0 = v; },
                    "Sample interval [s] (text files without a time column)");
                sub.add_option("--taus", a->taus, "octave, decade or all")->capture_default_str();
                sub.add_option("--column", a->column, "Column of a CSV to analyse (default all)");
                sub.add_option("--channel", a->channel, "Channel name for a one-column file");
                sub.add_option("--unit", a->unit, "Unit label of a text file's samples")
                    ->capture_default_str();
                sub.add_option("--sensors", a->sensors,
                               "Sensor file for the datasheet comparison (recordings)")
                    ->capture_default_str();
                sub.add_option("--confidence", a->confidence, "Two-sided confidence level")
                    ->capture_default_str();
                sub.add_option("--threads", a->threads, "Worker threads (channels in parallel)")
                    ->capture_default_str();
                sub.add_flag("!--no-figures", a->figures, "Do not run the matplotlib script");
                return [a] { return run(*a); };
              });

} // namespace
} // namespace asvnav::app::allan_command
