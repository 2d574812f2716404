#include <gtest/gtest.h>

#include <cmath>

#include "asvnav/core/error.h"
#include "asvnav/core/random.h"
#include "asvnav/core/rotation.h"
#include "asvnav/core/units.h"
#include "asvnav/sensors/encoders.h"
#include "asvnav/sensors/imu_compensation.h"

using namespace asvnav;
using namespace asvnav::sensors;

namespace {
// Specific force at rest for attitude (phi, theta, psi): f_b = -R_nb^T g_n.
Vector3d f_at_rest(double phi, double theta, double psi) {
  return -core::R_nb(phi, theta, psi).transpose() * Vector3d(0, 0, kGravity);
}
} // namespace

TEST(Inclinometer, LevelGivesZero) {
  const Vector3d f = f_at_rest(0, 0, 0);
  EXPECT_NEAR(f.z(), -kGravity, 1e-12);
  EXPECT_EQ(roll_from_specific_force(f), 0.0);
  EXPECT_EQ(pitch_from_specific_force(f), 0.0);
}

TEST(Inclinometer, KnownTiltsRecoveredExactly) {
  // Known tilts, including large ones where the small-angle and the thesis's
  // atan(I_y / sqrt(I_x^2 + I_z^2)) forms differ.
  const double cases[][2] = {{10, 0},   {0, 10},    {-20, 5},  {30, -40}, {89, 10},
                             {120, 30}, {-170, 60}, {45, -85}, {179, 1}};
  for (const auto& c : cases) {
    const double phi = deg2rad(c[0]), theta = deg2rad(c[1]);
    for (double psi : {0.0, 1.0, -2.5}) {
      const Vector3d f = f_at_rest(phi, theta, psi);
      EXPECT_NEAR(roll_from_specific_force(f), phi, 1e-12) << c[0] << " " << c[1];
      EXPECT_NEAR(pitch_from_specific_force(f), theta, 1e-12) << c[0] << " " << c[1];
    }
  }
}

TEST(Inclinometer, RandomAttitudesRoundTrip) {
  core::RandomStream rng(2024);
  for (int i = 0; i < 1000; ++i) {
    const double phi = rng.uniform(-3.1, 3.1), theta = rng.uniform(-1.5, 1.5);
    const Vector3d f = f_at_rest(phi, theta, rng.uniform(-3, 3)) * rng.uniform(0.5, 2.0);
    EXPECT_NEAR(roll_from_specific_force(f), phi, 1e-9);
    EXPECT_NEAR(pitch_from_specific_force(f), theta, 1e-9);
  }
}

TEST(Inclinometer, MountingBiasCompensated) {
  // A sensor mounted with biases (b_phi, b_theta) reads them at level (thesis app. F); the
  // compensator removes them at level and at tilt.
  const double b_phi = deg2rad(-0.4), b_theta = deg2rad(-0.2539);
  const Matrix3d R_bs = inclinometer_mounting(b_phi, b_theta);
  ImuCompensationOptions o;
  o.incl_roll_bias_rad = b_phi;
  o.incl_pitch_bias_rad = b_theta;
  ImuCompensator comp(o);
  for (const auto& att : {Vector3d(0, 0, 0), Vector3d(0.2, -0.1, 1.0), Vector3d(-0.5, 0.3, 0)}) {
    ImuAverage a;
    a.n_valid = a.n_expected = 10;
    a.incl_b = R_bs.transpose() * f_at_rest(att.x(), att.y(), att.z());
    if (att.isZero()) {
      EXPECT_NEAR(roll_from_specific_force(a.incl_b), b_phi, 1e-12);
      EXPECT_NEAR(pitch_from_specific_force(a.incl_b), b_theta, 1e-12);
    }
    ImuSample imu;
    InclinometerSample inc;
    comp.apply(a, imu, inc);
    EXPECT_NEAR(inc.roll_rad, att.x(), 1e-12);
    EXPECT_NEAR(inc.pitch_rad, att.y(), 1e-12);
  }
}

TEST(ImuCompensator, MisalignmentAndLeverArmRemoved) {
  ImuCompensationOptions o;
  o.M_gyro = core::R_z(0.01) * core::R_x(-0.02);
  o.M_accel = core::R_y(0.015);
  o.r_imu_b = Vector3d(0.5, -0.2, 0.1);
  ImuCompensator comp(o);
  const Vector3d w(0.1, -0.2, 0.3), a_b(0.5, 0.1, -9.8);
  // Constant rate: omega_dot = 0 after the first block, only the centripetal term remains.
  const Vector3d a_cor = w.cross(w.cross(o.r_imu_b));
  for (int k = 0; k < 2; ++k) {
    ImuAverage in;
    in.t_ns = k * 5'000'000;
    in.n_valid = in.n_expected = 10;
    in.gyro_b = o.M_gyro * w;
    in.accel_b = o.M_accel * (a_b + a_cor);
    ImuSample imu;
    InclinometerSample inc;
    comp.apply(in, imu, inc);
    EXPECT_LT((imu.gyro_b - w).norm(), 1e-12);
    EXPECT_LT((imu.accel_b - a_b).norm(), 1e-12);
  }
}

TEST(Encoders, TableC1InterpolationAndHelm) {
  EncoderOptions o;
  // Table C.1 (45 deg -> 0 N ... 15 deg -> 94.284 N), increasing lever angle.
  const double deg[] = {15, 20, 25, 30, 35, 40, 45};
  const double N[] = {94.284, 89.597, 85.365, 83.181, 62.230, 32.905, 0.0};
  for (int i = 0; i < 7; ++i)
    o.throttle_table.emplace_back(deg2rad(deg[i]), N[i]);
  const EncoderConverter c(o);
  EXPECT_NEAR(c.convert(0, deg2rad(45), 0).force_N, 0.0, 1e-12);
  EXPECT_NEAR(c.convert(0, deg2rad(15), 0).force_N, 94.284, 1e-12);
  EXPECT_NEAR(c.convert(0, deg2rad(37.5), 0).force_N, (62.230 + 32.905) / 2, 1e-9);
  EXPECT_NEAR(c.convert(0, deg2rad(60), 0).force_N, 0.0, 1e-12); // clamped
  EXPECT_NEAR(c.convert(0, 0, deg2rad(30)).thruster_angle_rad, deg2rad(30), 1e-12);
  EXPECT_NEAR(c.convert(0, 0, deg2rad(70)).thruster_angle_rad, deg2rad(45), 1e-12);
  const auto [lever, helm] = c.invert(30.0, 0.3);
  EXPECT_NEAR(c.convert(0, lever, helm).force_N, 30.0, 1e-9);
  EXPECT_NEAR(c.convert(0, lever, helm).thruster_angle_rad, 0.3, 1e-12);
  o.throttle_table = {{1.0, 0.0}, {0.5, 1.0}};
  EXPECT_THROW(EncoderConverter bad(o), ConfigError);
}

TEST(Encoders, LineRoundTripAndChecksum) {
  const std::string line = encode_encoder_line(42, deg2rad(30.5), deg2rad(-12.25));
  const auto p = parse_encoder_line(line);
  ASSERT_TRUE(p.has_value());
  EXPECT_EQ(p->seq, 42u);
  EXPECT_NEAR(p->throttle_lever_rad, deg2rad(30.5), 1e-9);
  EXPECT_NEAR(p->helm_rad, deg2rad(-12.25), 1e-9);
  std::string bad = line;
  bad[6] = bad[6] == '1' ? '2' : '1';
  EXPECT_FALSE(parse_encoder_line(bad).has_value());
  EXPECT_FALSE(parse_encoder_line("").has_value());
  EXPECT_FALSE(parse_encoder_line("$ENC,1,2*00").has_value());
}

// With the IMU's lever arm compensated in the driver, the inclinometer's roll and pitch refer to
// the CG as the accelerometer does: turning at a steady rate at level, the centripetal
// acceleration omega x (omega x r) at the IMU is removed from both, so the angles are zero (a
// 1 m arm at 0.5 rad/s would tilt them by atan(0.25 / g) = 1.46 deg).
TEST(ImuCompensation, LeverArmIsRemovedFromTheInclinometerToo) {
  ImuCompensationOptions o;
  o.r_imu_b = Vector3d(1.0, -0.3, 0.2);
  ImuCompensator comp(o);
  const Vector3d w(0.0, 0.0, 0.5);
  const Vector3d f_imu = w.cross(w.cross(o.r_imu_b)) + Vector3d(0, 0, -kGravity);
  for (int k = 0; k < 3; ++k) {
    ImuAverage in;
    in.t_ns = 5'000'000LL * k;
    in.gyro_b = w;
    in.accel_b = f_imu;
    in.incl_b = f_imu;
    in.n_valid = in.n_expected = 10;
    ImuSample imu;
    InclinometerSample incl;
    comp.apply(in, imu, incl);
    EXPECT_NEAR(imu.accel_b.head<2>().norm(), 0.0, 1e-14) << k;
    EXPECT_NEAR(incl.roll_rad, 0.0, 1e-14) << k;
    EXPECT_NEAR(incl.pitch_rad, 0.0, 1e-14) << k;
    EXPECT_EQ(incl.raw_b, f_imu); // the raw vector stays as measured
  }
}
