#include "trailscope/trail_wedge/wedge_score.h"

#include <algorithm>
#include <cmath>

namespace trailscope::trail_wedge {
namespace {

// Variance floors per channel (squared units of the channel): a flat render region must not make
// a tiny mean difference look infinitely separable.
constexpr std::array<double, kNumChannels> kMinVariance = {1.0, 0.25, 0.25, 0.25, 0.25};

double Variance(const SpanStats& s, int c) { return std::max(s.Variance(c), kMinVariance[c]); }

// 4·D_B of two normals.
double Bhattacharyya4(double m1, double v1, double m2, double v2) {
  const double sum = v1 + v2;
  return (m1 - m2) * (m1 - m2) / sum + 2.0 * std::log(sum / (2.0 * std::sqrt(v1 * v2)));
}

// Fisher's criterion: the mean term of 4·D_B alone. A spread that differs adds nothing, so a
// wedge straddling trail and grass (a wide spread against a narrow one) gains nothing from it.
double Fisher(double m1, double v1, double m2, double v2) {
  return (m1 - m2) * (m1 - m2) / (v1 + v2);
}

// (mean_b − mean_a) in pooled standard deviations, clipped to ±2.
double SignedSeparation(const SpanStats& a, const SpanStats& b, int c) {
  const double pooled = std::sqrt(0.5 * (Variance(a, c) + Variance(b, c)));
  return std::clamp((b.Mean(c) - a.Mean(c)) / pooled, -2.0, 2.0);
}

// 1 − the Bhattacharyya coefficient of the inside histogram and (row − inside); 0 when either
// side is empty (nothing to tell the inside from).
double Rarity(const float* inside, const uint32_t* row, int bins) {
  if (row == nullptr) return 0.0;
  double n_in = 0, n_row = 0, bc = 0;
  for (int b = 0; b < bins; ++b) {
    n_row += row[b];
    if (inside[b] > 0) {
      n_in += inside[b];
      bc += std::sqrt(std::max(0.0, (double(row[b]) - inside[b]) * inside[b]));
    }
  }
  const double n_out = n_row - n_in;
  if (n_in <= 0 || n_out <= 0) return 0.0;
  bc /= std::sqrt(n_in * n_out);
  return std::isfinite(bc) ? std::clamp(1.0 - bc, 0.0, 1.0) : 0.0;
}

}  // namespace

void AppearanceMemory::Blend(const SpanStats& interior, double rate) {
  if (interior.used <= 0) return;
  for (int c = 0; c < kNumChannels; ++c) {
    const double m = interior.Mean(c), v = Variance(interior, c);
    if (!valid) {
      mean[c] = m, variance[c] = v;
    } else {
      mean[c] += rate * (m - mean[c]);
      variance[c] += rate * (v - variance[c]);
    }
  }
  valid = true;
}

bool ScoreOptions::IsValid(std::string* why) const {
  auto fail = [why](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (flank_width <= 0 || flank_width > 4) return fail("flank_width must be in (0, 4]");
  if (min_flank_px < 0) return fail("min_flank_px must be >= 0");
  if (top_skip < 0 || top_skip >= 1) return fail("top_skip must be in [0, 1)");
  if (row_step < 1) return fail("row_step must be >= 1");
  if (bands < 1 || bands > kMaxBands) return fail("bands must be in 1..8");
  if (lightness_weight < 0 || colour_weight < 0 || texture_weight < 0)
    return fail("channel weights must be >= 0");
  if (lightness_weight + colour_weight + texture_weight <= 0)
    return fail("at least one channel weight must be > 0");
  if (min_flank_fraction < 0 || min_flank_fraction > 1)
    return fail("min_flank_fraction must be in [0, 1]");
  if (one_sided_weight < 0 || one_sided_weight > 1)
    return fail("one_sided_weight must be in [0, 1]");
  if (min_area < 0 || min_area >= 1) return fail("min_area must be in [0, 1)");
  if (obstacle_exponent < 0) return fail("obstacle_exponent must be >= 0");
  if (verge_similarity_weight < 0) return fail("verge_similarity_weight must be >= 0");
  if (one_sided_verge_similarity < 0 || one_sided_verge_similarity > 1)
    return fail("one_sided_verge_similarity must be in [0, 1]");
  if (rarity_exponent < 0) return fail("rarity_exponent must be >= 0");
  if (rarity_row_step < 1) return fail("rarity_row_step must be >= 1");
  if (memory_weight < 0) return fail("memory_weight must be >= 0");
  return true;
}

double Contrast(const SpanStats& a, const SpanStats& b, const ScoreOptions& o) {
  const std::array<double, 4> weight = {o.lightness_weight, o.colour_weight, o.colour_weight,
                                        o.texture_weight};
  double d = 0;
  const bool fisher = o.measure == ContrastMeasure::kFisher;
  for (int c = 0; c < 4; ++c)
    if (weight[c] > 0)
      d += weight[c] *
           (fisher ? Fisher : Bhattacharyya4)(a.Mean(c), Variance(a, c), b.Mean(c), Variance(b, c));
  return d;
}

WedgeScore ScoreWedge(const FeatureImage& f, const Wedge& w, const ScoreOptions& o,
                      const AppearanceMemory* memory) {
  WedgeScore s;
  const int h = f.height();
  const double first = std::max(0.0, w.apex_v + o.top_skip * (h - w.apex_v));
  const int bands = o.bands;
  std::array<SpanStats, kMaxBands> interior, left, right;
  const int v0 = static_cast<int>(std::ceil(first));
  for (int v = v0; v < h; v += o.row_step) {
    const double l = w.LeftAt(v, h), r = w.RightAt(v, h);
    if (r <= l) continue;
    const int b = std::min(bands - 1, (v - v0) * bands / std::max(1, h - v0));
    const double flank = std::max(o.flank_width * (r - l), o.min_flank_px);
    const int il = static_cast<int>(std::ceil(l)), ir = static_cast<int>(std::floor(r)) + 1;
    f.AddSpan(v, il, ir, &interior[b]);
    f.AddSpan(v, static_cast<int>(std::ceil(l - flank)), il, &left[b]);
    f.AddSpan(v, ir, static_cast<int>(std::floor(r + flank)) + 1, &right[b]);
  }
  for (int b = 0; b < bands; ++b) {
    s.interior.Add(interior[b]);
    s.left_flank.Add(left[b]);
    s.right_flank.Add(right[b]);
  }
  if (s.interior.used <= 0) return s;
  // The rows were sampled every row_step: scale the area to the whole image's.
  s.area_fraction = s.interior.pixels * o.row_step / (static_cast<double>(f.width()) * h);

  // A side's score: the mean over the bands (near to far) of the band's separation plus priors.
  // Comparing each band's interior with the flank beside it, rather than the pooled wedge, keeps
  // what changes with distance (haze, texture scale, light) out of the comparison.
  auto side = [&](const std::array<SpanStats, kMaxBands>& flank, const SpanStats& total,
                  bool* seen) {
    *seen = total.used >= std::max(1.0, o.min_flank_fraction * s.interior.used);
    if (!*seen) return 0.0;
    double sum = 0, n = 0;
    for (int b = 0; b < bands; ++b) {
      if (interior[b].used < 1 ||
          flank[b].used < std::max(1.0, o.min_flank_fraction * interior[b].used))
        continue;
      // 1 − Bhattacharyya coefficient of the channels taken as independent: 0 for identical
      // appearance, towards 1 for fully separable; bounded, so a very distinct strip (a birch
      // trunk against grass) cannot outweigh the priors, the other side and the memory.
      double d = 1.0 - std::exp(-0.25 * Contrast(interior[b], flank[b], o));
      d += 0.125 * o.saturation_weight * SignedSeparation(interior[b], flank[b], kChroma);
      d += 0.125 * o.smoothness_weight * SignedSeparation(interior[b], flank[b], kTexture);
      sum += d, n += 1;
    }
    return n > 0 ? std::max(0.0, sum / n) : 0.0;
  };
  s.left = side(left, s.left_flank, &s.left_seen);
  s.right = side(right, s.right_flank, &s.right_seen);
  double total = 0;
  if (s.left_seen && s.right_seen)
    total = std::min(s.left, s.right);
  else if (s.left_seen || s.right_seen)
    total = o.one_sided_weight * (s.left_seen ? s.left : s.right);

  if (o.verge_similarity_weight > 0 && (s.left_seen || s.right_seen)) {
    if (s.left_seen && s.right_seen) {
      double sum = 0, n = 0;
      for (int b = 0; b < bands; ++b) {
        if (left[b].used < 1 || right[b].used < 1) continue;
        sum += std::exp(-0.25 * Contrast(left[b], right[b], o)), n += 1;
      }
      s.verge_similarity = n > 0 ? sum / n : 0.0;
    } else {
      s.verge_similarity = o.one_sided_verge_similarity;
    }
    total *= 1.0 + o.verge_similarity_weight * s.verge_similarity;
  }

  const int hist_bins = o.rarity_exponent > 0 ? f.histogram_bins() : 0;
  if (hist_bins > 0 && total > 0) {
    // The histograms from every rarity_row_step-th row (a histogram needs fewer pixels than the
    // moments do), and only for a wedge that scores at all.
    std::array<float, kMaxHistogramBins> inside_bins;
    std::fill_n(inside_bins.begin(), hist_bins, 0.0f);
    for (int v = v0; v < h; v += o.rarity_row_step)
      f.AddBins(v, static_cast<int>(std::ceil(w.LeftAt(v, h))),
                static_cast<int>(std::floor(w.RightAt(v, h))) + 1, inside_bins.data());
    s.rarity = Rarity(inside_bins.data(), f.RowBins(v0, o.rarity_row_step), hist_bins);
    total *= std::pow(s.rarity, o.rarity_exponent);
  }

  if (memory && memory->valid && o.memory_weight > 0) {
    double d = 0;
    for (int c = 0; c < 4; ++c) {
      const double weight = c == kLightness ? 0.5 : 1.0;
      d += weight * Bhattacharyya4(s.interior.Mean(c), Variance(s.interior, c), memory->mean[c],
                                   std::max(memory->variance[c], kMinVariance[c]));
    }
    s.memory_similarity = std::exp(-0.25 * d);  // 4·D_B / 4 = D_B
    total += o.memory_weight * s.memory_similarity;
  }

  if (o.min_area > 0 && s.area_fraction < o.min_area) total *= s.area_fraction / o.min_area;

  if (f.has_obstacles() && o.obstacle_exponent > 0) {
    double excess = s.interior.obstacles / s.interior.pixels;
    if (o.relative_obstacles) {
      const double flank_pixels = s.left_flank.pixels + s.right_flank.pixels;
      if (flank_pixels > 0)
        excess -= (s.left_flank.obstacles + s.right_flank.obstacles) / flank_pixels;
    }
    s.obstacle_excess = std::clamp(excess, 0.0, 1.0);
    total *= std::pow(1.0 - s.obstacle_excess, o.obstacle_exponent);
  }
  s.total = total;
  return s;
}

}  // namespace trailscope::trail_wedge
