#include "filter_support.h"

#include <algorithm>
#include <cmath>

#include "asvnav/core/error.h"
#include "asvnav/core/rotation.h"

namespace asvnav::app {

std::string config_used_header(const std::string& command, const std::string& recording,
                               const PipelineFiles& f) {
  return "# asvnav " + command + " on " + recording +
         "\n# vessel: " + (f.vessel.empty() ? "defaults" : f.vessel) +
         ", stim300: " + (f.stim300.empty() ? "defaults" : f.stim300) +
         ", gnss: " + (f.gnss.empty() ? "defaults" : f.gnss) + "\n";
}

std::vector<std::string> estimate_columns() {
  std::vector<std::string> cols = {"t_s"};
  const char* eta_names[6] = {"x_n_m", "y_n_m", "z_n_m", "phi_rad", "theta_rad", "psi_rad"};
  const char* nu_names[6] = {"u_m_per_s",   "v_m_per_s",   "w_m_per_s",
                             "p_rad_per_s", "q_rad_per_s", "r_rad_per_s"};
  for (auto n : eta_names)
    cols.push_back(n);
  for (auto n : nu_names)
    cols.push_back(n);
  for (auto n : eta_names)
    cols.push_back(std::string("sigma_") + n);
  for (auto n : nu_names)
    cols.push_back(std::string("sigma_") + n);
  for (auto n : {"mode", "time_since_fix_s", "nis_imu", "nis_inclinometer", "nis_gnss_position",
                 "nis_gnss_heading", "nis_gnss_velocity", "cf_phi_rad", "cf_theta_rad",
                 "cf_psi_rad", "heave_m"})
    cols.push_back(n);
  if (cols.size() != kRow || cols[kColCf] != "cf_phi_rad" || cols[kColHeave] != "heave_m")
    throw Error("asvnav filter: estimates.csv layout out of step with its columns");
  return cols;
}

Truth read_truth(const std::string& path) {
  // Strict: a missing column, a non-numeric or non-finite cell, or a time that does not
  // increase is a FileError naming the file and line (io::NumericTable), for the columns read:
  // the time and eta (a truth file has many more, which are counted but not parsed).
  static const std::vector<std::string> cols = {"t_s",     "x_n_m",     "y_n_m",  "z_n_m",
                                                "phi_rad", "theta_rad", "psi_rad"};
  Truth tr;
  tr.tab.emplace(io::NumericTable::read(path, cols));
  const std::vector<std::string>& names = tr.tab->names();
  for (std::size_t k = 0; k < cols.size(); ++k) {
    tr.tab->column(cols[k]); // throws FileError for a missing column
    tr.index[k] =
        static_cast<std::size_t>(std::find(names.begin(), names.end(), cols[k]) - names.begin());
  }
  io::check_time_column(*tr.tab, tr.col(0), 0.0);
  return tr;
}

// Truth eta at time t by linear interpolation (angles through wrap_angle); false outside. The
// rows j - 1, j that hold t are found from `hint`, the previous call's j, by stepping on (the
// epochs' times increase, so it is the same row or the next), or by binary search when t lies
// before it; either way j is the first row after t (the last row for t at the end).
bool truth_at(const Truth& tr, double t, Vector6d& out, std::size_t& hint) {
  const std::size_t n = tr.rows();
  if (n < 2)
    return false;
  const std::vector<double>& ts = tr.col(0);
  if (t < ts.front() || t > ts.back())
    return false;
  std::size_t j = hint;
  if (j < 1 || j >= n || ts[j - 1] > t)
    j = std::min<std::size_t>(
        static_cast<std::size_t>(std::upper_bound(ts.begin(), ts.end(), t) - ts.begin()), n - 1);
  else
    while (j + 1 < n && ts[j] <= t)
      ++j;
  hint = j;
  const std::size_t i = j - 1;
  const double a = (t - ts[i]) / std::max(1e-12, ts[j] - ts[i]);
  for (std::size_t k = 0; k < 6; ++k) {
    const double* c = tr.col(k + 1).data();
    const double d = k >= 3 ? core::wrap_angle(c[j] - c[i]) : c[j] - c[i];
    out(static_cast<int>(k)) = c[i] + a * d;
  }
  return true;
}

// Linear interpolation between order statistics (two partial sorts, not a full sort).
double percentile(std::vector<double> v, double p) {
  if (v.empty())
    return std::nan("");
  const double r = p * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(r));
  const auto at = v.begin() + static_cast<std::ptrdiff_t>(lo);
  std::nth_element(v.begin(), at, v.end());
  const double v_lo = *at;
  const double v_hi = lo + 1 < v.size() ? *std::min_element(at + 1, v.end()) : v_lo;
  return v_lo + (r - static_cast<double>(lo)) * (v_hi - v_lo);
}

double rmse(const std::vector<double>& v) {
  if (v.empty())
    return std::nan("");
  double s = 0.0;
  for (double x : v)
    s += x * x;
  return std::sqrt(s / static_cast<double>(v.size()));
}

} // namespace asvnav::app
