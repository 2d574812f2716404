// `asvnav gnss-static FILE`: position and heading noise of a GNSS receiver standing still
// (thesis app. F, "Measurement Journal: GPS", eq. F.3-F.16). The mean position and the
// north/east/up deviation of every fix from it come from GeographicLib (geo::LocalNed, the
// exact tangent plane at the mean, not the haversine/bearing of eq. F.3-F.10); the statistics
// (per-axis variance with chi-square intervals, circular heading mean and variance) are
// analysis/static_noise. The sigmas are written in the config/sensors/mb-two.yaml format.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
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
#include "command.h"

namespace asvnav::app {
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

struct Fix {
  std::optional<double> t_s; // unwrapped UTC seconds
  geo::GeodeticPoint p;
  FixQuality q;
};
struct HeadingSample {
  std::optional<double> t_s;
  double deg;
};

// Everything decoded from the log, per source sentence.
struct Decoded {
  std::vector<Fix> gga, ggk;
  std::vector<HeadingSample> hdt, avr;
  std::uint64_t avr_invalid = 0;
  std::uint64_t gga_incomplete = 0; // no lat/lon/alt/quality
  std::uint64_t ggk_incomplete = 0;
  std::uint64_t gga_no_geoid_sep = 0;
  pr::NmeaStats nmea;
};

// UTC time of day -> continuous seconds (a jump back by more than 12 h is midnight).
struct UtcUnwrap {
  std::optional<double> last;
  double day_offset = 0.0;
  double operator()(double tod) {
    if (last && tod + day_offset < *last - 43200.0)
      day_offset += 86400.0;
    last = tod + day_offset;
    return *last;
  }
};

Decoded decode(const std::string& input) {
  Decoded d;
  pr::NmeaDecoder dec;
  UtcUnwrap unwrap;
  std::optional<double> t_last; // time of the last timed sentence (for HDT)
  auto on_time = [&](const std::optional<double>& tod) {
    if (tod && std::isfinite(*tod))
      t_last = unwrap(*tod);
    return tod ? t_last : std::optional<double>{};
  };
  auto sink = [&](const pr::NmeaRecord& r) {
    if (const auto* g = std::get_if<pr::Gga>(&r.sentence)) {
      const auto t = on_time(g->time_utc_s);
      if (!g->lat_deg || !g->lon_deg || !g->alt_msl_m || !g->quality) {
        ++d.gga_incomplete;
        return;
      }
      if (!g->geoid_sep_m)
        ++d.gga_no_geoid_sep;
      d.gga.push_back({t,
                       {*g->lat_deg, *g->lon_deg, *g->alt_msl_m + g->geoid_sep_m.value_or(0.0)},
                       pr::fix_quality_from_gga(*g->quality)});
    } else if (const auto* k = std::get_if<pr::PtnlGgk>(&r.sentence)) {
      const auto t = on_time(k->time_utc_s);
      if (!k->lat_deg || !k->lon_deg || !k->height_ellipsoid_m || !k->quality) {
        ++d.ggk_incomplete;
        return;
      }
      d.ggk.push_back({t,
                       {*k->lat_deg, *k->lon_deg, *k->height_ellipsoid_m},
                       pr::fix_quality_from_trimble_ggk(*k->quality)});
    } else if (const auto* h = std::get_if<pr::Hdt>(&r.sentence)) {
      if (h->heading_deg)
        d.hdt.push_back({t_last, *h->heading_deg});
    } else if (const auto* a = std::get_if<pr::PtnlAvr>(&r.sentence)) {
      const auto t = on_time(a->time_utc_s);
      if (!a->yaw_deg)
        return;
      if (a->quality && pr::fix_quality_from_trimble_avr(*a->quality) == FixQuality::kNone) {
        ++d.avr_invalid;
        return;
      }
      d.avr.push_back({t, *a->yaw_deg});
    } else if (const auto* x = std::get_if<pr::Rmc>(&r.sentence)) {
      on_time(x->time_utc_s);
    } else if (const auto* z = std::get_if<pr::Zda>(&r.sentence)) {
      on_time(z->time_utc_s);
    } else if (const auto* s = std::get_if<pr::Gst>(&r.sentence)) {
      on_time(s->time_utc_s);
    }
  };
  const std::filesystem::path p(input);
  if (!std::filesystem::exists(p))
    throw FileError("'" + input + "' does not exist");
  if (std::filesystem::is_directory(p)) {
    io::RecordingReader rec(input);
    const int dev = rec.find_device("gnss");
    if (dev < 0)
      throw FileError("recording '" + input + "' has no gnss device");
    io::RecordingChunk c;
    while (rec.next(static_cast<std::size_t>(dev), c))
      dec.feed(c.bytes, c.t_ns, sink);
  } else {
    std::ifstream f(input, std::ios::binary);
    if (!f)
      throw FileError("cannot read '" + input + "'");
    std::vector<std::uint8_t> buf(1 << 16);
    while (f) {
      f.read(reinterpret_cast<char*>(buf.data()), static_cast<std::streamsize>(buf.size()));
      const auto got = static_cast<std::size_t>(f.gcount());
      if (got == 0)
        break;
      dec.feed(std::span<const std::uint8_t>(buf.data(), got), 0, sink);
    }
  }
  dec.flush(sink);
  d.nmea = dec.stats();
  return d;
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
  Decoded d = decode(a.input);

  const bool use_gga = !d.gga.empty();
  std::vector<Fix>& fixes = use_gga ? d.gga : d.ggk;
  const bool use_hdt = !d.hdt.empty();
  std::vector<HeadingSample>& heads = use_hdt ? d.hdt : d.avr;
  const auto& st = d.nmea;
  auto rejected = [&] {
    return std::to_string(st.lines) + " lines: " + std::to_string(st.accepted) + " accepted, " +
           std::to_string(st.bad_checksum) + " bad checksum, " + std::to_string(st.malformed) +
           " malformed, " +
           std::to_string(st.not_sentence + st.unknown + st.missing_checksum + st.overlong) +
           " other";
  };
  if (fixes.empty())
    throw Error(a.input + ": no position fix (GGA or PTNL,GGK with position) in " + rejected());

  // Start of the log: the first timed fix or heading.
  std::optional<double> t0;
  for (const auto& f : fixes)
    if (f.t_s && (!t0 || *f.t_s < *t0))
      t0 = f.t_s;
  for (const auto& h : heads)
    if (h.t_s && (!t0 || *h.t_s < *t0))
      t0 = h.t_s;
  if (a.drop_seconds > 0.0 && !t0)
    throw UsageError("--drop-seconds: the log has no UTC times");
  const std::size_t n_fix_all = fixes.size(), n_head_all = heads.size();
  const std::size_t dropped_fixes = drop_settling(fixes, a.drop_samples, a.drop_seconds, t0);
  const std::size_t dropped_heads = drop_settling(heads, a.drop_samples, a.drop_seconds, t0);
  if (fixes.empty())
    throw UsageError("dropping the settling period (--drop-samples " +
                     std::to_string(a.drop_samples) + ", --drop-seconds " + num(a.drop_seconds) +
                     ") removes all " + std::to_string(n_fix_all) + " position fixes");

  // Fix qualities after the settling period; one quality is analysed (the sigmas are per fix
  // type in mb-two.yaml): --quality, or the best one present.
  std::array<std::size_t, kFixQualityCount> qcount{};
  for (const auto& f : fixes)
    ++qcount[static_cast<int>(f.q)];
  FixQuality q_used = FixQuality::kNone;
  if (want_q) {
    q_used = *want_q;
  } else {
    for (auto q : kUsable)
      if (qcount[static_cast<int>(q)] > 0)
        q_used = q;
    if (q_used == FixQuality::kNone)
      throw Error(a.input + ": no fix of quality autonomous, dgps, rtk_float or rtk_fixed among " +
                  std::to_string(fixes.size()) + " fixes");
  }
  std::vector<Fix> sel;
  for (const auto& f : fixes)
    if (f.q == q_used)
      sel.push_back(f);
  if (sel.size() < 2)
    throw Error(a.input + ": " + std::to_string(sel.size()) + " fix(es) of quality " +
                fix_quality_name(q_used) + " after the settling period; need at least 2");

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
  const geo::GeodeticPoint mean = ref0.to_geodetic(Vector3d(
      static_cast<double>(sn / nn), static_cast<double>(se / nn), static_cast<double>(sd / nn)));
  const geo::LocalNed at_mean(mean);
  std::vector<double> north, east, up;
  north.reserve(sel.size());
  for (const auto& f : sel) {
    const Vector3d p = at_mean.to_ned(f.p);
    north.push_back(p.x());
    east.push_back(p.y());
    up.push_back(-p.z());
  }
  const auto sN = analysis::axis_stats(north, a.confidence);
  const auto sE = analysis::axis_stats(east, a.confidence);
  const auto sU = analysis::axis_stats(up, a.confidence);

  io::make_dir(a.out);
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
  io::Json qc = io::Json::object();
  for (std::size_t i = 0; i < kFixQualityCount; ++i)
    if (qcount[i] > 0)
      qc[fix_quality_name(static_cast<FixQuality>(i))] = qcount[i];
  auto mean_se = [&](const std::vector<double>& x) -> io::Json {
    const auto bm = batch_mean(x);
    if (!bm)
      return nullptr;
    return bm->stderr;
  };
  io::Json pos;
  pos["sentence"] = use_gga ? "GGA" : "PTNL,GGK";
  pos["fixes_in_log"] = n_fix_all;
  pos["dropped"] = dropped_fixes;
  pos["quality_counts"] = qc;
  pos["quality_used"] = fix_quality_name(q_used);
  pos["n"] = sel.size();
  pos["mean_lat_deg"] = mean.lat_deg;
  pos["mean_lon_deg"] = mean.lon_deg;
  pos["mean_h_m"] = mean.h_m;
  pos["height"] = use_gga && d.gga_no_geoid_sep > 0 ? "msl (some GGA lack the geoid separation)"
                                                    : "ellipsoidal";
  pos["north"] = axis_json(sN);
  pos["east"] = axis_json(sE);
  pos["up"] = axis_json(sU);
  // Standard error of the mean position: iid and batch means.
  pos["mean_stderr_iid_m"] = {
      {"north", sN.stderr_iid}, {"east", sE.stderr_iid}, {"up", sU.stderr_iid}};
  pos["mean_stderr_batch_m"] = {
      {"north", mean_se(north)}, {"east", mean_se(east)}, {"up", mean_se(up)}};
  double h2 = 0.0, hmax = 0.0;
  for (std::size_t i = 0; i < north.size(); ++i) {
    const double r2 = north[i] * north[i] + east[i] * east[i];
    h2 += r2;
    hmax = std::max(hmax, std::sqrt(r2));
  }
  pos["horizontal_rms_m"] = std::sqrt(h2 / static_cast<double>(north.size()));
  pos["horizontal_max_m"] = hmax;
  if (ref) {
    const Vector3d o = geo::LocalNed(*ref).to_ned(mean);
    pos["reference"] = {{"lat_deg", ref->lat_deg}, {"lon_deg", ref->lon_deg}, {"h_m", ref->h_m}};
    pos["mean_minus_reference_m"] = {{"north", o.x()},
                                     {"east", o.y()},
                                     {"up", -o.z()},
                                     {"horizontal", std::hypot(o.x(), o.y())}};
  }
  pos["confidence"] = a.confidence;
  s["position"] = pos;

  // Heading.
  std::optional<analysis::CircularStats> hs;
  std::vector<double> hdev_deg;
  io::Json hj;
  hj["sentence"] = heads.empty() ? "none" : (use_hdt ? "HDT" : "PTNL,AVR");
  hj["samples_in_log"] = n_head_all;
  hj["dropped"] = dropped_heads;
  if (heads.size() >= 2) {
    std::vector<double> rad;
    for (const auto& h : heads)
      rad.push_back(h.deg * kDeg);
    hs = analysis::circular_stats(rad, a.confidence);
    for (double v : analysis::wrapped_deviations(rad, hs->mean_rad))
      hdev_deg.push_back(v / kDeg);
    hj["n"] = heads.size();
    hj["mean_deg"] = hs->mean_rad / kDeg;
    hj["sd_deg"] = hs->sd_rad / kDeg;
    hj["sd_rad"] = hs->sd_rad;
    hj["variance_rad2"] = hs->sd_rad * hs->sd_rad;
    hj["sd_lo_deg"] = hs->sd_lo_rad / kDeg;
    hj["sd_hi_deg"] = hs->sd_hi_rad / kDeg;
    hj["resultant_length"] = hs->resultant_length;
    hj["circular_variance"] = hs->circular_variance;
    hj["circular_sd_deg"] = hs->circular_sd_rad / kDeg;
    hj["max_abs_deviation_deg"] = hs->max_abs_deviation_rad / kDeg;
    const auto bm = batch_mean(hdev_deg);
    hj["mean_stderr_iid_deg"] = hs->sd_rad / kDeg / std::sqrt(static_cast<double>(heads.size()));
    hj["mean_stderr_batch_deg"] = bm ? io::Json(bm->stderr) : io::Json(nullptr);
  } else {
    hj["n"] = heads.size();
    if (n_head_all > 0)
      std::fprintf(stderr, "asvnav: warning: fewer than 2 heading samples after the settling "
                           "period; heading not analysed\n");
  }
  s["heading"] = hj;

  // deviations.csv, heading.csv, histograms.csv.
  {
    std::ostringstream o;
    o << "t_s,north_m,east_m,up_m\n";
    char buf[160];
    for (std::size_t i = 0; i < sel.size(); ++i) {
      std::string t = sel[i].t_s && t0 ? num(*sel[i].t_s - *t0) : "";
      std::snprintf(buf, sizeof buf, ",%.6f,%.6f,%.6f\n", north[i], east[i], up[i]);
      o << t << buf;
    }
    io::write_text(a.out + "/deviations.csv", o.str());
  }
  if (hs) {
    std::ostringstream o;
    o << "t_s,heading_deg,deviation_deg\n";
    char buf[160];
    for (std::size_t i = 0; i < heads.size(); ++i) {
      std::string t = heads[i].t_s && t0 ? num(*heads[i].t_s - *t0) : "";
      std::snprintf(buf, sizeof buf, ",%.6f,%.6f\n", heads[i].deg, hdev_deg[i]);
      o << t << buf;
    }
    io::write_text(a.out + "/heading.csv", o.str());
  }
  {
    std::ostringstream o;
    o << "series,bin_lo,bin_hi,count,normal_count\n";
    auto put = [&](const char* name, const std::vector<double>& x) {
      const auto h = analysis::histogram(x);
      char buf[200];
      for (std::size_t b = 0; b < h.count.size(); ++b) {
        std::snprintf(buf, sizeof buf, "%s,%.9g,%.9g,%zu,%.9g\n", name, h.lo[b], h.hi[b],
                      h.count[b], h.normal_count[b]);
        o << buf;
      }
    };
    put("north_m", north);
    put("east_m", east);
    put("up_m", up);
    if (hs)
      put("heading_deviation_deg", hdev_deg);
    io::write_text(a.out + "/histograms.csv", o.str());
  }

  // mb-two.yaml fragment: the keys of config/sensors/mb-two.yaml (io/sensor_config.cpp).
  // The file's down sigma is the up sigma. A zero sigma (constant, quantised data) is written
  // as 1e-6 m / deg so the loader's (0, ...) range accepts the fragment.
  {
    auto pos_sigma = [](double v) { return yaml_num(std::max(v, 1e-6)); };
    std::ostringstream y;
    y << "# asvnav gnss-static " << a.input << " (thesis app. F): " << sel.size() << " "
      << fix_quality_name(q_used) << " fixes";
    if (dropped_fixes > 0)
      y << " after dropping " << dropped_fixes;
    y << "\n# Paste into config/sensors/mb-two.yaml (one-sigma north, east, down in metres).\n";
    y << "fix_sigma_m:\n  " << fix_quality_name(q_used) << ": [" << pos_sigma(sN.sd) << ", "
      << pos_sigma(sE.sd) << ", " << pos_sigma(sU.sd) << "]\n";
    if (hs)
      y << "heading_sigma_deg: " << yaml_num(std::max(hs->sd_rad / kDeg, 1e-6)) << "  # "
        << heads.size() << " " << (use_hdt ? "HDT" : "PTNL,AVR") << " samples\n";
    io::write_text(a.out + "/mb-two.yaml", y.str());
  }
  write_config_used(a.out, "gnss-static",
                    {{"input", a.input, true},
                     {"drop_samples", std::to_string(a.drop_samples)},
                     {"drop_seconds", num(a.drop_seconds)},
                     {"quality", fix_quality_name(q_used), true},
                     {"reference", a.reference, true},
                     {"confidence", num(a.confidence)}});
  bool figs = false;
  if (a.figures)
    figs = run_figure_script("plot_gnss_static.py", {a.out, a.out + "/figures"});
  s["figures"] = figs;
  io::write_json(a.out + "/summary.json", s);
  std::printf("gnss-static: %zu %s fixes (%s), sigma N/E/U %.4f %.4f %.4f m", sel.size(),
              fix_quality_name(q_used), rejected().c_str(), sN.sd, sE.sd, sU.sd);
  if (hs)
    std::printf(", heading %.4f deg (%zu samples)", hs->sd_rad / kDeg, heads.size());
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
} // namespace asvnav::app
