#include "asvnav/nav/pipeline.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <thread>

#include "asvnav/core/bounded_queue.h"
#include "asvnav/core/error.h"
#include "asvnav/core/rotation.h"
#include "asvnav/core/time.h"

namespace asvnav::nav {

namespace {

sensors::EncoderOptions encoder_options(const PipelineOptions& o) {
  sensors::EncoderOptions e = o.encoders;
  if (e.throttle_table.empty())
    e.throttle_table = o.vessel.throttle_table;
  if (e.throttle_table.empty())
    e.throttle_table = vessel::default_throttle_table();
  return e;
}

} // namespace

std::optional<PipelineDevice> pipeline_device_for_protocol(std::string_view protocol) {
  if (protocol.starts_with("stim300"))
    return PipelineDevice::kStim300;
  if (protocol.starts_with("nmea"))
    return PipelineDevice::kGnss;
  if (protocol.starts_with("asvnav-enc"))
    return PipelineDevice::kEncoders;
  return std::nullopt;
}

filter::ImuMeasurement to_measurement(const sensors::ImuSample& s) {
  filter::ImuMeasurement m;
  m.t_ns = s.t_ns;
  if (s.valid()) {
    m.gyro_rad_s = s.gyro_b;
    m.accel_m_s2 = s.accel_b;
  } else { // an empty block: let the estimator count it as invalid
    m.gyro_rad_s.setConstant(filter::kNaN);
    m.accel_m_s2.setConstant(filter::kNaN);
  }
  return m;
}

filter::InclinometerMeasurement to_measurement(const sensors::InclinometerSample& s) {
  filter::InclinometerMeasurement m;
  m.t_ns = s.t_ns;
  m.roll_rad = s.n_valid > 0 ? s.roll_rad : filter::kNaN;
  m.pitch_rad = s.n_valid > 0 ? s.pitch_rad : filter::kNaN;
  return m;
}

filter::GnssMeasurement to_measurement(const sensors::GnssSample& s) {
  filter::GnssMeasurement m;
  m.t_ns = s.t_ns;
  m.quality = s.fix;
  if (s.p_n) {
    m.has_position = true;
    m.p_n_m = *s.p_n;
    // The driver's sigma is the GST value when present, else its configured per-fix value.
    m.sigma_north_m = s.sigma_p_n(0);
    m.sigma_east_m = s.sigma_p_n(1);
    m.sigma_down_m = s.sigma_p_n(2);
  }
  if (s.heading_rad) {
    m.has_heading = true;
    m.heading_rad = core::wrap_angle(*s.heading_rad);
    if (s.heading_sigma_rad)
      m.sigma_heading_rad = *s.heading_sigma_rad;
  }
  if (s.v_ne) {
    m.has_velocity = true;
    m.v_n_m_s = *s.v_ne;
    if (s.v_sigma_m_per_s)
      m.sigma_velocity_m_s = *s.v_sigma_m_per_s;
  }
  return m;
}

PipelineDecoder::PipelineDecoder(const PipelineOptions& opt)
    : stim_(opt.stim300), gnss_(opt.gnss), enc_(encoder_options(opt)) {
  enc_line_.reserve(128);
}

TimeNs event_time(const PipelineEvent& e) {
  if (const auto* imu = std::get_if<ImuEvent>(&e))
    return imu->imu.t_ns;
  if (const auto* g = std::get_if<sensors::GnssSample>(&e))
    return g->t_ns;
  return std::get<filter::ThrusterMeasurement>(e).t_ns;
}

std::optional<geo::GeodeticPoint> PipelineDecoder::gnss_reference() const {
  if (const auto& ref = gnss_.reference())
    return ref->reference();
  return std::nullopt;
}

void PipelineDecoder::on_encoder_line(std::string_view line, TimeNs t_ns,
                                      std::vector<PipelineEvent>& out) {
  const auto parsed = sensors::parse_encoder_line(line);
  if (!parsed) {
    ++stats_.encoder_lines_bad;
    return;
  }
  ++stats_.encoder_lines;
  const sensors::EncoderSample s = enc_.convert(t_ns, parsed->throttle_lever_rad, parsed->helm_rad);
  out.push_back(filter::ThrusterMeasurement{s.t_ns, s.force_N, s.thruster_angle_rad});
}

void PipelineDecoder::feed(PipelineDevice device, std::span<const std::uint8_t> bytes, TimeNs t_ns,
                           std::vector<PipelineEvent>& out) {
  if (!any_chunk_) {
    stats_.first_t_ns = t_ns;
    any_chunk_ = true;
  }
  stats_.last_t_ns = std::max(stats_.last_t_ns, t_ns);
  const auto d = static_cast<std::size_t>(device);
  if (d < 3)
    stats_.bytes[d] += bytes.size();
  switch (device) {
  case PipelineDevice::kStim300:
    stim_.feed(bytes, t_ns,
               [&](const sensors::ImuSample& imu, const sensors::InclinometerSample& incl) {
                 out.push_back(ImuEvent{imu, incl});
               });
    break;
  case PipelineDevice::kGnss:
    gnss_.feed(bytes, t_ns, [&](const sensors::GnssSample& g) { out.push_back(g); });
    break;
  case PipelineDevice::kEncoders:
    for (const std::uint8_t b : bytes) {
      if (b == '\n') {
        on_encoder_line(enc_line_, t_ns, out);
        enc_line_.clear();
      } else if (enc_line_.size() < 256) {
        enc_line_.push_back(static_cast<char>(b));
      } else {
        ++stats_.encoder_bytes_dropped;
      }
    }
    break;
  }
}

void PipelineDecoder::finish(std::vector<PipelineEvent>& out) {
  stim_.flush([&](const sensors::ImuSample& imu, const sensors::InclinometerSample& incl) {
    out.push_back(ImuEvent{imu, incl});
  });
  gnss_.flush([&](const sensors::GnssSample& g) { out.push_back(g); });
  if (!enc_line_.empty()) {
    on_encoder_line(enc_line_, stats_.last_t_ns, out);
    enc_line_.clear();
  }
}

void check_lever_arm_owners(const PipelineOptions& opt) {
  if (!opt.stim300.compensation.r_imu_b.isZero(0.0) && !opt.ekf.imu_lever_arm_b_m.isZero(0.0))
    throw ConfigError("IMU lever arm configured twice: the STIM300 driver compensates it (key "
                      "'driver.lever_arm_m') and the EKF models it (key "
                      "'ekf.geometry.imu_lever_arm_b_m'); set one of them to zero");
}

const char* estimator_name(EstimatorKind k) {
  return k == EstimatorKind::kIns ? "ins" : "ekf";
}

EstimatorKind estimator_from_name(std::string_view name) {
  if (name == "ekf")
    return EstimatorKind::kEkf;
  if (name == "ins")
    return EstimatorKind::kIns;
  throw ConfigError("unknown estimator '" + std::string(name) + "' (expected ekf or ins)");
}

Pipeline::Pipeline(const PipelineOptions& opt)
    : opt_(opt), dec_(opt), ekf_(opt.vessel, opt.ekf), ins_(opt.ekf, opt.ins, opt.vessel),
      cf_(opt.complementary) {
  check_lever_arm_owners(opt);
  events_.reserve(64);
  epoch_.estimator = opt.estimator;
}

const filter::Estimator& Pipeline::navigation() const {
  if (opt_.estimator == EstimatorKind::kIns)
    return ins_;
  return ekf_;
}

PipelineStats Pipeline::stats() const {
  PipelineStats s = dec_.stats();
  s.imu_samples = stats_.imu_samples;
  s.imu_samples_invalid = stats_.imu_samples_invalid;
  s.inclinometer_samples = stats_.inclinometer_samples;
  s.gnss_epochs = stats_.gnss_epochs;
  s.estimator_s = stats_.estimator_s;
  return s;
}

void Pipeline::set_residual_sink(ResidualSink sink) {
  res_sink_ = std::move(sink);
}

namespace {

// An update was made (accepted or gated) and its innovation is in the EKF's estimate.
bool updated(filter::Status s) {
  return s == filter::Status::kApplied || s == filter::Status::kAppliedLate ||
         s == filter::Status::kRejectedGate;
}

template <int M>
void emit_residual(const Pipeline::ResidualSink& sink, ResidualChannel c, TimeNs t,
                   const Eigen::Matrix<double, M, 1>& y) {
  if (y.allFinite())
    sink(c, t, std::span<const double>(y.data(), M));
}

} // namespace

void Pipeline::emit_gnss_residuals(const filter::Estimate& e, TimeNs t_ns, bool position,
                                   bool heading, bool velocity) {
  if (position)
    emit_residual<3>(res_sink_, ResidualChannel::kGnssPosition, t_ns, e.innovation_gnss_position);
  if (heading)
    emit_residual<1>(res_sink_, ResidualChannel::kGnssHeading, t_ns, e.innovation_gnss_heading);
  if (velocity)
    emit_residual<2>(res_sink_, ResidualChannel::kGnssVelocity, t_ns, e.innovation_gnss_velocity);
}

double Pipeline::clock() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

void Pipeline::ekf_imu(const filter::ImuMeasurement& mi,
                       const filter::InclinometerMeasurement& mc) {
  const TimeNs t_before = ekf_.time_ns();
  const filter::Status s_imu = ekf_.process(mi);
  if (res_sink_ && ekf_.initialised() && ekf_.time_ns() != t_before) { // a new filter epoch
    // The innovations of this epoch so far: the IMU's, and those of inclinometer samples and
    // fixes that were ahead of the filter and became due at this epoch (at the epoch's time).
    ekf_.estimate(residual_estimate_);
    const filter::Estimate& r = residual_estimate_;
    if (updated(s_imu)) {
      emit_residual<3>(res_sink_, ResidualChannel::kGyro, mi.t_ns, r.innovation_imu.head<3>());
      emit_residual<3>(res_sink_, ResidualChannel::kAccel, mi.t_ns, r.innovation_imu.tail<3>());
    }
    emit_residual<2>(res_sink_, ResidualChannel::kInclinometer, r.t_ns, r.innovation_inclinometer);
    emit_gnss_residuals(r, r.t_ns, true, true, true);
  }
  const filter::Status s_incl = ekf_.process(mc);
  if (res_sink_ && updated(s_incl)) {
    ekf_.estimate(residual_estimate_);
    emit_residual<2>(res_sink_, ResidualChannel::kInclinometer, mc.t_ns,
                     residual_estimate_.innovation_inclinometer);
  }
}

void Pipeline::on_imu(const sensors::ImuSample& imu, const sensors::InclinometerSample& incl) {
  ++stats_.imu_samples;
  if (!imu.valid())
    ++stats_.imu_samples_invalid;
  ++stats_.inclinometer_samples;
  if (imu_sink_)
    imu_sink_(imu, incl);
  const filter::ImuMeasurement mi = to_measurement(imu);
  const filter::InclinometerMeasurement mc = to_measurement(incl);
  const double t0 = opt_.time_estimators ? clock() : 0.0;
  if (opt_.runs(EstimatorKind::kEkf))
    ekf_imu(mi, mc);
  if (opt_.runs(EstimatorKind::kIns)) {
    ins_.process(mi);
    ins_.process(mc);
  }
  if (opt_.run_complementary) {
    cf_.process(mi);
    cf_.process(mc);
  }
  const bool init = navigation().initialised();
  const bool out = sink_ && (init || sink_all_);
  PipelineEpoch& e = epoch_; // a member: no per-epoch construction
  if (out) {
    e.imu = imu;
    if (opt_.runs(EstimatorKind::kEkf))
      ekf_.estimate(e.ekf);
    if (opt_.runs(EstimatorKind::kIns))
      ins_.estimate(e.ins);
    if (opt_.run_complementary)
      cf_.estimate(e.complementary);
  }
  if (opt_.time_estimators)
    stats_.estimator_s += clock() - t0;
  if (out)
    sink_(e);
}

void Pipeline::on_gnss(const sensors::GnssSample& g) {
  ++stats_.gnss_epochs;
  if (g.utc_unix_ns)
    utc_.on_gnss(g.t_ns, *g.utc_unix_ns);
  if (g.has_position())
    last_fix_ = g.fix;
  const filter::GnssMeasurement m = to_measurement(g);
  const double t0 = opt_.time_estimators ? clock() : 0.0;
  const bool run_ekf = opt_.runs(EstimatorKind::kEkf);
  if (run_ekf) {
    const filter::Status s = ekf_.process(m);
    if (res_sink_ && updated(s)) { // applied now or late at its own epoch; a pending fix's
                                   // innovation is reported by the epoch that applies it
      ekf_.estimate(residual_estimate_);
      emit_gnss_residuals(residual_estimate_, m.t_ns, m.has_position, m.has_heading,
                          m.has_velocity);
    }
  }
  if (opt_.runs(EstimatorKind::kIns))
    ins_.process(m);
  if (opt_.run_complementary)
    cf_.process(m);
  if (gnss_sink_) {
    const filter::Estimate e = run_ekf ? ekf_.estimate() : ins_.estimate();
    if (opt_.time_estimators)
      stats_.estimator_s += clock() - t0;
    gnss_sink_(g, m, e);
  } else if (opt_.time_estimators) {
    stats_.estimator_s += clock() - t0;
  }
}

void Pipeline::on_thruster(const filter::ThrusterMeasurement& m) {
  if (thruster_sink_)
    thruster_sink_(m);
  const double t0 = opt_.time_estimators ? clock() : 0.0;
  if (opt_.runs(EstimatorKind::kEkf))
    ekf_.process(m);
  if (opt_.runs(EstimatorKind::kIns))
    ins_.process(m);
  if (opt_.run_complementary)
    cf_.process(m);
  if (opt_.time_estimators)
    stats_.estimator_s += clock() - t0;
}

void Pipeline::apply(std::span<const PipelineEvent> events,
                     const std::optional<geo::GeodeticPoint>& gnss_reference) {
  if (gnss_reference && !gnss_ref_)
    gnss_ref_ = gnss_reference;
  for (const PipelineEvent& e : events) {
    if (const auto* imu = std::get_if<ImuEvent>(&e))
      on_imu(imu->imu, imu->incl);
    else if (const auto* g = std::get_if<sensors::GnssSample>(&e))
      on_gnss(*g);
    else
      on_thruster(std::get<filter::ThrusterMeasurement>(e));
  }
}

void Pipeline::feed(PipelineDevice device, std::span<const std::uint8_t> bytes, TimeNs t_ns) {
  events_.clear();
  dec_.feed(device, bytes, t_ns, events_);
  apply(events_, gnss_ref_ ? gnss_ref_ : dec_.gnss_reference());
}

void Pipeline::finish() {
  events_.clear();
  dec_.finish(events_);
  apply(events_, gnss_ref_ ? gnss_ref_ : dec_.gnss_reference());
}

namespace {

// One block of decoded events on its way from the decoder thread to the estimators.
struct EventBlock {
  std::vector<PipelineEvent> events;
  std::optional<geo::GeodeticPoint> gnss_reference;
};

} // namespace

ThreadedRunTimes run_threaded(Pipeline& p, const std::function<bool(DeviceChunk&)>& source,
                              const std::function<bool()>& stop) {
  ThreadedRunTimes times;
  const double cpu0 = thread_cpu_time_s();
  // About 0.3 s of data per block at 200 Hz; at most 32 blocks wait. The decoder, faster than
  // the estimators, sleeps on a full queue and resumes at half of it, so the estimators keep
  // 16 blocks of work while a woken decoder waits for a core (a woken thread may have to wait
  // out the running one's time slice when the output thread shares the decoder's core).
  constexpr std::size_t kBlockEvents = 64;
  core::BoundedQueue<EventBlock> queue(32);
  std::exception_ptr decoder_error;
  PipelineDecoder& dec = p.decoder();
  std::thread decoder([&] {
    try {
      EventBlock b;
      DeviceChunk chunk;
      auto send = [&] {
        b.gnss_reference = dec.gnss_reference();
        const bool alive = queue.push(std::move(b));
        b = EventBlock{};
        b.events.reserve(kBlockEvents + 16);
        return alive;
      };
      b.events.reserve(kBlockEvents + 16);
      bool alive = true;
      while (alive && source(chunk)) {
        dec.feed(chunk.device, chunk.bytes, chunk.t_ns, b.events);
        if (b.events.size() >= kBlockEvents)
          alive = send();
      }
      if (alive) {
        dec.finish(b.events);
        send();
      }
    } catch (...) {
      decoder_error = std::current_exception();
    }
    times.decoder_cpu_s = thread_cpu_time_s();
    queue.close();
  });
  std::exception_ptr estimator_error;
  try {
    EventBlock b;
    while (queue.pop(b)) {
      p.apply(b.events, b.gnss_reference);
      if (stop && stop())
        break;
    }
  } catch (...) {
    estimator_error = std::current_exception();
  }
  queue.abort(); // lets the decoder thread stop if this side ended early
  times.estimator_cpu_s = thread_cpu_time_s() - cpu0;
  decoder.join();
  if (estimator_error)
    std::rethrow_exception(estimator_error);
  if (decoder_error)
    std::rethrow_exception(decoder_error);
  return times;
}

std::vector<PipelineEpoch> run_pipeline(const PipelineOptions& opt, std::vector<DeviceChunk> chunks,
                                        PipelineStats* stats, filter::Counters* ekf_counters,
                                        int decimation) {
  std::stable_sort(chunks.begin(), chunks.end(),
                   [](const DeviceChunk& a, const DeviceChunk& b) { return a.t_ns < b.t_ns; });
  Pipeline p(opt);
  std::vector<PipelineEpoch> out;
  std::uint64_t n = 0;
  const auto dec = static_cast<std::uint64_t>(std::max(1, decimation));
  p.set_epoch_sink([&](const PipelineEpoch& e) {
    if (n++ % dec == 0)
      out.push_back(e);
  });
  for (const DeviceChunk& c : chunks)
    p.feed(c.device, c.bytes, c.t_ns);
  p.finish();
  if (stats)
    *stats = p.stats();
  if (ekf_counters)
    *ekf_counters = p.ekf().counters();
  return out;
}

} // namespace asvnav::nav
