#include "allan_channels.h"

#include <yaml-cpp/yaml.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>

#include "asvnav/core/error.h"
#include "asvnav/io/recording.h"
#include "asvnav/protocol/stim300_framer.h"

namespace asvnav::app {
namespace fs = std::filesystem;

namespace {

constexpr double kG = 9.80665;

class TempDir {
public:
  TempDir() {
    std::random_device rd;
    for (int i = 0; i < 100; ++i) {
      path_ = fs::temp_directory_path() / ("asvnav-allan-" + std::to_string(rd()));
      std::error_code ec;
      if (fs::create_directory(path_, ec))
        return;
    }
    throw FileError("cannot create a temporary folder in " + fs::temp_directory_path().string());
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const fs::path& path() const { return path_; }

private:
  fs::path path_;
};

class FramedRecording final : public RecordingChannels {
public:
  FramedRecording(const std::string& dir, std::optional<double> tau0) {
    io::RecordingReader rec(dir);
    const int found = rec.find_device("stim300");
    if (found < 0)
      throw FileError("recording '" + dir + "' has no stim300 device (the STIM300 channels)");
    const auto dev = static_cast<std::size_t>(found);
    const io::RecordingDevice& info = rec.manifest().devices[dev];
    protocol::Stim300Config cfg;
    if (const auto id = io::stim300_datagram(info))
      cfg.datagram = static_cast<protocol::Stim300Datagram>(*id);
    else
      cfg = detect(rec, dev);
    protocol::Stim300Framer framer(cfg);
    const auto& lay = framer.layout();
    if (!lay.has_acc || !lay.has_incl)
      throw FileError("recording '" + dir + "': STIM300 datagram 0x" + hex(lay.id) +
                      " carries no " + (!lay.has_acc ? "accelerometer" : "inclinometer") +
                      " channels; allan needs datagram 0x93 or 0xA7");
    static const char* names[9] = {"gyro_x", "gyro_y", "gyro_z", "acc_x", "acc_y",
                                   "acc_z",  "incl_x", "incl_y", "incl_z"};
    for (int k = 0; k < 9; ++k) {
      ChannelInfo ci;
      ci.name = names[k];
      ci.kind = k < 3 ? "gyro" : k < 6 ? "acc" : "incl";
      ci.unit = k < 3 ? "rad/s" : "m/s^2";
      info_.push_back(ci);
    }
    std::array<std::FILE*, 9> files{};
    std::array<std::vector<float>, 9> buf;
    for (int k = 0; k < 9; ++k) {
      const auto p = tmp_.path() / (std::string(names[k]) + ".f32");
      files[k] = std::fopen(p.c_str(), "wb");
      if (!files[k])
        throw FileError("cannot write temporary file '" + p.string() + "'");
      buf[k].reserve(1 << 16);
    }
    auto flush = [&](bool all) {
      for (int k = 0; k < 9; ++k)
        if (all || buf[k].size() >= (1u << 16)) {
          if (std::fwrite(buf[k].data(), sizeof(float), buf[k].size(), files[k]) != buf[k].size())
            throw FileError("write error on a temporary file in " + tmp_.path().string() +
                            " (disk full?)");
          buf[k].clear();
        }
    };
    std::size_t skipped_startup = 0;
    auto sink = [&](const protocol::Stim300Sample& s) {
      if (!s.valid) { // start-up: gyros not stabilised
        ++skipped_startup;
        return;
      }
      for (int i = 0; i < 3; ++i) {
        buf[i].push_back(static_cast<float>(s.gyro[i]));
        buf[3 + i].push_back(static_cast<float>(s.acc[i]));
        buf[6 + i].push_back(static_cast<float>(s.incl[i]));
      }
      ++n_;
      if (buf[0].size() >= (1u << 16))
        flush(false);
    };
    io::RecordingChunk chunk;
    try {
      while (rec.next(dev, chunk))
        framer.feed(chunk.bytes, chunk.t_ns, sink);
      framer.flush(sink);
      flush(true);
    } catch (...) {
      for (auto* f : files)
        std::fclose(f);
      throw;
    }
    for (auto* f : files)
      if (std::fclose(f) != 0)
        throw FileError("write error on a temporary file (disk full?)");
    const auto& st = framer.stats();
    if (n_ == 0)
      throw FileError("recording '" + dir + "': no valid STIM300 datagram in " + info.file);
    if (st.samples_lost > n_ / 100)
      throw FileError("recording '" + dir + "': " + std::to_string(st.samples_lost) +
                      " STIM300 samples missing (counter gaps) of " + std::to_string(n_) +
                      "; the sampling is not uniform enough for an Allan deviation");
    if (st.samples_lost > 0)
      std::fprintf(stderr,
                   "asvnav: warning: %llu STIM300 samples missing (counter gaps); the series is "
                   "joined across the gaps\n",
                   static_cast<unsigned long long>(st.samples_lost));
    if (tau0) {
      tau0_ = *tau0;
      tau0_source_ = "--tau0";
    } else if (info.sample_rate_hz > 0.0) {
      tau0_ = 1.0 / info.sample_rate_hz;
      tau0_source_ = "manifest.json";
    } else {
      tau0_ = 1.0 / 2000.0;
      tau0_source_ = "assumed 2000 Hz (no --tau0, no rate in manifest.json)";
      std::fprintf(stderr, "asvnav: note: tau0 %s\n", tau0_source_.c_str());
    }
    report_ = {{"datagram", "0x" + hex(lay.id)},  {"frames_accepted", st.frames_accepted},
               {"crc_failures", st.crc_failures}, {"bytes_skipped", st.bytes_skipped},
               {"samples_lost", st.samples_lost}, {"startup_samples_skipped", skipped_startup},
               {"tau0_source", tau0_source_}};
  }

  double tau0_s() const override { return tau0_; }
  std::size_t samples() const override { return n_; }
  const std::vector<ChannelInfo>& channels() const override { return info_; }
  io::Json report() const override { return report_; }

  std::vector<float> load(std::size_t k) const override {
    const auto p = tmp_.path() / (info_.at(k).name + ".f32");
    std::FILE* f = std::fopen(p.c_str(), "rb");
    if (!f)
      throw FileError("cannot read temporary file '" + p.string() + "'");
    std::vector<float> y(n_);
    const std::size_t got = std::fread(y.data(), sizeof(float), n_, f);
    std::fclose(f);
    if (got != n_)
      throw FileError("short read on temporary file '" + p.string() + "'");
    return y;
  }

private:
  static std::string hex(std::uint8_t v) {
    char b[8];
    std::snprintf(b, sizeof b, "%02X", v);
    return b;
  }

  // A device whose protocol does not name the datagram ("stim300"): take the datagram type
  // that frames the most datagrams in the first 64 KiB, then rewind.
  static protocol::Stim300Config detect(io::RecordingReader& rec, std::size_t dev) {
    std::vector<std::uint8_t> head;
    io::RecordingChunk c;
    while (head.size() < (1u << 16) && rec.next(dev, c))
      head.insert(head.end(), c.bytes.begin(), c.bytes.end());
    rec.rewind();
    if (head.size() > (1u << 16))
      head.resize(1u << 16);
    protocol::Stim300Config best;
    std::uint64_t best_n = 0;
    for (auto id : protocol::kStim300Datagrams) {
      protocol::Stim300Config c;
      c.datagram = id;
      protocol::Stim300Framer fr(c);
      std::uint64_t n = 0;
      fr.feed(head, 0, [&n](const protocol::Stim300Sample&) { ++n; });
      if (n > best_n) {
        best_n = n;
        best = c;
      }
    }
    if (best_n == 0)
      throw FileError("recording '" + rec.dir() +
                      "': no STIM300 datagram found in the first 64 KiB");
    return best;
  }

  TempDir tmp_;
  std::vector<ChannelInfo> info_;
  std::size_t n_ = 0;
  double tau0_ = 0.0;
  std::string tau0_source_;
  io::Json report_;
};

// Looks for the first scalar `key` anywhere in the YAML tree.
std::optional<double> find_key(const YAML::Node& n, const std::string& key) {
  if (n.IsMap()) {
    for (const auto& kv : n) {
      if (kv.first.as<std::string>() == key && kv.second.IsScalar()) {
        try {
          return kv.second.as<double>();
        } catch (const std::exception&) {
          return std::nullopt;
        }
      }
      if (auto v = find_key(kv.second, key))
        return v;
    }
  }
  return std::nullopt;
}

} // namespace

std::unique_ptr<RecordingChannels> open_recording_channels(const std::string& dir,
                                                           std::optional<double> tau0) {
  return std::make_unique<FramedRecording>(dir, tau0);
}

io::Json datasheet_comparison(const ChannelInfo& ch, const analysis::NoiseCoefficients& c,
                              const std::string& sensors_yaml) {
  const double r2d = 180.0 / std::numbers::pi;
  io::Json j;
  auto opt = [](const std::optional<double>& v, double f) {
    return v ? io::Json(*v * f) : io::Json(nullptr);
  };
  // (our key, factor from SI, candidate datasheet keys in the sensor file)
  struct Row {
    std::string key;
    io::Json value;
    std::vector<std::string> sheet_keys;
  };
  std::vector<Row> rows;
  const std::string p = ch.kind == "acc" ? "accel" : ch.kind; // key prefix in stim300.yaml
  if (ch.kind == "gyro") {
    rows.push_back({"quantization_deg", opt(c.quantization, r2d), {}});
    rows.push_back({"angle_random_walk_deg_per_sqrt_h",
                    opt(c.random_walk, r2d * 60.0),
                    {"gyro_arw_deg_per_sqrt_h", "arw_deg_per_sqrt_h"}});
    rows.push_back({"bias_instability_min_deg_per_h",
                    io::Json(c.bias_instability_min * r2d * 3600.0),
                    {"gyro_bias_instability_deg_per_h", "bias_instability_deg_per_h"}});
    rows.push_back(
        {"bias_instability_ieee_deg_per_h", io::Json(c.bias_instability_ieee * r2d * 3600.0), {}});
    rows.push_back({"rate_random_walk_deg_per_h_per_sqrt_h",
                    opt(c.rate_random_walk, r2d * 3600.0 * 60.0),
                    {"gyro_rrw_deg_per_h_per_sqrt_h"}});
  } else {
    rows.push_back({"quantization_m_per_s", opt(c.quantization, 1.0), {}});
    rows.push_back({"velocity_random_walk_m_per_s_per_sqrt_h",
                    opt(c.random_walk, 60.0),
                    {p + "_vrw_m_per_s_per_sqrt_h", "vrw_m_per_s_per_sqrt_h"}});
    rows.push_back({"bias_instability_min_mg",
                    io::Json(c.bias_instability_min / kG * 1000.0),
                    {p + "_bias_instability_mg"}});
    rows.push_back(
        {"bias_instability_ieee_mg", io::Json(c.bias_instability_ieee / kG * 1000.0), {}});
    rows.push_back({"rate_random_walk_m_per_s2_per_sqrt_h",
                    opt(c.rate_random_walk, 60.0),
                    {p + "_rrw_m_per_s2_per_sqrt_h"}});
  }
  YAML::Node sheet;
  bool have_sheet = false;
  if (!sensors_yaml.empty() && fs::exists(sensors_yaml)) {
    try {
      sheet = YAML::LoadFile(sensors_yaml);
      have_sheet = true;
    } catch (const std::exception& e) {
      throw ConfigError(sensors_yaml + ": " + e.what());
    }
  }
  io::Json ds = io::Json::object();
  for (const auto& r : rows) {
    j[r.key] = r.value;
    if (!have_sheet)
      continue;
    for (const auto& k : r.sheet_keys)
      if (auto v = find_key(sheet, k)) {
        ds[r.key] = {{"datasheet_key", k}, {"datasheet", *v}};
        if (r.value.is_number() && *v != 0.0)
          ds[r.key]["ratio"] = r.value.get<double>() / *v;
        break;
      }
  }
  j["datasheet"] = have_sheet ? ds : io::Json(nullptr);
  return j;
}

} // namespace asvnav::app
