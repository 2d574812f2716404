#include "asvnav/io/montecarlo_partial.h"

#include <bit>
#include <cstdio>
#include <filesystem>
#include <utility>
#include <vector>

#include "asvnav/core/error.h"

namespace asvnav::io {

namespace {

constexpr char kPartialMagic[] = "ASVNAV-MC-PART01"; // 16 bytes without the terminating zero
constexpr char kPartialEnd[] = "MCP-END1";           // 8 bytes
constexpr std::size_t kMagicBytes = 16, kEndBytes = 8;
constexpr std::size_t kTrailerBytes = 8 + 8 + kEndBytes;

// Appends little-endian values to a block.
struct Encoder {
  std::string b;
  void u64(std::uint64_t v) {
    for (int i = 0; i < 8; ++i)
      b.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
  }
  void f64(double v) { u64(std::bit_cast<std::uint64_t>(v)); }
  void str(const std::string& s) {
    u64(s.size());
    b += s;
  }
  void f64s(const std::vector<double>& v) {
    u64(v.size());
    for (double x : v)
      f64(x);
  }
  void u32s(const std::vector<std::uint32_t>& v) {
    u64(v.size());
    for (std::uint32_t x : v)
      for (int i = 0; i < 4; ++i)
        b.push_back(static_cast<char>((x >> (8 * i)) & 0xff));
  }
  void named(const std::vector<std::pair<std::string, double>>& v) {
    u64(v.size());
    for (const auto& [name, x] : v) {
      str(name);
      f64(x);
    }
  }
};

// Reads a block back; every read is bounds-checked (FileError naming the file).
struct Decoder {
  const std::string& b;
  const std::string& path;
  std::size_t pos = 0;
  void need(std::uint64_t n) const {
    if (n > b.size() - pos)
      throw FileError(path + ": malformed partial result (a block ends early)");
  }
  std::uint64_t u64() {
    need(8);
    std::uint64_t v = 0;
    for (int i = 0; i < 8; ++i)
      v |= static_cast<std::uint64_t>(static_cast<unsigned char>(b[pos + i])) << (8 * i);
    pos += 8;
    return v;
  }
  double f64() { return std::bit_cast<double>(u64()); }
  std::size_t count(std::uint64_t element_bytes) {
    const std::uint64_t n = u64();
    need(n * element_bytes);
    return static_cast<std::size_t>(n);
  }
  std::string str() {
    const std::size_t n = count(1);
    std::string s = b.substr(pos, n);
    pos += n;
    return s;
  }
  std::vector<double> f64s() {
    std::vector<double> v(count(8));
    for (double& x : v)
      x = f64();
    return v;
  }
  std::vector<std::uint32_t> u32s() {
    std::vector<std::uint32_t> v(count(4));
    for (std::uint32_t& x : v) {
      x = 0;
      for (int i = 0; i < 4; ++i)
        x |= static_cast<std::uint32_t>(static_cast<unsigned char>(b[pos + i])) << (8 * i);
      pos += 4;
    }
    return v;
  }
  std::vector<std::pair<std::string, double>> named() {
    std::vector<std::pair<std::string, double>> v(count(16));
    for (auto& [name, x] : v) {
      name = str();
      x = f64();
    }
    return v;
  }
};

void encode_header(Encoder& e, const PartialHeader& h) {
  const eval::ShardHeader& s = h.shard;
  e.u64(s.fingerprint);
  e.u64(s.shard.index);
  e.u64(s.shard.count);
  e.u64(s.runs);
  e.u64(s.epochs);
  const eval::StudyOptions& o = s.study;
  e.f64(o.eval_rate_hz);
  e.f64(o.convergence_time_s);
  e.f64(o.geometry.depth_m);
  e.f64(o.geometry.swath_angle_rad);
  e.f64(o.limits.thu95_m);
  e.f64(o.limits.tilt_error_p95_deg);
  e.f64(o.limits.heading_error_p95_deg);
  e.f64(o.consistency_confidence);
  e.u64(o.gnss_outages.size());
  for (const sim::TimeWindow& w : o.gnss_outages) {
    e.f64(w.start_s);
    e.f64(w.end_s);
  }
  e.u64(o.estimators.size());
  for (const std::string& name : o.estimators)
    e.str(name);
  e.str(o.verdict_estimator);
  e.str(h.scenario_name);
  e.str(h.scenario_file);
  e.f64(h.duration_s);
  e.u64(h.seed);
  e.str(h.config_used_yaml);
}

PartialHeader decode_header(Decoder& d) {
  PartialHeader h;
  eval::ShardHeader& s = h.shard;
  s.fingerprint = d.u64();
  s.shard.index = d.u64();
  s.shard.count = d.u64();
  s.runs = d.u64();
  s.epochs = d.u64();
  eval::StudyOptions& o = s.study;
  o.eval_rate_hz = d.f64();
  o.convergence_time_s = d.f64();
  o.geometry.depth_m = d.f64();
  o.geometry.swath_angle_rad = d.f64();
  o.limits.thu95_m = d.f64();
  o.limits.tilt_error_p95_deg = d.f64();
  o.limits.heading_error_p95_deg = d.f64();
  o.consistency_confidence = d.f64();
  o.gnss_outages.resize(d.count(16));
  for (sim::TimeWindow& w : o.gnss_outages) {
    w.start_s = d.f64();
    w.end_s = d.f64();
  }
  o.estimators.resize(d.count(8));
  for (std::string& name : o.estimators)
    name = d.str();
  o.verdict_estimator = d.str();
  h.scenario_name = d.str();
  h.scenario_file = d.str();
  h.duration_s = d.f64();
  h.seed = d.u64();
  h.config_used_yaml = d.str();
  if (s.shard.count == 0 || s.shard.index >= s.shard.count)
    throw FileError(d.path + ": malformed partial result (shard index outside its count)");
  return h;
}

void encode_run(Encoder& e, std::size_t index, const eval::RunRecord& r) {
  e.u64(index);
  e.u64(r.epochs);
  e.u64(r.estimators.size());
  for (const eval::EstimatorRecord& x : r.estimators) {
    e.f64s(x.err);
    e.f64s(x.sigma);
    e.f64s(x.cov_xy);
    for (const auto& v : x.nees)
      e.f64s(v);
    for (const auto& v : x.nis_sum)
      e.f64s(v);
    for (const auto& v : x.nis_count)
      e.u32s(v);
    e.u64(x.has_nis ? 1 : 0);
  }
  e.f64s(r.cf_err);
  e.f64s(r.raw_err);
  for (int dim : r.nis_dim)
    e.u64(static_cast<std::uint64_t>(dim));
  e.u64(r.residuals.size());
  for (const eval::ResidualSeries& s : r.residuals) {
    e.str(s.name);
    e.str(s.unit);
    e.f64(s.rate_hz);
    e.f64s(s.values);
  }
  const eval::RunTiming& t = r.timing;
  for (double v :
       {t.simulation_s, t.sensors_s, t.decode_s, t.filter_s, t.evaluation_s, t.run_cpu_s})
    e.f64(v);
  e.named(r.counters);
  e.named(r.truth_record);
}

eval::RunRecord decode_run(Decoder& d, std::size_t index) {
  const std::uint64_t got = d.u64();
  if (got != index)
    throw FileError(d.path + ": holds run " + std::to_string(got) + " where run " +
                    std::to_string(index) + " was expected");
  eval::RunRecord r;
  r.epochs = d.u64();
  r.estimators.resize(d.count(8));
  for (eval::EstimatorRecord& x : r.estimators) {
    x.err = d.f64s();
    x.sigma = d.f64s();
    x.cov_xy = d.f64s();
    for (auto& v : x.nees)
      v = d.f64s();
    for (auto& v : x.nis_sum)
      v = d.f64s();
    for (auto& v : x.nis_count)
      v = d.u32s();
    x.has_nis = d.u64() != 0;
  }
  r.cf_err = d.f64s();
  r.raw_err = d.f64s();
  for (int& dim : r.nis_dim)
    dim = static_cast<int>(d.u64());
  r.residuals.resize(d.count(8));
  for (eval::ResidualSeries& s : r.residuals) {
    s.name = d.str();
    s.unit = d.str();
    s.rate_hz = d.f64();
    s.values = d.f64s();
  }
  eval::RunTiming& t = r.timing;
  for (double* v :
       {&t.simulation_s, &t.sensors_s, &t.decode_s, &t.filter_s, &t.evaluation_s, &t.run_cpu_s})
    *v = d.f64();
  r.counters = d.named();
  r.truth_record = d.named();
  if (d.pos != d.b.size())
    throw FileError(d.path + ": malformed partial result (run " + std::to_string(index) +
                    " has extra bytes)");
  return r;
}

std::string le64(std::uint64_t v) {
  Encoder e;
  e.u64(v);
  return e.b;
}

} // namespace

std::uint64_t fnv1a64(std::string_view text) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (char c : text) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ull;
  }
  return h;
}

std::string partial_path(const std::string& dir) {
  return dir + "/partial.bin";
}

PartialWriter::PartialWriter(const std::string& dir, const PartialHeader& header)
    : tmp_(partial_path(dir) + ".part"), path_(partial_path(dir)) {
  std::error_code ec;
  std::filesystem::remove(path_, ec); // a finished partial of an earlier run of this shard
  f_.open(tmp_, std::ios::binary | std::ios::trunc);
  if (!f_)
    throw FileError(tmp_ + ": cannot create");
  Encoder e;
  encode_header(e, header);
  f_.write(kPartialMagic, kMagicBytes);
  const std::string len = le64(e.b.size());
  f_.write(len.data(), 8);
  f_.write(e.b.data(), static_cast<std::streamsize>(e.b.size()));
  header_bytes_ = kMagicBytes + 8 + e.b.size();
  if (!f_)
    throw FileError(tmp_ + ": write failed");
}

PartialWriter::~PartialWriter() {
  if (!finished_) {
    f_.close();
    std::error_code ec;
    std::filesystem::remove(tmp_, ec);
  }
}

void PartialWriter::add(std::size_t index, const eval::RunRecord& r) {
  Encoder e;
  encode_run(e, index, r);
  const std::string len = le64(e.b.size());
  f_.write(len.data(), 8);
  f_.write(e.b.data(), static_cast<std::streamsize>(e.b.size()));
  if (!f_)
    throw FileError(tmp_ + ": write failed");
  run_bytes_ += 8 + e.b.size();
  ++runs_;
}

std::uint64_t PartialWriter::finish() {
  const std::string trailer = le64(0) + le64(runs_) + std::string(kPartialEnd, kEndBytes);
  f_.write(trailer.data(), static_cast<std::streamsize>(trailer.size()));
  f_.close();
  if (!f_)
    throw FileError(tmp_ + ": write failed");
  std::error_code ec;
  std::filesystem::rename(tmp_, path_, ec);
  if (ec)
    throw FileError(path_ + ": cannot rename from " + tmp_ + ": " + ec.message());
  finished_ = true;
  return header_bytes_ + run_bytes_ + trailer.size();
}

PartialReader::PartialReader(const std::string& dir) : path_(partial_path(dir)) {
  std::error_code ec;
  if (!std::filesystem::exists(path_, ec)) {
    if (std::filesystem::exists(path_ + ".part", ec))
      throw FileError(dir + ": the shard did not finish (only partial.bin.part): run it again");
    throw FileError(dir + ": no partial.bin (not the --out folder of asvnav montecarlo --shard)");
  }
  f_.open(path_, std::ios::binary);
  const std::uint64_t size = std::filesystem::file_size(path_, ec);
  std::string magic(kMagicBytes, '\0');
  if (!f_ || ec || !f_.read(magic.data(), kMagicBytes) ||
      magic != std::string(kPartialMagic, kMagicBytes))
    throw FileError(path_ + ": not an asvnav Monte Carlo partial result");
  const auto read_block = [&](std::uint64_t n) {
    std::string b(n, '\0');
    if (n > size || !f_.read(b.data(), static_cast<std::streamsize>(n)))
      throw FileError(path_ + ": truncated partial result");
    return b;
  };
  {
    const std::string len = read_block(8);
    Decoder dl{len, path_};
    const std::string block = read_block(dl.u64());
    Decoder d{block, path_};
    header_ = decode_header(d);
  }
  // The trailer: the shard is complete if it counts every run of the shard.
  const auto after_header = f_.tellg();
  if (size < kTrailerBytes || !f_.seekg(static_cast<std::streamoff>(size - kTrailerBytes)))
    throw FileError(path_ + ": truncated partial result");
  const std::string t = read_block(kTrailerBytes);
  Decoder dt{t, path_};
  const std::uint64_t zero = dt.u64(), runs = dt.u64();
  const std::size_t expected = eval::shard_runs(0, header_.shard.runs, header_.shard.shard).size();
  if (zero != 0 || t.substr(16) != std::string(kPartialEnd, kEndBytes) || runs != expected)
    throw FileError(path_ + ": incomplete partial result (" + std::to_string(expected) +
                    " runs expected)");
  f_.seekg(after_header);
}

eval::RunRecord PartialReader::next(std::size_t index) {
  std::string len(8, '\0');
  if (!f_.read(len.data(), 8))
    throw FileError(path_ + ": truncated partial result");
  Decoder dl{len, path_};
  const std::uint64_t n = dl.u64();
  if (n == 0)
    throw FileError(path_ + ": ends before run " + std::to_string(index));
  std::string block(n, '\0');
  if (!f_.read(block.data(), static_cast<std::streamsize>(n)))
    throw FileError(path_ + ": truncated partial result");
  Decoder d{block, path_};
  return decode_run(d, index);
}

} // namespace asvnav::io
