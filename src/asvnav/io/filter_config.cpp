#include "asvnav/io/filter_config.h"

#include <algorithm>
#include <cmath>
#include <span>
#include <string>

#include "asvnav/core/units.h"
#include "asvnav/geo/normal_gravity.h"
#include "asvnav/io/option_yaml.h"

namespace asvnav::io {

FilterConfig filter_defaults_from_sensors(const Stim300Config& stim300, const GnssConfig& gnss) {
  FilterConfig c;
  filter::EkfOptions& o = c.ekf;
  const sensors::ImuModelOptions& imu = stim300.emulator.model;
  // Gravity: WGS84 normal gravity at the GNSS origin, as in the simulated truth
  // (docs/deviations.md); a filter file's `ekf.gravity_m_s2` overrides it.
  o.gravity_m_s2 = geo::normal_gravity_m_s2(gnss_origin(gnss));
  // Earth's rotation at the GNSS origin's latitude, as the emulated gyros measure it.
  o.earth_rate_n_rad_s = geo::earth_rate_ned_rad_s(gnss_origin(gnss).lat_deg);
  const double fs = 1.0 / o.Ts_s; // one filter sample averages the raw samples of Ts
  // White noise of density N averaged over Ts: sigma = N / sqrt(Ts).
  o.gyro_noise_rad_s = imu.gyro_arw_rad_per_sqrt_s * std::sqrt(fs);
  o.accel_noise_m_s2 = imu.accel_vrw_m_per_s_per_sqrt_s * std::sqrt(fs);
  o.gyro_bias_rw_rad_s_per_sqrt_s = imu.gyro_bias_rw_rad_per_s_per_sqrt_s;
  o.accel_bias_rw_m_s2_per_sqrt_s = imu.accel_bias_rw_m_per_s2_per_sqrt_s;
  // The biases start at zero with the sensor's run-to-run spread as their sigma (thesis eq.
  // 5.20), so that the initial covariance is the truth's.
  if (imu.gyro_turn_on_bias_sigma_rad_per_s > 0)
    o.init_sigma_gyro_bias_rad_s = imu.gyro_turn_on_bias_sigma_rad_per_s;
  if (imu.accel_turn_on_bias_sigma_m_per_s2 > 0)
    o.init_sigma_accel_bias_m_s2 = imu.accel_turn_on_bias_sigma_m_per_s2;
  // Inclinometer: raw samples at rate f_r are white noise u (sigma s_raw) through the first-order
  // low pass y_j = a y_{j-1} + (1 - a) u_j, then averaged in blocks of n to the filter rate.
  // With s_k the low-pass output at the end of block k, exactly
  //   s_k = a^n s_{k-1} + xi_k,   m_k = c s_{k-1} + eta_k,   c = (1/n) sum_{i=1..n} a^i,
  // where xi_k and eta_k are sums of block k's inputs, so correlated with each other and
  // white across blocks. Writing eta_k = beta xi_k + zeta_k (zeta uncorrelated with xi) and
  // xi_k = s_k - a^n s_{k-1}:
  //   m_k = beta s_k + (c - beta a^n) s_{k-1} + zeta_k,
  // the colored state and its lag with white zeta: the ARMA(1,1) noise of the block means
  // without approximation (docs/filter.md, "Inclinometer noise").
  const double fr = imu.sample_rate_hz;
  const int n = std::max(1, static_cast<int>(std::lround(fr * o.Ts_s)));
  const double a =
      imu.incl_time_constant_s > 0 ? std::exp(-1.0 / (fr * imu.incl_time_constant_s)) : 0.0;
  const double s_raw = imu.incl_vrw_m_per_s_per_sqrt_s * std::sqrt(fr);
  // Group delay of the low pass at low frequency: a / (1 - a) raw samples (the block mean's own
  // delay is removed by its centred time stamp).
  o.inclinometer_delay_s = a > 0 ? a / (1.0 - a) / fr : 0.0;
  // Input u_j (j = 1..n, m = n - j samples before the block's end) enters
  //   xi with weight (1 - a) a^m,   eta with weight (1 - a^{m+1}) / n.
  double var_xi = 0.0, var_eta = 0.0, cov = 0.0, c_s = 0.0;
  for (int m = 0; m < n; ++m) {
    const double wx = (1.0 - a) * std::pow(a, m), we = (1.0 - std::pow(a, m + 1)) / n;
    var_xi += wx * wx;
    var_eta += we * we;
    cov += wx * we;
    c_s += std::pow(a, m + 1) / n;
  }
  const double an = std::pow(a, n);
  const double g2 = o.gravity_m_s2 * o.gravity_m_s2; // small-angle: d(angle) = df / g
  if (an > 1e-6) {
    const double beta = cov / var_xi;
    o.inclinometer_colored = true;
    o.inclinometer_colored_rate_per_s = -std::log(an) * fs;
    // Stationary variance of s: var(xi) / (1 - a^{2n}) = s_raw^2 (1 - a) / (1 + a).
    o.inclinometer_colored_sigma_rad = s_raw * std::sqrt(var_xi / (1.0 - an * an) / g2);
    o.inclinometer_colored_gain_now = beta;
    o.inclinometer_colored_gain_previous = c_s - beta * an;
    o.inclinometer_noise_rad = s_raw * std::sqrt((var_eta - beta * cov) / g2);
  } else {
    // No low pass to speak of: the block means are white.
    o.inclinometer_colored = false;
    o.inclinometer_noise_rad =
        s_raw * std::sqrt((var_eta + c_s * c_s * var_xi / (1.0 - an * an)) / g2);
  }
  // GNSS: per-fix table (when an epoch has no GST), heading, velocity, lever arms.
  const sensors::GnssModelOptions& g = gnss.emulator.model;
  for (int q = 1; q < 5; ++q) {
    const Vector3d& sq = gnss.driver.sigma_ned[static_cast<std::size_t>(q)];
    o.gnss_position_noise[static_cast<std::size_t>(q)] = {std::max(sq(0), sq(1)), sq(2)};
  }
  o.gnss_heading_noise_rad = gnss.driver.heading_sigma_rad;
  o.gnss_velocity_noise_m_s = gnss.driver.velocity_sigma_m_per_s;
  // Lever arms (docs/sensors.md, "Lever arms"): the filter models the antenna's (the GNSS driver
  // has no attitude to compensate it) and the IMU's, unless the STIM300 driver compensates the
  // IMU's; the sensor files' installation geometry is the default.
  o.gnss_lever_arm_b_m = g.antenna_lever_b;
  o.imu_lever_arm_b_m =
      stim300.driver.compensation.r_imu_b.isZero(0.0) ? imu.r_imu_b : Vector3d::Zero();
  c.complementary.Ts_s = o.Ts_s;
  c.complementary.gnss_lever_arm_b_m = o.gnss_lever_arm_b_m;
  return c;
}

FilterConfig filter_config_from_yaml(YamlMap& m, const FilterConfig& base) {
  FilterConfig c = base;
  if (auto e = m.get_map_optional("ekf"))
    read_options(*e, filter::ekf_option_keys(), c.ekf, "");
  if (auto k = m.get_map_optional("complementary"))
    read_options(*k, filter::complementary_option_keys(), c.complementary, "");
  if (auto k = m.get_map_optional("ins"))
    read_options(*k, filter::ins_option_keys(), c.ins, "");
  c.complementary.Ts_s = c.ekf.Ts_s;
  c.complementary.gnss_lever_arm_b_m = c.ekf.gnss_lever_arm_b_m;
  m.finish();
  filter::validate(c.ekf); // the keys the file leaves out keep `base`, which may be off
  filter::validate(c.ins);
  return c;
}

FilterConfig load_filter_config(const std::string& path, const FilterConfig& base) {
  YamlMap m = YamlMap::load_file(path);
  return filter_config_from_yaml(m, base);
}

std::string filter_config_to_yaml(const FilterConfig& c) {
  std::string s = "# Estimator options actually used; units in key names, else SI.\n";
  write_options(s, "ekf", filter::ekf_option_keys(), c.ekf);
  write_options(s, "complementary", filter::complementary_option_keys(), c.complementary);
  write_options(s, "ins", filter::ins_option_keys(), c.ins);
  return s;
}

} // namespace asvnav::io
