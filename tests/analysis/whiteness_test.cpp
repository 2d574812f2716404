// Whiteness statistics against R 4.2.2 (tests/data/stats/README.md), to 1e-8 relative.
#include "asvnav/analysis/whiteness.h"

#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "asvnav/core/error.h"
#include "asvnav/core/random.h"

using namespace asvnav;
using namespace asvnav::analysis;

namespace {

struct RefLag {
  std::size_t lag, fitdf;
  double lb_q, lb_p, bp_q = NAN, bp_p = NAN;
};
struct RefSet {
  std::size_t n = 0;
  std::vector<RefLag> lags;
  std::vector<double> acf;
  double bound = 0, jb = 0, jb_p = 0, skew = 0, kurt = 0;
};

// The number after the first "key = " in `line` (what the regex key\s*=\s*number matched;
// parsed by hand because GCC 12 under -fsanitize warns falsely inside <regex>).
double num(const std::string& line, const std::string& key_pattern) {
  std::string key; // callers pass regex-escaped keys such as "skew\\(biased\\)"
  for (char c : key_pattern)
    if (c != '\\')
      key += c;
  for (std::size_t pos = line.find(key); pos != std::string::npos; pos = line.find(key, pos + 1)) {
    std::size_t i = pos + key.size();
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i])))
      ++i;
    if (i >= line.size() || line[i] != '=')
      continue;
    ++i;
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i])))
      ++i;
    const char* begin = line.c_str() + i;
    char* end = nullptr;
    const double v = std::strtod(begin, &end);
    if (end != begin)
      return v;
  }
  ADD_FAILURE() << "no " << key << " in " << line;
  return NAN;
}

std::map<std::string, RefSet> read_reference() {
  std::ifstream in(std::string(ASVNAV_TEST_DATA_DIR) + "/stats/R_reference_lh.txt");
  EXPECT_TRUE(in.good());
  std::map<std::string, RefSet> sets;
  RefSet* cur = nullptr;
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("## dataset ", 0) == 0) {
      std::istringstream ss(line.substr(11));
      std::string name;
      ss >> name;
      cur = &sets[name];
      cur->n = static_cast<std::size_t>(num(line, " n"));
    } else if (!cur) {
      continue;
    } else if (line.rfind("LjungBox", 0) == 0) {
      RefLag r{};
      r.lag = static_cast<std::size_t>(num(line, "lag"));
      r.fitdf = line.find("fitdf") != std::string::npos
                    ? static_cast<std::size_t>(num(line, "fitdf"))
                    : 0;
      const auto bar = line.find('|');
      const std::string lb = line.substr(0, bar);
      r.lb_q = num(lb, "Q");
      r.lb_p = num(lb, "p");
      if (bar != std::string::npos) {
        const std::string bp = line.substr(bar);
        r.bp_q = num(bp, "Q");
        r.bp_p = num(bp, "p");
      }
      cur->lags.push_back(r);
    } else if (line.rfind("acf lags", 0) == 0) {
      std::istringstream ss(line.substr(line.find(':') + 1));
      double v;
      while (ss >> v)
        cur->acf.push_back(v);
    } else if (line.rfind("acf white-noise", 0) == 0) {
      cur->bound = std::stod(line.substr(line.rfind('=') + 1));
    } else if (line.rfind("JarqueBera", 0) == 0) {
      cur->jb = num(line, "X2");
      cur->jb_p = num(line.substr(0, line.find('|')), "p");
      cur->skew = num(line, "skew\\(biased\\)");
      cur->kurt = num(line, "kurtosis\\(biased,non-excess\\)");
    }
  }
  return sets;
}

std::vector<double> read_lh() {
  std::ifstream in(std::string(ASVNAV_TEST_DATA_DIR) + "/stats/lh.txt");
  std::vector<double> v;
  double x;
  while (in >> x)
    v.push_back(x);
  return v;
}

void expect_rel(double got, double want, const std::string& what) {
  if (want == 0.0)
    EXPECT_NEAR(got, 0.0, 1e-12) << what;
  else
    EXPECT_NEAR(got, want, 1e-8 * std::fabs(want)) << what;
}

void check_set(const RefSet& ref, const std::vector<double>& x) {
  ASSERT_EQ(x.size(), ref.n);
  const auto acf = autocorrelation(x, ref.acf.size());
  for (std::size_t k = 0; k < ref.acf.size(); ++k)
    expect_rel(acf[k], ref.acf[k], "acf " + std::to_string(k + 1));
  expect_rel(acf_white_bound(x.size()), ref.bound, "bound");
  const auto acf_all = autocorrelation(x, std::min<std::size_t>(x.size() - 1, 20));
  for (const auto& r : ref.lags) {
    const std::string lag = "lag " + std::to_string(r.lag);
    const auto lb = ljung_box(acf_all, x.size(), r.lag, r.fitdf);
    expect_rel(lb.q, r.lb_q, "LB Q " + lag);
    expect_rel(lb.p, r.lb_p, "LB p " + lag);
    EXPECT_EQ(lb.df, static_cast<double>(r.lag - r.fitdf));
    if (!std::isnan(r.bp_q)) {
      const auto bp = box_pierce(acf_all, x.size(), r.lag, r.fitdf);
      expect_rel(bp.q, r.bp_q, "BP Q " + lag);
      expect_rel(bp.p, r.bp_p, "BP p " + lag);
    }
  }
  const auto mo = moments(x);
  expect_rel(mo.skewness, ref.skew, "skewness");
  expect_rel(mo.kurtosis, ref.kurt, "kurtosis");
  const auto jb = jarque_bera(mo);
  expect_rel(jb.statistic, ref.jb, "JB");
  expect_rel(jb.p, ref.jb_p, "JB p");
}

} // namespace

TEST(Whiteness, MatchesRForLh) {
  const auto sets = read_reference();
  ASSERT_TRUE(sets.count("lh"));
  EXPECT_EQ(sets.at("lh").lags.size(), 5u);
  EXPECT_EQ(sets.at("lh").acf.size(), 10u);
  check_set(sets.at("lh"), read_lh());
}

TEST(Whiteness, MatchesRForOneToFive) {
  const auto sets = read_reference();
  ASSERT_TRUE(sets.count("one_to_five"));
  check_set(sets.at("one_to_five"), {1, 2, 3, 4, 5});
}

TEST(Whiteness, ReportCombinesTheTests) {
  const auto x = read_lh();
  const auto w = whiteness(x, {1, 5, 10, 20}, 20);
  EXPECT_EQ(w.n, 48u);
  EXPECT_EQ(w.acf.size(), 20u);
  ASSERT_EQ(w.ljung_box.size(), 4u);
  EXPECT_NEAR(w.ljung_box[3].q, 35.5494439488, 1e-8 * 35.5494439488);
  EXPECT_NEAR(w.box_pierce[1].q, 21.0335723018, 1e-8 * 21.0335723018);
}

TEST(Whiteness, WhiteNoiseIsWhiteAndCorrelatedNoiseIsNot) {
  // Seeded: white noise passes Ljung-Box at lag 20 at the 1 % level (a false alarm has
  // probability 0.01), an AR(1) with phi = 0.3 over 20000 samples fails it (power ~ 1).
  core::RandomStream rs(3);
  std::vector<double> w(20000), ar(20000);
  double prev = 0.0;
  for (std::size_t i = 0; i < w.size(); ++i) {
    w[i] = rs.normal();
    ar[i] = prev = 0.3 * prev + rs.normal();
  }
  const auto rw = whiteness(w, {20}, 20);
  EXPECT_GT(rw.ljung_box[0].p, 0.01);
  EXPECT_GT(rw.jarque_bera.p, 0.01);
  EXPECT_NEAR(rw.moments.kurtosis, 3.0, 4 * std::sqrt(24.0 / 20000)); // 4 sigma of K
  const auto ra = whiteness(ar, {20}, 20);
  EXPECT_LT(ra.ljung_box[0].p, 1e-6);
  EXPECT_NEAR(ra.acf[0], 0.3, 4.0 / std::sqrt(20000.0));
  // Block-averaging an AR(1) over 10 samples reduces its lag-1 correlation a lot.
  const auto avg = block_average(ar, 10);
  EXPECT_EQ(avg.size(), 2000u);
  EXPECT_LT(std::fabs(autocorrelation(avg, 1)[0]), 0.1);
  EXPECT_EQ(decimate(ar, 10).size(), 2000u);
  EXPECT_EQ(decimate(ar, 10)[3], ar[30]);
}

TEST(Whiteness, BadInput) {
  EXPECT_THROW(autocorrelation(std::vector<double>{1.0}, 0), DomainError);
  EXPECT_THROW(autocorrelation(std::vector<double>{1.0, 1.0, 1.0}, 1), DomainError);
  EXPECT_THROW(autocorrelation(std::vector<double>{1.0, 2.0, NAN}, 1), DomainError);
  EXPECT_THROW(whiteness(std::vector<double>{1, 2, 3, 4}, {5}, 1), UsageError);
  EXPECT_THROW(whiteness(std::vector<double>{1, 2, 3, 4}, {0}, 1), UsageError);
  EXPECT_THROW(decimate(std::vector<double>{1, 2}, 0), UsageError);
  EXPECT_THROW(block_average(std::vector<double>{1, 2}, 0), UsageError);
}
