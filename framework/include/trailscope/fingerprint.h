// The build fingerprint a plugin must share with the host (docs/architecture.md, "Plugins"):
// compiler and version, libstdc++ ABI, C++ standard, Eigen version and alignment, OpenCV version.
// Expanded in the plugin's own translation unit, so it records how the plugin was built.
#pragma once

#include <Eigen/Core>
#include <opencv2/core/version.hpp>

#define TRAILSCOPE_STR2_(x) #x
#define TRAILSCOPE_STR_(x) TRAILSCOPE_STR2_(x)

#if defined(__clang__)
#define TRAILSCOPE_COMPILER_ "clang " __clang_version__
#elif defined(__GNUC__)
#define TRAILSCOPE_COMPILER_ "gcc " __VERSION__
#else
#define TRAILSCOPE_COMPILER_ "unknown"
#endif

#if defined(_GLIBCXX_USE_CXX11_ABI)
#define TRAILSCOPE_CXXABI_ TRAILSCOPE_STR_(_GLIBCXX_USE_CXX11_ABI)
#else
#define TRAILSCOPE_CXXABI_ "n/a"
#endif

#define TRAILSCOPE_BUILD_FINGERPRINT \
  TRAILSCOPE_COMPILER_ ";cxx11abi=" TRAILSCOPE_CXXABI_ ";std=" TRAILSCOPE_STR_(__cplusplus) \
  ";eigen=" TRAILSCOPE_STR_(EIGEN_WORLD_VERSION) "." TRAILSCOPE_STR_(EIGEN_MAJOR_VERSION) "." \
  TRAILSCOPE_STR_(EIGEN_MINOR_VERSION) ";eigen_align=" TRAILSCOPE_STR_(EIGEN_MAX_ALIGN_BYTES) \
  ";opencv=" CV_VERSION
