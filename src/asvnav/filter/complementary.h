#pragma once
// The complementary filter of thesis 4.1.1 (eq. 4.7-4.8) as a baseline behind the Estimator
// interface: roll and pitch from the gyro (high-pass) and the inclinometer (low-pass), heading
// from the gyro and the GNSS heading. Position and velocity are the last GNSS fix (no
// filtering, no uncertainty: sigma stays NaN).
#include <string_view>

#include "asvnav/filter/estimator.h"
#include "asvnav/filter/options.h"

namespace asvnav::filter {

class ComplementaryFilter final : public Estimator {
public:
  using Options = ComplementaryOptions;
  explicit ComplementaryFilter(const Options& opt);
  ComplementaryFilter() : ComplementaryFilter(Options{}) {}

  /// Integrates the Euler rates T_nb (omega - b) over the sample interval (eq. 4.7, first term).
  Status process(const ImuMeasurement& m) override;
  /// Blends roll and pitch with alpha = kp/(Ts+kp) (eq. 4.7-4.8).
  Status process(const InclinometerMeasurement& m) override;
  /// Blends heading (same rule, interval = time since the last heading); takes position and
  /// velocity as they are.
  Status process(const GnssMeasurement& m) override;
  Status process(const ThrusterMeasurement& m) override;

  Estimate estimate() const override;
  /// The same into e (every field written).
  void estimate(Estimate& e) const;
  const Counters& counters() const override { return counters_; }
  bool initialised() const override { return have_incl_ && have_imu_; }
  std::string_view name() const override { return "complementary"; }

private:
  Options opt_;
  Counters counters_;
  bool have_imu_ = false, have_incl_ = false, have_heading_ = false, have_fix_ = false;
  TimeNs t_ = 0, t_incl_ = 0, t_heading_ = 0, t_fix_ = 0, t_gnss_ = 0;
  bool have_gnss_t_ = false;
  Vector3d att_ = Vector3d::Zero(); // phi, theta, psi
  Vector3d rate_ = Vector3d::Zero();
  Vector3d pos_ = Vector3d::Zero();
  Vector2d v_ne_ = Vector2d::Zero();
};

} // namespace asvnav::filter
