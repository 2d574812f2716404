#include "asvnav/sensors/static_gnss_log.h"

#include <cmath>

namespace asvnav::sensors {

double UtcDayUnwrap::operator()(double tod) {
  if (last_ && tod + day_offset_s_ < *last_ - 43200.0)
    day_offset_s_ += 86400.0;
  last_ = tod + day_offset_s_;
  return *last_;
}

void StaticGnssLogReader::feed(std::span<const std::uint8_t> chunk, TimeNs t_ns) {
  decoder_.feed(chunk, t_ns, [this](const protocol::NmeaRecord& r) { on_record(r); });
}

const StaticGnssLog& StaticGnssLogReader::finish() {
  decoder_.flush([this](const protocol::NmeaRecord& r) { on_record(r); });
  log_.nmea = decoder_.stats();
  return log_;
}

std::optional<double> StaticGnssLogReader::on_time(const std::optional<double>& tod) {
  if (tod && std::isfinite(*tod))
    t_last_ = unwrap_(*tod);
  return tod ? t_last_ : std::optional<double>{};
}

void StaticGnssLogReader::on_record(const protocol::NmeaRecord& r) {
  namespace pr = protocol;
  if (const auto* g = std::get_if<pr::Gga>(&r.sentence)) {
    const auto t = on_time(g->time_utc_s);
    if (!g->lat_deg || !g->lon_deg || !g->alt_msl_m || !g->quality) {
      ++log_.gga_incomplete;
      return;
    }
    if (!g->geoid_sep_m)
      ++log_.gga_no_geoid_sep;
    log_.gga.push_back({t,
                        {*g->lat_deg, *g->lon_deg, *g->alt_msl_m + g->geoid_sep_m.value_or(0.0)},
                        pr::fix_quality_from_gga(*g->quality)});
  } else if (const auto* k = std::get_if<pr::PtnlGgk>(&r.sentence)) {
    const auto t = on_time(k->time_utc_s);
    if (!k->lat_deg || !k->lon_deg || !k->height_ellipsoid_m || !k->quality) {
      ++log_.ggk_incomplete;
      return;
    }
    log_.ggk.push_back({t,
                        {*k->lat_deg, *k->lon_deg, *k->height_ellipsoid_m},
                        pr::fix_quality_from_trimble_ggk(*k->quality)});
  } else if (const auto* h = std::get_if<pr::Hdt>(&r.sentence)) {
    if (h->heading_deg)
      log_.hdt.push_back({t_last_, *h->heading_deg});
  } else if (const auto* a = std::get_if<pr::PtnlAvr>(&r.sentence)) {
    const auto t = on_time(a->time_utc_s);
    if (!a->yaw_deg)
      return;
    if (a->quality && *a->quality == 0) { // invalid
      ++log_.avr_invalid;
      return;
    }
    log_.avr.push_back({t, *a->yaw_deg});
  } else if (const auto* x = std::get_if<pr::Rmc>(&r.sentence)) {
    on_time(x->time_utc_s);
  } else if (const auto* z = std::get_if<pr::Zda>(&r.sentence)) {
    on_time(z->time_utc_s);
  } else if (const auto* s = std::get_if<pr::Gst>(&r.sentence)) {
    on_time(s->time_utc_s);
  }
}

} // namespace asvnav::sensors
