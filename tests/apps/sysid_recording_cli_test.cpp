// `asvnav sysid --recording`: decay scenarios simulated with sensor emulation
// (`asvnav simulate --raw`: STIM300 and GNSS bytes with the configured noise), decoded by the
// drivers and fitted; each coefficient must match the simulator's vessel within the issue's
// 2 % (surge and sway, limited by the GNSS velocity noise: within 2 of their reported standard
// errors).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "asvnav/vessel/params.h"
#include "cli_util.h"

// Its own namespace: the CLI tests are compiled as unity files (tests/CMakeLists.txt).
namespace sysid_recording_cli_test {

using namespace asvnav;
namespace fs = std::filesystem;
using asvnav::testing::run;
using asvnav::testing::tmpdir;
using asvnav::testing::write;

namespace {

// A calm, unforced decay from an initial state.
std::string simulate_decay(const std::string& d, const std::string& name, double duration_s,
                           const std::string& initial) {
  const std::string sc = d + "/" + name + ".yaml";
  write(sc, "name: " + name + "\nduration_s: " + std::to_string(duration_s) +
                "\nrate_hz: 2000.0\nseed: 3\ninitial:\n" + initial +
                "inputs:\n  - t_start_s: 0.0\n    thrust_N: 0.0\n    thruster_angle_deg: 0.0\n");
  const std::string out = d + "/" + name;
  const auto r = run("simulate --scenario " + sc + " --raw --out " + out);
  EXPECT_EQ(r.rc, 0) << r.err;
  return out + "/recording";
}

void expect_coefficient(const nlohmann::json& s, const std::string& key, double truth) {
  const double v = s["coefficients"][key]["value"];
  const double se = s["coefficients"][key]["stderr"];
  EXPECT_NEAR(v, truth, std::max(2.0 * se, 0.02 * std::abs(truth))) << key << " stderr " << se;
  EXPECT_NEAR(v, truth, 0.02 * std::abs(truth)) << key; // the issue's tolerance
}

nlohmann::json sysid(const std::string& rec, const std::string& axis, const std::string& out,
                     const std::string& extra = "") {
  const auto r = run("sysid --recording " + rec + " --axis " + axis + " " + extra +
                     " --no-figures --out " + out);
  EXPECT_EQ(r.rc, 0) << r.err;
  return asvnav::testing::load_json(out + "/summary.json");
}

} // namespace

TEST(SysidRecordingCli, DecaysOfEveryAxisFromEmulatedSensors) {
  const auto p = vessel::falcon360t_defaults();
  const auto d = tmpdir("sysid_rec");
  // roll: inclinometer roll angle
  const auto roll = simulate_decay(d, "roll", 8.0, "  attitude_deg: [2.0, 0.0, 0.0]\n");
  const auto sr = sysid(roll, "roll", d + "/roll_out");
  EXPECT_EQ(sr["column"], "incl_roll_rad");
  EXPECT_EQ(sr["input_kind"], "recording");
  expect_coefficient(sr, "d_phi_per_s", p.d_phi_per_s);
  expect_coefficient(sr, "B_phi_per_s2", p.B_phi_per_s2);
  const auto pitch = simulate_decay(d, "pitch", 8.0, "  attitude_deg: [0.0, 1.0, 0.0]\n");
  const auto sp = sysid(pitch, "pitch", d + "/pitch_out");
  EXPECT_EQ(sp["column"], "incl_pitch_rad");
  expect_coefficient(sp, "d_theta_per_s", p.d_theta_per_s);
  expect_coefficient(sp, "B_theta_per_s2", p.B_theta_per_s2);
  // yaw: gyro z rate
  const auto yaw =
      simulate_decay(d, "yaw", 15.0, "  angular_velocity_b_deg_per_s: [0.0, 0.0, 5.7]\n");
  const auto sy = sysid(yaw, "yaw", d + "/yaw_out");
  EXPECT_EQ(sy["column"], "gyro_z_rad_per_s");
  expect_coefficient(sy, "d_psi_per_s", p.d_psi_per_s);
  // sway: GNSS velocity rotated by the GNSS heading
  const auto sway = simulate_decay(d, "sway", 15.0, "  velocity_b_m_per_s: [0.0, 0.3, 0.0]\n");
  const auto sw = sysid(sway, "sway", d + "/sway_out");
  EXPECT_EQ(sw["column"], "gnss_v_m_per_s");
  // The sway decay's 15 s of GNSS velocity give d_y a standard error of about 7 % (0.015-0.022
  // 1/s over seeds): the criterion for noisy data, as for surge.
  EXPECT_NEAR(sw["coefficients"]["d_y_per_s"]["value"].get<double>(), p.d_y_per_s,
              2.0 * sw["coefficients"]["d_y_per_s"]["stderr"].get<double>());
  // surge: GNSS velocity at 5 Hz with 0.03 m/s noise; the quadratic term is small against the
  // noise, so here the criterion is the issue's one for noisy data: within 2 reported sigma.
  const auto surge = simulate_decay(d, "surge", 30.0, "  velocity_b_m_per_s: [3.0, 0.0, 0.0]\n");
  const auto su = sysid(surge, "surge", d + "/surge_out");
  EXPECT_EQ(su["column"], "gnss_u_m_per_s");
  for (const auto& [key, truth] :
       {std::pair{"d_x_per_s", p.d_x_per_s}, std::pair{"d_x_nl_per_m", p.d_x_nl_per_m}})
    EXPECT_NEAR(su["coefficients"][key]["value"].get<double>(), truth,
                2.0 * su["coefficients"][key]["stderr"].get<double>())
        << key;
  // heave: accelerometer z (a damped oscillation about -g)
  const auto heave = simulate_decay(d, "heave", 4.0, "  position_n_m: [0.0, 0.0, 0.05]\n");
  // (M_33 from the vessel file; ctest runs in the build folder, so an absolute path)
  const auto sh =
      sysid(heave, "heave", d + "/heave_out",
            "--vessel " + std::string(ASVNAV_SOURCE_DIR) + "/config/vessels/falcon360t.yaml");
  EXPECT_EQ(sh["column"], "accel_z_m_per_s2");
  expect_coefficient(sh, "heave_stiffness_N_per_m", p.heave_stiffness_N_per_m);
  EXPECT_NEAR(sh["coefficients"]["heave_damping_ratio"]["value"].get<double>(),
              p.heave_damping_ratio, 0.02 * p.heave_damping_ratio);

  // Axes the recording cannot support, and other bad input: one clear message.
  fs::create_directories(d + "/nostim");
  write(d + "/nostim/manifest.json",
        R"({"format":"asvnav-recording","format_version":1,"start_host_ns":0,"devices":[]})");
  struct Case {
    std::string args;
    int rc;
    std::string msg;
  };
  const std::vector<Case> cases = {
      {"sysid --recording " + d + "/nostim --axis roll --out " + d + "/o", 1, "no stim300 device"},
      {"sysid --recording " + d + "/nostim --axis surge --out " + d + "/o", 1, "no gnss device"},
      {"sysid --recording " + d + "/missing --axis yaw --out " + d + "/o", 1, "no folder"},
      {"sysid --recording " + roll + " --axis twist --out " + d + "/o", 2, "twist"},
      {"sysid --axis yaw --out " + d + "/o", 2, "--recording"},
      {"sysid " + d + "/x.csv --recording " + roll + " --axis yaw --out " + d + "/o", 2,
       "--recording"},
      {"sysid --recording " + roll + " --axis yaw --column r --out " + d + "/o", 2, "--column"},
  };
  for (const auto& c : cases) {
    const auto r = run(c.args);
    EXPECT_EQ(r.rc, c.rc) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.msg), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_LE(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
}

} // namespace sysid_recording_cli_test
