#pragma once
// Numeric text tables for the analysis commands: a one-column text file or a CSV with a header
// row. Separators: comma, semicolon, tab or spaces; '#' starts a comment; blank lines are
// skipped. Every error names the file and line ("FILE:LINE: ...") and is a FileError.
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace asvnav::io {

class NumericTable {
public:
  /// Reads `path`. If the first non-comment line has a field that is not a number, it is the
  /// header (column names); otherwise columns are named "1", "2", ... Throws FileError if the
  /// file is absent, empty, has rows of different lengths or a non-numeric / non-finite value.
  static NumericTable read(const std::string& path);
  /// Reads only the named columns' values (the others are counted, for the row length, but not
  /// parsed or checked; column() of one of them throws FileError). For wide files of which a
  /// few columns are needed, such as a truth file.
  static NumericTable read(const std::string& path, const std::vector<std::string>& only);
  /// Same from text (`name` is used in messages); `only` as above, null for every column.
  static NumericTable parse(const std::string& text, const std::string& name,
                            const std::vector<std::string>* only = nullptr);

  std::size_t rows() const { return rows_; }
  std::size_t cols() const { return names_.size(); }
  const std::vector<std::string>& names() const { return names_; }
  bool has_header() const { return has_header_; }
  bool has(const std::string& name) const;
  /// Column by name; throws FileError "FILE: no column 'x' (columns: a, b)".
  const std::vector<double>& column(const std::string& name) const;
  /// The first of several accepted names (e.g. {"t_s", "time_s", "t"}).
  const std::vector<double>& column_any(const std::vector<std::string>& names) const;
  const std::vector<double>& column(std::size_t index) const;
  const std::string& file() const { return file_; }
  /// Line number (1-based, in the file) of data row `row`, for messages.
  std::size_t line_of(std::size_t row) const { return lines_.at(row); }

private:
  // Line-by-line parsing state of read() and parse().
  struct Parse {
    const std::vector<std::string>* only;
    std::size_t bytes; ///< input size, for the columns' reservation
    std::size_t lineno = 0;
    bool first = true;
    std::vector<std::string_view> fields;
  };
  static NumericTable read(const std::string& path, const std::vector<std::string>* only);
  void add_line(std::string_view line, Parse& st);

  std::string file_;
  std::vector<std::string> names_;
  std::vector<std::vector<double>> cols_;
  std::vector<char> parsed_; ///< per column: its values were read
  std::vector<std::size_t> lines_;
  std::size_t rows_ = 0;
  bool has_header_ = false;
};

/// Checks that a time column is strictly increasing and (if `uniform_rel_tol` > 0) uniformly
/// spaced within that relative tolerance of its median step; returns the median step [s].
/// Throws FileError naming the first offending row's line.
double check_time_column(const NumericTable& t, const std::vector<double>& time,
                         double uniform_rel_tol);

} // namespace asvnav::io
