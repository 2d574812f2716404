// The truth's dense output (RK4 at the scenario's rk4_rate_hz, cubic Hermite samples in
// between, sim/truth.h) against RK4 at every 2 kHz sample, for the scenarios of
// config/scenarios/ (rtk-degraded has survey-lines' truth, and outage-60s the same with a
// lead-in waypoint): what the IMU model samples from the truth (angular rate; specific force,
// which holds the attitude through gravity, the velocity, its derivative and, off the centre of
// gravity, the angular acceleration; the inclinometer measures the same specific force) differs
// by less than 1 % of the STIM300's white noise per sample, sigma = density sqrt(f_s), with the
// densities of config/sensors/stim300.yaml (docs/model.md, "Integration").
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "asvnav/core/rotation.h"
#include "asvnav/io/scenario_config.h"
#include "asvnav/io/sensor_config.h"
#include "asvnav/sensors/imu_model.h"
#include "asvnav/sim/truth.h"
#include "asvnav/vessel/params.h"

namespace truth_dense_output_test {

using namespace asvnav;

// Scenario time compared: covers the reference manoeuvre's thrust change at 50 s, many wave
// periods and the first guidance commands and turn of the survey scenarios.
constexpr double kCompareS = 55.0;

struct MaxErrors {
  double omega = 0.0, f_cg = 0.0, f_corner = 0.0;
};

sensors::ImuTruth imu_truth(const sim::TruthSample& s) {
  sensors::ImuTruth t;
  t.omega_b = s.nu.tail<3>();
  t.omega_dot_b = s.nu_dot.tail<3>();
  t.v_b = s.nu.head<3>();
  t.v_dot_b = s.nu_dot.head<3>();
  t.R_nb = core::R_nb(s.eta(3), s.eta(4), s.eta(5));
  return t;
}

MaxErrors compare(const std::string& name, const sensors::ImuModelOptions& imu) {
  sim::Scenario fast =
      io::load_scenario_file(std::string(ASVNAV_SOURCE_DIR) + "/config/scenarios/" + name);
  fast.duration_s = std::min(fast.duration_s, kCompareS);
  sim::Scenario ref = fast;
  ref.rk4_rate_hz = ref.rate_hz;
  const vessel::VesselParams p = vessel::falcon360t_defaults();
  sim::TruthSimulator a(p, fast, fast.seed), b(p, ref, ref.seed);
  EXPECT_GT(a.samples_per_rk4_step(), 1) << name;
  EXPECT_EQ(b.samples_per_rk4_step(), 1) << name;
  // An IMU mounted at a corner of the hull, the farthest from the centre of gravity.
  const Vector3d corner(p.length_m / 2, p.beam_m / 2, p.height_m / 2);
  MaxErrors e;
  while (!b.done()) {
    const sim::TruthSample &x = a.step(), &y = b.step();
    EXPECT_EQ(x.t_ns, y.t_ns);
    const sensors::ImuTruth tx = imu_truth(x), ty = imu_truth(y);
    e.omega = std::max(e.omega, (tx.omega_b - ty.omega_b).cwiseAbs().maxCoeff());
    const double g = imu.gravity_m_s2;
    e.f_cg = std::max(e.f_cg, (sensors::specific_force(tx, imu.r_imu_b, g) -
                               sensors::specific_force(ty, imu.r_imu_b, g))
                                  .cwiseAbs()
                                  .maxCoeff());
    e.f_corner = std::max(e.f_corner, (sensors::specific_force(tx, corner, g) -
                                       sensors::specific_force(ty, corner, g))
                                          .cwiseAbs()
                                          .maxCoeff());
  }
  EXPECT_TRUE(a.done());
  return e;
}

TEST(TruthDenseOutput, AgreesWithRk4AtEverySampleWithinOnePercentOfTheImuNoise) {
  const io::Stim300Config c =
      io::load_stim300_config(std::string(ASVNAV_SOURCE_DIR) + "/config/sensors/stim300.yaml");
  const sensors::ImuModelOptions& m = c.emulator.model;
  const double sqrt_fs = std::sqrt(m.sample_rate_hz);
  const double bound_omega = 0.01 * m.gyro_arw_rad_per_sqrt_s * sqrt_fs;
  const double bound_f =
      0.01 * std::min(m.accel_vrw_m_per_s_per_sqrt_s, m.incl_vrw_m_per_s_per_sqrt_s) * sqrt_fs;
  for (const char* name : {"reference-calm.yaml", "reference-disturbed.yaml",
                           "heave-disturbed.yaml", "rough.yaml", "survey-lines.yaml"}) {
    const MaxErrors e = compare(name, m);
    EXPECT_LT(e.omega, bound_omega) << name;
    EXPECT_LT(e.f_cg, bound_f) << name;
    EXPECT_LT(e.f_corner, bound_f) << name;
    std::printf("%s: angular rate %.2e of %.2e rad/s, specific force %.2e (CG) %.2e (corner) of "
                "%.2e m/s^2\n",
                name, e.omega, bound_omega, e.f_cg, e.f_corner, bound_f);
  }
}

} // namespace truth_dense_output_test
