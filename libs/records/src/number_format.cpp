#include "trailscope/records/number_format.h"

#include <charconv>
#include <cmath>
#include <stdexcept>
#include <system_error>

namespace trailscope::records {
namespace {

std::string NonFinite(double value) {
  if (std::isnan(value)) return "nan";
  return value > 0 ? "inf" : "-inf";
}

}  // namespace

std::string FormatShortest(double value) {
  if (!std::isfinite(value)) return NonFinite(value);
  if (value == 0.0) return "0";  // also maps -0 to "0"
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return std::string(buffer, result.ptr);
}

std::string FormatFixed(double value, int decimals) {
  if (decimals < 0 || decimals > 17) {
    throw std::invalid_argument("FormatFixed: decimals must be in 0..17");
  }
  if (!std::isfinite(value)) return NonFinite(value);
  char buffer[400];  // 1e308 in fixed notation needs ~310 characters
  const auto result =
      std::to_chars(buffer, buffer + sizeof(buffer), value, std::chars_format::fixed, decimals);
  std::string text(buffer, result.ptr);
  // "-0.00" → "0.00": a negative value that rounds to zero.
  if (text[0] == '-' && text.find_first_not_of("-0.") == std::string::npos) text.erase(0, 1);
  return text;
}

bool ParseDouble(const std::string& text, double* value) {
  if (text.empty()) return false;
  const char* begin = text.data();
  const char* end = begin + text.size();
  if (*begin == '+') ++begin;  // from_chars rejects a leading '+', TUM files may have one
  double parsed = 0.0;
  const auto result = std::from_chars(begin, end, parsed);
  if (result.ec != std::errc() || result.ptr != end) return false;
  *value = parsed;
  return true;
}

}  // namespace trailscope::records
