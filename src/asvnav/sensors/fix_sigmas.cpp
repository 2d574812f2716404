#include "asvnav/sensors/fix_sigmas.h"

#include <cmath>

namespace asvnav::sensors {

FixSigmaTable default_fix_sigmas() {
  FixSigmaTable t;
  t[static_cast<int>(FixQuality::kNone)] = Vector3d::Constant(1e3);
  // Thesis eq. F.13-F.14 (no RTK): var_x = 0.146 m^2, var_y = 0.026 m^2; vertical assumed.
  t[static_cast<int>(FixQuality::kAutonomous)] = Vector3d(std::sqrt(0.146), std::sqrt(0.026), 0.8);
  t[static_cast<int>(FixQuality::kDgps)] = Vector3d(0.25, 0.25, 0.5);        // assumed
  t[static_cast<int>(FixQuality::kRtkFloat)] = Vector3d(0.10, 0.10, 0.20);   // assumed
  t[static_cast<int>(FixQuality::kRtkFixed)] = Vector3d(0.024, 0.024, 0.02); // thesis 1.4
  return t;
}

} // namespace asvnav::sensors
