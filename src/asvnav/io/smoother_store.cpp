#include "asvnav/io/smoother_store.h"

#include <cerrno>
#include <cstring>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>

#include "asvnav/core/error.h"

namespace asvnav::io {

namespace {
std::string why() {
  return std::strerror(errno);
}
} // namespace

RowFile::RowFile(std::string path, std::size_t width, std::size_t block_rows)
    : path_(std::move(path)), width_(width), block_rows_(block_rows) {
  if (width_ == 0 || block_rows_ == 0)
    throw Error("RowFile: zero width or block size");
  f_ = std::fopen(path_.c_str(), "w+b");
  if (!f_)
    throw FileError("cannot create " + path_ + ": " + why());
  struct stat st {};
  regular_ = ::fstat(::fileno(f_), &st) == 0 && S_ISREG(st.st_mode);
  buf_.reserve(width_ * block_rows_);
}

RowFile::~RowFile() {
  if (f_)
    std::fclose(f_);
  if (regular_) // not a device given as the path
    ::unlink(path_.c_str());
}

void RowFile::flush() {
  if (buf_.empty())
    return;
  if (std::fwrite(buf_.data(), sizeof(double), buf_.size(), f_) != buf_.size() ||
      std::fflush(f_) != 0)
    throw FileError("cannot write " + path_ + ": " + why());
  buf_.clear();
}

void RowFile::append(const double* row) {
  if (reading_)
    throw Error("RowFile " + path_ + ": append after read");
  buf_.insert(buf_.end(), row, row + width_);
  ++rows_;
  if (buf_.size() >= width_ * block_rows_)
    flush();
}

void RowFile::read(std::size_t i, double* row) {
  if (i >= rows_)
    throw Error("RowFile " + path_ + ": row " + std::to_string(i) + " of " + std::to_string(rows_));
  if (!reading_) {
    flush();
    reading_ = true;
  }
  const std::size_t b = i / block_rows_;
  if (b != block_) {
    const std::size_t first = b * block_rows_;
    const std::size_t n = std::min(block_rows_, rows_ - first);
    buf_.resize(n * width_);
    const auto offset = static_cast<off_t>(first * width_ * sizeof(double));
    if (::fseeko(f_, offset, SEEK_SET) != 0 ||
        std::fread(buf_.data(), sizeof(double), buf_.size(), f_) != buf_.size())
      throw FileError("cannot read " + path_ + " (rows " + std::to_string(first) +
                      "..): " + (std::ferror(f_) ? why() : "the file is shorter than written"));
    block_ = b;
  }
  const double* src = buf_.data() + (i - b * block_rows_) * width_;
  std::copy(src, src + width_, row);
}

namespace {
template <class T> void put_bits(double*& out, T v) {
  static_assert(sizeof(T) <= sizeof(double));
  double d = 0.0;
  std::memcpy(&d, &v, sizeof(T));
  *out++ = d;
}
template <class T> T get_bits(const double*& in) {
  T v{};
  std::memcpy(&v, in++, sizeof(T));
  return v;
}
template <class M> void put(double*& out, const M& m) {
  for (int i = 0; i < m.size(); ++i)
    *out++ = m(i);
}
template <class M> void get(const double*& in, M& m) {
  for (int i = 0; i < m.size(); ++i)
    m(i) = *in++;
}
} // namespace

void pack_node(const filter::SmootherNode& n, double* out) {
  double* p = out;
  put_bits(p, n.t_ns);
  put_bits(p, n.t_next_ns);
  put_bits(p, static_cast<std::int64_t>(n.mode));
  put(p, n.x.p_n);
  put(p, n.x.v_n);
  put(p, n.x.q_nb.coeffs());
  put(p, n.x.b_g);
  put(p, n.x.b_a);
  put(p, n.x.c_n);
  put(p, n.x.nu_m);
  put(p, n.x.a_m);
  put(p, n.x.k_g);
  put(p, n.x.m_g);
  put(p, n.x.e_g);
  put_bits(p, n.imu.t_ns);
  put(p, n.imu.gyro_rad_s);
  put(p, n.imu.accel_m_s2);
  put(p, n.dx);
  for (int i = 0; i < filter::kInsErrorDim; ++i)
    for (int j = i; j < filter::kInsErrorDim; ++j)
      *p++ = n.D(i, j);
  put(p, n.G);
  if (static_cast<std::size_t>(p - out) != kPackedNodeSize)
    throw Error("pack_node: layout out of step with kPackedNodeSize");
}

void unpack_node(const double* in, filter::SmootherNode& n) {
  const double* p = in;
  n.t_ns = get_bits<TimeNs>(p);
  n.t_next_ns = get_bits<TimeNs>(p);
  n.mode = static_cast<filter::Mode>(get_bits<std::int64_t>(p));
  get(p, n.x.p_n);
  get(p, n.x.v_n);
  get(p, n.x.q_nb.coeffs());
  get(p, n.x.b_g);
  get(p, n.x.b_a);
  get(p, n.x.c_n);
  get(p, n.x.nu_m);
  get(p, n.x.a_m);
  get(p, n.x.k_g);
  get(p, n.x.m_g);
  get(p, n.x.e_g);
  n.imu.t_ns = get_bits<TimeNs>(p);
  get(p, n.imu.gyro_rad_s);
  get(p, n.imu.accel_m_s2);
  get(p, n.dx);
  for (int i = 0; i < filter::kInsErrorDim; ++i)
    for (int j = i; j < filter::kInsErrorDim; ++j)
      n.D(i, j) = n.D(j, i) = *p++;
  get(p, n.G);
}

} // namespace asvnav::io
