#include "asvnav/io/filter_config.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "asvnav/core/units.h"

namespace asvnav::io {

namespace {

const std::vector<std::string> kQualityNames = {"none", "autonomous", "dgps", "rtk_float",
                                                "rtk_fixed"};

Vector3d get_vec3(YamlMap& m, const std::string& key, const Vector3d& fallback,
                  double scale = 1.0) {
  const std::vector<double> v =
      m.get_doubles(key, 3, {fallback(0) / scale, fallback(1) / scale, fallback(2) / scale});
  return Vector3d(v[0], v[1], v[2]) * scale;
}

std::string num(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

std::string vec(const Vector3d& v, double scale = 1.0) {
  char b[128];
  std::snprintf(b, sizeof b, "[%.17g, %.17g, %.17g]", v(0) / scale, v(1) / scale, v(2) / scale);
  return b;
}

} // namespace

FilterConfig filter_defaults_from_sensors(const Stim300Config& stim300, const GnssConfig& gnss) {
  FilterConfig c;
  filter::EkfOptions& o = c.ekf;
  const sensors::ImuModelOptions& imu = stim300.emulator.model;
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
  const double g2 = kGravity * kGravity; // small-angle: d(angle) = df / g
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
  o.gnss_lever_arm_b_m = g.antenna_lever_b;
  o.imu_lever_arm_b_m = imu.r_imu_b;
  c.complementary.Ts_s = o.Ts_s;
  c.complementary.gnss_lever_arm_b_m = o.gnss_lever_arm_b_m;
  return c;
}

FilterConfig filter_config_from_yaml(YamlMap& m, const FilterConfig& base) {
  FilterConfig c = base;
  filter::EkfOptions& o = c.ekf;
  if (auto e = m.get_map_optional("ekf")) {
    o.Ts_s = e->get_double_in("Ts_s", 1e-4, 0.1, o.Ts_s);
    o.gravity_m_s2 = e->get_double_in("gravity_m_s2", 9.7, 9.9, o.gravity_m_s2);
    o.inclinometer_specific_force =
        e->get_bool("inclinometer_specific_force", o.inclinometer_specific_force);
    o.inclinometer_delay_s =
        e->get_double_in("inclinometer_delay_s", 0.0, 1.0, o.inclinometer_delay_s);
    o.midpoint_kinematics = e->get_bool("midpoint_kinematics", o.midpoint_kinematics);
    if (auto p = e->get_map_optional("process_noise")) {
      o.pos_noise_m_per_sqrt_s =
          p->get_double_in("pos_m_per_sqrt_s", 0, 10, o.pos_noise_m_per_sqrt_s);
      o.pos_noise_down_m_per_sqrt_s =
          p->get_double_in("pos_down_m_per_sqrt_s", 0, 10, o.pos_noise_down_m_per_sqrt_s);
      o.att_noise_rad_per_sqrt_s =
          p->get_double_in("att_rad_per_sqrt_s", 0, 1, o.att_noise_rad_per_sqrt_s);
      o.vel_noise_m_s_per_sqrt_s =
          p->get_double_in("vel_m_s_per_sqrt_s", 0, 10, o.vel_noise_m_s_per_sqrt_s);
      o.rate_noise_rad_s_per_sqrt_s =
          p->get_double_in("rate_rad_s_per_sqrt_s", 0, 10, o.rate_noise_rad_s_per_sqrt_s);
      o.accel_disturbance_m_s2 =
          p->get_double_in("accel_disturbance_m_s2", 0, 100, o.accel_disturbance_m_s2);
      o.ang_accel_disturbance_rad_s2 =
          p->get_double_in("ang_accel_disturbance_rad_s2", 0, 100, o.ang_accel_disturbance_rad_s2);
      o.gyro_bias_rw_rad_s_per_sqrt_s =
          p->get_double_in("gyro_bias_rw_rad_s_per_sqrt_s", 0, 1, o.gyro_bias_rw_rad_s_per_sqrt_s);
      o.accel_bias_rw_m_s2_per_sqrt_s =
          p->get_double_in("accel_bias_rw_m_s2_per_sqrt_s", 0, 1, o.accel_bias_rw_m_s2_per_sqrt_s);
      o.heave_reference_rw_m_per_sqrt_s = p->get_double_in("heave_reference_rw_m_per_sqrt_s", 0, 1,
                                                           o.heave_reference_rw_m_per_sqrt_s);
      p->finish();
    }
    if (auto q = e->get_map_optional("model_error")) {
      o.model_error_accel_sigma_m_s2 =
          q->get_double_in("accel_sigma_m_s2", 0, 100, o.model_error_accel_sigma_m_s2);
      o.model_error_heave_sigma_m_s2 =
          q->get_double_in("heave_sigma_m_s2", 0, 100, o.model_error_heave_sigma_m_s2);
      o.model_error_accel_time_s =
          q->get_double_in("accel_time_s", 1e-3, 1e6, o.model_error_accel_time_s);
      o.model_error_roll_pitch_sigma_rad_s2 = q->get_double_in(
          "roll_pitch_sigma_rad_s2", 0, 100, o.model_error_roll_pitch_sigma_rad_s2);
      o.model_error_roll_pitch_time_s =
          q->get_double_in("roll_pitch_time_s", 1e-3, 1e6, o.model_error_roll_pitch_time_s);
      o.model_error_yaw_sigma_rad_s2 =
          q->get_double_in("yaw_sigma_rad_s2", 0, 100, o.model_error_yaw_sigma_rad_s2);
      o.model_error_yaw_time_s =
          q->get_double_in("yaw_time_s", 1e-3, 1e6, o.model_error_yaw_time_s);
      q->finish();
    }
    o.coriolis = e->get_bool("coriolis", o.coriolis);
    if (auto q = e->get_map_optional("water_current")) {
      o.water_current = q->get_bool("enabled", o.water_current);
      o.current_rw_m_s_per_sqrt_s =
          q->get_double_in("rw_m_s_per_sqrt_s", 0, 1, o.current_rw_m_s_per_sqrt_s);
      o.init_sigma_current_m_s =
          q->get_double_in("init_sigma_m_s", 0, 10, o.init_sigma_current_m_s);
      q->finish();
    }
    if (auto q = e->get_map_optional("adaptive_wave_noise")) {
      o.adaptive_wave_noise = q->get_bool("enabled", o.adaptive_wave_noise);
      o.wave_noise_window_s = q->get_double_in("window_s", 1e-2, 1e5, o.wave_noise_window_s);
      o.wave_noise_min_scale = q->get_double_in("min_scale", 1e-6, 1.0, o.wave_noise_min_scale);
      o.wave_noise_full_fraction =
          q->get_double_in("full_fraction", 1e-3, 1e3, o.wave_noise_full_fraction);
      q->finish();
    }
    if (auto q = e->get_map_optional("inclinometer_colored")) {
      o.inclinometer_colored = q->get_bool("enabled", o.inclinometer_colored);
      o.inclinometer_colored_rate_per_s =
          q->get_double_in("rate_per_s", 1e-3, 1e5, o.inclinometer_colored_rate_per_s);
      o.inclinometer_colored_sigma_rad =
          deg2rad(q->get_double_in("sigma_deg", 0, 10, rad2deg(o.inclinometer_colored_sigma_rad)));
      o.inclinometer_colored_gain_now =
          q->get_double_in("gain_now", -10, 10, o.inclinometer_colored_gain_now);
      o.inclinometer_colored_gain_previous =
          q->get_double_in("gain_previous", -10, 10, o.inclinometer_colored_gain_previous);
      q->finish();
    }
    if (auto r = e->get_map_optional("measurement_noise")) {
      o.gyro_noise_rad_s = r->get_positive("gyro_rad_s", o.gyro_noise_rad_s);
      o.accel_noise_m_s2 = r->get_positive("accel_m_s2", o.accel_noise_m_s2);
      o.inclinometer_noise_rad =
          deg2rad(r->get_positive("inclinometer_deg", rad2deg(o.inclinometer_noise_rad)));
      o.gnss_heading_noise_rad =
          deg2rad(r->get_positive("gnss_heading_deg", rad2deg(o.gnss_heading_noise_rad)));
      o.gnss_velocity_noise_m_s = r->get_positive("gnss_velocity_m_s", o.gnss_velocity_noise_m_s);
      o.gnss_min_sigma_m = r->get_positive("gnss_min_sigma_m", o.gnss_min_sigma_m);
      if (auto g = r->get_map_optional("gnss_position")) {
        for (std::size_t i = 1; i < kQualityNames.size(); ++i) {
          if (auto qm = g->get_map_optional(kQualityNames[i])) {
            o.gnss_position_noise[i].horizontal_m =
                qm->get_positive("horizontal_m", o.gnss_position_noise[i].horizontal_m);
            o.gnss_position_noise[i].vertical_m =
                qm->get_positive("vertical_m", o.gnss_position_noise[i].vertical_m);
            qm->finish();
          }
        }
        g->finish();
      }
      const std::string minq =
          r->get_choice("gnss_min_quality", {"autonomous", "dgps", "rtk_float", "rtk_fixed"},
                        kQualityNames[static_cast<std::size_t>(o.gnss_min_quality)]);
      for (std::size_t i = 1; i < kQualityNames.size(); ++i)
        if (kQualityNames[i] == minq)
          o.gnss_min_quality = static_cast<FixQuality>(i);
      r->finish();
    }
    if (auto g = e->get_map_optional("geometry")) {
      o.gnss_lever_arm_b_m = get_vec3(*g, "gnss_lever_arm_b_m", o.gnss_lever_arm_b_m);
      o.imu_lever_arm_b_m = get_vec3(*g, "imu_lever_arm_b_m", o.imu_lever_arm_b_m);
      g->finish();
    }
    if (auto g = e->get_map_optional("gating")) {
      o.gate_probability_imu =
          g->get_double_in("probability_imu", 0.5, 1.0, o.gate_probability_imu);
      o.gate_probability_inclinometer =
          g->get_double_in("probability_inclinometer", 0.5, 1.0, o.gate_probability_inclinometer);
      o.gate_probability_gnss =
          g->get_double_in("probability_gnss", 0.5, 1.0, o.gate_probability_gnss);
      o.reacquire_after =
          static_cast<int>(g->get_int_in("reacquire_after", 1, 100000, o.reacquire_after));
      g->finish();
    }
    if (auto t = e->get_map_optional("timing")) {
      o.dead_reckoning_after_s =
          t->get_double_in("dead_reckoning_after_s", 0.01, 3600, o.dead_reckoning_after_s);
      o.buffer_s = t->get_double_in("buffer_s", 0.0, 10.0, o.buffer_s);
      o.max_prediction_gap_s =
          t->get_double_in("max_prediction_gap_s", 0.0, 600, o.max_prediction_gap_s);
      t->finish();
    }
    if (auto i = e->get_map_optional("initialisation")) {
      o.init_requires_heading = i->get_bool("requires_heading", o.init_requires_heading);
      o.initial_gyro_bias_rad_s = get_vec3(*i, "gyro_bias_deg_per_h", o.initial_gyro_bias_rad_s,
                                           deg_per_h_to_rad_per_s(1.0));
      o.initial_accel_bias_m_s2 =
          get_vec3(*i, "accel_bias_mg", o.initial_accel_bias_m_s2, mg_to_m_per_s2(1.0));
      o.init_sigma_pos_m = i->get_positive("sigma_pos_m", o.init_sigma_pos_m);
      o.init_sigma_roll_pitch_rad =
          deg2rad(i->get_positive("sigma_roll_pitch_deg", rad2deg(o.init_sigma_roll_pitch_rad)));
      o.init_sigma_yaw_rad =
          deg2rad(i->get_positive("sigma_yaw_deg", rad2deg(o.init_sigma_yaw_rad)));
      o.init_sigma_vel_m_s = i->get_positive("sigma_vel_m_s", o.init_sigma_vel_m_s);
      o.init_sigma_rate_rad_s =
          deg2rad(i->get_positive("sigma_rate_deg_s", rad2deg(o.init_sigma_rate_rad_s)));
      o.init_sigma_accel_m_s2 = i->get_positive("sigma_accel_m_s2", o.init_sigma_accel_m_s2);
      o.init_sigma_ang_accel_rad_s2 =
          i->get_positive("sigma_ang_accel_rad_s2", o.init_sigma_ang_accel_rad_s2);
      o.init_sigma_gyro_bias_rad_s = deg_per_h_to_rad_per_s(i->get_positive(
          "sigma_gyro_bias_deg_per_h", o.init_sigma_gyro_bias_rad_s / deg_per_h_to_rad_per_s(1.0)));
      o.init_sigma_accel_bias_m_s2 = mg_to_m_per_s2(i->get_positive(
          "sigma_accel_bias_mg", o.init_sigma_accel_bias_m_s2 / mg_to_m_per_s2(1.0)));
      o.init_sigma_heave_reference_m =
          i->get_positive("sigma_heave_reference_m", o.init_sigma_heave_reference_m);
      i->finish();
    }
    e->finish();
  }
  if (auto cm = m.get_map_optional("complementary")) {
    filter::ComplementaryOptions& k = c.complementary;
    k.kp_roll_pitch_s = cm->get_positive("kp_roll_pitch_s", k.kp_roll_pitch_s);
    k.kp_heading_s = cm->get_positive("kp_heading_s", k.kp_heading_s);
    k.gyro_bias_rad_s =
        get_vec3(*cm, "gyro_bias_deg_per_h", k.gyro_bias_rad_s, deg_per_h_to_rad_per_s(1.0));
    cm->finish();
  }
  if (auto pm = m.get_map_optional("pipeline")) {
    c.fusion_delay_s = pm->get_double_in("fusion_delay_s", 0.0, 1.0, c.fusion_delay_s);
    pm->finish();
  }
  c.complementary.Ts_s = c.ekf.Ts_s;
  c.complementary.gnss_lever_arm_b_m = c.ekf.gnss_lever_arm_b_m;
  m.finish();
  filter::validate(c.ekf); // what the ranges above leave open (e.g. a gate probability of 1)
  return c;
}

FilterConfig load_filter_config(const std::string& path, const FilterConfig& base) {
  YamlMap m = YamlMap::load_file(path);
  return filter_config_from_yaml(m, base);
}

std::string filter_config_to_yaml(const FilterConfig& c) {
  const filter::EkfOptions& o = c.ekf;
  std::string s;
  s += "# Estimator options actually used (asvnav filter); units in key names, else SI.\n";
  s += "ekf:\n";
  s += "  Ts_s: " + num(o.Ts_s) + "\n";
  s += "  gravity_m_s2: " + num(o.gravity_m_s2) + "\n";
  s += std::string("  inclinometer_specific_force: ") +
       (o.inclinometer_specific_force ? "true" : "false") + "\n";
  s += "  inclinometer_delay_s: " + num(o.inclinometer_delay_s) + "\n";
  s += std::string("  midpoint_kinematics: ") + (o.midpoint_kinematics ? "true" : "false") + "\n";
  s += "  process_noise:\n";
  s += "    pos_m_per_sqrt_s: " + num(o.pos_noise_m_per_sqrt_s) + "\n";
  s += "    pos_down_m_per_sqrt_s: " + num(o.pos_noise_down_m_per_sqrt_s) + "\n";
  s += "    att_rad_per_sqrt_s: " + num(o.att_noise_rad_per_sqrt_s) + "\n";
  s += "    vel_m_s_per_sqrt_s: " + num(o.vel_noise_m_s_per_sqrt_s) + "\n";
  s += "    rate_rad_s_per_sqrt_s: " + num(o.rate_noise_rad_s_per_sqrt_s) + "\n";
  s += "    accel_disturbance_m_s2: " + num(o.accel_disturbance_m_s2) + "\n";
  s += "    ang_accel_disturbance_rad_s2: " + num(o.ang_accel_disturbance_rad_s2) + "\n";
  s += "    gyro_bias_rw_rad_s_per_sqrt_s: " + num(o.gyro_bias_rw_rad_s_per_sqrt_s) + "\n";
  s += "    accel_bias_rw_m_s2_per_sqrt_s: " + num(o.accel_bias_rw_m_s2_per_sqrt_s) + "\n";
  s += "    heave_reference_rw_m_per_sqrt_s: " + num(o.heave_reference_rw_m_per_sqrt_s) + "\n";
  s += "  model_error:\n";
  s += "    accel_sigma_m_s2: " + num(o.model_error_accel_sigma_m_s2) + "\n";
  s += "    heave_sigma_m_s2: " + num(o.model_error_heave_sigma_m_s2) + "\n";
  s += "    accel_time_s: " + num(o.model_error_accel_time_s) + "\n";
  s += "    roll_pitch_sigma_rad_s2: " + num(o.model_error_roll_pitch_sigma_rad_s2) + "\n";
  s += "    roll_pitch_time_s: " + num(o.model_error_roll_pitch_time_s) + "\n";
  s += "    yaw_sigma_rad_s2: " + num(o.model_error_yaw_sigma_rad_s2) + "\n";
  s += "    yaw_time_s: " + num(o.model_error_yaw_time_s) + "\n";
  s += std::string("  coriolis: ") + (o.coriolis ? "true" : "false") + "\n";
  s += "  water_current:\n";
  s += std::string("    enabled: ") + (o.water_current ? "true" : "false") + "\n";
  s += "    rw_m_s_per_sqrt_s: " + num(o.current_rw_m_s_per_sqrt_s) + "\n";
  s += "    init_sigma_m_s: " + num(o.init_sigma_current_m_s) + "\n";
  s += "  adaptive_wave_noise:\n";
  s += std::string("    enabled: ") + (o.adaptive_wave_noise ? "true" : "false") + "\n";
  s += "    window_s: " + num(o.wave_noise_window_s) + "\n";
  s += "    min_scale: " + num(o.wave_noise_min_scale) + "\n";
  s += "    full_fraction: " + num(o.wave_noise_full_fraction) + "\n";
  s += "  inclinometer_colored:\n";
  s += std::string("    enabled: ") + (o.inclinometer_colored ? "true" : "false") + "\n";
  s += "    rate_per_s: " + num(o.inclinometer_colored_rate_per_s) + "\n";
  s += "    sigma_deg: " + num(rad2deg(o.inclinometer_colored_sigma_rad)) + "\n";
  s += "    gain_now: " + num(o.inclinometer_colored_gain_now) + "\n";
  s += "    gain_previous: " + num(o.inclinometer_colored_gain_previous) + "\n";
  s += "  measurement_noise:\n";
  s += "    gyro_rad_s: " + num(o.gyro_noise_rad_s) + "\n";
  s += "    accel_m_s2: " + num(o.accel_noise_m_s2) + "\n";
  s += "    inclinometer_deg: " + num(rad2deg(o.inclinometer_noise_rad)) + "\n";
  s += "    gnss_heading_deg: " + num(rad2deg(o.gnss_heading_noise_rad)) + "\n";
  s += "    gnss_velocity_m_s: " + num(o.gnss_velocity_noise_m_s) + "\n";
  s += "    gnss_min_sigma_m: " + num(o.gnss_min_sigma_m) + "\n";
  s +=
      "    gnss_min_quality: " + kQualityNames[static_cast<std::size_t>(o.gnss_min_quality)] + "\n";
  s += "    gnss_position:\n";
  for (std::size_t i = 1; i < kQualityNames.size(); ++i) {
    s += "      " + kQualityNames[i] +
         ": {horizontal_m: " + num(o.gnss_position_noise[i].horizontal_m) +
         ", vertical_m: " + num(o.gnss_position_noise[i].vertical_m) + "}\n";
  }
  s += "  geometry:\n";
  s += "    gnss_lever_arm_b_m: " + vec(o.gnss_lever_arm_b_m) + "\n";
  s += "    imu_lever_arm_b_m: " + vec(o.imu_lever_arm_b_m) + "\n";
  s += "  gating:\n";
  s += "    probability_imu: " + num(o.gate_probability_imu) + "\n";
  s += "    probability_inclinometer: " + num(o.gate_probability_inclinometer) + "\n";
  s += "    probability_gnss: " + num(o.gate_probability_gnss) + "\n";
  s += "    reacquire_after: " + std::to_string(o.reacquire_after) + "\n";
  s += "  timing:\n";
  s += "    dead_reckoning_after_s: " + num(o.dead_reckoning_after_s) + "\n";
  s += "    buffer_s: " + num(o.buffer_s) + "\n";
  s += "    max_prediction_gap_s: " + num(o.max_prediction_gap_s) + "\n";
  s += "  initialisation:\n";
  s += std::string("    requires_heading: ") + (o.init_requires_heading ? "true" : "false") + "\n";
  s += "    gyro_bias_deg_per_h: " + vec(o.initial_gyro_bias_rad_s, deg_per_h_to_rad_per_s(1.0)) +
       "\n";
  s += "    accel_bias_mg: " + vec(o.initial_accel_bias_m_s2, mg_to_m_per_s2(1.0)) + "\n";
  s += "    sigma_pos_m: " + num(o.init_sigma_pos_m) + "\n";
  s += "    sigma_roll_pitch_deg: " + num(rad2deg(o.init_sigma_roll_pitch_rad)) + "\n";
  s += "    sigma_yaw_deg: " + num(rad2deg(o.init_sigma_yaw_rad)) + "\n";
  s += "    sigma_vel_m_s: " + num(o.init_sigma_vel_m_s) + "\n";
  s += "    sigma_rate_deg_s: " + num(rad2deg(o.init_sigma_rate_rad_s)) + "\n";
  s += "    sigma_accel_m_s2: " + num(o.init_sigma_accel_m_s2) + "\n";
  s += "    sigma_ang_accel_rad_s2: " + num(o.init_sigma_ang_accel_rad_s2) + "\n";
  s += "    sigma_gyro_bias_deg_per_h: " +
       num(o.init_sigma_gyro_bias_rad_s / deg_per_h_to_rad_per_s(1.0)) + "\n";
  s += "    sigma_accel_bias_mg: " + num(o.init_sigma_accel_bias_m_s2 / mg_to_m_per_s2(1.0)) + "\n";
  s += "    sigma_heave_reference_m: " + num(o.init_sigma_heave_reference_m) + "\n";
  const filter::ComplementaryOptions& k = c.complementary;
  s += "complementary:\n";
  s += "  kp_roll_pitch_s: " + num(k.kp_roll_pitch_s) + "\n";
  s += "  kp_heading_s: " + num(k.kp_heading_s) + "\n";
  s += "  gyro_bias_deg_per_h: " + vec(k.gyro_bias_rad_s, deg_per_h_to_rad_per_s(1.0)) + "\n";
  s += "pipeline:\n";
  s += "  fusion_delay_s: " + num(c.fusion_delay_s) + "\n";
  return s;
}

} // namespace asvnav::io
