#include "sysid_recording.h"

#include <cmath>
#include <optional>

#include "asvnav/core/error.h"
#include "asvnav/io/recording.h"
#include "asvnav/io/sensor_config.h"
#include "asvnav/protocol/stim300.h"
#include "asvnav/sensors/gnss_driver.h"
#include "asvnav/sensors/stim300_driver.h"

namespace asvnav::app {

DecaySeries decay_series_from_recording(const std::string& dir, const std::string& axis,
                                        const std::string& stim300_yaml,
                                        const std::string& gnss_yaml) {
  const bool imu_axis = axis == "yaw" || axis == "roll" || axis == "pitch" || axis == "heave";
  const bool gnss_axis = axis == "surge" || axis == "sway";
  if (!imu_axis && !gnss_axis)
    throw UsageError("--axis must be surge, sway, yaw, roll, pitch or heave, not '" + axis + "'");
  io::RecordingReader rec(dir);
  const TimeNs t0 = rec.manifest().start_host_ns;
  DecaySeries out;
  io::RecordingChunk c;
  if (imu_axis) {
    const int dev = rec.find_device("stim300");
    const char* need = axis == "yaw"     ? "the gyro z rate"
                       : axis == "heave" ? "the accelerometer z channel"
                                         : "the inclinometer";
    if (dev < 0)
      throw FileError("recording '" + dir + "' has no stim300 device; --axis " + axis + " uses " +
                      need);
    auto opt = stim300_yaml.empty() ? io::default_stim300_config().driver
                                    : io::load_stim300_config(stim300_yaml).driver;
    const auto& devinfo = rec.manifest().devices[static_cast<std::size_t>(dev)];
    if (const auto id = io::stim300_datagram(devinfo)) {
      const auto lay = protocol::stim300_layout(*id);
      if (!lay)
        throw FileError("recording '" + dir + "': unknown STIM300 datagram '" + devinfo.protocol +
                        "'");
      opt.protocol.datagram = static_cast<protocol::Stim300Datagram>(*id);
      if ((axis == "roll" || axis == "pitch") && !lay->has_incl)
        throw FileError("recording '" + dir + "': STIM300 datagram " + devinfo.protocol +
                        " carries no inclinometer; --axis " + axis + " uses " + need);
      if (axis == "heave" && !lay->has_acc)
        throw FileError("recording '" + dir + "': STIM300 datagram " + devinfo.protocol +
                        " carries no accelerometer; --axis heave uses " + need);
    }
    out.channel = axis == "yaw"     ? "gyro_z_rad_per_s"
                  : axis == "roll"  ? "incl_roll_rad"
                  : axis == "pitch" ? "incl_pitch_rad"
                                    : "accel_z_m_per_s2";
    sensors::Stim300Driver drv(opt);
    auto sink = [&](const sensors::ImuSample& imu, const sensors::InclinometerSample& incl) {
      const double t = static_cast<double>(imu.t_ns - t0) * 1e-9;
      if (axis == "roll" || axis == "pitch") {
        if (incl.n_valid == 0)
          return;
        out.t_s.push_back(static_cast<double>(incl.t_ns - t0) * 1e-9);
        out.y.push_back(axis == "roll" ? incl.roll_rad : incl.pitch_rad);
        return;
      }
      if (!imu.valid())
        return;
      out.t_s.push_back(t);
      out.y.push_back(axis == "yaw" ? imu.gyro_b.z() : imu.accel_b.z());
    };
    while (rec.next(static_cast<std::size_t>(dev), c))
      drv.feed(c.bytes, c.t_ns, sink);
    drv.flush(sink);
    const auto& fs = drv.framer_stats();
    out.report = {{"device", "stim300"},
                  {"datagram", devinfo.protocol},
                  {"frames_accepted", fs.frames_accepted},
                  {"crc_failures", fs.crc_failures},
                  {"samples_lost", fs.samples_lost},
                  {"flagged_samples", fs.flagged_samples},
                  {"samples_200hz", out.y.size()}};
    if (out.y.empty())
      throw FileError("recording '" + dir + "': no valid STIM300 sample for " + need + " (" +
                      std::to_string(fs.frames_accepted) + " datagrams, " +
                      std::to_string(fs.crc_failures) + " CRC failures)");
  } else {
    const int dev = rec.find_device("gnss");
    if (dev < 0)
      throw FileError("recording '" + dir + "' has no gnss device; --axis " + axis +
                      " uses the GNSS velocity and heading");
    const auto opt = gnss_yaml.empty() ? io::default_gnss_config().driver
                                       : io::load_gnss_config(gnss_yaml).driver;
    sensors::GnssDriver drv(opt);
    std::uint64_t epochs = 0, no_vel = 0, no_heading = 0;
    out.channel = axis == "surge" ? "gnss_u_m_per_s" : "gnss_v_m_per_s";
    auto sink = [&](const sensors::GnssSample& g) {
      ++epochs;
      if (!g.v_ne) {
        ++no_vel;
        return;
      }
      if (!g.heading_rad) {
        ++no_heading;
        return;
      }
      // Velocity over ground in {b} (horizontal): rotate by the heading. The antenna's lever
      // arm adds omega x l, negligible in a surge or sway decay (r ~ 0).
      const double cp = std::cos(*g.heading_rad), sp = std::sin(*g.heading_rad);
      const double vn = (*g.v_ne)[0], ve = (*g.v_ne)[1];
      out.t_s.push_back(static_cast<double>(g.t_ns - t0) * 1e-9);
      out.y.push_back(axis == "surge" ? cp * vn + sp * ve : -sp * vn + cp * ve);
    };
    while (rec.next(static_cast<std::size_t>(dev), c))
      drv.feed(std::span<const std::uint8_t>(c.bytes), c.t_ns, sink);
    drv.flush(sink);
    out.report = {{"device", "gnss"},
                  {"epochs", epochs},
                  {"epochs_without_velocity", no_vel},
                  {"epochs_without_heading", no_heading},
                  {"nmea_bad_checksum", drv.nmea_stats().bad_checksum},
                  {"samples", out.y.size()}};
    if (out.y.empty())
      throw FileError("recording '" + dir + "': no GNSS epoch with both velocity (RMC or VTG) " +
                      "and heading (HDT or PTNL,AVR) among " + std::to_string(epochs) +
                      "; --axis " + axis + " needs both");
  }
  return out;
}

} // namespace asvnav::app
