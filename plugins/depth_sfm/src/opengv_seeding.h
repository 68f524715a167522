// OpenGV's SampleConsensusProblem seeds its std::mt19937 from time(0) + clock() (randomSeed = true)
// or from the constant 12345 (randomSeed = false), and draws through rng_gen_, a std::function that
// holds a *copy* of the engine bound at construction (see opengv/sac/implementation/
// SampleConsensusProblem.hpp). Reseeding rng_alg_ would therefore have no effect; we replace the
// public rng_gen_ by one bound to an engine seeded from our own stream, which makes OpenGV's
// RANSAC a deterministic function of the SparseSfm seed.
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <random>

namespace trailscope::depth_sfm::internal {

template <typename Problem>
void SeedOpengvProblem(Problem& problem, uint64_t seed) {
  std::mt19937 engine(static_cast<std::mt19937::result_type>(seed ^ (seed >> 32)));
  std::uniform_int_distribution<> dist(0, std::numeric_limits<int>::max());
  problem.rng_gen_ =
      std::make_shared<std::function<int()>>([engine, dist]() mutable { return dist(engine); });
}

}  // namespace trailscope::depth_sfm::internal
