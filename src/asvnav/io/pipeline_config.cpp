#include "asvnav/io/pipeline_config.h"

#include "asvnav/io/sensor_config.h"
#include "asvnav/io/vessel_config.h"

namespace asvnav::io {

nav::PipelineOptions pipeline_options(const PipelineFiles& files, const std::string& estimator,
                                      FilterConfig& fc) {
  nav::PipelineOptions po;
  const Stim300Config stim_cfg =
      files.stim300.empty() ? default_stim300_config() : load_stim300_config(files.stim300);
  const GnssConfig gnss_cfg =
      files.gnss.empty() ? default_gnss_config() : load_gnss_config(files.gnss);
  po.stim300 = stim_cfg.driver;
  po.gnss = gnss_cfg.driver;
  // Noise and geometry from the sensor files; the filter file overrides what it sets.
  fc = filter_defaults_from_sensors(stim_cfg, gnss_cfg);
  if (!files.config.empty())
    fc = load_filter_config(files.config, fc);
  po.ekf = fc.ekf;
  po.complementary = fc.complementary;
  po.ins = fc.ins;
  po.estimator = nav::estimator_from_name(estimator);
  if (!files.vessel.empty())
    po.vessel = load_vessel_file(files.vessel);
  nav::check_lever_arm_owners(po);
  return po;
}

RecordingSource::RecordingSource(RecordingReader& rec) : rec_(rec) {
  for (const RecordingDevice& d : rec.manifest().devices)
    input_.push_back(nav::pipeline_device_for_protocol(d.protocol));
}

bool RecordingSource::operator()(nav::DeviceChunk& c) {
  while (rec_.next(rc_)) {
    if (!input_[rc_.device])
      continue;
    c.device = *input_[rc_.device];
    c.t_ns = rc_.t_ns;
    c.bytes.swap(rc_.bytes);
    return true;
  }
  return false;
}

} // namespace asvnav::io
