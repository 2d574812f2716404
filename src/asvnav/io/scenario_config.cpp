#include "asvnav/io/scenario_config.h"

#include <cmath>
#include <limits>
#include <optional>

#include "asvnav/core/fix_quality.h"
#include "asvnav/core/types.h"
#include "asvnav/core/units.h"
#include "asvnav/io/vessel_config.h"

namespace asvnav::io {

namespace {

Vector3d vec3(const std::vector<double>& v, double scale = 1.0) {
  return Vector3d(v[0], v[1], v[2]) * scale;
}

YAML::Node flow(const Vector3d& v, double scale = 1.0) {
  YAML::Node n(YAML::NodeType::Sequence);
  for (int i = 0; i < 3; ++i)
    n.push_back(yaml_number(v(i) * scale));
  n.SetStyle(YAML::EmitterStyle::Flow);
  return n;
}

YAML::Node flow2(double a, double b) {
  YAML::Node n(YAML::NodeType::Sequence);
  n.push_back(yaml_number(a));
  n.push_back(yaml_number(b));
  n.SetStyle(YAML::EmitterStyle::Flow);
  return n;
}

sim::UniformRange get_range(YamlMap& m, const std::string& key, double lo, double hi,
                            double scale = 1.0) {
  const std::vector<double> v = m.get_doubles(key, 2);
  if (v[0] > v[1])
    m.fail(key, "expected [min, max] with min <= max");
  if (v[0] < lo || v[1] > hi)
    m.fail(key, "must lie within [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return {v[0] * scale, v[1] * scale};
}

std::optional<sim::UniformRange> get_range_optional(YamlMap& m, const std::string& key, double lo,
                                                    double hi, double scale = 1.0) {
  if (!m.has(key)) {
    (void)m.get_doubles(key, 2, {0.0, 0.0}); // marks the key as read
    return std::nullopt;
  }
  return get_range(m, key, lo, hi, scale);
}

sim::GuidanceOptions read_guidance(YamlMap& g) {
  sim::GuidanceOptions o;
  for (auto& w : g.get_map_list("waypoints")) {
    o.waypoints_n_m.emplace_back(w.get_double("north_m"), w.get_double("east_m"));
    w.finish();
  }
  if (o.waypoints_n_m.size() < 2)
    g.fail("waypoints", "needs at least two waypoints");
  for (std::size_t i = 1; i < o.waypoints_n_m.size(); ++i)
    if ((o.waypoints_n_m[i] - o.waypoints_n_m[i - 1]).norm() < 1e-6)
      g.fail("waypoints",
             "waypoints " + std::to_string(i - 1) + " and " + std::to_string(i) + " coincide");
  o.surge_force_N = g.get_double_in("surge_force_N", 1e-3, 1e4, o.surge_force_N);
  o.lookahead_m = g.get_double_in("lookahead_m", 0.1, 1e4, o.lookahead_m);
  o.acceptance_radius_m = g.get_double_in("acceptance_radius_m", 0.1, 1e4, o.acceptance_radius_m);
  o.heading_natural_frequency_rad_per_s = g.get_double_in(
      "heading_natural_frequency_rad_per_s", 1e-3, 100.0, o.heading_natural_frequency_rad_per_s);
  o.heading_damping_ratio =
      g.get_double_in("heading_damping_ratio", 0.05, 10.0, o.heading_damping_ratio);
  o.rate_hz = g.get_double_in("rate_hz", 0.1, 2000.0, o.rate_hz);
  g.finish();
  return o;
}
} // namespace

sim::TruthPerturbation read_truth_perturbation(YamlMap& t) {
  sim::TruthPerturbation o;
  o.enabled = t.get_bool("enabled", true);
  o.payload_kg = get_range_optional(t, "payload_kg", 0.0, 1e5).value_or(o.payload_kg);
  o.added_mass_ratio_rel =
      t.get_double_in("added_mass_ratio_rel", 0.0, 0.99, o.added_mass_ratio_rel);
  const double s_all = t.get_double_in("coefficient_sigma_rel", 0.0, 1.0, 0.2);
  o.coefficient_sigma_rel.fill(s_all);
  if (auto per = t.get_map_optional("coefficient_sigma_rel_of")) {
    const auto& names = sim::perturbed_coefficient_names();
    for (int i = 0; i < sim::kPerturbedCoefficients; ++i)
      o.coefficient_sigma_rel[i] = per->get_double_in(names[i], 0.0, 1.0, s_all);
    per->finish();
  }
  o.thrust_table_rel = t.get_double_in("thrust_table_rel", 0.0, 0.99, o.thrust_table_rel);
  o.thruster_position_m = t.get_double_in("thruster_position_m", 0.0, 1.0, o.thruster_position_m);
  o.current_speed_m_per_s = get_range_optional(t, "current_speed_m_per_s", 0.0, 10.0);
  o.current_direction_rad =
      get_range_optional(t, "current_direction_deg", -360.0, 360.0, kDegToRad);
  if (o.current_speed_m_per_s.has_value() != o.current_direction_rad.has_value())
    t.fail(o.current_speed_m_per_s ? "current_speed_m_per_s" : "current_direction_deg",
           "give both current_speed_m_per_s and current_direction_deg, or neither");
  o.wave_amplitude_scale = get_range_optional(t, "wave_amplitude_scale", 0.0, 10.0);
  o.wave_period_scale = get_range_optional(t, "wave_period_scale", 0.01, 10.0);
  o.imu_gyro_scale_ppm = t.get_double_in("imu_gyro_scale_ppm", 0.0, 1e5, o.imu_gyro_scale_ppm);
  o.imu_accel_scale_ppm = t.get_double_in("imu_accel_scale_ppm", 0.0, 1e5, o.imu_accel_scale_ppm);
  o.imu_misalignment_rad =
      1e-3 * t.get_double_in("imu_misalignment_mrad", 0.0, 100.0, 1e3 * o.imu_misalignment_rad);
  t.finish();
  sim::validate(o);
  return o;
}

const std::vector<std::string>& truth_perturbation_scalar_keys() {
  static const std::vector<std::string> keys = [] {
    std::vector<std::string> k = {"added_mass_ratio_rel", "coefficient_sigma_rel",
                                  "thrust_table_rel",     "thruster_position_m",
                                  "imu_gyro_scale_ppm",   "imu_accel_scale_ppm",
                                  "imu_misalignment_mrad"};
    for (const char* n : sim::perturbed_coefficient_names())
      k.push_back(std::string("coefficient_sigma_rel_of.") + n);
    return k;
  }();
  return keys;
}

void set_truth_perturbation_key(sim::TruthPerturbation& o, const std::string& key, double v) {
  const auto& names = sim::perturbed_coefficient_names();
  if (key == "added_mass_ratio_rel") {
    o.added_mass_ratio_rel = v;
  } else if (key == "coefficient_sigma_rel") {
    o.coefficient_sigma_rel.fill(v);
  } else if (key == "thrust_table_rel") {
    o.thrust_table_rel = v;
  } else if (key == "thruster_position_m") {
    o.thruster_position_m = v;
  } else if (key == "imu_gyro_scale_ppm") {
    o.imu_gyro_scale_ppm = v;
  } else if (key == "imu_accel_scale_ppm") {
    o.imu_accel_scale_ppm = v;
  } else if (key == "imu_misalignment_mrad") {
    o.imu_misalignment_rad = 1e-3 * v;
  } else {
    const std::string prefix = "coefficient_sigma_rel_of.";
    bool found = false;
    for (int i = 0; i < sim::kPerturbedCoefficients && key.rfind(prefix, 0) == 0; ++i)
      if (key.substr(prefix.size()) == names[i]) {
        o.coefficient_sigma_rel[i] = v;
        found = true;
      }
    if (!found) {
      std::string all;
      for (const std::string& k : truth_perturbation_scalar_keys())
        all += (all.empty() ? "" : ", ") + k;
      throw ConfigError("truth_perturbation key '" + key + "' is not one of " + all);
    }
  }
  sim::validate(o);
}

YAML::Node truth_perturbation_to_yaml(const sim::TruthPerturbation& o) {
  YAML::Node n;
  n["enabled"] = o.enabled;
  n["payload_kg"] = flow2(o.payload_kg.lo, o.payload_kg.hi);
  n["added_mass_ratio_rel"] = yaml_number(o.added_mass_ratio_rel);
  const auto& names = sim::perturbed_coefficient_names();
  for (int i = 0; i < sim::kPerturbedCoefficients; ++i)
    n["coefficient_sigma_rel_of"][names[i]] = yaml_number(o.coefficient_sigma_rel[i]);
  n["thrust_table_rel"] = yaml_number(o.thrust_table_rel);
  n["thruster_position_m"] = yaml_number(o.thruster_position_m);
  if (o.current_speed_m_per_s)
    n["current_speed_m_per_s"] = flow2(o.current_speed_m_per_s->lo, o.current_speed_m_per_s->hi);
  if (o.current_direction_rad)
    n["current_direction_deg"] =
        flow2(rad2deg(o.current_direction_rad->lo), rad2deg(o.current_direction_rad->hi));
  if (o.wave_amplitude_scale)
    n["wave_amplitude_scale"] = flow2(o.wave_amplitude_scale->lo, o.wave_amplitude_scale->hi);
  if (o.wave_period_scale)
    n["wave_period_scale"] = flow2(o.wave_period_scale->lo, o.wave_period_scale->hi);
  n["imu_gyro_scale_ppm"] = yaml_number(o.imu_gyro_scale_ppm);
  n["imu_accel_scale_ppm"] = yaml_number(o.imu_accel_scale_ppm);
  n["imu_misalignment_mrad"] = yaml_number(1e3 * o.imu_misalignment_rad);
  return n;
}

sim::Scenario read_scenario(YamlMap& m) {
  sim::Scenario s;
  s.name = m.get_string("name", "unnamed");
  s.duration_s = m.get_positive("duration_s");
  s.rate_hz = m.get_positive("rate_hz", 2000.0);
  {
    const double period_ns = 1e9 / s.rate_hz;
    if (std::abs(period_ns - std::round(period_ns)) > 1e-6)
      m.fail("rate_hz", "must give a whole number of nanoseconds per step (e.g. 2000)");
  }
  s.rk4_rate_hz = m.get_positive("rk4_rate_hz", s.rk4_rate_hz);
  if (s.rk4_rate_hz < s.rate_hz) {
    const double r = s.rate_hz / s.rk4_rate_hz;
    if (std::abs(r - std::round(r)) > 1e-9 * r)
      m.fail("rk4_rate_hz", "must divide rate_hz (e.g. 200 for 2000) or be at least rate_hz");
  }
  const long long seed = m.get_int("seed", 1);
  if (seed < 0)
    m.fail("seed", "must be >= 0");
  s.seed = static_cast<std::uint64_t>(seed);

  if (auto in = m.get_map_optional("initial")) {
    auto get3 = [&](const std::string& key, double scale) {
      return vec3(in->get_doubles(key, 3, {0.0, 0.0, 0.0}), scale);
    };
    s.eta0.head<3>() = get3("position_n_m", 1.0);
    s.eta0.tail<3>() = get3("attitude_deg", kDegToRad);
    s.nu0.head<3>() = get3("velocity_b_m_per_s", 1.0);
    s.nu0.tail<3>() = get3("angular_velocity_b_deg_per_s", kDegToRad);
    if (std::abs(s.eta0(4)) >= kPi / 2)
      in->fail("attitude_deg", "pitch must be within +-90 deg");
    in->finish();
  }

  if (m.has("guidance") == m.has("inputs"))
    m.fail(m.has("inputs") ? "inputs" : "guidance",
           "give exactly one of 'inputs' (a schedule) and 'guidance' (waypoints)");
  if (auto g = m.get_map_optional("guidance"))
    s.guidance = read_guidance(*g);
  std::vector<YamlMap> segs;
  if (m.has("inputs")) {
    segs = m.get_map_list("inputs");
    if (segs.empty())
      m.fail("inputs", "needs at least one segment");
  }
  double prev = -kInf;
  for (auto& g : segs) {
    sim::InputSegment seg;
    seg.t_start_s = g.get_double_in("t_start_s", 0.0, kInf);
    if (!(seg.t_start_s > prev))
      g.fail("t_start_s", "segment start times must increase strictly");
    prev = seg.t_start_s;
    const bool has_f = g.has("thrust_N"), has_l = g.has("throttle_lever_deg");
    if (has_f == has_l)
      g.fail(has_f ? "thrust_N" : "", "give exactly one of 'thrust_N' and 'throttle_lever_deg'");
    if (has_f) {
      seg.mode = sim::InputSegment::Mode::kThrust;
      seg.thrust_N = g.get_double_in("thrust_N", 0.0, kInf);
    } else {
      seg.mode = sim::InputSegment::Mode::kLever;
      seg.lever_rad = deg2rad(g.get_double_in("throttle_lever_deg", 0.0, 90.0));
    }
    seg.thruster_angle_rad = deg2rad(g.get_double_in("thruster_angle_deg", -90.0, 90.0));
    g.finish();
    s.inputs.push_back(seg);
  }

  s.current_n_m_per_s = vec3(m.get_doubles("current_n_m_per_s", 3, {0.0, 0.0, 0.0}));

  if (auto w = m.get_map_optional("waves")) {
    s.waves.components = static_cast<int>(w->get_int_in("components", 0, 1000, 0));
    s.waves.period_min_s = w->get_positive("period_min_s");
    s.waves.period_max_s = w->get_positive("period_max_s");
    if (s.waves.period_max_s < s.waves.period_min_s)
      w->fail("period_max_s", "must be >= period_min_s");
    s.waves.slope_amplitude_min_rad =
        deg2rad(w->get_double_in("slope_amplitude_min_deg", 0.0, 45.0));
    s.waves.slope_amplitude_max_rad =
        deg2rad(w->get_double_in("slope_amplitude_max_deg", 0.0, 45.0));
    if (s.waves.slope_amplitude_max_rad < s.waves.slope_amplitude_min_rad)
      w->fail("slope_amplitude_max_deg", "must be >= slope_amplitude_min_deg");
    s.waves.heave_force = w->get_bool("heave_force", false);
    w->finish();
  }
  if (m.has("gnss_outages")) {
    double prev_end = -kInf;
    for (auto& w : m.get_map_list("gnss_outages")) {
      sim::TimeWindow o;
      o.start_s = w.get_double_in("start_s", 0.0, kInf);
      o.end_s = w.get_double_in("end_s", 0.0, kInf);
      if (!(o.end_s > o.start_s))
        w.fail("end_s", "must be after start_s");
      if (!(o.start_s >= prev_end))
        w.fail("start_s", "outages must be sorted and must not overlap");
      prev_end = o.end_s;
      w.finish();
      s.gnss_outages.push_back(o);
    }
  }
  if (auto g = m.get_map_optional("gnss")) {
    sim::GnssConditions& c = s.gnss;
    if (g->has("fix_schedule")) {
      std::vector<sensors::FixEvent> events;
      double prev_end = -kInf;
      for (auto& e : g->get_map_list("fix_schedule")) {
        sensors::FixEvent ev;
        ev.t_start_s = e.get_double_in("t_start_s", 0.0, kInf);
        ev.t_end_s = e.get_double_in("t_end_s", 0.0, kInf);
        if (!(ev.t_end_s > ev.t_start_s))
          e.fail("t_end_s", "must be after t_start_s");
        if (!(ev.t_start_s >= prev_end))
          e.fail("t_start_s", "fix periods must be sorted and must not overlap");
        prev_end = ev.t_end_s;
        const std::string name = e.get_string("fix");
        const auto q = fix_quality_from_name(name);
        if (!q)
          e.fail("fix", "must be none, autonomous, dgps, rtk_float or rtk_fixed");
        ev.fix = *q;
        e.finish();
        events.push_back(ev);
      }
      c.fix_schedule = std::move(events);
    }
    const auto opt = [&](const char* key, double lo, double hi) -> std::optional<double> {
      if (!g->has(key))
        return std::nullopt;
      return g->get_double_in(key, lo, hi);
    };
    c.correlated_sigma_horizontal_m = opt("correlated_sigma_horizontal_m", 0.0, 100.0);
    c.correlated_sigma_vertical_m = opt("correlated_sigma_vertical_m", 0.0, 100.0);
    c.correlated_time_constant_s = opt("correlated_time_constant_s", 1e-3, 1e6);
    c.multipath_probability = opt("multipath_probability", 0.0, 1.0);
    c.multipath_sigma_m = opt("multipath_sigma_m", 0.0, 1000.0);
    c.latency_jitter_s = opt("latency_jitter_s", 0.0, 10.0);
    g->finish();
  }
  if (auto t = m.get_map_optional("truth_perturbation"))
    s.truth_perturbation = read_truth_perturbation(*t);
  m.finish();
  return s;
}

sim::Scenario load_scenario_file(const std::string& path) {
  YamlMap m = YamlMap::load_file(path);
  return read_scenario(m);
}

YAML::Node scenario_to_yaml(const sim::Scenario& s) {
  YAML::Node n;
  n["name"] = s.name;
  n["duration_s"] = yaml_number(s.duration_s);
  n["rate_hz"] = yaml_number(s.rate_hz);
  n["rk4_rate_hz"] = yaml_number(s.rk4_rate_hz);
  n["seed"] = static_cast<long long>(s.seed);
  n["initial"]["position_n_m"] = flow(s.eta0.head<3>());
  n["initial"]["attitude_deg"] = flow(s.eta0.tail<3>(), kRadToDeg);
  n["initial"]["velocity_b_m_per_s"] = flow(s.nu0.head<3>());
  n["initial"]["angular_velocity_b_deg_per_s"] = flow(s.nu0.tail<3>(), kRadToDeg);
  YAML::Node in(YAML::NodeType::Sequence);
  for (const auto& g : s.inputs) {
    YAML::Node e;
    e["t_start_s"] = yaml_number(g.t_start_s);
    if (g.mode == sim::InputSegment::Mode::kThrust)
      e["thrust_N"] = yaml_number(g.thrust_N);
    else
      e["throttle_lever_deg"] = yaml_number(rad2deg(g.lever_rad));
    e["thruster_angle_deg"] = yaml_number(rad2deg(g.thruster_angle_rad));
    in.push_back(e);
  }
  if (!s.inputs.empty())
    n["inputs"] = in;
  if (s.guidance) {
    const sim::GuidanceOptions& g = *s.guidance;
    YAML::Node wp(YAML::NodeType::Sequence);
    for (const auto& w : g.waypoints_n_m) {
      YAML::Node e;
      e["north_m"] = yaml_number(w.x());
      e["east_m"] = yaml_number(w.y());
      e.SetStyle(YAML::EmitterStyle::Flow);
      wp.push_back(e);
    }
    n["guidance"]["waypoints"] = wp;
    n["guidance"]["surge_force_N"] = yaml_number(g.surge_force_N);
    n["guidance"]["lookahead_m"] = yaml_number(g.lookahead_m);
    n["guidance"]["acceptance_radius_m"] = yaml_number(g.acceptance_radius_m);
    n["guidance"]["heading_natural_frequency_rad_per_s"] =
        yaml_number(g.heading_natural_frequency_rad_per_s);
    n["guidance"]["heading_damping_ratio"] = yaml_number(g.heading_damping_ratio);
    n["guidance"]["rate_hz"] = yaml_number(g.rate_hz);
  }
  n["current_n_m_per_s"] = flow(s.current_n_m_per_s);
  n["waves"]["components"] = s.waves.components;
  n["waves"]["period_min_s"] = yaml_number(s.waves.period_min_s);
  n["waves"]["period_max_s"] = yaml_number(s.waves.period_max_s);
  n["waves"]["slope_amplitude_min_deg"] = yaml_number(rad2deg(s.waves.slope_amplitude_min_rad));
  n["waves"]["slope_amplitude_max_deg"] = yaml_number(rad2deg(s.waves.slope_amplitude_max_rad));
  n["waves"]["heave_force"] = s.waves.heave_force;
  if (!s.gnss_outages.empty()) {
    YAML::Node o(YAML::NodeType::Sequence);
    for (const auto& w : s.gnss_outages) {
      YAML::Node e;
      e["start_s"] = yaml_number(w.start_s);
      e["end_s"] = yaml_number(w.end_s);
      e.SetStyle(YAML::EmitterStyle::Flow);
      o.push_back(e);
    }
    n["gnss_outages"] = o;
  }
  const sim::GnssConditions& c = s.gnss;
  if (c.fix_schedule) {
    YAML::Node list(YAML::NodeType::Sequence);
    for (const auto& ev : *c.fix_schedule) {
      YAML::Node e;
      e["t_start_s"] = yaml_number(ev.t_start_s);
      e["t_end_s"] = yaml_number(ev.t_end_s);
      e["fix"] = fix_quality_name(ev.fix);
      e.SetStyle(YAML::EmitterStyle::Flow);
      list.push_back(e);
    }
    n["gnss"]["fix_schedule"] = list;
  }
  const std::pair<const char*, const std::optional<double>*> values[] = {
      {"correlated_sigma_horizontal_m", &c.correlated_sigma_horizontal_m},
      {"correlated_sigma_vertical_m", &c.correlated_sigma_vertical_m},
      {"correlated_time_constant_s", &c.correlated_time_constant_s},
      {"multipath_probability", &c.multipath_probability},
      {"multipath_sigma_m", &c.multipath_sigma_m},
      {"latency_jitter_s", &c.latency_jitter_s}};
  for (const auto& [key, v] : values)
    if (*v)
      n["gnss"][key] = yaml_number(**v);
  if (s.truth_perturbation.enabled)
    n["truth_perturbation"] = truth_perturbation_to_yaml(s.truth_perturbation);
  return n;
}

} // namespace asvnav::io
