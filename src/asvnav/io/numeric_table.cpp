#include "asvnav/io/numeric_table.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <string_view>

#include "asvnav/core/error.h"
#include "asvnav/io/output.h"

namespace asvnav::io {

namespace {

// Fields of one line as views into it (no copies: truth files have 10^5 lines).
void split(std::string_view line, std::vector<std::string_view>& out) {
  out.clear();
  const bool any_sep_char = line.find_first_of(",;\t") != std::string_view::npos;
  std::size_t start = 0;
  auto flush = [&](std::size_t end, bool keep_empty) {
    std::string_view f = line.substr(start, end - start);
    const auto b = f.find_first_not_of(" \r");
    const auto e = f.find_last_not_of(" \r");
    f = b == std::string_view::npos ? std::string_view{} : f.substr(b, e - b + 1);
    if (!f.empty() || keep_empty)
      out.push_back(f);
    start = end + 1;
  };
  for (std::size_t k = 0; k < line.size(); ++k) {
    const char ch = line[k];
    if (ch == ',' || ch == ';' || ch == '\t')
      flush(k, true);
    else if (ch == ' ' && !any_sep_char)
      flush(k, false);
  }
  flush(line.size(), any_sep_char);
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
  return parse(read_text(path), path);
}

NumericTable NumericTable::read(const std::string& path, const std::vector<std::string>& only) {
  return parse(read_text(path), path, &only);
}

NumericTable NumericTable::parse(const std::string& text, const std::string& name,
                                 const std::vector<std::string>* only) {
  NumericTable t;
  t.file_ = name;
  std::size_t lineno = 0;
  bool first = true;
  std::vector<std::string_view> fields;
  for (std::size_t pos = 0; pos < text.size();) {
    const std::size_t nl = text.find('\n', pos);
    const std::size_t end = nl == std::string::npos ? text.size() : nl;
    std::string_view line(text.data() + pos, end - pos);
    pos = end + 1;
    ++lineno;
    const auto hash = line.find('#');
    if (hash != std::string_view::npos)
      line = line.substr(0, hash);
    if (line.find_first_not_of(" \t\r,;") == std::string_view::npos)
      continue;
    split(line, fields);
    if (first) {
      first = false;
      bool numeric = true;
      double v;
      for (const auto& fl : fields)
        numeric = numeric && to_number(fl, v);
      if (!numeric) {
        t.has_header_ = true;
        for (std::size_t i = 0; i < fields.size(); ++i) {
          if (fields[i].empty())
            throw FileError(name + ":" + std::to_string(lineno) + ": header column " +
                            std::to_string(i + 1) + " has no name");
          t.names_.emplace_back(fields[i]);
        }
      } else {
        for (std::size_t i = 0; i < fields.size(); ++i)
          t.names_.push_back(std::to_string(i + 1));
      }
      t.cols_.resize(t.names_.size());
      t.parsed_.resize(t.names_.size(), 1);
      if (only)
        for (std::size_t i = 0; i < t.names_.size(); ++i)
          t.parsed_[i] = std::find(only->begin(), only->end(), t.names_[i]) != only->end();
      if (t.has_header_)
        continue;
    }
    if (fields.size() != t.names_.size())
      throw FileError(name + ":" + std::to_string(lineno) + ": " + std::to_string(fields.size()) +
                      " values, expected " + std::to_string(t.names_.size()));
    for (std::size_t i = 0; i < fields.size(); ++i) {
      if (!t.parsed_[i])
        continue;
      double v;
      if (!to_number(fields[i], v) || !std::isfinite(v))
        throw FileError(name + ":" + std::to_string(lineno) + ": column '" + t.names_[i] + "': '" +
                        std::string(fields[i]) + "' is not a finite number");
      t.cols_[i].push_back(v);
    }
    t.lines_.push_back(lineno);
    ++t.rows_;
  }
  if (t.rows_ == 0)
    throw FileError(name + ": no data rows");
  return t;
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
