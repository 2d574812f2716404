#pragma once
// A strapdown inertial navigation system with an error-state Kalman filter, beside the thesis's
// EKF behind the same interface: the IMU drives the mechanisation (filter/ins_models.h) and
// GNSS position, velocity and dual-antenna heading, the inclinometer and the vessel model's
// velocity through the water correct it through a 31-state error filter (position, velocity,
// attitude on SO(3), gyro and accelerometer biases, water current, the model's velocity and
// acceleration bias, the gyro's error per unit z rate and its cross-axis errors of the x and y
// rates, the GNSS receiver's correlated position error). Late measurements are applied at
// their own epoch and the epochs after it run again from a buffer, as in the EKF, so the
// output is never held back. The forward pass of the smoother (filter/smoother.h) rides along
// on request.
// docs/filter.md, "The strapdown INS".
#include <array>
#include <deque>
#include <functional>
#include <optional>
#include <string_view>
#include <vector>

#include "asvnav/filter/estimator.h"
#include "asvnav/filter/ins_models.h"
#include "asvnav/filter/options.h"
#include "asvnav/filter/smoother.h"
#include "asvnav/vessel/dynamics.h"
#include "asvnav/vessel/params.h"

namespace asvnav::filter {

class Ins final : public Estimator {
public:
  /// `shared`: the sensors' noise, gravity, Earth rate, lever arms, gates, timing and initial
  /// sigmas, as the EKF has them (InsOptions says which); `opt`: the INS's own options.
  /// `vessel`: the hull model of the model aiding. Throws ConfigError for options out of range.
  Ins(const EkfOptions& shared, const InsOptions& opt, const vessel::VesselParams& vessel);
  Ins(const EkfOptions& shared, const InsOptions& opt)
      : Ins(shared, opt, vessel::falcon360t_defaults()) {}
  explicit Ins(const EkfOptions& shared) : Ins(shared, InsOptions{}) {}

  /// Mechanises from the previous sample's time to m.t_ns with the mean of the two samples and
  /// propagates the error covariance; then applies the measurements that became due.
  Status process(const ImuMeasurement& m) override;
  /// Roll and pitch against the angles of the accelerometer's specific force at the
  /// inclinometer's delay (ins_h_inclinometer_accel; or ins_h_inclinometer), at most once
  /// per InsOptions::inclinometer_interval_s (kIgnored in between).
  Status process(const InclinometerMeasurement& m) override;
  /// Position (with the antenna's lever arm), horizontal velocity and heading, each a gated
  /// update of its own. The first fix with a heading (EkfOptions::init_requires_heading)
  /// after an inclinometer sample starts the filter.
  Status process(const GnssMeasurement& m) override;
  /// The thruster input of the model aiding (zero-order hold; kIgnored without model aiding).
  Status process(const ThrusterMeasurement& m) override;

  Estimate estimate() const override;
  /// The same into e (every field written). x holds the EKF's states that the INS knows, in
  /// StateID order: the CG's position, the attitude as Euler angles, the CG's body velocity
  /// and rate, the body acceleration, the biases; their sigmas and NEES blocks follow from the
  /// error covariance. The angular acceleration and the EKF's other states are zero with NaN
  /// sigma.
  void estimate(Estimate& e) const;
  const Counters& counters() const override { return counters_; }
  bool initialised() const override { return initialised_; }
  std::string_view name() const override { return "ins"; }

  /// Starts the filter at time t with a given nominal state and error covariance.
  void initialise(TimeNs t_ns, const InsState& x0, const InsCov& P0);
  /// The configured initial error covariance.
  InsCov initial_covariance() const;

  const InsState& state() const { return x_; }
  const InsCov& P() const { return P_; }
  TimeNs time_ns() const { return t_; }
  Mode mode() const { return mode_; }
  const EkfOptions& shared_options() const { return sh_; }
  const InsOptions& options() const { return opt_; }

  /// Makes the forward pass of the fixed-interval smoother (filter/smoother.h): a node every
  /// InsOptions::smoother_node_interval_s from the initialisation on, each handed to `sink` once
  /// no late measurement can change it any more (about EkfOptions::buffer_s after its epoch).
  /// Call before the first sample.
  void enable_smoothing(std::function<void(const SmootherNode&)> sink);
  /// Ends the forward pass: hands on the nodes still held, the node being followed and the last
  /// node, the filter's state now (the same epoch as the one before it when a node fell on the
  /// last epoch).
  void finish_smoothing();
  /// The replay buffer keeps the prior at every kCheckpointEvery-th epoch; a late measurement is
  /// replayed from the checkpoint at or before its epoch (docs/filter.md, "Multi-rate fusion
  /// and late measurements").
  static constexpr int kCheckpointEvery = 4;

private:
  struct ChannelState {
    int consecutive_rejections = 0;
  };
  // The model's surge and sway acceleration error per 1-sigma error of each hull parameter
  // (mass, surge and sway added mass, surge linear and quadratic and sway damping, thrust).
  static constexpr int kModelParams = 7;
  using ModelSensitivity = Eigen::Matrix<double, 2, kModelParams>;
  // One filter epoch: what was applied there, and at every kCheckpointEvery-th epoch the prior
  // at its time (for the replay, which starts from the checkpoint at or before a late
  // measurement's epoch).
  struct Epoch {
    TimeNs t = 0;
    bool checkpoint = false; // x_prior, P_prior and S_prior are kept
    InsState x_prior;
    InsCov P_prior;
    ImuMeasurement imu; // the sample of this epoch
    double dt = 0.0;    // the mechanisation step that led here [s]
    bool has_incl = false;
    InclinometerMeasurement incl;
    int n_gnss = 0;
    std::array<GnssMeasurement, 2> gnss;
    vessel::ThrusterInput u;    // the thruster input from this epoch on
    bool model_running = false; // the model ran up to this epoch
    bool has_model = false;     // the model aiding's measurement was applied here
    ModelSensitivity S_prior;   // model_S_ at the start of this epoch
  };
  enum class UpdateResult { kAccepted, kGated, kNumerical };

  // x_ -> x_ + dx with the Kalman gain of (y, H, R) (Joseph form), then the reset; x_ and P_
  // untouched unless accepted.
  template <int M>
  UpdateResult try_update(const Eigen::Matrix<double, M, 1>& y, const InsJacobian<M>& H,
                          const Eigen::Matrix<double, M, M>& R, double gate, bool force,
                          double& nis);
  // Gate, count and, after EkfOptions::reacquire_after rejections, re-acquire.
  template <int M, class Inflate>
  Status gated_update(const Eigen::Matrix<double, M, 1>& y, const InsJacobian<M>& H,
                      const Eigen::Matrix<double, M, M>& R, double gate, ChannelCounters& cnt,
                      ChannelState& ch, bool first, double& nis_out,
                      Eigen::Matrix<double, M, 1>& innovation_out, Inflate inflate);
  // Mechanisation and covariance over dt, and the model's velocity when `model`.
  void propagate(const ImuMeasurement& prev, const ImuMeasurement& m, double dt,
                 const vessel::ThrusterInput& u, bool model);
  Status apply_incl(const InclinometerMeasurement& m, const Vector3d& f_incl,
                    const ImuMeasurement& imu, bool first);
  // The accelerometer's specific force at epoch i's time less the inclinometer's delay.
  Vector3d delayed_accel(int i);
  Status apply_gnss(const GnssMeasurement& m, const Epoch& e, bool first);
  // What a fix of quality q sees of the correlated GNSS error, per axis (ins_h_position's s).
  Vector3d gnss_error_scale(FixQuality q) const;
  Status apply_model(const ImuMeasurement& imu, bool first);
  // The hull model's eta and nu from the INS's state (the model's surge and sway, the INS's
  // heave velocity, attitude and rates).
  void model_state(const Vector3d& w_ib, Vector6d& eta, Vector6d& nu) const;
  // The model's surge and sway acceleration through the water and its Jacobian F.
  Vector2d model_acceleration(const Vector3d& w_ib, const vessel::ThrusterInput& u,
                              Eigen::Matrix2d& F) const;
  // The model's velocity from the INS's (when the thruster input starts or comes back).
  void restart_model(const ImuMeasurement& m);
  // The change of the parameters' error since the last model measurement into P's
  // acceleration-bias block (InsOptions::model_mass_sigma_kg and the others).
  void add_parameter_noise(const Vector3d& w_ib);
  ModelSensitivity model_sensitivity(const Vector3d& w_ib) const;
  Status route_incl(const InclinometerMeasurement& m);
  Status route_gnss(const GnssMeasurement& m);
  void apply_due_pending();
  int find_epoch(TimeNs t) const;
  Epoch& epoch(int i) { return ring_[(head_ + static_cast<std::size_t>(i)) % ring_.size()]; }
  Epoch& push_epoch();
  void replay_from(int i, bool late_is_incl);
  bool try_initialise(const GnssMeasurement& m);
  void update_mode(double dt_s);
  void clear_epoch_outputs();
  // The smoother's node at epoch time t (its prior): closes the node followed so far and starts
  // the next one when the node interval has passed.
  void smoothing_epoch(TimeNs t, const ImuMeasurement& imu);
  void hand_on_nodes();
  std::size_t slot(int i) const { return (head_ + static_cast<std::size_t>(i)) % ring_.size(); }

  EkfOptions sh_;
  InsOptions opt_;
  vessel::VesselParams vessel_;
  vessel::Dynamics dyn_;
  // The hull with one parameter at +1 sigma each (mass, added mass x, y, damping x, x nl, y);
  // the thrust's is the thrust scaled.
  std::vector<vessel::Dynamics> dyn_plus_;
  ModelSensitivity model_S_ = ModelSensitivity::Zero(); // at the last model measurement
  InsNoise noise_;
  double gnss_error_rate_ = 0.0; // 1 / tau of the correlated GNSS error
  Vector3d g_n_;
  // The model aiding.
  vessel::ThrusterInput u_;
  TimeNs last_thruster_t_ = 0, last_model_t_ = 0;
  bool have_thruster_ = false, model_running_ = false;
  ChannelState ch_model_;
  double gate_model_;
  bool initialised_ = false;
  TimeNs t_ = 0;
  InsState x_;
  InsCov P_;
  Mode mode_ = Mode::kUninitialised;
  TimeNs last_fix_t_ = 0, last_incl_used_t_ = 0;
  std::optional<TimeNs> last_gnss_t_;
  bool have_imu_ = false, have_incl_ = false, have_incl_used_ = false;
  ImuMeasurement last_imu_;
  InclinometerMeasurement last_incl_;
  Counters counters_;
  ChannelState ch_incl_, ch_pos_, ch_head_, ch_vel_;
  double gate_incl_, gate_pos_, gate_head_, gate_vel_;
  Estimate out_; // NIS and innovations of the current epoch
  bool late_ = false;
  Status last_late_status_ = Status::kRejectedInvalid;
  // The epochs of the last buffer_s (window_) and the kCheckpointEvery - 1 before them, so
  // that every epoch a late measurement can reach has a checkpoint at or before it.
  std::vector<Epoch> ring_;
  std::size_t head_ = 0, size_ = 0, window_ = 0;
  std::uint64_t pushed_ = 0; // epochs pushed since the initialisation
  std::vector<InclinometerMeasurement> pending_incl_;
  std::vector<GnssMeasurement> pending_gnss_;
  // The smoother's forward pass: the node followed, its state at each buffered epoch (for the
  // replay), and the nodes closed but still within reach of a replay.
  bool smoothing_ = false;
  std::function<void(const SmootherNode&)> node_sink_;
  FixedPointTrack track_;
  std::vector<FixedPointTrack> track_ring_;
  std::deque<SmootherNode> done_;
};

/// The INS's estimate in the EKF's parametrisation (Ins::estimate) from a nominal state, its error
/// covariance and the IMU sample of its epoch: x, sigma and the NEES blocks of e; the other fields
/// are left as they are.
void ins_estimate(const InsState& x, const InsCov& P, const ImuMeasurement& imu,
                  const EkfOptions& shared, Estimate& e);

/// The smoothed estimate of a node (filter/smoother.h) in the same parametrisation: its epoch,
/// the forward filter's mode there, x, sigma and the NEES blocks; no NIS or innovations (NaN).
Estimate smoothed_estimate(const SmootherNode& node, const SmoothedError& s,
                           const EkfOptions& shared);

} // namespace asvnav::filter
