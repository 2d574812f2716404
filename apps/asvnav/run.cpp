// `asvnav run --config FILE [--device NAME=URI]... [--output FORMAT=URI[@RATE]]... [--record DIR]
// [--duration S]`: the onboard system (docs/live.md). Reads the devices live, records every byte,
// runs the estimation pipeline and feeds survey software; one status line a second on stderr.
// SIGINT and SIGTERM close the recording and exit 0.
#include <atomic>
#include <csignal>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "asvnav/device/live_config.h"
#include "asvnav/device/live_system.h"
#include "command.h"

namespace asvnav::app::run_command {
namespace {

using namespace asvnav;

struct Options {
  std::string config;
  std::vector<std::string> devices; ///< NAME=URI
  std::vector<std::string> outputs; ///< FORMAT=URI[@RATE]
  std::string record;
  double duration_s = 0.0;
  bool stim300_init = false;
  std::string estimator; ///< empty: the live file's `estimator` key, else ekf
};

std::atomic<bool> g_stop{false};
void on_signal(int) {
  g_stop = true;
}

int run(const Options& o) {
  device::LiveOverrides ov;
  ov.devices = o.devices;
  ov.outputs = o.outputs;
  ov.record_dir = o.record;
  ov.estimator = o.estimator;
  ov.stim300_init = o.stim300_init;
  const device::LiveConfig c = device::load_live_config(o.config, ov, ASVNAV_VERSION);
  // The STIM300's own configuration, checked and set in service mode before reading it.
  if (c.stim300_init)
    std::fprintf(stderr, "asvnav run: %s\n", device::initialise_configured_stim300(c).c_str());

  const device::LiveOptions& lo = c.live;
  device::LiveSystem live(lo);
  g_stop = false;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  live.run([] { return g_stop.load(); }, o.duration_s,
           [&](const device::LiveStatus& s) {
             std::fprintf(stderr, "%s\n", device::status_line(s, lo.devices).c_str());
           });
  std::fprintf(stderr, "asvnav run: stopped after %llu epochs%s\n",
               static_cast<unsigned long long>(live.epochs()),
               lo.record_dir.empty() ? "" : (", recording in " + lo.record_dir).c_str());
  return 0;
}

app::Registrar reg("run", "Run the onboard system: live devices -> estimation -> survey outputs",
                   [](CLI::App& sub) {
                     auto o = std::make_shared<Options>();
                     sub.add_option("--config", o->config, "live configuration YAML")->required();
                     sub.add_option("--device", o->devices,
                                    "NAME=URI (stim300, gnss, encoders); overrides the config");
                     sub.add_option("--output", o->outputs,
                                    "FORMAT=URI[@RATE_HZ] (nmea, tss1, em3000, jsonl); adds");
                     sub.add_option("--record", o->record, "record every input byte here");
                     sub.add_option("--estimator", o->estimator,
                                    "navigation estimator: ins (default) or ekf");
                     sub.add_option("--duration", o->duration_s, "stop after S seconds")
                         ->check(CLI::NonNegativeNumber);
                     sub.add_flag("--stim300-init", o->stim300_init,
                                  "check and set the STIM300's configuration in service mode "
                                  "first (config key stim300_init)");
                     return [o] { return run(*o); };
                   });

} // namespace
} // namespace asvnav::app::run_command
