#include "asvnav/sim/truth.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "asvnav/core/error.h"
#include "asvnav/core/random.h"
#include "asvnav/core/rotation.h"
#include "asvnav/core/units.h"
#include "asvnav/vessel/actuation.h"

namespace asvnav::sim {

namespace {
// Tag of the wave stream within a run's seed (other components fork their own tags).
constexpr std::uint64_t kWaveStreamTag = 0x5741564553ULL; // "WAVES"
} // namespace

std::int64_t decimation(double rate_hz, double output_rate_hz) {
  if (!(output_rate_hz > 0.0) || output_rate_hz > rate_hz)
    throw ConfigError("output rate " + std::to_string(output_rate_hz) +
                      " Hz must be positive and at most the truth rate " + std::to_string(rate_hz) +
                      " Hz");
  const double r = rate_hz / output_rate_hz;
  const auto n = static_cast<std::int64_t>(std::llround(r));
  if (std::abs(r - static_cast<double>(n)) > 1e-9 * r)
    throw ConfigError("output rate " + std::to_string(output_rate_hz) +
                      " Hz does not divide the truth rate " + std::to_string(rate_hz) + " Hz");
  return n;
}

TruthSimulator::TruthSimulator(const vessel::VesselParams& p, const Scenario& s, std::uint64_t seed)
    : p_(p), s_(s), dyn_(p) {
  if (!(s.rate_hz > 0.0))
    throw ConfigError("truth rate must be positive");
  const double period_ns = 1e9 / s.rate_hz;
  dt_ns_ = static_cast<TimeNs>(std::llround(period_ns));
  if (dt_ns_ <= 0 || std::abs(period_ns - static_cast<double>(dt_ns_)) > 1e-6)
    throw ConfigError("truth rate " + std::to_string(s.rate_hz) +
                      " Hz must have a whole number of nanoseconds per step");
  h_ = ns_to_s(dt_ns_);
  if (!(s.rk4_rate_hz > 0.0))
    throw ConfigError("RK4 rate must be positive");
  if (s.rk4_rate_hz < s.rate_hz) {
    const double r = s.rate_hz / s.rk4_rate_hz;
    m_ = static_cast<std::int64_t>(std::llround(r));
    if (std::abs(r - static_cast<double>(m_)) > 1e-9 * r)
      throw ConfigError("RK4 rate " + std::to_string(s.rk4_rate_hz) +
                        " Hz does not divide the truth rate " + std::to_string(s.rate_hz) + " Hz");
  }
  if (!(s.duration_s > 0.0))
    throw ConfigError("scenario duration must be positive");
  n_steps_ = s_to_ns(s.duration_s) / dt_ns_;
  if (s.guidance) {
    if (!s.inputs.empty())
      throw ConfigError("scenario: give either an input schedule or guidance, not both");
    guidance_.emplace(*s.guidance, p);
    guidance_every_ = decimation(s.rate_hz, s.guidance->rate_hz);
  }
  core::RandomStream rng(seed);
  waves_ = vessel::WaveTorques(s.waves, rng.fork(kWaveStreamTag));
  wave_steps_ = vessel::WaveStepper(waves_, 0.5 * h_);
  x_.head<6>() = s.eta0;
  x_.tail<6>() = s.nu0;
  refresh_input_and_derivative();
}

void TruthSimulator::set_sample(const vessel::Vector12d& x, const Vector6d& nu_dot) {
  cur_.t_ns = k_ * dt_ns_;
  cur_.eta = x.head<6>();
  cur_.nu = x.tail<6>();
  cur_.nu_dot = nu_dot;
  cur_.u = input_.u;
  cur_.lever_rad = input_.lever_rad;
}

void TruthSimulator::refresh_input_and_derivative() {
  const TimeNs t_ns = k_ * dt_ns_;
  // Advance to the active segment (schedule sorted by start time).
  while (seg_ < s_.inputs.size() && s_to_ns(s_.inputs[seg_].t_start_s) <= t_ns)
    ++seg_;
  InputCommand c;
  if (guidance_) {
    if (k_ % guidance_every_ == 0) {
      command_.u = vessel::limit_input(p_, guidance_->command(x_.head<6>(), x_.tail<6>()));
      command_.lever_rad = vessel::lever_from_thrust(p_, command_.u.f_N);
    }
    c = command_;
  } else if (seg_ > 0) {
    c = input_at(p_, s_, t_ns);
  } else {
    c.lever_rad = vessel::lever_from_thrust(p_, 0.0);
  }
  const Vector6d tau = vessel::thrust_tau(p_, c.u);
  // The step that ended here computed the derivative at this state with its input: the same
  // number when the input and the waves are unchanged.
  bool reuse = k_ > 0 && k_ - last_step_start_ > 1 && tau == tau_;
  tau_ = tau;
  input_ = c;
  // Exact re-synchronisation of the wave phasors every 1000 samples or more.
  if (k_ >= wave_reset_ + 1000) {
    wave_steps_.reset(ns_to_s(t_ns));
    wave_reset_ = k_;
    reuse = false;
  }
  k1_ = reuse ? f_end_
              : dyn_.derivative(x_, tau_, s_.current_n_m_per_s, wave_steps_.slope(),
                                wave_steps_.elevation());
  set_sample(x_, k1_.tail<6>());
}

std::int64_t TruthSimulator::next_input_change(std::int64_t k) const {
  std::int64_t next = n_steps_;
  if (guidance_)
    next = std::min(next, (k / guidance_every_ + 1) * guidance_every_);
  if (seg_ < s_.inputs.size()) {
    // The first sample at or after the segment's start (refresh_input_and_derivative).
    const TimeNs t = s_to_ns(s_.inputs[seg_].t_start_s);
    next = std::min(next, (t + dt_ns_ - 1) / dt_ns_);
  }
  return next;
}

void TruthSimulator::rk4_step() {
  const std::int64_t n = std::min(m_, next_input_change(k_) - k_);
  const double h = static_cast<double>(n) * h_;
  const Vector3d& cur = s_.current_n_m_per_s;
  for (std::int64_t i = 0; i < n; ++i)
    wave_steps_.advance();
  const Vector2d s_mid = wave_steps_.slope();
  const double z_mid = wave_steps_.elevation();
  for (std::int64_t i = 0; i < n; ++i)
    wave_steps_.advance();
  const Vector2d s_end = wave_steps_.slope();
  const double z_end = wave_steps_.elevation();
  const vessel::Vector12d k2 = dyn_.derivative(x_ + (0.5 * h) * k1_, tau_, cur, s_mid, z_mid);
  const vessel::Vector12d k3 = dyn_.derivative(x_ + (0.5 * h) * k2, tau_, cur, s_mid, z_mid);
  const vessel::Vector12d k4 = dyn_.derivative(x_ + h * k3, tau_, cur, s_end, z_end);
  x_end_ = x_ + (h / 6.0) * (k1_ + 2.0 * (k2 + k3) + k4);
  // The interpolant's end slope (with the step's input) for the samples inside the step.
  if (n > 1)
    f_end_ = dyn_.derivative(x_end_, tau_, cur, s_end, z_end);
  last_step_start_ = k_;
  step_end_ = k_ + n;
}

const TruthSample& TruthSimulator::step() {
  if (k_ == step_end_)
    rk4_step();
  ++k_;
  if (k_ == step_end_) {
    x_ = x_end_;
    refresh_input_and_derivative();
    return cur_;
  }
  // Cubic Hermite interpolant of the step from its end values and slopes, at theta in (0, 1).
  const double n = static_cast<double>(step_end_ - last_step_start_);
  const double th = static_cast<double>(k_ - last_step_start_) / n, h = n * h_;
  const double th2 = th * th, th3 = th2 * th;
  const double h00 = 2 * th3 - 3 * th2 + 1, h10 = th3 - 2 * th2 + th, h01 = 1 - h00,
               h11 = th3 - th2;
  const vessel::Vector12d x = h00 * x_ + h01 * x_end_ + (h * h10) * k1_ + (h * h11) * f_end_;
  const double d00 = 6 * (th2 - th) / h, d10 = 3 * th2 - 4 * th + 1, d11 = 3 * th2 - 2 * th;
  const Vector6d nu_dot =
      d00 * (x_.tail<6>() - x_end_.tail<6>()) + d10 * k1_.tail<6>() + d11 * f_end_.tail<6>();
  set_sample(x, nu_dot);
  return cur_;
}

std::vector<TruthSample> simulate(const vessel::VesselParams& p, const Scenario& s,
                                  std::uint64_t seed, double output_rate_hz,
                                  const std::function<void(const TruthSample&)>& each) {
  TruthSimulator sim(p, s, seed);
  const std::int64_t dec = decimation(s.rate_hz, output_rate_hz);
  std::vector<TruthSample> out;
  out.reserve(static_cast<std::size_t>(sim.steps_total() / dec + 1));
  out.push_back(sim.current());
  if (each)
    each(sim.current());
  while (!sim.done()) {
    const TruthSample& ts = sim.step();
    if (each)
      each(ts);
    if (sim.steps_done() % dec == 0)
      out.push_back(ts);
  }
  return out;
}

} // namespace asvnav::sim
