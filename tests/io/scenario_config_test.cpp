// Scenario files (io/scenario_config.h): the shipped survey scenarios load, and the guidance,
// GNSS outage and truth perturbation sections reject what is wrong with file, key and reason.
#include "asvnav/io/scenario_config.h"

#include <gtest/gtest.h>

#include <string>

#include "asvnav/core/error.h"
#include "asvnav/core/units.h"

using namespace asvnav;

namespace {

const std::string kHead = "name: t\nduration_s: 10\n";
const std::string kGuidance =
    "guidance:\n  waypoints:\n    - {north_m: 0, east_m: 0}\n    - {north_m: 50, east_m: 0}\n";

sim::Scenario parse(const std::string& text) {
  io::YamlMap m = io::YamlMap::load_string(text, "test.yaml");
  return io::read_scenario(m);
}

std::string error_of(const std::string& text) {
  try {
    parse(text);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

} // namespace

TEST(ScenarioConfig, ShippedSurveyScenariosLoad) {
  for (const char* f : {"survey-lines", "outage-60s", "rough", "rtk-degraded"}) {
    const sim::Scenario s =
        io::load_scenario_file(std::string(ASVNAV_SOURCE_DIR) + "/config/scenarios/" + f + ".yaml");
    EXPECT_EQ(s.name, f);
    EXPECT_DOUBLE_EQ(s.duration_s, 1200.0);
    ASSERT_TRUE(s.guidance) << f;
    EXPECT_EQ(s.guidance->waypoints_n_m.size(), 32u);
    EXPECT_TRUE(s.inputs.empty());
    EXPECT_TRUE(s.truth_perturbation.enabled);
    EXPECT_EQ(s.gnss_outages.size(), std::string(f) == "outage-60s" ? 1u : 0u);
  }
  const sim::Scenario o =
      io::load_scenario_file(std::string(ASVNAV_SOURCE_DIR) + "/config/scenarios/outage-60s.yaml");
  EXPECT_DOUBLE_EQ(o.gnss_outages[0].end_s - o.gnss_outages[0].start_s, 60.0);
  const sim::Scenario d = io::load_scenario_file(std::string(ASVNAV_SOURCE_DIR) +
                                                 "/config/scenarios/rtk-degraded.yaml");
  ASSERT_TRUE(d.gnss.fix_schedule);
  EXPECT_EQ(d.gnss.fix_schedule->size(), 4u);
  EXPECT_EQ((*d.gnss.fix_schedule)[1].fix, FixQuality::kDgps);
  EXPECT_DOUBLE_EQ(*d.gnss.multipath_probability, 0.002);
  // The reference scenarios keep their schedule and have no perturbation.
  const sim::Scenario r = io::load_scenario_file(std::string(ASVNAV_SOURCE_DIR) +
                                                 "/config/scenarios/reference-disturbed.yaml");
  EXPECT_FALSE(r.guidance);
  EXPECT_FALSE(r.truth_perturbation.enabled);
}

TEST(ScenarioConfig, GuidanceOutagesAndPerturbationRoundTrip) {
  const sim::Scenario s =
      parse(kHead + kGuidance +
            "gnss_outages:\n  - {start_s: 2, end_s: 4}\n  - {start_s: 5, end_s: 6}\n"
            "truth_perturbation:\n  payload_kg: [200, 300]\n  current_speed_m_per_s: [0, 0.3]\n"
            "  current_direction_deg: [0, 90]\n  coefficient_sigma_rel_of: {d_x_per_s: 0.05}\n");
  ASSERT_TRUE(s.guidance);
  EXPECT_EQ(s.guidance->waypoints_n_m[1], Vector2d(50.0, 0.0));
  ASSERT_EQ(s.gnss_outages.size(), 2u);
  EXPECT_DOUBLE_EQ(s.gnss_outages[1].start_s, 5.0);
  const sim::TruthPerturbation& p = s.truth_perturbation;
  EXPECT_TRUE(p.enabled);
  EXPECT_DOUBLE_EQ(p.payload_kg.hi, 300.0);
  EXPECT_DOUBLE_EQ(p.coefficient_sigma_rel[0], 0.05); // d_x_per_s
  EXPECT_DOUBLE_EQ(p.coefficient_sigma_rel[1], 0.2);  // the default for the others
  EXPECT_NEAR(p.current_direction_rad->hi, kPi / 2.0, 1e-12);
  // config.used.yaml's form reads back to the same scenario.
  io::YamlMap m = io::YamlMap::load_string(YAML::Dump(io::scenario_to_yaml(s)), "used.yaml");
  const sim::Scenario b = io::read_scenario(m);
  ASSERT_TRUE(b.guidance);
  EXPECT_EQ(b.guidance->waypoints_n_m, s.guidance->waypoints_n_m);
  EXPECT_EQ(b.gnss_outages.size(), 2u);
  EXPECT_EQ(b.truth_perturbation.coefficient_sigma_rel, p.coefficient_sigma_rel);
  EXPECT_DOUBLE_EQ(b.truth_perturbation.current_speed_m_per_s->hi, 0.3);
}

// The gnss section: each key replaces the sensor file's value, absent ones keep it; it reads
// back from config.used.yaml's form.
TEST(ScenarioConfig, GnssConditionsApplyAndRoundTrip) {
  const sim::Scenario s = parse(kHead + kGuidance +
                                "gnss:\n  fix_schedule:\n    - {t_start_s: 1, t_end_s: 2, fix: "
                                "rtk_float}\n  multipath_probability: 0.01\n");
  sensors::GnssModelOptions base;
  base.correlated_sigma_vertical_m = 0.7;
  const sensors::GnssModelOptions m = sim::apply_gnss_conditions(base, s.gnss);
  ASSERT_EQ(m.schedule.size(), 1u);
  EXPECT_EQ(m.schedule[0].fix, FixQuality::kRtkFloat);
  EXPECT_DOUBLE_EQ(m.multipath_probability, 0.01);
  EXPECT_DOUBLE_EQ(m.correlated_sigma_vertical_m, 0.7); // not in the scenario: kept
  io::YamlMap y = io::YamlMap::load_string(YAML::Dump(io::scenario_to_yaml(s)), "used.yaml");
  const sim::Scenario b = io::read_scenario(y);
  ASSERT_TRUE(b.gnss.fix_schedule);
  EXPECT_DOUBLE_EQ((*b.gnss.fix_schedule)[0].t_end_s, 2.0);
  EXPECT_DOUBLE_EQ(*b.gnss.multipath_probability, 0.01);
  EXPECT_FALSE(b.gnss.latency_jitter_s);
  EXPECT_NE(error_of(kHead + kGuidance +
                     "gnss:\n  fix_schedule:\n    - {t_start_s: 1, t_end_s: 2, fix: good}\n")
                .find("fix"),
            std::string::npos);
  EXPECT_NE(error_of(kHead + kGuidance +
                     "gnss:\n  fix_schedule:\n    - {t_start_s: 1, t_end_s: 3, fix: dgps}\n"
                     "    - {t_start_s: 2, t_end_s: 4, fix: dgps}\n")
                .find("overlap"),
            std::string::npos);
  EXPECT_NE(error_of(kHead + kGuidance + "gnss:\n  multipath_probability: 2\n")
                .find("gnss.multipath_probability"),
            std::string::npos);
  EXPECT_NE(error_of(kHead + kGuidance + "gnss:\n  multipaths: 2\n").find("multipaths"),
            std::string::npos);
}

TEST(ScenarioConfig, RejectsWhatIsWrongNamingTheKey) {
  const std::string inputs = "inputs:\n  - {t_start_s: 0, thrust_N: 10, thruster_angle_deg: 0}\n";
  EXPECT_NE(error_of(kHead + kGuidance + inputs).find("exactly one of"), std::string::npos);
  EXPECT_NE(error_of(kHead).find("exactly one of"), std::string::npos);
  EXPECT_NE(error_of(kHead + "guidance:\n  waypoints:\n    - {north_m: 0, east_m: 0}\n")
                .find("at least two"),
            std::string::npos);
  EXPECT_NE(error_of(kHead + kGuidance + "  lookahead_m: -1\n").find("guidance.lookahead_m"),
            std::string::npos);
  EXPECT_NE(
      error_of(kHead + kGuidance + "gnss_outages:\n  - {start_s: 4, end_s: 2}\n").find("end_s"),
      std::string::npos);
  EXPECT_NE(error_of(kHead + kGuidance +
                     "gnss_outages:\n  - {start_s: 2, end_s: 5}\n  - {start_s: 4, end_s: 6}\n")
                .find("overlap"),
            std::string::npos);
  EXPECT_NE(error_of(kHead + kGuidance + "truth_perturbation:\n  payload_kg: [600, 130]\n")
                .find("truth_perturbation.payload_kg"),
            std::string::npos);
  EXPECT_NE(error_of(kHead + kGuidance + "truth_perturbation:\n  payload_kg: [.nan, 130]\n"), "");
  EXPECT_NE(error_of(kHead + kGuidance + "truth_perturbation:\n  current_speed_m_per_s: [0, 1]\n")
                .find("current_direction_deg"),
            std::string::npos);
  EXPECT_NE(error_of(kHead + kGuidance + "truth_perturbation:\n  payload: [1, 2]\n")
                .find("unknown key 'truth_perturbation.payload'"),
            std::string::npos);
  EXPECT_NE(error_of(kHead + kGuidance +
                     "truth_perturbation:\n  coefficient_sigma_rel_of: {d_z_per_s: 0.1}\n")
                .find("d_z_per_s"),
            std::string::npos);
  EXPECT_NE(error_of(kHead + kGuidance + "rk4_rate_hz: 300\n").find("rk4_rate_hz"),
            std::string::npos);
  EXPECT_NE(error_of(kHead + kGuidance + "rk4_rate_hz: -200\n").find("rk4_rate_hz"),
            std::string::npos);
}

// rk4_rate_hz: the default 200 Hz, a divisor of rate_hz, or at least rate_hz (one step per
// sample); config.used.yaml's form keeps it.
TEST(ScenarioConfig, Rk4RateDefaultsDividesAndRoundTrips) {
  EXPECT_DOUBLE_EQ(parse(kHead + kGuidance).rk4_rate_hz, 200.0);
  EXPECT_DOUBLE_EQ(parse(kHead + kGuidance + "rk4_rate_hz: 400\n").rk4_rate_hz, 400.0);
  const sim::Scenario s = parse(kHead + kGuidance + "rate_hz: 1000\nrk4_rate_hz: 4000\n");
  io::YamlMap m = io::YamlMap::load_string(YAML::Dump(io::scenario_to_yaml(s)), "used.yaml");
  EXPECT_DOUBLE_EQ(io::read_scenario(m).rk4_rate_hz, 4000.0);
}

TEST(ScenarioConfig, EvaluationPerturbationFileGivesTheDefaultDraws) {
  // config/evaluation/perturbed.yaml (for montecarlo --config) spells out the defaults.
  io::YamlMap m =
      io::YamlMap::load_file(std::string(ASVNAV_SOURCE_DIR) + "/config/evaluation/perturbed.yaml");
  io::YamlMap t = m.get_map("truth_perturbation");
  const sim::TruthPerturbation p = io::read_truth_perturbation(t);
  m.finish();
  const sim::TruthPerturbation d;
  EXPECT_TRUE(p.enabled);
  EXPECT_DOUBLE_EQ(p.payload_kg.lo, d.payload_kg.lo);
  EXPECT_DOUBLE_EQ(p.payload_kg.hi, d.payload_kg.hi);
  EXPECT_DOUBLE_EQ(p.added_mass_ratio_rel, d.added_mass_ratio_rel);
  EXPECT_EQ(p.coefficient_sigma_rel, d.coefficient_sigma_rel);
  EXPECT_DOUBLE_EQ(p.thrust_table_rel, d.thrust_table_rel);
  EXPECT_DOUBLE_EQ(p.thruster_position_m, d.thruster_position_m);
  EXPECT_FALSE(p.current_speed_m_per_s);
}
