// Internal: procedural colour textures of the world's materials (tiling, seeded).
#pragma once

#include <opencv2/core.hpp>
#include <random>

#include "trailscope/trailsim/scenario_params.h"

namespace trailscope::trailsim::detail {

// Tiling fractal noise in about [0, 1]: octave o is a random (cells_x·2^o) x (cells_y·2^o) lattice,
// cubic-interpolated with wrap-around, weighted persistence^o. size, cells_x, cells_y powers of
// two.
cv::Mat periodic_fbm(int size, int cells_x, int cells_y, int octaves, double persistence,
                     std::mt19937_64& rng);

// Textures (CV_32FC3, linear RGB, tiling).
cv::Mat grass_texture(int size, std::mt19937_64& rng);
cv::Mat earth_texture(int size, const Rgb& earth, std::mt19937_64& rng);
cv::Mat bark_texture(int size, bool salient, std::mt19937_64& rng);
cv::Mat foliage_texture(int size, bool salient, std::mt19937_64& rng);
cv::Mat rock_texture(int size, std::mt19937_64& rng);
// Leaf litter of a deciduous forest floor: layers of fallen leaves (each with a midrib, a curled
// darker half and a cast shadow) over dark humus, with twigs and seeds: a rough mosaic whose luma
// changes at the scale of single leaves. `texel_m`: world size of one texel (leaf sizes are in m).
cv::Mat LeafLitterTexture(int size, double texel_m, std::mt19937_64& rng);
// Packed trail earth: smooth, slowly varying trodden soil of colour `earth` with damp patches, a
// few embedded stones, crossing roots and trampled leaves.
cv::Mat PackedEarthTexture(int size, double texel_m, const Rgb& earth, std::mt19937_64& rng);

}  // namespace trailscope::trailsim::detail
