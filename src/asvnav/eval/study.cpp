#include "asvnav/eval/study.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>

#include "asvnav/core/error.h"
#include "asvnav/core/types.h"
#include "asvnav/core/units.h"

namespace asvnav::eval {

namespace {
constexpr double kR2D = 180.0 / kPi;
} // namespace

const std::array<ChannelSpec, kStateChannels>& state_channels() {
  static const std::array<ChannelSpec, kStateChannels> c = {{
      {"x", "m", "m", 1.0},
      {"y", "m", "m", 1.0},
      {"z", "m", "m", 1.0},
      {"roll", "rad", "deg", kR2D},
      {"pitch", "rad", "deg", kR2D},
      {"yaw", "rad", "deg", kR2D},
      {"u", "m/s", "m/s", 1.0},
      {"v", "m/s", "m/s", 1.0},
      {"w", "m/s", "m/s", 1.0},
      {"p", "rad/s", "deg/s", kR2D},
      {"q", "rad/s", "deg/s", kR2D},
      {"r", "rad/s", "deg/s", kR2D},
      {"u_dot", "m/s^2", "m/s^2", 1.0},
      {"v_dot", "m/s^2", "m/s^2", 1.0},
      {"w_dot", "m/s^2", "m/s^2", 1.0},
      {"p_dot", "rad/s^2", "deg/s^2", kR2D},
      {"q_dot", "rad/s^2", "deg/s^2", kR2D},
      {"r_dot", "rad/s^2", "deg/s^2", kR2D},
      {"gyro_bias_x", "rad/s", "deg/h", kR2D * 3600.0},
      {"gyro_bias_y", "rad/s", "deg/h", kR2D * 3600.0},
      {"gyro_bias_z", "rad/s", "deg/h", kR2D * 3600.0},
      {"accel_bias_x", "m/s^2", "mg", 1000.0 / kGravity},
      {"accel_bias_y", "m/s^2", "mg", 1000.0 / kGravity},
      {"accel_bias_z", "m/s^2", "mg", 1000.0 / kGravity},
  }};
  return c;
}

const std::array<ChannelSpec, kCfChannels>& cf_channels() {
  static const std::array<ChannelSpec, kCfChannels> c = {{
      {"roll", "rad", "deg", kR2D},
      {"pitch", "rad", "deg", kR2D},
      {"yaw", "rad", "deg", kR2D},
  }};
  return c;
}

const std::array<ChannelSpec, kRawChannels>& raw_channels() {
  static const std::array<ChannelSpec, kRawChannels> c = {{
      {"x", "m", "m", 1.0},
      {"y", "m", "m", 1.0},
      {"roll", "rad", "deg", kR2D},
      {"pitch", "rad", "deg", kR2D},
      {"yaw", "rad", "deg", kR2D},
  }};
  return c;
}

const char* nees_block_name(int b) {
  static const char* n[] = {"position", "attitude", "velocity"};
  return (b >= 0 && b < kNeesBlocks) ? n[b] : "?";
}

const char* nis_channel_name(int c) {
  static const char* n[] = {"imu", "inclinometer", "gnss_position", "gnss_heading",
                            "gnss_velocity"};
  return (c >= 0 && c < kNisChannels) ? n[c] : "?";
}

void EstimatorRecord::allocate(std::size_t k) {
  err.assign(k * kStateChannels, kNaN);
  sigma.assign(k * kStateChannels, kNaN);
  cov_xy.assign(k, kNaN);
  for (auto& v : nees)
    v.assign(k, kNaN);
  for (auto& v : nis_sum)
    v.assign(k, 0.0);
  for (auto& v : nis_count)
    v.assign(k, 0);
}

void RunRecord::allocate(std::size_t k, std::size_t n_estimators) {
  epochs = k;
  estimators.resize(n_estimators);
  for (auto& e : estimators)
    e.allocate(k);
  cf_err.assign(k * kCfChannels, kNaN);
  raw_err.assign(k * kRawChannels, kNaN);
}

StudyAccumulator::EstimatorAccumulator::EstimatorAccumulator(std::size_t epochs, std::size_t runs)
    : ensemble(epochs, kStateChannels), pool(kStateChannels), var_pool(kStateChannels),
      cov_xy_sum(epochs, 0.0), cov_xy_n(epochs, 0) {
  for (auto* p : {&pool, &var_pool})
    for (auto& v : *p)
      v.reserve(epochs * runs);
  for (int b = 0; b < kNeesBlocks; ++b)
    nees.emplace_back(epochs, 3);
}

StudyAccumulator::StudyAccumulator(const StudyOptions& opt, std::size_t epochs, std::size_t runs,
                                   std::size_t first_run)
    : opt_(opt), epochs_(epochs), runs_(runs), first_run_(first_run), cf_(epochs, kCfChannels),
      raw_(epochs, kRawChannels) {
  const auto it = std::find(opt.estimators.begin(), opt.estimators.end(), opt.verdict_estimator);
  if (it == opt.estimators.end())
    throw DomainError("StudyAccumulator: the verdict estimator '" + opt.verdict_estimator +
                      "' is not one of the study's estimators");
  verdict_ = static_cast<std::size_t>(it - opt.estimators.begin());
  est_.reserve(opt.estimators.size());
  for (std::size_t e = 0; e < opt.estimators.size(); ++e)
    est_.emplace_back(epochs, runs);
  cf_pool_.assign(kCfChannels, {});
  raw_pool_.assign(kRawChannels, {});
  for (auto* pool : {&cf_pool_, &raw_pool_})
    for (auto& v : *pool)
      v.reserve(epochs * runs);
}

namespace {

// p95 of |v| and max |v| over the finite values (NaN if none).
std::pair<double, double> p95_max(std::vector<double> v) {
  std::vector<double> a;
  for (double x : v)
    if (std::isfinite(x))
      a.push_back(std::abs(x));
  if (a.empty())
    return {kNaN, kNaN};
  const double mx = *std::max_element(a.begin(), a.end());
  return {percentiles(std::move(a), {0.95})[0], mx};
}

// One estimator's columns of a run's row of runs.csv: errors of epochs t >= the convergence
// time, NEES fractions, the largest outage drift and re-convergence time (with outages).
void append_run_figures(std::vector<double>& row, const EstimatorRecord& r, const StudyOptions& opt,
                        std::size_t epochs, double conf, const std::vector<OutageResult>& outages) {
  std::size_t k0 = 0;
  while (k0 < epochs && static_cast<double>(k0) / opt.eval_rate_hz < opt.convergence_time_s - 1e-9)
    ++k0;
  std::vector<double> h, roll, pitch, yaw;
  for (std::size_t k = k0; k < epochs; ++k) {
    const double* e = &r.err[k * kStateChannels];
    h.push_back(std::hypot(e[ch::kX], e[ch::kY]));
    roll.push_back(e[ch::kRoll] * kR2D);
    pitch.push_back(e[ch::kPitch] * kR2D);
    yaw.push_back(e[ch::kYaw] * kR2D);
  }
  for (auto* v : {&h, &roll, &pitch, &yaw}) {
    const auto [p95, mx] = p95_max(*v);
    row.push_back(p95);
    row.push_back(mx);
  }
  for (int b = 0; b < kNeesBlocks; ++b) {
    const ChiSquareBounds cb = average_chi_square_bounds(1, 3, conf);
    std::size_t n = 0, in = 0;
    for (std::size_t k = k0; k < epochs && k < r.nees[b].size(); ++k) {
      const double x = r.nees[b][k];
      if (!std::isfinite(x))
        continue;
      ++n;
      in += (x >= cb.lo && x <= cb.hi) ? 1 : 0;
    }
    row.push_back(n ? static_cast<double>(in) / static_cast<double>(n) : kNaN);
  }
  if (!opt.gnss_outages.empty()) {
    double drift = kNaN, reconv = kNaN; // NaN: no outage within the run
    for (const OutageResult& o : outages) {
      if (std::isnan(o.drift_m))
        continue; // the outage lies beyond the run's epochs
      drift = std::isnan(drift) ? o.drift_m : std::max(drift, o.drift_m);
      const double r = std::isnan(o.reconvergence_s) ? kInf : o.reconvergence_s;
      reconv = std::isnan(reconv) ? r : std::max(reconv, r);
    }
    row.push_back(drift);
    row.push_back(reconv);
  }
}

// The columns of runs.csv: `run`, each estimator's columns of append_run_figures, prefixed by
// its name, then the truth draw.
std::vector<std::string> run_columns(const RunRecord& r, const StudyOptions& opt) {
  static const std::string kErrorColumns[] = {"horizontal_error_p95_m", "horizontal_error_max_m",
                                              "roll_error_p95_deg",     "roll_error_max_deg",
                                              "pitch_error_p95_deg",    "pitch_error_max_deg",
                                              "heading_error_p95_deg",  "heading_error_max_deg"};
  static const std::string kOutageColumns[] = {"outage_drift_max_m", "outage_reconvergence_max_s"};
  std::vector<std::string> c{std::string("run")};
  for (const std::string& name : opt.estimators) {
    for (const std::string& col : kErrorColumns)
      c.push_back(name + "_" + col);
    for (int b = 0; b < kNeesBlocks; ++b)
      c.push_back(name + "_nees_" + nees_block_name(b) + "_fraction_inside");
    if (!opt.gnss_outages.empty())
      for (const std::string& col : kOutageColumns)
        c.push_back(name + "_" + col);
  }
  for (const auto& [name, v] : r.truth_record)
    c.push_back("truth_" + name);
  return c;
}

} // namespace

std::vector<OutageResult> outage_results(const std::vector<double>& h, double rate_hz,
                                         const std::vector<sim::TimeWindow>& outages) {
  std::vector<OutageResult> out;
  const auto epoch_at_or_before = [&](double t) {
    return static_cast<std::ptrdiff_t>(std::floor(t * rate_hz + 1e-9));
  };
  const auto n = static_cast<std::ptrdiff_t>(h.size());
  for (const sim::TimeWindow& w : outages) {
    OutageResult o;
    // The last epoch strictly inside the outage: the error when the receiver comes back.
    const auto k_end = static_cast<std::ptrdiff_t>(std::ceil(w.end_s * rate_hz - 1e-9)) - 1;
    if (k_end < 0 || k_end >= n || static_cast<double>(k_end) / rate_hz < w.start_s) {
      out.push_back(o);
      continue;
    }
    o.drift_m = h[static_cast<std::size_t>(k_end)];
    // The level before the outage: p95 of the 30 s before its start.
    std::vector<double> before;
    for (std::ptrdiff_t k = std::max<std::ptrdiff_t>(0, epoch_at_or_before(w.start_s - 30.0));
         k < n && static_cast<double>(k) / rate_hz < w.start_s; ++k)
      if (std::isfinite(h[static_cast<std::size_t>(k)]))
        before.push_back(h[static_cast<std::size_t>(k)]);
    if (!before.empty()) {
      const double level = 2.0 * percentiles(std::move(before), {0.95})[0];
      for (std::ptrdiff_t k = k_end + 1; k < n; ++k)
        if (h[static_cast<std::size_t>(k)] <= level) {
          o.reconvergence_s = static_cast<double>(k) / rate_hz - w.end_s;
          break;
        }
    }
    out.push_back(o);
  }
  return out;
}

void StudyAccumulator::add_estimator(EstimatorAccumulator& a, const EstimatorRecord& r) {
  a.ensemble.add_run(r.err.data(), r.sigma.data());
  for (std::size_t k = 0; k < epochs_; ++k) {
    for (int c = 0; c < kStateChannels; ++c) {
      a.pool[c].push_back(r.err[k * kStateChannels + c]);
      const double s = r.sigma[k * kStateChannels + c];
      a.var_pool[c].push_back(s * s);
    }
    if (std::isfinite(r.cov_xy[k])) {
      a.cov_xy_sum[k] += r.cov_xy[k];
      ++a.cov_xy_n[k];
    }
    for (int b = 0; b < kNeesBlocks; ++b)
      if (k < r.nees[b].size() && std::isfinite(r.nees[b][k]))
        a.nees[b].add(k, r.nees[b][k]);
  }
  for (std::size_t c = 0; c < a.nis.size(); ++c)
    for (std::size_t k = 0; k < epochs_ && k < r.nis_sum[c].size(); ++k)
      a.nis[c].add_sum(k, r.nis_sum[c][k], r.nis_count[c][k]);
}

void StudyAccumulator::add(std::size_t index, RunRecord&& r) {
  if (index != first_run_ + added_)
    throw DomainError("StudyAccumulator: runs must be added in order");
  bool shape_ok = r.epochs == epochs_ && r.estimators.size() == est_.size() &&
                  r.cf_err.size() == epochs_ * kCfChannels &&
                  r.raw_err.size() == epochs_ * kRawChannels;
  for (const EstimatorRecord& e : r.estimators)
    shape_ok = shape_ok && e.err.size() == epochs_ * kStateChannels &&
               e.sigma.size() == epochs_ * kStateChannels && e.cov_xy.size() == epochs_;
  if (!shape_ok)
    throw DomainError("StudyAccumulator: run record has the wrong shape");
  if (added_ == 0)
    for (std::size_t e = 0; e < est_.size(); ++e) {
      for (int c = 0; c < kNisChannels; ++c)
        est_[e].nis.emplace_back(epochs_, r.nis_dim[c]);
      est_[e].has_nis = r.estimators[e].has_nis;
    }
  for (std::size_t e = 0; e < est_.size(); ++e)
    add_estimator(est_[e], r.estimators[e]);
  cf_.add_run(r.cf_err.data());
  raw_.add_run(r.raw_err.data());
  for (std::size_t k = 0; k < epochs_; ++k) {
    for (int c = 0; c < kCfChannels; ++c)
      cf_pool_[c].push_back(r.cf_err[k * kCfChannels + c]);
    for (int c = 0; c < kRawChannels; ++c)
      raw_pool_[c].push_back(r.raw_err[k * kRawChannels + c]);
  }
  {
    std::vector<double> row{static_cast<double>(index)};
    for (std::size_t e = 0; e < est_.size(); ++e) {
      const std::vector<double>& err = r.estimators[e].err;
      std::vector<double> h(epochs_);
      for (std::size_t k = 0; k < epochs_; ++k)
        h[k] = std::hypot(err[k * kStateChannels + ch::kX], err[k * kStateChannels + ch::kY]);
      const std::vector<OutageResult> outages =
          outage_results(h, opt_.eval_rate_hz, opt_.gnss_outages);
      est_[e].outages.insert(est_[e].outages.end(), outages.begin(), outages.end());
      append_run_figures(row, r.estimators[e], opt_, epochs_, opt_.consistency_confidence, outages);
    }
    for (const auto& [name, v] : r.truth_record)
      row.push_back(v);
    std::vector<std::string> cols = run_columns(r, opt_);
    if (added_ == 0)
      run_columns_ = std::move(cols);
    else if (cols != run_columns_)
      throw DomainError("StudyAccumulator: runs record different truth draws");
    run_rows_.push_back(std::move(row));
  }
  if (added_ == 0)
    residuals_ = std::move(r.residuals);
  timing_.simulation_s += r.timing.simulation_s;
  timing_.sensors_s += r.timing.sensors_s;
  timing_.decode_s += r.timing.decode_s;
  timing_.filter_s += r.timing.filter_s;
  timing_.evaluation_s += r.timing.evaluation_s;
  timing_.run_cpu_s += r.timing.run_cpu_s;
  for (const auto& [name, v] : r.counters) {
    auto it = std::find_if(counters_.begin(), counters_.end(),
                           [&](const auto& p) { return p.first == name; });
    if (it == counters_.end())
      counters_.emplace_back(name, v);
    else
      it->second += v;
  }
  ++added_;
}

namespace {

// Values of one pooled channel at epochs k >= k0, over all runs.
std::vector<double> after(const std::vector<double>& pool, std::size_t epochs, std::size_t k0) {
  std::vector<double> out;
  if (epochs == 0)
    return out;
  const std::size_t runs = pool.size() / epochs;
  out.reserve(runs * (epochs - std::min(k0, epochs)));
  for (std::size_t r = 0; r < runs; ++r)
    for (std::size_t k = k0; k < epochs; ++k)
      out.push_back(pool[r * epochs + k]);
  return out;
}

std::vector<double> hypot_of(const std::vector<double>& a, const std::vector<double>& b) {
  std::vector<double> h(a.size());
  for (std::size_t i = 0; i < a.size(); ++i)
    h[i] = std::hypot(a[i], b[i]); // NaN propagates
  return h;
}

std::vector<double> finite_abs(const std::vector<double>& v) {
  std::vector<double> out;
  out.reserve(v.size());
  for (double x : v)
    if (std::isfinite(x))
      out.push_back(std::abs(x));
  return out;
}

// p95 and p99 of |v| (NaN skipped); NaN if no value.
std::pair<double, double> p95_p99(const std::vector<double>& v) {
  auto a = finite_abs(v);
  if (a.empty())
    return {kNaN, kNaN};
  const auto q = percentiles(std::move(a), {0.95, 0.99});
  return {q[0], q[1]};
}

ThuTerms safe_thu(const SurveyGeometry& g, double r, double p, double h, double e) {
  if (!(std::isfinite(r) && std::isfinite(p) && std::isfinite(h) && std::isfinite(e))) {
    ThuTerms t;
    t.roll_m = t.pitch_m = t.heading_m = t.position_m = t.total_m = kNaN;
    return t;
  }
  try {
    return thu(g, r, p, h, e);
  } catch (const DomainError&) { // tilt error beyond the horizon: unbounded THU
    ThuTerms t;
    t.total_m = std::numeric_limits<double>::infinity();
    return t;
  }
}

ThuResult thu_of(const SurveyGeometry& g, const std::vector<double>& roll,
                 const std::vector<double>& pitch, const std::vector<double>& yaw,
                 const std::vector<double>& horiz) {
  ThuResult t;
  std::tie(t.roll_p95_rad, t.roll_p99_rad) = p95_p99(roll);
  std::tie(t.pitch_p95_rad, t.pitch_p99_rad) = p95_p99(pitch);
  std::tie(t.heading_p95_rad, t.heading_p99_rad) = p95_p99(yaw);
  std::tie(t.horizontal_p95_m, t.horizontal_p99_m) = p95_p99(horiz);
  t.thu95 = safe_thu(g, t.roll_p95_rad, t.pitch_p95_rad, t.heading_p95_rad, t.horizontal_p95_m);
  t.thu99 = safe_thu(g, t.roll_p99_rad, t.pitch_p99_rad, t.heading_p99_rad, t.horizontal_p99_m);
  t.iho_order = std::isfinite(t.thu95.total_m) ? iho_best_order(t.thu95.total_m, g.depth_m)
                                               : std::string("none");
  return t;
}

// THU95 at each epoch from the percentiles over runs at that epoch.
std::vector<double> thu95_per_epoch(const SurveyGeometry& g, const std::vector<double>& roll,
                                    const std::vector<double>& pitch,
                                    const std::vector<double>& yaw,
                                    const std::vector<double>& horiz, std::size_t epochs) {
  std::vector<double> out(epochs, kNaN);
  if (epochs == 0)
    return out;
  const std::size_t runs = roll.size() / epochs;
  std::vector<double> a, b, c, d;
  for (std::size_t k = 0; k < epochs; ++k) {
    a.clear(), b.clear(), c.clear(), d.clear();
    for (std::size_t r = 0; r < runs; ++r) {
      const std::size_t i = r * epochs + k;
      a.push_back(roll[i]), b.push_back(pitch[i]), c.push_back(yaw[i]), d.push_back(horiz[i]);
    }
    const auto ra = finite_abs(a), rb = finite_abs(b), rc = finite_abs(c), rd = finite_abs(d);
    if (ra.empty() || rb.empty() || rc.empty() || rd.empty())
      continue;
    out[k] = safe_thu(g, percentile(ra, 0.95), percentile(rb, 0.95), percentile(rc, 0.95),
                      percentile(rd, 0.95))
                 .total_m;
  }
  return out;
}

ChannelResult channel_result(const ChannelSpec& spec, const Ensemble& ens, int c,
                             const std::vector<double>& pool, const std::vector<double>* var_pool,
                             std::size_t epochs, std::size_t k0) {
  ChannelResult r{spec, {}, {}, {}, {}};
  r.summary = summarize_errors(after(pool, epochs, k0),
                               var_pool ? after(*var_pool, epochs, k0) : std::vector<double>{});
  r.mean.resize(epochs);
  r.stddev.resize(epochs);
  r.predicted_sigma.resize(epochs);
  for (std::size_t k = 0; k < epochs; ++k) {
    r.mean[k] = ens.count(k, c) ? ens.mean(k, c) : kNaN;
    r.stddev[k] = ens.count(k, c) > 1 ? ens.stddev(k, c) : kNaN;
    r.predicted_sigma[k] = ens.predicted_sigma(k, c);
  }
  return r;
}

ConsistencyResult consistency_result(const std::string& name, const ConsistencySeries& s,
                                     std::size_t k0, double conf) {
  ConsistencyResult r;
  r.name = name;
  r.dim = s.dim();
  const std::size_t K = s.epochs();
  r.mean.assign(K, kNaN);
  r.lo.assign(K, kNaN);
  r.hi.assign(K, kNaN);
  for (std::size_t k = 0; k < K; ++k) {
    if (!s.count(k))
      continue;
    r.mean[k] = s.mean(k);
    const auto b = s.bounds(k, conf);
    r.lo[k] = b.lo;
    r.hi[k] = b.hi;
  }
  r.fraction_inside = s.fraction_inside(k0, conf);
  r.overall_mean = s.overall_mean(k0);
  for (std::size_t k = k0; k < K; ++k)
    r.samples += s.count(k);
  if (r.samples)
    r.overall_bounds = average_chi_square_bounds(r.samples, r.dim, conf);
  return r;
}

} // namespace

EstimatorResult StudyAccumulator::estimator_result(const std::string& name,
                                                   const EstimatorAccumulator& a,
                                                   std::size_t k0) const {
  const auto& g = opt_.geometry;
  EstimatorResult E;
  E.name = name;
  for (int c = 0; c < kStateChannels; ++c)
    E.channels.push_back(
        channel_result(state_channels()[c], a.ensemble, c, a.pool[c], &a.var_pool[c], epochs_, k0));

  // Horizontal error magnitudes, all epochs (for the per-epoch THU) and after convergence.
  const auto h = hypot_of(a.pool[ch::kX], a.pool[ch::kY]);
  E.horizontal = summarize_errors(after(h, epochs_, k0), {});
  E.thu = thu_of(g, after(a.pool[ch::kRoll], epochs_, k0), after(a.pool[ch::kPitch], epochs_, k0),
                 after(a.pool[ch::kYaw], epochs_, k0), after(h, epochs_, k0));
  E.thu.thu95_per_epoch =
      thu95_per_epoch(g, a.pool[ch::kRoll], a.pool[ch::kPitch], a.pool[ch::kYaw], h, epochs_);

  // THU per epoch from the estimator's covariance, with the variances averaged over runs.
  E.cov_thu95.assign(epochs_, kNaN);
  E.cov_thu99.assign(epochs_, kNaN);
  for (std::size_t k = 0; k < epochs_; ++k) {
    auto var = [&](int c) {
      const double s = a.ensemble.predicted_sigma(k, c);
      return s * s;
    };
    const double vr = var(ch::kRoll), vp = var(ch::kPitch), vy = var(ch::kYaw);
    const double vx = var(ch::kX), vyy = var(ch::kY);
    const double cxy = a.cov_xy_n[k] ? a.cov_xy_sum[k] / double(a.cov_xy_n[k]) : 0.0;
    if (!std::isfinite(vr + vp + vy + vx + vyy))
      continue;
    try {
      E.cov_thu95[k] = thu_from_covariance(g, vr, vp, vy, vx, vyy, cxy, 0.95).total_m;
      E.cov_thu99[k] = thu_from_covariance(g, vr, vp, vy, vx, vyy, cxy, 0.99).total_m;
    } catch (const DomainError&) {
      E.cov_thu95[k] = E.cov_thu99[k] = std::numeric_limits<double>::infinity();
    }
  }

  const double conf = opt_.consistency_confidence;
  double frac_min = kInf;
  int frac_n = 0;
  for (int b = 0; b < kNeesBlocks; ++b) {
    E.nees.push_back(consistency_result(nees_block_name(b), a.nees[b], k0, conf));
    if (std::isfinite(E.nees.back().fraction_inside)) {
      frac_min = std::min(frac_min, E.nees.back().fraction_inside);
      ++frac_n;
    }
  }
  E.nees_fraction_inside = frac_n ? frac_min : kNaN;
  if (a.has_nis) // not of an estimator without innovations of its own (the smoother)
    for (std::size_t c = 0; c < a.nis.size(); ++c)
      E.nis.push_back(consistency_result(nis_channel_name(int(c)), a.nis[c], k0, conf));

  // A finite position and orientation at every epoch after convergence in every run.
  std::size_t have = 0, total = 0;
  for (std::size_t i = 0; i < a.pool[0].size(); ++i) {
    if (i % epochs_ < k0)
      continue;
    ++total;
    bool ok = true;
    for (int c = 0; c < 6; ++c)
      ok = ok && std::isfinite(a.pool[c][i]);
    have += ok;
  }
  E.estimated_fraction = total ? double(have) / double(total) : 0.0;

  // GNSS outages: the drift at their end and the re-convergence time, over runs and outages.
  std::vector<double> drift, reconv;
  for (const OutageResult& o : a.outages) {
    if (std::isfinite(o.drift_m))
      drift.push_back(o.drift_m);
    reconv.push_back(std::isnan(o.reconvergence_s) ? kInf : o.reconvergence_s);
  }
  if (!drift.empty()) {
    E.outage_drift_max_m = *std::max_element(drift.begin(), drift.end());
    E.outage_drift_p95_m = percentiles(std::move(drift), {0.95})[0];
  }
  if (!reconv.empty())
    E.outage_reconvergence_p95_s = percentiles(std::move(reconv), {0.95})[0];
  return E;
}

StudyResult StudyAccumulator::finish() const {
  StudyResult R;
  R.runs = added_;
  R.epochs = epochs_;
  R.eval_rate_hz = opt_.eval_rate_hz;
  R.convergence_time_s = opt_.convergence_time_s;
  R.geometry = opt_.geometry;
  R.t_s.resize(epochs_);
  for (std::size_t k = 0; k < epochs_; ++k)
    R.t_s[k] = static_cast<double>(k) / opt_.eval_rate_hz;
  R.run_columns = run_columns_;
  R.run_rows = run_rows_;
  std::size_t k0 = 0;
  while (k0 < epochs_ && R.t_s[k0] < opt_.convergence_time_s - 1e-9)
    ++k0;
  const auto& g = opt_.geometry;

  for (std::size_t e = 0; e < est_.size(); ++e)
    R.estimators.push_back(estimator_result(opt_.estimators[e], est_[e], k0));
  for (int c = 0; c < kCfChannels; ++c)
    R.cf.push_back(channel_result(cf_channels()[c], cf_, c, cf_pool_[c], nullptr, epochs_, k0));
  for (int c = 0; c < kRawChannels; ++c)
    R.raw.push_back(channel_result(raw_channels()[c], raw_, c, raw_pool_[c], nullptr, epochs_, k0));

  const auto raw_h = hypot_of(raw_pool_[ch::kRawX], raw_pool_[ch::kRawY]);
  R.raw_horizontal = summarize_errors(after(raw_h, epochs_, k0), {});
  // The complementary filter estimates attitude only; its THU uses the raw GNSS position.
  R.cf_horizontal = R.raw_horizontal;
  R.cf_thu = thu_of(g, after(cf_pool_[ch::kCfRoll], epochs_, k0),
                    after(cf_pool_[ch::kCfPitch], epochs_, k0),
                    after(cf_pool_[ch::kCfYaw], epochs_, k0), after(raw_h, epochs_, k0));
  R.raw_thu = thu_of(g, after(raw_pool_[ch::kRawRoll], epochs_, k0),
                     after(raw_pool_[ch::kRawPitch], epochs_, k0),
                     after(raw_pool_[ch::kRawYaw], epochs_, k0), after(raw_h, epochs_, k0));
  R.cf_thu.thu95_per_epoch = thu95_per_epoch(g, cf_pool_[ch::kCfRoll], cf_pool_[ch::kCfPitch],
                                             cf_pool_[ch::kCfYaw], raw_h, epochs_);
  R.raw_thu.thu95_per_epoch = thu95_per_epoch(g, raw_pool_[ch::kRawRoll], raw_pool_[ch::kRawPitch],
                                              raw_pool_[ch::kRawYaw], raw_h, epochs_);
  R.outages = est_.empty() ? 0 : est_[0].outages.size();

  // Requirements A-D from the verdict estimator.
  R.verdict = verdict_;
  const EstimatorResult& V = R.estimators[verdict_];
  RequirementInputs in;
  in.estimated_fraction = V.estimated_fraction;
  in.thu95_m = V.thu.thu95.total_m;
  in.roll_error_p95_deg = rad2deg(V.thu.roll_p95_rad);
  in.pitch_error_p95_deg = rad2deg(V.thu.pitch_p95_rad);
  in.heading_error_p95_deg = rad2deg(V.thu.heading_p95_rad);
  R.requirements = check_requirements(in, opt_.limits);
  R.all_pass = std::all_of(R.requirements.begin(), R.requirements.end(),
                           [](const RequirementCheck& c) { return c.pass; });

  R.residuals = residuals_;
  R.timing = timing_;
  R.counters = counters_;
  (void)runs_;
  return R;
}

} // namespace asvnav::eval
