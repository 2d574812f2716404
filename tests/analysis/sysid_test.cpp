// Decay-test identification (thesis app. B) on single-axis decays of the project's own truth
// simulator (sim/truth.h, full 6-DOF model): the configured coefficients within 2 %, and with
// seeded sensor noise the reported standard errors against the scatter over seeds.
#include "asvnav/analysis/sysid.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <utility>
#include <vector>

#include "asvnav/core/error.h"
#include "asvnav/core/random.h"
#include "asvnav/core/units.h"
#include "asvnav/sim/truth.h"
#include "asvnav/vessel/params.h"

using namespace asvnav;
using namespace asvnav::analysis;

namespace {

struct Series {
  std::vector<double> t, y;
};

// A calm, unforced decay from the initial state; `pick` selects the observed quantity.
template <class Pick>
Series decay(const Vector6d& eta0, const Vector6d& nu0, double duration_s, Pick pick) {
  const auto p = vessel::falcon360t_defaults();
  sim::Scenario s;
  s.name = "decay";
  s.duration_s = duration_s;
  s.rate_hz = 2000.0;
  s.eta0 = eta0;
  s.nu0 = nu0;
  s.waves.components = 0; // calm
  const auto samples = sim::simulate(p, s, 1, 100.0);
  Series out;
  for (const auto& x : samples) {
    out.t.push_back(static_cast<double>(x.t_ns) * 1e-9);
    out.y.push_back(pick(x));
  }
  return out;
}

double coef(const std::vector<Coefficient>& cs, const std::string& key, double* se = nullptr) {
  for (const auto& c : cs)
    if (c.key == key) {
      if (se)
        *se = c.stderr_;
      return c.value;
    }
  ADD_FAILURE() << "no " << key;
  return NAN;
}

} // namespace

TEST(Sysid, GradientsMatchCentralDifferences) {
  core::RandomStream rs(12);
  for (auto m : {DecayModel::kSurge, DecayModel::kExponential, DecayModel::kOscillator}) {
    for (int trial = 0; trial < 20; ++trial) {
      Eigen::VectorXd p;
      if (m == DecayModel::kSurge) {
        p = Eigen::Vector3d(rs.uniform(-3, 3), rs.uniform(0.05, 0.5), rs.uniform(0.0, 0.05));
      } else if (m == DecayModel::kExponential) {
        p = Eigen::Vector2d(rs.uniform(-1, 1), rs.uniform(0.05, 1.0));
      } else {
        p.resize(5);
        p << rs.uniform(0.01, 0.1), rs.uniform(0.1, 2), rs.uniform(1, 8), rs.uniform(-3, 3),
            rs.uniform(-0.01, 0.01);
      }
      const double t = rs.uniform(0.0, 10.0);
      const Eigen::VectorXd g = decay_model_gradient(m, p, t);
      for (Eigen::Index k = 0; k < p.size(); ++k) {
        const double h = 1e-6 * std::max(1.0, std::fabs(p[k]));
        Eigen::VectorXd a = p, b = p;
        a[k] += h;
        b[k] -= h;
        const double num = (decay_model(m, a, t) - decay_model(m, b, t)) / (2 * h);
        EXPECT_NEAR(g[k], num, 1e-6 * std::max(1.0, std::fabs(num))) << int(m) << " " << k;
      }
    }
  }
}

TEST(Sysid, RollAndPitchDecaysRecoverTheirCoefficients) {
  const auto p = vessel::falcon360t_defaults();
  Vector6d eta0 = Vector6d::Zero();
  eta0[3] = 2.0 * kDegToRad; // small amplitude: restoring and damping stay in their linear range
  const auto roll =
      decay(eta0, Vector6d::Zero(), 8.0, [](const sim::TruthSample& x) { return x.eta[3]; });
  const auto fr = fit_decay(DecayModel::kOscillator, roll.t, roll.y);
  const auto cr = coefficients_for_axis("roll", fr);
  EXPECT_NEAR(coef(cr, "d_phi_per_s"), p.d_phi_per_s, 0.02 * p.d_phi_per_s);
  EXPECT_NEAR(coef(cr, "B_phi_per_s2"), p.B_phi_per_s2, 0.02 * p.B_phi_per_s2);

  eta0 = Vector6d::Zero();
  eta0[4] = 1.0 * kDegToRad;
  const auto pitch =
      decay(eta0, Vector6d::Zero(), 8.0, [](const sim::TruthSample& x) { return x.eta[4]; });
  const auto cp =
      coefficients_for_axis("pitch", fit_decay(DecayModel::kOscillator, pitch.t, pitch.y));
  EXPECT_NEAR(coef(cp, "d_theta_per_s"), p.d_theta_per_s, 0.02 * p.d_theta_per_s);
  EXPECT_NEAR(coef(cp, "B_theta_per_s2"), p.B_theta_per_s2, 0.02 * p.B_theta_per_s2);
}

TEST(Sysid, SwayYawAndSurgeDecaysRecoverTheirCoefficients) {
  const auto p = vessel::falcon360t_defaults();
  Vector6d nu0 = Vector6d::Zero();
  nu0[1] = 0.3;
  const auto sway =
      decay(Vector6d::Zero(), nu0, 15.0, [](const sim::TruthSample& x) { return x.nu[1]; });
  const auto cs =
      coefficients_for_axis("sway", fit_decay(DecayModel::kExponential, sway.t, sway.y));
  EXPECT_NEAR(coef(cs, "d_y_per_s"), p.d_y_per_s, 0.02 * p.d_y_per_s);

  nu0 = Vector6d::Zero();
  nu0[5] = 0.1;
  const auto yaw =
      decay(Vector6d::Zero(), nu0, 15.0, [](const sim::TruthSample& x) { return x.nu[5]; });
  const auto cy = coefficients_for_axis("yaw", fit_decay(DecayModel::kExponential, yaw.t, yaw.y));
  EXPECT_NEAR(coef(cy, "d_psi_per_s"), p.d_psi_per_s, 0.02 * p.d_psi_per_s);

  nu0 = Vector6d::Zero();
  nu0[0] = 3.0;
  const auto surge =
      decay(Vector6d::Zero(), nu0, 30.0, [](const sim::TruthSample& x) { return x.nu[0]; });
  const auto cu = coefficients_for_axis("surge", fit_decay(DecayModel::kSurge, surge.t, surge.y));
  EXPECT_NEAR(coef(cu, "d_x_per_s"), p.d_x_per_s, 0.02 * p.d_x_per_s);
  EXPECT_NEAR(coef(cu, "d_x_nl_per_m"), p.d_x_nl_per_m, 0.02 * p.d_x_nl_per_m);
}

// The reported standard errors against the scatter over seeds: for each coefficient, the sum
// over kSeeds noise draws of z^2 = ((estimate - truth) / reported stderr)^2 is chi-square with
// kSeeds degrees of freedom when the errors are unbiased and the stderr right; the test takes
// its two-sided 0.998 interval (Wilson-Hilferty quantiles), so an understated or an
// overstated stderr fails.
TEST(Sysid, WithSensorNoiseTheReportedStandardErrorsMatchTheScatterOverSeeds) {
  const auto p = vessel::falcon360t_defaults();
  Vector6d eta0 = Vector6d::Zero();
  eta0[3] = 3.0 * kDegToRad;
  const auto roll =
      decay(eta0, Vector6d::Zero(), 8.0, [](const sim::TruthSample& x) { return x.eta[3]; });
  Vector6d nu0 = Vector6d::Zero();
  nu0[5] = 0.2;
  const auto yaw =
      decay(Vector6d::Zero(), nu0, 15.0, [](const sim::TruthSample& x) { return x.nu[5]; });
  nu0 = Vector6d::Zero();
  nu0[0] = 3.0;
  const auto surge =
      decay(Vector6d::Zero(), nu0, 30.0, [](const sim::TruthSample& x) { return x.nu[0]; });
  struct Case {
    const char* axis;
    DecayModel model;
    const Series* clean;
    double sigma; // noise of the observed quantity
    std::vector<std::pair<const char*, double>> truth;
  };
  const std::vector<Case> cases = {
      {"roll",
       DecayModel::kOscillator,
       &roll,
       0.05 * kDegToRad, // integrated-gyro-like angle
       {{"d_phi_per_s", p.d_phi_per_s}, {"B_phi_per_s2", p.B_phi_per_s2}}},
      {"yaw",
       DecayModel::kExponential,
       &yaw,
       0.002, // gyro noise after 100 Hz averaging
       {{"d_psi_per_s", p.d_psi_per_s}}},
      {"surge",
       DecayModel::kSurge,
       &surge,
       0.01, // GNSS velocity noise
       {{"d_x_per_s", p.d_x_per_s}, {"d_x_nl_per_m", p.d_x_nl_per_m}}},
  };
  constexpr int kSeeds = 12;
  const auto chi2_quantile = [](double k, double z) {
    const double a = 2.0 / (9.0 * k);
    return k * std::pow(1.0 - a + z * std::sqrt(a), 3.0);
  };
  const double lo = chi2_quantile(kSeeds, -3.0902), hi = chi2_quantile(kSeeds, 3.0902);
  for (const Case& c : cases) {
    std::vector<double> z2(c.truth.size(), 0.0);
    for (int k = 0; k < kSeeds; ++k) {
      core::RandomStream rs(2026, static_cast<std::uint64_t>(k));
      Series s = *c.clean;
      for (auto& v : s.y)
        v += c.sigma * rs.normal();
      const auto cs = coefficients_for_axis(c.axis, fit_decay(c.model, s.t, s.y));
      for (std::size_t i = 0; i < c.truth.size(); ++i) {
        double se = 0.0;
        const double v = coef(cs, c.truth[i].first, &se);
        ASSERT_GT(se, 0.0) << c.truth[i].first;
        z2[i] += std::pow((v - c.truth[i].second) / se, 2);
      }
    }
    for (std::size_t i = 0; i < c.truth.size(); ++i) {
      EXPECT_GT(z2[i], lo) << c.truth[i].first;
      EXPECT_LT(z2[i], hi) << c.truth[i].first;
    }
  }
}

TEST(Sysid, BadInput) {
  std::vector<double> t = {0, 1, 2}, y = {1, 0.5, 0.25};
  EXPECT_THROW(fit_decay(DecayModel::kExponential, t, y), UsageError); // < 6 samples
  std::vector<double> t2 = {0, 1, 2, 3, 2.5, 5, 6}, y2(7, 1.0);
  EXPECT_THROW(fit_decay(DecayModel::kExponential, t2, y2), UsageError); // time backwards
  std::vector<double> t3 = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9}, y3(10, 0.0);
  EXPECT_THROW(fit_decay(DecayModel::kExponential, t3, y3), DomainError); // nothing decays
  std::vector<double> t4(20), y4(20);
  for (int i = 0; i < 20; ++i) {
    t4[i] = i;
    y4[i] = 1.0 - 0.05 * i;
  }
  EXPECT_THROW(fit_decay(DecayModel::kOscillator, t4, y4), DomainError); // no oscillation
  EXPECT_THROW(model_for_axis("twist"), UsageError);
}
