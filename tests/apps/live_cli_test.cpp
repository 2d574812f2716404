// The onboard system end to end: `asvnav emulate` plays a simulated vessel's bytes into
// pseudo-terminals, `asvnav run` reads them as serial ports, records them and sends its outputs
// over loopback UDP, where this test decodes them and compares with the emulator's truth.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "asvnav/core/rotation.h"
#include "asvnav/core/units.h"
#include "asvnav/geo/local_ned.h"
#include "asvnav/protocol/nmea.h"
#include "cli_util.h"

// Its own namespace: the CLI tests are compiled as unity files (tests/CMakeLists.txt).
namespace live_cli_test {

using namespace asvnav;
using namespace asvnav::testing;
namespace fs = std::filesystem;

namespace {

// A loopback UDP socket on a free port.
struct UdpReceiver {
  int fd = -1;
  int port = 0;
  UdpReceiver() {
    fd = socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a);
    socklen_t n = sizeof a;
    getsockname(fd, reinterpret_cast<sockaddr*>(&a), &n);
    port = ntohs(a.sin_port);
    const int big = 1 << 22;
    setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &big, sizeof big);
  }
  ~UdpReceiver() { close(fd); }
  // Appends every datagram waiting.
  void drain(std::string& into) {
    char b[65536];
    for (;;) {
      const ssize_t n = recv(fd, b, sizeof b, 0);
      if (n <= 0)
        return;
      into.append(b, static_cast<std::size_t>(n));
    }
  }
};

pid_t spawn(const std::vector<std::string>& args, const std::string& log) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> argv;
    for (const std::string& a : args)
      argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    FILE* f = std::freopen(log.c_str(), "w", stderr);
    (void)f;
    execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

// Waits at most timeout_s for the process; its exit status, or -1 (then it is killed).
int wait_for(pid_t pid, double timeout_s) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  int st = 0;
  while (std::chrono::steady_clock::now() < end) {
    if (waitpid(pid, &st, WNOHANG) == pid)
      return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  kill(pid, SIGKILL);
  waitpid(pid, &st, 0);
  return -1;
}

// What the receivers get while the process runs, appended to their strings, for at most
// timeout_s; the process's exit status, or -1 (then it is killed).
int receive_until_exit(pid_t pid, double timeout_s,
                       const std::vector<std::pair<UdpReceiver*, std::string*>>& rx) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  int rc = -2;
  while (rc == -2 && std::chrono::steady_clock::now() < end) {
    std::vector<pollfd> p;
    for (const auto& [r, into] : rx)
      p.push_back({r->fd, POLLIN, 0});
    poll(p.data(), p.size(), 100);
    for (const auto& [r, into] : rx)
      r->drain(*into);
    int st = 0;
    if (waitpid(pid, &st, WNOHANG) == pid)
      rc = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  }
  if (rc == -2)
    rc = wait_for(pid, 0.0);
  for (const auto& [r, into] : rx)
    r->drain(*into);
  return rc;
}

bool wait_for_path(const std::string& p, double timeout_s) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < end) {
    if (fs::exists(p))
      return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

std::vector<std::string> lines(const std::string& s) {
  std::vector<std::string> out;
  std::size_t a = 0;
  while (a < s.size()) {
    const std::size_t e = s.find('\n', a);
    if (e == std::string::npos)
      break;
    out.push_back(s.substr(a, e - a));
    a = e + 1;
  }
  return out;
}

struct TruthRow {
  double t, x, y, phi, theta, psi;
};

std::vector<TruthRow> read_truth(const std::string& path) {
  const Csv c = read_csv(path);
  std::map<std::string, std::size_t> col;
  for (std::size_t i = 0; i < c.header.size(); ++i)
    col[c.header[i]] = i;
  std::vector<TruthRow> t;
  for (const auto& r : c.rows)
    t.push_back({std::stod(r[col["t_s"]]), std::stod(r[col["x_n_m"]]), std::stod(r[col["y_n_m"]]),
                 std::stod(r[col["phi_rad"]]), std::stod(r[col["theta_rad"]]),
                 std::stod(r[col["psi_rad"]])});
  return t;
}

// Linear interpolation of the truth at t (false outside).
bool truth_at(const std::vector<TruthRow>& tr, double t, TruthRow& out) {
  if (tr.size() < 2 || t < tr.front().t || t > tr.back().t)
    return false;
  std::size_t j = 1;
  while (j + 1 < tr.size() && tr[j].t < t)
    ++j;
  const TruthRow &a = tr[j - 1], &b = tr[j];
  const double w = (t - a.t) / (b.t - a.t);
  out = {t,
         a.x + w * (b.x - a.x),
         a.y + w * (b.y - a.y),
         a.phi + w * (b.phi - a.phi),
         a.theta + w * (b.theta - a.theta),
         a.psi + w * core::wrap_angle(b.psi - a.psi)};
  return true;
}

} // namespace

TEST(LiveCli, EmulatedVesselThroughPseudoTerminalsToSurveyOutputs) {
  const std::string d = tmpdir("live");
  UdpReceiver jsonl, nmea;
  const pid_t emu =
      spawn({ASVNAV_BIN, "emulate", "--scenario", source("config/scenarios/reference-calm.yaml"),
             "--duration", "32", "--device", "stim300=pty:" + d + "/stim", "--device",
             "gnss=pty:" + d + "/gnss", "--out", d + "/emu"},
            d + "/emulate.log");
  ASSERT_TRUE(wait_for_path(d + "/stim", 5.0) && wait_for_path(d + "/gnss", 5.0))
      << read_file(d + "/emulate.log");
  const pid_t live = spawn({ASVNAV_BIN, "run", "--config", source("config/live/falcon360t.yaml"),
                            "--device", "stim300=serial:" + d + "/stim?baud=921600", "--device",
                            "gnss=serial:" + d + "/gnss?baud=115200", "--output",
                            "jsonl=udp://127.0.0.1:" + std::to_string(jsonl.port) + "@10",
                            "--output", "nmea=udp://127.0.0.1:" + std::to_string(nmea.port) + "@5",
                            "--record", d + "/rec", "--duration", "30", "--stim300-init"},
                           d + "/run.log");
  std::string js, nm;
  const int rc_live = receive_until_exit(live, 60.0, {{&jsonl, &js}, {&nmea, &nm}});
  EXPECT_EQ(wait_for(emu, 20.0), 0) << read_file(d + "/emulate.log");
  const std::string run_log = read_file(d + "/run.log");
  ASSERT_EQ(rc_live, 0) << run_log;
  // One status line a second.
  EXPECT_GE(lines(run_log).size(), 25u) << run_log;
  EXPECT_NE(run_log.find("navigating"), std::string::npos) << run_log;
  // The STIM300 was initialised in service mode: the emulated device's listing was read (it
  // already had the sensor file's settings) and it answered SERVICEMODE, i and x.
  EXPECT_NE(run_log.find("STIM300 EMULATED, firmware ASVNAV EMULATOR: datagram 0x93, 2000 Hz"),
            std::string::npos)
      << run_log;
  EXPECT_NE(run_log.find("nothing to change"), std::string::npos) << run_log;
  EXPECT_EQ(load_json(d + "/emu/summary.json")["stim300_service_answers"].get<int>(), 3);

  // The JSON lines against the truth, after convergence (from 18 s on): position within
  // 0.1 m, roll and pitch within 0.05 deg, heading within 0.15 deg (issue 24, section 9).
  const std::vector<TruthRow> truth = read_truth(d + "/emu/truth.csv");
  const auto emu_summary = load_json(d + "/emu/summary.json");
  const geo::LocalNed origin(geo::GeodeticPoint{emu_summary["origin_lat_deg"].get<double>(),
                                                emu_summary["origin_lon_deg"].get<double>(),
                                                emu_summary["origin_h_ellipsoid_m"].get<double>()});
  const double start_utc = 1780308000.0; // the GNSS emulator's default start_utc (mb-two.yaml)
  std::size_t checked = 0;
  double worst_pos = 0, worst_rp = 0, worst_head = 0;
  const std::vector<std::string> jl = lines(js);
  ASSERT_GT(jl.size(), 200u) << js.substr(0, 500);
  for (const std::string& l : jl) {
    const auto j = nlohmann::json::parse(l);
    if (j["utc_unix_s"].is_null() || j["lat_deg"].is_null() || j["mode"].get<int>() != 1)
      continue;
    const double t = j["utc_unix_s"].get<double>() - start_utc;
    TruthRow tr;
    if (t < 18.0 || !truth_at(truth, t, tr))
      continue;
    const Vector3d p = origin.to_ned(geo::GeodeticPoint{
        j["lat_deg"].get<double>(), j["lon_deg"].get<double>(), j["h_m"].get<double>()});
    worst_pos = std::max(worst_pos, std::hypot(p(0) - tr.x, p(1) - tr.y));
    worst_rp = std::max({worst_rp, std::abs(j["roll_deg"].get<double>() - rad2deg(tr.phi)),
                         std::abs(j["pitch_deg"].get<double>() - rad2deg(tr.theta))});
    worst_head = std::max(
        worst_head,
        rad2deg(std::abs(core::wrap_angle(deg2rad(j["heading_deg"].get<double>()) - tr.psi))));
    ++checked;
  }
  EXPECT_GT(checked, 100u);
  EXPECT_LT(worst_pos, 0.1);
  EXPECT_LT(worst_rp, 0.05);
  EXPECT_LT(worst_head, 0.15);

  // The NMEA stream: every sentence has a good checksum and parses; GGA, HDT, VTG, ZDA, GST.
  std::map<std::string, int> seen;
  for (std::string l : lines(nm)) {
    if (!l.empty() && l.back() == '\r')
      l.pop_back();
    protocol::NmeaSentence s;
    ASSERT_EQ(protocol::parse_nmea(l, s), protocol::NmeaError::Ok) << l;
    ++seen[std::string(protocol::sentence_name(s))];
  }
  for (const char* k : {"GGA", "HDT", "VTG", "ZDA", "GST", "PASHR"})
    EXPECT_GT(seen[k], 100) << k;
  // gpsd's packet layer (gpsdecode, Debian gpsd-clients, from scripts/install-deps) takes every
  // sentence: it passes each NMEA packet it accepts to its output and warns of a bad checksum.
  ASSERT_TRUE(fs::exists("/usr/bin/gpsdecode")) << "gpsd-clients missing: scripts/install-deps";
  // A known sentence at the end: gpsdecode reads ahead and holds a stream's last packet.
  const std::string tail = "$INHDT,0.075,T*27\r\n";
  write(d + "/out.nmea", nm + tail);
  ASSERT_EQ(std::system(("/usr/bin/gpsdecode -D 4 <'" + d + "/out.nmea' >'" + d + "/gpsd.out' 2>'" +
                         d + "/gpsd.err'")
                            .c_str()),
            0);
  EXPECT_EQ(read_file(d + "/gpsd.err").find("bad checksum"), std::string::npos);
  // Its output: the packets, and a JSON report of what it decoded (ATT for each HDT).
  std::string packets;
  int att = 0;
  for (const std::string& l : lines(read_file(d + "/gpsd.out"))) {
    if (!l.empty() && l.front() == '{')
      att += l.find("\"class\":\"ATT\"") != std::string::npos ? 1 : 0;
    else
      packets += l + "\n";
  }
  EXPECT_EQ(packets, nm + tail);
  EXPECT_EQ(att, seen["HDT"] + 1);

  // The recording replays to the same estimates (the same pipeline, the same event order): the
  // attitude and the heave of every JSON line equal the replay's at the same host time, to the
  // 5 and 4 decimals of the JSON line. So the live heave is the one `asvnav filter` computes, whose
  // real-time target FilterCli.HeaveMeetsTheRealTimeTargetInWaves checks once settled (145 s,
  // longer than this test).
  // The live configuration's files (config/live/falcon360t.yaml), for the same options.
  ASSERT_EQ(run("filter --recording " + d + "/rec --out " + d + "/replay --vessel " +
                source("config/vessels/falcon360t.yaml") + " --stim300 " +
                source("config/sensors/stim300.yaml") + " --gnss " +
                source("config/sensors/mb-two.yaml") + " --config " +
                source("config/filter/default.yaml"))
                .rc,
            0);
  const Csv est = read_csv(d + "/replay/estimates.csv");
  std::map<double, std::vector<std::string>> by_t;
  std::size_t it = 0, iphi = 0, iheave = 0;
  for (std::size_t i = 0; i < est.header.size(); ++i) {
    if (est.header[i] == "t_s")
      it = i;
    if (est.header[i] == "phi_rad")
      iphi = i;
    if (est.header[i] == "heave_m")
      iheave = i;
  }
  ASSERT_GT(iheave, 0u);
  for (const auto& r : est.rows)
    by_t[std::stod(r[it])] = r;
  std::size_t same = 0;
  for (const std::string& l : jl) {
    const auto j = nlohmann::json::parse(l);
    // The same epoch: estimates.csv has 9 significant digits (0.1 ms at these host times), the
    // epochs are 5 ms apart.
    const double t = j["t_host_s"].get<double>();
    const auto f = by_t.lower_bound(t - 2e-4);
    if (f == by_t.end() || std::abs(f->first - t) > 2e-4)
      continue;
    EXPECT_NEAR(j["roll_deg"].get<double>(), rad2deg(std::stod(f->second[iphi])), 6e-6) << l;
    EXPECT_NEAR(j["heave_m"].get<double>(), std::stod(f->second[iheave]), 6e-5) << l;
    ++same;
  }
  EXPECT_GT(same, jl.size() * 9 / 10);
}

// Unplug and replug, garbage and receiver faults (issue 24, section 8): the emulator removes the
// GNSS receiver's pty for 5 s and the STIM300's for 1 s. `asvnav run` carries on: dead reckoning
// while the GNSS is gone, the IMU gap bridged, each device reopened within 1 s of its return
// (retried every 0.5 s) and the filter aided again by then; the status lines count the reconnects.
TEST(LiveCli, UnpluggedDevicesAreReopenedAndTheFilterCarriesOn) {
  const std::string d = tmpdir("live_unplug");
  UdpReceiver jsonl;
  const pid_t emu = spawn({ASVNAV_BIN,     "emulate",
                           "--scenario",   source("config/scenarios/reference-calm.yaml"),
                           "--duration",   "24",
                           "--device",     "stim300=pty:" + d + "/stim",
                           "--device",     "gnss=pty:" + d + "/gnss",
                           "--unplug",     "gnss@10+5",
                           "--unplug",     "stim300@18+1",
                           "--garbage",    "stim300@1e-5",
                           "--garbage",    "gnss@1e-3",
                           "--gnss-fault", "position@6",
                           "--gnss-fault", "heading@7",
                           "--gnss-fault", "time@8",
                           "--out",        d + "/emu"},
                          d + "/emulate.log");
  ASSERT_TRUE(wait_for_path(d + "/stim", 5.0) && wait_for_path(d + "/gnss", 5.0));
  const pid_t live =
      spawn({ASVNAV_BIN, "run", "--config", source("config/live/falcon360t.yaml"), "--device",
             "stim300=serial:" + d + "/stim?baud=921600", "--device",
             "gnss=serial:" + d + "/gnss?baud=115200", "--output",
             "jsonl=udp://127.0.0.1:" + std::to_string(jsonl.port) + "@20", "--duration", "23"},
            d + "/run.log");
  std::string js;
  const int rc_live = receive_until_exit(live, 50.0, {{&jsonl, &js}});
  EXPECT_EQ(wait_for(emu, 20.0), 0) << read_file(d + "/emulate.log");
  const std::string run_log = read_file(d + "/run.log");
  ASSERT_EQ(rc_live, 0) << run_log;
  EXPECT_NE(run_log.find("gnss DOWN"), std::string::npos) << run_log;
  EXPECT_NE(run_log.find("(1 reconnects)"), std::string::npos) << run_log;
  // Garbage on both lines, 1e-5 of the STIM300's bytes and 1e-3 of the NMEA's (some 17 and 20
  // bytes in the run, so none at all has a probability below 1e-7): rejected and counted, the
  // datagrams by their CRC, the sentences by their checksum.
  const auto emu_summary = load_json(d + "/emu/summary.json");
  EXPECT_GT(emu_summary["devices"]["stim300"]["bytes_corrupted"].get<int>(), 0);
  EXPECT_GT(emu_summary["devices"]["gnss"]["bytes_corrupted"].get<int>(), 0);
  const std::size_t last = run_log.rfind("rejected: stim300 CRC ");
  ASSERT_NE(last, std::string::npos) << run_log;
  EXPECT_NE(run_log.compare(last, 24, "rejected: stim300 CRC 0,"), 0) << run_log.substr(last);
  EXPECT_EQ(run_log.find("NMEA 0,", last), std::string::npos) << run_log.substr(last);
  // The receiver's faults (one epoch each, valid checksums): the fix 10 m off and the heading
  // 20 deg off are rejected by the EKF's innovation gates, the epoch an hour ahead by the GNSS
  // driver's time check (its GGA, RMC, GST, ZDA and the untimed HDT and VTG after them).
  EXPECT_GE(emu_summary["gnss_fault_sentences"].get<int>(), 4);
  const std::string status = run_log.substr(last, run_log.find('\n', last) - last);
  for (const char* zero : {"time jumps 0,", "fixes gated 0,", "headings gated 0,"})
    EXPECT_EQ(status.find(zero), std::string::npos) << zero << " in " << status;
  // The solution's mode over the truth's time (utc - start_utc).
  const double start_utc = 1780308000.0;
  // The IMU's gap (18 s for 1 s) and its reopening (0.5 s retries): the fixes received meanwhile
  // are applied once the IMU is back if they are at most buffer_s (1 s) old; on a loaded machine
  // the reopening can take longer, and the solution is then honestly in dead reckoning until the
  // next fix, dead_reckoning_after_s (1 s) later at most. Dead reckoning anywhere else is an
  // error.
  const double imu_gap_from = 18.0, imu_gap_to = 18.0 + 1.0 + 0.5 + 1.0 + 1.0;
  double last_dr = -1, first_aided_after = -1, max_gap = 0, prev_t = -1, stray_dr = -1;
  for (const std::string& l : lines(js)) {
    const auto j = nlohmann::json::parse(l);
    if (j["utc_unix_s"].is_null())
      continue;
    const double t = j["utc_unix_s"].get<double>() - start_utc;
    const int mode = j["mode"].get<int>();
    if (mode == 2 && t < imu_gap_from)
      last_dr = t;
    if (mode == 2 && t >= imu_gap_to)
      stray_dr = t;
    if (mode == 1 && t > 15.0 && first_aided_after < 0)
      first_aided_after = t;
    if (prev_t >= 0)
      max_gap = std::max(max_gap, t - prev_t);
    prev_t = t;
  }
  // Dead reckoning from 1 s into the GNSS gap (dead_reckoning_after_s) until it is back.
  EXPECT_GT(last_dr, 11.0);
  EXPECT_LT(last_dr, 16.0);
  EXPECT_LT(stray_dr, 0.0) << "dead reckoning at " << stray_dr << " s";
  ASSERT_GT(first_aided_after, 15.0);
  EXPECT_LT(first_aided_after, 16.0); // aided within 1 s of the receiver's return
  // Outputs stop only while the IMU is gone (1 s) and until it is read again (0.5 s retries).
  EXPECT_LT(max_gap, 2.0);
  EXPECT_GT(prev_t, 20.0); // and go on after it
}

// kill -9 while recording: the recording opens and replays.
TEST(LiveCli, KilledRunLeavesARecordingThatReplays) {
  const std::string d = tmpdir("live_kill");
  const pid_t emu =
      spawn({ASVNAV_BIN, "emulate", "--scenario", source("config/scenarios/reference-calm.yaml"),
             "--duration", "8", "--device", "stim300=pty:" + d + "/stim", "--device",
             "gnss=pty:" + d + "/gnss", "--out", d + "/emu"},
            d + "/emulate.log");
  ASSERT_TRUE(wait_for_path(d + "/stim", 5.0) && wait_for_path(d + "/gnss", 5.0));
  const pid_t live = spawn({ASVNAV_BIN, "run", "--config", source("config/live/falcon360t.yaml"),
                            "--device", "stim300=serial:" + d + "/stim?baud=921600", "--device",
                            "gnss=serial:" + d + "/gnss?baud=115200", "--record", d + "/rec"},
                           d + "/run.log");
  std::this_thread::sleep_for(std::chrono::seconds(5));
  kill(live, SIGKILL);
  EXPECT_EQ(wait_for(live, 5.0), -1);
  wait_for(emu, 10.0);
  const RunResult r = run("filter --recording " + d + "/rec --out " + d + "/replay");
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto s = load_json(d + "/replay/summary.json");
  // At least the first 3 s (flushed once a second) of 2 kHz datagrams.
  EXPECT_GT(s["stim300_datagrams"].get<double>(), 3.0 * 2000);
}

// Bad configuration: exit 2 and one clear line.
TEST(LiveCli, BadConfigurationExitsTwoWithOneMessage) {
  // Devices that exist (the errors below are the command line's), built-in sensor files.
  const std::string cfg = tmp_path("live.yaml");
  write(cfg, "devices:\n  stim300: serial:/dev/null?baud=921600\n"
             "  gnss: serial:/dev/null?baud=115200\n");
  struct Case {
    std::string args, message;
  };
  const Case cases[] = {
      {"--device radar=udp://:4000", "unknown device 'radar'"},
      {"--device gnss=serial:/dev/ttyUSB0", "baud"},
      {"--device gnss=bogus://x", "bogus"},
      {"--device gnss=serial:/nonexistent/tty?baud=115200", "no serial port /nonexistent/tty"},
      {"--device gnss=serial:/dev/null?baud=12345", "baud"},
      {"--output foo=udp://127.0.0.1:5000", "unknown output format 'foo'"},
      {"--output jsonl=udp://127.0.0.1:5000@1000", "rate"},
  };
  for (const Case& c : cases) {
    const RunResult r = run("run --config " + cfg + " --duration 1 " + c.args);
    EXPECT_EQ(r.rc, 2) << c.args << ": " << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.args << ": " << r.err;
    EXPECT_EQ(lines(r.err).size(), 1u) << c.args << ": " << r.err;
  }
  const std::string bad = tmp_path("bad.yaml");
  write(bad, "devices:\n  stim300: serial:/dev/null?baud=921600\n  sonar: udp://:5000\n");
  const RunResult r = run("run --config " + bad + " --duration 1");
  EXPECT_EQ(r.rc, 2) << r.err;
  EXPECT_NE(r.err.find("sonar"), std::string::npos) << r.err;
}

} // namespace live_cli_test
