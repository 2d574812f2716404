#pragma once
// The evaluation options of `asvnav montecarlo --config FILE` (sections `evaluation`,
// `survey`, `requirements`; every key optional, defaults of eval::StudyOptions). Strict like
// every loader: unknown keys, wrong types, NaN and out-of-range values are rejected.
#include <string>

#include <yaml-cpp/yaml.h>

#include "asvnav/eval/study.h"
#include "asvnav/io/yaml_reader.h"

namespace asvnav::io {

/// Reads the evaluation sections of `m` into `opt` (keys not present keep their value;
/// `evaluation.estimators` is a selection of eval::montecarlo_estimator_names() with "ekf" in it,
/// and `evaluation.verdict_estimator` must be one of them: eval::montecarlo_estimator_selection).
/// Does not call m.finish(): the caller may read further sections (e.g. `filter`) first.
void read_study_options(YamlMap& m, eval::StudyOptions& opt);

/// The options as YAML in the file schema, for config.used.yaml.
YAML::Node study_options_to_yaml(const eval::StudyOptions& opt);

} // namespace asvnav::io
