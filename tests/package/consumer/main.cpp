// One INS step and one NMEA decode through the installed library (scripts/test-package). Exits 0
// when both give what they must.
#include <cmath>
#include <cstdio>

#include "asvnav/filter/ins.h"
#include "asvnav/protocol/nmea.h"

int main() {
  using namespace asvnav;
  // An INS started level at rest, then one 200 Hz sample of a level IMU at rest: applied, and the
  // velocity stays zero within the sample's effect.
  const filter::EkfOptions o;
  filter::Ins ins(o);
  filter::ImuMeasurement m;
  m.accel_m_s2 = Vector3d(0.0, 0.0, -o.gravity_m_s2);
  ins.process(m); // before the start: the sample the first step starts from
  ins.initialise(0, filter::InsState{}, ins.initial_covariance());
  m.t_ns = 5'000'000;
  const bool stepped = ins.process(m) == filter::Status::kApplied && ins.time_ns() == m.t_ns &&
                       ins.state().v_n.norm() < 1e-6;
  // The NMEA 0183 GGA example (checksum 47): 48 07.038' N, 11 31.000' E, 545.4 m.
  protocol::NmeaSentence s;
  const bool decoded =
      protocol::parse_nmea("$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*47",
                           s) == protocol::NmeaError::Ok;
  std::printf("ins step: %s, nmea decode: %s\n", stepped ? "ok" : "FAILED",
              decoded ? "ok" : "FAILED");
  return stepped && decoded ? 0 : 1;
}
