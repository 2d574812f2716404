#include "asvnav/filter/options.h"

#include <cmath>
#include <cstdio>
#include <string>
#include <type_traits>

#include "asvnav/core/error.h"
#include "asvnav/core/types.h"

namespace asvnav::filter {

bool OptionRange::contains(double v) const {
  if (std::isnan(v))
    return false;
  const bool above = lo_open ? v > lo : v >= lo;
  const bool below = hi_open ? v < hi : v <= hi;
  return above && below;
}

namespace {

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.10g", v);
  return b;
}

} // namespace

std::string OptionRange::text() const {
  const bool no_hi = std::isinf(hi);
  if (no_hi && std::isinf(lo))
    return "finite";
  std::string t = lo_open ? (no_hi ? "> " : "(") : (no_hi ? ">= " : "[");
  t += num(lo);
  if (no_hi)
    return t;
  t += ", ";
  t += num(hi);
  t += hi_open ? ")" : "]";
  return t;
}

std::string option_value_error(double v, const OptionRange& range) {
  if (!std::isfinite(v))
    return "value must be finite, got " + num(v);
  if (!range.contains(v))
    return "value " + num(v) + " out of range " + range.text();
  return {};
}

namespace {

// Ranges in the file's unit.
constexpr OptionRange closed(double lo, double hi) {
  return {lo, hi, false, false};
}
constexpr OptionRange positive() {
  return {0.0, kInf, true, false};
}
constexpr OptionRange nonneg() {
  return {0.0, kInf, false, false};
}
constexpr OptionRange kAny{};

// Unit conversions file -> SI.
constexpr double kSi = 1.0;
constexpr double kDeg = kDegToRad;
constexpr double kDegPerH = deg_per_h_to_rad_per_s(1.0);
constexpr double kMg = mg_to_m_per_s2(1.0);

template <auto M> OptionRef ekf(EkfOptions& o) {
  return &(o.*M);
}
template <std::size_t Q, double GnssQualityNoise::*M> OptionRef gnss_noise(EkfOptions& o) {
  return &(o.gnss_position_noise[Q].*M);
}
template <auto M> OptionRef cf(ComplementaryOptions& o) {
  return &(o.*M);
}
template <auto M> OptionRef ins(InsOptions& o) {
  return &(o.*M);
}

using K = OptionKey<EkfOptions>;
using E = EkfOptions;
using N = GnssQualityNoise;

const K kEkfKeys[] = {
    {"Ts_s", "Ts_s", ekf<&E::Ts_s>, kSi, closed(1e-4, 0.1),
     "filter step = vessel model step [s] (thesis 5.1: 200 Hz)"},
    {"gravity_m_s2", "gravity_m_s2", ekf<&E::gravity_m_s2>, kSi, closed(9.7, 9.9),
     "gravity [m/s^2]; without the key: WGS84 normal gravity at the GNSS origin"},
    {"earth_rate_n_rad_s", "earth_rate_n_rad_s", ekf<&E::earth_rate_n_rad_s>, kSi,
     closed(-1e-4, 1e-4),
     "Earth's rotation in {n} [rad/s]; without the key: at the GNSS origin's latitude"},
    {"inclinometer_specific_force", "inclinometer_specific_force",
     ekf<&E::inclinometer_specific_force>, kSi, kAny,
     "roll/pitch as angles of the specific force (false: thesis eq. 5.13, the attitude)"},
    {"inclinometer_delay_s", "inclinometer_delay_s", ekf<&E::inclinometer_delay_s>, kSi,
     closed(0.0, 1.0), "group delay of the inclinometer's low pass [s]"},
    {"midpoint_kinematics", "midpoint_kinematics", ekf<&E::midpoint_kinematics>, kSi, kAny,
     "eta advanced with the midpoint velocity (false: thesis eq. 5.6's Euler step)"},
    {"coriolis", "coriolis", ekf<&E::coriolis>, kSi, kAny,
     "Coriolis and centripetal terms C(nu_r) nu_r in the model (thesis eq. 3.1)"},
    // Process noise (thesis eq. 4.12), continuous densities: Q = q^2 Ts.
    {"process_noise.pos_m_per_sqrt_s", "pos_noise_m_per_sqrt_s", ekf<&E::pos_noise_m_per_sqrt_s>,
     kSi, closed(0, 10), "north and east position [m/sqrt(s)]"},
    {"process_noise.pos_down_m_per_sqrt_s", "pos_noise_down_m_per_sqrt_s",
     ekf<&E::pos_noise_down_m_per_sqrt_s>, kSi, closed(0, 10), "down position [m/sqrt(s)]"},
    {"process_noise.att_rad_per_sqrt_s", "att_noise_rad_per_sqrt_s",
     ekf<&E::att_noise_rad_per_sqrt_s>, kSi, closed(0, 1), "attitude [rad/sqrt(s)]"},
    {"process_noise.vel_m_s_per_sqrt_s", "vel_noise_m_s_per_sqrt_s",
     ekf<&E::vel_noise_m_s_per_sqrt_s>, kSi, closed(0, 10), "velocity [m/s/sqrt(s)]"},
    {"process_noise.rate_rad_s_per_sqrt_s", "rate_noise_rad_s_per_sqrt_s",
     ekf<&E::rate_noise_rad_s_per_sqrt_s>, kSi, closed(0, 10), "angular rate [rad/s/sqrt(s)]"},
    {"process_noise.accel_disturbance_m_s2", "accel_disturbance_m_s2",
     ekf<&E::accel_disturbance_m_s2>, kSi, closed(0, 100),
     "white part of the nu_dot rows, per step (heave: wave-scaled) [m/s^2]"},
    {"process_noise.ang_accel_disturbance_rad_s2", "ang_accel_disturbance_rad_s2",
     ekf<&E::ang_accel_disturbance_rad_s2>, kSi, closed(0, 100),
     "white part of the angular nu_dot rows, per step [rad/s^2]"},
    {"process_noise.gyro_bias_rw_rad_s_per_sqrt_s", "gyro_bias_rw_rad_s_per_sqrt_s",
     ekf<&E::gyro_bias_rw_rad_s_per_sqrt_s>, kSi, closed(0, 1),
     "gyro bias random walk (thesis eq. 5.21) [rad/s/sqrt(s)]"},
    {"process_noise.accel_bias_rw_m_s2_per_sqrt_s", "accel_bias_rw_m_s2_per_sqrt_s",
     ekf<&E::accel_bias_rw_m_s2_per_sqrt_s>, kSi, closed(0, 1),
     "accelerometer bias random walk (thesis eq. 5.21) [m/s^2/sqrt(s)]"},
    {"process_noise.heave_reference_rw_m_per_sqrt_s", "heave_reference_rw_m_per_sqrt_s",
     ekf<&E::heave_reference_rw_m_per_sqrt_s>, kSi, closed(0, 1),
     "random walk of the water level (draught, tide), shared by the heave equilibrium and "
     "the down position [m/sqrt(s)]"},
    // Model error: first-order Gauss-Markov per axis (docs/filter.md).
    {"model_error.accel_sigma_m_s2", "model_error_accel_sigma_m_s2",
     ekf<&E::model_error_accel_sigma_m_s2>, kSi, closed(0, 100),
     "stationary sigma, surge and sway [m/s^2]"},
    {"model_error.heave_sigma_m_s2", "model_error_heave_sigma_m_s2",
     ekf<&E::model_error_heave_sigma_m_s2>, kSi, closed(0, 100), "stationary sigma, heave [m/s^2]"},
    {"model_error.accel_time_s", "model_error_accel_time_s", ekf<&E::model_error_accel_time_s>, kSi,
     closed(1e-3, 1e6), "time constant, surge, sway and heave [s]"},
    {"model_error.roll_pitch_sigma_rad_s2", "model_error_roll_pitch_sigma_rad_s2",
     ekf<&E::model_error_roll_pitch_sigma_rad_s2>, kSi, closed(0, 100),
     "stationary sigma, roll and pitch [rad/s^2]"},
    {"model_error.roll_pitch_time_s", "model_error_roll_pitch_time_s",
     ekf<&E::model_error_roll_pitch_time_s>, kSi, closed(1e-3, 1e6),
     "time constant, roll and pitch [s]"},
    {"model_error.yaw_sigma_rad_s2", "model_error_yaw_sigma_rad_s2",
     ekf<&E::model_error_yaw_sigma_rad_s2>, kSi, closed(0, 100), "stationary sigma, yaw [rad/s^2]"},
    {"model_error.yaw_time_s", "model_error_yaw_time_s", ekf<&E::model_error_yaw_time_s>, kSi,
     closed(1e-3, 1e6), "time constant, yaw [s]"},
    // Water current: two random-walk states in {n} (docs/filter.md, "Water current").
    {"water_current.enabled", "water_current", ekf<&E::water_current>, kSi, kAny,
     "estimate the current (false: the damping acts on nu, thesis eq. 5.8)"},
    {"water_current.rw_m_s_per_sqrt_s", "current_rw_m_s_per_sqrt_s",
     ekf<&E::current_rw_m_s_per_sqrt_s>, kSi, closed(0, 1), "random walk [m/s/sqrt(s)]"},
    {"water_current.init_sigma_m_s", "init_sigma_current_m_s", ekf<&E::init_sigma_current_m_s>, kSi,
     closed(0, 10), "initial sigma [m/s]"},
    {"water_current.init_north_m_s", "init_current_north_m_s", ekf<&E::init_current_north_m_s>, kSi,
     closed(-10, 10), "initial estimate, north [m/s]"},
    {"water_current.init_east_m_s", "init_current_east_m_s", ekf<&E::init_current_east_m_s>, kSi,
     closed(-10, 10), "initial estimate, east [m/s]"},
    {"water_current.start_bank.enabled", "current_bank", ekf<&E::current_bank>, kSi, kAny,
     "start with a bank of EKFs over the current's initial sigma"},
    {"water_current.start_bank.duration_s", "current_bank_s", ekf<&E::current_bank_s>, kSi,
     closed(0, 600), "time from the initialisation to the bank's collapse [s]"},
    // Sea-state-adaptive wave noise (docs/filter.md, "Adaptive wave noise").
    {"adaptive_wave_noise.enabled", "adaptive_wave_noise", ekf<&E::adaptive_wave_noise>, kSi, kAny,
     "scale the wave-driven noise by the estimated sea state"},
    {"adaptive_wave_noise.window_s", "wave_noise_window_s", ekf<&E::wave_noise_window_s>, kSi,
     closed(1e-2, 1e5), "averaging window of the roll/pitch model-error variance [s]"},
    {"adaptive_wave_noise.min_scale", "wave_noise_min_scale", ekf<&E::wave_noise_min_scale>, kSi,
     closed(1e-6, 1.0), "smallest variance scale (calm water)"},
    {"adaptive_wave_noise.full_fraction", "wave_noise_full_fraction",
     ekf<&E::wave_noise_full_fraction>, kSi, closed(1e-3, 1e3),
     "fraction of the configured variance that gives scale 1"},
    // Inclinometer colored noise (thesis eq. 5.14-5.18).
    {"inclinometer_colored.enabled", "inclinometer_colored", ekf<&E::inclinometer_colored>, kSi,
     kAny, "add the Gauss-Markov states of the inclinometer noise"},
    {"inclinometer_colored.rate_per_s", "inclinometer_colored_rate_per_s",
     ekf<&E::inclinometer_colored_rate_per_s>, kSi, closed(1e-3, 1e5), "rate beta = 1/tau [1/s]"},
    {"inclinometer_colored.sigma_deg", "inclinometer_colored_sigma_rad",
     ekf<&E::inclinometer_colored_sigma_rad>, kDeg, closed(0, 10), "stationary sigma [deg]"},
    {"inclinometer_colored.gain_now", "inclinometer_colored_gain_now",
     ekf<&E::inclinometer_colored_gain_now>, kSi, closed(-10, 10), "weight of s_k"},
    {"inclinometer_colored.gain_previous", "inclinometer_colored_gain_previous",
     ekf<&E::inclinometer_colored_gain_previous>, kSi, closed(-10, 10), "weight of s_{k-1}"},
    // Measurement noise, 1 sigma of one 200 Hz sample (thesis app. D).
    {"measurement_noise.gyro_rad_s", "gyro_noise_rad_s", ekf<&E::gyro_noise_rad_s>, kSi, positive(),
     "gyro [rad/s]"},
    {"measurement_noise.accel_m_s2", "accel_noise_m_s2", ekf<&E::accel_noise_m_s2>, kSi, positive(),
     "accelerometer [m/s^2]"},
    {"measurement_noise.inclinometer_deg", "inclinometer_noise_rad",
     ekf<&E::inclinometer_noise_rad>, kDeg, positive(), "inclinometer roll and pitch [deg]"},
    {"measurement_noise.gnss_heading_deg", "gnss_heading_noise_rad",
     ekf<&E::gnss_heading_noise_rad>, kDeg, positive(), "GNSS heading [deg]"},
    {"measurement_noise.gnss_velocity_m_s", "gnss_velocity_noise_m_s",
     ekf<&E::gnss_velocity_noise_m_s>, kSi, positive(), "GNSS horizontal velocity [m/s]"},
    {"measurement_noise.gnss_min_sigma_m", "gnss_min_sigma_m", ekf<&E::gnss_min_sigma_m>, kSi,
     nonneg(), "lower bound on GST sigmas [m]"},
    {"measurement_noise.gnss_min_quality", "gnss_min_quality", ekf<&E::gnss_min_quality>, kSi,
     closed(1, 4), "minimum fix quality of a position update (autonomous .. rtk_fixed)"},
    {"measurement_noise.gnss_position.autonomous.horizontal_m", "gnss_position_noise[1]",
     gnss_noise<1, &N::horizontal_m>, kSi, positive(), "per horizontal axis, no GST [m]"},
    {"measurement_noise.gnss_position.autonomous.vertical_m", "gnss_position_noise[1]",
     gnss_noise<1, &N::vertical_m>, kSi, positive(), "down, no GST [m]"},
    {"measurement_noise.gnss_position.dgps.horizontal_m", "gnss_position_noise[2]",
     gnss_noise<2, &N::horizontal_m>, kSi, positive(), "per horizontal axis, no GST [m]"},
    {"measurement_noise.gnss_position.dgps.vertical_m", "gnss_position_noise[2]",
     gnss_noise<2, &N::vertical_m>, kSi, positive(), "down, no GST [m]"},
    {"measurement_noise.gnss_position.rtk_float.horizontal_m", "gnss_position_noise[3]",
     gnss_noise<3, &N::horizontal_m>, kSi, positive(), "per horizontal axis, no GST [m]"},
    {"measurement_noise.gnss_position.rtk_float.vertical_m", "gnss_position_noise[3]",
     gnss_noise<3, &N::vertical_m>, kSi, positive(), "down, no GST [m]"},
    {"measurement_noise.gnss_position.rtk_fixed.horizontal_m", "gnss_position_noise[4]",
     gnss_noise<4, &N::horizontal_m>, kSi, positive(), "per horizontal axis, no GST [m]"},
    {"measurement_noise.gnss_position.rtk_fixed.vertical_m", "gnss_position_noise[4]",
     gnss_noise<4, &N::vertical_m>, kSi, positive(), "down, no GST [m]"},
    // Geometry: the filter's measurement models own these lever arms (docs/sensors.md).
    {"geometry.gnss_lever_arm_b_m", "gnss_lever_arm_b_m", ekf<&E::gnss_lever_arm_b_m>, kSi,
     closed(-100, 100), "primary antenna from the CG in {b} [m]"},
    {"geometry.imu_lever_arm_b_m", "imu_lever_arm_b_m", ekf<&E::imu_lever_arm_b_m>, kSi,
     closed(-100, 100), "IMU and inclinometer from the CG in {b} [m]"},
    // Gating: chi-square gate probability per channel.
    {"gating.probability_imu",
     "gate_probability_imu",
     ekf<&E::gate_probability_imu>,
     kSi,
     {0.5, 1.0, false, true},
     "gate probability, IMU"},
    {"gating.probability_inclinometer",
     "gate_probability_inclinometer",
     ekf<&E::gate_probability_inclinometer>,
     kSi,
     {0.5, 1.0, false, true},
     "gate probability, inclinometer"},
    {"gating.probability_gnss",
     "gate_probability_gnss",
     ekf<&E::gate_probability_gnss>,
     kSi,
     {0.5, 1.0, false, true},
     "gate probability, GNSS"},
    {"gating.reacquire_after", "reacquire_after", ekf<&E::reacquire_after>, kSi, closed(1, 100000),
     "consecutive rejections before re-acquisition"},
    // Modes and timing.
    {"timing.dead_reckoning_after_s", "dead_reckoning_after_s", ekf<&E::dead_reckoning_after_s>,
     kSi, closed(0.01, 3600), "dead reckoning after this long without a position fix [s]"},
    {"timing.buffer_s", "buffer_s", ekf<&E::buffer_s>, kSi, closed(0, 10),
     "late measurements up to this age are applied in order [s]"},
    {"timing.max_prediction_gap_s", "max_prediction_gap_s", ekf<&E::max_prediction_gap_s>, kSi,
     closed(0, 600), "IMU gaps are bridged by prediction up to this length [s]"},
    // Initialisation (thesis eq. 5.20).
    {"initialisation.requires_heading", "init_requires_heading", ekf<&E::init_requires_heading>,
     kSi, kAny, "wait for a GNSS heading before initialising"},
    {"initialisation.gyro_bias_deg_per_h", "initial_gyro_bias_rad_s",
     ekf<&E::initial_gyro_bias_rad_s>, kDegPerH, closed(-1e4, 1e4), "initial gyro bias [deg/h]"},
    {"initialisation.accel_bias_mg", "initial_accel_bias_m_s2", ekf<&E::initial_accel_bias_m_s2>,
     kMg, closed(-1e3, 1e3), "initial accelerometer bias [mg]"},
    {"initialisation.sigma_pos_m", "init_sigma_pos_m", ekf<&E::init_sigma_pos_m>, kSi, positive(),
     "position [m]"},
    {"initialisation.sigma_roll_pitch_deg", "init_sigma_roll_pitch_rad",
     ekf<&E::init_sigma_roll_pitch_rad>, kDeg, positive(), "roll and pitch [deg]"},
    {"initialisation.sigma_yaw_deg", "init_sigma_yaw_rad", ekf<&E::init_sigma_yaw_rad>, kDeg,
     positive(), "yaw [deg]"},
    {"initialisation.sigma_vel_m_s", "init_sigma_vel_m_s", ekf<&E::init_sigma_vel_m_s>, kSi,
     positive(), "velocity [m/s]"},
    {"initialisation.sigma_rate_deg_s", "init_sigma_rate_rad_s", ekf<&E::init_sigma_rate_rad_s>,
     kDeg, positive(), "angular rate [deg/s]"},
    {"initialisation.sigma_accel_m_s2", "init_sigma_accel_m_s2", ekf<&E::init_sigma_accel_m_s2>,
     kSi, positive(), "acceleration [m/s^2]"},
    {"initialisation.sigma_ang_accel_rad_s2", "init_sigma_ang_accel_rad_s2",
     ekf<&E::init_sigma_ang_accel_rad_s2>, kSi, positive(), "angular acceleration [rad/s^2]"},
    {"initialisation.sigma_gyro_bias_deg_per_h", "init_sigma_gyro_bias_rad_s",
     ekf<&E::init_sigma_gyro_bias_rad_s>, kDegPerH, positive(), "gyro bias [deg/h]"},
    {"initialisation.sigma_accel_bias_mg", "init_sigma_accel_bias_m_s2",
     ekf<&E::init_sigma_accel_bias_m_s2>, kMg, positive(), "accelerometer bias [mg]"},
    {"initialisation.sigma_heave_reference_m", "init_sigma_heave_reference_m",
     ekf<&E::init_sigma_heave_reference_m>, kSi, nonneg(),
     "heave equilibrium beyond the first fix's [m]"},
};

using C = ComplementaryOptions;
const OptionKey<C> kComplementaryKeys[] = {
    {"kp_roll_pitch_s", "kp_roll_pitch_s", cf<&C::kp_roll_pitch_s>, kSi, positive(),
     "crossover time constant, roll and pitch (thesis eq. 4.8) [s]"},
    {"kp_heading_s", "kp_heading_s", cf<&C::kp_heading_s>, kSi, positive(),
     "crossover time constant, heading [s]"},
    {"gyro_bias_deg_per_h", "gyro_bias_rad_s", cf<&C::gyro_bias_rad_s>, kDegPerH, closed(-1e4, 1e4),
     "subtracted from the gyro (calibration) [deg/h]"},
};

using I = InsOptions;
const OptionKey<I> kInsKeys[] = {
    {"init_sigma_gyro_z_column", "init_sigma_gyro_z_column", ins<&I::init_sigma_gyro_z_column>, kSi,
     closed(0.0, 0.1),
     "initial sigma of the gyro error per unit z rate (scale on z, misalignment into x, y)"},
    {"init_sigma_gyro_cross_axis", "init_sigma_gyro_cross_axis",
     ins<&I::init_sigma_gyro_cross_axis>, kSi, closed(0.0, 0.1),
     "initial sigma of the gyro cross-axis errors of the x, y rates (into y, x and z)"},
    {"use_inclinometer", "use_inclinometer", ins<&I::use_inclinometer>, kSi, kAny,
     "use the inclinometer's roll and pitch"},
    {"inclinometer_from_accelerometer", "inclinometer_from_accelerometer",
     ins<&I::inclinometer_from_accelerometer>, kSi, kAny,
     "inclinometer against the accelerometer's angles (false: gravity and centripetal)"},
    {"inclinometer_interval_s", "inclinometer_interval_s", ins<&I::inclinometer_interval_s>, kSi,
     closed(0.0, 60.0), "the inclinometer at most once per this interval [s]"},
    {"inclinometer_acceleration_sigma_m_s2", "inclinometer_acceleration_sigma_m_s2",
     ins<&I::inclinometer_acceleration_sigma_m_s2>, kSi, closed(0.0, 10.0),
     "specific force the centripetal model leaves out, 1 sigma [m/s^2]"},
    {"model_aiding.enabled", "model_aiding", ins<&I::model_aiding>, kSi, kAny,
     "the vessel model's velocity through the water as aiding"},
    {"model_aiding.interval_s", "model_interval_s", ins<&I::model_interval_s>, kSi,
     closed(0.005, 60.0), "one model measurement per this interval [s]"},
    {"model_aiding.velocity_sigma_m_s", "model_velocity_sigma_m_s",
     ins<&I::model_velocity_sigma_m_s>, kSi, closed(1e-4, 10.0),
     "vessel's less the model's velocity at one measurement, 1 sigma [m/s]"},
    {"model_aiding.accel_noise_m_s_per_sqrt_s", "model_accel_noise_m_s_per_sqrt_s",
     ins<&I::model_accel_noise_m_s_per_sqrt_s>, kSi, closed(0.0, 10.0),
     "the model's white acceleration noise [m/s/sqrt(s)]"},
    {"model_aiding.init_sigma_accel_bias_m_s2", "init_sigma_model_accel_bias_m_s2",
     ins<&I::init_sigma_model_accel_bias_m_s2>, kSi, closed(0.0, 10.0),
     "initial sigma of the model's acceleration bias [m/s^2]"},
    {"model_aiding.accel_bias_rw_m_s2_per_sqrt_s", "model_accel_bias_rw_m_s2_per_sqrt_s",
     ins<&I::model_accel_bias_rw_m_s2_per_sqrt_s>, kSi, closed(0.0, 1.0),
     "random walk of the model's acceleration bias [m/s^2/sqrt(s)]"},
    {"model_aiding.max_input_age_s", "model_max_input_age_s", ins<&I::model_max_input_age_s>, kSi,
     closed(0.01, 60.0), "the model stops without thruster input for this long [s]"},
    {"model_aiding.mass_sigma_kg", "model_mass_sigma_kg", ins<&I::model_mass_sigma_kg>, kSi,
     closed(0.0, 1e4), "1-sigma of the vessel's total mass against the vessel file's [kg]"},
    {"model_aiding.added_mass_sigma_rel", "model_added_mass_sigma_rel",
     ins<&I::model_added_mass_sigma_rel>, kSi, closed(0.0, 0.99),
     "relative 1-sigma of the surge and sway added-mass ratios"},
    {"model_aiding.damping_sigma_rel", "model_damping_sigma_rel", ins<&I::model_damping_sigma_rel>,
     kSi, closed(0.0, 0.99), "relative 1-sigma of the surge and sway damping coefficients"},
    {"model_aiding.thrust_sigma_rel", "model_thrust_sigma_rel", ins<&I::model_thrust_sigma_rel>,
     kSi, closed(0.0, 0.99), "relative 1-sigma of the thrust"},
    {"gnss_correlated_error.sigma_horizontal_m", "gnss_correlated_sigma_horizontal_m",
     ins<&I::gnss_correlated_sigma_horizontal_m>, kSi, closed(0.0, 10.0),
     "GNSS correlated position error at RTK fixed, north and east, 1 sigma [m] (0: none)"},
    {"gnss_correlated_error.sigma_vertical_m", "gnss_correlated_sigma_vertical_m",
     ins<&I::gnss_correlated_sigma_vertical_m>, kSi, closed(0.0, 10.0),
     "GNSS correlated position error at RTK fixed, down, 1 sigma [m] (0: none)"},
    {"gnss_correlated_error.time_constant_s", "gnss_correlated_time_constant_s",
     ins<&I::gnss_correlated_time_constant_s>, kSi, closed(0.1, 1e5),
     "correlation time of the GNSS correlated position error [s]"},
    {"smoother.node_interval_s", "smoother_node_interval_s", ins<&I::smoother_node_interval_s>, kSi,
     closed(0.005, 60.0), "asvnav smooth: a node of the backward pass per interval [s]"},
};

// Why the value of key k in o is not allowed; empty if it is. Every component of a vector.
template <class Options> std::string key_error(const OptionKey<Options>& k, Options& o) {
  return std::visit(
      [&](auto* p) -> std::string {
        using T = std::remove_pointer_t<decltype(p)>;
        if constexpr (std::is_same_v<T, bool>) {
          return {};
        } else if constexpr (std::is_same_v<T, Vector3d>) {
          for (int i = 0; i < 3; ++i)
            if (auto e = option_value_error((*p)(i) / k.to_si, k.range); !e.empty())
              return e;
          return {};
        } else {
          return option_value_error(static_cast<double>(*p) / k.to_si, k.range);
        }
      },
      k.ref(o));
}

} // namespace

std::span<const OptionKey<EkfOptions>> ekf_option_keys() {
  return kEkfKeys;
}
std::span<const OptionKey<ComplementaryOptions>> complementary_option_keys() {
  return kComplementaryKeys;
}
std::span<const OptionKey<InsOptions>> ins_option_keys() {
  return kInsKeys;
}

void validate(const EkfOptions& options) {
  EkfOptions o = options; // the table's references are to a mutable object
  for (const K& k : kEkfKeys)
    if (const std::string e = key_error(k, o); !e.empty())
      throw ConfigError(std::string("EKF options: key 'ekf.") + k.path + "' (" + k.member +
                        "): " + e);
}

void validate(const InsOptions& options) {
  InsOptions o = options;
  for (const OptionKey<I>& k : kInsKeys)
    if (const std::string e = key_error(k, o); !e.empty())
      throw ConfigError(std::string("INS options: key 'ins.") + k.path + "' (" + k.member +
                        "): " + e);
}

} // namespace asvnav::filter
