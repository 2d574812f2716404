// `asvnav verify-model`: thesis 5.2. The filter's discrete model (forward Euler, Ts = 5 ms, no
// Coriolis, small-angle restoring) against the continuous full model (RK4 at 2 kHz) from rest
// with u = (alpha = pi/4, f = 30 N). Writes continuous.csv, discrete.csv, summary.json with the
// largest deviation per group and a stability verdict, figures/*.png (like thesis fig. 5.1-5.3)
// drawn by python/plot_verify_model.py, report.md and config.used.yaml.
#include <unistd.h>

#include <Eigen/Eigenvalues>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "analysis_support.h"
#include "asvnav/core/rotation.h"
#include "asvnav/core/units.h"
#include "asvnav/io/output.h"
#include "asvnav/io/truth_csv.h"
#include "asvnav/io/vessel_config.h"
#include "asvnav/sim/truth.h"
#include "asvnav/vessel/actuation.h"
#include "asvnav/vessel/discrete_model.h"
#include "command.h"

namespace asvnav::app::verify_model_command {
namespace {

using namespace asvnav;

struct Options {
  std::string vessel;
  std::string out;
  double duration_s = 100.0;
  double thrust_N = 30.0;
  double alpha_rad = kPi / 4.0;
  bool figures = true;
};

/// Runs the figure script; returns an empty string on success, else the reason.
std::string draw_figures(const std::string& out) {
  const std::string py = "/usr/bin/python3";
  const std::string script = app::python_dir() + "/plot_verify_model.py";
  if (access(py.c_str(), X_OK) != 0)
    return py + " not found";
  if (access(script.c_str(), R_OK) != 0)
    return script + " not found";
  const std::string cmd = py + " '" + script + "' '" + out + "'";
  const int rc = std::system(cmd.c_str());
  if (rc != 0)
    return "figure script failed (exit status " + std::to_string(rc) + ")";
  return "";
}

// The largest deviations of the discrete model's trajectory d from the continuous one c, and
// the peaks of c, over the run.
struct Deviations {
  double dv[3] = {0, 0, 0}, dacc[2] = {0, 0}, dpos[3] = {0, 0, 0}, dpos_norm = 0.0;
  double peak_v[3] = {0, 0, 0}, peak_acc[2] = {0, 0};

  void add(const sim::TruthSample& c, const sim::TruthSample& d) {
    for (int i = 0; i < 3; ++i) {
      dv[i] = std::max(dv[i], std::abs(d.nu(i) - c.nu(i)));
      peak_v[i] = std::max(peak_v[i], std::abs(c.nu(i)));
      dpos[i] = std::max(dpos[i], std::abs(d.eta(i) - c.eta(i)));
    }
    dpos_norm = std::max(dpos_norm, (d.eta.head<3>() - c.eta.head<3>()).norm());
    for (int i = 0; i < 2; ++i) {
      dacc[i] = std::max(dacc[i], std::abs(d.nu_dot(3 + i) - c.nu_dot(3 + i)));
      peak_acc[i] = std::max(peak_acc[i], std::abs(c.nu_dot(3 + i)));
    }
  }

  void write(io::Json& j) const {
    j["max_dev_u_m_per_s"] = dv[0];
    j["max_dev_v_m_per_s"] = dv[1];
    j["max_dev_w_m_per_s"] = dv[2];
    j["max_dev_translational_velocity_m_per_s"] = std::max({dv[0], dv[1], dv[2]});
    j["peak_abs_u_m_per_s"] = peak_v[0];
    j["peak_abs_v_m_per_s"] = peak_v[1];
    j["max_dev_p_dot_rad_per_s2"] = dacc[0];
    j["max_dev_q_dot_rad_per_s2"] = dacc[1];
    j["max_dev_roll_pitch_acceleration_rad_per_s2"] = std::max(dacc[0], dacc[1]);
    j["peak_abs_p_dot_rad_per_s2"] = peak_acc[0];
    j["peak_abs_q_dot_rad_per_s2"] = peak_acc[1];
    j["max_dev_x_n_m"] = dpos[0];
    j["max_dev_y_n_m"] = dpos[1];
    j["max_dev_z_n_m"] = dpos[2];
    j["max_dev_position_m"] = dpos_norm;
  }
};

// report.md: the largest deviations and the stability verdict of summary.json `j`.
void write_report(const Options& o, const vessel::ThrusterInput& u, const io::Json& j,
                  const std::string& fig_note) {
  std::string r;
  r += "# verify-model: discrete filter model against the continuous model (thesis 5.2)\n\n";
  r += "Input u = (alpha = " + std::to_string(rad2deg(u.alpha_rad)) +
       " deg, f = " + std::to_string(u.f_N) + " N) from rest, " + std::to_string(o.duration_s) +
       " s. Discrete: forward Euler at Ts = 5 ms, no Coriolis, small-angle restoring "
       "(thesis eq. 5.1-5.11). Continuous: full 6-DOF model (thesis eq. 3.1), RK4 at 2 kHz.\n\n";
  r += "| group | largest deviation |\n|---|---|\n";
  r += "| translational velocities | " +
       std::to_string(j["max_dev_translational_velocity_m_per_s"].get<double>()) + " m/s |\n";
  r += "| roll and pitch accelerations | " +
       std::to_string(j["max_dev_roll_pitch_acceleration_rad_per_s2"].get<double>()) +
       " rad/s^2 |\n";
  r += "| positions | " + std::to_string(j["max_dev_position_m"].get<double>()) + " m |\n\n";
  r += std::string("Stability: ") + (j["stable"].get<bool>() ? "stable" : "UNSTABLE") +
       " (largest |eigenvalue| of the discrete Jacobian outside the x, y, psi integrators: " +
       std::to_string(j["discrete_spectral_radius_non_integrator"].get<double>()) + ").\n\n";
  if (fig_note.empty()) {
    r += "![translational velocities](figures/verify_translational_velocities.png)\n\n";
    r += "![roll and pitch accelerations](figures/verify_roll_pitch_accelerations.png)\n\n";
    r += "![positions](figures/verify_positions.png)\n";
  } else {
    r += "Figures not drawn: " + fig_note + ".\n";
  }
  io::write_text(o.out + "/report.md", r);
}

int run(const Options& o) {
  const vessel::VesselParams p =
      o.vessel.empty() ? vessel::falcon360t_defaults() : io::load_vessel_file(o.vessel);
  if (!(o.duration_s > 0.0))
    throw UsageError("--duration must be positive");
  io::make_dir(o.out);
  const auto t0 = std::chrono::steady_clock::now();

  sim::Scenario sc;
  sc.name = "verify-model";
  sc.duration_s = o.duration_s;
  sc.rate_hz = 2000.0;
  sc.rk4_rate_hz = sc.rate_hz; // the reference: one RK4 step per 2 kHz sample
  sim::InputSegment seg;
  seg.thrust_N = o.thrust_N;
  seg.thruster_angle_rad = o.alpha_rad;
  sc.inputs = {seg};

  const vessel::DiscreteModel disc(p);
  const double Ts = disc.Ts();
  const std::int64_t dec = sim::decimation(sc.rate_hz, 1.0 / Ts);
  const sim::InputCommand cmd = sim::input_at(p, sc, 0);
  const vessel::ThrusterInput u = cmd.u;

  sim::TruthSimulator cont(p, sc, sc.seed);
  io::TruthCsvWriter ccsv(o.out + "/continuous.csv"), dcsv(o.out + "/discrete.csv");
  vessel::ModelVector x = vessel::ModelVector::Zero();
  vessel::ModelVector xn;
  vessel::ModelJacobian F;

  Deviations dev;
  bool finite = true;
  double rho_max = 0.0, rho_non_int = 0.0;

  auto compare = [&](const sim::TruthSample& c) {
    sim::TruthSample d;
    d.t_ns = c.t_ns;
    d.eta = x.head<6>();
    d.nu = x.segment<6>(6);
    d.nu_dot = x.tail<6>();
    d.u = u;
    d.lever_rad = cmd.lever_rad;
    ccsv.write(c);
    dcsv.write(d);
    finite = finite && x.allFinite();
    dev.add(c, d);
  };

  compare(cont.current());
  std::int64_t k = 0;
  while (!cont.done()) {
    const sim::TruthSample& c = cont.step();
    if (cont.steps_done() % dec != 0)
      continue;
    disc.step_with_jacobian(x, u, xn, F);
    x = xn;
    ++k;
    compare(c);
    // Linearised stability along the trajectory (every second): modes other than the pure
    // integrators of x, y and psi must lie inside the unit circle.
    if (k % 200 == 0 || cont.done()) {
      Eigen::EigenSolver<vessel::ModelJacobian> es(F, false);
      for (int i = 0; i < vessel::kModelDim; ++i) {
        const std::complex<double> l = es.eigenvalues()(i);
        rho_max = std::max(rho_max, std::abs(l));
        if (std::abs(l - 1.0) > 1e-6)
          rho_non_int = std::max(rho_non_int, std::abs(l));
      }
    }
  }
  ccsv.close();
  dcsv.close();
  const bool stable = finite && rho_max <= 1.0 + 1e-9 && rho_non_int < 1.0;

  io::Json j;
  j["duration_s"] = o.duration_s;
  j["thrust_N"] = u.f_N;
  j["thruster_angle_rad"] = u.alpha_rad;
  j["discrete_Ts_s"] = Ts;
  j["continuous_rate_hz"] = sc.rate_hz;
  dev.write(j);
  j["discrete_spectral_radius"] = rho_max;
  j["discrete_spectral_radius_non_integrator"] = rho_non_int;
  j["discrete_finite"] = finite;
  j["stable"] = stable;
  j["stability_verdict"] = stable ? "stable" : "unstable";

  YAML::Node used;
  used["command"] = "verify-model";
  used["vessel_file"] = o.vessel.empty() ? std::string("(built-in falcon360t defaults)") : o.vessel;
  used["duration_s"] = io::yaml_number(o.duration_s);
  used["thrust_N"] = io::yaml_number(o.thrust_N);
  used["thruster_angle_deg"] = io::yaml_number(rad2deg(o.alpha_rad));
  used["discrete_Ts_s"] = io::yaml_number(Ts);
  used["continuous_rate_hz"] = io::yaml_number(sc.rate_hz);
  used["vessel"] = io::vessel_params_to_yaml(p);
  io::write_text(o.out + "/config.used.yaml", io::yaml_to_string(used));

  std::string fig_note;
  if (o.figures) {
    const std::string why = draw_figures(o.out);
    if (!why.empty()) {
      std::fprintf(stderr, "verify-model: figures not drawn: %s (CSV files are written)\n",
                   why.c_str());
      fig_note = why;
    }
  } else {
    fig_note = "disabled (--no-figures)";
  }
  j["figures"] = fig_note.empty() ? "drawn" : fig_note;
  j["wall_time_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  io::write_json(o.out + "/summary.json", j);

  write_report(o, u, j, fig_note);
  std::fprintf(stderr, "verify-model: %s; outputs in %s\n", stable ? "stable" : "UNSTABLE",
               o.out.c_str());
  return 0;
}

app::Registrar reg("verify-model",
                   "Compare the filter's discrete model with the continuous model (thesis 5.2)",
                   [](CLI::App& sub) {
                     auto o = std::make_shared<Options>();
                     sub.add_option("--vessel", o->vessel,
                                    "vessel YAML file (default: built-in Falcon 360T values)");
                     sub.add_option("--duration", o->duration_s,
                                    "simulated time [s] (default 100)");
                     sub.add_option("--out", o->out, "output folder")->required();
                     sub.add_flag("!--no-figures", o->figures, "do not run the figure script");
                     return [o] { return run(*o); };
                   });

} // namespace
} // namespace asvnav::app::verify_model_command
