// Summary statistics used across the evaluation: mean ± std over seeds and percentiles.
//
// Definitions (fixed here so every table of the report means the same thing):
// - Non-finite values (NaN, ±inf) are ignored by every function in this file: a metric that is
//   undefined for one seed (e.g. a hit rate with no positive frame) does not poison the others.
//   `count` says how many values were used.
// - Standard deviation is the SAMPLE standard deviation (Bessel's correction, divide by n − 1), the
//   usual choice for "mean ± std over 5 seeds". With fewer than 2 values it is NaN (undefined), and
//   writers print it as null / "n/a", never as a misleading 0.
// - Percentile p ∈ [0, 100] uses linear interpolation between closest ranks on the sorted values
//   (Hyndman & Fan 1996 definition 7, NumPy's default "linear" method): rank h = (n − 1)·p/100,
//   result x[⌊h⌋] + (h − ⌊h⌋)·(x[⌊h⌋+1] − x[⌊h⌋]). So p50 is the median, p0 the min, p100 the max.
#pragma once

#include <vector>

namespace trailscope::eval {

struct MeanStd {
  int count = 0;      // number of finite values used
  double mean = 0.0;  // NaN when count == 0
  double std = 0.0;   // sample std (n − 1); NaN when count < 2
};

// Mean and sample standard deviation of the finite values.
MeanStd ComputeMeanStd(const std::vector<double>& values);

// Percentile p in [0, 100] of the finite values (definition above); NaN when there are none.
// Throws std::invalid_argument when p is outside [0, 100] or NaN.
double Percentile(std::vector<double> values, double p);

// Shorthands for the two percentiles the report uses.
double Median(std::vector<double> values);  // Percentile(values, 50)
double P95(std::vector<double> values);     // Percentile(values, 95)

// Root mean square of the finite values; NaN when there are none.
double RootMeanSquare(const std::vector<double>& values);

// numerator / denominator, or NaN when the denominator is 0 (an undefined rate, written as null).
double RatioOrNaN(double numerator, double denominator);

// The four numbers every error table reports (finite values only; all NaN when there are none).
struct ErrorStats {
  int count = 0;
  double rmse = 0.0;
  double mean = 0.0;
  double median = 0.0;
  double max = 0.0;
};
ErrorStats SummarizeErrors(const std::vector<double>& errors);

}  // namespace trailscope::eval
