#include "asvnav/filter/gnss_noise.h"

#include <algorithm>
#include <cmath>

namespace asvnav::filter {

bool gnss_fix_usable(const GnssMeasurement& m, const EkfOptions& o) {
  return m.quality != FixQuality::kNone &&
         static_cast<int>(m.quality) >= static_cast<int>(o.gnss_min_quality);
}

void count_gnss_parts(const GnssMeasurement& m, std::uint64_t ChannelCounters::*member,
                      Counters& c) {
  if (m.has_position)
    ++(c.gnss_position.*member);
  if (m.has_heading)
    ++(c.gnss_heading.*member);
  if (m.has_velocity)
    ++(c.gnss_velocity.*member);
}

std::optional<GnssMeasurement> admit_gnss_epoch(const GnssMeasurement& m, const EkfOptions& o,
                                                std::optional<TimeNs>& last_t_ns, Counters& c,
                                                Status& why) {
  count_gnss_parts(m, &ChannelCounters::received, c);
  if (last_t_ns && m.t_ns <= *last_t_ns) {
    count_gnss_parts(m, &ChannelCounters::rejected_time, c);
    why = Status::kRejectedTime;
    return std::nullopt;
  }
  last_t_ns = m.t_ns;
  const GnssMeasurement v = usable_gnss_parts(m, o, c);
  if (!v.has_position && !v.has_heading && !v.has_velocity) {
    why = Status::kRejectedInvalid;
    return std::nullopt;
  }
  return v;
}

GnssMeasurement usable_gnss_parts(const GnssMeasurement& m, const EkfOptions& o, Counters& c) {
  GnssMeasurement v = m;
  const bool fix = gnss_fix_usable(m, o);
  if (!fix)
    ++c.gnss_no_fix;
  if (v.has_position && (!fix || !v.p_n_m.allFinite())) {
    v.has_position = false;
    ++c.gnss_position.rejected_invalid;
  }
  if (v.has_heading && !(std::isfinite(v.heading_rad) && std::abs(v.heading_rad) <= 4.0 * kPi)) {
    v.has_heading = false;
    ++c.gnss_heading.rejected_invalid;
  }
  if (v.has_velocity && (!fix || !v.v_n_m_s.allFinite())) {
    v.has_velocity = false;
    ++c.gnss_velocity.rejected_invalid;
  }
  return v;
}

Vector3d gnss_position_variance(const GnssMeasurement& m, const EkfOptions& o) {
  const auto& tab = o.gnss_position_noise[static_cast<int>(m.quality)];
  auto pick = [&](double gst, double table) {
    return (std::isfinite(gst) && gst > 0.0) ? std::max(gst, o.gnss_min_sigma_m) : table;
  };
  const Vector3d sig(pick(m.sigma_north_m, tab.horizontal_m),
                     pick(m.sigma_east_m, tab.horizontal_m), pick(m.sigma_down_m, tab.vertical_m));
  return sig.array().square();
}

double gnss_heading_variance(const GnssMeasurement& m, const EkfOptions& o) {
  const double s = (std::isfinite(m.sigma_heading_rad) && m.sigma_heading_rad > 0.0)
                       ? m.sigma_heading_rad
                       : o.gnss_heading_noise_rad;
  return s * s;
}

double gnss_velocity_variance(const GnssMeasurement& m, const EkfOptions& o) {
  const double s = (std::isfinite(m.sigma_velocity_m_s) && m.sigma_velocity_m_s > 0.0)
                       ? m.sigma_velocity_m_s
                       : o.gnss_velocity_noise_m_s;
  return s * s;
}

} // namespace asvnav::filter
