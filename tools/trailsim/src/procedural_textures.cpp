#include "procedural_textures.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

namespace trailscope::trailsim::detail {

namespace {

double uni(std::mt19937_64& rng, double a, double b) {
  return std::uniform_real_distribution<double>(a, b)(rng);
}

cv::Scalar rgb(double r, double g, double b) { return cv::Scalar(r, g, b); }

// Draws with wrap-around so the texture keeps tiling: the shape is repeated at +-size when it
// comes close to an edge.
template <typename DrawFn>
void draw_wrapped(cv::Mat& img, cv::Point2d c, double reach, DrawFn draw) {
  const int n = img.rows;
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) {
      const cv::Point2d cc(c.x + dx * n, c.y + dy * n);
      if (cc.x + reach < 0 || cc.y + reach < 0 || cc.x - reach >= n || cc.y - reach >= n) continue;
      draw(cc);
    }
}

void scatter_ellipses(cv::Mat& img, int count, double a_min, double a_max, double aspect_min,
                      double aspect_max, const cv::Scalar& c0, const cv::Scalar& c1,
                      std::mt19937_64& rng, double shade = 0.0) {
  for (int i = 0; i < count; ++i) {
    const cv::Point2d c(uni(rng, 0, img.cols), uni(rng, 0, img.rows));
    const double a = uni(rng, a_min, a_max);
    const double b = std::max(0.6, a * uni(rng, aspect_min, aspect_max));
    const double ang = uni(rng, 0, 180);
    const double w = uni(rng, 0, 1);
    const double bright = uni(rng, 0.7, 1.3);
    cv::Scalar col = (c0 * (1 - w) + c1 * w) * bright;
    draw_wrapped(img, c, a + 2, [&](cv::Point2d cc) {
      const cv::Point ci(cvRound(cc.x), cvRound(cc.y));
      const cv::Size ax(std::max(1, cvRound(a)), std::max(1, cvRound(b)));
      if (shade > 0) {  // a darker rim below-right: a pebble's shadow, gives corners
        cv::ellipse(img, ci + cv::Point(1, 1), ax, ang, 0, 360, col * (1 - shade), cv::FILLED);
      }
      cv::ellipse(img, ci, ax, ang, 0, 360, col, cv::FILLED);
    });
  }
}

void scatter_strokes(cv::Mat& img, int count, double len_min, double len_max, double ang_spread,
                     const cv::Scalar& c0, const cv::Scalar& c1, std::mt19937_64& rng) {
  for (int i = 0; i < count; ++i) {
    const cv::Point2d c(uni(rng, 0, img.cols), uni(rng, 0, img.rows));
    const double len = uni(rng, len_min, len_max);
    const double ang = uni(rng, -ang_spread, ang_spread) + (uni(rng, 0, 1) < 0.5 ? 0 : CV_PI);
    const double w = uni(rng, 0, 1);
    const cv::Scalar col = (c0 * (1 - w) + c1 * w) * uni(rng, 0.7, 1.35);
    const cv::Point2d e(std::cos(ang) * len, std::sin(ang) * len);
    draw_wrapped(img, c, len + 2, [&](cv::Point2d cc) {
      cv::line(img, cv::Point(cvRound(cc.x), cvRound(cc.y)),
               cv::Point(cvRound(cc.x + e.x), cvRound(cc.y + e.y)), col, 1);
    });
  }
}

cv::Mat mix(const cv::Mat& a3, const cv::Mat& b3, const cv::Mat& w1) {
  cv::Mat w3;
  cv::merge(std::vector<cv::Mat>{w1, w1, w1}, w3);
  const cv::Mat one(w3.size(), CV_32FC3, cv::Scalar::all(1.0));  // (Mat::ones fills channel 0 only)
  return a3.mul(one - w3) + b3.mul(w3);
}

cv::Mat solid(int size, double r, double g, double b) {
  return cv::Mat(size, size, CV_32FC3, cv::Scalar(r, g, b));
}

cv::Mat modulate(const cv::Mat& img3, const cv::Mat& f1, double lo, double hi) {
  cv::Mat f = f1 * (hi - lo) + lo, f3;
  cv::merge(std::vector<cv::Mat>{f, f, f}, f3);
  return img3.mul(f3);
}

// Polygon filling with 4 fractional bits, so small shapes keep their sub-texel outline.
constexpr int kShift = 4;
std::vector<cv::Point> FixedPoint(const std::vector<cv::Point2d>& pts, cv::Point2d offset) {
  std::vector<cv::Point> out;
  out.reserve(pts.size());
  for (const auto& p : pts)
    out.emplace_back(cvRound((p.x + offset.x) * (1 << kShift)),
                     cvRound((p.y + offset.y) * (1 << kShift)));
  return out;
}

void FillPolygon(cv::Mat& img, const std::vector<cv::Point2d>& pts, cv::Point2d at,
                 const cv::Scalar& c) {
  const std::vector<std::vector<cv::Point>> polys{FixedPoint(pts, at)};
  cv::fillPoly(img, polys, c, cv::LINE_8, kShift);
}

// A fallen leaf: its two halves (either side of the midrib) around the origin, `len` long and
// `wid` wide, pointed at the tip and rounded at the stalk, turned by `ang` radians.
struct LeafShape {
  std::vector<cv::Point2d> left, right, outline;
  cv::Point2d base, tip;
};

LeafShape LeafShapeAt(double len, double wid, double ang, double lobe_skew) {
  constexpr int kSteps = 10;
  const double ca = std::cos(ang), sa = std::sin(ang);
  auto turn = [&](double x, double y) { return cv::Point2d(ca * x - sa * y, sa * x + ca * y); };
  LeafShape l;
  std::vector<cv::Point2d> side_l, side_r;
  for (int i = 0; i <= kSteps; ++i) {
    const double t = static_cast<double>(i) / kSteps;
    // Widest a third of the way from the stalk, pointed at the tip.
    const double half = 0.5 * wid * std::pow(std::sin(CV_PI * std::pow(t, 0.8)), 0.75);
    const double x = (t - 0.5) * len;
    side_l.push_back(turn(x, half * (1 + lobe_skew)));
    side_r.push_back(turn(x, -half * (1 - lobe_skew)));
  }
  l.base = turn(-0.5 * len, 0), l.tip = turn(0.5 * len, 0);
  l.left = side_l;
  for (int i = kSteps; i >= 0; --i)
    l.left.push_back(turn((static_cast<double>(i) / kSteps - 0.5) * len, 0));
  l.right = side_r;
  for (int i = kSteps; i >= 0; --i)
    l.right.push_back(turn((static_cast<double>(i) / kSteps - 0.5) * len, 0));
  l.outline = side_l;
  for (int i = kSteps; i >= 0; --i) l.outline.push_back(side_r[static_cast<size_t>(i)]);
  return l;
}

// Dead-leaf colours (linear RGB) and how often each occurs.
struct LeafColour {
  double r, g, b, weight;
};
constexpr LeafColour kDeadLeaves[] = {
    {0.44, 0.32, 0.17, 3.0},  // tan
    {0.34, 0.21, 0.10, 4.0},  // brown
    {0.36, 0.15, 0.06, 1.5},  // rust (oak, beech)
    {0.50, 0.37, 0.11, 1.0},  // ochre (birch, maple)
    {0.19, 0.12, 0.07, 2.5},  // dark, wet
    {0.27, 0.23, 0.17, 1.5},  // grey-brown, decayed
    {0.20, 0.23, 0.08, 0.4},  // olive, fallen green
};

cv::Scalar DeadLeafColour(std::mt19937_64& rng) {
  double total = 0;
  for (const auto& c : kDeadLeaves) total += c.weight;
  double pick = uni(rng, 0, total);
  const LeafColour* c = &kDeadLeaves[0];
  for (const auto& k : kDeadLeaves) {
    c = &k;
    if ((pick -= k.weight) <= 0) break;
  }
  const double bright = uni(rng, 0.75, 1.25);
  return rgb(c->r * bright * uni(rng, 0.93, 1.07), c->g * bright * uni(rng, 0.93, 1.07),
             c->b * bright * uni(rng, 0.93, 1.07));
}

// Scatters `count` leaves, `len_min`..`len_max` texels long, each over its own cast shadow;
// `darken` multiplies their colour (trampled leaves on a trail are darker).
void ScatterLeaves(cv::Mat& img, int count, double len_min, double len_max, double darken,
                   std::mt19937_64& rng) {
  for (int i = 0; i < count; ++i) {
    const cv::Point2d c(uni(rng, 0, img.cols), uni(rng, 0, img.rows));
    const double len = uni(rng, len_min, len_max);
    const double wid = len * uni(rng, 0.35, 0.65);
    const LeafShape l = LeafShapeAt(len, wid, uni(rng, 0, 2 * CV_PI), uni(rng, -0.2, 0.2));
    const cv::Scalar col = DeadLeafColour(rng) * darken;
    const double curl = uni(rng, 0.7, 0.92);  // the half turned away from the light
    const bool right_dark = uni(rng, 0, 1) < 0.5;
    const cv::Point2d shadow(uni(rng, 0.8, 1.8), uni(rng, 1.0, 2.2));
    const double rib = uni(rng, 1.05, 1.25);
    draw_wrapped(img, c, len, [&](cv::Point2d cc) {
      FillPolygon(img, l.outline, cc + shadow, rgb(0.035, 0.026, 0.018));
      FillPolygon(img, l.left, cc, right_dark ? col : col * curl);
      FillPolygon(img, l.right, cc, right_dark ? col * curl : col);
      const std::vector<cv::Point> rib_line = FixedPoint({l.base, l.tip}, cc);
      cv::line(img, rib_line[0], rib_line[1], col * rib, 1, cv::LINE_8, kShift);
    });
  }
}

// Twigs and roots: bent polylines of `segments` pieces with a shadow below-right.
void ScatterTwigs(cv::Mat& img, int count, double len_min, double len_max, int thick_min,
                  int thick_max, const cv::Scalar& c0, const cv::Scalar& c1, std::mt19937_64& rng) {
  for (int i = 0; i < count; ++i) {
    const cv::Point2d c(uni(rng, 0, img.cols), uni(rng, 0, img.rows));
    const double len = uni(rng, len_min, len_max);
    const int thick = thick_min + static_cast<int>(uni(rng, 0, thick_max - thick_min + 1));
    const double w = uni(rng, 0, 1);
    const cv::Scalar col = (c0 * (1 - w) + c1 * w) * uni(rng, 0.8, 1.2);
    constexpr int kSegments = 5;
    std::vector<cv::Point2d> pts{{0, 0}};
    double ang = uni(rng, 0, 2 * CV_PI);
    for (int k = 0; k < kSegments; ++k) {
      ang += uni(rng, -0.35, 0.35);
      pts.push_back(pts.back() + cv::Point2d(std::cos(ang), std::sin(ang)) * (len / kSegments));
    }
    draw_wrapped(img, c, len + thick, [&](cv::Point2d cc) {
      std::vector<std::vector<cv::Point>> line{FixedPoint(pts, cc + cv::Point2d(1.2, 1.6))};
      cv::polylines(img, line, false, rgb(0.03, 0.022, 0.015), thick, cv::LINE_8, kShift);
      line = {FixedPoint(pts, cc)};
      cv::polylines(img, line, false, col, thick, cv::LINE_8, kShift);
    });
  }
}

}  // namespace

cv::Mat periodic_fbm(int size, int cells_x, int cells_y, int octaves, double persistence,
                     std::mt19937_64& rng) {
  cv::Mat acc = cv::Mat::zeros(size, size, CV_32F);
  double weight = 1.0, total = 0.0;
  for (int o = 0; o < octaves; ++o) {
    const int kx = std::min(size, cells_x << o), ky = std::min(size, cells_y << o);
    cv::Mat grid(ky, kx, CV_32F);
    for (int y = 0; y < ky; ++y)
      for (int x = 0; x < kx; ++x) grid.at<float>(y, x) = static_cast<float>(uni(rng, 0, 1));
    cv::Mat padded, up;
    cv::copyMakeBorder(grid, padded, 2, 2, 2, 2, cv::BORDER_WRAP);
    const int sx = size / kx, sy = size / ky;  // pixels per cell
    cv::resize(padded, up, cv::Size((kx + 4) * sx, (ky + 4) * sy), 0, 0, cv::INTER_CUBIC);
    acc += up(cv::Rect(2 * sx, 2 * sy, size, size)) * weight;
    total += weight;
    weight *= persistence;
  }
  acc /= total;
  return acc;
}

cv::Mat grass_texture(int size, std::mt19937_64& rng) {
  cv::Mat n1 = periodic_fbm(size, 4, 4, 6, 0.6, rng);
  cv::Mat n2 = periodic_fbm(size, 2, 2, 5, 0.55, rng);
  cv::Mat w = (n2 - 0.35) * 3.0;
  cv::threshold(w, w, 1.0, 1.0, cv::THRESH_TRUNC);
  cv::threshold(w, w, 0.0, 0.0, cv::THRESH_TOZERO);
  cv::Mat img =
      mix(solid(size, 0.09, 0.16, 0.05), solid(size, 0.20, 0.15, 0.08), w);  // moss/litter
  img = modulate(img, n1, 0.55, 1.45);
  // Grass blades (roughly upright in the texture's t direction), litter leaves, shadow specks.
  scatter_strokes(img, size * size / 40, 3, 9, 0.8, rgb(0.10, 0.22, 0.05), rgb(0.26, 0.34, 0.10),
                  rng);
  scatter_ellipses(img, size * size / 500, 1.5, 4.0, 0.4, 0.9, rgb(0.30, 0.20, 0.09),
                   rgb(0.42, 0.34, 0.12), rng, 0.5);
  scatter_ellipses(img, size * size / 300, 0.8, 1.8, 0.6, 1.0, rgb(0.03, 0.04, 0.02),
                   rgb(0.06, 0.07, 0.03), rng);
  return img;
}

cv::Mat earth_texture(int size, const Rgb& earth, std::mt19937_64& rng) {
  cv::Mat n1 = periodic_fbm(size, 4, 4, 6, 0.6, rng);
  cv::Mat img = modulate(solid(size, earth.r, earth.g, earth.b), n1, 0.65, 1.35);
  // Gravel: pebbles of grey-brown with a shadow rim; a few darker cracks and stray grass tufts.
  scatter_ellipses(img, size * size / 90, 1.0, 3.5, 0.5, 1.0,
                   rgb(earth.r * 0.7, earth.g * 0.7, earth.b * 0.75), rgb(0.55, 0.53, 0.50), rng,
                   0.45);
  scatter_strokes(img, size * size / 2000, 4, 12, CV_PI,
                  rgb(earth.r * 0.5, earth.g * 0.5, earth.b * 0.5),
                  rgb(earth.r * 0.6, earth.g * 0.55, earth.b * 0.5), rng);
  scatter_strokes(img, size * size / 1500, 3, 7, 0.8, rgb(0.12, 0.20, 0.06), rgb(0.22, 0.28, 0.09),
                  rng);
  return img;
}

cv::Mat bark_texture(int size, bool salient, std::mt19937_64& rng) {
  // Furrows along the trunk (texture t = height): fine across, coarse along.
  cv::Mat n1 = periodic_fbm(size, 16, 2, 4, 0.6, rng);
  cv::Mat n2 = periodic_fbm(size, 4, 4, 5, 0.55, rng);
  cv::Mat img;
  if (!salient) {
    img = modulate(solid(size, 0.20, 0.16, 0.12), n1, 0.35, 1.5);
    cv::Mat moss = (n2 - 0.55) * 4.0;
    cv::threshold(moss, moss, 1.0, 1.0, cv::THRESH_TRUNC);
    cv::threshold(moss, moss, 0.0, 0.0, cv::THRESH_TOZERO);
    img = mix(img, modulate(solid(size, 0.12, 0.20, 0.06), n1, 0.6, 1.3), moss);
    scatter_strokes(img, size * size / 400, 6, 20, 0.15 + CV_PI / 2, rgb(0.05, 0.04, 0.03),
                    rgb(0.09, 0.07, 0.05), rng);
  } else {
    // Birch-like: bright bark with dark horizontal lenticels and patches, much more salient than
    // the trail (the paper's failure case).
    img = modulate(solid(size, 0.85, 0.84, 0.78), n2, 0.8, 1.15);
    scatter_ellipses(img, size * size / 300, 3.0, 9.0, 0.1, 0.3, rgb(0.03, 0.03, 0.03),
                     rgb(0.10, 0.09, 0.08), rng);
    scatter_ellipses(img, size * size / 4000, 6.0, 14.0, 0.4, 0.9, rgb(0.05, 0.05, 0.04),
                     rgb(0.15, 0.13, 0.10), rng);
  }
  return img;
}

cv::Mat foliage_texture(int size, bool salient, std::mt19937_64& rng) {
  cv::Mat n1 = periodic_fbm(size, 4, 4, 5, 0.6, rng);
  cv::Mat img = salient ? modulate(solid(size, 0.30, 0.22, 0.04), n1, 0.5, 1.3)
                        : modulate(solid(size, 0.04, 0.09, 0.02), n1, 0.5, 1.4);
  if (!salient) {
    scatter_ellipses(img, size * size / 25, 1.5, 4.5, 0.35, 0.7, rgb(0.05, 0.13, 0.03),
                     rgb(0.20, 0.36, 0.08), rng, 0.6);
  } else {
    // Autumn-coloured / sunlit yellow-green leaves: bright and saturated.
    scatter_ellipses(img, size * size / 25, 1.5, 4.5, 0.35, 0.7, rgb(0.80, 0.55, 0.05),
                     rgb(0.75, 0.20, 0.04), rng, 0.6);
  }
  return img;
}

cv::Mat rock_texture(int size, std::mt19937_64& rng) {
  cv::Mat n1 = periodic_fbm(size, 4, 4, 6, 0.65, rng);
  cv::Mat img = modulate(solid(size, 0.33, 0.32, 0.30), n1, 0.5, 1.4);
  scatter_ellipses(img, size * size / 200, 1.0, 3.0, 0.5, 1.0, rgb(0.10, 0.10, 0.09),
                   rgb(0.55, 0.55, 0.50), rng);
  scatter_ellipses(img, size * size / 1500, 3.0, 8.0, 0.5, 1.0, rgb(0.30, 0.34, 0.20),
                   rgb(0.45, 0.48, 0.30), rng);  // lichen
  return img;
}

cv::Mat LeafLitterTexture(int size, double texel_m, std::mt19937_64& rng) {
  // Humus between the leaves: dark, slowly varying.
  cv::Mat n1 = periodic_fbm(size, 8, 8, 5, 0.55, rng);
  cv::Mat img = modulate(solid(size, 0.075, 0.055, 0.035), n1, 0.6, 1.4);
  // Leaves 4-11 cm long (beech, oak, birch, maple), in layers: about 2.6 leaf areas per unit of
  // ground, so little humus shows; the later ones lie on top.
  const double len_min = 0.04 / texel_m, len_max = 0.11 / texel_m;
  const double mean_area = 0.5 * 0.5 * (len_min + len_max) * 0.5 * (len_min + len_max) * 0.6;
  const int leaves = static_cast<int>(2.6 * size * size / mean_area);
  ScatterLeaves(img, leaves, len_min, len_max, 1.0, rng);
  // Twigs 8-35 cm, seeds / beech-nut husks, a few green sprouts.
  ScatterTwigs(img, size * size / 9000, 0.08 / texel_m, 0.35 / texel_m, 1, 3,
               rgb(0.11, 0.08, 0.055), rgb(0.24, 0.19, 0.13), rng);
  scatter_ellipses(img, size * size / 4000, 0.004 / texel_m, 0.009 / texel_m, 0.6, 1.0,
                   rgb(0.16, 0.10, 0.05), rgb(0.30, 0.20, 0.10), rng, 0.6);
  scatter_strokes(img, size * size / 20000, 0.01 / texel_m, 0.025 / texel_m, 0.8,
                  rgb(0.10, 0.20, 0.05), rgb(0.18, 0.30, 0.08), rng);
  // Drifts: leaves lie deeper and drier in some places, thinner and damper in others.
  return modulate(img, periodic_fbm(size, 4, 4, 3, 0.5, rng), 0.85, 1.15);
}

cv::Mat PackedEarthTexture(int size, double texel_m, const Rgb& earth, std::mt19937_64& rng) {
  // Trodden soil: broad, gentle variation and a faint fine grain, no pebble field.
  cv::Mat broad = periodic_fbm(size, 4, 4, 4, 0.5, rng);
  cv::Mat grain = periodic_fbm(size, 128, 128, 2, 0.5, rng);
  cv::Mat img = modulate(solid(size, earth.r, earth.g, earth.b), broad, 0.85, 1.15);
  img = modulate(img, grain, 0.95, 1.05);
  // Damp, darker patches where water stands.
  cv::Mat damp = (periodic_fbm(size, 8, 8, 3, 0.5, rng) - 0.55) * 5.0;
  cv::threshold(damp, damp, 1.0, 1.0, cv::THRESH_TRUNC);
  cv::threshold(damp, damp, 0.0, 0.0, cv::THRESH_TOZERO);
  img = modulate(img, 1.0 - damp, 0.82, 1.0);
  // A few embedded stones (0.5-2 cm), roots crossing the trail, trampled leaves (~4% cover).
  scatter_ellipses(img, size * size / 3500, 0.005 / texel_m, 0.02 / texel_m, 0.5, 1.0,
                   rgb(earth.r * 0.9, earth.g * 0.9, earth.b * 0.9), rgb(0.26, 0.24, 0.20), rng,
                   0.35);
  ScatterTwigs(img, std::max(1, size * size / 200000), 0.3 / texel_m, 0.9 / texel_m, 2, 4,
               rgb(earth.r * 0.55, earth.g * 0.5, earth.b * 0.45),
               rgb(earth.r * 0.8, earth.g * 0.7, earth.b * 0.6), rng);
  const double len_min = 0.04 / texel_m, len_max = 0.09 / texel_m;
  const double mean_area = 0.5 * 0.5 * (len_min + len_max) * 0.5 * (len_min + len_max) * 0.6;
  ScatterLeaves(img, static_cast<int>(0.04 * size * size / mean_area), len_min, len_max, 0.7, rng);
  return img;
}

}  // namespace trailscope::trailsim::detail
