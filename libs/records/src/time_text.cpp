#include "trailscope/records/time_text.h"

#include <cmath>
#include <cstdlib>
#include <limits>

#include "trailscope/records/number_format.h"

namespace trailscope::records {

std::string FormatSeconds(int64_t t_ns) {
  // Unsigned magnitude, so INT64_MIN does not overflow on negation.
  const bool negative = t_ns < 0;
  const uint64_t mag = negative ? 0 - static_cast<uint64_t>(t_ns) : static_cast<uint64_t>(t_ns);
  std::string frac = std::to_string(mag % 1000000000ULL);
  frac.insert(0, 9 - frac.size(), '0');
  return (negative ? "-" : "") + std::to_string(mag / 1000000000ULL) + "." + frac;
}

bool ParseSeconds(const std::string& text, int64_t* t_ns) {
  if (text.find_first_of("eE") != std::string::npos) {
    double s = 0;
    if (!ParseDouble(text, &s) || !std::isfinite(s) || std::fabs(s) >= 9.2e9) return false;
    *t_ns = std::llround(s * 1e9);
    return true;
  }
  size_t i = 0;
  bool negative = false;
  if (i < text.size() && (text[i] == '+' || text[i] == '-')) negative = text[i++] == '-';
  uint64_t whole = 0, frac = 0;
  int whole_digits = 0, frac_digits = 0;
  bool round_up = false;
  constexpr uint64_t kMaxWhole = std::numeric_limits<int64_t>::max() / 1000000000LL;
  for (; i < text.size() && text[i] >= '0' && text[i] <= '9'; ++i, ++whole_digits) {
    whole = whole * 10 + static_cast<uint64_t>(text[i] - '0');
    if (whole > kMaxWhole) return false;
  }
  if (i < text.size() && text[i] == '.') {
    for (++i; i < text.size() && text[i] >= '0' && text[i] <= '9'; ++i, ++frac_digits) {
      if (frac_digits < 9)
        frac = frac * 10 + static_cast<uint64_t>(text[i] - '0');
      else if (frac_digits == 9)
        round_up = text[i] >= '5';
    }
  }
  if (i != text.size() || whole_digits + frac_digits == 0) return false;
  for (int d = frac_digits; d < 9; ++d) frac *= 10;
  const uint64_t mag = whole * 1000000000ULL + frac + (round_up ? 1 : 0);
  if (mag > static_cast<uint64_t>(std::numeric_limits<int64_t>::max())) return false;
  *t_ns = negative ? -static_cast<int64_t>(mag) : static_cast<int64_t>(mag);
  return true;
}

}  // namespace trailscope::records
