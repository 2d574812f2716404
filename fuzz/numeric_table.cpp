// libFuzzer target: io::NumericTable::parse, the strict reader of truth files, sensor logs and
// thrust tables, on arbitrary text. Either it throws FileError, or every column has one value
// per row, all finite, a row's line number increases, and a column subset parses to the same
// values as the full table.
#include <cmath>
#include <string>
#include <vector>

#include "asvnav/core/error.h"
#include "asvnav/io/numeric_table.h"
#include "fuzz_check.h"

using asvnav::fuzz::check;
using asvnav::io::NumericTable;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  NumericTable t;
  try {
    t = NumericTable::parse(text, "fuzz.csv");
  } catch (const asvnav::FileError&) {
    return 0;
  }
  check(t.rows() > 0 && t.cols() > 0);
  for (std::size_t c = 0; c < t.cols(); ++c) {
    const std::vector<double>& col = t.column(c);
    check(col.size() == t.rows());
    for (double v : col)
      check(std::isfinite(v));
  }
  for (std::size_t r = 1; r < t.rows(); ++r)
    check(t.line_of(r) > t.line_of(r - 1));
  // The first and last columns only: the same rows and values.
  std::vector<std::string> only = {t.names().front(), t.names().back()};
  const NumericTable s = NumericTable::parse(text, "fuzz.csv", &only);
  check(s.rows() == t.rows());
  for (const std::string& n : only)
    check(s.column(n) == t.column(n));
  return 0;
}
