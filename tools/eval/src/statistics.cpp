#include "trailscope/eval/statistics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace trailscope::eval {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::vector<double> FiniteOnly(std::vector<double> values) {
  values.erase(
      std::remove_if(values.begin(), values.end(), [](double v) { return !std::isfinite(v); }),
      values.end());
  return values;
}

}  // namespace

MeanStd ComputeMeanStd(const std::vector<double>& values) {
  const std::vector<double> finite = FiniteOnly(values);
  MeanStd out;
  out.count = static_cast<int>(finite.size());
  if (finite.empty()) {
    out.mean = kNaN;
    out.std = kNaN;
    return out;
  }
  double sum = 0.0;
  for (double v : finite) sum += v;
  out.mean = sum / static_cast<double>(finite.size());
  if (finite.size() < 2) {
    out.std = kNaN;
    return out;
  }
  // Two-pass formula: numerically safe for values with a large common offset.
  double squares = 0.0;
  for (double v : finite) squares += (v - out.mean) * (v - out.mean);
  out.std = std::sqrt(squares / static_cast<double>(finite.size() - 1));
  return out;
}

double Percentile(std::vector<double> values, double p) {
  if (!(p >= 0.0 && p <= 100.0)) {
    throw std::invalid_argument("Percentile: p must be in [0, 100], got " + std::to_string(p));
  }
  values = FiniteOnly(std::move(values));
  if (values.empty()) return kNaN;
  std::sort(values.begin(), values.end());
  // Hyndman & Fan definition 7 (NumPy "linear").
  const double h = (static_cast<double>(values.size()) - 1.0) * p / 100.0;
  const auto lo = static_cast<size_t>(std::floor(h));
  const size_t hi = std::min(lo + 1, values.size() - 1);
  const double frac = h - static_cast<double>(lo);
  return values[lo] + frac * (values[hi] - values[lo]);
}

double Median(std::vector<double> values) { return Percentile(std::move(values), 50.0); }

double P95(std::vector<double> values) { return Percentile(std::move(values), 95.0); }

double RootMeanSquare(const std::vector<double>& values) {
  double sum = 0.0;
  int n = 0;
  for (double v : values) {
    if (!std::isfinite(v)) continue;
    sum += v * v;
    ++n;
  }
  return n == 0 ? kNaN : std::sqrt(sum / n);
}

double RatioOrNaN(double numerator, double denominator) {
  return denominator == 0 ? kNaN : numerator / denominator;
}

ErrorStats SummarizeErrors(const std::vector<double>& errors) {
  ErrorStats s;
  const MeanStd mean_std = ComputeMeanStd(errors);
  s.count = mean_std.count;
  s.mean = mean_std.mean;
  s.rmse = RootMeanSquare(errors);
  s.median = Median(errors);
  s.max = s.count == 0 ? kNaN : Percentile(errors, 100.0);
  return s;
}

}  // namespace trailscope::eval
