#include "asvnav/io/montecarlo_config.h"

#include "asvnav/core/units.h"
#include "asvnav/eval/mc_run.h"

namespace asvnav::io {

void read_study_options(YamlMap& m, eval::StudyOptions& opt) {
  if (auto e = m.get_map_optional("evaluation")) {
    opt.eval_rate_hz = e->get_double_in("rate_hz", 0.1, 200.0, opt.eval_rate_hz);
    opt.convergence_time_s =
        e->get_double_in("convergence_time_s", 0.0, 1e6, opt.convergence_time_s);
    opt.consistency_confidence =
        e->get_double_in("consistency_confidence", 0.5, 0.999999, opt.consistency_confidence);
    opt.verdict_estimator = e->get_choice("verdict_estimator", eval::montecarlo_estimator_names(),
                                          opt.verdict_estimator);
    const bool listed = e->has("estimators");
    opt.estimators =
        e->get_choices("estimators", eval::montecarlo_estimator_names(), opt.estimators);
    try {
      opt.estimators =
          eval::montecarlo_estimator_selection(opt.estimators, opt.verdict_estimator, "");
    } catch (const ConfigError& x) {
      e->fail(listed ? "estimators" : "verdict_estimator", x.what());
    }
    e->finish();
  }
  if (auto s = m.get_map_optional("survey")) {
    opt.geometry.depth_m = s->get_double_in("depth_m", 0.1, 12000.0, opt.geometry.depth_m);
    opt.geometry.swath_angle_rad = deg2rad(
        s->get_double_in("swath_angle_deg", 1.0, 170.0, rad2deg(opt.geometry.swath_angle_rad)));
    s->finish();
  }
  if (auto r = m.get_map_optional("requirements")) {
    opt.limits.thu95_m = r->get_double_in("thu95_m", 1e-6, 1e6, opt.limits.thu95_m);
    opt.limits.tilt_error_p95_deg =
        r->get_double_in("tilt_error_p95_deg", 1e-9, 90.0, opt.limits.tilt_error_p95_deg);
    opt.limits.heading_error_p95_deg =
        r->get_double_in("heading_error_p95_deg", 1e-9, 180.0, opt.limits.heading_error_p95_deg);
    r->finish();
  }
}

YAML::Node study_options_to_yaml(const eval::StudyOptions& opt) {
  YAML::Node n;
  n["evaluation"]["rate_hz"] = opt.eval_rate_hz;
  n["evaluation"]["convergence_time_s"] = opt.convergence_time_s;
  n["evaluation"]["consistency_confidence"] = opt.consistency_confidence;
  n["evaluation"]["verdict_estimator"] = opt.verdict_estimator;
  for (const std::string& name : opt.estimators)
    n["evaluation"]["estimators"].push_back(name);
  n["survey"]["depth_m"] = opt.geometry.depth_m;
  n["survey"]["swath_angle_deg"] = rad2deg(opt.geometry.swath_angle_rad);
  n["requirements"]["thu95_m"] = opt.limits.thu95_m;
  n["requirements"]["tilt_error_p95_deg"] = opt.limits.tilt_error_p95_deg;
  n["requirements"]["heading_error_p95_deg"] = opt.limits.heading_error_p95_deg;
  return n;
}

} // namespace asvnav::io
