#pragma once
// The partial result of one shard of a sharded Monte Carlo study (eval/shard.h,
// docs/evaluation.md "Sharded studies"): DIR/partial.bin, a binary file of
//   "ASVNAV-MC-PART01" (16 bytes), the header block, one block per run, the trailer,
// where a block is its length in bytes (u64) and its content, and the trailer is a block of
// length 0, the number of runs (u64) and "MCP-END1" (8 bytes). Integers are unsigned 64-bit
// little-endian (the NIS counts u32), doubles their IEEE-754 bits as such an integer (lossless: the
// merge reduces the very numbers the unsharded study reduces), strings and arrays a u64 count and
// their elements. A run block holds the run's index and its eval::RunRecord, every array at every
// evaluation epoch: a run costs 8 bytes per channel and epoch, what StudyAccumulator keeps of it in
// memory. The file is written as DIR/partial.bin.part and renamed when the shard's last run is in,
// so a shard that is killed leaves no partial.bin and the merge reports it missing.
#include <cstdint>
#include <fstream>
#include <string>
#include <string_view>

#include "asvnav/eval/shard.h"
#include "asvnav/eval/study.h"

namespace asvnav::io {

/// Everything a partial result holds besides its runs: the shard header the merge checks and
/// the facts the merged outputs need.
struct PartialHeader {
  eval::ShardHeader shard;
  std::string scenario_name;
  std::string scenario_file;
  double duration_s = 0.0;
  std::uint64_t seed = 0;
  std::string config_used_yaml; ///< config.used.yaml of the study as a whole (no shard)
};

/// The 64-bit FNV-1a hash of `text` (Fowler, Noll, Vo; offset basis 0xcbf29ce484222325, prime
/// 0x100000001b3): the study fingerprint of a text that describes the study. It tells studies
/// apart that differ by mistake; it is no protection against forgery.
std::uint64_t fnv1a64(std::string_view text);

/// DIR/partial.bin.
std::string partial_path(const std::string& dir);

/// Writes a shard's partial result run by run.
class PartialWriter {
public:
  /// Creates DIR/partial.bin.part (DIR must exist) and writes the header. Throws FileError.
  PartialWriter(const std::string& dir, const PartialHeader& header);
  /// Removes DIR/partial.bin.part unless finish() was called.
  ~PartialWriter();
  PartialWriter(const PartialWriter&) = delete;
  PartialWriter& operator=(const PartialWriter&) = delete;

  /// Appends run `index`.
  void add(std::size_t index, const eval::RunRecord& r);
  /// Writes the trailer and renames the file to DIR/partial.bin; returns its size in bytes.
  std::uint64_t finish();
  /// Bytes written so far: the header, and the runs added.
  std::uint64_t header_bytes() const { return header_bytes_; }
  std::uint64_t run_bytes() const { return run_bytes_; }

private:
  std::string tmp_, path_;
  std::ofstream f_;
  std::uint64_t runs_ = 0, header_bytes_ = 0, run_bytes_ = 0;
  bool finished_ = false;
};

/// Reads a shard's partial result.
class PartialReader {
public:
  /// Opens DIR/partial.bin and reads its header; checks that the file is complete (its trailer
  /// counts the shard's runs). Throws FileError for an absent, truncated or foreign file (an
  /// absent one with DIR/partial.bin.part beside it: the shard did not finish).
  explicit PartialReader(const std::string& dir);
  const PartialHeader& header() const { return header_; }
  /// The next run's record; throws FileError unless it is run `index`.
  eval::RunRecord next(std::size_t index);

private:
  std::string path_;
  std::ifstream f_;
  PartialHeader header_;
};

} // namespace asvnav::io
