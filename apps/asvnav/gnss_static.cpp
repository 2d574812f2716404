// `asvnav gnss-static FILE`: position and heading noise of a GNSS receiver standing still
// (thesis app. F, "Measurement Journal: GPS", eq. F.3-F.16). The mean position and the
// north/east/up deviation of every fix from it come from GeographicLib (geo::LocalNed, the
// exact tangent plane at the mean, not the haversine/bearing of eq. F.3-F.10); the statistics
// (per-axis variance with chi-square intervals, circular heading mean and variance) are
// analysis/static_noise; the sentences are collected by sensors/static_gnss_log (every fix and
// heading as sent). The sigmas are written in the config/sensors/mb-two.yaml format.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "analysis_support.h"
#include "asvnav/analysis/correlated_mean.h"
#include "asvnav/analysis/static_noise.h"
#include "asvnav/core/error.h"
#include "asvnav/geo/local_ned.h"
#include "asvnav/io/output.h"
#include "asvnav/io/recording.h"
#include "asvnav/protocol/nmea.h"
#include "asvnav/sensors/static_gnss_log.h"
#include "command.h"

namespace asvnav::app::gnss_static_command {
namespace {

namespace pr = asvnav::protocol;
constexpr double kDeg = std::numbers::pi / 180.0;

struct GnssStaticArgs {
  std::string input, out;
  std::size_t drop_samples = 0;
  double drop_seconds = 0.0;
  std::string quality = "best";
  std::string reference; // "lat,lon,h"
  double confidence = 0.95;
  bool figures = true;
};

// The qualities a sigma can be written for (mb-two.yaml fix_sigma_m keys), best last.
constexpr std::array<FixQuality, 4> kUsable = {FixQuality::kAutonomous, FixQuality::kDgps,
                                               FixQuality::kRtkFloat, FixQuality::kRtkFixed};

using Fix = sensors::StaticFix;
using HeadingSample = sensors::StaticHeading;

// Every position and heading sentence of the NMEA log or of the recording's gnss device.
sensors::StaticGnssLog read_log(const std::string& input) {
  sensors::StaticGnssLogReader reader;
  io::for_each_chunk(input, "gnss",
                     [&](std::span<const std::uint8_t> bytes, TimeNs t) { reader.feed(bytes, t); });
  return reader.finish();
}

std::optional<geo::GeodeticPoint> parse_reference(const std::string& s) {
  if (s.empty())
    return std::nullopt;
  std::vector<double> v;
  std::stringstream ss(s);
  std::string cell;
  while (std::getline(ss, cell, ',')) {
    std::size_t used = 0;
    double x = 0.0;
    try {
      x = std::stod(cell, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != cell.size() || !std::isfinite(x))
      throw UsageError("--reference: '" + cell + "' is not a number (want LAT_DEG,LON_DEG,H_M)");
    v.push_back(x);
  }
  if (v.size() != 3 || std::abs(v[0]) > 90.0 || std::abs(v[1]) > 180.0)
    throw UsageError("--reference wants LAT_DEG,LON_DEG,H_M (ellipsoidal height)");
  return geo::GeodeticPoint{v[0], v[1], v[2]};
}

// Drops the settling period: the first N samples and every sample earlier than the log's
// first time + S. Returns the number dropped.
template <class T>
std::size_t drop_settling(std::vector<T>& v, std::size_t n, double seconds,
                          std::optional<double> t0) {
  const std::size_t before = v.size();
  std::size_t k = std::min(n, v.size());
  if (seconds > 0.0) {
    while (k < v.size() && (!v[k].t_s || *v[k].t_s < *t0 + seconds))
      ++k;
  }
  v.erase(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k));
  return before - v.size();
}

io::Json axis_json(const analysis::AxisStats& s) {
  return io::Json{{"mean_m", s.mean},   {"variance_m2", s.variance}, {"sd_m", s.sd},
                  {"sd_lo_m", s.sd_lo}, {"sd_hi_m", s.sd_hi},        {"min_m", s.min},
                  {"max_m", s.max}};
}

// The mean's standard error: batch means (GNSS noise is correlated in time, multipath over
// seconds to minutes), with up to 30 batches of at least 10 fixes.
std::optional<analysis::CorrelatedMean> batch_mean(const std::vector<double>& x) {
  const std::size_t b = std::min<std::size_t>(30, x.size() / 10);
  if (b < 2)
    return std::nullopt;
  return analysis::correlated_mean(x, b);
}

std::string yaml_num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string line_counts(const protocol::NmeaStats& st) {
  return std::to_string(st.lines) + " lines: " + std::to_string(st.accepted) + " accepted, " +
         std::to_string(st.bad_checksum) + " bad checksum, " + std::to_string(st.malformed) +
         " malformed, " +
         std::to_string(st.not_sentence + st.unknown + st.missing_checksum + st.overlong) +
         " other";
}

// The fixes and headings analysed: GGA (else PTNL,GGK) and HDT (else PTNL,AVR), after the
// settling period, and the fixes of the one quality analysed.
struct Selection {
  bool use_gga = true, use_hdt = true;
  std::vector<Fix> fixes;
  std::vector<HeadingSample> heads;
  std::optional<double> t0; // start of the log: the first timed fix or heading
  std::size_t n_fix_all = 0, n_head_all = 0, dropped_fixes = 0, dropped_heads = 0;
  std::array<std::size_t, kFixQualityCount> qcount{};
  FixQuality q_used = FixQuality::kNone;
  std::vector<Fix> sel;
};

Selection select_fixes(const GnssStaticArgs& a, sensors::StaticGnssLog& d,
                       std::optional<FixQuality> want_q) {
  Selection x;
  x.use_gga = !d.gga.empty();
  x.fixes = std::move(x.use_gga ? d.gga : d.ggk);
  x.use_hdt = !d.hdt.empty();
  x.heads = std::move(x.use_hdt ? d.hdt : d.avr);
  if (x.fixes.empty())
    throw Error(a.input + ": no position fix (GGA or PTNL,GGK with position) in " +
                line_counts(d.nmea));
  for (const auto& f : x.fixes)
    if (f.t_s && (!x.t0 || *f.t_s < *x.t0))
      x.t0 = f.t_s;
  for (const auto& h : x.heads)
    if (h.t_s && (!x.t0 || *h.t_s < *x.t0))
      x.t0 = h.t_s;
  if (a.drop_seconds > 0.0 && !x.t0)
    throw UsageError("--drop-seconds: the log has no UTC times");
  x.n_fix_all = x.fixes.size();
  x.n_head_all = x.heads.size();
  x.dropped_fixes = drop_settling(x.fixes, a.drop_samples, a.drop_seconds, x.t0);
  x.dropped_heads = drop_settling(x.heads, a.drop_samples, a.drop_seconds, x.t0);
  if (x.fixes.empty())
    throw UsageError("dropping the settling period (--drop-samples " +
                     std::to_string(a.drop_samples) + ", --drop-seconds " + num(a.drop_seconds) +
                     ") removes all " + std::to_string(x.n_fix_all) + " position fixes");

  // One quality is analysed (the sigmas are per fix type in mb-two.yaml): --quality, or the
  // best one present after the settling period.
  for (const auto& f : x.fixes)
    ++x.qcount[static_cast<int>(f.q)];
  if (want_q) {
    x.q_used = *want_q;
  } else {
    for (auto q : kUsable)
      if (x.qcount[static_cast<int>(q)] > 0)
        x.q_used = q;
    if (x.q_used == FixQuality::kNone)
      throw Error(a.input + ": no fix of quality autonomous, dgps, rtk_float or rtk_fixed among " +
                  std::to_string(x.fixes.size()) + " fixes");
  }
  for (const auto& f : x.fixes)
    if (f.q == x.q_used)
      x.sel.push_back(f);
  if (x.sel.size() < 2)
    throw Error(a.input + ": " + std::to_string(x.sel.size()) + " fix(es) of quality " +
                fix_quality_name(x.q_used) + " after the settling period; need at least 2");
  return x;
}

// Mean position and each fix's deviation from it, north / east / up, with their statistics.
struct PositionNoise {
  geo::GeodeticPoint mean;
  std::vector<double> north, east, up;
  analysis::AxisStats sN, sE, sU;
};

PositionNoise position_noise(const std::vector<Fix>& sel, double confidence) {
  // Mean position: average the NED coordinates about the first fix and map the mean back
  // (exact up to the tangent plane's curvature, ~1e-9 m for metre spreads); the deviations
  // are then taken in the tangent plane at the mean.
  const geo::LocalNed ref0(sel.front().p);
  long double sn = 0, se = 0, sd = 0;
  for (const auto& f : sel) {
    const Vector3d p = ref0.to_ned(f.p);
    sn += p.x();
    se += p.y();
    sd += p.z();
  }
  const long double nn = static_cast<long double>(sel.size());
  PositionNoise r;
  r.mean = ref0.to_geodetic(Vector3d(static_cast<double>(sn / nn), static_cast<double>(se / nn),
                                     static_cast<double>(sd / nn)));
  const geo::LocalNed at_mean(r.mean);
  r.north.reserve(sel.size());
  for (const auto& f : sel) {
    const Vector3d p = at_mean.to_ned(f.p);
    r.north.push_back(p.x());
    r.east.push_back(p.y());
    r.up.push_back(-p.z());
  }
  r.sN = analysis::axis_stats(r.north, confidence);
  r.sE = analysis::axis_stats(r.east, confidence);
  r.sU = analysis::axis_stats(r.up, confidence);
  return r;
}

io::Json mean_se(const std::vector<double>& x) {
  const auto bm = batch_mean(x);
  return bm ? io::Json(bm->stderr) : io::Json(nullptr);
}

io::Json position_json(const GnssStaticArgs& a, const Selection& x, const PositionNoise& pn,
                       bool some_msl, const std::optional<geo::GeodeticPoint>& ref) {
  io::Json qc = io::Json::object();
  for (std::size_t i = 0; i < kFixQualityCount; ++i)
    if (x.qcount[i] > 0)
      qc[fix_quality_name(static_cast<FixQuality>(i))] = x.qcount[i];
  io::Json pos;
  pos["sentence"] = x.use_gga ? "GGA" : "PTNL,GGK";
  pos["fixes_in_log"] = x.n_fix_all;
  pos["dropped"] = x.dropped_fixes;
  pos["quality_counts"] = qc;
  pos["quality_used"] = fix_quality_name(x.q_used);
  pos["n"] = x.sel.size();
  pos["mean_lat_deg"] = pn.mean.lat_deg;
  pos["mean_lon_deg"] = pn.mean.lon_deg;
  pos["mean_h_m"] = pn.mean.h_m;
  pos["height"] = some_msl ? "msl (some GGA lack the geoid separation)" : "ellipsoidal";
  pos["north"] = axis_json(pn.sN);
  pos["east"] = axis_json(pn.sE);
  pos["up"] = axis_json(pn.sU);
  // Standard error of the mean position: iid and batch means.
  pos["mean_stderr_iid_m"] = {
      {"north", pn.sN.stderr_iid}, {"east", pn.sE.stderr_iid}, {"up", pn.sU.stderr_iid}};
  pos["mean_stderr_batch_m"] = {
      {"north", mean_se(pn.north)}, {"east", mean_se(pn.east)}, {"up", mean_se(pn.up)}};
  double h2 = 0.0, hmax = 0.0;
  for (std::size_t i = 0; i < pn.north.size(); ++i) {
    const double r2 = pn.north[i] * pn.north[i] + pn.east[i] * pn.east[i];
    h2 += r2;
    hmax = std::max(hmax, std::sqrt(r2));
  }
  pos["horizontal_rms_m"] = std::sqrt(h2 / static_cast<double>(pn.north.size()));
  pos["horizontal_max_m"] = hmax;
  if (ref) {
    const Vector3d o = geo::LocalNed(*ref).to_ned(pn.mean);
    pos["reference"] = {{"lat_deg", ref->lat_deg}, {"lon_deg", ref->lon_deg}, {"h_m", ref->h_m}};
    pos["mean_minus_reference_m"] = {{"north", o.x()},
                                     {"east", o.y()},
                                     {"up", -o.z()},
                                     {"horizontal", std::hypot(o.x(), o.y())}};
  }
  pos["confidence"] = a.confidence;
  return pos;
}

// Circular statistics of the headings (none for fewer than 2) and the summary's "heading".
struct HeadingNoise {
  std::optional<analysis::CircularStats> hs;
  std::vector<double> dev_deg;
  io::Json json;
};

HeadingNoise heading_noise(const Selection& x, double confidence) {
  HeadingNoise r;
  io::Json& hj = r.json;
  hj["sentence"] = x.heads.empty() ? "none" : (x.use_hdt ? "HDT" : "PTNL,AVR");
  hj["samples_in_log"] = x.n_head_all;
  hj["dropped"] = x.dropped_heads;
  hj["n"] = x.heads.size();
  if (x.heads.size() < 2) {
    if (x.n_head_all > 0)
      std::fprintf(stderr, "asvnav: warning: fewer than 2 heading samples after the settling "
                           "period; heading not analysed\n");
    return r;
  }
  std::vector<double> rad;
  for (const auto& h : x.heads)
    rad.push_back(h.deg * kDeg);
  r.hs = analysis::circular_stats(rad, confidence);
  const auto& hs = *r.hs;
  for (double v : analysis::wrapped_deviations(rad, hs.mean_rad))
    r.dev_deg.push_back(v / kDeg);
  hj["mean_deg"] = hs.mean_rad / kDeg;
  hj["sd_deg"] = hs.sd_rad / kDeg;
  hj["sd_rad"] = hs.sd_rad;
  hj["variance_rad2"] = hs.sd_rad * hs.sd_rad;
  hj["sd_lo_deg"] = hs.sd_lo_rad / kDeg;
  hj["sd_hi_deg"] = hs.sd_hi_rad / kDeg;
  hj["resultant_length"] = hs.resultant_length;
  hj["circular_variance"] = hs.circular_variance;
  hj["circular_sd_deg"] = hs.circular_sd_rad / kDeg;
  hj["max_abs_deviation_deg"] = hs.max_abs_deviation_rad / kDeg;
  hj["mean_stderr_iid_deg"] = hs.sd_rad / kDeg / std::sqrt(static_cast<double>(x.heads.size()));
  hj["mean_stderr_batch_deg"] = mean_se(r.dev_deg);
  return r;
}

// deviations.csv, heading.csv, histograms.csv.
void write_tables(const std::string& out, const Selection& x, const PositionNoise& pn,
                  const HeadingNoise& h) {
  auto t_rel = [&x](const std::optional<double>& t) {
    return t && x.t0 ? num(*t - *x.t0) : std::string();
  };
  {
    std::ostringstream o;
    o << "t_s,north_m,east_m,up_m\n";
    char buf[160];
    for (std::size_t i = 0; i < x.sel.size(); ++i) {
      std::snprintf(buf, sizeof buf, ",%.6f,%.6f,%.6f\n", pn.north[i], pn.east[i], pn.up[i]);
      o << t_rel(x.sel[i].t_s) << buf;
    }
    io::write_text(out + "/deviations.csv", o.str());
  }
  if (h.hs) {
    std::ostringstream o;
    o << "t_s,heading_deg,deviation_deg\n";
    char buf[160];
    for (std::size_t i = 0; i < x.heads.size(); ++i) {
      std::snprintf(buf, sizeof buf, ",%.6f,%.6f\n", x.heads[i].deg, h.dev_deg[i]);
      o << t_rel(x.heads[i].t_s) << buf;
    }
    io::write_text(out + "/heading.csv", o.str());
  }
  std::ostringstream o;
  o << "series,bin_lo,bin_hi,count,normal_count\n";
  auto put = [&](const char* name, const std::vector<double>& v) {
    const auto hg = analysis::histogram(v);
    char buf[200];
    for (std::size_t b = 0; b < hg.count.size(); ++b) {
      std::snprintf(buf, sizeof buf, "%s,%.9g,%.9g,%zu,%.9g\n", name, hg.lo[b], hg.hi[b],
                    hg.count[b], hg.normal_count[b]);
      o << buf;
    }
  };
  put("north_m", pn.north);
  put("east_m", pn.east);
  put("up_m", pn.up);
  if (h.hs)
    put("heading_deviation_deg", h.dev_deg);
  io::write_text(out + "/histograms.csv", o.str());
}

// mb-two.yaml fragment: the keys of config/sensors/mb-two.yaml (io/sensor_config.cpp). The
// file's down sigma is the up sigma. A zero sigma (constant, quantised data) is written as
// 1e-6 m / deg so the loader's (0, ...) range accepts the fragment.
void write_fragment(const GnssStaticArgs& a, const Selection& x, const PositionNoise& pn,
                    const HeadingNoise& h) {
  auto pos_sigma = [](double v) { return yaml_num(std::max(v, 1e-6)); };
  std::ostringstream y;
  y << "# asvnav gnss-static " << a.input << " (thesis app. F): " << x.sel.size() << " "
    << fix_quality_name(x.q_used) << " fixes";
  if (x.dropped_fixes > 0)
    y << " after dropping " << x.dropped_fixes;
  y << "\n# Paste into config/sensors/mb-two.yaml (one-sigma north, east, down in metres).\n";
  y << "fix_sigma_m:\n  " << fix_quality_name(x.q_used) << ": [" << pos_sigma(pn.sN.sd) << ", "
    << pos_sigma(pn.sE.sd) << ", " << pos_sigma(pn.sU.sd) << "]\n";
  if (h.hs)
    y << "heading_sigma_deg: " << yaml_num(std::max(h.hs->sd_rad / kDeg, 1e-6)) << "  # "
      << x.heads.size() << " " << (x.use_hdt ? "HDT" : "PTNL,AVR") << " samples\n";
  io::write_text(a.out + "/mb-two.yaml", y.str());
}

int run(const GnssStaticArgs& a) {
  if (a.drop_seconds < 0.0 || !std::isfinite(a.drop_seconds))
    throw UsageError("--drop-seconds must be >= 0");
  if (!(a.confidence > 0.0 && a.confidence < 1.0))
    throw UsageError("--confidence must be in (0, 1)");
  std::optional<FixQuality> want_q;
  if (a.quality != "best") {
    for (auto q : kUsable)
      if (a.quality == fix_quality_name(q))
        want_q = q;
    if (!want_q)
      throw UsageError("--quality must be best, autonomous, dgps, rtk_float or rtk_fixed, not '" +
                       a.quality + "'");
  }
  const auto ref = parse_reference(a.reference);
  sensors::StaticGnssLog d = read_log(a.input);
  const Selection x = select_fixes(a, d, want_q);
  const PositionNoise pn = position_noise(x.sel, a.confidence);

  io::make_dir(a.out);
  const auto& st = d.nmea;
  io::Json s;
  s["command"] = "gnss-static";
  s["input"] = a.input;
  s["nmea"] = {{"bytes", st.bytes_in},
               {"lines", st.lines},
               {"accepted", st.accepted},
               {"bad_checksum", st.bad_checksum},
               {"malformed", st.malformed},
               {"missing_checksum", st.missing_checksum},
               {"unknown", st.unknown},
               {"not_sentence", st.not_sentence},
               {"overlong", st.overlong},
               {"gga_incomplete", d.gga_incomplete},
               {"ggk_incomplete", d.ggk_incomplete},
               {"gga_without_geoid_separation", d.gga_no_geoid_sep},
               {"avr_invalid", d.avr_invalid}};
  s["position"] = position_json(a, x, pn, x.use_gga && d.gga_no_geoid_sep > 0, ref);
  const HeadingNoise h = heading_noise(x, a.confidence);
  s["heading"] = h.json;
  write_tables(a.out, x, pn, h);
  write_fragment(a, x, pn, h);
  write_config_used(a.out, "gnss-static",
                    {{"input", a.input, true},
                     {"drop_samples", std::to_string(a.drop_samples)},
                     {"drop_seconds", num(a.drop_seconds)},
                     {"quality", fix_quality_name(x.q_used), true},
                     {"reference", a.reference, true},
                     {"confidence", num(a.confidence)}});
  bool figs = false;
  if (a.figures)
    figs = run_figure_script("plot_gnss_static.py", {a.out, a.out + "/figures"});
  s["figures"] = figs;
  io::write_json(a.out + "/summary.json", s);
  std::printf("gnss-static: %zu %s fixes (%s), sigma N/E/U %.4f %.4f %.4f m", x.sel.size(),
              fix_quality_name(x.q_used), line_counts(st).c_str(), pn.sN.sd, pn.sE.sd, pn.sU.sd);
  if (h.hs)
    std::printf(", heading %.4f deg (%zu samples)", h.hs->sd_rad / kDeg, x.heads.size());
  std::printf(" -> %s\n", a.out.c_str());
  return 0;
}

Registrar reg("gnss-static", "Position and heading noise of a static GNSS log (thesis app. F)",
              [](CLI::App& sub) {
                auto a = std::make_shared<GnssStaticArgs>();
                sub.add_option("file", a->input,
                               "NMEA log (GGA or PTNL,GGK; HDT or PTNL,AVR), or a recording "
                               "folder with a gnss device")
                    ->required();
                sub.add_option("--out", a->out, "Output folder")->required();
                sub.add_option("--drop-samples", a->drop_samples,
                               "Drop the first N fixes and headings (settling; the thesis "
                               "dropped 1000)");
                sub.add_option("--drop-seconds", a->drop_seconds,
                               "Drop everything in the first S seconds of the log");
                sub.add_option("--quality", a->quality,
                               "Fix quality analysed: best (present), autonomous, dgps, "
                               "rtk_float, rtk_fixed")
                    ->capture_default_str();
                sub.add_option("--reference", a->reference,
                               "Known antenna position LAT_DEG,LON_DEG,H_M (ellipsoidal): "
                               "report the mean's offset from it");
                sub.add_option("--confidence", a->confidence, "Of the sigma intervals")
                    ->capture_default_str();
                sub.add_flag("!--no-figures", a->figures, "Do not run the matplotlib script");
                return [a] { return run(*a); };
              });

} // namespace
} // namespace asvnav::app::gnss_static_command
