#pragma once
// Total horizontal uncertainty (THU) of a multibeam sounding from the navigation errors
// (thesis eq. 1.1-1.3) and the IHO S-44 Edition 6.0 order a THU meets.
#include <string>
#include <vector>

#include "asvnav/core/units.h"

namespace asvnav::eval {

/// Survey geometry of thesis eq. 1.1-1.3: water depth and the total swath angle of the echo
/// sounder. The outer beam points swath/2 off the vertical.
struct SurveyGeometry {
  double depth_m = 24.0;                 ///< Limfjord maximum (thesis 1.4)
  double swath_angle_rad = deg2rad(120); ///< total swath angle S_w (assumed: DESIGN.md)
};

/// The terms of eq. 1.3 [m].
struct ThuTerms {
  double roll_m = 0.0;     ///< H^phi of eq. 1.1
  double pitch_m = 0.0;    ///< H^theta of eq. 1.1
  double heading_m = 0.0;  ///< H^psi of eq. 1.2
  double position_m = 0.0; ///< sqrt(x_err^2 + y_err^2)
  double total_m = 0.0;    ///< eq. 1.3
};

/// Shift of the outer-beam footprint caused by a tilt error `alpha_rad` (roll or pitch), thesis
/// eq. 1.1: d tan(S_w/2 + |alpha|) - d tan(S_w/2) [m]. The sign is taken as the worse one
/// (towards the horizon), so the value is the upper bound of the thesis. Throws DomainError if
/// S_w/2 + |alpha| reaches 90 deg.
double thu_tilt_term(const SurveyGeometry& g, double alpha_rad);

/// Displacement of the outer-beam footprint p (at horizontal range d tan(S_w/2) from the
/// vessel) by a heading error `beta_rad`, thesis eq. 1.2: 2 |p| tan(|beta|/2) [m].
double thu_heading_term(const SurveyGeometry& g, double beta_rad);

/// Thesis eq. 1.3 from the roll, pitch and heading errors [rad] and the horizontal position
/// error [m] (all magnitudes at the same confidence level, e.g. their 95th percentiles):
/// THU = sqrt(H_phi^2 + H_theta^2) + H_psi + e_h.
ThuTerms thu(const SurveyGeometry& g, double roll_err_rad, double pitch_err_rad,
             double heading_err_rad, double horizontal_err_m);

/// Radius R with P(|e| <= R) = p for a zero-mean 2-D Gaussian e with covariance
/// [[var_x, cov_xy], [cov_xy, var_y]] (the horizontal position error) [m]. Exact (numerical
/// integration over the ellipse, root found to 1e-12 relative).
double horizontal_radius_quantile(double var_x, double var_y, double cov_xy, double p);

/// Two-sided Gaussian quantile z with P(|e| <= z sigma) = p.
double two_sided_normal_quantile(double p);

/// THU at confidence p from a filter covariance (per epoch): the roll, pitch and heading
/// errors at their two-sided Gaussian p-quantile, the horizontal error at its radial
/// p-quantile, then eq. 1.3.
ThuTerms thu_from_covariance(const SurveyGeometry& g, double var_roll, double var_pitch,
                             double var_heading, double var_x, double var_y, double cov_xy,
                             double p);

/// One IHO S-44 (Edition 6.0, 2020, table 1) order: maximum THU at 95 % = a + b * depth.
struct IhoOrder {
  std::string name;
  double a_m;
  double b; ///< fraction of depth
  double limit_m(double depth_m) const { return a_m + b * depth_m; }
};

/// Exclusive 1 m, Special 2 m, 1a and 1b 5 m + 5 % of depth, 2: 20 m + 10 % of depth;
/// strictest first.
const std::vector<IhoOrder>& iho_s44_orders();

/// The strictest S-44 order whose THU limit at `depth_m` the 95 % THU meets ("Exclusive",
/// "Special", "1a/1b" (they share their THU limit), "2"), or "none".
std::string iho_best_order(double thu95_m, double depth_m);

} // namespace asvnav::eval
