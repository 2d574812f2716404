#include "asvnav/sensors/gnss_model.h"

#include <cmath>

#include "asvnav/core/error.h"
#include "asvnav/core/rotation.h"
#include "asvnav/core/units.h"

namespace asvnav::sensors {

GnssModel::GnssModel(const GnssModelOptions& o, core::RandomStream rng) : opt_(o), rng_(rng) {
  if (!(o.rate_hz > 0))
    throw ConfigError("GnssModel: rate_hz must be > 0");
  if (!(o.latency_s >= 0))
    throw ConfigError("GnssModel: latency_s must be >= 0");
  for (const auto& e : o.schedule)
    if (!(e.t_end_s > e.t_start_s))
      throw ConfigError("GnssModel: schedule entry with end <= start");
}

FixQuality GnssModel::fix_at(double t_s) const {
  FixQuality q = opt_.default_fix;
  for (const auto& e : opt_.schedule)
    if (t_s >= e.t_start_s && t_s < e.t_end_s)
      q = e.fix;
  return q;
}

GnssMeasurement GnssModel::measure(const GnssTruth& t) {
  GnssMeasurement m;
  m.t_valid_ns = t.t_ns;
  m.t_output_ns = t.t_ns + s_to_ns(opt_.latency_s);
  m.fix = fix_at(ns_to_s(t.t_ns));
  const Vector3d& sig = opt_.sigma_ned[static_cast<int>(m.fix)];
  m.sigma_p_n = sig;
  // Draw every random number each epoch, so one epoch's fix does not shift later draws.
  const Vector3d w_p(rng_.normal(), rng_.normal(), rng_.normal());
  const Vector2d w_v(rng_.normal(), rng_.normal());
  const double w_h = rng_.normal();
  if (m.fix == FixQuality::kNone)
    return m;
  const Vector3d& r = opt_.antenna_lever_b;
  m.p_n = t.p_n + t.R_nb * r + sig.cwiseProduct(w_p);
  const Vector3d v_ant_n = t.R_nb * (t.v_b + t.omega_b.cross(r));
  m.v_ne = v_ant_n.head<2>() + opt_.velocity_sigma_m_per_s * w_v;
  if (opt_.heading_enabled) {
    m.heading_valid = true;
    double h = t.yaw_rad + opt_.heading_offset_rad + opt_.heading_sigma_rad * w_h;
    h = std::fmod(h, 2.0 * kPi);
    if (h < 0)
      h += 2.0 * kPi;
    m.heading_rad = h;
  }
  return m;
}

} // namespace asvnav::sensors
