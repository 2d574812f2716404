#include "asvnav/io/csv_writer.h"

#include "asvnav/core/error.h"
#include "asvnav/io/format_g9.h"

namespace asvnav::io {

CsvWriter::CsvWriter(const std::string& path, const std::vector<std::string>& columns)
    : path_(path), ncols_(columns.size()) {
  f_ = std::fopen(path.c_str(), "wb");
  if (!f_)
    throw FileError("cannot write '" + path + "'");
  std::string h;
  for (std::size_t i = 0; i < columns.size(); ++i)
    h += (i ? "," : "") + columns[i];
  h += '\n';
  std::fwrite(h.data(), 1, h.size(), f_);
  buf_.reserve(1 << 16);
}

CsvWriter::~CsvWriter() {
  try {
    close();
  } catch (...) {
  }
}

void CsvWriter::row(const std::vector<double>& values) {
  row(values.data(), values.size());
}

void CsvWriter::row(const double* values, std::size_t n) {
  if (n != ncols_)
    throw Error("CSV '" + path_ + "': row has " + std::to_string(n) + " values, header has " +
                std::to_string(ncols_));
  // Each number takes at most 16 characters and its comma or newline one more; to_chars_g9 may
  // write 2 bytes past that.
  const std::size_t at = buf_.size();
  buf_.resize(at + 17 * n + 2);
  char* p = buf_.data() + at;
  char* const end = buf_.data() + buf_.size();
  for (std::size_t i = 0; i < n; ++i) {
    p = to_chars_g9(p, end, values[i]).ptr;
    *p++ = i + 1 < n ? ',' : '\n';
  }
  if (n == 0)
    *p++ = '\n';
  buf_.resize(static_cast<std::size_t>(p - buf_.data()));
  if (buf_.size() > (1 << 16) - 512) {
    std::fwrite(buf_.data(), 1, buf_.size(), f_);
    buf_.clear();
  }
}

void CsvWriter::close() {
  if (!f_)
    return;
  if (!buf_.empty())
    std::fwrite(buf_.data(), 1, buf_.size(), f_);
  buf_.clear();
  const bool bad = std::ferror(f_) != 0;
  std::fclose(f_);
  f_ = nullptr;
  if (bad)
    throw FileError("error writing '" + path_ + "'");
}

} // namespace asvnav::io
