// `asvnav decode stim300 FILE` and `asvnav decode nmea FILE`: decode a raw byte log and print
// a statistics summary (accepted, rejected by reason); with --json, every decoded record as one
// JSON line on stdout (the summary then goes to stderr). docs/cli.md has the keys.
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "asvnav/core/error.h"
#include "asvnav/io/nmea_json.h"
#include "asvnav/io/output.h"
#include "asvnav/protocol/nmea.h"
#include "asvnav/protocol/stim300_framer.h"
#include "command.h"

namespace asvnav::app::decode_command {
namespace {

using asvnav::io::Json;
namespace pr = asvnav::protocol;

// Streams the file in 1 MiB chunks; `feed(span)` gets each chunk.
template <class Feed> void for_each_chunk(const std::string& path, Feed&& feed) {
  asvnav::io::FilePtr f(std::fopen(path.c_str(), "rb"));
  if (!f)
    throw asvnav::FileError("cannot open '" + path + "'");
  std::vector<std::uint8_t> buf(1 << 20);
  for (;;) {
    const std::size_t n = std::fread(buf.data(), 1, buf.size(), f.get());
    if (n > 0)
      feed(std::span<const std::uint8_t>(buf.data(), n));
    if (n < buf.size()) {
      if (std::ferror(f.get()))
        throw asvnav::FileError("read error in '" + path + "'");
      break;
    }
  }
}

Json vec(const Eigen::Vector3d& v) {
  return Json::array({v.x(), v.y(), v.z()});
}

Json stim_json(const pr::Stim300Sample& s) {
  Json j;
  j["counter"] = s.counter;
  j["valid"] = s.valid;
  if (s.gyro_output == pr::Stim300GyroOutput::AngularRate) {
    j["gyro_rad_per_s"] = vec(s.gyro);
  } else {
    j["gyro_rad"] = vec(s.gyro);
  }
  j["status_gyro"] = s.status_gyro.raw;
  if (s.has_acc) {
    j["acc_m_per_s2"] = vec(s.acc);
    j["status_acc"] = s.status_acc.raw;
  }
  if (s.has_incl) {
    j["incl_m_per_s2"] = vec(s.incl);
    j["status_incl"] = s.status_incl.raw;
  }
  if (s.has_temp) {
    j["temp_gyro_deg_c"] = vec(s.temp_gyro);
    if (s.has_acc)
      j["temp_acc_deg_c"] = vec(s.temp_acc);
    if (s.has_incl)
      j["temp_incl_deg_c"] = vec(s.temp_incl);
  }
  j["latency_us"] = s.latency_us;
  return j;
}

void print_summary(const Json& summary, bool to_stderr, const std::string& out_dir) {
  std::FILE* f = to_stderr ? stderr : stdout;
  for (const auto& [k, v] : summary.items()) {
    if (v.is_object()) {
      for (const auto& [k2, v2] : v.items())
        std::fprintf(f, "%s.%s: %s\n", k.c_str(), k2.c_str(), v2.dump().c_str());
    } else {
      std::fprintf(f, "%s: %s\n", k.c_str(), v.dump().c_str());
    }
  }
  if (!out_dir.empty()) {
    asvnav::io::make_dir(out_dir);
    asvnav::io::write_json(out_dir + "/summary.json", summary);
  }
}

pr::Stim300Config parse_stim_config(const std::string& dg, const std::string& gyro, int range) {
  pr::Stim300Config cfg;
  std::size_t used = 0;
  unsigned long id = 0;
  try {
    id = std::stoul(dg, &used, 16);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != dg.size() || !pr::stim300_layout(static_cast<std::uint8_t>(id)) || id > 0xFF)
    throw asvnav::UsageError("--datagram: unsupported identifier '" + dg +
                             "' (0x90-0x94, 0xA5-0xA7)");
  cfg.datagram = static_cast<pr::Stim300Datagram>(id);
  if (gyro == "rate") {
    cfg.gyro_output = pr::Stim300GyroOutput::AngularRate;
  } else if (gyro == "angle") {
    cfg.gyro_output = pr::Stim300GyroOutput::IncrementalAngle;
  } else {
    throw asvnav::UsageError("--gyro must be 'rate' or 'angle', not '" + gyro + "'");
  }
  switch (range) {
  case 5:
    cfg.acc_range = pr::Stim300AccRange::G5;
    break;
  case 10:
    cfg.acc_range = pr::Stim300AccRange::G10;
    break;
  case 30:
    cfg.acc_range = pr::Stim300AccRange::G30;
    break;
  case 80:
    cfg.acc_range = pr::Stim300AccRange::G80;
    break;
  default:
    throw asvnav::UsageError("--acc-range must be 5, 10, 30 or 80 (g)");
  }
  return cfg;
}

struct Opts {
  std::string file;
  bool json = false;
  std::string out;
  std::string datagram = "0x93";
  std::string gyro = "rate";
  int acc_range = 10;
  std::size_t max_line = pr::NmeaOptions{}.max_line_length;
};

int run_stim300(const Opts& o) {
  const auto cfg = parse_stim_config(o.datagram, o.gyro, o.acc_range);
  pr::Stim300Framer framer(cfg);
  auto sink = [&o](const pr::Stim300Sample& s) {
    if (o.json)
      std::cout << stim_json(s).dump() << '\n';
  };
  for_each_chunk(o.file, [&](std::span<const std::uint8_t> c) { framer.feed(c, 0, sink); });
  framer.flush(sink);
  const auto& st = framer.stats();
  Json sum;
  sum["file"] = o.file;
  sum["datagram"] = o.datagram;
  sum["bytes_in"] = st.bytes_in;
  sum["frames_accepted"] = st.frames_accepted;
  sum["bytes_accepted"] = st.bytes_accepted;
  sum["flagged_samples"] = st.flagged_samples;
  Json rej;
  rej["crc_failures"] = st.crc_failures;
  rej["bytes_skipped"] = st.bytes_skipped;
  rej["sync_losses"] = st.sync_losses;
  sum["rejected"] = rej;
  sum["counter_gaps"] = st.counter_gaps;
  sum["samples_lost"] = st.samples_lost;
  std::cout.flush();
  print_summary(sum, o.json, o.out);
  return 0;
}

int run_nmea(const Opts& o) {
  pr::NmeaOptions opt;
  opt.max_line_length = o.max_line;
  pr::NmeaDecoder dec(opt);
  std::map<std::string, std::uint64_t> per_type;
  auto sink = [&](const pr::NmeaRecord& r) {
    ++per_type[std::string(pr::sentence_name(r.sentence))];
    if (o.json)
      std::cout << asvnav::io::nmea_json(r.sentence).dump() << '\n';
  };
  for_each_chunk(o.file, [&](std::span<const std::uint8_t> c) { dec.feed(c, 0, sink); });
  dec.flush(sink);
  const auto& st = dec.stats();
  Json sum;
  sum["file"] = o.file;
  sum["bytes_in"] = st.bytes_in;
  sum["lines"] = st.lines;
  sum["accepted"] = st.accepted;
  Json acc = Json::object();
  for (const auto& [k, n] : per_type)
    acc[k] = n;
  sum["accepted_by_sentence"] = acc;
  Json rej;
  rej["overlong"] = st.overlong;
  rej["not_sentence"] = st.not_sentence;
  rej["missing_checksum"] = st.missing_checksum;
  rej["bad_checksum"] = st.bad_checksum;
  rej["unknown"] = st.unknown;
  rej["malformed"] = st.malformed;
  sum["rejected"] = rej;
  std::cout.flush();
  print_summary(sum, o.json, o.out);
  return 0;
}

asvnav::app::Registrar
    reg("decode", "Decode a raw STIM300 or NMEA byte log and print statistics", [](CLI::App& sub) {
      auto o = std::make_shared<Opts>();
      sub.require_subcommand(1);
      auto common = [o](CLI::App* c) {
        c->add_option("file", o->file, "Raw byte log (as received from the device)")->required();
        c->add_flag("--json", o->json,
                    "Also print every decoded record as one JSON line on stdout (the summary "
                    "then goes to stderr)");
        c->add_option("--out", o->out, "Also write DIR/summary.json");
      };
      CLI::App* stim = sub.add_subcommand("stim300", "STIM300 normal-mode datagrams");
      common(stim);
      stim->add_option("--datagram", o->datagram, "Datagram identifier (hex)")
          ->capture_default_str();
      stim->add_option("--gyro", o->gyro, "Gyro output unit: rate (deg/s) or angle (deg)")
          ->capture_default_str();
      stim->add_option("--acc-range", o->acc_range, "Accelerometer range in g: 5, 10, 30, 80")
          ->capture_default_str();
      CLI::App* nmea = sub.add_subcommand("nmea", "NMEA 0183 sentences");
      common(nmea);
      nmea->add_option("--max-line", o->max_line,
                       "Longest accepted line, terminator excluded (NMEA: 80)")
          ->capture_default_str()
          ->check(CLI::Range(10, 254));
      return [o, stim, nmea]() -> int {
        if (stim->parsed())
          return run_stim300(*o);
        if (nmea->parsed())
          return run_nmea(*o);
        throw asvnav::UsageError("decode: choose 'stim300' or 'nmea'");
      };
    });

} // namespace
} // namespace asvnav::app::decode_command
