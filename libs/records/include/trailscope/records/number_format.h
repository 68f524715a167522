// Locale-independent number formatting shared by every writer of run files and reports (JSON, CSV,
// TUM), so the same double is spelled the same way in every file and reads back bit-identical.
#pragma once

#include <string>

namespace trailscope::records {

// Shortest decimal that reads back to exactly `value` (std::to_chars, round-trip), e.g. 0.1 →
// "0.1", 1e-300 → "1e-300". Non-finite values give "nan", "inf", "-inf" (callers decide what to
// write).
std::string FormatShortest(double value);

// Fixed notation with `decimals` digits after the point (0..17), e.g. (3.14159, 2) → "3.14";
// -0 prints as "0" / "0.00" so deterministic outputs do not differ by the sign of zero.
// Throws std::invalid_argument for decimals outside 0..17.
std::string FormatFixed(double value, int decimals);

// Strict parse of a whole string as a decimal floating-point number (std::from_chars, no locale,
// no leading/trailing spaces, no hex). Returns false when `text` is not exactly one number.
bool ParseDouble(const std::string& text, double* value);

}  // namespace trailscope::records
