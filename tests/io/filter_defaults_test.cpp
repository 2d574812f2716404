// The estimator's noise model taken from the sensor files (io::filter_defaults_from_sensors):
// closed forms for the IMU, and the inclinometer's colored-noise parameters checked against a
// seeded run of the sensor model itself (the emulator's low pass and the 200 Hz averaging).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "asvnav/core/random.h"
#include "asvnav/core/units.h"
#include "asvnav/io/filter_config.h"
#include "asvnav/sensors/imu_model.h"

using namespace asvnav;

TEST(FilterDefaults, ImuNoiseAndGeometryFromTheSensorFiles) {
  const io::Stim300Config stim = io::default_stim300_config();
  const io::GnssConfig gnss = io::default_gnss_config();
  const io::FilterConfig c = io::filter_defaults_from_sensors(stim, gnss);
  // White noise of density N seen as 200 Hz means: N sqrt(200 Hz). ARW 0.15 deg/sqrt(h),
  // VRW 0.06 m/s/sqrt(h) (stim300.yaml).
  EXPECT_NEAR(c.ekf.gyro_noise_rad_s, deg2rad(0.15) / 60.0 * std::sqrt(200.0), 1e-15);
  EXPECT_NEAR(c.ekf.accel_noise_m_s2, 0.06 / 60.0 * std::sqrt(200.0), 1e-15);
  EXPECT_EQ(c.ekf.gnss_lever_arm_b_m, gnss.emulator.model.antenna_lever_b);
  EXPECT_EQ(c.complementary.gnss_lever_arm_b_m, gnss.emulator.model.antenna_lever_b);
  EXPECT_NEAR(c.ekf.gnss_heading_noise_rad, deg2rad(0.272), 1e-15);
  EXPECT_NEAR(c.ekf.gnss_position_noise[4].horizontal_m, 0.024, 1e-15);
  EXPECT_TRUE(c.ekf.inclinometer_colored);
}

TEST(FilterDefaults, InclinometerNoiseMatchesTheSensorModel) {
  const io::Stim300Config stim = io::default_stim300_config();
  const io::FilterConfig c = io::filter_defaults_from_sensors(stim, io::default_gnss_config());
  const filter::EkfOptions& o = c.ekf;
  // Run the emulator's inclinometer at rest (level, f = -g) and form 200 Hz block means of
  // the roll channel, as the averager does.
  sensors::ImuModelOptions m = stim.emulator.model;
  m.incl_roll_bias_rad = m.incl_pitch_bias_rad = 0.0;
  sensors::ImuModel imu(m, core::RandomStream(7, 0));
  sensors::ImuTruth t;
  const int n = 10, blocks = 60000;
  std::vector<double> y(blocks);
  for (int b = 0; b < blocks; ++b) {
    double s = 0.0;
    for (int i = 0; i < n; ++i)
      s += imu.step(t).incl_b.y();
    y[static_cast<std::size_t>(b)] = s / n / kGravity; // roll ~ -f_y / g, small angles
  }
  double mean = 0.0;
  for (double v : y)
    mean += v;
  mean /= blocks;
  std::vector<double> r(200, 0.0);
  for (std::size_t lag = 0; lag < r.size(); ++lag) {
    for (std::size_t k = 0; k + lag < y.size(); ++k)
      r[lag] += (y[k] - mean) * (y[k + lag] - mean);
    r[lag] /= static_cast<double>(y.size() - lag);
  }
  // Model: colored sigma_c^2 plus white sigma_w^2 of the same total variance.
  const double var_model = o.inclinometer_colored_sigma_rad * o.inclinometer_colored_sigma_rad +
                           o.inclinometer_noise_rad * o.inclinometer_noise_rad;
  // The variance estimate of a correlated series: SE ~ var sqrt(2 tau_int / N) with
  // tau_int = sum of the autocorrelation (about 3.4 samples here); 5 SE.
  const double tau_int = 3.4;
  EXPECT_NEAR(r[0], var_model, 5.0 * var_model * std::sqrt(2.0 * tau_int / blocks));
  // The low-frequency level: the sum of the autocovariance, which the Gauss-Markov state
  // reproduces by construction: sigma_c^2 (1 + phi) / (1 - phi) + sigma_w^2.
  const double phi = std::exp(-o.inclinometer_colored_rate_per_s * o.Ts_s);
  const double sum_model =
      o.inclinometer_colored_sigma_rad * o.inclinometer_colored_sigma_rad * (1 + phi) / (1 - phi) +
      o.inclinometer_noise_rad * o.inclinometer_noise_rad;
  double sum = r[0];
  for (std::size_t lag = 1; lag < r.size(); ++lag)
    sum += 2.0 * r[lag];
  // Spectral level at zero frequency from a sample: relative SE ~ sqrt(4 L / N) for a sum
  // over L lags (Bartlett); L = 200, N = 60000: 0.115; 4 SE.
  EXPECT_NEAR(sum, sum_model, 4.0 * 0.115 * sum_model);
}

TEST(FilterDefaults, ShippedDefaultFileEqualsTheBuiltInDefaults) {
  const io::FilterConfig base =
      io::filter_defaults_from_sensors(io::default_stim300_config(), io::default_gnss_config());
  const io::FilterConfig f =
      io::load_filter_config(std::string(ASVNAV_SOURCE_DIR) + "/config/filter/default.yaml", base);
  // Loading the file over the sensor-derived options changes nothing.
  EXPECT_EQ(io::filter_config_to_yaml(f), io::filter_config_to_yaml(base));
}

TEST(FilterDefaults, InclinometerDelayIsTheSensorModelsLag) {
  // A noise-free ramp of the specific force through the emulator's inclinometer, averaged in
  // blocks of 10 with the block's mean sample time as its time stamp (as the driver does):
  // the output is the input delayed by the derived delay. For a first-order low pass in
  // steady state on a ramp this holds exactly (a / (1 - a) samples), so the tolerance is
  // rounding only.
  const io::Stim300Config stim = io::default_stim300_config();
  const io::FilterConfig c = io::filter_defaults_from_sensors(stim, io::default_gnss_config());
  sensors::ImuModelOptions m = stim.emulator.model;
  m.incl_roll_bias_rad = m.incl_pitch_bias_rad = 0.0;
  m.incl_vrw_m_per_s_per_sqrt_s = 0.0;
  sensors::ImuModel imu(m, core::RandomStream(8, 0));
  const double rate = 0.5; // f_y slope [m/s^2 per s]
  const double fr = m.sample_rate_hz;
  const int n = 10;
  double max_dev = 0.0;
  int blocks = 0;
  for (int b = 0; b < 400; ++b) {
    double sum_f = 0.0, sum_t = 0.0;
    for (int i = 0; i < n; ++i) {
      const int k = b * n + i;
      sensors::ImuTruth t;
      const double ts = k / fr;
      t.t_ns = s_to_ns(ts);
      t.v_dot_b = Vector3d(0.0, rate * ts, 0.0);
      sum_f += imu.step(t).incl_b.y();
      sum_t += ts;
    }
    if (b < 100)
      continue; // 0.5 s = 75 time constants: the start transient has died out
    const double lag = sum_t / n - (sum_f / n) / rate;
    max_dev = std::max(max_dev, std::abs(lag - c.ekf.inclinometer_delay_s));
    ++blocks;
  }
  EXPECT_EQ(blocks, 300);
  EXPECT_LT(max_dev, 1e-9) << "derived delay " << c.ekf.inclinometer_delay_s << " s";
  EXPECT_GT(c.ekf.inclinometer_delay_s, 0.006); // ~ the 6.67 ms time constant, less Ts_raw/2
}
