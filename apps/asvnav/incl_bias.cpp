// `asvnav incl-bias RECORDING`: roll and pitch misalignment bias of the STIM300 inclinometer
// from a recording on a level surface (thesis app. F, eq. F.1-F.2), with standard errors by
// batch means (the inclinometer noise is coloured, thesis app. E). Output in the
// config/sensors/stim300.yaml format (model.incl_roll_bias_deg, model.incl_pitch_bias_deg).
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <sstream>

#include "allan_channels.h"
#include "analysis_support.h"
#include "asvnav/analysis/correlated_mean.h"
#include "asvnav/core/error.h"
#include "asvnav/io/output.h"
#include "asvnav/sensors/imu_compensation.h"
#include "command.h"

namespace asvnav::app::incl_bias_command {
namespace {

struct InclArgs {
  std::string input, out;
  double skip_s = 0.0;
  std::size_t batches = 30;
};

int run(const InclArgs& a) {
  auto rec = open_recording_channels(a.input, std::nullopt);
  const auto fx = rec->load(6), fy = rec->load(7), fz = rec->load(8);
  const auto skip = static_cast<std::size_t>(a.skip_s / rec->tau0_s());
  if (skip >= fx.size())
    throw UsageError("--skip removes every sample of the recording");
  std::vector<double> roll, pitch;
  for (std::size_t i = skip; i < fx.size(); ++i) {
    const Vector3d f(fx[i], fy[i], fz[i]);
    roll.push_back(sensors::roll_from_specific_force(f));
    pitch.push_back(sensors::pitch_from_specific_force(f));
  }
  const auto r = analysis::correlated_mean(roll, a.batches);
  const auto p = analysis::correlated_mean(pitch, a.batches);
  const double k = 180.0 / std::numbers::pi;
  io::make_dir(a.out);
  io::Json s;
  s["command"] = "incl-bias";
  s["input"] = a.input;
  s["n"] = roll.size();
  s["skipped_s"] = a.skip_s;
  auto js = [&](const analysis::CorrelatedMean& m) {
    return io::Json{{"bias_deg", m.mean * k},
                    {"stderr_deg", m.stderr * k},
                    {"stderr_iid_deg", m.stderr_iid * k},
                    {"n_eff", m.n_eff},
                    {"batches", m.batches},
                    {"batch_size", m.batch_size}};
  };
  s["roll"] = js(r);
  s["pitch"] = js(p);
  s["recording"] = rec->report();
  io::write_json(a.out + "/summary.json", s);
  std::ostringstream y;
  y << "# asvnav incl-bias " << a.input << " (thesis app. F)\nmodel:\n"
    << "  incl_roll_bias_deg: " << num(r.mean * k) << "  # stderr " << num(r.stderr * k)
    << " (batch means)\n"
    << "  incl_pitch_bias_deg: " << num(p.mean * k) << "  # stderr " << num(p.stderr * k)
    << " (batch means)\n";
  io::write_text(a.out + "/stim300.yaml", y.str());
  write_config_used(a.out, "incl-bias",
                    {{"input", a.input, true},
                     {"skip_s", num(a.skip_s)},
                     {"batches", std::to_string(a.batches)}});
  std::printf("roll bias %.4f +- %.4f deg, pitch bias %.4f +- %.4f deg\n", r.mean * k, r.stderr * k,
              p.mean * k, p.stderr * k);
  return 0;
}

Registrar
    reg("incl-bias", "Inclinometer roll/pitch bias on a level surface (thesis app. F)",
        [](CLI::App& sub) {
          auto a = std::make_shared<InclArgs>();
          sub.add_option("recording", a->input, "Recording folder with stim300.bin")->required();
          sub.add_option("--out", a->out, "Output folder")->required();
          sub.add_option("--skip", a->skip_s, "Drop the first S seconds (settling)");
          sub.add_option("--batches", a->batches, "Number of batch means")->capture_default_str();
          return [a] { return run(*a); };
        });

} // namespace
} // namespace asvnav::app::incl_bias_command
