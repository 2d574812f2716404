#include "asvnav/io/option_yaml.h"

#include <cstdio>
#include <type_traits>

namespace asvnav::io {

namespace {

std::string num(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

void check(YamlMap& m, const std::string& name, double v, const filter::OptionRange& range) {
  if (const std::string e = filter::option_value_error(v, range); !e.empty())
    m.fail(name, e);
}

} // namespace

void read_option_value(YamlMap& m, const std::string& name, const filter::OptionRef& ref,
                       double to_si, const filter::OptionRange& range) {
  std::visit(
      [&](auto* p) {
        using T = std::remove_pointer_t<decltype(p)>;
        if constexpr (std::is_same_v<T, double>) {
          const double v = m.get_double(name);
          check(m, name, v, range);
          *p = v * to_si;
        } else if constexpr (std::is_same_v<T, bool>) {
          *p = m.get_bool(name);
        } else if constexpr (std::is_same_v<T, int>) {
          const long long v = m.get_int(name);
          check(m, name, static_cast<double>(v), range);
          *p = static_cast<int>(v);
        } else if constexpr (std::is_same_v<T, Vector3d>) {
          const std::vector<double> v = m.get_doubles(name, 3);
          for (double x : v)
            check(m, name, x, range);
          *p = Vector3d(v[0], v[1], v[2]) * to_si;
        } else {
          static_assert(std::is_same_v<T, FixQuality>);
          std::vector<std::string> allowed;
          for (std::size_t i = 0; i < kFixQualityCount; ++i)
            if (range.contains(static_cast<double>(i)))
              allowed.emplace_back(fix_quality_name(static_cast<FixQuality>(i)));
          const std::string s = m.get_choice(name, allowed, allowed.front());
          *p = *fix_quality_from_name(s); // one of `allowed`
        }
      },
      ref);
}

std::string option_value_text(const filter::OptionRef& ref, double to_si) {
  return std::visit(
      [&](auto* p) -> std::string {
        using T = std::remove_pointer_t<decltype(p)>;
        if constexpr (std::is_same_v<T, double>) {
          return num(*p / to_si);
        } else if constexpr (std::is_same_v<T, bool>) {
          return *p ? "true" : "false";
        } else if constexpr (std::is_same_v<T, int>) {
          return std::to_string(*p);
        } else if constexpr (std::is_same_v<T, Vector3d>) {
          std::string t = "[";
          for (int i = 0; i < 3; ++i) {
            t += num((*p)(i) / to_si);
            t += i < 2 ? ", " : "]";
          }
          return t;
        } else {
          static_assert(std::is_same_v<T, FixQuality>);
          return fix_quality_name(*p);
        }
      },
      ref);
}

} // namespace asvnav::io
