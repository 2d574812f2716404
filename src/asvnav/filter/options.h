#pragma once
// Options of the estimators, SI units, with in-class defaults, and one table per options
// struct that describes every configuration key (OptionKey): its YAML path, the member it
// sets, the conversion of the file's unit to SI, the allowed range and what it means. The
// table drives validate() here and the YAML loader and writer of io/filter_config.h; the
// defaults are the in-class ones. Noise values and their derivation are in docs/filter.md.
#include <array>
#include <limits>
#include <span>
#include <string>
#include <variant>

#include "asvnav/core/types.h"
#include "asvnav/core/units.h"
#include "asvnav/filter/types.h"

namespace asvnav::filter {

/// 1-sigma GNSS noise for one fix quality.
struct GnssQualityNoise {
  double horizontal_m; ///< per horizontal axis [m]
  double vertical_m;   ///< down [m]
};

struct EkfOptions {
  /// Filter step = vessel model step [s] (thesis 5.1: 200 Hz).
  double Ts_s = 0.005;
  double gravity_m_s2 = kGravity;
  /// Earth's rotation in {n} [rad/s], which the gyros measure besides the vessel's rate:
  /// Omega (cos lat, 0, -sin lat). io sets it at the GNSS origin's latitude; zero leaves it out.
  Vector3d earth_rate_n_rad_s = Vector3d::Zero();
  /// eta advanced with the midpoint velocity nu + Ts/2 nu_dot (true) or thesis eq. 5.6's
  /// Euler step (false), which lags the attitude by Ts/2: 0.017 deg of roll at the
  /// reference-disturbed roll rates (docs/deviations.md).
  bool midpoint_kinematics = true;

  // ---- Process noise (thesis eq. 4.12). Densities are continuous white-noise intensities
  // q [unit/sqrt(s)], giving Q = q^2 Ts. pos/att/vel/rate stand for the Euler discretisation
  // error of the kinematic rows of eq. 5.6, which is small at 200 Hz.
  double pos_noise_m_per_sqrt_s = 0.002; ///< north and east
  /// Down: the heave channel is modelled (restoring, damping, current), so less is left.
  double pos_noise_down_m_per_sqrt_s = 2e-5;
  double att_noise_rad_per_sqrt_s = 5e-6;
  double vel_noise_m_s_per_sqrt_s = 0.0002;
  double rate_noise_rad_s_per_sqrt_s = 5e-4;
  // The nu_dot rows of the model are algebraic (eq. 5.6, third block row): nu_dot_k =
  // f(x_{k-1}) + e_{k-1} + w. Their white part w is a per-step standard deviation [unit].
  double accel_disturbance_m_s2 = 0.002;
  double ang_accel_disturbance_rad_s2 = 0.005;
  // The model's acceleration error e is not white (docs/filter.md, "Why model-error and equilibrium
  // states"): in waves it has about 1 rad/s^2 rms in roll and pitch (wave torques, smooth at the
  // 200 Hz step), and in surge and sway what the current states leave varies over tens of
  // seconds. e is a first-order Gauss-Markov state per axis with stationary sigma and time
  // constant; its per-step change stays below the IMU noise, so the IMU innovation is nearly
  // the same whether the water is calm or not.
  double model_error_accel_sigma_m_s2 = 0.03; ///< surge, sway
  double model_error_heave_sigma_m_s2 = 0.01;
  double model_error_accel_time_s = 20.0; ///< surge, sway, heave
  double model_error_roll_pitch_sigma_rad_s2 = 1.0;
  double model_error_roll_pitch_time_s = 10.0;
  double model_error_yaw_sigma_rad_s2 = 0.1;
  double model_error_yaw_time_s = 20.0;
  // Sea-state-adaptive wave noise (docs/filter.md, "Adaptive wave noise"). The densities above
  // are the rough-water values. The filter estimates the variance of the roll/pitch model error
  // as the average of e^2 + P_ee over `wave_noise_window_s` (E[e^2] = E[e_hat^2] + E[P_ee] for
  // a consistent filter) and scales the variances of the wave-driven noise (position, velocity,
  // the white heave acceleration, roll/pitch and heave model error) by that variance over
  // `wave_noise_full_fraction` times the configured one, between `wave_noise_min_scale` (calm
  // water) and 1 (waves). Until one window of data has come after a start, the scale is 1.
  // full_fraction is the 5 % quantile of chi-square(4) / 4, the spread of a 10 s estimate: in
  // waves the scale stays at 1 in 95 % of the windows.
  bool adaptive_wave_noise = true;
  double wave_noise_window_s = 10.0;
  double wave_noise_min_scale = 2e-4;
  double wave_noise_full_fraction = 0.18;
  /// Gyro bias random walk (thesis eq. 5.21) [rad/s/sqrt(s)].
  double gyro_bias_rw_rad_s_per_sqrt_s = 5e-7;
  /// Accelerometer bias random walk (thesis eq. 5.21) [m/s^2/sqrt(s)].
  double accel_bias_rw_m_s2_per_sqrt_s = 5e-5;

  /// Random walk of the water level (draught, tide) [m/sqrt(s)]: it moves the heave equilibrium
  /// (the CG's down position at rest in {n}) and the down position together, since the hull
  /// floats on the water.
  double heave_reference_rw_m_per_sqrt_s = 5e-5;

  // ---- The water current and the Coriolis terms (docs/deviations.md, docs/filter.md "Water
  // current"). The vessel model's damping acts on the velocity through the water,
  // nu - R^T v_c, with v_c = (north, east, 0) two random-walk states; off: the states stay at
  // zero with zero covariance and the damping acts on nu (thesis eq. 5.8).
  bool water_current = true;
  double current_rw_m_s_per_sqrt_s = 0.002;
  double init_sigma_current_m_s = 0.5;
  /// The current's initial estimate (a tidal prediction, say) [m/s], north and east.
  double init_current_north_m_s = 0.0;
  double init_current_east_m_s = 0.0;
  /// The start of the current as a bank of EKFs (filter/ekf_bank.h): with an initial sigma this
  /// large, one EKF's linearisation at its changing current estimate makes its first seconds
  /// over-confident (docs/filter.md, "The current's start").
  bool current_bank = true;
  double current_bank_s = 2.0; ///< how long the bank runs before its likeliest member carries on
  /// The Coriolis and centripetal terms C(nu_r) nu_r in the vessel model (thesis eq. 3.1;
  /// eq. 5.8 leaves them out).
  bool coriolis = true;

  /// Inclinometer roll/pitch modelled as the angles of the specific force at the IMU (true;
  /// docs/deviations.md) or as the attitude itself (false; thesis eq. 5.13).
  bool inclinometer_specific_force = true;
  /// Group delay of the inclinometer's internal low-pass [s] (io/filter_config derives it
  /// from the sensor file's time constant).
  double inclinometer_delay_s = 0.0;

  // ---- Inclinometer colored noise (thesis eq. 5.14-5.18): a first-order Gauss-Markov state s
  // with rate beta = 1/tau and stationary sigma. Off by default (thesis 5.3 finds it
  // negligible). The measurement adds gain_now s_k + gain_previous s_{k-1}: the thesis's model
  // is (1, 0); io/filter_config derives both gains from the sensor's low pass so that the
  // model is the exact ARMA(1,1) noise of the 200 Hz block means (docs/filter.md).
  bool inclinometer_colored = false;
  double inclinometer_colored_rate_per_s = 1.0 / 0.0025;
  double inclinometer_colored_sigma_rad = deg2rad(0.02);
  double inclinometer_colored_gain_now = 1.0;
  double inclinometer_colored_gain_previous = 0.0;

  // ---- Measurement noise (1 sigma of one 200 Hz sample; thesis app. D).
  double gyro_noise_rad_s = deg2rad(118.0 / 3600.0); ///< root Allan var at 5 ms, table D
  double accel_noise_m_s2 = 0.00125 * kGravity;      ///< root Allan var at 5 ms, table D
  double inclinometer_noise_rad = deg2rad(0.05);
  double gnss_heading_noise_rad = deg2rad(0.2);
  double gnss_velocity_noise_m_s = 0.05;
  /// Indexed by FixQuality (kNone unused).
  std::array<GnssQualityNoise, 5> gnss_position_noise{{
      {1e9, 1e9},   // none (never used)
      {2.5, 5.0},   // autonomous
      {0.7, 1.5},   // DGPS
      {0.3, 0.6},   // RTK float
      {0.02, 0.04}, // RTK fixed
  }};
  /// Lower bound on GST sigmas [m]: receivers report optimistic values at rest.
  double gnss_min_sigma_m = 0.01;
  /// Minimum quality accepted for a position update.
  FixQuality gnss_min_quality = FixQuality::kAutonomous;

  // ---- Geometry.
  Vector3d gnss_lever_arm_b_m = Vector3d::Zero(); ///< primary antenna from the CG, {b} [m]
  Vector3d imu_lever_arm_b_m = Vector3d::Zero();  ///< IMU from the CG, {b} [m]

  // ---- Gating: chi-square gate probability per channel (gate = quantile of chi2_m).
  double gate_probability_imu = 1.0 - 1e-9;
  double gate_probability_inclinometer = 0.9999;
  double gate_probability_gnss = 0.9999;
  /// After this many consecutive gate rejections of a channel the next measurement is
  /// accepted after inflating the covariance of the states it observes (re-acquisition).
  int reacquire_after = 10;

  // ---- Modes and timing.
  /// Without an accepted position fix for this long, the mode is dead reckoning [s].
  double dead_reckoning_after_s = 1.0;
  /// Length of the state/measurement buffer for late measurements [s].
  double buffer_s = 1.0;
  /// IMU gaps longer than this are bridged by prediction only up to this length [s].
  double max_prediction_gap_s = 2.0;

  // ---- Initialisation (thesis eq. 5.20): from the first valid fix, its heading and the last
  // inclinometer sample; biases from the configuration.
  bool init_requires_heading = true;
  Vector3d initial_gyro_bias_rad_s = Vector3d::Zero();
  Vector3d initial_accel_bias_m_s2 = Vector3d::Zero();
  double init_sigma_pos_m = 0.5;
  double init_sigma_roll_pitch_rad = deg2rad(1.0);
  double init_sigma_yaw_rad = deg2rad(2.0);
  double init_sigma_vel_m_s = 0.5;
  double init_sigma_rate_rad_s = deg2rad(2.0);
  double init_sigma_accel_m_s2 = 0.5;
  double init_sigma_ang_accel_rad_s2 = 2.0;
  double init_sigma_gyro_bias_rad_s = deg_per_h_to_rad_per_s(20.0);
  double init_sigma_accel_bias_m_s2 = mg_to_m_per_s2(10.0);
  /// The heave equilibrium starts at the first fix's CG down position; its error is that
  /// position's plus the heave displacement at the start, of this sigma [m].
  double init_sigma_heave_reference_m = 0.1;
};

/// Throws ConfigError naming the YAML key (and the member) of the first option of `o` that is
/// not finite or lies outside the range of its OptionKey (negative noise, a gate probability not
/// in (0, 1), a time constant that is not positive, ...). The Ekf constructor calls it, so
/// options built in code are checked as the YAML loader's are, with the same message.
void validate(const EkfOptions& o);

/// Complementary filter (thesis eq. 4.7-4.8): crossover time constants kp [s].
struct ComplementaryOptions {
  double Ts_s = 0.005;
  double kp_roll_pitch_s = 1.0; ///< alpha = kp/(Ts+kp) (eq. 4.8)
  double kp_heading_s = 5.0;
  Vector3d gyro_bias_rad_s = Vector3d::Zero(); ///< subtracted from the gyro (calibration)
  Vector3d gnss_lever_arm_b_m = Vector3d::Zero();
};

/// The strapdown INS (filter/ins.h). What it shares with the EKF, the sensors' noise (IMU
/// noise densities from the per-sample sigmas, bias random walks, inclinometer and GNSS noise),
/// gravity, Earth rate, lever arms, gates, timing and initial sigmas, it takes from the
/// EkfOptions it is built with, so both estimators run on one sensor model; these are its own.
struct InsOptions {
  /// Initial sigma of each element of the gyro's error per unit z rate (filter/ins_models.h,
  /// k_g): the STIM300 datasheet's misalignment (1 mrad) and scale-factor accuracy (500 ppm)
  /// taken as bounds of a uniform spread, whose sigma is the bound over sqrt(3): 1 mrad / sqrt(3)
  /// for all three [-]; zero leaves the states out (frozen at zero).
  double init_sigma_gyro_z_column = 5.8e-4;
  /// Initial sigma of the gyro's cross-axis errors of its x and y rates (filter/ins_models.h,
  /// m_g: the misalignment of y into x, x into y, and x and y into z): the datasheet's 1 mrad
  /// as the bound of a uniform spread, 1 mrad / sqrt(3) [-]; zero leaves the states out.
  double init_sigma_gyro_cross_axis = 5.8e-4;
  /// Use the inclinometer at all.
  bool use_inclinometer = true;
  /// How its roll and pitch are predicted (filter/ins_models.h): true, as the angles of the
  /// accelerometer's specific force (the same specific force, so the non-gravitational part
  /// cancels exactly; observes the accelerometer bias); false, as the angles of gravity plus
  /// the centripetal acceleration (observes the attitude directly, with the other
  /// accelerations as noise of inclinometer_acceleration_sigma_m_s2).
  bool inclinometer_from_accelerometer = true;
  /// The inclinometer is used at most once per this interval [s]: its noise is correlated
  /// over a few 200 Hz samples (the sensor's low pass), and in the centripetal model the
  /// accelerations it leaves out over seconds.
  double inclinometer_interval_s = 0.02;
  /// 1-sigma specific force the centripetal model leaves out (surge and wave accelerations)
  /// [m/s^2]; it adds (sigma / g)^2 to the inclinometer's variance.
  double inclinometer_acceleration_sigma_m_s2 = 0.3;

  // ---- The vessel model as aiding (docs/filter.md, "Vessel-model aiding"): the hull model of
  // the vessel file, driven by the thruster encoders and the INS's attitude and rates,
  // integrates the surge and sway velocity through the water as two states of the filter; a
  // pseudo-measurement ties the INS's velocity less the current (two states) to it, and an
  // acceleration bias (two states) takes up the model's steady errors (payload, drag, thrust).
  // The current's initial sigma and random walk are the EKF's.
  bool model_aiding = true;
  /// One model measurement per this interval [s]: the model's error is correlated over the
  /// hull's damping time (seconds), so a faster rate would count it as more information.
  double model_interval_s = 1.0;
  /// 1-sigma difference of the vessel's and the model's velocity at one measurement [m/s]
  /// (wave-driven surge and sway the model does not see).
  double model_velocity_sigma_m_s = 0.05;
  /// White acceleration noise of the model [m/s/sqrt(s)].
  double model_accel_noise_m_s_per_sqrt_s = 0.02;
  /// Initial sigma of the acceleration bias [m/s^2]: thrust over mass for a payload in
  /// 130-600 kg and drag within 20 % (the honest-evaluation ranges) at survey speed.
  double init_sigma_model_accel_bias_m_s2 = 0.05;
  /// Random walk of the acceleration bias [m/s^2/sqrt(s)].
  double model_accel_bias_rw_m_s2_per_sqrt_s = 2e-4;
  /// The model stops (and restarts from the INS's velocity) when no thruster input has come
  /// for this long [s].
  double model_max_input_age_s = 1.0;
  /// The hull's parameter uncertainty (docs/filter.md, "Vessel-model aiding"): the acceleration
  /// bias takes up the model's error at one operating point; when the point changes (a turn, a
  /// change of thrust, the speed building up) the error the parameters make changes with it,
  /// and that change is added to the bias's covariance at each model measurement. 1-sigma of
  /// the vessel's total mass against the vessel file's [kg] (default: the RMS deviation of a
  /// payload uniform in 130-600 kg, thesis 1.2, from the file's 400 kg total), of the surge and
  /// sway added-mass ratios and of the surge and sway damping coefficients, relative, and of
  /// the thrust, relative (the honest evaluation's ranges: +-50 % and +-10 % uniform, 20 %).
  /// Zeros leave it out.
  double model_mass_sigma_kg = 234.0;
  double model_added_mass_sigma_rel = 0.29;
  double model_damping_sigma_rel = 0.2;
  double model_thrust_sigma_rel = 0.058;

  // ---- The GNSS receiver's correlated position error (docs/filter.md, "Correlated GNSS
  // error"): multipath and atmospheric residuals that last tens of seconds, which white fixes at
  // 5 Hz would average away in the filter but not on the water. A first-order Gauss-Markov
  // process per axis, three states of the filter, at its RTK-fixed size; a fix of another
  // quality sees it scaled by that quality's sigma over the fixed one's (the GNSS position
  // table of EkfOptions). Zero sigmas leave the states out (frozen at zero).
  /// Stationary 1-sigma of the north and the east error at RTK fixed [m].
  double gnss_correlated_sigma_horizontal_m = 0.0;
  /// Stationary 1-sigma of the down error at RTK fixed [m].
  double gnss_correlated_sigma_vertical_m = 0.0;
  /// Correlation time [s].
  double gnss_correlated_time_constant_s = 30.0;

  /// `asvnav smooth` (filter/smoother.h): a node of the backward pass per this interval [s],
  /// on the 200 Hz epochs; the smoothed solution is written at the nodes. Each node the forward
  /// pass stores is about 12.2 kB.
  double smoother_node_interval_s = 0.1;
};

// ---- Configuration keys -------------------------------------------------------------------

/// The member a configuration key sets (a pointer into one options object).
using OptionRef = std::variant<double*, bool*, int*, Vector3d*, FixQuality*>;

/// Allowed values of a real or integer key, in the unit of the file's value; each end open or
/// closed. A vector key applies it to every component; a FixQuality key to the enum's value.
struct OptionRange {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;
  /// False for NaN.
  bool contains(double v) const;
  /// "[0, 10]", "(0, 1)", "> 0", ...
  std::string text() const;
};

/// Why `v` (in the file's unit) is not an allowed value of `range`; empty if it is.
std::string option_value_error(double v, const OptionRange& range);

/// One configuration key of the options struct `Options` (DESIGN.md, "Options"): one line of
/// its table drives reading, writing, validation and the error messages.
template <class Options> struct OptionKey {
  const char* path;           ///< YAML path inside the struct's section, '.' between mappings
  const char* member;         ///< the member it sets, for messages about options built in code
  OptionRef (*ref)(Options&); ///< that member of an options object
  double to_si;               ///< SI value = file value * to_si (bool keys: 1)
  OptionRange range;          ///< allowed file values (bool keys: unused)
  const char* doc;            ///< what the key means, with its unit and thesis equation
};

/// The keys of EkfOptions (section `ekf`), grouped by their parent mapping.
std::span<const OptionKey<EkfOptions>> ekf_option_keys();
/// The keys of ComplementaryOptions (section `complementary`); its Ts_s and lever arm are the
/// EKF's (set by the loader, no keys of their own).
std::span<const OptionKey<ComplementaryOptions>> complementary_option_keys();
/// The keys of InsOptions (section `ins`).
std::span<const OptionKey<InsOptions>> ins_option_keys();
/// As validate(EkfOptions), for the INS's own options (key 'ins.*').
void validate(const InsOptions& o);

} // namespace asvnav::filter
