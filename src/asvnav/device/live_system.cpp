#include "asvnav/device/live_system.h"

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <set>

#include "asvnav/core/error.h"
#include "asvnav/core/units.h"
#include "asvnav/device/posix_io.h"

namespace asvnav::device {

namespace {

TimeNs realtime_ns() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<TimeNs>(ts.tv_sec) * kNsPerS + ts.tv_nsec;
}

std::string iso8601(TimeNs unix_ns) {
  const std::time_t s = static_cast<std::time_t>(unix_ns / kNsPerS);
  std::tm tm{};
  gmtime_r(&s, &tm);
  char b[32];
  std::strftime(b, sizeof b, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return b;
}

} // namespace

const char* recording_file_extension(nav::PipelineDevice d) {
  switch (d) {
  case nav::PipelineDevice::kStim300:
    return ".bin";
  case nav::PipelineDevice::kGnss:
    return ".nmea";
  case nav::PipelineDevice::kEncoders:
    return ".txt";
  }
  return ".bin";
}

const char* mode_name(filter::Mode m) {
  switch (m) {
  case filter::Mode::kUninitialised:
    return "initialising";
  case filter::Mode::kInitialising:
    return "aligning";
  case filter::Mode::kAided:
    return "navigating";
  case filter::Mode::kDeadReckoning:
    return "dead reckoning";
  }
  return "?";
}

std::string status_line(const LiveStatus& s, const std::vector<LiveDevice>& devices) {
  char b[256];
  std::string line;
  std::snprintf(b, sizeof b, "asvnav run: t %.0f s, %s", s.t_s,
                s.have_solution ? mode_name(s.solution.mode) : "initialising");
  line += b;
  if (s.have_solution) {
    const nav::NavSolution& n = s.solution;
    std::snprintf(b, sizeof b,
                  ", sigma N/E/D %.3f/%.3f/%.3f m, roll/pitch/heading %.3f/%.3f/%.3f deg, fix %s",
                  n.sigma_p_n_m(0), n.sigma_p_n_m(1), n.sigma_p_n_m(2), rad2deg(n.sigma_roll_rad),
                  rad2deg(n.sigma_pitch_rad), rad2deg(n.sigma_heading_rad),
                  fix_quality_name(n.fix));
    line += b;
    if (!n.heave_settled)
      line += ", heave settling";
  }
  for (std::size_t i = 0; i < devices.size() && i < s.inputs.size(); ++i) {
    const InputStats& in = s.inputs[i];
    std::snprintf(b, sizeof b, "; %s %s %.0f B/s", devices[i].name.c_str(),
                  in.connected ? "up" : "DOWN", s.input_rate_bytes_per_s[i]);
    line += b;
    if (in.reconnects() > 0) {
      std::snprintf(b, sizeof b, " (%llu reconnects)",
                    static_cast<unsigned long long>(in.reconnects()));
      line += b;
    }
  }
  std::uint64_t dropped = 0;
  for (const OutputStats& o : s.outputs)
    dropped += o.dropped_messages;
  using ull = unsigned long long;
  std::snprintf(b, sizeof b,
                "; rejected: stim300 CRC %llu, NMEA %llu, NMEA time jumps %llu, fixes gated %llu, "
                "headings gated %llu, encoder lines %llu; input queue dropped %llu B; outputs "
                "dropped %llu",
                static_cast<ull>(s.stim300_crc_failures), static_cast<ull>(s.nmea_rejected),
                static_cast<ull>(s.nmea_time_jumps), static_cast<ull>(s.fixes_gated),
                static_cast<ull>(s.headings_gated), static_cast<ull>(s.pipeline.encoder_lines_bad),
                static_cast<ull>(s.queue_dropped_bytes), static_cast<ull>(dropped));
  line += b;
  return line;
}

LiveSystem::LiveSystem(LiveOptions opt)
    : opt_(std::move(opt)), pipe_(opt_.pipeline), maker_(opt_.solution, opt_.pipeline.ekf),
      queue_(opt_.max_queued_bytes) {
  if (opt_.devices.empty())
    throw ConfigError("live: no input device");
  std::set<std::string> names;
  std::set<nav::PipelineDevice> roles;
  for (const LiveDevice& d : opt_.devices) {
    if (!names.insert(d.name).second)
      throw ConfigError("live: device '" + d.name + "' given twice");
    if (!roles.insert(d.role).second)
      throw ConfigError("live: two devices for the role of '" + d.name + "'");
    if (d.uri.kind == UriKind::kTcpListen || d.uri.kind == UriKind::kUdpSend)
      throw ConfigError("live: device '" + d.name + "': '" + d.uri.text + "' is not an input");
  }
  const double filter_rate = 1.0 / opt_.pipeline.ekf.Ts_s;
  for (const LiveOutput& o : opt_.outputs) {
    if (!(o.rate_hz > 0.0 && o.rate_hz <= filter_rate + 1e-9))
      throw ConfigError("live: output '" + o.uri.text + "': rate must be in (0, " +
                        std::to_string(filter_rate) + "] Hz");
    outputs_.push_back(std::make_unique<Output>(o.uri));
  }
  next_due_ns_.assign(opt_.outputs.size(), 0);
  const TimeNs host0 = now_ns(), utc0 = realtime_ns();
  pipe_.utc_clock().set_host_offset(utc0 - host0);
  if (!opt_.record_dir.empty()) {
    io::RecordingManifest m;
    m.software_version = opt_.software_version;
    m.start_time_utc = iso8601(utc0);
    m.start_host_ns = host0;
    for (const LiveDevice& d : opt_.devices) {
      io::RecordingDevice rd;
      rd.name = d.name;
      rd.file = d.name + recording_file_extension(d.role);
      rd.protocol = d.protocol;
      rd.baud_rate = d.uri.kind == UriKind::kSerial ? d.uri.baud : 0;
      m.devices.push_back(rd);
    }
    recorder_ = std::make_unique<io::RecordingWriter>(opt_.record_dir, std::move(m));
  }
  pipe_.set_epoch_sink([this](const nav::PipelineEpoch& e) { on_epoch(e); });
}

LiveSystem::~LiveSystem() {
  for (auto& in : inputs_)
    in->stop();
}

void LiveSystem::set_taps(LiveTaps taps) {
  taps_ = std::move(taps);
  pipe_.set_imu_sample_sink(taps_.imu);
  pipe_.set_thruster_sink(taps_.thruster);
  if (taps_.gnss)
    pipe_.set_gnss_sample_sink([this](const sensors::GnssSample& g, const filter::GnssMeasurement&,
                                      const filter::Estimate&) { taps_.gnss(g); });
  else
    pipe_.set_gnss_sample_sink({});
}

void LiveSystem::on_epoch(const nav::PipelineEpoch& e) {
  const nav::NavSolution& s = maker_.update(e.navigation(), e.imu, pipe_.gnss_reference(),
                                            pipe_.utc_clock(), pipe_.last_fix());
  ++epochs_;
  last_ = s;
  have_solution_ = true;
  for (std::size_t i = 0; i < outputs_.size(); ++i) {
    const TimeNs period = s_to_ns(1.0 / opt_.outputs[i].rate_hz);
    // Due at multiples of the period after the first epoch; within half a filter period, so a
    // rate that divides the filter rate gives every n-th epoch.
    const TimeNs half = s_to_ns(0.5 * opt_.pipeline.ekf.Ts_s);
    if (next_due_ns_[i] != 0 && s.t_ns + half < next_due_ns_[i])
      continue;
    outputs_[i]->write(nav::format_solution(opt_.outputs[i].format, s));
    next_due_ns_[i] = next_due_ns_[i] == 0 ? s.t_ns + period : next_due_ns_[i] + period;
    if (next_due_ns_[i] + half <= s.t_ns) // fell behind (a gap): start again from now
      next_due_ns_[i] = s.t_ns + period;
  }
  if (taps_.epoch)
    taps_.epoch(e, s);
}

LiveStatus LiveSystem::status(double t_s, double interval_s) {
  LiveStatus st;
  st.t_s = t_s;
  st.have_solution = have_solution_;
  st.solution = last_;
  st.epochs = epochs_;
  last_bytes_.resize(inputs_.size(), 0);
  for (std::size_t i = 0; i < inputs_.size(); ++i) {
    st.inputs.push_back(inputs_[i]->stats());
    const std::uint64_t b = st.inputs.back().bytes;
    st.input_rate_bytes_per_s.push_back(
        interval_s > 0 ? static_cast<double>(b - last_bytes_[i]) / interval_s : 0.0);
    last_bytes_[i] = b;
  }
  for (const auto& o : outputs_)
    st.outputs.push_back(o->stats());
  st.pipeline = pipe_.stats();
  st.stim300_crc_failures = pipe_.stim300_driver().framer_stats().crc_failures;
  const protocol::NmeaStats& ns = pipe_.gnss_driver().nmea_stats();
  st.nmea_rejected = ns.lines - ns.accepted;
  st.nmea_time_jumps = pipe_.gnss_driver().stats().time_jump_sentences;
  const filter::Counters& c = pipe_.navigation().counters();
  st.fixes_gated = c.gnss_position.rejected_gate;
  st.headings_gated = c.gnss_heading.rejected_gate;
  st.queue_dropped_bytes = queue_.dropped_bytes();
  return st;
}

void LiveSystem::run(const std::function<bool()>& stop, double duration_s,
                     const std::function<void(const LiveStatus&)>& status_fn) {
  for (std::size_t i = 0; i < opt_.devices.size(); ++i) {
    InputOptions io;
    io.name = opt_.devices[i].name;
    // The drivers take a chunk's time as that of its last byte (the STIM300 driver subtracts a
    // datagram's transmission time itself; docs/sensors.md), as the simulator records them.
    io.serial_stamp = SerialStamp::kLastByte;
    inputs_.push_back(std::make_unique<Input>(
        opt_.devices[i].uri, [this, i](Chunk&& c) { queue_.push(i, std::move(c)); }, io));
  }
  for (auto& in : inputs_)
    in->start();
  const TimeNs t0 = now_ns();
  const TimeNs interval = s_to_ns(opt_.status_interval_s);
  TimeNs next_status = t0 + interval, next_flush = t0 + kNsPerS;
  std::vector<ChunkQueue::Item> batch;
  auto process = [&] {
    for (ChunkQueue::Item& p : batch) {
      if (recorder_)
        recorder_->write(p.device, p.chunk.t_ns, p.chunk.bytes);
      if (taps_.chunk)
        taps_.chunk(p.device, p.chunk.t_ns, p.chunk.bytes);
      pipe_.feed(opt_.devices[p.device].role, p.chunk.bytes, p.chunk.t_ns);
    }
    batch.clear();
  };
  for (;;) {
    queue_.pop_all(batch, std::chrono::milliseconds(100));
    process();
    const TimeNs now = now_ns();
    if (recorder_ && now >= next_flush) {
      recorder_->flush(); // at least once a second: a kill loses at most the last second
      next_flush = now + kNsPerS;
    }
    if (status_fn && now >= next_status) {
      status_fn(status(ns_to_s(now - t0), ns_to_s(interval + (now - next_status))));
      next_status = now + interval;
    }
    if ((stop && stop()) || (duration_s > 0 && now - t0 >= s_to_ns(duration_s)))
      break;
  }
  for (auto& in : inputs_)
    in->stop();
  queue_.pop_all(batch, std::chrono::milliseconds(0));
  process();
  pipe_.finish();
  if (recorder_)
    recorder_->close();
}

} // namespace asvnav::device
