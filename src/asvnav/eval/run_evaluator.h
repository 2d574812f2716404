#pragma once
// Errors of one Monte Carlo run at the evaluation epochs t_k = k / rate: each full estimator
// (the EKF, the INS, ...: every state, its sigma, NEES blocks, NIS), the complementary filter
// (attitude) and the raw sensors (GNSS position and heading, inclinometer roll and pitch).
// Streaming: truth, estimates and raw samples are added as they are produced, in time order per
// stream; only the truth near the evaluation epochs is kept. docs/evaluation.md, "One run".
#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <vector>

#include "asvnav/core/time.h"
#include "asvnav/core/types.h"
#include "asvnav/eval/study.h"

namespace asvnav::eval {

/// The true state at one time: the CG's eta, nu, nu_dot and the IMU's true biases.
struct TruthPoint {
  TimeNs t_ns = 0;
  Eigen::Matrix<double, 24, 1> x = Eigen::Matrix<double, 24, 1>::Zero(); ///< StateID order
};

/// The truth of the last `span_ns` before the newest sample, for outputs formed long after their
/// epoch (the smoother's nodes are handed on about EkfOptions::buffer_s after theirs), when the
/// evaluator no longer keeps the truth there.
class TruthHistory {
public:
  explicit TruthHistory(TimeNs span_ns) : span_ns_(span_ns) {}
  /// A sample, in increasing time (a sample not later than the newest is ignored).
  void add(const TruthPoint& p);
  /// The truth at t by linear interpolation between the kept samples (the yaw's wrapped
  /// difference); false if t lies outside them.
  bool at(TimeNs t, Eigen::Matrix<double, 24, 1>& x) const;

private:
  TimeNs span_ns_;
  std::deque<TruthPoint> kept_;
};

/// One output of a full estimator.
struct EstimatePoint {
  TimeNs t_ns = 0;
  Eigen::Matrix<double, 24, 1> x = Eigen::Matrix<double, 24, 1>::Zero();
  Eigen::Matrix<double, 24, 1> sigma = Eigen::Matrix<double, 24, 1>::Constant(NAN);
  /// Covariance blocks of position, attitude, velocity (NaN entries: use sigma^2 diagonal).
  std::array<Matrix3d, kNeesBlocks> P_block{Matrix3d::Constant(NAN), Matrix3d::Constant(NAN),
                                            Matrix3d::Constant(NAN)};
  /// NIS of the updates applied since the previous output (NaN: none).
  std::array<double, kNisChannels> nis{NAN, NAN, NAN, NAN, NAN};
  bool valid = true; ///< false before initialisation
};

/// One attitude output of the complementary filter [rad].
struct AttitudePoint {
  TimeNs t_ns = 0;
  double roll = 0.0, pitch = 0.0, yaw = 0.0;
  bool has_yaw = true;
};

class RunEvaluator {
public:
  /// `epochs` evaluation epochs at `rate_hz`; `gnss_lever_b` is the primary antenna from the
  /// CG in {b} (the raw GNSS position is moved to the CG with the raw attitude).
  /// `estimators` full estimators are evaluated, index 0 .. estimators - 1 (the order of
  /// RunRecord::estimators).
  RunEvaluator(std::size_t epochs, double rate_hz, const Vector3d& gnss_lever_b,
               std::size_t estimators = 1);

  /// Truth, in increasing time, at least at every estimator output time's neighbourhood (the
  /// 2 kHz truth). Only samples within `window` before each epoch are kept; a sample not
  /// later than the previous one is ignored.
  void add_truth(const TruthPoint& t);
  /// An output of full estimator `index`, in increasing time; its NIS go to add_nis(index, ...).
  void add_estimate(std::size_t index, const EstimatePoint& e);
  /// The same with the truth at the output's time given (an estimator evaluated after the run,
  /// e.g. at the smoother's nodes, with TruthHistory): compared with `truth`, not with the truth
  /// the evaluator keeps. Every output of that estimator comes this way.
  void add_estimate(std::size_t index, const EstimatePoint& e,
                    const Eigen::Matrix<double, 24, 1>& truth);
  void add_cf(const AttitudePoint& a);
  /// Raw GNSS antenna position (time of validity), heading, inclinometer.
  void add_raw_position(TimeNs t_ns, const Vector3d& p_ant_n);
  void add_raw_heading(TimeNs t_ns, double heading_rad);
  void add_raw_inclinometer(TimeNs t_ns, double roll_rad, double pitch_rad);

  /// NIS values of full estimator `index` (of updates applied outside its outputs, e.g. a late
  /// GNSS fix), binned by their time of validity.
  void add_nis(std::size_t index, TimeNs t_ns, const std::array<double, kNisChannels>& nis);

  /// The errors of this run (moves the record out; the evaluator is spent).
  RunRecord finish();

  /// Truth kept before each epoch [ns]: estimator outputs older than this are compared with
  /// the truth at the epoch itself (their error then includes their staleness).
  static constexpr TimeNs kWindowNs = 10'000'000;

private:
  struct Held {
    TimeNs t = 0;
    double v[3] = {0, 0, 0};
  };
  TimeNs epoch_time(std::size_t k) const;
  /// Truth at time t by linear interpolation between the kept samples of epoch k's window.
  bool truth_at(std::size_t k, TimeNs t, Eigen::Matrix<double, 24, 1>& x) const;
  void close_epochs_until(TimeNs t);
  void close_epoch(std::size_t k);

  std::size_t epochs_;
  double rate_hz_;
  Vector3d lever_b_;
  RunRecord rec_;
  // Truth windows: the samples kept for epoch k (t in [t_k - window, t_k]) are
  // truth_[win_begin_[k], win_end_[k]); the truth arrives in increasing time, so each window
  // is contiguous in one array (one allocation per run, not one per epoch).
  std::vector<TruthPoint> truth_;
  std::vector<std::uint32_t> win_begin_, win_end_;
  TimeNs last_truth_t_ = -1;
  // Last output at or before the epoch being filled, per estimator.
  struct EstimateTrack {
    std::vector<EstimatePoint> at; ///< per epoch: last output <= t_k (t_ns < 0: none)
    EstimatePoint last;
    bool have = false;
    std::size_t k = 0;
    /// Outputs with their own truth: the truth of `at` and of `last`.
    bool given_truth = false;
    std::vector<Eigen::Matrix<double, 24, 1>> truth_at;
    Eigen::Matrix<double, 24, 1> last_truth = Eigen::Matrix<double, 24, 1>::Zero();
  };
  // Fills the epochs before t with the last output.
  void advance_track(EstimateTrack& track, TimeNs t);
  std::vector<EstimateTrack> est_;
  std::vector<AttitudePoint> cf_at_;
  AttitudePoint last_cf_;
  bool have_cf_ = false;
  std::size_t cf_k_ = 0;
  // Raw samples (kept whole; they are few or small).
  std::vector<TimeNs> pos_t_, head_t_, incl_t_;
  std::vector<Vector3d> pos_;
  std::vector<double> head_;
  std::vector<Vector2d> incl_;
};

} // namespace asvnav::eval
