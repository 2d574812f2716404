// Sharding of a Monte Carlo study (eval/shard.h): which runs a shard has, "K/N", and the checks
// of a merge's shard set.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "asvnav/core/error.h"
#include "asvnav/eval/shard.h"

using namespace asvnav;
using namespace asvnav::eval;

namespace {

ShardHeader shard_header(std::size_t k, std::size_t n, std::uint64_t fingerprint = 7) {
  ShardHeader h;
  h.fingerprint = fingerprint;
  h.shard = {k, n};
  h.runs = 10;
  h.epochs = 301;
  return h;
}

std::string message_of(const std::vector<ShardHeader>& h) {
  std::vector<std::string> names;
  for (std::size_t i = 0; i < h.size(); ++i)
    names.push_back("dir" + std::to_string(i));
  try {
    check_shards(h, names);
  } catch (const UsageError& e) {
    return e.what();
  }
  return {};
}

} // namespace

TEST(Shard, RunsOfAShardAreThoseOfItsResidue) {
  EXPECT_EQ(shard_runs(0, 10, {1, 3}), (std::vector<std::size_t>{1, 4, 7}));
  EXPECT_EQ(shard_runs(0, 10, {0, 1}).size(), 10u);
  EXPECT_TRUE(shard_runs(0, 2, {2, 3}).empty());
  EXPECT_EQ(shard_runs(5, 1, {0, 1}), (std::vector<std::size_t>{5})); // a run replayed alone
  // Every run is in exactly one shard.
  std::vector<int> seen(23, 0);
  for (std::size_t k = 0; k < 7; ++k)
    for (std::size_t i : shard_runs(0, 23, {k, 7}))
      ++seen[i];
  for (int s : seen)
    EXPECT_EQ(s, 1);
}

TEST(Shard, ParsesKOverN) {
  const Shard s = parse_shard("2/7", "--shard");
  EXPECT_EQ(s.index, 2u);
  EXPECT_EQ(s.count, 7u);
  for (const char* bad : {"7/7", "1/0", "-1/3", "1", "a/3", "1/3x", "/3", "1/", "1/+3"})
    EXPECT_THROW(parse_shard(bad, "--shard"), UsageError) << bad;
}

TEST(Shard, CompleteSetGivesThePositionOfEachShard) {
  const std::vector<ShardHeader> h{shard_header(2, 3), shard_header(0, 3), shard_header(1, 3)};
  EXPECT_EQ(check_shards(h, {"a", "b", "c"}), (std::vector<std::size_t>{1, 2, 0}));
}

TEST(Shard, IncompleteOrMixedSetsAreRefused) {
  EXPECT_NE(message_of({shard_header(0, 4), shard_header(2, 4)}).find("missing shard 1/4, 3/4"),
            std::string::npos);
  EXPECT_NE(message_of({shard_header(0, 2), shard_header(0, 2)}).find("dir0 and dir1 are both"),
            std::string::npos);
  EXPECT_NE(message_of({shard_header(0, 2), shard_header(1, 2, 8)}).find("different studies"),
            std::string::npos);
  ShardHeader other_runs = shard_header(1, 2);
  other_runs.runs = 11;
  EXPECT_NE(message_of({shard_header(0, 2), other_runs}).find("different studies"),
            std::string::npos);
  EXPECT_NE(message_of({shard_header(0, 2), shard_header(1, 3)}).find("numbers of shards"),
            std::string::npos);
  EXPECT_NE(message_of({}).find("no shard"), std::string::npos);
}
