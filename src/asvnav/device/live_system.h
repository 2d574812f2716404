#pragma once
// The onboard system (docs/live.md): device readers -> one stream of chunks in receive order ->
// raw recording -> the estimation pipeline (nav::Pipeline) -> the navigation solution at the
// monitoring point -> outputs at their rates. Decides nothing about estimation: it moves bytes
// and times between the readers, the recorder, the pipeline and the writers.
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "asvnav/device/chunk_queue.h"
#include "asvnav/device/input.h"
#include "asvnav/device/output.h"
#include "asvnav/device/uri.h"
#include "asvnav/io/recording.h"
#include "asvnav/nav/output_formats.h"
#include "asvnav/nav/pipeline.h"
#include "asvnav/nav/solution.h"

namespace asvnav::device {

/// One input device of the live system.
struct LiveDevice {
  std::string name; ///< "stim300", "gnss", "encoders"
  nav::PipelineDevice role = nav::PipelineDevice::kStim300;
  DeviceUri uri;
  std::string protocol; ///< recording manifest protocol, e.g. "stim300-0x93", "nmea0183"
};

/// One output to survey software.
struct LiveOutput {
  nav::OutputFormat format = nav::OutputFormat::kNmea;
  DeviceUri uri;
  double rate_hz = 10.0; ///< epochs per second, at most the filter rate
};

struct LiveOptions {
  nav::PipelineOptions pipeline;
  nav::SolutionOptions solution;
  std::vector<LiveDevice> devices;
  std::vector<LiveOutput> outputs;
  /// Record every input byte into this folder (empty: no recording).
  std::string record_dir;
  double status_interval_s = 1.0; ///< the status callback's period [s]
  /// The most input bytes waiting for the consumer thread (ChunkQueue); 64 MiB is some ten
  /// minutes of the 2 kHz STIM300 and the GNSS.
  std::size_t max_queued_bytes = std::size_t{64} << 20;
  std::string software_version; ///< for the recording's manifest
};

/// What the status line shows (once a second).
struct LiveStatus {
  double t_s = 0.0; ///< since start
  nav::NavSolution solution;
  bool have_solution = false;
  std::vector<InputStats> inputs;             ///< per device
  std::vector<double> input_rate_bytes_per_s; ///< per device, over the last interval
  std::vector<OutputStats> outputs;           ///< per output
  nav::PipelineStats pipeline;
  std::uint64_t stim300_crc_failures = 0;
  std::uint64_t nmea_rejected = 0;       ///< lines: checksum, format, unknown, overlong
  std::uint64_t nmea_time_jumps = 0;     ///< sentences dropped for a time jump (GnssDriverStats)
  std::uint64_t fixes_gated = 0;         ///< GNSS positions the EKF's innovation gate rejected
  std::uint64_t headings_gated = 0;      ///< GNSS headings the EKF's innovation gate rejected
  std::uint64_t queue_dropped_bytes = 0; ///< input bytes dropped at a full ChunkQueue
  std::uint64_t epochs = 0;
};

/// Callbacks that see what the live system decodes and estimates, besides its outputs (the ROS
/// node publishes them, docs/ros.md). Each is optional; all run on run()'s thread, in the
/// pipeline's order, and should not block.
struct LiveTaps {
  /// Each chunk of a device's bytes as read, before the pipeline gets it: the device (its index
  /// in LiveOptions::devices), the host receive time and the bytes.
  std::function<void(std::size_t, TimeNs, std::span<const std::uint8_t>)> chunk;
  /// The STIM300 driver's 200 Hz sample and its inclinometer sample (Pipeline::ImuSampleSink).
  std::function<void(const sensors::ImuSample&, const sensors::InclinometerSample&)> imu;
  /// One decoded GNSS epoch, once the estimators have it.
  std::function<void(const sensors::GnssSample&)> gnss;
  /// One thruster input from the encoders.
  std::function<void(const filter::ThrusterMeasurement&)> thruster;
  /// One estimator epoch with its navigation solution (after the outputs were written).
  std::function<void(const nav::PipelineEpoch&, const nav::NavSolution&)> epoch;
};

/// The data file extension of a recorded device of this role: ".bin" (STIM300), ".nmea" (GNSS),
/// ".txt" (encoders).
const char* recording_file_extension(nav::PipelineDevice d);
/// "initialising", "aligning", "navigating", "dead reckoning".
const char* mode_name(filter::Mode m);
/// One status line (no newline).
std::string status_line(const LiveStatus& s, const std::vector<LiveDevice>& devices);

class LiveSystem {
public:
  /// Checks the options (ConfigError): at least one device, unique names, one device per role,
  /// output rates in (0, filter rate]; opens the outputs and the recording.
  explicit LiveSystem(LiveOptions opt);
  ~LiveSystem();
  LiveSystem(const LiveSystem&) = delete;
  LiveSystem& operator=(const LiveSystem&) = delete;

  /// Starts the readers and runs until `stop()` returns true (checked at least every 100 ms) or
  /// `duration_s` (> 0) has passed; calls `status` every status_interval_s. Closes the recording
  /// before returning.
  void run(const std::function<bool()>& stop, double duration_s,
           const std::function<void(const LiveStatus&)>& status);

  /// Sets the taps; call before run().
  void set_taps(LiveTaps taps);

  const nav::Pipeline& pipeline() const { return pipe_; }
  std::uint64_t epochs() const { return epochs_; }

private:
  void on_epoch(const nav::PipelineEpoch& e);
  LiveStatus status(double t_s, double interval_s);

  LiveOptions opt_;
  nav::Pipeline pipe_;
  nav::SolutionMaker maker_;
  std::vector<std::unique_ptr<Output>> outputs_;
  std::vector<TimeNs> next_due_ns_; ///< per output
  std::unique_ptr<io::RecordingWriter> recorder_;
  std::vector<std::unique_ptr<Input>> inputs_;
  std::vector<std::uint64_t> last_bytes_;

  ChunkQueue queue_;
  LiveTaps taps_;
  std::uint64_t epochs_ = 0;
  nav::NavSolution last_;
  bool have_solution_ = false;
};

} // namespace asvnav::device
