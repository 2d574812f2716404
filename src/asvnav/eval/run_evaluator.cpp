#include "asvnav/eval/run_evaluator.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>

#include "asvnav/core/rotation.h"
#include "asvnav/core/types.h"

namespace asvnav::eval {

namespace {
constexpr TimeNs kMaxInterpGapNs = 1'000'000'000; // wider gaps: hold the older sample

// Linear interpolation of sorted samples at t; NaN before the first sample, the last value
// after the last sample or across a gap longer than kMaxInterpGapNs. `angle`: interpolate
// the wrapped difference.
template <class Get>
double interp(const std::vector<TimeNs>& ts, TimeNs t, Get get, bool angle = false) {
  if (ts.empty() || t < ts.front())
    return kNaN;
  auto it = std::upper_bound(ts.begin(), ts.end(), t);
  const std::size_t i = static_cast<std::size_t>(it - ts.begin()) - 1; // ts[i] <= t
  if (i + 1 >= ts.size() || ts[i + 1] - ts[i] > kMaxInterpGapNs || ts[i] == t)
    return get(i);
  const double a = double(t - ts[i]) / double(ts[i + 1] - ts[i]);
  const double v0 = get(i), v1 = get(i + 1);
  const double d = angle ? core::wrap_angle(v1 - v0) : v1 - v0;
  return v0 + a * d;
}

// The truth at t (a.t_ns <= t <= b.t_ns, a before b) by linear interpolation, the yaw's
// wrapped difference.
Eigen::Matrix<double, 24, 1> interpolate_truth(const TruthPoint& a, const TruthPoint& b, TimeNs t) {
  const double f = double(t - a.t_ns) / double(b.t_ns - a.t_ns);
  Eigen::Matrix<double, 24, 1> x = a.x + f * (b.x - a.x);
  x(5) = a.x(5) + f * core::wrap_angle(b.x(5) - a.x(5));
  return x;
}

double nees_of(const Vector3d& e, const Matrix3d& P, const Vector3d& sigma) {
  Matrix3d M = P;
  if (!M.allFinite())
    M = sigma.array().square().matrix().asDiagonal();
  if (!M.allFinite() || !e.allFinite())
    return kNaN;
  Eigen::LLT<Matrix3d> llt(M);
  if (llt.info() != Eigen::Success)
    return kNaN;
  return e.dot(llt.solve(e));
}
} // namespace

RunEvaluator::RunEvaluator(std::size_t epochs, double rate_hz, const Vector3d& gnss_lever_b,
                           std::size_t estimators)
    : epochs_(epochs), rate_hz_(rate_hz), lever_b_(gnss_lever_b), est_(estimators) {
  rec_.allocate(epochs, estimators);
  win_begin_.assign(epochs, 0);
  win_end_.assign(epochs, 0);
  for (auto& track : est_) {
    track.at.resize(epochs);
    for (auto& e : track.at)
      e.t_ns = -1;
  }
  cf_at_.resize(epochs);
  for (auto& c : cf_at_)
    c.t_ns = -1;
}

TimeNs RunEvaluator::epoch_time(std::size_t k) const {
  return s_to_ns(static_cast<double>(k) / rate_hz_);
}

void RunEvaluator::add_truth(const TruthPoint& t) {
  if (t.t_ns < 0 || t.t_ns <= last_truth_t_)
    return;
  last_truth_t_ = t.t_ns;
  // First epoch at or after t.
  auto k = static_cast<std::size_t>(std::ceil(ns_to_s(t.t_ns) * rate_hz_ - 1e-9));
  while (k > 0 && epoch_time(k - 1) >= t.t_ns)
    --k;
  while (k < epochs_ && epoch_time(k) < t.t_ns)
    ++k;
  if (k >= epochs_)
    return;
  if (epoch_time(k) - t.t_ns <= kWindowNs) {
    if (truth_.empty()) // about 21 samples per window at 2 kHz
      truth_.reserve(epochs_ * 24);
    if (win_end_[k] == win_begin_[k])
      win_begin_[k] = static_cast<std::uint32_t>(truth_.size());
    truth_.push_back(t);
    win_end_[k] = static_cast<std::uint32_t>(truth_.size());
  }
}

bool RunEvaluator::truth_at(std::size_t k, TimeNs t, Eigen::Matrix<double, 24, 1>& x) const {
  if (win_end_[k] == win_begin_[k])
    return false;
  const TruthPoint* w0 = truth_.data() + win_begin_[k];
  const TruthPoint* w1 = truth_.data() + win_end_[k];
  if (t < w0->t_ns || t > (w1 - 1)->t_ns)
    return false;
  const TruthPoint* it =
      std::lower_bound(w0, w1, t, [](const TruthPoint& p, TimeNs tt) { return p.t_ns < tt; });
  if (it->t_ns == t || it == w0) {
    x = it->x;
    return true;
  }
  x = interpolate_truth(*(it - 1), *it, t);
  return true;
}

void TruthHistory::add(const TruthPoint& p) {
  if (!kept_.empty() && p.t_ns <= kept_.back().t_ns)
    return;
  kept_.push_back(p);
  while (kept_.front().t_ns < p.t_ns - span_ns_)
    kept_.pop_front();
}

bool TruthHistory::at(TimeNs t, Eigen::Matrix<double, 24, 1>& x) const {
  if (kept_.empty() || t < kept_.front().t_ns || t > kept_.back().t_ns)
    return false;
  const auto it = std::lower_bound(kept_.begin(), kept_.end(), t,
                                   [](const TruthPoint& p, TimeNs tt) { return p.t_ns < tt; });
  if (it->t_ns == t) {
    x = it->x;
    return true;
  }
  x = interpolate_truth(*(it - 1), *it, t);
  return true;
}

void RunEvaluator::add_nis(std::size_t index, TimeNs t,
                           const std::array<double, kNisChannels>& nis) {
  // Bin (t_{k-1}, t_k]: the last update of each sensor in the bin, one sample per run and
  // epoch, so that the N-run mean at an epoch is chi-square(N d) / N (Bar-Shalom et al. 2001,
  // 5.4.2). Pooling the 20 IMU updates of a bin would treat them as independent, which
  // correlated innovations are not (docs/evaluation.md).
  auto k = static_cast<std::size_t>(std::max(0.0, std::ceil(ns_to_s(t) * rate_hz_ - 1e-9)));
  if (k >= epochs_)
    return;
  EstimatorRecord& r = rec_.estimators.at(index);
  for (int c = 0; c < kNisChannels; ++c)
    if (std::isfinite(nis[c])) {
      r.nis_sum[c][k] = nis[c];
      r.nis_count[c][k] = 1;
    }
}

void RunEvaluator::advance_track(EstimateTrack& track, TimeNs t) {
  while (track.k < epochs_ && epoch_time(track.k) < t) {
    if (track.have) {
      track.at[track.k] = track.last;
      if (track.given_truth)
        track.truth_at[track.k] = track.last_truth;
    }
    ++track.k;
  }
}

void RunEvaluator::add_estimate(std::size_t index, const EstimatePoint& e) {
  EstimateTrack& track = est_.at(index);
  advance_track(track, e.t_ns);
  track.last = e;
  track.have = true;
  add_nis(index, e.t_ns, e.nis);
}

void RunEvaluator::add_estimate(std::size_t index, const EstimatePoint& e,
                                const Eigen::Matrix<double, 24, 1>& truth) {
  EstimateTrack& track = est_.at(index);
  if (!track.given_truth) {
    track.given_truth = true;
    track.truth_at.assign(epochs_, Eigen::Matrix<double, 24, 1>::Zero());
  }
  add_estimate(index, e);
  track.last_truth = truth;
}

void RunEvaluator::add_cf(const AttitudePoint& a) {
  while (cf_k_ < epochs_ && epoch_time(cf_k_) < a.t_ns) {
    if (have_cf_)
      cf_at_[cf_k_] = last_cf_;
    ++cf_k_;
  }
  last_cf_ = a;
  have_cf_ = true;
}

void RunEvaluator::add_raw_position(TimeNs t, const Vector3d& p) {
  pos_t_.push_back(t);
  pos_.push_back(p);
}
void RunEvaluator::add_raw_heading(TimeNs t, double h) {
  head_t_.push_back(t);
  head_.push_back(h);
}
void RunEvaluator::add_raw_inclinometer(TimeNs t, double r, double p) {
  if (incl_t_.empty()) { // capacity for a 200 Hz inclinometer over the evaluated span
    const auto n = static_cast<std::size_t>(static_cast<double>(epochs_) / rate_hz_ * 200.0) + 16;
    incl_t_.reserve(n);
    incl_.reserve(n);
  }
  incl_t_.push_back(t);
  incl_.emplace_back(r, p);
}

RunRecord RunEvaluator::finish() {
  // Epochs after the last output: the last output is the live one.
  for (auto& track : est_)
    for (; track.k < epochs_; ++track.k)
      if (track.have && track.last.t_ns <= epoch_time(track.k)) {
        track.at[track.k] = track.last;
        if (track.given_truth)
          track.truth_at[track.k] = track.last_truth;
      }
  for (; cf_k_ < epochs_; ++cf_k_)
    if (have_cf_ && last_cf_.t_ns <= epoch_time(cf_k_))
      cf_at_[cf_k_] = last_cf_;

  // Raw inputs are sorted by construction per stream; guard against out-of-order samples.
  auto sort_by_time = [](std::vector<TimeNs>& t, auto& v) {
    if (std::is_sorted(t.begin(), t.end()))
      return;
    std::vector<std::size_t> idx(t.size());
    for (std::size_t i = 0; i < idx.size(); ++i)
      idx[i] = i;
    std::stable_sort(idx.begin(), idx.end(), [&](auto a, auto b) { return t[a] < t[b]; });
    auto t2 = t;
    auto v2 = v;
    for (std::size_t i = 0; i < idx.size(); ++i)
      t2[i] = t[idx[i]], v2[i] = v[idx[i]];
    t.swap(t2);
    v.swap(v2);
  };
  sort_by_time(pos_t_, pos_);
  sort_by_time(head_t_, head_);
  sort_by_time(incl_t_, incl_);

  Eigen::Matrix<double, 24, 1> xt;
  for (std::size_t k = 0; k < epochs_; ++k) {
    const TimeNs tk = epoch_time(k);
    Eigen::Matrix<double, 24, 1> x_k;
    if (!truth_at(k, tk, x_k))
      continue; // no truth at this epoch (beyond the scenario)

    // Full estimators.
    for (std::size_t i = 0; i < est_.size(); ++i) {
      const EstimatePoint& e = est_[i].at[k];
      if (e.t_ns < 0 || !e.valid)
        continue;
      if (est_[i].given_truth)
        xt = est_[i].truth_at[k];
      else if (!truth_at(k, e.t_ns, xt))
        xt = x_k; // stale output: compare with the truth now
      EstimatorRecord& r = rec_.estimators[i];
      double* err = &r.err[k * kStateChannels];
      double* sig = &r.sigma[k * kStateChannels];
      for (int c = 0; c < kStateChannels; ++c) {
        err[c] = e.x(c) - xt(c);
        sig[c] = e.sigma(c);
      }
      err[ch::kYaw] = core::wrap_angle(err[ch::kYaw]);
      r.cov_xy[k] =
          std::isfinite(e.P_block[kNeesPosition](0, 1)) ? e.P_block[kNeesPosition](0, 1) : 0.0;
      for (int b = 0; b < kNeesBlocks; ++b) {
        const int o = b == kNeesPosition ? 0 : b == kNeesAttitude ? 3 : 6;
        Vector3d ev(err[o], err[o + 1], err[o + 2]);
        r.nees[b][k] = nees_of(ev, e.P_block[b], e.sigma.segment<3>(o));
      }
    }

    // Complementary filter.
    const AttitudePoint& a = cf_at_[k];
    if (a.t_ns >= 0) {
      if (!truth_at(k, a.t_ns, xt))
        xt = x_k;
      rec_.cf_err[k * kCfChannels + ch::kCfRoll] = a.roll - xt(3);
      rec_.cf_err[k * kCfChannels + ch::kCfPitch] = a.pitch - xt(4);
      rec_.cf_err[k * kCfChannels + ch::kCfYaw] =
          a.has_yaw ? core::wrap_angle(a.yaw - xt(5)) : kNaN;
    }

    // Raw sensors at t_k.
    const double r = interp(incl_t_, tk, [&](std::size_t i) { return incl_[i](0); });
    const double p = interp(incl_t_, tk, [&](std::size_t i) { return incl_[i](1); });
    const double h = interp(
        head_t_, tk, [&](std::size_t i) { return head_[i]; }, true);
    double* raw = &rec_.raw_err[k * kRawChannels];
    raw[ch::kRawRoll] = r - x_k(3);
    raw[ch::kRawPitch] = p - x_k(4);
    raw[ch::kRawYaw] = std::isfinite(h) ? core::wrap_angle(h - x_k(5)) : kNaN;
    Vector3d pa;
    for (int i = 0; i < 3; ++i)
      pa(i) = interp(pos_t_, tk, [&](std::size_t j) { return pos_[j](i); });
    if (pa.allFinite()) {
      // Antenna -> CG with the raw attitude (roll/pitch 0 if the inclinometer has none yet;
      // without any raw heading the raw THU is undefined anyway, its heading term is NaN).
      const Vector3d att(std::isfinite(r) ? r : 0.0, std::isfinite(p) ? p : 0.0,
                         std::isfinite(h) ? h : x_k(5));
      const Vector3d p_cg = pa - core::R_nb(att) * lever_b_;
      raw[ch::kRawX] = p_cg(0) - x_k(0);
      raw[ch::kRawY] = p_cg(1) - x_k(1);
    }
  }
  truth_.clear();
  return std::move(rec_);
}

} // namespace asvnav::eval
