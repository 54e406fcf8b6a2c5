#pragma once
// Times in datasets are integer nanoseconds from scenario start. Files print them as decimal seconds
// with exactly 9 fraction digits and the bag stores them as ROS times shifted by a fixed epoch, so a
// time read from the folder and from the bag is the same double (both are from_ns of the same ns).
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>

namespace raydar {

// Scenario time 0 is ROS time 1 000 000 000 s (2001-09-09T01:46:40Z): ROS times must be positive,
// and a round second keeps the nanosecond field equal to the scenario's. Stamps down to −1e9 s fit.
inline constexpr std::int64_t kRosEpochOffsetSec = 1'000'000'000;

inline std::int64_t to_ns(double t_s) { return std::llround(t_s * 1e9); }
// Correctly rounded: |t| < 2^53 ns (104 days) is exact in double, and one division rounds once.
inline double from_ns(std::int64_t ns) { return static_cast<double>(ns) / 1e9; }

// "-12.000000345" for −12 000 000 345 ns.
inline std::string format_ns(std::int64_t ns) {
  char buf[32];
  const std::uint64_t a = ns < 0 ? static_cast<std::uint64_t>(-(ns + 1)) + 1 : static_cast<std::uint64_t>(ns);
  std::snprintf(buf, sizeof buf, "%s%llu.%09llu", ns < 0 ? "-" : "", static_cast<unsigned long long>(a / 1'000'000'000),
                static_cast<unsigned long long>(a % 1'000'000'000));
  return buf;
}

// Parses "[-]S[.F]" with at most 9 fraction digits, exactly; false on anything else.
inline bool parse_ns(std::string_view s, std::int64_t& ns) {
  bool neg = false;
  if (!s.empty() && (s[0] == '-' || s[0] == '+')) {
    neg = s[0] == '-';
    s.remove_prefix(1);
  }
  const std::size_t dot = s.find('.');
  const std::string_view whole = s.substr(0, dot);
  const std::string_view frac = dot == std::string_view::npos ? std::string_view{} : s.substr(dot + 1);
  if (whole.empty() || frac.size() > 9 || (dot != std::string_view::npos && frac.empty())) return false;
  std::int64_t sec = 0, f = 0;
  auto r = std::from_chars(whole.data(), whole.data() + whole.size(), sec);
  if (r.ec != std::errc() || r.ptr != whole.data() + whole.size() || sec > 9'000'000'000LL) return false;
  if (!frac.empty()) {
    r = std::from_chars(frac.data(), frac.data() + frac.size(), f);
    if (r.ec != std::errc() || r.ptr != frac.data() + frac.size() || frac[0] == '-' || frac[0] == '+') return false;
    for (std::size_t i = frac.size(); i < 9; ++i) f *= 10;
  }
  ns = sec * 1'000'000'000 + f;
  if (neg) ns = -ns;
  return true;
}

}  // namespace raydar
