#pragma once
// The thesis EKF with a start for the water current that one EKF cannot give: a bank of EKFs
// (multiple-model adaptive estimation, Magill 1965) over the current's prior for the first
// seconds after the initialisation, then the likeliest one alone.
//
// Why: the current acts on the damping through nu_c = R^T v_c, as a product with the attitude
// (the heave damping most: the body-z part of nu_c is about theta v_c). With the prior's
// 0.5 m/s, one EKF linearises that product at a current estimate that still moves by tenths of
// a m/s, and its attitude and velocity are over-confident for seconds (docs/filter.md, "The
// current's start"). Each member starts at one point c0 + sigma0 (i, j), i, j in {-1, 0, 1},
// of a grid over the prior N(c0, sigma0^2), with sigma0 / 2, where the linearisation holds; its
// prior weight is the prior's density at its point, N(c0 + sigma0 g; c0, sigma0^2 -
// (sigma0 / 2)^2), so the mixture has about 0.76 sigma0^2 per axis. The weights are multiplied
// by the likelihood of each member's innovations (Ekf::log_likelihood). The estimate is the
// mixture's mean and covariance, with mode kInitialising, until EkfOptions::current_bank_s
// after the initialisation; then the likeliest member carries on alone. A restart after a
// divergence starts the bank again.
#include <array>
#include <cstddef>
#include <string_view>
#include <vector>

#include "asvnav/filter/ekf.h"

namespace asvnav::filter {

class EkfBank final : public Estimator {
public:
  using Options = EkfOptions;
  static constexpr std::size_t kMembers = 9; ///< the 3 x 3 grid

  /// A bank of kMembers when opt.current_bank and opt.water_current and the current's initial sigma
  /// is positive; otherwise one EKF with opt.
  EkfBank(const vessel::VesselParams& params, const Options& opt);
  explicit EkfBank(const vessel::VesselParams& params) : EkfBank(params, Options{}) {}

  Status process(const ImuMeasurement& m) override;
  Status process(const InclinometerMeasurement& m) override;
  Status process(const GnssMeasurement& m) override;
  Status process(const ThrusterMeasurement& m) override;

  Estimate estimate() const override;
  void estimate(Estimate& e) const;
  /// The likeliest member's counters (every member sees every measurement).
  const Counters& counters() const override { return likeliest().counters(); }
  bool initialised() const override { return likeliest().initialised(); }
  std::string_view name() const override { return "ekf"; }
  TimeNs time_ns() const { return likeliest().time_ns(); }

  /// The mixture's state and covariance (the one EKF's once the bank has collapsed).
  StateVector x() const;
  StateCov P() const;
  Mode mode() const { return banking() ? Mode::kInitialising : likeliest().mode(); }
  /// True while more than one member runs.
  bool banking() const { return members_.size() > 1; }
  std::size_t members() const { return members_.size(); }
  /// The members' posterior weights (sum 1).
  const std::vector<double>& weights() const { return w_; }
  /// The member with the largest posterior weight (the only one after the collapse).
  const Ekf& likeliest() const { return members_[best_]; }
  /// The options the bank was made with (a member's differ in the current's prior).
  const Options& options() const { return opt_; }

private:
  template <class M> Status feed(const M& m);
  // Replaces the one (uninitialised) member by the bank of copies of it.
  void spawn();
  // The posterior weights from the priors and the members' log-likelihoods, and the largest.
  void reweigh();
  // The mixture's mean x and the members' deviations from it, d_k = x_k - x.
  void mixture_mean(StateVector& x, std::array<StateVector, kMembers>& d) const;

  Options opt_;
  bool bank_;
  std::vector<Ekf> members_;
  std::vector<double> log_prior_, w_;
  std::size_t best_ = 0;
  TimeNs t_init_ = 0;
  bool seen_init_ = false;
};

} // namespace asvnav::filter
