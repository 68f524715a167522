// Times as text: every time a run writes (trajectory.txt, ground truth) is fixed-point seconds with
// all nine nanosecond digits, made from the integer nanoseconds the pipeline carries, and every
// time it reads is parsed from the decimal digits, not through a double. A double holds 15-16
// significant digits: a Unix-epoch stamp (1.3e9 s) keeps only ~0.2 us in one, and printed with 9
// significant digits (1.30503123e+09) ten seconds of frames share one time.
#pragma once

#include <cstdint>
#include <string>

namespace trailscope::records {

// 1305031229528748000 -> "1305031229.528748000"; -1500000000 -> "-1.500000000".
std::string FormatSeconds(int64_t t_ns);

// Seconds as decimal text to integer nanoseconds, exactly: an optional sign, digits, an optional
// point and fraction digits ("1403715274.312143104", "+2", "0.5", ".25"). Digits past the ninth
// after the point round half away from zero. Exponent notation ("1.30503123e+09", as old files
// have) is read through a double and rounded to the nanosecond. Returns false on anything else
// (empty, spaces, a second point, out of int64 range, nan/inf).
bool ParseSeconds(const std::string& text, int64_t* t_ns);

}  // namespace trailscope::records
