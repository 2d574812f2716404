#pragma once
// The extended Kalman filter of thesis ch. 4-5: the vessel's discrete model as process model,
// IMU update every 200 Hz step, GNSS (position, heading, horizontal velocity) and inclinometer
// updates at their own times, with gating, re-acquisition, dead reckoning and a buffer of the
// last epochs' priors and measurements: a late measurement is applied at its own epoch and the
// epochs after it are run again (exact replay). docs/filter.md describes it in full.
#include <array>
#include <cassert>
#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include "asvnav/filter/estimator.h"
#include "asvnav/filter/measurement_models.h"
#include "asvnav/filter/options.h"
#include "asvnav/filter/process_model.h"
#include "asvnav/vessel/params.h"

namespace asvnav::filter {

class Ekf final : public Estimator {
public:
  using Options = EkfOptions;

  Ekf(const vessel::VesselParams& params, const Options& opt);
  explicit Ekf(const vessel::VesselParams& params) : Ekf(params, Options{}) {}

  /// Predicts to m.t_ns in steps of Ts (thesis eq. 4.11-4.12) and applies the IMU update
  /// (gyro + accelerometer), then any pending measurement that is now due.
  Status process(const ImuMeasurement& m) override;
  /// Inclinometer roll/pitch update (thesis eq. 5.13, 5.15).
  Status process(const InclinometerMeasurement& m) override;
  /// GNSS position, heading, horizontal velocity: each part is a separate partial update with
  /// its own gate (thesis eq. 5.24 with R -> infinity for absent parts). The first valid fix
  /// with heading initialises the filter.
  Status process(const GnssMeasurement& m) override;
  /// Thruster input u = (f, alpha), zero-order hold (thesis eq. 5.4-5.5).
  Status process(const ThrusterMeasurement& m) override;

  Estimate estimate() const override;
  /// The same into e (every field written): no temporaries on the per-epoch path.
  void estimate(Estimate& e) const;
  const Counters& counters() const override { return counters_; }
  bool initialised() const override { return initialised_; }
  std::string_view name() const override { return "ekf"; }

  /// Starts the filter at time t with a given state and covariance (bypasses the automatic
  /// initialisation from the first fix). x0(kHeaveRef) is the down coordinate of the CG at the
  /// equilibrium draught in {n} (the automatic initialisation takes the first fix's).
  void initialise(TimeNs t_ns, const StateVector& x0, const StateCov& P0);
  double heave_reference_m() const { return x_(StateID::kHeaveRef); }
  /// The water current's prior for the next automatic initialisation: mean (north, east) and
  /// sigma per axis [m/s] (EkfOptions::init_current_north_m_s, init_current_east_m_s,
  /// init_sigma_current_m_s); a running filter is not changed.
  void set_initial_current(double north_m_s, double east_m_s, double sigma_m_s);
  /// The configured initial covariance (thesis eq. 5.20 for the biases).
  StateCov initial_covariance() const;

  const StateVector& x() const { return x_; }
  const StateCov& P() const { return P_; }
  TimeNs time_ns() const { return t_; }
  Mode mode() const { return mode_; }
  /// ln p(y_1..y_k) of the innovations of every measurement at its first application, less the
  /// constants: the bank's weight of this filter (filter/ekf_bank.h).
  double log_likelihood() const { return log_likelihood_; }
  /// The factor on the wave-driven process noise variances (1 = as configured; always 1 unless
  /// EkfOptions::adaptive_wave_noise).
  double wave_noise_scale() const { return model_.wave_scale(); }
  const Options& options() const { return opt_; }
  const ProcessModel& process_model() const { return model_; }
  /// The inclinometer measurement model these options give (for residual analysis).
  const InclinometerModel& inclinometer_model() const { return incl_model_; }
  /// The replay buffer keeps the prior at every kCheckpointEvery-th epoch; a late measurement is
  /// replayed from the checkpoint at or before its epoch (docs/filter.md, "Multi-rate fusion
  /// and late measurements").
  static constexpr int kCheckpointEvery = 4;

private:
  // The sea-state estimate (EkfOptions::adaptive_wave_noise): the mean of e^2 + P_ee of the
  // roll and pitch model error over the last `span_s` (the window; since the start until the
  // window is full).
  struct SeaState {
    double moment = 0.0;
    double span_s = 0.0;
  };

  struct ChannelState {
    int consecutive_rejections = 0;
  };
  // One filter epoch in the buffer: everything applied there and, at every
  // kCheckpointEvery-th epoch, its prior (x_{k|k-1}, P_{k|k-1}, in priors_), so that a late
  // measurement can be applied at its own epoch and the newer epochs run again, from the
  // checkpoint at or before it.
  struct Epoch {
    TimeNs t = 0;
    bool checkpoint = false; // its prior is kept (prior_of)
    vessel::ThrusterInput u; // input of the prediction that led to this epoch
    int nsteps = 0;          // prediction steps of Ts that led to it
    SeaState sea;            // the sea-state estimate that set this epoch's prediction
    bool has_imu = false;
    ImuMeasurement imu;
    bool has_incl = false;
    InclinometerMeasurement incl;
    int n_gnss = 0;
    std::array<GnssMeasurement, 2> gnss;
  };
  enum class UpdateResult { kAccepted, kGated, kNumerical };

  // One Kalman update of x_ and P_ (thesis eq. 4.13-4.17); when it is not accepted, x_ and P_
  // are untouched.
  // H is zero outside the states of Block (measurement_models.h).
  template <int M, StateBlock Block>
  UpdateResult try_update(const Eigen::Matrix<double, M, 1>& y, const MeasJacobian<M>& H,
                          const Eigen::Matrix<double, M, M>& R, double gate, bool force,
                          double& nis);
  // Gate, count and, after too many rejections, re-acquire.
  template <int M, StateBlock Block, class Inflate>
  Status gated_update(const Eigen::Matrix<double, M, 1>& y, const MeasJacobian<M>& H,
                      const Eigen::Matrix<double, M, M>& R, double gate, ChannelCounters& cnt,
                      ChannelState& ch, bool first, double& nis_out,
                      Eigen::Matrix<double, M, 1>& innovation_out, Inflate inflate);

  Status apply_imu(const ImuMeasurement& m, bool first);
  Status apply_incl(const InclinometerMeasurement& m, bool first);
  Status apply_gnss(const GnssMeasurement& m, bool first);
  Status route_incl(const InclinometerMeasurement& m);
  Status route_gnss(const GnssMeasurement& m);
  void apply_due_pending();
  // Index (0 = oldest) of the buffered epoch nearest to t, or -1 if older than the buffer.
  int find_epoch(TimeNs t) const;
  Epoch& epoch(int i) { return ring_[(head_ + static_cast<std::size_t>(i)) % ring_.size()]; }
  struct Prior {
    StateVector x;
    StateCov P;
  };
  // The prior of a checkpoint epoch: one per kCheckpointEvery slots of the ring.
  Prior& prior_of(const Epoch& e) {
    assert(e.checkpoint);
    return priors_[static_cast<std::size_t>(&e - ring_.data()) / kCheckpointEvery];
  }
  Epoch& push_epoch();
  // Runs the buffer again from epoch i, whose newest measurement is the late one.
  void replay_from(int i);
  bool try_initialise(const GnssMeasurement& m);
  void update_mode(double dt_s);
  // Drops the estimate after a prediction left the model's domain (Counters::restarts); the
  // next usable fix initialises the filter again. Returns kRejectedInvalid.
  Status restart_after_divergence(const ImuMeasurement& m);
  // One step of the sea-state estimate from the current (posterior) state over dt_s, and the
  // process noise it sets for the next prediction (EkfOptions::adaptive_wave_noise).
  void adapt_wave_noise(double dt_s);
  void clear_epoch_outputs();

  Options opt_;
  ProcessModel model_;
  InclinometerModel incl_model_;
  bool initialised_ = false;
  double log_likelihood_ = 0.0;
  double log_det_S_ = 0.0; // ln det S of the last try_update
  TimeNs t_ = 0;
  StateVector x_;
  StateCov P_;
  vessel::ThrusterInput u_;
  Mode mode_ = Mode::kUninitialised;
  SeaState sea_;
  TimeNs last_fix_t_ = 0;
  std::optional<TimeNs> last_gnss_t_;
  TimeNs last_thruster_t_ = 0;
  bool have_incl_ = false, have_imu_ = false, have_thruster_t_ = false;
  InclinometerMeasurement last_incl_;
  ImuMeasurement last_imu_;
  Counters counters_;
  ChannelState ch_imu_, ch_incl_, ch_pos_, ch_head_, ch_vel_;
  double gate_imu_, gate_incl_, gate_pos_, gate_head_, gate_vel_;
  Estimate out_;                // NIS and innovations of the current epoch
  bool late_ = false;           // first application of a late measurement in progress
  bool late_kind_incl_ = false; // the late measurement is an inclinometer sample
  Status last_late_status_ = Status::kRejectedInvalid;
  // The epochs of the last buffer_s (window_) and at least the kCheckpointEvery - 1 before
  // them (whole checkpoint intervals), so that every epoch a late measurement can reach has a
  // checkpoint at or before it.
  std::vector<Epoch> ring_;
  std::vector<Prior> priors_;
  std::size_t head_ = 0, size_ = 0, window_ = 0;
  std::uint64_t pushed_ = 0; // epochs pushed since the initialisation
  // Measurements ahead of the filter time.
  std::vector<InclinometerMeasurement> pending_incl_;
  std::vector<GnssMeasurement> pending_gnss_;
};

} // namespace asvnav::filter
