#pragma once
// Channels of a STIM300 recording for `asvnav allan`, and the datasheet comparison.
//
// The recording is read through io::RecordingReader (DESIGN.md, "Interfaces"): its stim300
// device's bytes are framed and decoded once (protocol/stim300_framer); the
// nine channels (gyro x/y/z in rad/s, accelerometer and inclinometer x/y/z in m/s^2) are
// written as float files into a temporary folder, and each Allan worker loads one channel at a
// time, so memory stays at (threads x one channel) for a 24 h recording.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "asvnav/analysis/allan.h"
#include "asvnav/io/output.h"

namespace asvnav::app {

struct ChannelInfo {
  std::string name; ///< e.g. gyro_x
  std::string unit; ///< rad/s, m/s^2 or a user label
  std::string kind; ///< gyro, acc, incl, or empty for text input
};

class RecordingChannels {
public:
  virtual ~RecordingChannels() = default;
  virtual double tau0_s() const = 0;
  virtual std::size_t samples() const = 0;
  virtual const std::vector<ChannelInfo>& channels() const = 0;
  /// Samples of channel k (thread-safe).
  virtual std::vector<float> load(std::size_t k) const = 0;
  /// Framing statistics and notes for summary.json.
  virtual io::Json report() const = 0;
};

/// Opens the recording `dir` and its stim300 device (the datagram type from the device's
/// protocol, e.g. "stim300-0x93", else detected from the bytes). tau0: `tau0` if given, else
/// 1 / the device's sample_rate_hz in the manifest if it has one, else 1/2000 s (the thesis's
/// rate; reported as assumed). Throws FileError if `dir` is not a readable recording, has no
/// stim300 device, no decodable datagram, or a channel the analysis needs is absent
/// (datagram without accelerometers or inclinometers), or if more than 1 % of the samples are
/// missing (counter gaps: the sampling would not be uniform).
std::unique_ptr<RecordingChannels> open_recording_channels(const std::string& dir,
                                                           std::optional<double> tau0);

/// Coefficients converted to datasheet units (deg/sqrt(h), deg/h, m/s/sqrt(h), mg, ...) and,
/// when `sensors_yaml` names a readable sensor file with matching keys, the datasheet values
/// and the ratio measured / datasheet.
io::Json datasheet_comparison(const ChannelInfo& ch, const analysis::NoiseCoefficients& c,
                              const std::string& sensors_yaml);

} // namespace asvnav::app
