#pragma once
// The chi-square innovation gate of the estimators' updates.
#include <boost/math/distributions/chi_squared.hpp>

namespace asvnav::filter {

/// The gate on the NIS of an update of `dof` dimensions that a consistent filter passes with
/// probability p: the p-quantile of chi2(dof).
inline double chi2_gate(double dof, double p) {
  return boost::math::quantile(boost::math::chi_squared_distribution<double>(dof), p);
}

} // namespace asvnav::filter
