#include "asvnav/filter/ekf.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>

#include "asvnav/core/error.h"
#include "asvnav/core/rotation.h"
#include "asvnav/filter/gating.h"
#include "asvnav/filter/gnss_noise.h"
#include "asvnav/filter/measurement_models.h"

namespace asvnav::filter {

using S = StateID;

namespace {

bool finite3(const Vector3d& v) {
  return v.allFinite();
}

} // namespace

Ekf::Ekf(const vessel::VesselParams& params, const Options& opt)
    : opt_((validate(opt), opt)), model_(params, opt) {
  incl_model_.specific_force = opt_.inclinometer_specific_force;
  incl_model_.colored = opt_.inclinometer_colored;
  incl_model_.colored_gain_now = opt_.inclinometer_colored_gain_now;
  incl_model_.colored_gain_previous = opt_.inclinometer_colored_gain_previous;
  incl_model_.r_b_m = opt_.imu_lever_arm_b_m;
  incl_model_.g_m_s2 = opt_.gravity_m_s2;
  incl_model_.delay_s = opt_.inclinometer_delay_s;
  x_.setZero();
  P_ = initial_covariance();
  gate_imu_ = chi2_gate(6, opt_.gate_probability_imu);
  gate_incl_ = chi2_gate(2, opt_.gate_probability_inclinometer);
  gate_pos_ = chi2_gate(3, opt_.gate_probability_gnss);
  gate_head_ = chi2_gate(1, opt_.gate_probability_gnss);
  gate_vel_ = chi2_gate(2, opt_.gate_probability_gnss);
  window_ = static_cast<std::size_t>(std::max(2.0, std::ceil(opt_.buffer_s / opt_.Ts_s) + 1));
  // Rounded up to whole checkpoint intervals, so that the n-th epoch since the initialisation,
  // in slot n % size, is a checkpoint exactly when its slot is a multiple of kCheckpointEvery.
  const std::size_t every = kCheckpointEvery;
  ring_.resize((window_ + every - 1 + every - 1) / every * every);
  priors_.resize(ring_.size() / every);
  pending_incl_.reserve(8);
  pending_gnss_.reserve(8);
}

void Ekf::set_initial_current(double north_m_s, double east_m_s, double sigma_m_s) {
  Options o = opt_;
  o.init_current_north_m_s = north_m_s;
  o.init_current_east_m_s = east_m_s;
  o.init_sigma_current_m_s = sigma_m_s;
  validate(o);
  opt_ = o;
}

StateCov Ekf::initial_covariance() const {
  StateVector s = StateVector::Zero();
  s.segment<3>(S::kPos).setConstant(opt_.init_sigma_pos_m);
  s(S::kRoll) = s(S::kPitch) = opt_.init_sigma_roll_pitch_rad;
  s(S::kYaw) = opt_.init_sigma_yaw_rad;
  s.segment<3>(S::kVel).setConstant(opt_.init_sigma_vel_m_s);
  s.segment<3>(S::kRate).setConstant(opt_.init_sigma_rate_rad_s);
  s.segment<3>(S::kAcc).setConstant(opt_.init_sigma_accel_m_s2);
  s.segment<3>(S::kAngAcc).setConstant(opt_.init_sigma_ang_accel_rad_s2);
  s.segment<3>(S::kGyroBias).setConstant(opt_.init_sigma_gyro_bias_rad_s);
  s.segment<3>(S::kAccelBias).setConstant(opt_.init_sigma_accel_bias_m_s2);
  const double s_c = opt_.inclinometer_colored ? opt_.inclinometer_colored_sigma_rad : 0.0;
  s.segment<kColoredStates>(S::kInclRoll).setConstant(s_c);
  s.segment<kColoredLagStates>(S::kInclRollPrev).setConstant(s_c);
  s.segment<2>(S::kLinModelError).setConstant(opt_.model_error_accel_sigma_m_s2);
  s(S::kLinModelError + 2) = opt_.model_error_heave_sigma_m_s2;
  s.segment<2>(S::kAngModelError).setConstant(opt_.model_error_roll_pitch_sigma_rad_s2);
  s(S::kAngModelError + 2) = opt_.model_error_yaw_sigma_rad_s2;
  s.segment<kCurrentStates>(S::kCurrent)
      .setConstant(opt_.water_current ? opt_.init_sigma_current_m_s : 0.0);
  StateCov P = s.array().square().matrix().asDiagonal();
  // The equilibrium is the CG's down position at the start, less the heave displacement there:
  // its error is the position's plus that displacement's.
  const double s_z2 = P(S::kPos + 2, S::kPos + 2);
  P(S::kHeaveRef, S::kHeaveRef) =
      s_z2 + opt_.init_sigma_heave_reference_m * opt_.init_sigma_heave_reference_m;
  P(S::kHeaveRef, S::kPos + 2) = P(S::kPos + 2, S::kHeaveRef) = s_z2;
  // The stationary colored process at two successive steps: correlation exp(-beta Ts).
  const double c1 = s_c * s_c * std::exp(-opt_.inclinometer_colored_rate_per_s * opt_.Ts_s);
  for (int i = 0; i < kColoredStates; ++i)
    P(S::kInclRoll + i, S::kInclRollPrev + i) = P(S::kInclRollPrev + i, S::kInclRoll + i) = c1;
  return P;
}

void Ekf::adapt_wave_noise(double dt_s) {
  const double s2 =
      opt_.model_error_roll_pitch_sigma_rad_s2 * opt_.model_error_roll_pitch_sigma_rad_s2;
  if (!opt_.adaptive_wave_noise || !(s2 > 0.0))
    return;
  const int a = S::kAngModelError;
  const double m = 0.5 * (x_(a) * x_(a) + x_(a + 1) * x_(a + 1) + P_(a, a) + P_(a + 1, a + 1));
  // The mean over the window; after a start, the mean since the start (the span is a sum of
  // steps: half a step short counts as whole). Until it spans a whole window the sea counts as
  // rough (scale 1): a shorter mean fluctuates too much in waves.
  sea_.span_s += dt_s;
  if (sea_.span_s > opt_.wave_noise_window_s - 0.5 * opt_.Ts_s)
    sea_.span_s = opt_.wave_noise_window_s;
  sea_.moment += std::min(1.0, dt_s / sea_.span_s) * (m - sea_.moment);
  if (sea_.span_s < opt_.wave_noise_window_s)
    return;
  // min/max rather than std::clamp: no undefined behaviour for options that skipped the
  // loader's checks (min_scale > 1 then gives 1).
  const double r = sea_.moment / (opt_.wave_noise_full_fraction * s2);
  model_.set_wave_scale(std::min(1.0, std::max(opt_.wave_noise_min_scale, r)));
}

void Ekf::initialise(TimeNs t_ns, const StateVector& x0, const StateCov& P0) {
  // The sea state starts as rough water: the configured noise, until a window of data says
  // otherwise.
  sea_ = {};
  model_.set_wave_scale(1.0);
  x_ = x0;
  x_(S::kYaw) = core::wrap_angle(x_(S::kYaw));
  if (!opt_.inclinometer_colored) {
    x_.segment<kColoredStates>(S::kInclRoll).setZero();
    x_.segment<kColoredLagStates>(S::kInclRollPrev).setZero();
  }
  P_ = 0.5 * (P0 + P0.transpose()); // exactly symmetric, as every step keeps it
  t_ = t_ns;
  initialised_ = true;
  mode_ = Mode::kAided;
  last_fix_t_ = t_ns;
  size_ = 0;
  head_ = 0;
  pushed_ = 0;
  pending_incl_.clear();
  pending_gnss_.clear();
  Epoch& e = push_epoch(); // a checkpoint
  e.t = t_;
  prior_of(e) = {x_, P_};
  e.u = u_;
  e.nsteps = 0;
  e.sea = sea_;
}

Ekf::Epoch& Ekf::push_epoch() {
  const std::size_t cap = ring_.size();
  if (size_ < cap)
    ++size_;
  else
    head_ = (head_ + 1) % cap;
  Epoch& e = epoch(static_cast<int>(size_) - 1);
  e.checkpoint = pushed_++ % kCheckpointEvery == 0;
  e.has_imu = e.has_incl = false;
  e.n_gnss = 0;
  return e;
}

int Ekf::find_epoch(TimeNs t) const {
  const TimeNs half = s_to_ns(opt_.Ts_s) / 2;
  for (std::size_t k = size_; k-- > size_ - std::min(size_, window_);) {
    const Epoch& e = ring_[(head_ + k) % ring_.size()];
    if (t >= e.t - half)
      return static_cast<int>(k);
  }
  return -1;
}

template <int M, StateBlock Block>
Ekf::UpdateResult Ekf::try_update(const Eigen::Matrix<double, M, 1>& y, const MeasJacobian<M>& H,
                                  const Eigen::Matrix<double, M, M>& R, double gate, bool force,
                                  double& nis) {
  using MatNM = Eigen::Matrix<double, kStateDim, M>;
  using MatMM = Eigen::Matrix<double, M, M>;
  // P H^T and H P H^T over the columns of H that can be nonzero.
  const auto Hb = H.template middleCols<Block.size>(Block.first);
  const MatNM PHt = P_.template middleCols<Block.size>(Block.first) * Hb.transpose();
  const MatMM S = Hb * PHt.template middleRows<Block.size>(Block.first) + R; // eq. 4.14
  const Eigen::LLT<MatMM> llt(S);
  if (llt.info() != Eigen::Success || !S.allFinite())
    return UpdateResult::kNumerical;
  log_det_S_ = 2.0 * llt.matrixL().toDenseMatrix().diagonal().array().log().sum();
  const MatMM S_inv = llt.solve(MatMM::Identity()); // S^-1 from the Cholesky factor
  nis = y.dot(S_inv * y);
  if (!std::isfinite(nis))
    return UpdateResult::kNumerical;
  if (!force && nis > gate)
    return UpdateResult::kGated;
  const MatNM K = PHt * S_inv;  // gain K = P H^T S^-1 (eq. 4.15)
  const StateVector dx = K * y; // eq. 4.16
  // Joseph form of eq. 4.17, (I - K H) P (I - K H)^T + K R K^T, expanded with U = P H^T:
  // P - K U^T - U K^T + K S K^T = P - (K V^T + V K^T) with V = U - K S / 2. Exact for any gain
  // and symmetric by construction.
  const MatNM V = PHt - 0.5 * K * S;
  // A state frozen with zero covariance stays so; every other variance must stay positive.
  const StateVector d = P_.diagonal() - 2.0 * K.cwiseProduct(V).rowwise().sum();
  for (int i = 0; i < kStateDim; ++i)
    if (!std::isfinite(dx(i)) || !std::isfinite(d(i)) || (P_(i, i) != 0.0 && !(d(i) > 0.0))) {
      ++counters_.covariance_repairs;
      return UpdateResult::kNumerical;
    }
  // K V^T + V K^T = [K V] [V K]^T: one product, of which only the lower triangle is formed
  // (P is symmetric), then mirrored so that P stays exactly symmetric.
  Eigen::Matrix<double, kStateDim, 2 * M> KV, VK;
  KV << K, V;
  VK << V, K;
  P_.template triangularView<Eigen::Lower>() -= KV * VK.transpose();
  P_.template triangularView<Eigen::StrictlyUpper>() = P_.transpose();
  x_ += dx;
  x_(S::kYaw) = core::wrap_angle(x_(S::kYaw));
  return UpdateResult::kAccepted;
}

template <int M, StateBlock Block, class Inflate>
Status Ekf::gated_update(const Eigen::Matrix<double, M, 1>& y, const MeasJacobian<M>& H,
                         const Eigen::Matrix<double, M, M>& R, double gate, ChannelCounters& cnt,
                         ChannelState& ch, bool first, double& nis_out,
                         Eigen::Matrix<double, M, 1>& innovation_out, Inflate inflate) {
  double nis = kNaN;
  UpdateResult r = try_update<M, Block>(y, H, R, gate, false, nis);
  if (r == UpdateResult::kNumerical) {
    if (first)
      ++cnt.rejected_invalid;
    return Status::kRejectedInvalid;
  }
  if (first) {
    nis_out = nis;
    innovation_out = y;
    // ln N(y; 0, S) less the constant M/2 ln(2 pi), gated or not: the evidence for this filter.
    log_likelihood_ -= 0.5 * (nis + log_det_S_);
  }
  if (r == UpdateResult::kGated) {
    if (!first)
      return Status::kRejectedGate;
    ++ch.consecutive_rejections;
    if (ch.consecutive_rejections <= opt_.reacquire_after) {
      ++cnt.rejected_gate;
      return Status::kRejectedGate;
    }
    // Re-acquisition: the measurements have disagreed for too long, so the filter's belief is
    // the likelier culprit. Widen the observed states by the innovation and accept.
    const StateCov P_before = P_;
    inflate(y);
    r = try_update<M, Block>(y, H, R, gate, true, nis);
    if (r != UpdateResult::kAccepted) {
      P_ = P_before;
      ++cnt.rejected_invalid;
      return Status::kRejectedInvalid;
    }
    ++cnt.reacquisitions;
  }
  if (first) {
    ch.consecutive_rejections = 0;
    ++cnt.applied;
    if (late_)
      ++cnt.applied_late;
  }
  return Status::kApplied;
}

Status Ekf::apply_imu(const ImuMeasurement& m, bool first) {
  MeasJacobian<6> H;
  Eigen::Matrix<double, 6, 1> z;
  z << m.gyro_rad_s, m.accel_m_s2;
  const Eigen::Matrix<double, 6, 1> y =
      z - h_imu(x_, opt_.imu_lever_arm_b_m, opt_.gravity_m_s2, opt_.earth_rate_n_rad_s, &H);
  Eigen::Matrix<double, 6, 1> r;
  r.head<3>().setConstant(opt_.gyro_noise_rad_s * opt_.gyro_noise_rad_s);
  r.tail<3>().setConstant(opt_.accel_noise_m_s2 * opt_.accel_noise_m_s2);
  const Eigen::Matrix<double, 6, 6> R = r.asDiagonal();
  return gated_update<6, kImuBlock>(y, H, R, gate_imu_, counters_.imu, ch_imu_, first, out_.nis_imu,
                                    out_.innovation_imu,
                                    [this](const Eigen::Matrix<double, 6, 1>& yy) {
                                      for (int i = 0; i < 3; ++i) {
                                        P_(S::kRate + i, S::kRate + i) += yy(i) * yy(i);
                                        P_(S::kAcc + i, S::kAcc + i) += yy(3 + i) * yy(3 + i);
                                      }
                                    });
}

Status Ekf::apply_incl(const InclinometerMeasurement& m, bool first) {
  MeasJacobian<2> H;
  const Vector2d h = h_inclinometer(x_, incl_model_, &H);
  Vector2d y(core::wrap_angle(m.roll_rad - h(0)), m.pitch_rad - h(1));
  const double s2 = opt_.inclinometer_noise_rad * opt_.inclinometer_noise_rad;
  const Eigen::Matrix2d R = Eigen::Vector2d::Constant(s2).asDiagonal();
  return gated_update<2, kInclinometerBlock>(
      y, H, R, gate_incl_, counters_.inclinometer, ch_incl_, first, out_.nis_inclinometer,
      out_.innovation_inclinometer, [this](const Vector2d& yy) {
        P_(S::kRoll, S::kRoll) += yy(0) * yy(0);
        P_(S::kPitch, S::kPitch) += yy(1) * yy(1);
      });
}

Status Ekf::apply_gnss(const GnssMeasurement& m, bool first) {
  // Parts were validated in process(); absent parts are the R -> infinity of eq. 5.24.
  Status best = Status::kRejectedInvalid;
  auto merge = [&best](Status s) {
    if (s == Status::kApplied || best == Status::kRejectedInvalid)
      best = s;
  };
  if (m.has_position) {
    const Eigen::Matrix3d R = gnss_position_variance(m, opt_).asDiagonal();
    MeasJacobian<3> H;
    const Vector3d y = m.p_n_m - h_gnss_position(x_, opt_.gnss_lever_arm_b_m, &H);
    const Status s = gated_update<3, kGnssPositionBlock>(
        y, H, R, gate_pos_, counters_.gnss_position, ch_pos_, first, out_.nis_gnss_position,
        out_.innovation_gnss_position, [this](const Vector3d& yy) {
          for (int i = 0; i < 3; ++i)
            P_(S::kPos + i, S::kPos + i) += yy(i) * yy(i);
        });
    if (s == Status::kApplied) {
      last_fix_t_ = std::max(last_fix_t_, m.t_ns);
      update_mode(0.0); // aided, or initialising while the attitude has not settled
    }
    merge(s);
  }
  if (m.has_heading) {
    MeasJacobian<1> H;
    Eigen::Matrix<double, 1, 1> y, R;
    y(0) = core::wrap_angle(m.heading_rad - h_gnss_heading(x_, &H));
    R(0) = gnss_heading_variance(m, opt_);
    merge(gated_update<1, kGnssHeadingBlock>(
        y, H, R, gate_head_, counters_.gnss_heading, ch_head_, first, out_.nis_gnss_heading,
        out_.innovation_gnss_heading,
        [this](const Eigen::Matrix<double, 1, 1>& yy) { P_(S::kYaw, S::kYaw) += yy(0) * yy(0); }));
  }
  if (m.has_velocity) {
    MeasJacobian<2> H;
    const Vector2d y = m.v_n_m_s - h_gnss_velocity(x_, opt_.gnss_lever_arm_b_m, &H);
    const Eigen::Matrix2d R =
        Eigen::Vector2d::Constant(gnss_velocity_variance(m, opt_)).asDiagonal();
    merge(gated_update<2, kGnssVelocityBlock>(
        y, H, R, gate_vel_, counters_.gnss_velocity, ch_vel_, first, out_.nis_gnss_velocity,
        out_.innovation_gnss_velocity, [this](const Vector2d& yy) {
          const double v2 = yy.squaredNorm();
          for (int i = 0; i < 3; ++i)
            P_(S::kVel + i, S::kVel + i) += v2;
        }));
  }
  return best;
}

Status Ekf::process(const ImuMeasurement& m) {
  ++counters_.imu.received;
  if (!finite3(m.gyro_rad_s) || !finite3(m.accel_m_s2)) {
    ++counters_.imu.rejected_invalid;
    return Status::kRejectedInvalid;
  }
  if (!initialised_) {
    if (have_imu_ && m.t_ns <= last_imu_.t_ns) {
      ++counters_.imu.rejected_time;
      return Status::kRejectedTime;
    }
    last_imu_ = m;
    have_imu_ = true;
    return Status::kNotInitialised;
  }
  const TimeNs Ts_ns = s_to_ns(opt_.Ts_s);
  if (m.t_ns <= t_ || m.t_ns - t_ < Ts_ns / 2) {
    ++counters_.imu.rejected_time;
    return Status::kRejectedTime;
  }
  const TimeNs dt = m.t_ns - t_;
  long long nsteps = (dt + Ts_ns / 2) / Ts_ns;
  if (dt > Ts_ns + Ts_ns / 2)
    ++counters_.imu_gaps;
  const auto max_steps = static_cast<long long>(opt_.max_prediction_gap_s / opt_.Ts_s);
  nsteps = std::clamp(nsteps, 1LL, std::max(1LL, max_steps));
  adapt_wave_noise(static_cast<double>(nsteps) * opt_.Ts_s);
  try {
    for (long long k = 0; k < nsteps; ++k)
      model_.predict(x_, P_, u_); // thesis eq. 4.11-4.12
  } catch (const DomainError&) {
    return restart_after_divergence(m);
  }
  counters_.predict_steps += static_cast<std::uint64_t>(nsteps);
  t_ = m.t_ns;
  clear_epoch_outputs();
  Epoch& e = push_epoch();
  e.t = t_;
  if (e.checkpoint) {
    prior_of(e) = {x_, P_};
  }
  e.u = u_;
  e.nsteps = static_cast<int>(nsteps);
  e.sea = sea_;
  e.has_imu = true;
  e.imu = m;
  const Status s = apply_imu(m, true);
  try {
    apply_due_pending();
  } catch (const DomainError&) { // a replay's prediction left the model's domain
    return restart_after_divergence(m);
  }
  update_mode(ns_to_s(dt));
  last_imu_ = m;
  have_imu_ = true;
  return s;
}

Status Ekf::restart_after_divergence(const ImuMeasurement& m) {
  // The state left the process model's domain (the pitch reached 90 deg, where the Euler-angle
  // kinematics have no solution): the estimate is lost. Start again from the next fix, as at
  // power-up, rather than stop the system.
  initialised_ = false;
  mode_ = Mode::kUninitialised;
  size_ = 0;
  head_ = 0;
  pending_incl_.clear();
  pending_gnss_.clear();
  last_imu_ = m;
  have_imu_ = true;
  ++counters_.restarts;
  return Status::kRejectedInvalid;
}

void Ekf::clear_epoch_outputs() {
  out_.nis_imu = out_.nis_inclinometer = out_.nis_gnss_position = out_.nis_gnss_heading =
      out_.nis_gnss_velocity = kNaN;
  out_.innovation_imu.setConstant(kNaN);
  out_.innovation_inclinometer.setConstant(kNaN);
  out_.innovation_gnss_position.setConstant(kNaN);
  out_.innovation_gnss_heading.setConstant(kNaN);
  out_.innovation_gnss_velocity.setConstant(kNaN);
}

void Ekf::update_mode(double dt_s) {
  const double since = ns_to_s(t_ - last_fix_t_);
  // Settled: roll, pitch and yaw are known at least as well as the configured initial
  // attitude sigma says (EkfOptions::init_sigma_roll_pitch_rad, init_sigma_yaw_rad), the
  // accuracy a filter started by initialise() with initial_covariance() has. The automatic
  // initialisation starts with the attitude error of its first measurements (try_initialise)
  // and reports kInitialising until then.
  const double s_rp2 = opt_.init_sigma_roll_pitch_rad * opt_.init_sigma_roll_pitch_rad;
  const double s_y2 = opt_.init_sigma_yaw_rad * opt_.init_sigma_yaw_rad;
  const bool settled = P_(S::kRoll, S::kRoll) <= s_rp2 && P_(S::kPitch, S::kPitch) <= s_rp2 &&
                       P_(S::kYaw, S::kYaw) <= s_y2;
  if (since > opt_.dead_reckoning_after_s) {
    if (mode_ != Mode::kDeadReckoning) {
      mode_ = Mode::kDeadReckoning;
      ++counters_.outages;
    }
    counters_.outage_time_s += dt_s;
  } else {
    mode_ = settled ? Mode::kAided : Mode::kInitialising;
  }
}

Status Ekf::process(const InclinometerMeasurement& m) {
  ++counters_.inclinometer.received;
  if (!std::isfinite(m.roll_rad) || !std::isfinite(m.pitch_rad) ||
      std::abs(m.roll_rad) > 0.5 * kPi || std::abs(m.pitch_rad) > 0.5 * kPi) {
    ++counters_.inclinometer.rejected_invalid;
    return Status::kRejectedInvalid;
  }
  if (have_incl_ && m.t_ns <= last_incl_.t_ns) {
    ++counters_.inclinometer.rejected_time;
    return Status::kRejectedTime;
  }
  last_incl_ = m;
  have_incl_ = true;
  if (!initialised_)
    return Status::kNotInitialised;
  try {
    return route_incl(m);
  } catch (const DomainError&) {
    return restart_after_divergence(last_imu_);
  }
}

Status Ekf::route_incl(const InclinometerMeasurement& m) {
  const TimeNs half = s_to_ns(opt_.Ts_s) / 2;
  if (m.t_ns > t_ + half) {
    if (pending_incl_.size() >= 8) {
      pending_incl_.erase(pending_incl_.begin());
      ++counters_.inclinometer.rejected_too_late;
    }
    pending_incl_.push_back(m);
    return Status::kPending;
  }
  const int i = find_epoch(m.t_ns);
  if (i < 0) {
    ++counters_.inclinometer.rejected_too_late;
    return Status::kRejectedTooLate;
  }
  Epoch& e = epoch(i);
  if (e.has_incl) { // a second sample in one epoch: treat as a duplicate
    ++counters_.inclinometer.rejected_time;
    return Status::kRejectedTime;
  }
  e.has_incl = true;
  e.incl = m;
  if (static_cast<std::size_t>(i) + 1 == size_)
    return apply_incl(m, true);
  late_kind_incl_ = true;
  late_ = true;
  replay_from(i);
  late_ = false;
  return last_late_status_ == Status::kApplied ? Status::kAppliedLate : last_late_status_;
}

Status Ekf::process(const GnssMeasurement& m) {
  // Validate each part once, here; invalid parts are dropped and counted.
  Status why = Status::kRejectedInvalid;
  const std::optional<GnssMeasurement> admitted =
      admit_gnss_epoch(m, opt_, last_gnss_t_, counters_, why);
  if (!admitted)
    return why;
  const GnssMeasurement& v = *admitted;
  if (!initialised_) {
    if (try_initialise(v))
      return Status::kApplied;
    return Status::kNotInitialised;
  }
  try {
    return route_gnss(v);
  } catch (const DomainError&) {
    return restart_after_divergence(last_imu_);
  }
}

Status Ekf::route_gnss(const GnssMeasurement& m) {
  const TimeNs half = s_to_ns(opt_.Ts_s) / 2;
  if (m.t_ns > t_ + half) {
    if (pending_gnss_.size() >= 8) {
      pending_gnss_.erase(pending_gnss_.begin());
      ++counters_.gnss_position.rejected_too_late;
    }
    pending_gnss_.push_back(m);
    return Status::kPending;
  }
  const int i = find_epoch(m.t_ns);
  Epoch* e = i >= 0 ? &epoch(i) : nullptr;
  if (!e || e->n_gnss >= static_cast<int>(e->gnss.size())) {
    count_gnss_parts(m, &ChannelCounters::rejected_too_late, counters_);
    return Status::kRejectedTooLate;
  }
  e->gnss[static_cast<std::size_t>(e->n_gnss++)] = m;
  if (static_cast<std::size_t>(i) + 1 == size_)
    return apply_gnss(m, true);
  late_kind_incl_ = false;
  late_ = true;
  replay_from(i);
  late_ = false;
  return last_late_status_ == Status::kApplied ? Status::kAppliedLate : last_late_status_;
}

void Ekf::replay_from(int i) {
  // Epoch i's newest measurement is the late one (its first application); everything else is
  // applied again silently (no counters) on the way back to the present, as the on-time run
  // applied it, from the checkpoint at or before epoch i.
  int c = i;
  while (!epoch(c).checkpoint)
    --c;
  ++counters_.replays;
  counters_.replayed_epochs += size_ - static_cast<std::size_t>(c);
  const bool late_is_incl = late_kind_incl_;
  const Estimate out_keep = out_;
  last_late_status_ = Status::kRejectedInvalid;
  for (int j = c; j < static_cast<int>(size_); ++j) {
    Epoch& e = epoch(j);
    if (j == c) {
      x_ = prior_of(e).x;
      P_ = prior_of(e).P;
      sea_ = e.sea;
    } else {
      // The sea-state estimate as the on-time run had it: from the posterior of epoch j - 1.
      adapt_wave_noise(static_cast<double>(e.nsteps) * opt_.Ts_s);
      for (int k = 0; k < e.nsteps; ++k)
        model_.predict(x_, P_, e.u);
      if (e.checkpoint) {
        prior_of(e) = {x_, P_};
      }
      e.sea = sea_;
    }
    const bool here = j == i;
    if (e.has_imu)
      apply_imu(e.imu, false);
    if (e.has_incl) {
      const bool first = here && late_is_incl;
      const Status s = apply_incl(e.incl, first);
      if (first)
        last_late_status_ = s;
    }
    for (int g = 0; g < e.n_gnss; ++g) {
      const bool first = here && !late_is_incl && g + 1 == e.n_gnss;
      const Status s = apply_gnss(e.gnss[static_cast<std::size_t>(g)], first);
      if (first)
        last_late_status_ = s;
    }
  }
  // Keep the NIS and innovation of the late measurement, restore the others of the current
  // epoch.
  Estimate keep = out_keep;
  if (late_is_incl) {
    keep.nis_inclinometer = out_.nis_inclinometer;
    keep.innovation_inclinometer = out_.innovation_inclinometer;
  } else {
    keep.nis_gnss_position = out_.nis_gnss_position;
    keep.nis_gnss_heading = out_.nis_gnss_heading;
    keep.nis_gnss_velocity = out_.nis_gnss_velocity;
    keep.innovation_gnss_position = out_.innovation_gnss_position;
    keep.innovation_gnss_heading = out_.innovation_gnss_heading;
    keep.innovation_gnss_velocity = out_.innovation_gnss_velocity;
  }
  out_ = keep;
}

void Ekf::apply_due_pending() {
  const TimeNs half = s_to_ns(opt_.Ts_s) / 2;
  while (!pending_incl_.empty() && pending_incl_.front().t_ns <= t_ + half) {
    const InclinometerMeasurement m = pending_incl_.front();
    pending_incl_.erase(pending_incl_.begin());
    route_incl(m);
  }
  while (!pending_gnss_.empty() && pending_gnss_.front().t_ns <= t_ + half) {
    const GnssMeasurement m = pending_gnss_.front();
    pending_gnss_.erase(pending_gnss_.begin());
    route_gnss(m);
  }
}

Status Ekf::process(const ThrusterMeasurement& m) {
  ++counters_.thruster.received;
  if (!std::isfinite(m.f_N) || !std::isfinite(m.alpha_rad)) {
    ++counters_.thruster.rejected_invalid;
    return Status::kRejectedInvalid;
  }
  if (have_thruster_t_ && m.t_ns <= last_thruster_t_) {
    ++counters_.thruster.rejected_time;
    return Status::kRejectedTime;
  }
  last_thruster_t_ = m.t_ns;
  have_thruster_t_ = true;
  u_.f_N = m.f_N;
  u_.alpha_rad = m.alpha_rad;
  ++counters_.thruster.applied;
  return Status::kApplied;
}

bool Ekf::try_initialise(const GnssMeasurement& m) {
  if (!m.has_position || !have_incl_)
    return false;
  const bool heading = m.has_heading;
  if (opt_.init_requires_heading && !heading)
    return false;
  // The first estimate straight from the measurements: roll and pitch as the inclinometer reads
  // them, yaw from the heading, the horizontal velocity of the fix (vertical zero), the rate
  // from the gyro, the CG from the antenna position; acceleration and angular acceleration zero.
  StateVector x0 = StateVector::Zero();
  x0(S::kRoll) = last_incl_.roll_rad;
  x0(S::kPitch) = last_incl_.pitch_rad;
  x0(S::kYaw) = heading ? m.heading_rad : 0.0;
  const Matrix3d R = core::R_nb(x0.segment<3>(S::kAtt));
  Vector3d v_n = Vector3d::Zero();
  if (m.has_velocity)
    v_n.head<2>() = m.v_n_m_s;
  const TimeNs t0 = have_imu_ ? last_imu_.t_ns : m.t_ns;
  x0.segment<3>(S::kPos) = m.p_n_m - R * opt_.gnss_lever_arm_b_m + v_n * ns_to_s(t0 - m.t_ns);
  x0.segment<3>(S::kVel) = R.transpose() * v_n;
  if (have_imu_)
    x0.segment<3>(S::kRate) = last_imu_.gyro_rad_s - opt_.initial_gyro_bias_rad_s;
  x0.segment<3>(S::kGyroBias) = opt_.initial_gyro_bias_rad_s;
  x0.segment<3>(S::kAccelBias) = opt_.initial_accel_bias_m_s2;
  x0(S::kHeaveRef) = x0(S::kPos + 2);
  if (opt_.water_current) {
    x0(S::kCurrent) = opt_.init_current_north_m_s;
    x0(S::kCurrent + 1) = opt_.init_current_east_m_s;
  }
  // Its covariance follows from the errors of those measurements: start from the configured
  // prior with roll, pitch, yaw and the position unknown, and apply the first inclinometer
  // sample and the fix as Kalman updates (thesis eq. 4.13-4.17). The inclinometer reads the
  // direction of the specific force, so its update leaves roll and pitch as uncertain as the
  // non-gravitational part over g (acceleration, angular acceleration times the lever arm,
  // omega x v: their prior sigmas) and correlated with those states; the velocity update
  // includes the antenna's lever-arm velocity and leaves the vertical velocity at its prior.
  // The updates also correct x0 for what it ignored (e.g. omega x lever in the fix velocity).
  constexpr double kUnknownAngleRad = 1.0;    // roll, pitch: far beyond any floating attitude
  constexpr double kUnknownPositionM = 100.0; // far beyond any fix's error
  StateCov P0 = initial_covariance();
  P0(S::kRoll, S::kRoll) = P0(S::kPitch, S::kPitch) = kUnknownAngleRad * kUnknownAngleRad;
  P0(S::kYaw, S::kYaw) = kPi * kPi;
  for (int i = 0; i < 3; ++i)
    P0(S::kPos + i, S::kPos + i) = kUnknownPositionM * kUnknownPositionM;
  // The equilibrium is the CG's down position at the start, less the heave displacement there.
  const double s_hr = opt_.init_sigma_heave_reference_m;
  P0(S::kHeaveRef, S::kHeaveRef) = P0(S::kPos + 2, S::kPos + 2) + s_hr * s_hr;
  P0(S::kHeaveRef, S::kPos + 2) = P0(S::kPos + 2, S::kHeaveRef) = P0(S::kPos + 2, S::kPos + 2);
  // The fix is dt older than the start (its epoch completes late); over dt the antenna moves
  // with the acceleration the prior allows: a + omega_dot x l + omega x (omega x l) (the last
  // with the gyro's rate), so the fix's R grows by that motion (position: 1/2 a dt^2
  // horizontally, the unobserved vertical velocity times dt vertically; velocity: a dt;
  // heading: the yaw rate times dt).
  const double dt = std::max(0.0, ns_to_s(t0 - m.t_ns));
  const double l = opt_.gnss_lever_arm_b_m.norm(), w = x0.segment<3>(S::kRate).norm();
  const double s_a2 = opt_.init_sigma_accel_m_s2 * opt_.init_sigma_accel_m_s2 +
                      std::pow(opt_.init_sigma_ang_accel_rad_s2 * l, 2) + std::pow(w * w * l, 2);
  const double r_pos_h = 0.25 * std::pow(dt, 4) * s_a2;
  const double r_pos_d =
      r_pos_h + dt * dt * (std::pow(opt_.init_sigma_vel_m_s, 2) + std::pow(w * l, 2));
  const double r_vel = dt * dt * s_a2;
  const double r_head = std::pow(x0(S::kRate + 2) * dt, 2);
  const StateVector x_keep = x_;
  const StateCov P_keep = P_;
  x_ = x0;
  P_ = P0;
  double nis = 0.0;
  bool ok = true;
  {
    MeasJacobian<2> H;
    const Vector2d h = h_inclinometer(x_, incl_model_, &H);
    const Vector2d y(core::wrap_angle(last_incl_.roll_rad - h(0)), last_incl_.pitch_rad - h(1));
    const double s2 = opt_.inclinometer_noise_rad * opt_.inclinometer_noise_rad;
    const Eigen::Matrix2d Rm = Eigen::Vector2d::Constant(s2).asDiagonal();
    ok = ok &&
         try_update<2, kInclinometerBlock>(y, H, Rm, 0.0, true, nis) == UpdateResult::kAccepted;
  }
  if (heading) {
    MeasJacobian<1> H;
    Eigen::Matrix<double, 1, 1> y, Rm;
    y(0) = core::wrap_angle(m.heading_rad - h_gnss_heading(x_, &H));
    Rm(0) = gnss_heading_variance(m, opt_) + r_head;
    ok =
        ok && try_update<1, kGnssHeadingBlock>(y, H, Rm, 0.0, true, nis) == UpdateResult::kAccepted;
  }
  {
    const Vector3d r = gnss_position_variance(m, opt_) + Vector3d(r_pos_h, r_pos_h, r_pos_d);
    const Eigen::Matrix3d Rm = r.asDiagonal();
    MeasJacobian<3> H;
    const Vector3d y = m.p_n_m - h_gnss_position(x_, opt_.gnss_lever_arm_b_m, &H);
    ok = ok &&
         try_update<3, kGnssPositionBlock>(y, H, Rm, 0.0, true, nis) == UpdateResult::kAccepted;
  }
  if (m.has_velocity) {
    MeasJacobian<2> H;
    const Vector2d y = m.v_n_m_s - h_gnss_velocity(x_, opt_.gnss_lever_arm_b_m, &H);
    const Eigen::Matrix2d Rm =
        Eigen::Vector2d::Constant(gnss_velocity_variance(m, opt_) + r_vel).asDiagonal();
    ok = ok &&
         try_update<2, kGnssVelocityBlock>(y, H, Rm, 0.0, true, nis) == UpdateResult::kAccepted;
  }
  if (!ok) {
    x_ = x_keep;
    P_ = P_keep;
    return false;
  }
  const StateVector x_init = x_;
  const StateCov P_init = P_;
  initialise(t0, x_init, P_init);
  last_fix_t_ = m.t_ns;
  update_mode(0.0); // initialising until the attitude has settled
  if (m.has_position)
    ++counters_.gnss_position.applied;
  if (heading)
    ++counters_.gnss_heading.applied;
  return true;
}

Estimate Ekf::estimate() const {
  Estimate e;
  estimate(e);
  return e;
}

void Ekf::estimate(Estimate& e) const {
  e = out_; // this epoch's NIS and innovations
  e.t_ns = t_;
  e.mode = initialised_ ? mode_ : Mode::kUninitialised;
  e.x = x_;
  if (initialised_) {
    e.sigma = P_.diagonal().cwiseMax(0.0).cwiseSqrt();
    e.P_pos = P_.block<3, 3>(StateID::kPos, StateID::kPos);
    e.P_att = P_.block<3, 3>(StateID::kAtt, StateID::kAtt);
    e.P_vel = P_.block<3, 3>(StateID::kVel, StateID::kVel);
    e.P_pos_att = P_.block<3, 3>(StateID::kPos, StateID::kAtt);
    e.time_since_fix_s = ns_to_s(t_ - last_fix_t_);
  } else {
    e.sigma.setConstant(kNaN);
    e.P_pos.setConstant(kNaN);
    e.P_att.setConstant(kNaN);
    e.P_vel.setConstant(kNaN);
    e.P_pos_att.setConstant(kNaN);
    e.time_since_fix_s = kNaN;
  }
}

} // namespace asvnav::filter
