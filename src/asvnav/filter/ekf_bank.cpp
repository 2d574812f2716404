#include "asvnav/filter/ekf_bank.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "asvnav/core/rotation.h"

namespace asvnav::filter {

using S = StateID;

EkfBank::EkfBank(const vessel::VesselParams& params, const Options& opt)
    : opt_(opt), bank_(opt.current_bank && opt.water_current && opt.init_sigma_current_m_s > 0.0) {
  members_.emplace_back(params, opt);
  log_prior_.push_back(0.0);
  if (bank_)
    spawn();
  reweigh();
}

void EkfBank::spawn() {
  const Ekf base = std::move(members_[best_]);
  members_.clear();
  log_prior_.clear();
  const double s0 = opt_.init_sigma_current_m_s;
  for (int i = -1; i <= 1; ++i)
    for (int j = -1; j <= 1; ++j) {
      members_.push_back(base);
      members_.back().set_initial_current(opt_.init_current_north_m_s + s0 * i,
                                          opt_.init_current_east_m_s + s0 * j, 0.5 * s0);
      // ln N(c0 + s0 g; c0, s0^2 - (s0 / 2)^2) less its constant: -|g|^2 / (2 (1 - 1/4)).
      log_prior_.push_back(-static_cast<double>(i * i + j * j) / 1.5);
    }
  seen_init_ = false;
  best_ = 0;
}

template <class M> Status EkfBank::feed(const M& m) {
  Status s = Status::kApplied;
  for (std::size_t k = 0; k < members_.size(); ++k) {
    const Status sk = members_[k].process(m);
    if (k == best_)
      s = sk;
  }
  if (!seen_init_ && initialised()) {
    seen_init_ = true;
    t_init_ = time_ns();
  }
  return s;
}

Status EkfBank::process(const ImuMeasurement& m) {
  const bool was_initialised = initialised();
  const Status s = feed(m);
  // The weights move once per filter epoch, here, so that every output of one epoch (its
  // residuals, its estimate) is of the same member.
  reweigh();
  if (bank_ && was_initialised && !initialised()) {
    spawn(); // every member restarted after a divergence: start as at power-up
    reweigh();
  }
  if (banking() && initialised()) {
    if (ns_to_s(time_ns() - t_init_) >= opt_.current_bank_s) {
      // The collapse: the likeliest member carries on alone.
      Ekf keep = std::move(members_[best_]);
      members_.clear();
      members_.push_back(std::move(keep));
      log_prior_.assign(1, 0.0);
      reweigh();
    }
  }
  return s;
}

Status EkfBank::process(const InclinometerMeasurement& m) {
  return feed(m);
}

Status EkfBank::process(const GnssMeasurement& m) {
  return feed(m);
}

Status EkfBank::process(const ThrusterMeasurement& m) {
  return feed(m);
}

void EkfBank::reweigh() {
  w_.resize(members_.size());
  // A member that lost its estimate (a restart after a divergence) while others run on has
  // no weight.
  const bool any =
      std::any_of(members_.begin(), members_.end(), [](const Ekf& f) { return f.initialised(); });
  double top = -kInf;
  for (std::size_t k = 0; k < w_.size(); ++k) {
    const double l = log_prior_[k] + members_[k].log_likelihood();
    w_[k] = std::isfinite(l) && (members_[k].initialised() || !any) ? l : -kInf;
    if (w_[k] > top) {
      top = w_[k];
      best_ = k;
    }
  }
  if (!std::isfinite(top)) { // no member has a finite likelihood: the first carries on
    best_ = 0;
    top = 0.0;
    std::fill(w_.begin(), w_.end(), 0.0);
  }
  double sum = 0.0;
  for (double& v : w_) {
    v = std::exp(v - top);
    sum += v;
  }
  for (double& v : w_)
    v /= sum;
}

void EkfBank::mixture_mean(StateVector& x, std::array<StateVector, kMembers>& d) const {
  // The yaw differences are taken about the likeliest member's, wrapped.
  const Ekf& ref = likeliest();
  StateVector mean_d = StateVector::Zero();
  for (std::size_t k = 0; k < members_.size(); ++k) {
    d[k] = members_[k].x() - ref.x();
    d[k](S::kYaw) = core::wrap_angle(d[k](S::kYaw));
    mean_d += w_[k] * d[k];
  }
  for (std::size_t k = 0; k < members_.size(); ++k)
    d[k] -= mean_d;
  x = ref.x() + mean_d;
  x(S::kYaw) = core::wrap_angle(x(S::kYaw));
}

StateVector EkfBank::x() const {
  if (!banking())
    return members_.front().x();
  StateVector x;
  std::array<StateVector, kMembers> d;
  mixture_mean(x, d);
  return x;
}

StateCov EkfBank::P() const {
  if (!banking())
    return members_.front().P();
  // Moment matching: P = sum w_k (P_k + d_k d_k^T), d_k = x_k - x.
  StateVector x;
  std::array<StateVector, kMembers> d;
  mixture_mean(x, d);
  StateCov P = StateCov::Zero();
  for (std::size_t k = 0; k < members_.size(); ++k)
    P += w_[k] * (members_[k].P() + d[k] * d[k].transpose());
  return P;
}

Estimate EkfBank::estimate() const {
  Estimate e;
  estimate(e);
  return e;
}

void EkfBank::estimate(Estimate& e) const {
  likeliest().estimate(e);
  if (!banking() || !initialised())
    return;
  // The mixture's moments as P() has them, of the diagonal and the position, attitude and
  // velocity block only (kPos, kAtt, kVel are contiguous).
  static_assert(S::kAtt == S::kPos + 3 && S::kVel == S::kAtt + 3);
  std::array<StateVector, kMembers> d;
  mixture_mean(e.x, d);
  StateVector var = StateVector::Zero();
  Eigen::Matrix<double, 9, 9> B = Eigen::Matrix<double, 9, 9>::Zero();
  for (std::size_t k = 0; k < members_.size(); ++k) {
    const StateCov& Pk = members_[k].P();
    var += w_[k] * (Pk.diagonal() + d[k].cwiseAbs2());
    const auto dk = d[k].segment<9>(S::kPos);
    B += w_[k] * (Pk.block<9, 9>(S::kPos, S::kPos) + dk * dk.transpose());
  }
  e.mode = Mode::kInitialising;
  e.sigma = var.cwiseMax(0.0).cwiseSqrt();
  e.P_pos = B.block<3, 3>(0, 0);
  e.P_att = B.block<3, 3>(3, 3);
  e.P_vel = B.block<3, 3>(6, 6);
  e.P_pos_att = B.block<3, 3>(0, 3);
}

} // namespace asvnav::filter
