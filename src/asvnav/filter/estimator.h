#pragma once
// The common interface of the EKF, the INS and the complementary filter, so every evaluation can
// run them side by side. The IMU sample drives time: process(imu) advances the estimate to the
// sample's time; other measurements are applied at their own time stamps.
#include <string_view>

#include "asvnav/filter/types.h"

namespace asvnav::filter {

class Estimator {
public:
  virtual ~Estimator() = default;
  virtual Status process(const ImuMeasurement& m) = 0;
  virtual Status process(const InclinometerMeasurement& m) = 0;
  virtual Status process(const GnssMeasurement& m) = 0;
  virtual Status process(const ThrusterMeasurement& m) = 0;
  /// The estimate at the time of the last IMU sample.
  virtual Estimate estimate() const = 0;
  virtual const Counters& counters() const = 0;
  virtual bool initialised() const = 0;
  virtual std::string_view name() const = 0;
};

} // namespace asvnav::filter
