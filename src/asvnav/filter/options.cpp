#include "asvnav/filter/options.h"

#include <cmath>
#include <cstddef>
#include <string>

#include "asvnav/core/error.h"

namespace asvnav::filter {

namespace {

// The checks of validate(): each names the option.
void check(bool ok, const char* name, const char* want) {
  if (!ok)
    throw ConfigError(std::string("EKF options: ") + name + " must be " + want);
}
void nonneg(double v, const char* name) {
  check(std::isfinite(v) && v >= 0.0, name, "finite and >= 0");
}
void positive(double v, const char* name) {
  check(std::isfinite(v) && v > 0.0, name, "finite and > 0");
}
void probability(double p, const char* name) {
  check(p > 0.0 && p < 1.0, name, "in (0, 1)");
}

} // namespace

void validate(const EkfOptions& o) {
  check(std::isfinite(o.Ts_s) && o.Ts_s > 0.0 && o.Ts_s <= 1.0, "Ts_s", "in (0, 1] s");
  positive(o.gravity_m_s2, "gravity_m_s2");
  nonneg(o.pos_noise_m_per_sqrt_s, "pos_noise_m_per_sqrt_s");
  nonneg(o.pos_noise_down_m_per_sqrt_s, "pos_noise_down_m_per_sqrt_s");
  nonneg(o.att_noise_rad_per_sqrt_s, "att_noise_rad_per_sqrt_s");
  nonneg(o.vel_noise_m_s_per_sqrt_s, "vel_noise_m_s_per_sqrt_s");
  nonneg(o.rate_noise_rad_s_per_sqrt_s, "rate_noise_rad_s_per_sqrt_s");
  nonneg(o.accel_disturbance_m_s2, "accel_disturbance_m_s2");
  nonneg(o.ang_accel_disturbance_rad_s2, "ang_accel_disturbance_rad_s2");
  nonneg(o.model_error_accel_sigma_m_s2, "model_error_accel_sigma_m_s2");
  nonneg(o.model_error_heave_sigma_m_s2, "model_error_heave_sigma_m_s2");
  positive(o.model_error_accel_time_s, "model_error_accel_time_s");
  nonneg(o.model_error_roll_pitch_sigma_rad_s2, "model_error_roll_pitch_sigma_rad_s2");
  positive(o.model_error_roll_pitch_time_s, "model_error_roll_pitch_time_s");
  nonneg(o.model_error_yaw_sigma_rad_s2, "model_error_yaw_sigma_rad_s2");
  positive(o.model_error_yaw_time_s, "model_error_yaw_time_s");
  positive(o.wave_noise_window_s, "wave_noise_window_s");
  check(o.wave_noise_min_scale > 0.0 && o.wave_noise_min_scale <= 1.0, "wave_noise_min_scale",
        "in (0, 1]");
  positive(o.wave_noise_full_fraction, "wave_noise_full_fraction");
  nonneg(o.gyro_bias_rw_rad_s_per_sqrt_s, "gyro_bias_rw_rad_s_per_sqrt_s");
  nonneg(o.accel_bias_rw_m_s2_per_sqrt_s, "accel_bias_rw_m_s2_per_sqrt_s");
  nonneg(o.heave_reference_rw_m_per_sqrt_s, "heave_reference_rw_m_per_sqrt_s");
  nonneg(o.current_rw_m_s_per_sqrt_s, "current_rw_m_s_per_sqrt_s");
  nonneg(o.init_sigma_current_m_s, "init_sigma_current_m_s");
  nonneg(o.inclinometer_delay_s, "inclinometer_delay_s");
  positive(o.inclinometer_colored_rate_per_s, "inclinometer_colored_rate_per_s");
  nonneg(o.inclinometer_colored_sigma_rad, "inclinometer_colored_sigma_rad");
  check(std::isfinite(o.inclinometer_colored_gain_now), "inclinometer_colored_gain_now", "finite");
  check(std::isfinite(o.inclinometer_colored_gain_previous), "inclinometer_colored_gain_previous",
        "finite");
  positive(o.gyro_noise_rad_s, "gyro_noise_rad_s");
  positive(o.accel_noise_m_s2, "accel_noise_m_s2");
  positive(o.inclinometer_noise_rad, "inclinometer_noise_rad");
  positive(o.gnss_heading_noise_rad, "gnss_heading_noise_rad");
  positive(o.gnss_velocity_noise_m_s, "gnss_velocity_noise_m_s");
  for (std::size_t q = 1; q < o.gnss_position_noise.size(); ++q) {
    positive(o.gnss_position_noise[q].horizontal_m, "gnss_position_noise horizontal_m");
    positive(o.gnss_position_noise[q].vertical_m, "gnss_position_noise vertical_m");
  }
  nonneg(o.gnss_min_sigma_m, "gnss_min_sigma_m");
  check(static_cast<int>(o.gnss_min_quality) >= static_cast<int>(FixQuality::kAutonomous) &&
            static_cast<int>(o.gnss_min_quality) <= static_cast<int>(FixQuality::kRtkFixed),
        "gnss_min_quality", "a fix quality (autonomous .. RTK fixed)");
  check(o.gnss_lever_arm_b_m.allFinite(), "gnss_lever_arm_b_m", "finite");
  check(o.imu_lever_arm_b_m.allFinite(), "imu_lever_arm_b_m", "finite");
  probability(o.gate_probability_imu, "gate_probability_imu");
  probability(o.gate_probability_inclinometer, "gate_probability_inclinometer");
  probability(o.gate_probability_gnss, "gate_probability_gnss");
  check(o.reacquire_after >= 1, "reacquire_after", ">= 1");
  positive(o.dead_reckoning_after_s, "dead_reckoning_after_s");
  check(std::isfinite(o.buffer_s) && o.buffer_s >= 0.0 && o.buffer_s <= 60.0, "buffer_s",
        "in [0, 60] s");
  nonneg(o.max_prediction_gap_s, "max_prediction_gap_s");
  check(o.initial_gyro_bias_rad_s.allFinite(), "initial_gyro_bias_rad_s", "finite");
  check(o.initial_accel_bias_m_s2.allFinite(), "initial_accel_bias_m_s2", "finite");
  positive(o.init_sigma_pos_m, "init_sigma_pos_m");
  positive(o.init_sigma_roll_pitch_rad, "init_sigma_roll_pitch_rad");
  positive(o.init_sigma_yaw_rad, "init_sigma_yaw_rad");
  positive(o.init_sigma_vel_m_s, "init_sigma_vel_m_s");
  positive(o.init_sigma_rate_rad_s, "init_sigma_rate_rad_s");
  positive(o.init_sigma_accel_m_s2, "init_sigma_accel_m_s2");
  positive(o.init_sigma_ang_accel_rad_s2, "init_sigma_ang_accel_rad_s2");
  positive(o.init_sigma_gyro_bias_rad_s, "init_sigma_gyro_bias_rad_s");
  positive(o.init_sigma_accel_bias_m_s2, "init_sigma_accel_bias_m_s2");
  nonneg(o.init_sigma_heave_reference_m, "init_sigma_heave_reference_m");
}

} // namespace asvnav::filter
