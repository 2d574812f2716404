#include "asvnav/io/nmea_json.h"

#include <cmath>
#include <cstdio>
#include <string>

#include "asvnav/core/fix_quality.h"

namespace asvnav::io {
namespace {

namespace pr = protocol;

Json opt(const std::optional<double>& v) {
  return v ? Json(*v) : Json(nullptr);
}
Json opt(const std::optional<int>& v) {
  return v ? Json(*v) : Json(nullptr);
}
Json opt(const std::optional<char>& v) {
  return v ? Json(std::string(1, *v)) : Json(nullptr);
}

std::string hms(double tod) {
  const long long ms = std::llround(tod * 1000.0);
  char b[32];
  std::snprintf(b, sizeof b, "%02lld:%02lld:%02lld.%03lld", ms / 3'600'000, ms / 60'000 % 60,
                ms / 1000 % 60, ms % 1000);
  return b;
}

// time_utc: "hh:mm:ss.sss", or "YYYY-MM-DDThh:mm:ss.sssZ" when the sentence carries a date.
void put_time(Json& j, const std::optional<double>& tod,
              const std::optional<pr::NmeaDate>& date = std::nullopt) {
  if (!tod) {
    j["time_utc"] = nullptr;
    return;
  }
  std::string t = hms(*tod);
  if (date) {
    char b[16];
    std::snprintf(b, sizeof b, "%04d-%02d-%02dT", date->year, date->month, date->day);
    t = b + t + "Z";
  }
  j["time_utc"] = t;
  j["time_utc_s"] = *tod;
}

} // namespace

Json nmea_json(const pr::NmeaSentence& s) {
  Json j;
  j["sentence"] = std::string(pr::sentence_name(s));
  auto talker = [&j](const pr::NmeaTalker& t) { j["talker"] = std::string(t.data(), 2); };
  auto quality = [&j](const std::optional<int>& q, FixQuality (*map)(int)) {
    j["quality"] = opt(q);
    if (q)
      j["fix"] = fix_quality_name(map(*q));
  };
  if (const auto* g = std::get_if<pr::Gga>(&s)) {
    talker(g->talker);
    put_time(j, g->time_utc_s);
    j["lat_deg"] = opt(g->lat_deg);
    j["lon_deg"] = opt(g->lon_deg);
    j["alt_msl_m"] = opt(g->alt_msl_m);
    j["geoid_sep_m"] = opt(g->geoid_sep_m);
    quality(g->quality, pr::fix_quality_from_gga);
    j["satellites"] = opt(g->satellites);
    j["hdop"] = opt(g->hdop);
    j["dgps_age_s"] = opt(g->dgps_age_s);
  } else if (const auto* r = std::get_if<pr::Rmc>(&s)) {
    talker(r->talker);
    put_time(j, r->time_utc_s, r->date);
    j["status"] = opt(r->status);
    j["lat_deg"] = opt(r->lat_deg);
    j["lon_deg"] = opt(r->lon_deg);
    j["speed_m_per_s"] = opt(r->speed_m_per_s);
    j["course_deg"] = opt(r->course_deg);
    j["magvar_deg"] = opt(r->magvar_deg);
    j["mode"] = opt(r->mode);
  } else if (const auto* v = std::get_if<pr::Vtg>(&s)) {
    talker(v->talker);
    j["speed_m_per_s"] = opt(v->speed_m_per_s);
    j["course_deg"] = opt(v->course_deg);
    j["course_mag_deg"] = opt(v->course_mag_deg);
    j["mode"] = opt(v->mode);
  } else if (const auto* h = std::get_if<pr::Hdt>(&s)) {
    talker(h->talker);
    j["heading_deg"] = opt(h->heading_deg);
  } else if (const auto* q = std::get_if<pr::Gst>(&s)) {
    talker(q->talker);
    put_time(j, q->time_utc_s);
    j["rms_m"] = opt(q->rms_m);
    j["sigma_major_m"] = opt(q->sigma_major_m);
    j["sigma_minor_m"] = opt(q->sigma_minor_m);
    j["orientation_deg"] = opt(q->orientation_deg);
    j["sigma_lat_m"] = opt(q->sigma_lat_m);
    j["sigma_lon_m"] = opt(q->sigma_lon_m);
    j["sigma_alt_m"] = opt(q->sigma_alt_m);
  } else if (const auto* z = std::get_if<pr::Zda>(&s)) {
    talker(z->talker);
    put_time(j, z->time_utc_s, z->date);
  } else if (const auto* a = std::get_if<pr::PtnlAvr>(&s)) {
    put_time(j, a->time_utc_s);
    j["heading_deg"] = opt(a->yaw_deg); // the baseline yaw is the heading
    j["yaw_deg"] = opt(a->yaw_deg);
    j["tilt_deg"] = opt(a->tilt_deg);
    j["roll_deg"] = opt(a->roll_deg);
    j["range_m"] = opt(a->range_m);
    quality(a->quality, pr::fix_quality_from_trimble_avr);
    j["pdop"] = opt(a->pdop);
    j["satellites"] = opt(a->satellites);
  } else if (const auto* vh = std::get_if<pr::PtnlVhd>(&s)) {
    put_time(j, vh->time_utc_s, vh->date);
    j["heading_deg"] = opt(vh->azimuth_deg);
    j["azimuth_rate_deg_per_s"] = opt(vh->azimuth_rate_deg_per_s);
    j["vertical_angle_deg"] = opt(vh->vertical_angle_deg);
    j["range_m"] = opt(vh->range_m);
    quality(vh->quality, pr::fix_quality_from_trimble_avr);
    j["satellites"] = opt(vh->satellites);
    j["pdop"] = opt(vh->pdop);
  } else if (const auto* k = std::get_if<pr::PtnlGgk>(&s)) {
    put_time(j, k->time_utc_s, k->date);
    j["lat_deg"] = opt(k->lat_deg);
    j["lon_deg"] = opt(k->lon_deg);
    j["height_ellipsoid_m"] = opt(k->height_ellipsoid_m);
    quality(k->quality, pr::fix_quality_from_trimble_ggk);
    j["satellites"] = opt(k->satellites);
    j["dop"] = opt(k->dop);
  } else if (const auto* p = std::get_if<pr::Pashr>(&s)) {
    put_time(j, p->time_utc_s);
    j["heading_deg"] = opt(p->heading_deg);
    j["roll_deg"] = opt(p->roll_deg);
    j["pitch_deg"] = opt(p->pitch_deg);
    j["heave_m"] = opt(p->heave_m);
    j["roll_sigma_deg"] = opt(p->roll_sigma_deg);
    j["pitch_sigma_deg"] = opt(p->pitch_sigma_deg);
    j["heading_sigma_deg"] = opt(p->heading_sigma_deg);
    j["gnss_quality"] = opt(p->gnss_quality);
    j["ins_status"] = opt(p->ins_status);
  }
  return j;
}

} // namespace asvnav::io
