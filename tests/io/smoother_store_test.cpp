// The smoother's disk storage (io/smoother_store.h): nodes pack and unpack exactly, rows come
// back as written in any order across blocks, and a file that cannot be made or read is a
// FileError.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <unistd.h>
#include <vector>

#include "asvnav/core/error.h"
#include "asvnav/core/random.h"
#include "asvnav/io/smoother_store.h"

namespace asvnav::io {
namespace {

std::string store_tmp(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("asvnav_store_test_" + std::to_string(getpid()) + "_" + name))
      .string();
}

TEST(SmootherStore, NodesPackAndUnpackExactly) {
  core::RandomStream rs(3);
  filter::SmootherNode n;
  n.t_ns = 1234567890123456789;
  n.t_next_ns = n.t_ns + 100000000;
  n.mode = filter::Mode::kDeadReckoning;
  n.x.p_n = Vector3d(rs.normal(), rs.normal(), rs.normal());
  n.x.q_nb = Eigen::Quaterniond(0.5, 0.5, -0.5, 0.5);
  n.x.k_g = Vector3d(1e-4, -2e-4, 3e-4);
  n.x.e_g = Vector3d(0.01, -0.02, 0.03);
  n.x.m_g = Eigen::Vector4d(1e-4, 2e-4, -3e-4, 4e-4);
  n.x.nu_m = Vector2d(1.5, -0.1);
  n.imu.t_ns = n.t_ns;
  n.imu.gyro_rad_s = Vector3d(0.1, -0.2, 0.3);
  for (int i = 0; i < filter::kInsErrorDim; ++i) {
    n.dx(i) = rs.normal();
    for (int j = 0; j < filter::kInsErrorDim; ++j) {
      n.G(i, j) = rs.normal();
      n.D(i, j) = n.D(j, i) = rs.normal();
    }
  }
  std::vector<double> buf(kPackedNodeSize);
  pack_node(n, buf.data());
  filter::SmootherNode m;
  unpack_node(buf.data(), m);
  EXPECT_EQ(m.t_ns, n.t_ns);
  EXPECT_EQ(m.t_next_ns, n.t_next_ns);
  EXPECT_EQ(m.mode, n.mode);
  EXPECT_EQ(m.imu.t_ns, n.imu.t_ns);
  EXPECT_EQ(m.x.p_n, n.x.p_n);
  EXPECT_EQ(m.x.q_nb.coeffs(), n.x.q_nb.coeffs());
  EXPECT_EQ(m.x.k_g, n.x.k_g);
  EXPECT_EQ(m.x.e_g, n.x.e_g);
  EXPECT_EQ(m.x.m_g, n.x.m_g);
  EXPECT_EQ(m.x.nu_m, n.x.nu_m);
  EXPECT_EQ(m.imu.gyro_rad_s, n.imu.gyro_rad_s);
  EXPECT_EQ(m.dx, n.dx);
  EXPECT_EQ(m.D, n.D);
  EXPECT_EQ(m.G, n.G);
}

TEST(SmootherStore, RowsComeBackAsWrittenAcrossBlocksAndTheFileGoes) {
  const std::string path = store_tmp("rows");
  {
    RowFile f(path, 5, 16); // 16 rows a block: 100 rows span 7 blocks, the last one short
    for (int i = 0; i < 100; ++i) {
      const double row[5] = {static_cast<double>(i), i * 0.5, -i * 1.0, 1e300, -0.0};
      f.append(row);
    }
    EXPECT_EQ(f.size(), 100u);
    EXPECT_EQ(f.bytes(), 100u * 5u * sizeof(double));
    double row[5];
    for (std::size_t i = 100; i-- > 0;) { // the backward pass's order
      f.read(i, row);
      ASSERT_EQ(row[0], static_cast<double>(i));
      ASSERT_EQ(row[2], -static_cast<double>(i));
    }
    for (std::size_t i : {3u, 97u, 16u, 15u, 0u, 99u}) { // and any other
      f.read(i, row);
      ASSERT_EQ(row[1], 0.5 * static_cast<double>(i));
    }
    EXPECT_THROW(f.read(100, row), Error);
    EXPECT_THROW(f.append(row), Error); // the appending ended with the first read
    EXPECT_TRUE(std::filesystem::exists(path));
  }
  EXPECT_FALSE(std::filesystem::exists(path));
}

TEST(SmootherStore, AFileThatCannotBeMadeWrittenOrReadIsAFileError) {
  EXPECT_THROW(RowFile("/nonexistent-dir/x.bin", 4), FileError);
  // A full disk: /dev/full takes the open and fails every write.
  if (std::filesystem::exists("/dev/full")) {
    RowFile f("/dev/full", 4, 2);
    const double row[4] = {1, 2, 3, 4};
    f.append(row);
    EXPECT_THROW(f.append(row), FileError);
  }
  // A file cut short behind the store's back.
  const std::string path = store_tmp("short");
  RowFile f(path, 4, 2);
  const double row[4] = {1, 2, 3, 4};
  for (int i = 0; i < 6; ++i)
    f.append(row);
  double out[4];
  f.read(5, out); // flushes
  std::filesystem::resize_file(path, 3 * 4 * sizeof(double));
  EXPECT_THROW(f.read(3, out), FileError);
}

} // namespace
} // namespace asvnav::io
