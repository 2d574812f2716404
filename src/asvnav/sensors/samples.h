#pragma once
// The timestamped samples the driver-side processing hands to the estimator pipeline (the
// interface eval/ converts into filter measurements). All values SI, frames as DESIGN.md:
// body {b} x forward, y starboard, z down; local NED {n} about a geodetic reference.
#include <cstdint>
#include <optional>

#include "asvnav/core/fix_quality.h"
#include "asvnav/core/time.h"
#include "asvnav/core/types.h"
#include "asvnav/geo/local_ned.h"

namespace asvnav::sensors {

/// One raw STIM300 sample (2 kHz) in SI units, as the driver sees it after decoding.
struct ImuRawSample {
  /// Time of validity on the host clock [ns] (receive time minus transmission and the
  /// datagram's latency field).
  TimeNs t_ns = 0;
  /// 8-bit datagram counter (wraps at 256).
  std::uint8_t counter = 0;
  Vector3d gyro_b = Vector3d::Zero();  ///< angular rate [rad/s]
  Vector3d accel_b = Vector3d::Zero(); ///< specific force [m/s^2]
  Vector3d incl_b = Vector3d::Zero();  ///< inclinometer specific force [m/s^2]
  /// false if any status byte flags the sample invalid (see ImuFlag).
  bool valid = true;
  /// ImuFlag bits seen in this sample.
  std::uint32_t flags = 0;
};

/// Flags carried by ImuRawSample and (OR-ed over a block) by ImuSample.
enum ImuFlag : std::uint32_t {
  kImuStartup = 1u << 0,           ///< status b6: gyros not stabilised, data invalid
  kImuSystemError = 1u << 1,       ///< status b7: system integrity error
  kImuOutsideConditions = 1u << 2, ///< status b5: outside operating conditions
  kImuOverload = 1u << 3,          ///< status b4: overload (saturated)
  kImuChannelError = 1u << 4,      ///< status b3: channel error
  kImuSamplesLost = 1u << 5,       ///< (block) counter gap: samples never received
  kImuSamplesInvalid = 1u << 6,    ///< (block) some received samples were invalid
  kImuResync = 1u << 7,            ///< (block) first block after a time gap / restart
};

/// Averaged IMU sample (200 Hz by default: mean of the valid samples of one block of 10
/// raw samples aligned on the sample counter; thesis 4.2).
struct ImuSample {
  /// Mean time of validity of the samples averaged [ns, host clock].
  TimeNs t_ns = 0;
  Vector3d gyro_b = Vector3d::Zero();  ///< angular rate [rad/s], misalignment compensated
  Vector3d accel_b = Vector3d::Zero(); ///< specific force f_b [m/s^2], gravity included
  /// Number of valid raw samples averaged, and the block length (e.g. 10). n_valid == 0 only
  /// if the averager is configured to emit empty blocks; then the vectors are zero.
  int n_valid = 0;
  int n_expected = 0;
  /// OR of ImuFlag over the block.
  std::uint32_t flags = 0;
  bool valid() const { return n_valid > 0; }
};

/// Roll and pitch from the inclinometer (same rate as ImuSample).
struct InclinometerSample {
  TimeNs t_ns = 0;
  double roll_rad = 0.0;  ///< phi, misalignment compensated (thesis eq. 2.11, 2.16)
  double pitch_rad = 0.0; ///< theta, misalignment compensated (thesis eq. 2.12, 2.17)
  /// The averaged inclinometer vector as measured (before compensation) [m/s^2].
  Vector3d raw_b = Vector3d::Zero();
  /// The compensated specific force (mounting, lever arm) the angles are taken from [m/s^2]:
  /// roll_rad = roll_from_specific_force(f_b), pitch_rad = pitch_from_specific_force(f_b)
  /// (sensors/imu_compensation.h).
  Vector3d f_b = Vector3d::Zero();
  int n_valid = 0;
  int n_expected = 0;
};

/// One GNSS epoch, assembled from the sentences with the same UTC time.
struct GnssSample {
  /// Host receive time of the last sentence of the epoch [ns].
  TimeNs t_receive_ns = 0;
  /// Time of validity on the host clock [ns]: t_receive_ns minus the configured latency.
  TimeNs t_ns = 0;
  /// UTC time of the epoch [ns since midnight UTC].
  TimeNs utc_time_of_day_ns = 0;
  /// UTC time [ns since the Unix epoch], when a date was seen (RMC or ZDA).
  std::optional<TimeNs> utc_unix_ns;

  FixQuality fix = FixQuality::kNone;
  /// Position of the (primary) antenna, present when fix != kNone.
  std::optional<geo::GeodeticPoint> geodetic;
  /// NED position of the antenna about the reference [m], present with `geodetic`.
  std::optional<Vector3d> p_n;
  /// One-sigma position uncertainty north, east, down [m]: from GST when present, else from
  /// the configured values of the fix type.
  Vector3d sigma_p_n = Vector3d::Constant(1e3);
  bool sigma_from_gst = false;
  int num_satellites = 0;
  std::optional<double> hdop;

  /// True heading [rad] in [0, 2 pi) from HDT or PTNL,AVR (dual antenna).
  std::optional<double> heading_rad;
  /// One-sigma heading uncertainty [rad] (configured; present with heading_rad).
  std::optional<double> heading_sigma_rad;

  /// Horizontal velocity over ground, north and east [m/s], from RMC or VTG.
  std::optional<Vector2d> v_ne;
  /// One-sigma per-axis velocity uncertainty [m/s] (configured; present with v_ne).
  std::optional<double> v_sigma_m_per_s;

  bool has_position() const { return p_n.has_value(); }
};

/// Actuator encoders: throttle lever and helm, converted to thruster force and angle.
struct EncoderSample {
  TimeNs t_ns = 0;
  double throttle_lever_rad = 0.0; ///< raw throttle lever angle
  double helm_rad = 0.0;           ///< raw helm (rudder) encoder angle
  double force_N = 0.0;            ///< thruster force from table C.1
  double thruster_angle_rad = 0.0; ///< thruster angle alpha, clamped to its limit
};

} // namespace asvnav::sensors
