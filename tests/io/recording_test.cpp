#include "asvnav/io/recording.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "asvnav/core/error.h"
#include "asvnav/core/random.h"

using namespace asvnav;
using namespace asvnav::io;
namespace fs = std::filesystem;

namespace {

std::string tmpdir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("asvnav_rec_test_" + name);
  fs::remove_all(p);
  return p.string();
}

RecordingManifest two_devices() {
  RecordingManifest m;
  m.software_version = "test";
  m.start_time_utc = "2026-06-01T10:00:00Z";
  m.devices = {{"stim300", "stim300.bin", "stim300-0x93", 921600},
               {"gnss", "gnss.nmea", "nmea0183", 115200}};
  return m;
}

struct Written {
  std::vector<std::vector<std::uint8_t>> chunks[2];
  std::vector<TimeNs> times[2];
};

Written write_random(const std::string& dir, std::uint64_t seed, int n_chunks = 500) {
  Written w;
  RecordingManifest m = two_devices();
  m.simulation = {{"scenario", "x.yaml"}, {"seed", 7}, {"truth_file", "../truth.csv"}};
  RecordingWriter wr(dir, m);
  core::RandomStream rng(seed);
  TimeNs t[2] = {0, 0};
  for (int k = 0; k < n_chunks; ++k) {
    const std::size_t d = rng.uniform() < 0.7 ? 0 : 1;
    std::vector<std::uint8_t> b(1 + rng.next_u64() % 100);
    for (auto& x : b)
      x = static_cast<std::uint8_t>(rng.next_u64());         // all byte values
    t[d] += static_cast<TimeNs>(rng.next_u64() % 1'000'000); // ties possible
    wr.write(d, t[d], b);
    w.chunks[d].push_back(b);
    w.times[d].push_back(t[d]);
  }
  wr.close();
  return w;
}

} // namespace

// 500 chunks, and 12000: the reader reads the index back in blocks of 4096 records, so the
// larger recording crosses block boundaries in both the per-device and the merged pass.
class RecordingRoundTrip : public ::testing::TestWithParam<int> {};

TEST_P(RecordingRoundTrip, ByteExactPerDeviceAndMerged) {
  // One folder per case: ctest runs the cases in parallel.
  const std::string dir = tmpdir("roundtrip_" + std::to_string(GetParam()));
  const Written w = write_random(dir, 99, GetParam());
  RecordingReader r(dir);
  ASSERT_EQ(r.manifest().devices.size(), 2u);
  EXPECT_EQ(r.manifest().devices[1].baud_rate, 115200);
  EXPECT_EQ(r.manifest().simulation["truth_file"], "../truth.csv");
  for (std::size_t d = 0; d < 2; ++d) {
    EXPECT_EQ(r.manifest().devices[d].chunks, w.chunks[d].size());
    EXPECT_EQ(r.chunks(d), w.chunks[d].size());
    RecordingChunk c;
    std::size_t i = 0;
    while (r.next(d, c)) {
      ASSERT_LT(i, w.chunks[d].size());
      EXPECT_EQ(c.bytes, w.chunks[d][i]);
      EXPECT_EQ(c.t_ns, w.times[d][i]);
      ++i;
    }
    EXPECT_EQ(i, w.chunks[d].size());
  }
  // Merged: non-decreasing times; every chunk exactly once, in per-device order.
  r.rewind();
  RecordingChunk c;
  std::size_t seen[2] = {0, 0};
  TimeNs last = -1;
  while (r.next(c)) {
    EXPECT_GE(c.t_ns, last);
    last = c.t_ns;
    EXPECT_EQ(c.bytes, w.chunks[c.device][seen[c.device]]);
    ++seen[c.device];
  }
  EXPECT_EQ(seen[0], w.chunks[0].size());
  EXPECT_EQ(seen[1], w.chunks[1].size());
  // The data file is the plain concatenation.
  std::ifstream f(dir + "/gnss.nmea", std::ios::binary);
  std::vector<std::uint8_t> all((std::istreambuf_iterator<char>(f)), {});
  std::vector<std::uint8_t> cat;
  for (const auto& b : w.chunks[1])
    cat.insert(cat.end(), b.begin(), b.end());
  EXPECT_EQ(all, cat);
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Sizes, RecordingRoundTrip, ::testing::Values(500, 12000));

TEST(Recording, ClearErrors) {
  EXPECT_THROW(RecordingReader("/nonexistent/asvnav/rec"), FileError);
  const std::string dir = tmpdir("errors");
  write_random(dir, 5);
  const auto expect_error = [&](const std::string& needle) {
    try {
      RecordingReader r(dir);
      ADD_FAILURE() << "no error, expected " << needle;
    } catch (const FileError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  // Corrupt index: truncate the last record.
  const std::string idx = dir + "/stim300.bin.idx";
  const auto size = fs::file_size(idx);
  fs::resize_file(idx, size - 3);
  expect_error("truncated record");
  // Offsets beyond the data.
  fs::resize_file(idx, size);
  fs::resize_file(dir + "/stim300.bin", 10);
  expect_error("offset beyond the data");
  // Bad magic.
  {
    std::fstream f(idx, std::ios::in | std::ios::out | std::ios::binary);
    f.write("XXXX", 4);
  }
  expect_error("bad magic");
  // Missing device file.
  fs::remove(dir + "/gnss.nmea");
  fs::remove(idx);
  expect_error("stim300");
  fs::remove(dir + "/manifest.json");
  expect_error("no manifest.json");
  fs::remove_all(dir);
}

TEST(Recording, WriterRejectsBackwardsTimeAndDuplicates) {
  const std::string dir = tmpdir("writer");
  RecordingWriter w(dir, two_devices());
  w.write(0, 100, std::string_view("ab"));
  EXPECT_THROW(w.write(0, 99, std::string_view("c")), Error);
  EXPECT_EQ(w.device("gnss"), 1u);
  EXPECT_THROW(w.device("nope"), Error);
  w.close();
  RecordingManifest m = two_devices();
  m.devices[1].name = "stim300";
  EXPECT_THROW(RecordingWriter(dir, m), Error);
  fs::remove_all(dir);
}
