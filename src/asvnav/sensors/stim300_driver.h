#pragma once
// The STIM300 driver node of thesis 4.3: bytes -> datagrams (protocol::Stim300Framer) ->
// time of validity -> 200 Hz block means -> misalignment-compensated ImuSample plus the
// inclinometer's roll and pitch.
#include <cstdint>
#include <span>

#include "asvnav/protocol/stim300.h"
#include "asvnav/protocol/stim300_framer.h"
#include "asvnav/sensors/imu_averager.h"
#include "asvnav/sensors/imu_compensation.h"
#include "asvnav/sensors/samples.h"

namespace asvnav::sensors {

struct Stim300DriverOptions {
  protocol::Stim300Config protocol;
  ImuAveragerOptions averager;
  ImuCompensationOptions compensation;
  /// Serial bit rate (datasheet default 921600 baud, 8N1: 10 bits per byte); used to
  /// remove the datagram's transmission time from its receive time.
  int baud_rate = 921600;
  /// Status bits that make a sample invalid: b7 system integrity, b6 start-up, b4 overload,
  /// b3 channel error. b5 (outside operating conditions) only sets a flag.
  std::uint8_t invalid_status_mask = 0xD8;
};

/// ImuFlag bits for a STIM300 status byte.
std::uint32_t imu_flags_from_status(std::uint8_t status);

/// Raw sample from a decoded datagram: t_ns = receive time - transmission time - latency
/// field; incremental angles are divided by the sample period.
ImuRawSample raw_from_stim300(const protocol::Stim300Sample& s, const Stim300DriverOptions& o);

class Stim300Driver {
public:
  explicit Stim300Driver(const Stim300DriverOptions& options = {});

  /// Feeds one chunk received at host time t_ns; calls sink(const ImuSample&,
  /// const InclinometerSample&) for every completed block.
  template <class Sink> void feed(std::span<const std::uint8_t> chunk, TimeNs t_ns, Sink&& sink);
  /// End of stream: flushes the framer; the averager drops the block the end cut short
  /// (ImuAverager::flush).
  template <class Sink> void flush(Sink&& sink);

  const protocol::Stim300FramerStats& framer_stats() const { return framer_.stats(); }
  const ImuAveragerStats& averager_stats() const { return averager_.stats(); }
  const Stim300DriverOptions& options() const { return opt_; }

private:
  template <class Sink> void on_sample(const protocol::Stim300Sample& s, Sink& sink);

  Stim300DriverOptions opt_;
  protocol::Stim300Framer framer_;
  ImuAverager averager_;
  ImuCompensator compensator_;
};

template <class Sink> void Stim300Driver::on_sample(const protocol::Stim300Sample& s, Sink& sink) {
  ImuAverage blocks[2];
  const int n = averager_.push(raw_from_stim300(s, opt_), blocks);
  for (int i = 0; i < n; ++i) {
    ImuSample imu;
    InclinometerSample incl;
    compensator_.apply(blocks[i], imu, incl);
    sink(static_cast<const ImuSample&>(imu), static_cast<const InclinometerSample&>(incl));
  }
}

template <class Sink>
void Stim300Driver::feed(std::span<const std::uint8_t> chunk, TimeNs t_ns, Sink&& sink) {
  framer_.feed(chunk, t_ns, [&](const protocol::Stim300Sample& s) { on_sample(s, sink); });
}

template <class Sink> void Stim300Driver::flush(Sink&& sink) {
  framer_.flush([&](const protocol::Stim300Sample& s) { on_sample(s, sink); });
  averager_.flush();
}

} // namespace asvnav::sensors
