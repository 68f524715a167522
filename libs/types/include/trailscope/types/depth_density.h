// How dense a depth source's inverse-depth map is: dense (every pixel), semi-dense (the pixels with
// image gradient) or sparse (feature points). Consumers adapt their filters to it (ground_ransac's
// neighbour support, normals); keyframes.jsonl writes its name ("density", docs/conventions.md).
#pragma once

#include <optional>
#include <string_view>

namespace trailscope {

enum class DepthDensity { kDense, kSemiDense, kSparse };

// "dense", "semi_dense", "sparse": the names keyframes.jsonl and the parameters use.
inline const char* ToString(DepthDensity density) {
  switch (density) {
    case DepthDensity::kDense:
      return "dense";
    case DepthDensity::kSemiDense:
      return "semi_dense";
    case DepthDensity::kSparse:
      return "sparse";
  }
  return "?";
}

// The inverse of ToString; any other text gives std::nullopt.
inline std::optional<DepthDensity> ParseDepthDensity(std::string_view text) {
  if (text == "dense") return DepthDensity::kDense;
  if (text == "semi_dense") return DepthDensity::kSemiDense;
  if (text == "sparse") return DepthDensity::kSparse;
  return std::nullopt;
}

}  // namespace trailscope
