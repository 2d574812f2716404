#include "asvnav/io/numeric_table.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string_view>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "asvnav/core/error.h"
#include "asvnav/io/output.h"

namespace asvnav::io {

namespace {

// Fields of one line as views into it (no copies: truth files have 10^5 lines). Separators are
// ',', ';' and tab, or runs of spaces when the line has none of those; spaces and '\r' around a
// field are dropped. Plain character tests: string_view's find_first_not_of calls memchr for
// every character it looks at, which made this most of reading a truth file.
void split(std::string_view line, std::vector<std::string_view>& out) {
  out.clear();
  const char* const s = line.data();
  const std::size_t n = line.size();
  auto blank = [](char c) { return c == ' ' || c == '\r'; };
  std::size_t start = 0;
  auto flush = [&](std::size_t end, bool keep_empty) {
    std::size_t b = start, e = end;
    while (b < e && blank(s[b]))
      ++b;
    while (e > b && blank(s[e - 1]))
      --e;
    if (e > b || keep_empty)
      out.emplace_back(s + b, e - b);
    start = end + 1;
  };
#if defined(__SSE2__)
  // Commas only (every CSV asvnav writes), 16 characters at a time: the commas' bit mask gives
  // the fields, and a ';' or tab anywhere sends the line to the general loops below (a memchr
  // call per field).
  {
    const __m128i comma = _mm_set1_epi8(','), semi = _mm_set1_epi8(';'), tab = _mm_set1_epi8('\t');
    bool other = false;
    std::size_t k = 0;
    for (; k + 16 <= n && !other; k += 16) {
      const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(s + k));
      other = _mm_movemask_epi8(_mm_or_si128(_mm_cmpeq_epi8(v, semi), _mm_cmpeq_epi8(v, tab)));
      for (auto m = static_cast<unsigned>(_mm_movemask_epi8(_mm_cmpeq_epi8(v, comma)));
           m != 0 && !other; m &= m - 1)
        flush(k + static_cast<std::size_t>(__builtin_ctz(m)), true);
    }
    for (; k < n && !other; ++k) {
      other = s[k] == ';' || s[k] == '\t';
      if (s[k] == ',' && !other)
        flush(k, true);
    }
    if (!other && !out.empty()) {
      flush(n, true);
      return;
    }
    out.clear();
    start = 0;
  }
#endif
  auto is_sep = [](char c) { return c == ',' || c == ';' || c == '\t'; };
  bool any_sep_char = false;
  for (std::size_t k = 0; k < n && !any_sep_char; ++k)
    any_sep_char = is_sep(s[k]);
  if (any_sep_char && !std::memchr(s, ';', n) && !std::memchr(s, '\t', n)) {
    // Commas only (every CSV asvnav writes): memchr finds each one.
    for (const char* c = s; (c = static_cast<const char*>(std::memchr(c, ',', n - (c - s)))); ++c)
      flush(static_cast<std::size_t>(c - s), true);
  } else if (any_sep_char) {
    for (std::size_t k = 0; k < n; ++k)
      if (is_sep(s[k]))
        flush(k, true);
  } else {
    for (std::size_t k = 0; k < n; ++k)
      if (s[k] == ' ')
        flush(k, false);
  }
  flush(n, any_sep_char);
}

bool to_number(std::string_view s, double& v) {
  if (s.empty())
    return false;
  const char* b = s.data();
  const char* e = s.data() + s.size();
  if (*b == '+')
    ++b;
  auto r = std::from_chars(b, e, v);
  return r.ec == std::errc() && r.ptr == e;
}

} // namespace

NumericTable NumericTable::read(const std::string& path) {
  return read(path, nullptr);
}

NumericTable NumericTable::read(const std::string& path, const std::vector<std::string>& only) {
  return read(path, &only);
}

NumericTable NumericTable::read(const std::string& path, const std::vector<std::string>* only) {
  // In blocks of 128 KiB, one buffer for the whole file: reading a file whole would first touch
  // as much fresh memory as the file is large, and a block of this size stays in the cache.
  const FilePtr file(open_or_throw(path, "rb"));
  std::FILE* f = file.get();
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  NumericTable t;
  t.file_ = path;
  Parse st{only, ec ? 0 : static_cast<std::size_t>(size), 0, true, {}};
  std::vector<char> buf(std::size_t{1} << 17);
  std::size_t have = 0;
  for (;;) {
    if (have == buf.size())
      buf.resize(2 * buf.size()); // a line longer than the buffer
    const std::size_t got = std::fread(buf.data() + have, 1, buf.size() - have, f);
    if (got == 0) {
      if (std::ferror(f))
        throw FileError("cannot read '" + path + "'");
      break;
    }
    have += got;
    std::size_t pos = 0;
    for (;;) {
      const void* nl = std::memchr(buf.data() + pos, '\n', have - pos);
      if (!nl)
        break;
      const auto end = static_cast<std::size_t>(static_cast<const char*>(nl) - buf.data());
      t.add_line(std::string_view(buf.data() + pos, end - pos), st);
      pos = end + 1;
    }
    std::memmove(buf.data(), buf.data() + pos, have - pos);
    have -= pos;
  }
  if (have > 0)
    t.add_line(std::string_view(buf.data(), have), st);
  if (t.rows_ == 0)
    throw FileError(path + ": no data rows");
  return t;
}

NumericTable NumericTable::parse(const std::string& text, const std::string& name,
                                 const std::vector<std::string>* only) {
  NumericTable t;
  t.file_ = name;
  Parse st{only, text.size(), 0, true, {}};
  for (std::size_t pos = 0; pos < text.size();) {
    const std::size_t nl = text.find('\n', pos);
    const std::size_t end = nl == std::string::npos ? text.size() : nl;
    t.add_line(std::string_view(text.data() + pos, end - pos), st);
    pos = end + 1;
  }
  if (t.rows_ == 0)
    throw FileError(name + ": no data rows");
  return t;
}

void NumericTable::add_line(std::string_view line, Parse& st) {
  const std::string& name = file_;
  const std::size_t lineno = ++st.lineno;
  const auto hash = line.find('#');
  if (hash != std::string_view::npos)
    line = line.substr(0, hash);
  if (line.find_first_not_of(" \t\r,;") == std::string_view::npos)
    return;
  std::vector<std::string_view>& fields = st.fields;
  split(line, fields);
  if (st.first) {
    st.first = false;
    bool numeric = true;
    double v;
    for (const auto& fl : fields)
      numeric = numeric && to_number(fl, v);
    if (!numeric) {
      has_header_ = true;
      for (std::size_t i = 0; i < fields.size(); ++i) {
        if (fields[i].empty())
          throw FileError(name + ":" + std::to_string(lineno) + ": header column " +
                          std::to_string(i + 1) + " has no name");
        names_.emplace_back(fields[i]);
      }
    } else {
      for (std::size_t i = 0; i < fields.size(); ++i)
        names_.push_back(std::to_string(i + 1));
    }
    cols_.resize(names_.size());
    parsed_.resize(names_.size(), 1);
    if (st.only)
      for (std::size_t i = 0; i < names_.size(); ++i)
        parsed_[i] = std::find(st.only->begin(), st.only->end(), names_[i]) != st.only->end();
    // Room for the rows the rest of the input can hold at about this line's length (reserved,
    // not touched: the columns grow without copies), at most 2^22 rows (32 MB a column), so an
    // odd first line in a huge file cannot ask for more memory than the rows could need.
    const std::size_t est = std::min<std::size_t>(
        st.bytes / std::max<std::size_t>(1, line.size() + 1) * 5 / 4 + 16, std::size_t{1} << 22);
    for (std::size_t i = 0; i < names_.size(); ++i)
      if (parsed_[i])
        cols_[i].reserve(est);
    lines_.reserve(est);
    if (has_header_)
      return;
  }
  if (fields.size() != names_.size())
    throw FileError(name + ":" + std::to_string(lineno) + ": " + std::to_string(fields.size()) +
                    " values, expected " + std::to_string(names_.size()));
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (!parsed_[i])
      continue;
    double v;
    if (!to_number(fields[i], v) || !std::isfinite(v))
      throw FileError(name + ":" + std::to_string(lineno) + ": column '" + names_[i] + "': '" +
                      std::string(fields[i]) + "' is not a finite number");
    cols_[i].push_back(v);
  }
  lines_.push_back(lineno);
  ++rows_;
}

bool NumericTable::has(const std::string& n) const {
  return std::find(names_.begin(), names_.end(), n) != names_.end();
}

const std::vector<double>& NumericTable::column(const std::string& n) const {
  const auto it = std::find(names_.begin(), names_.end(), n);
  if (it == names_.end()) {
    std::string all;
    for (const auto& s : names_)
      all += (all.empty() ? "" : ", ") + s;
    throw FileError(file_ + ": no column '" + n + "' (columns: " + all + ")");
  }
  return column(static_cast<std::size_t>(it - names_.begin()));
}

const std::vector<double>& NumericTable::column_any(const std::vector<std::string>& ns) const {
  for (const auto& n : ns)
    if (has(n))
      return column(n);
  std::string want, all;
  for (const auto& s : ns)
    want += (want.empty() ? "" : " or ") + ("'" + s + "'");
  for (const auto& s : names_)
    all += (all.empty() ? "" : ", ") + s;
  throw FileError(file_ + ": no column " + want + " (columns: " + all + ")");
}

const std::vector<double>& NumericTable::column(std::size_t index) const {
  if (index >= cols_.size())
    throw FileError(file_ + ": has " + std::to_string(cols_.size()) + " columns, column " +
                    std::to_string(index + 1) + " requested");
  if (!parsed_[index])
    throw FileError(file_ + ": column '" + names_[index] + "' was not read");
  return cols_[index];
}

double check_time_column(const NumericTable& t, const std::vector<double>& time,
                         double uniform_rel_tol) {
  if (time.size() < 2)
    throw FileError(t.file() + ": needs at least 2 time samples");
  std::vector<double> dt(time.size() - 1);
  for (std::size_t i = 0; i + 1 < time.size(); ++i) {
    dt[i] = time[i + 1] - time[i];
    if (!(dt[i] > 0.0))
      throw FileError(t.file() + ":" + std::to_string(t.line_of(i + 1)) +
                      ": time does not increase (" + std::to_string(time[i]) + " -> " +
                      std::to_string(time[i + 1]) + ")");
  }
  std::vector<double> s = dt;
  std::nth_element(s.begin(), s.begin() + static_cast<long>(s.size() / 2), s.end());
  const double med = s[s.size() / 2];
  if (uniform_rel_tol > 0.0)
    for (std::size_t i = 0; i < dt.size(); ++i)
      if (std::fabs(dt[i] - med) > uniform_rel_tol * med)
        throw FileError(t.file() + ":" + std::to_string(t.line_of(i + 1)) + ": time step " +
                        std::to_string(dt[i]) + " s differs from the median " +
                        std::to_string(med) + " s (non-uniform sampling)");
  return med;
}

} // namespace asvnav::io
