#pragma once
// Disk storage for the smoother (`asvnav smooth`, docs/filter.md, "The smoother"): the forward
// pass's nodes are appended in time order and the backward pass reads them from the last to the
// first, one block of rows in memory at a time, so memory stays bounded whatever the length of
// the recording; the file holds about 12.2 kB per node (10 nodes a second by default: 10.6 GB for
// 24 h, about four fifths of the size of the recording itself).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "asvnav/filter/smoother.h"

namespace asvnav::io {

/// A file of rows of `width` doubles: append in order, then read in any order (in blocks of
/// `block_rows` rows). The file (if a regular file) is removed when the object goes.
class RowFile {
public:
  /// Creates (or truncates) `path`; throws FileError if it cannot.
  RowFile(std::string path, std::size_t width, std::size_t block_rows = 256);
  ~RowFile();
  RowFile(const RowFile&) = delete;
  RowFile& operator=(const RowFile&) = delete;

  /// Appends a row of width() values; throws FileError on a write error (a full disk).
  void append(const double* row);
  /// Row i (< size()) into `row`: from the block in memory, or after reading its block. The
  /// first read ends the appending. Throws FileError on a read error or a short file.
  void read(std::size_t i, double* row);

  std::size_t size() const { return rows_; }
  std::size_t width() const { return width_; }
  std::uint64_t bytes() const {
    return static_cast<std::uint64_t>(rows_) * width_ * sizeof(double);
  }
  const std::string& path() const { return path_; }

private:
  void flush();
  std::string path_;
  std::size_t width_, block_rows_;
  std::FILE* f_ = nullptr;
  std::size_t rows_ = 0;
  std::vector<double> buf_;      ///< the rows not yet written, or the block read
  std::size_t block_ = SIZE_MAX; ///< the block in buf_ when reading
  bool reading_ = false;
  bool regular_ = false; ///< a regular file (removed at the end)
};

/// The number of doubles a node takes (pack_node).
inline constexpr std::size_t kPackedNodeSize =
    3 + 32 + 7 + filter::kInsErrorDim + filter::kInsErrorDim * (filter::kInsErrorDim + 1) / 2 +
    filter::kInsErrorDim * filter::kInsErrorDim;
/// A node as kPackedNodeSize doubles (the times' and the mode's bits as they are; D's upper
/// triangle) and back, exactly.
void pack_node(const filter::SmootherNode& n, double* out);
void unpack_node(const double* in, filter::SmootherNode& n);

} // namespace asvnav::io
