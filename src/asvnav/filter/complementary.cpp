#include "asvnav/filter/complementary.h"

#include <cmath>

#include "asvnav/core/rotation.h"

namespace asvnav::filter {

using S = StateID;

ComplementaryFilter::ComplementaryFilter(const Options& opt) : opt_(opt) {}

Status ComplementaryFilter::process(const ImuMeasurement& m) {
  ++counters_.imu.received;
  if (!m.gyro_rad_s.allFinite() || !m.accel_m_s2.allFinite()) {
    ++counters_.imu.rejected_invalid;
    return Status::kRejectedInvalid;
  }
  if (have_imu_ && m.t_ns <= t_) {
    ++counters_.imu.rejected_time;
    return Status::kRejectedTime;
  }
  const double dt = have_imu_ ? ns_to_s(m.t_ns - t_) : 0.0;
  rate_ = m.gyro_rad_s - opt_.gyro_bias_rad_s;
  if (have_incl_ && dt > 0.0 && dt < 1.0 && std::abs(att_(1)) < 1.5) {
    // Euler rates from body rates (thesis eq. 2.9); eq. 4.7 integrates them.
    att_ += core::T_nb(att_(0), att_(1)) * rate_ * dt;
    att_(2) = core::wrap_angle(att_(2));
  }
  t_ = m.t_ns;
  have_imu_ = true;
  ++counters_.imu.applied;
  return Status::kApplied;
}

Status ComplementaryFilter::process(const InclinometerMeasurement& m) {
  ++counters_.inclinometer.received;
  if (!std::isfinite(m.roll_rad) || !std::isfinite(m.pitch_rad)) {
    ++counters_.inclinometer.rejected_invalid;
    return Status::kRejectedInvalid;
  }
  if (have_incl_ && m.t_ns <= t_incl_) {
    ++counters_.inclinometer.rejected_time;
    return Status::kRejectedTime;
  }
  if (!have_incl_) {
    att_(0) = m.roll_rad;
    att_(1) = m.pitch_rad;
  } else {
    const double a = opt_.kp_roll_pitch_s / (opt_.Ts_s + opt_.kp_roll_pitch_s); // eq. 4.8
    att_(0) = a * att_(0) + (1.0 - a) * m.roll_rad;
    att_(1) = a * att_(1) + (1.0 - a) * m.pitch_rad;
  }
  t_incl_ = m.t_ns;
  have_incl_ = true;
  ++counters_.inclinometer.applied;
  return Status::kApplied;
}

Status ComplementaryFilter::process(const GnssMeasurement& m) {
  if (m.has_position)
    ++counters_.gnss_position.received;
  if (m.has_heading)
    ++counters_.gnss_heading.received;
  if (m.has_velocity)
    ++counters_.gnss_velocity.received;
  if (have_gnss_t_ && m.t_ns <= t_gnss_) {
    if (m.has_position)
      ++counters_.gnss_position.rejected_time;
    if (m.has_heading)
      ++counters_.gnss_heading.rejected_time;
    if (m.has_velocity)
      ++counters_.gnss_velocity.rejected_time;
    return Status::kRejectedTime;
  }
  t_gnss_ = m.t_ns;
  have_gnss_t_ = true;
  Status st = Status::kRejectedInvalid;
  const bool fix = m.quality != FixQuality::kNone;
  if (!fix)
    ++counters_.gnss_no_fix;
  if (m.has_heading) {
    if (std::isfinite(m.heading_rad)) {
      if (!have_heading_) {
        att_(2) = core::wrap_angle(m.heading_rad);
      } else {
        const double T = std::max(ns_to_s(m.t_ns - t_heading_), opt_.Ts_s);
        const double a = opt_.kp_heading_s / (T + opt_.kp_heading_s);
        att_(2) = core::wrap_angle(att_(2) + (1.0 - a) * core::wrap_angle(m.heading_rad - att_(2)));
      }
      t_heading_ = m.t_ns;
      have_heading_ = true;
      ++counters_.gnss_heading.applied;
      st = Status::kApplied;
    } else {
      ++counters_.gnss_heading.rejected_invalid;
    }
  }
  if (m.has_position) {
    if (fix && m.p_n_m.allFinite()) {
      pos_ = m.p_n_m - core::R_nb(att_) * opt_.gnss_lever_arm_b_m;
      t_fix_ = m.t_ns;
      have_fix_ = true;
      ++counters_.gnss_position.applied;
      st = Status::kApplied;
    } else {
      ++counters_.gnss_position.rejected_invalid;
    }
  }
  if (m.has_velocity) {
    if (fix && m.v_n_m_s.allFinite()) {
      v_ne_ = m.v_n_m_s;
      ++counters_.gnss_velocity.applied;
      st = Status::kApplied;
    } else {
      ++counters_.gnss_velocity.rejected_invalid;
    }
  }
  return st;
}

Status ComplementaryFilter::process(const ThrusterMeasurement& m) {
  ++counters_.thruster.received;
  ++counters_.thruster.applied;
  (void)m;
  return Status::kIgnored;
}

Estimate ComplementaryFilter::estimate() const {
  Estimate e;
  estimate(e);
  return e;
}

void ComplementaryFilter::estimate(Estimate& e) const {
  e = Estimate{}; // the fields this filter does not know keep their defaults
  e.t_ns = t_;
  e.mode = !initialised()                               ? Mode::kUninitialised
           : (have_fix_ && ns_to_s(t_ - t_fix_) <= 1.0) ? Mode::kAided
                                                        : Mode::kDeadReckoning;
  e.x.segment<3>(S::kPos) = pos_;
  e.x.segment<3>(S::kAtt) = att_;
  const Vector3d v_n(v_ne_(0), v_ne_(1), 0.0);
  e.x.segment<3>(S::kVel) = core::R_nb(att_).transpose() * v_n;
  e.x.segment<3>(S::kRate) = rate_;
  e.x.segment<3>(S::kGyroBias) = opt_.gyro_bias_rad_s;
  if (have_fix_)
    e.time_since_fix_s = ns_to_s(t_ - t_fix_);
}

} // namespace asvnav::filter
