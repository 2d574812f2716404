// io::NumericTable: the strict reader of the numeric CSV/whitespace tables (truth files, sensor
// logs, thrust tables), with and without a column subset.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

#include "asvnav/core/error.h"
#include "asvnav/io/numeric_table.h"

using namespace asvnav;

namespace {

// Runs f and returns the FileError's message ("" if nothing was thrown).
template <class F> std::string file_error(F f) {
  try {
    f();
  } catch (const FileError& e) {
    return e.what();
  }
  return "";
}

} // namespace

TEST(NumericTable, ReadsHeaderCommentsAndColumns) {
  const std::string text = "# a comment\n"
                           "t_s, x, y\n"
                           "0.0, 1.5, -2\n"
                           "\n"
                           "0.1, +2.5, 3e-3 # trailing comment\n";
  const io::NumericTable t = io::NumericTable::parse(text, "mem.csv");
  ASSERT_TRUE(t.has_header());
  EXPECT_EQ(t.rows(), 2u);
  EXPECT_EQ(t.cols(), 3u);
  EXPECT_EQ(t.column("x"), (std::vector<double>{1.5, 2.5}));
  EXPECT_EQ(t.column("y"), (std::vector<double>{-2.0, 3e-3}));
  EXPECT_EQ(t.line_of(1), 5u);
  const io::NumericTable w = io::NumericTable::parse("1 2\n3 4\n", "mem.txt");
  EXPECT_FALSE(w.has_header());
  EXPECT_EQ(w.column("2"), (std::vector<double>{2.0, 4.0}));
}

// Every separator split() knows gives the same table: commas (its memchr path), semicolons,
// tabs, a mix of those, and runs of spaces; blanks and '\r' around fields are dropped, and an
// empty field between separators is an error, not a skipped column.
TEST(NumericTable, SeparatorsAndBlanks) {
  const std::vector<std::string> texts = {
      "t,x,y\n0,1.5,-2\n1,2,3\n",
      "t;x;y\r\n0;1.5;-2\r\n1;2;3\r\n",
      "t\tx\ty\n0\t1.5\t-2\n1\t2\t3\n",
      "t, x;y\n 0 ,1.5 ;-2\r\n1;2\t3\n",
      "  t   x  y \n0 1.5   -2\r\n  1 2 3\n",
  };
  for (const std::string& text : texts) {
    const io::NumericTable t = io::NumericTable::parse(text, "sep.csv");
    ASSERT_EQ(t.cols(), 3u) << text;
    EXPECT_EQ(t.column("t"), (std::vector<double>{0.0, 1.0})) << text;
    EXPECT_EQ(t.column("x"), (std::vector<double>{1.5, 2.0})) << text;
    EXPECT_EQ(t.column("y"), (std::vector<double>{-2.0, 3.0})) << text;
  }
  for (const char* bad : {"t,x,y\n0, ,2\n", "t;x;y\n0;;2\n", "t,x,y\n0,1,2,\n"})
    EXPECT_NE(file_error([&] { (void)io::NumericTable::parse(bad, "sep.csv"); }), "") << bad;
}

// Long lines take split()'s 16-character pass: a separator other than a comma anywhere in the
// line (past the first 16 characters too) sends it to the general loops, and commas on either
// side of a 16-character boundary, in the tail and at the ends are all found.
TEST(NumericTable, LongLinesAndSeparatorsPastTheFirst16Characters) {
  const std::string head = "time_seconds_abc,position_x_long,y\n";
  const std::vector<std::string> rows = {
      "0.000000000000001,1.25,-2\n",           // a comma at character 17
      "1.00000000000000,2.5,3.000000000001\n", // a comma at character 16
      "2 , 3.75\t4\r\n",                       // short, a tab: general loops
  };
  std::string text = head;
  for (const std::string& r : rows)
    text += r;
  const io::NumericTable t = io::NumericTable::parse(text, "long.csv");
  ASSERT_EQ(t.cols(), 3u);
  EXPECT_EQ(t.column("time_seconds_abc"), (std::vector<double>{1e-15, 1.0, 2.0}));
  EXPECT_EQ(t.column("position_x_long"), (std::vector<double>{1.25, 2.5, 3.75}));
  EXPECT_EQ(t.column("y"), (std::vector<double>{-2.0, 3.000000000001, 4.0}));
  // A semicolon or a tab after the first 16 characters of a line with commas, inside a whole
  // block of 16 (characters 16-31) and in the tail.
  const io::NumericTable u = io::NumericTable::parse(
      "aaaaaaaaaaaaaaaaaaaa,b;cccccccccccccccc\n1.00000000000000000,2;3.0000000000000000\n"
      "4,5.000000000000000000\t6.00000000000000\n7.000000000000000000,8;9\n",
      "mixed.csv");
  ASSERT_EQ(u.cols(), 3u);
  EXPECT_EQ(u.column("b"), (std::vector<double>{2.0, 5.0, 8.0}));
  EXPECT_EQ(u.column("cccccccccccccccc"), (std::vector<double>{3.0, 6.0, 9.0}));
  // A long line without any separator is one field; an empty field past character 16 and a
  // trailing comma are errors.
  const io::NumericTable one =
      io::NumericTable::parse("a_single_long_column_name\n12345678901234567890\n", "one.csv");
  EXPECT_EQ(one.column("a_single_long_column_name"), (std::vector<double>{12345678901234567890.0}));
  EXPECT_NE(
      file_error([] { (void)io::NumericTable::parse("t,x,y\n0.0000000000000001,,2\n", "e.csv"); }),
      "");
  EXPECT_NE(file_error(
                [] { (void)io::NumericTable::parse("t,x,y\n0.0000000000000001,1,2,\n", "e.csv"); }),
            "");
}

TEST(NumericTable, BadInputIsAFileErrorNamingTheLine) {
  const auto parse = [](const std::string& text) {
    return file_error([&] { (void)io::NumericTable::parse(text, "bad.csv"); });
  };
  EXPECT_NE(parse("t,x\n0,1\n1,abc\n").find("bad.csv:3: column 'x': 'abc'"), std::string::npos);
  EXPECT_NE(parse("t,x\n0,1\n1,nan\n").find("bad.csv:3"), std::string::npos);
  EXPECT_NE(parse("t,x\n0,1\n1,inf\n").find("not a finite number"), std::string::npos);
  EXPECT_NE(parse("t,x\n0,1,2\n").find("bad.csv:2: 3 values, expected 2"), std::string::npos);
  EXPECT_NE(parse("t,x\n0,\n").find("bad.csv:2"), std::string::npos);
  EXPECT_NE(parse("t,,x\n0,1,2\n").find("header column 2 has no name"), std::string::npos);
  EXPECT_NE(parse("t,x\n# only a comment\n").find("no data rows"), std::string::npos);
  EXPECT_NE(file_error([] { (void)io::NumericTable::read("/nonexistent/truth.csv"); }), "");
  const io::NumericTable t = io::NumericTable::parse("t,x\n0,1\n", "ok.csv");
  EXPECT_NE(file_error([&] { (void)t.column("z"); }).find("no column 'z' (columns: t, x)"),
            std::string::npos);
}

TEST(NumericTable, ColumnSubsetParsesOnlyThoseColumns) {
  const std::string text = "t_s,x,note,y\n"
                           "0,1,junk,2\n"
                           "1,3,,4\n";
  const std::vector<std::string> only = {"t_s", "y"};
  const io::NumericTable t = io::NumericTable::parse(text, "sub.csv", &only);
  EXPECT_EQ(t.rows(), 2u);
  EXPECT_EQ(t.column("t_s"), (std::vector<double>{0.0, 1.0}));
  EXPECT_EQ(t.column("y"), (std::vector<double>{2.0, 4.0}));
  // A column not asked for is not read, and asking for it later says so.
  EXPECT_NE(file_error([&] { (void)t.column("x"); }).find("column 'x' was not read"),
            std::string::npos);
  // The full read rejects the junk the subset skipped.
  EXPECT_NE(file_error([&] {
              (void)io::NumericTable::parse(text, "sub.csv");
            }).find("sub.csv:2: column 'note'"),
            std::string::npos);
  // The columns read stay strict, and every row still needs all its fields.
  EXPECT_NE(file_error([&] {
              (void)io::NumericTable::parse("t_s,x,y\n0,1,2\n1,2,oops\n", "s.csv", &only);
            }).find("s.csv:3: column 'y'"),
            std::string::npos);
  EXPECT_NE(file_error([&] {
              (void)io::NumericTable::parse("t_s,x,y\n0,1,2\n1,2\n", "s.csv", &only);
            }).find("s.csv:3: 2 values, expected 3"),
            std::string::npos);
}

// read() takes the file in blocks of 1 MiB: lines that straddle a block, a line longer than a
// block, a last line without its newline, and the line numbers of errors past the first block
// are as parse() of the whole text gives them.
TEST(NumericTable, ReadsAFileInBlocksAsParseReadsItsText) {
  const std::string path = ::testing::TempDir() + "/asvnav_numeric_table_blocks.csv";
  std::string text = "# " + std::string(1500000, 'x') + "\n"; // longer than a block
  text += "t_s,x,y\n";
  for (int i = 0; i < 120000; ++i) // about 2.6 MB: rows straddle block boundaries
    text +=
        std::to_string(i) + "," + std::to_string(0.25 * i) + ",-" + std::to_string(i % 7) + "\n";
  text += "120000,1.5,2"; // no newline at the end
  auto write = [&](const std::string& s) {
    std::FILE* f = std::fopen(path.c_str(), "wb");
    ASSERT_NE(f, nullptr);
    ASSERT_EQ(std::fwrite(s.data(), 1, s.size(), f), s.size());
    std::fclose(f);
  };
  write(text);
  const io::NumericTable a = io::NumericTable::read(path);
  const io::NumericTable b = io::NumericTable::parse(text, path);
  ASSERT_EQ(a.rows(), 120001u);
  EXPECT_EQ(a.rows(), b.rows());
  for (const char* c : {"t_s", "x", "y"})
    EXPECT_EQ(a.column(c), b.column(c)) << c;
  EXPECT_EQ(a.line_of(120000), b.line_of(120000));
  EXPECT_EQ(a.line_of(120000), 120003u);
  const std::vector<std::string> only = {"x"};
  EXPECT_EQ(io::NumericTable::read(path, only).column("x"), b.column("x"));
  // A bad value far past the first block: the message names its line.
  std::string bad = text;
  const std::string row = "\n99999,";
  bad.replace(bad.find(row) + row.size(), 1, "z");
  write(bad);
  EXPECT_NE(file_error([&] { (void)io::NumericTable::read(path); }).find(":100002: column 'x'"),
            std::string::npos);
  std::remove(path.c_str());
}
