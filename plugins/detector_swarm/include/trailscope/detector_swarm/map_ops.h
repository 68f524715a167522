// Small map operations shared by the detector's parts: min-max stretch and the N(·) normalisers.
#pragma once

#include <opencv2/core.hpp>

namespace trailscope::detector_swarm {

// Which N(·) map normaliser to use (algorithms.md, "Conspicuity"). Each scales a map stretched to
// 0..255 by ((255 - m)/255)^p; they differ in m. The exponent p is a parameter of every N(·) call
// (algorithms.md and both papers: p = 2; see ConspicuityOptions::normaliser_exponent).
enum class Normaliser {
  // Trail-biased (Santana et al. 2013, authors' code): stretch to 0..255, take the mean m weighted
  // by sqrt(row/height) (rows near the bottom count more), multiply by ((255 - m)/255)^p.
  kTrailBiased,
  // Itti et al. 1998: stretch to 0..255, multiply by ((M - mean of the other local maxima)/M)^p.
  kItti,
  // The trail-biased mean with the weights reversed, sqrt(1 − row/height): a map active only near
  // the bottom is then not penalised. Not the authors' code (their Normalizer weights
  // sqrt(row/height), as algorithms.md says). Measured worse on trailsim; kept for experiments
  // (docs/notes/2026-12-14-detector-swarm-options.md).
  kTrailBiasedTop,
};

// Min-max stretch of a single-channel map into [lo, hi] as CV_32F. A constant map becomes all `lo`.
void StretchTo(const cv::Mat& src, float lo, float hi, cv::Mat* dst);

// Min-max stretch into 0..255 and conversion to CV_8U (rounded, saturated).
void StretchTo8U(const cv::Mat& src, cv::Mat* dst);

// The trail-biased weighted mean of an (already stretched) CV_32F map: sum(w·v)/sum(w) with
// w = sqrt(row/height), row 0 at the top.
double BottomWeightedMean(const cv::Mat& map32f);

// The mean of the strict 8-neighbour local maxima other than the global one (Itti's m̄), on a CV_32F
// map; local maxima below `min_value` are ignored. Returns 0 when there is no other maximum;
// `count` (optional) receives the number of other maxima.
double MeanOfOtherLocalMaxima(const cv::Mat& map32f, float min_value, int* count = nullptr);

// N(·): stretch to 0..255 then scale by the normaliser's factor ((255 - m)/255)^exponent.
// Output CV_32F.
void NormaliseMap(const cv::Mat& src, Normaliser normaliser, double exponent, cv::Mat* dst);

// N(·) as an affine map of the raw values, N(src) = alpha·src + beta, computed in one pass over
// `src` (CV_32F): the stretch and both normalisers' means are affine-invariant, so no stretched
// copy is needed. A constant map gives alpha = beta = 0.
struct AffineNormalisation {
  double alpha = 0.0;
  double beta = 0.0;
};
AffineNormalisation ComputeNormalisation(const cv::Mat& src32f, Normaliser normaliser,
                                         double exponent);

// acc += N(src), both CV_32F of one size.
void AccumulateNormalised(const cv::Mat& src32f, Normaliser normaliser, double exponent,
                          cv::Mat* acc);

// The scale factor N(·) applies to an already stretched (0..255) CV_32F map.
double NormaliserGain(const cv::Mat& stretched32f, Normaliser normaliser, double exponent);

}  // namespace trailscope::detector_swarm
