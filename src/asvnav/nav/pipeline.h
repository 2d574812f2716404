#pragma once
// The estimation pipeline the boat runs (module nav, DESIGN.md): raw byte chunks of each device
// with their host receive times -> framing and decoding (STIM300, NMEA, encoder lines) -> 200 Hz
// averaging and inclinometer roll/pitch (sensors drivers) -> filter measurements -> the
// navigation estimator (the EKF or the INS, or both side by side) and the complementary filter.
// Used by `asvnav filter` and `asvnav run` and by the Monte Carlo runner on in-memory streams;
// feeding the same chunks in the same order gives bit-identical estimates. Every sample is fused
// the moment it is decoded; a GNSS fix that completes after later IMU samples is applied at its
// time of validity through the estimators' buffers (filter/ekf.h, filter/ins.h), so the
// estimates are never held back. The pipeline is two stages: the decoder (bytes ->
// PipelineEvents, in arrival order) and the estimators (events -> estimates). feed() runs both
// in turn; run_threaded() runs the decoder on a second thread, with the same events in the same
// order, so the same estimates. It never touches a file descriptor (module device does).
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "asvnav/filter/complementary.h"
#include "asvnav/filter/ekf_bank.h"
#include "asvnav/filter/ins.h"
#include "asvnav/nav/solution.h"
#include "asvnav/sensors/encoders.h"
#include "asvnav/sensors/gnss_driver.h"
#include "asvnav/sensors/stim300_driver.h"
#include "asvnav/vessel/params.h"

namespace asvnav::nav {

/// Device indices; the order of sim::RawDevice and of simulated recordings.
enum class PipelineDevice : std::size_t { kStim300 = 0, kGnss = 1, kEncoders = 2 };

/// The pipeline input that reads a byte stream of this protocol (a recording device's, see
/// io/recording.h): "stim300..." -> kStim300, "nmea..." -> kGnss, "asvnav-enc..." -> kEncoders;
/// nullopt for any other stream (the pipeline does not read it).
std::optional<PipelineDevice> pipeline_device_for_protocol(std::string_view protocol);

/// One chunk of one device's bytes with its host receive time.
struct DeviceChunk {
  PipelineDevice device = PipelineDevice::kStim300;
  TimeNs t_ns = 0;
  std::vector<std::uint8_t> bytes;
};

/// The estimators the pipeline can navigate with: the thesis's EKF (filter/ekf.h) or the
/// strapdown INS (filter/ins.h).
enum class EstimatorKind : int { kEkf = 0, kIns = 1 };
/// "ekf" or "ins".
const char* estimator_name(EstimatorKind k);
/// The kind named "ekf" or "ins"; throws ConfigError for any other name.
EstimatorKind estimator_from_name(std::string_view name);

struct PipelineOptions {
  vessel::VesselParams vessel = vessel::falcon360t_defaults();
  sensors::Stim300DriverOptions stim300;
  sensors::GnssDriverOptions gnss;
  /// Empty throttle table: taken from `vessel.throttle_table`.
  sensors::EncoderOptions encoders;
  filter::EkfOptions ekf;
  filter::ComplementaryOptions complementary;
  /// The INS's own options; what it shares with the EKF it takes from `ekf`.
  filter::InsOptions ins;
  /// The navigation estimator: its estimate is PipelineEpoch::navigation(), and the epoch sink
  /// runs once it is initialised.
  EstimatorKind estimator = EstimatorKind::kEkf;
  /// Run the other estimator too (side by side on the same measurements).
  bool run_both = false;
  bool run_complementary = true;
  bool runs(EstimatorKind k) const { return run_both || estimator == k; }
  /// Time the estimators (PipelineStats::estimator_s): a steady-clock read around each call.
  bool time_estimators = false;
};

/// Throws ConfigError when a lever arm has two owners (docs/sensors.md, "Lever arms"): the
/// STIM300 driver compensates the IMU's (key `driver.lever_arm_m` of the STIM300 file) and the
/// EKF models it too (key `ekf.geometry.imu_lever_arm_b_m`). The Pipeline constructor calls it.
void check_lever_arm_owners(const PipelineOptions& opt);

/// One output epoch (after each IMU sample that reached the estimators).
struct PipelineEpoch {
  sensors::ImuSample imu; ///< the driver's 200 Hz sample of this epoch
  /// Each estimator's estimate; default (uninitialised) for one that does not run.
  filter::Estimate ekf;
  filter::Estimate ins;
  filter::Estimate complementary;
  EstimatorKind estimator = EstimatorKind::kEkf; ///< PipelineOptions::estimator
  /// The navigation estimator's estimate.
  const filter::Estimate& navigation() const {
    return estimator == EstimatorKind::kIns ? ins : ekf;
  }
};

struct PipelineStats {
  std::uint64_t imu_samples = 0;         ///< 200 Hz samples out of the STIM300 driver
  std::uint64_t imu_samples_invalid = 0; ///< blocks without one valid raw sample
  std::uint64_t inclinometer_samples = 0;
  std::uint64_t gnss_epochs = 0;
  std::uint64_t encoder_lines = 0;
  std::uint64_t encoder_lines_bad = 0;     ///< bad checksum or format
  std::uint64_t encoder_bytes_dropped = 0; ///< overlong lines discarded
  std::uint64_t bytes[3] = {0, 0, 0};      ///< per device
  TimeNs first_t_ns = 0, last_t_ns = 0;    ///< receive times of the first and last chunk
  /// Steady-clock seconds inside the EKF and complementary filter (process() calls and the
  /// epoch estimates), when PipelineOptions::time_estimators is set.
  double estimator_s = 0.0;
};

/// The drivers' 200 Hz IMU sample with its inclinometer sample.
struct ImuEvent {
  sensors::ImuSample imu;
  sensors::InclinometerSample incl;
};
/// One decoded input of the estimators: what the decoder stage hands to the estimator stage.
using PipelineEvent = std::variant<ImuEvent, sensors::GnssSample, filter::ThrusterMeasurement>;
/// The event's time stamp (time of validity; for a thruster input its receive time).
TimeNs event_time(const PipelineEvent& e);

/// The decoder stage: framing and decoding of every device, 200 Hz averaging, inclinometer
/// roll/pitch, GNSS fixes in local NED, encoder lines to thruster inputs. Appends its outputs
/// to `out` in the order they complete. Touches no estimator, so it can run on its own thread.
class PipelineDecoder {
public:
  /// Throws ConfigError for inconsistent options (e.g. an empty throttle table).
  explicit PipelineDecoder(const PipelineOptions& opt);
  /// Chunks must be fed in receive order across devices.
  void feed(PipelineDevice device, std::span<const std::uint8_t> bytes, TimeNs t_ns,
            std::vector<PipelineEvent>& out);
  /// End of all streams: flushes the drivers (the GNSS driver's pending epoch; the STIM300
  /// driver drops the 200 Hz block the end cut short, ImuAverager::flush).
  void finish(std::vector<PipelineEvent>& out);

  const sensors::Stim300Driver& stim300_driver() const { return stim_; }
  const sensors::GnssDriver& gnss_driver() const { return gnss_; }
  /// The GNSS driver's {n} reference, once it has one.
  std::optional<geo::GeodeticPoint> gnss_reference() const;
  /// The decoder's part of PipelineStats (bytes, chunk times, encoder lines).
  const PipelineStats& stats() const { return stats_; }

private:
  void on_encoder_line(std::string_view line, TimeNs t_ns, std::vector<PipelineEvent>& out);
  sensors::Stim300Driver stim_;
  sensors::GnssDriver gnss_;
  sensors::EncoderConverter enc_;
  PipelineStats stats_;
  std::string enc_line_;
  bool any_chunk_ = false;
};

/// Measurement channels whose residuals the pipeline reports (ResidualSink).
enum class ResidualChannel : int {
  kGnssPosition = 0, ///< north, east, down [m]
  kGnssHeading,      ///< wrapped [rad]
  kGnssVelocity,     ///< north, east [m/s]
  kInclinometer,     ///< roll, pitch [rad]
  kGyro,             ///< x, y, z [rad/s]
  kAccel,            ///< x, y, z [m/s^2]
};

class Pipeline {
public:
  using EpochSink = std::function<void(const PipelineEpoch&)>;
  /// The drivers' 200 Hz IMU sample and its inclinometer sample, before the estimators see
  /// them (e.g. the "raw sensors" baseline of the Monte Carlo evaluation).
  using ImuSampleSink =
      std::function<void(const sensors::ImuSample&, const sensors::InclinometerSample&)>;
  /// One decoded GNSS epoch after the estimators processed it, with the measurement they got
  /// and the EKF's estimate right after it (the INS's when the EKF does not run; its GNSS NIS
  /// fields belong to this epoch, even when the fix was applied late through the buffer).
  using GnssSampleSink = std::function<void(
      const sensors::GnssSample&, const filter::GnssMeasurement&, const filter::Estimate&)>;
  /// Residual of one measurement for thesis app. H: the EKF's innovation z - h(x_{k|k-1}) of
  /// its update (thesis eq. 4.13; filter::Estimate's innovation fields), for every update the
  /// EKF made, accepted or gated. The time is the measurement's, or, for one that was ahead of
  /// the filter and applied when the filter reached it, that EKF epoch's (within Ts/2 of it).
  /// The values are in the order of ResidualChannel's comment.
  using ResidualSink = std::function<void(ResidualChannel, TimeNs, std::span<const double>)>;
  /// One thruster input (force and angle from the encoders) as the estimators get it.
  using ThrusterSink = std::function<void(const filter::ThrusterMeasurement&)>;

  /// Throws ConfigError for inconsistent options (e.g. an empty throttle table).
  explicit Pipeline(const PipelineOptions& opt);

  /// Called after every IMU epoch with the estimates, once the EKF is initialised (optional);
  /// with `before_initialisation` also before (ekf.mode is then kUninitialised).
  void set_epoch_sink(EpochSink sink, bool before_initialisation = false) {
    sink_ = std::move(sink);
    sink_all_ = before_initialisation;
  }
  void set_imu_sample_sink(ImuSampleSink sink) { imu_sink_ = std::move(sink); }
  void set_gnss_sample_sink(GnssSampleSink sink) { gnss_sink_ = std::move(sink); }
  void set_residual_sink(ResidualSink sink);
  void set_thruster_sink(ThrusterSink sink) { thruster_sink_ = std::move(sink); }

  /// Feeds one chunk of `device` received at host time t_ns. Chunks must be fed in receive
  /// order across devices (as io::RecordingReader::next delivers them).
  void feed(PipelineDevice device, std::span<const std::uint8_t> bytes, TimeNs t_ns);
  /// End of all streams: flushes the drivers (the GNSS driver's pending epoch; the STIM300
  /// driver drops the 200 Hz block the end cut short, ImuAverager::flush).
  void finish();

  /// The decoder stage, for run_threaded(); feed() and finish() use it on the caller's thread.
  PipelineDecoder& decoder() { return dec_; }
  /// The estimator stage: applies decoded events in order (what feed() does after decoding).
  /// `gnss_reference` is the decoder's {n} reference as of these events (kept for
  /// gnss_reference()).
  void apply(std::span<const PipelineEvent> events,
             const std::optional<geo::GeodeticPoint>& gnss_reference);

  /// The estimators (one that does not run stays uninitialised).
  const filter::EkfBank& ekf() const { return ekf_; }
  const filter::Ins& ins() const { return ins_; }
  /// The INS itself, for its smoother's forward pass (filter::Ins::enable_smoothing before the
  /// first event, finish_smoothing after finish()).
  filter::Ins& ins() { return ins_; }
  /// The navigation estimator (PipelineOptions::estimator).
  const filter::Estimator& navigation() const;
  const filter::ComplementaryFilter& complementary() const { return cf_; }
  /// The decoder's drivers: read them only while no run_threaded() is running.
  const sensors::Stim300Driver& stim300_driver() const { return dec_.stim300_driver(); }
  const sensors::GnssDriver& gnss_driver() const { return dec_.gnss_driver(); }
  /// The GNSS driver's {n} reference as of the events applied so far (safe to read from an
  /// epoch sink under run_threaded()).
  const std::optional<geo::GeodeticPoint>& gnss_reference() const { return gnss_ref_; }
  /// Decoder and estimator counts together (read them only while no run_threaded() runs).
  PipelineStats stats() const;
  const PipelineOptions& options() const { return opt_; }
  /// Host time -> UTC, from the GNSS epochs applied so far (and the offset the caller set).
  const UtcClock& utc_clock() const { return utc_; }
  UtcClock& utc_clock() { return utc_; }
  /// Quality of the last GNSS position fix applied (kNone before the first).
  FixQuality last_fix() const { return last_fix_; }

private:
  void on_imu(const sensors::ImuSample& imu, const sensors::InclinometerSample& incl);
  /// The EKF's part of on_imu, with the residuals of its updates.
  void ekf_imu(const filter::ImuMeasurement& mi, const filter::InclinometerMeasurement& mc);
  void on_gnss(const sensors::GnssSample& g);
  void on_thruster(const filter::ThrusterMeasurement& m);
  /// The GNSS innovations of `e` for the parts asked for, as residuals at t_ns.
  void emit_gnss_residuals(const filter::Estimate& e, TimeNs t_ns, bool position, bool heading,
                           bool velocity);
  double clock() const;

  PipelineOptions opt_;
  PipelineDecoder dec_;
  std::vector<PipelineEvent> events_; ///< feed()'s decoded events, applied at once
  PipelineEpoch epoch_;               ///< the epoch handed to the sink (reused)
  std::optional<geo::GeodeticPoint> gnss_ref_;
  filter::EkfBank ekf_;
  filter::Ins ins_;
  filter::ComplementaryFilter cf_;
  EpochSink sink_;
  bool sink_all_ = false;
  ImuSampleSink imu_sink_;
  GnssSampleSink gnss_sink_;
  ResidualSink res_sink_;
  ThrusterSink thruster_sink_;
  filter::Estimate residual_estimate_; ///< the EKF's innovations, for the residual sink
  PipelineStats stats_;                ///< the estimator stage's counts
  UtcClock utc_;
  FixQuality last_fix_ = FixQuality::kNone;
};

/// Runs the pipeline with the decoder on a second thread: `source` (called on that thread)
/// fills the next chunk and returns false at the end of the streams; the decoder turns the
/// chunks into events, handed over in blocks through a bounded queue; this thread applies them
/// and calls the sinks. The events and their order are those of feed() and finish(), so the
/// estimates are bit-identical. `stop` (optional, on this thread, after each block) ends the
/// run early when it returns true. An exception on either side stops both; it is rethrown
/// here once the decoder thread has ended (the estimator side's first).
struct ThreadedRunTimes {
  double decoder_cpu_s = 0.0;   ///< CPU time of the decoder thread (source and decoding)
  double estimator_cpu_s = 0.0; ///< CPU time of the calling thread inside run_threaded
};
ThreadedRunTimes run_threaded(Pipeline& p, const std::function<bool(DeviceChunk&)>& source,
                              const std::function<bool()>& stop = {});

/// Converters from the sensors layer's samples to the filter's measurements.
filter::ImuMeasurement to_measurement(const sensors::ImuSample& s);
filter::InclinometerMeasurement to_measurement(const sensors::InclinometerSample& s);
filter::GnssMeasurement to_measurement(const sensors::GnssSample& s);

/// Convenience for in-memory runs: runs the pipeline over chunks (stable-sorted by receive time
/// first) and returns every epoch (every `decimation`-th one).
std::vector<PipelineEpoch> run_pipeline(const PipelineOptions& opt, std::vector<DeviceChunk> chunks,
                                        PipelineStats* stats = nullptr,
                                        filter::Counters* ekf_counters = nullptr,
                                        int decimation = 1);

} // namespace asvnav::nav
