#include "asvnav/filter/ins.h"

#include <algorithm>
#include <cmath>

#include "asvnav/core/rotation.h"
#include "asvnav/filter/gating.h"
#include "asvnav/filter/gnss_noise.h"
#include "asvnav/vessel/actuation.h"

namespace asvnav::filter {

using E = InsErrorID;
using S = StateID;

Ins::Ins(const EkfOptions& shared, const InsOptions& opt, const vessel::VesselParams& vessel)
    : sh_((validate(shared), shared)), opt_((validate(opt), opt)), vessel_(vessel), dyn_(vessel) {
  // The per-sample sigmas of the 200 Hz means are densities over sqrt(Ts) (io/filter_config).
  noise_.q_g = sh_.gyro_noise_rad_s * std::sqrt(sh_.Ts_s);
  noise_.q_a = sh_.accel_noise_m_s2 * std::sqrt(sh_.Ts_s);
  noise_.q_bg = sh_.gyro_bias_rw_rad_s_per_sqrt_s;
  noise_.q_ba = sh_.accel_bias_rw_m_s2_per_sqrt_s;
  // Without model aiding the current and the model's states stay at zero with zero covariance.
  noise_.q_c = opt_.model_aiding ? sh_.current_rw_m_s_per_sqrt_s : 0.0;
  noise_.q_am = opt_.model_aiding ? opt_.model_accel_bias_rw_m_s2_per_sqrt_s : 0.0;
  // A Gauss-Markov process of sigma and tau: de/dt = -e / tau + w, w of density sigma sqrt(2 /
  // tau).
  const double tau = opt_.gnss_correlated_time_constant_s;
  noise_.q_eh = opt_.gnss_correlated_sigma_horizontal_m * std::sqrt(2.0 / tau);
  noise_.q_ev = opt_.gnss_correlated_sigma_vertical_m * std::sqrt(2.0 / tau);
  // Left out (zero sigmas): the states stay at zero and need no decay.
  const bool gnss_error =
      opt_.gnss_correlated_sigma_horizontal_m > 0.0 || opt_.gnss_correlated_sigma_vertical_m > 0.0;
  gnss_error_rate_ = gnss_error ? 1.0 / tau : 0.0;
  gate_model_ = chi2_gate(2, sh_.gate_probability_gnss);
  // The hull with one parameter at +1 sigma each (the order of ModelSensitivity's columns):
  // the mass in kg, the others relative.
  using VP = vessel::VesselParams;
  const struct {
    double VP::*member;
    double sigma;
    bool relative;
  } plus[kModelParams - 1] = {{&VP::mass_kg, opt_.model_mass_sigma_kg, false},
                              {&VP::added_mass_ratio_x, opt_.model_added_mass_sigma_rel, true},
                              {&VP::added_mass_ratio_y, opt_.model_added_mass_sigma_rel, true},
                              {&VP::d_x_per_s, opt_.model_damping_sigma_rel, true},
                              {&VP::d_x_nl_per_m, opt_.model_damping_sigma_rel, true},
                              {&VP::d_y_per_s, opt_.model_damping_sigma_rel, true}};
  for (const auto& q : plus) {
    VP p = vessel_;
    p.*q.member = q.relative ? p.*q.member * (1.0 + q.sigma) : p.*q.member + q.sigma;
    dyn_plus_.emplace_back(p);
  }
  g_n_ = Vector3d(0.0, 0.0, sh_.gravity_m_s2);
  P_ = initial_covariance();
  gate_incl_ = chi2_gate(2, sh_.gate_probability_inclinometer);
  gate_pos_ = chi2_gate(3, sh_.gate_probability_gnss);
  gate_head_ = chi2_gate(1, sh_.gate_probability_gnss);
  gate_vel_ = chi2_gate(2, sh_.gate_probability_gnss);
  window_ = static_cast<std::size_t>(std::max(2.0, std::ceil(sh_.buffer_s / sh_.Ts_s) + 1));
  ring_.resize(window_ + kCheckpointEvery - 1);
  pending_incl_.reserve(8);
  pending_gnss_.reserve(8);
}

InsCov Ins::initial_covariance() const {
  InsErrorVector s = InsErrorVector::Zero();
  s.segment<3>(E::kPos).setConstant(sh_.init_sigma_pos_m);
  s.segment<3>(E::kVel).setConstant(sh_.init_sigma_vel_m_s);
  // Body-frame attitude errors of a level vessel: about roll, pitch and yaw.
  s.segment<2>(E::kAtt).setConstant(sh_.init_sigma_roll_pitch_rad);
  s(E::kAtt + 2) = sh_.init_sigma_yaw_rad;
  s.segment<3>(E::kGyroBias).setConstant(sh_.init_sigma_gyro_bias_rad_s);
  s.segment<3>(E::kAccelBias).setConstant(sh_.init_sigma_accel_bias_m_s2);
  s.segment<2>(E::kCurrent).setConstant(opt_.model_aiding ? sh_.init_sigma_current_m_s : 0.0);
  // The model's velocity starts when the thruster input does (restart_model).
  s.segment<2>(E::kModelAccel)
      .setConstant(opt_.model_aiding ? opt_.init_sigma_model_accel_bias_m_s2 : 0.0);
  s.segment<3>(E::kGyroZColumn).setConstant(opt_.init_sigma_gyro_z_column);
  s.segment<4>(E::kGyroCross).setConstant(opt_.init_sigma_gyro_cross_axis);
  s.segment<2>(E::kGnssError).setConstant(opt_.gnss_correlated_sigma_horizontal_m);
  s(E::kGnssError + 2) = opt_.gnss_correlated_sigma_vertical_m;
  return s.array().square().matrix().asDiagonal();
}

void Ins::initialise(TimeNs t_ns, const InsState& x0, const InsCov& P0) {
  x_ = x0;
  x_.q_nb.normalize();
  P_ = 0.5 * (P0 + P0.transpose());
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
  e.x_prior = x_;
  e.P_prior = P_;
  e.S_prior = model_S_;
  e.imu = last_imu_;
  e.imu.t_ns = t_ns;
  e.dt = 0.0;
  if (smoothing_) {
    // A new start ends the smoother's chain: the node followed so far keeps the estimate of its
    // error from the data up to here (zero gain to the next).
    if (track_.active) {
      SmootherNode n = last_smoother_node(track_.t_ns, track_.mode, track_.x, track_.imu, track_.P);
      n.dx = track_.dx;
      done_.push_back(n);
    }
    track_.start(t_, mode_, x_, e.imu, P_);
    track_ring_[slot(0)] = track_;
  }
}

void Ins::enable_smoothing(std::function<void(const SmootherNode&)> sink) {
  smoothing_ = true;
  node_sink_ = std::move(sink);
  track_ring_.resize(ring_.size());
}

void Ins::smoothing_epoch(TimeNs t, const ImuMeasurement& imu) {
  const TimeNs half = s_to_ns(sh_.Ts_s) / 2;
  if (track_.active && t - track_.t_ns < s_to_ns(opt_.smoother_node_interval_s) - half)
    return;
  if (track_.active)
    done_.push_back(track_.close(t, P_));
  track_.start(t, mode_, x_, imu, P_);
}

void Ins::hand_on_nodes() {
  // A replay starts at the oldest buffered epoch at the earliest: nodes closed by then are final.
  const TimeNs oldest = size_ > 0 ? ring_[head_].t : t_;
  while (!done_.empty() && done_.front().t_next_ns <= oldest) {
    node_sink_(done_.front());
    done_.pop_front();
  }
}

void Ins::finish_smoothing() {
  if (!smoothing_)
    return;
  if (track_.active) {
    done_.push_back(track_.close(t_, P_));
    done_.push_back(last_smoother_node(t_, mode_, x_, last_imu_, P_));
    track_.active = false;
  }
  while (!done_.empty()) {
    node_sink_(done_.front());
    done_.pop_front();
  }
}

Ins::Epoch& Ins::push_epoch() {
  const std::size_t cap = ring_.size();
  if (size_ < cap)
    ++size_;
  else
    head_ = (head_ + 1) % cap;
  Epoch& e = epoch(static_cast<int>(size_) - 1);
  e.checkpoint = pushed_++ % kCheckpointEvery == 0;
  e.has_incl = e.has_model = false;
  e.n_gnss = 0;
  return e;
}

int Ins::find_epoch(TimeNs t) const {
  const TimeNs half = s_to_ns(sh_.Ts_s) / 2;
  for (std::size_t k = size_; k-- > size_ - std::min(size_, window_);) {
    const Epoch& e = ring_[(head_ + k) % ring_.size()];
    if (t >= e.t - half)
      return static_cast<int>(k);
  }
  return -1;
}

template <int M>
Ins::UpdateResult Ins::try_update(const Eigen::Matrix<double, M, 1>& y, const InsJacobian<M>& H,
                                  const Eigen::Matrix<double, M, M>& R, double gate, bool force,
                                  double& nis) {
  using MatNM = Eigen::Matrix<double, kInsErrorDim, M>;
  using MatMM = Eigen::Matrix<double, M, M>;
  const MatNM PHt = P_ * H.transpose();
  const MatMM Sm = H * PHt + R;
  const Eigen::LLT<MatMM> llt(Sm);
  if (llt.info() != Eigen::Success)
    return UpdateResult::kNumerical;
  nis = y.dot(llt.solve(y));
  if (!std::isfinite(nis))
    return UpdateResult::kNumerical;
  if (!force && nis > gate)
    return UpdateResult::kGated;
  const MatNM K = llt.solve(PHt.transpose()).transpose(); // P H^T S^-1
  const InsErrorVector dx = K * y;
  // Joseph form (I - K H) P (I - K H)^T + K R K^T, expanded as in the EKF: with U = P H^T and
  // V = U - K S / 2 it is P - (K V^T + V K^T), exact for any gain, O(n^2 M).
  const MatNM V = PHt - 0.5 * K * Sm;
  InsCov P = P_ - K * V.transpose() - V * K.transpose();
  InsState x = x_;
  // The reset G P G^T: G is the identity but for its attitude block.
  const Matrix3d Ga = ins_inject(x, dx).block<3, 3>(E::kAtt, E::kAtt);
  P.middleRows<3>(E::kAtt) = (Ga * P.middleRows<3>(E::kAtt)).eval();
  P.middleCols<3>(E::kAtt) = (P.middleCols<3>(E::kAtt) * Ga.transpose()).eval();
  P = (0.5 * (P + P.transpose())).eval(); // eval: the transpose aliases P
  if (!P.allFinite() || !x.p_n.allFinite() || !x.v_n.allFinite())
    return UpdateResult::kNumerical;
  if (smoothing_ && track_.active) {
    track_.update<M>(y, H, PHt, llt);
    track_.reset(Ga);
  }
  x_ = x;
  P_ = P;
  return UpdateResult::kAccepted;
}

template <int M, class Inflate>
Status Ins::gated_update(const Eigen::Matrix<double, M, 1>& y, const InsJacobian<M>& H,
                         const Eigen::Matrix<double, M, M>& R, double gate, ChannelCounters& cnt,
                         ChannelState& ch, bool first, double& nis_out,
                         Eigen::Matrix<double, M, 1>& innovation_out, Inflate inflate) {
  double nis = kNaN;
  UpdateResult r = try_update<M>(y, H, R, gate, false, nis);
  if (r == UpdateResult::kNumerical) {
    if (first)
      ++cnt.rejected_invalid;
    return Status::kRejectedInvalid;
  }
  if (first) {
    nis_out = nis;
    innovation_out = y;
  }
  if (r == UpdateResult::kGated) {
    if (!first)
      return Status::kRejectedGate;
    ++ch.consecutive_rejections;
    if (ch.consecutive_rejections <= sh_.reacquire_after) {
      ++cnt.rejected_gate;
      return Status::kRejectedGate;
    }
    // Re-acquisition, as in the EKF: widen the observed states by the innovation and accept.
    const InsCov P_before = P_;
    inflate(y);
    r = try_update<M>(y, H, R, gate, true, nis);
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

void Ins::propagate(const ImuMeasurement& prev, const ImuMeasurement& m, double dt,
                    const vessel::ThrusterInput& u, bool model) {
  // The 200 Hz samples are means centred on their time stamps: the mean of two neighbours is
  // the interval's mean rate and specific force to second order.
  const Vector3d w = 0.5 * (prev.gyro_rad_s + m.gyro_rad_s);
  const Vector3d f = 0.5 * (prev.accel_m_s2 + m.accel_m_s2);
  Eigen::Matrix2d F_model = Eigen::Matrix2d::Zero();
  Vector2d nu_m_dot = Vector2d::Zero();
  if (model)
    nu_m_dot = model_acceleration(w, u, F_model);
  if (smoothing_ && track_.active) // C <- C Phi^T (FixedPointTrack::predict), by blocks
    ins_times_transition_transpose(track_.C, x_, w, f, dt, sh_.earth_rate_n_rad_s, F_model, model,
                                   gnss_error_rate_);
  ins_propagate_covariance(P_, x_, w, f, dt, sh_.earth_rate_n_rad_s, F_model, model,
                           gnss_error_rate_); // prior
  ins_mechanise(x_, w, f, dt, g_n_, sh_.earth_rate_n_rad_s);
  ins_decay_gnss_error(x_, dt, gnss_error_rate_);
  x_.nu_m += nu_m_dot * dt;
  InsNoise q = noise_;
  q.q_m = model ? opt_.model_accel_noise_m_s_per_sqrt_s : 0.0;
  P_.diagonal() += ins_process_noise(q, dt); // P stays exactly symmetric
  ++counters_.predict_steps;
}

Status Ins::process(const ImuMeasurement& m) {
  ++counters_.imu.received;
  if (!m.gyro_rad_s.allFinite() || !m.accel_m_s2.allFinite()) {
    ++counters_.imu.rejected_invalid;
    return Status::kRejectedInvalid;
  }
  const TimeNs last = initialised_ ? t_ : last_imu_.t_ns;
  if ((initialised_ || have_imu_) && m.t_ns <= last) {
    ++counters_.imu.rejected_time;
    return Status::kRejectedTime;
  }
  if (!initialised_) {
    last_imu_ = m;
    have_imu_ = true;
    return Status::kNotInitialised;
  }
  const double dt_full = ns_to_s(m.t_ns - t_);
  if (dt_full > 1.5 * sh_.Ts_s)
    ++counters_.imu_gaps;
  const double dt = std::min(dt_full, std::max(sh_.Ts_s, sh_.max_prediction_gap_s));
  // The model runs while thruster inputs arrive (and starts again from the INS's velocity
  // after a lapse).
  const bool model = opt_.model_aiding && have_thruster_ &&
                     ns_to_s(m.t_ns - last_thruster_t_) <= opt_.model_max_input_age_s;
  propagate(last_imu_, m, dt, u_, model_running_ && model);
  t_ = m.t_ns;
  clear_epoch_outputs();
  const bool restart = model && !model_running_;
  if (restart) {
    restart_model(m);
    last_model_t_ = t_;
  }
  model_running_ = model;
  Epoch& e = push_epoch();
  e.t = t_;
  if (e.checkpoint) {
    e.x_prior = x_;
    e.P_prior = P_;
    e.S_prior = model_S_;
  }
  e.imu = m;
  e.dt = dt;
  e.u = u_;
  e.model_running = model;
  if (smoothing_) {
    smoothing_epoch(t_, m);
    track_ring_[slot(static_cast<int>(size_) - 1)] = track_;
  }
  last_imu_ = m;
  ++counters_.imu.applied;
  const TimeNs half = s_to_ns(sh_.Ts_s) / 2;
  if (model && !restart && t_ - last_model_t_ >= s_to_ns(opt_.model_interval_s) - half) {
    e.has_model = true;
    last_model_t_ = t_;
    apply_model(m, true);
  }
  apply_due_pending();
  update_mode(dt_full);
  if (smoothing_)
    hand_on_nodes();
  return Status::kApplied;
}

void Ins::clear_epoch_outputs() {
  out_.nis_imu = out_.nis_inclinometer = out_.nis_gnss_position = out_.nis_gnss_heading =
      out_.nis_gnss_velocity = kNaN;
  out_.innovation_imu.setConstant(kNaN);
  out_.innovation_inclinometer.setConstant(kNaN);
  out_.innovation_gnss_position.setConstant(kNaN);
  out_.innovation_gnss_heading.setConstant(kNaN);
  out_.innovation_gnss_velocity.setConstant(kNaN);
}

void Ins::update_mode(double dt_s) {
  const double since = ns_to_s(t_ - last_fix_t_);
  const double s_rp2 = sh_.init_sigma_roll_pitch_rad * sh_.init_sigma_roll_pitch_rad;
  const double s_y2 = sh_.init_sigma_yaw_rad * sh_.init_sigma_yaw_rad;
  const int a = E::kAtt;
  const bool settled = P_(a, a) <= s_rp2 && P_(a + 1, a + 1) <= s_rp2 && P_(a + 2, a + 2) <= s_y2;
  if (since > sh_.dead_reckoning_after_s) {
    if (mode_ != Mode::kDeadReckoning) {
      mode_ = Mode::kDeadReckoning;
      ++counters_.outages;
    }
    counters_.outage_time_s += dt_s;
  } else {
    mode_ = settled ? Mode::kAided : Mode::kInitialising;
  }
}

Status Ins::process(const InclinometerMeasurement& m) {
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
  if (!opt_.use_inclinometer)
    return Status::kIgnored;
  const TimeNs half = s_to_ns(sh_.Ts_s) / 2;
  if (have_incl_used_ && m.t_ns - last_incl_used_t_ < s_to_ns(opt_.inclinometer_interval_s) - half)
    return Status::kIgnored;
  last_incl_used_t_ = m.t_ns;
  have_incl_used_ = true;
  return route_incl(m);
}

Vector3d Ins::delayed_accel(int i) {
  // The inclinometer's low pass delays its reading by EkfOptions::inclinometer_delay_s (the
  // sensor file's time constant): compare it with the accelerometer's specific force that much
  // earlier, interpolated between the buffered samples (the oldest one if the buffer is short).
  const TimeNs t = epoch(i).t - s_to_ns(sh_.inclinometer_delay_s);
  int j = i;
  while (j > 0 && epoch(j - 1).t > t)
    --j;
  if (j == 0 || epoch(j).t <= t)
    return epoch(j).imu.accel_m_s2;
  const Epoch &a = epoch(j - 1), &b = epoch(j);
  const double w = static_cast<double>(t - a.t) / static_cast<double>(b.t - a.t);
  return (1.0 - w) * a.imu.accel_m_s2 + w * b.imu.accel_m_s2;
}

Status Ins::apply_incl(const InclinometerMeasurement& m, const Vector3d& f_incl,
                       const ImuMeasurement& imu, bool first) {
  InsJacobian<2> H;
  // The variance of the angles: the inclinometer's noise and, to first order (an angle of a
  // specific force of about g changes by df / g), the specific force's uncertainty in the
  // prediction: the accelerometer's noise, or the accelerations the centripetal model leaves
  // out.
  const bool accel = opt_.inclinometer_from_accelerometer;
  const Vector2d h = accel ? ins_h_inclinometer_accel(x_, f_incl, &H)
                           : ins_h_inclinometer(x_, imu.gyro_rad_s, sh_.gravity_m_s2, &H);
  const Vector2d y(core::wrap_angle(m.roll_rad - h(0)), m.pitch_rad - h(1));
  const double s_a =
      (accel ? sh_.accel_noise_m_s2 : opt_.inclinometer_acceleration_sigma_m_s2) / sh_.gravity_m_s2;
  const double r = sh_.inclinometer_noise_rad * sh_.inclinometer_noise_rad + s_a * s_a;
  const Eigen::Matrix2d R = Eigen::Vector2d::Constant(r).asDiagonal();
  return gated_update<2>(y, H, R, gate_incl_, counters_.inclinometer, ch_incl_, first,
                         out_.nis_inclinometer, out_.innovation_inclinometer,
                         [this, accel](const Vector2d& yy) {
                           // The states the model observes most: the accelerometer bias across
                           // gravity (an angle of g changes by db / g), or roll and pitch.
                           const double g2 = accel ? sh_.gravity_m_s2 * sh_.gravity_m_s2 : 1.0;
                           const int first = accel ? E::kAccelBias : E::kAtt;
                           for (int i = 0; i < 2; ++i)
                             P_(first + i, first + i) += yy.squaredNorm() * g2;
                         });
}

Status Ins::route_incl(const InclinometerMeasurement& m) {
  const TimeNs half = s_to_ns(sh_.Ts_s) / 2;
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
  if (e.has_incl) {
    ++counters_.inclinometer.rejected_time;
    return Status::kRejectedTime;
  }
  e.has_incl = true;
  e.incl = m;
  if (static_cast<std::size_t>(i) + 1 == size_)
    return apply_incl(m, delayed_accel(i), e.imu, true);
  late_ = true;
  replay_from(i, true);
  late_ = false;
  return last_late_status_ == Status::kApplied ? Status::kAppliedLate : last_late_status_;
}

Status Ins::apply_gnss(const GnssMeasurement& m, const Epoch& e, bool first) {
  Status best = Status::kRejectedInvalid;
  auto merge = [&best](Status s) {
    if (s == Status::kApplied || best == Status::kRejectedInvalid)
      best = s;
  };
  const Vector3d lever = sh_.gnss_lever_arm_b_m - sh_.imu_lever_arm_b_m; // antenna from the IMU
  if (m.has_position) {
    const Eigen::Matrix3d R = gnss_position_variance(m, sh_).asDiagonal();
    InsJacobian<3> H;
    // The fix's time of validity is within Ts/2 of the epoch: the antenna moves meanwhile.
    const Vector3d h =
        ins_h_position(x_, lever, &H, gnss_error_scale(m.quality)) + x_.v_n * ns_to_s(m.t_ns - e.t);
    const Vector3d y = m.p_n_m - h;
    const Status s = gated_update<3>(y, H, R, gate_pos_, counters_.gnss_position, ch_pos_, first,
                                     out_.nis_gnss_position, out_.innovation_gnss_position,
                                     [this](const Vector3d& yy) {
                                       for (int i = 0; i < 3; ++i)
                                         P_(E::kPos + i, E::kPos + i) += yy(i) * yy(i);
                                     });
    if (s == Status::kApplied) {
      last_fix_t_ = std::max(last_fix_t_, m.t_ns);
      if (ns_to_s(t_ - last_fix_t_) <= sh_.dead_reckoning_after_s)
        mode_ = Mode::kAided;
    }
    merge(s);
  }
  if (m.has_heading) {
    InsJacobian<1> H;
    Eigen::Matrix<double, 1, 1> y, R;
    y(0) = core::wrap_angle(m.heading_rad - ins_h_heading(x_, &H));
    R(0) = gnss_heading_variance(m, sh_);
    merge(gated_update<1>(y, H, R, gate_head_, counters_.gnss_heading, ch_head_, first,
                          out_.nis_gnss_heading, out_.innovation_gnss_heading,
                          [this](const Eigen::Matrix<double, 1, 1>& yy) {
                            // A yaw error about {n}'s down axis, seen in {b}.
                            const Vector3d d = x_.R_nb().transpose().col(2);
                            P_.block<3, 3>(E::kAtt, E::kAtt) += yy(0) * yy(0) * d * d.transpose();
                          }));
  }
  if (m.has_velocity) {
    InsJacobian<2> H;
    const Vector2d y = m.v_n_m_s - ins_h_velocity(x_, lever, e.imu.gyro_rad_s, &H);
    const Eigen::Matrix2d R =
        Eigen::Vector2d::Constant(gnss_velocity_variance(m, sh_)).asDiagonal();
    merge(gated_update<2>(y, H, R, gate_vel_, counters_.gnss_velocity, ch_vel_, first,
                          out_.nis_gnss_velocity, out_.innovation_gnss_velocity,
                          [this](const Vector2d& yy) {
                            for (int i = 0; i < 3; ++i)
                              P_(E::kVel + i, E::kVel + i) += yy.squaredNorm();
                          }));
  }
  return best;
}

Vector3d Ins::gnss_error_scale(FixQuality q) const {
  // The correlated error grows with the fix's noise: its RTK-fixed size times the quality's
  // sigma over the fixed one's (the position table), per axis.
  const auto& fixed = sh_.gnss_position_noise[static_cast<int>(FixQuality::kRtkFixed)];
  const auto& here = sh_.gnss_position_noise[static_cast<int>(q)];
  const double h = fixed.horizontal_m > 0.0 ? here.horizontal_m / fixed.horizontal_m : 1.0;
  const double v = fixed.vertical_m > 0.0 ? here.vertical_m / fixed.vertical_m : 1.0;
  return {h, h, v};
}

Status Ins::process(const GnssMeasurement& m) {
  // Validate each part once, here; invalid parts are dropped and counted.
  Status why = Status::kRejectedInvalid;
  const std::optional<GnssMeasurement> admitted =
      admit_gnss_epoch(m, sh_, last_gnss_t_, counters_, why);
  if (!admitted)
    return why;
  const GnssMeasurement& v = *admitted;
  if (!initialised_)
    return try_initialise(v) ? Status::kApplied : Status::kNotInitialised;
  return route_gnss(v);
}

Status Ins::route_gnss(const GnssMeasurement& m) {
  const TimeNs half = s_to_ns(sh_.Ts_s) / 2;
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
    return apply_gnss(m, *e, true);
  late_ = true;
  replay_from(i, false);
  late_ = false;
  return last_late_status_ == Status::kApplied ? Status::kAppliedLate : last_late_status_;
}

void Ins::replay_from(int i, bool late_is_incl) {
  // Epoch i's newest measurement is the late one; everything else is applied again silently on
  // the way back to the present, as the on-time run applied it, from the checkpoint at or
  // before epoch i.
  int c = i;
  while (!epoch(c).checkpoint)
    --c;
  ++counters_.replays;
  counters_.replayed_epochs += size_ - static_cast<std::size_t>(c);
  const Estimate out_keep = out_;
  last_late_status_ = Status::kRejectedInvalid;
  const std::uint64_t steps = counters_.predict_steps;
  const vessel::ThrusterInput u_now = u_;
  for (int j = c; j < static_cast<int>(size_); ++j) {
    Epoch& e = epoch(j);
    u_ = e.u; // the input of that epoch (the model's parameter sensitivity)
    if (j == c) {
      x_ = e.x_prior;
      P_ = e.P_prior;
      model_S_ = e.S_prior;
      if (smoothing_) {
        // The nodes closed after this epoch are closed again on the way.
        track_ = track_ring_[slot(j)];
        while (!done_.empty() && done_.back().t_next_ns > e.t)
          done_.pop_back();
      }
    } else {
      const Epoch& prev = epoch(j - 1);
      // The model ran over this step if it ran at both ends, and started here if only here.
      propagate(prev.imu, e.imu, e.dt, prev.u, prev.model_running && e.model_running);
      if (e.model_running && !prev.model_running)
        restart_model(e.imu);
      if (e.checkpoint) {
        e.x_prior = x_;
        e.P_prior = P_;
        e.S_prior = model_S_;
      }
      if (smoothing_) {
        smoothing_epoch(e.t, e.imu);
        track_ring_[slot(j)] = track_;
      }
    }
    const bool here = j == i;
    if (e.has_model)
      apply_model(e.imu, false);
    if (e.has_incl) {
      const bool first = here && late_is_incl;
      const Status s = apply_incl(e.incl, delayed_accel(j), e.imu, first);
      if (first)
        last_late_status_ = s;
    }
    for (int g = 0; g < e.n_gnss; ++g) {
      const bool first = here && !late_is_incl && g + 1 == e.n_gnss;
      const Status s = apply_gnss(e.gnss[static_cast<std::size_t>(g)], e, first);
      if (first)
        last_late_status_ = s;
    }
  }
  u_ = u_now;
  counters_.predict_steps = steps; // the replay's steps are counted in replayed_epochs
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

void Ins::apply_due_pending() {
  const TimeNs half = s_to_ns(sh_.Ts_s) / 2;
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

bool Ins::try_initialise(const GnssMeasurement& m) {
  if (!m.has_position || !have_incl_ || !have_imu_)
    return false;
  if (sh_.init_requires_heading && !m.has_heading)
    return false;
  // Roll and pitch as the inclinometer reads them, yaw from the heading, the horizontal
  // velocity of the fix, the IMU from the antenna, moved to the last IMU sample's time.
  InsState x0;
  const double yaw = m.has_heading ? m.heading_rad : 0.0;
  const Matrix3d R = core::R_nb(last_incl_.roll_rad, last_incl_.pitch_rad, yaw);
  x0.q_nb = Eigen::Quaterniond(R);
  if (m.has_velocity)
    x0.v_n.head<2>() = m.v_n_m_s;
  x0.p_n = m.p_n_m - R * (sh_.gnss_lever_arm_b_m - sh_.imu_lever_arm_b_m) +
           x0.v_n * ns_to_s(last_imu_.t_ns - m.t_ns);
  x0.b_g = sh_.initial_gyro_bias_rad_s;
  x0.b_a = sh_.initial_accel_bias_m_s2;
  if (opt_.model_aiding) // the current's states exist with the model aiding only
    x0.c_n = Vector2d(sh_.init_current_north_m_s, sh_.init_current_east_m_s);
  initialise(last_imu_.t_ns, x0, initial_covariance());
  ++counters_.gnss_position.applied;
  return true;
}

Estimate Ins::estimate() const {
  Estimate e;
  estimate(e);
  return e;
}

void Ins::estimate(Estimate& e) const {
  e = out_;
  e.t_ns = t_;
  e.mode = initialised_ ? mode_ : Mode::kUninitialised;
  e.x.setZero();
  e.sigma.setConstant(kNaN);
  e.P_pos.setConstant(kNaN);
  e.P_att.setConstant(kNaN);
  e.P_vel.setConstant(kNaN);
  e.P_pos_att.setConstant(kNaN);
  e.time_since_fix_s = kNaN;
  if (!initialised_)
    return;
  ins_estimate(x_, P_, last_imu_, sh_, e);
  e.time_since_fix_s = ns_to_s(t_ - last_fix_t_);
}

void ins_estimate(const InsState& x, const InsCov& P, const ImuMeasurement& imu,
                  const EkfOptions& sh, Estimate& e) {
  const Matrix3d R = x.R_nb();
  const Vector3d l = sh.imu_lever_arm_b_m; // the IMU from the CG
  // The body rate of {b} relative to {n}, and the IMU's body velocity and acceleration.
  const Vector3d w = x.rate(imu.gyro_rad_s) - R.transpose() * sh.earth_rate_n_rad_s;
  const Vector3d v_b = R.transpose() * x.v_n;
  const Vector3d a_n = R * (imu.accel_m_s2 - x.b_a) + Vector3d(0.0, 0.0, sh.gravity_m_s2);
  const Vector3d att = core::euler_from_R(R);
  e.x.segment<3>(S::kPos) = x.p_n - R * l;
  e.x.segment<3>(S::kAtt) = att;
  e.x.segment<3>(S::kVel) = v_b - w.cross(l);
  e.x.segment<3>(S::kRate) = w;
  e.x.segment<3>(S::kAcc) = R.transpose() * a_n - w.cross(v_b); // d/dt of v_b
  e.x.segment<3>(S::kGyroBias) = x.b_g;
  e.x.segment<3>(S::kAccelBias) = x.b_a;
  e.x.segment<2>(S::kCurrent) = x.c_n;
  e.sigma.segment<2>(S::kCurrent) = P.diagonal().segment<2>(E::kCurrent).cwiseMax(0.0).cwiseSqrt();
  // Covariances in the estimate's parametrisation, to first order:
  //   CG position: dp + A dtheta, A = R [l x];  Euler angles: T dtheta, T = T_nb (the body-rate
  //   map);  body velocity: B dv + C dtheta, B = R^T, C = [(R^T v_n) x];
  // each a map of two 3x3 blocks of P, J P J^T by those blocks.
  const Matrix3d A = R * core::skew(l);
  const Matrix3d T =
      std::abs(att(1)) < core::kMaxPitchForT ? core::T_nb(att(0), att(1)) : Matrix3d::Zero().eval();
  const Matrix3d B = R.transpose();
  const Matrix3d C = core::skew(v_b);
  const Matrix3d Ppp = P.block<3, 3>(E::kPos, E::kPos);
  const Matrix3d Ppa = P.block<3, 3>(E::kPos, E::kAtt);
  const Matrix3d Paa = P.block<3, 3>(E::kAtt, E::kAtt);
  const Matrix3d Pvv = P.block<3, 3>(E::kVel, E::kVel);
  const Matrix3d Pva = P.block<3, 3>(E::kVel, E::kAtt);
  const Matrix3d A_Pap = A * Ppa.transpose();
  e.P_pos = Ppp + A_Pap + A_Pap.transpose() + A * Paa * A.transpose();
  e.P_att = T * Paa * T.transpose();
  const Matrix3d B_Pva_Ct = B * Pva * C.transpose();
  e.P_vel = B * Pvv * B.transpose() + B_Pva_Ct + B_Pva_Ct.transpose() + C * Paa * C.transpose();
  e.P_pos_att = (Ppa + A * Paa) * T.transpose();
  e.sigma.segment<3>(S::kPos) = e.P_pos.diagonal().cwiseMax(0.0).cwiseSqrt();
  e.sigma.segment<3>(S::kAtt) = e.P_att.diagonal().cwiseMax(0.0).cwiseSqrt();
  e.sigma.segment<3>(S::kVel) = e.P_vel.diagonal().cwiseMax(0.0).cwiseSqrt();
  // The rate's error: its bias's and one sample's noise.
  e.sigma.segment<3>(S::kRate) =
      (P.diagonal().segment<3>(E::kGyroBias).array() + sh.gyro_noise_rad_s * sh.gyro_noise_rad_s)
          .sqrt()
          .matrix();
  e.sigma.segment<3>(S::kGyroBias) =
      P.diagonal().segment<3>(E::kGyroBias).cwiseMax(0.0).cwiseSqrt();
  e.sigma.segment<3>(S::kAccelBias) =
      P.diagonal().segment<3>(E::kAccelBias).cwiseMax(0.0).cwiseSqrt();
}

Estimate smoothed_estimate(const SmootherNode& node, const SmoothedError& s,
                           const EkfOptions& shared) {
  InsState x;
  InsCov P;
  smoothed_state(node, s, x, P);
  Estimate e;
  e.t_ns = node.t_ns;
  e.mode = node.mode;
  ins_estimate(x, P, node.imu, shared, e);
  return e;
}

} // namespace asvnav::filter
