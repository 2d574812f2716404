#include "fusion.h"

#include <span>

#include "asvnav/sensors/imu_compensation.h"

namespace asvnav::rosnode {

nav::PipelineOptions accelerometer_as_inclinometer(nav::PipelineOptions o) {
  o.ekf.inclinometer_colored = false;
  o.ekf.inclinometer_delay_s = 0.0;
  o.ekf.inclinometer_noise_rad = o.ekf.accel_noise_m_s2 / o.ekf.gravity_m_s2;
  // The INS's default model predicts the inclinometer from the accelerometer's own specific
  // force, which would make an accelerometer inclinometer carry no attitude: gravity plus the
  // centripetal acceleration instead, the other accelerations as noise.
  o.ins.inclinometer_from_accelerometer = false;
  return o;
}

Fusion::Fusion(nav::Pipeline& p, const FusionOptions& o) : pipe_(p), opt_(o) {
  if (const auto& base = p.options().gnss.base_station) {
    ref_.emplace(*base);
    ref_point_ = *base;
  }
}

FusionInputs Fusion::inputs() {
  FusionInputs in;
  in.imu = [this](const sensors::ImuSample& s) { imu(s); };
  in.inclinometer = [this](TimeNs t, const Vector3d& f_b) { inclinometer(t, f_b); };
  in.gnss = [this](const sensors::GnssSample& g) { gnss(g); };
  in.thruster = [this](const filter::ThrusterMeasurement& m) { thruster(m); };
  return in;
}

void Fusion::apply(const nav::PipelineEvent& e) {
  pipe_.apply(std::span(&e, 1), ref_point_);
}

void Fusion::imu(const sensors::ImuSample& s) {
  if (gnss_ && s.t_ns - gnss_->t_ns >= kGnssWaitNs)
    flush_gnss();
  if (last_imu_t_ && s.t_ns <= *last_imu_t_) {
    ++dropped_;
    return;
  }
  if (!opt_.inclinometer) {
    last_imu_t_ = s.t_ns;
    nav::ImuEvent e{s, {}};
    e.incl.t_ns = s.t_ns;
    e.incl.f_b = s.accel_b;
    e.incl.raw_b = s.accel_b;
    e.incl.roll_rad = sensors::roll_from_specific_force(s.accel_b);
    e.incl.pitch_rad = sensors::pitch_from_specific_force(s.accel_b);
    e.incl.n_valid = s.n_valid;
    e.incl.n_expected = s.n_expected;
    apply(e);
    return;
  }
  if (imu_)
    ++dropped_; // its inclinometer sample never came
  imu_ = s;
  if (incl_ && incl_->t_ns != s.t_ns) {
    if (incl_->t_ns < s.t_ns) {
      ++dropped_; // an inclinometer sample without its IMU sample
      incl_.reset();
    }
  }
  if (incl_) {
    last_imu_t_ = s.t_ns;
    incl_->n_valid = s.n_valid;
    incl_->n_expected = s.n_expected;
    apply(nav::ImuEvent{*imu_, *incl_});
    imu_.reset();
    incl_.reset();
  }
}

void Fusion::inclinometer(TimeNs t_ns, const Vector3d& f_b) {
  if (!opt_.inclinometer)
    return;
  sensors::InclinometerSample c;
  c.t_ns = t_ns;
  c.f_b = f_b;
  c.raw_b = f_b;
  c.roll_rad = sensors::roll_from_specific_force(f_b);
  c.pitch_rad = sensors::pitch_from_specific_force(f_b);
  c.n_valid = c.n_expected = 1;
  if (incl_)
    ++dropped_; // its IMU sample never came
  incl_ = c;
  if (imu_ && imu_->t_ns != t_ns) {
    if (imu_->t_ns < t_ns) {
      ++dropped_;
      imu_.reset();
    }
  }
  if (imu_ && !(last_imu_t_ && t_ns <= *last_imu_t_)) {
    last_imu_t_ = t_ns;
    c.n_valid = imu_->n_valid;
    c.n_expected = imu_->n_expected;
    apply(nav::ImuEvent{*imu_, c});
    imu_.reset();
    incl_.reset();
  }
}

void Fusion::gnss(const sensors::GnssSample& part) {
  if (gnss_ && gnss_->t_ns != part.t_ns)
    flush_gnss();
  if (!gnss_) {
    if (last_gnss_t_ && part.t_ns <= *last_gnss_t_) {
      ++dropped_;
      return;
    }
    gnss_ = sensors::GnssSample{};
    gnss_->t_ns = gnss_->t_receive_ns = part.t_ns;
  }
  sensors::GnssSample& g = *gnss_;
  if (part.geodetic && part.fix != FixQuality::kNone && part.fix >= pipe_.options().gnss.min_fix) {
    if (!ref_) {
      ref_.emplace(*part.geodetic);
      ref_point_ = *part.geodetic;
    }
    g.fix = part.fix;
    g.geodetic = part.geodetic;
    g.p_n = ref_->to_ned(*part.geodetic);
    g.sigma_p_n = part.sigma_p_n;
    g.sigma_from_gst = part.sigma_from_gst;
  }
  if (part.heading_rad) {
    g.heading_rad = part.heading_rad;
    g.heading_sigma_rad = part.heading_sigma_rad;
  }
  if (part.v_ne) {
    g.v_ne = part.v_ne;
    g.v_sigma_m_per_s = part.v_sigma_m_per_s;
  }
  if (g.geodetic && g.heading_rad && g.v_ne)
    flush_gnss(); // complete
}

void Fusion::thruster(const filter::ThrusterMeasurement& m) {
  apply(m);
}

void Fusion::flush_gnss() {
  if (!gnss_)
    return;
  last_gnss_t_ = gnss_->t_ns;
  const sensors::GnssSample g = *gnss_;
  gnss_.reset();
  apply(g);
}

void Fusion::finish() {
  flush_gnss();
}

} // namespace asvnav::rosnode
