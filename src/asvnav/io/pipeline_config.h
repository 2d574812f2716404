#pragma once
// The navigation pipeline over a recording, as `asvnav filter`, `asvnav smooth` and the Python
// module's filter_recording run it: its options from the configuration files, and the
// recording's chunks as the pipeline's input.
#include <optional>
#include <string>
#include <vector>

#include "asvnav/io/filter_config.h"
#include "asvnav/io/recording.h"
#include "asvnav/nav/pipeline.h"

namespace asvnav::io {

/// The configuration files of a pipeline run (empty: the defaults).
struct PipelineFiles {
  std::string config, vessel, stim300, gnss;
};

/// The pipeline's options: noise and geometry from the sensor files, overridden by what the
/// filter file sets (returned in fc), the vessel file, and the navigation estimator by name.
/// Throws ConfigError (a bad file or value, lever arms set twice) before any output.
nav::PipelineOptions pipeline_options(const PipelineFiles& files, const std::string& estimator,
                                      FilterConfig& fc);

/// The pipeline's chunk source over a recording, for nav::run_threaded: the recording's chunks
/// in order, those of devices the pipeline does not read (by their manifest protocol) skipped.
class RecordingSource {
public:
  explicit RecordingSource(RecordingReader& rec);
  bool operator()(nav::DeviceChunk& c);

private:
  RecordingReader& rec_;
  std::vector<std::optional<nav::PipelineDevice>> input_; ///< per recorded device
  RecordingChunk rc_;
};

} // namespace asvnav::io
