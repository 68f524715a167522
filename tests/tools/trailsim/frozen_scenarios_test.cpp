// Every named scenario is frozen (README.md, "Scenarios"): make_world, the renderer and the image
// effects must give it bit-identical worlds and frames however trailsim grows. The checksums of
// the six original scenarios were computed with this same file built against 977c90b (the issues'
// reference commit; there the two ground textures were named `grass` and `earth`), those of
// `wander` and `litter` at the commit that added them (issue 14), and printed with
//   TRAILSIM_PRINT_CHECKSUMS=1 trailsim_frozen_scenarios_test
// They depend on the exact floating-point results of the compiler, libm and OpenCV of Debian 12
// on x86-64; another toolchain may need them recomputed from those commits the same way.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "trailscope/trailsim/image_effects.h"
#include "trailscope/trailsim/scenario_params.h"
#include "world_checksum.h"

namespace sim = trailscope::trailsim;

namespace {

constexpr uint64_t kSeed = 3;
constexpr int kFrames = 120;
constexpr int kRenderedFrames[] = {0, 60, 119};

struct Reference {
  const char* scenario;
  uint64_t world;
  uint64_t frames[3];  // kRenderedFrames at 160x120
  uint64_t effects;    // frame 60 after apply_image_effects
};

// The original six computed at 977c90b, wander and litter at their first commit (see above).
constexpr Reference kReference[] = {
    {"straight",
     0xa5d7fe62362be147ull,
     {0x4053eee9b0b61181ull, 0x49ff7aa1455e8b83ull, 0x8629f44d759a4e63ull},
     0x358799267c1725a3ull},
    {"curved",
     0x16d78401a5eb92ecull,
     {0x354086d8b9b67650ull, 0x9f766b6c3ea80d8cull, 0x852231f4dd8cbe96ull},
     0xb242a9828691493cull},
    {"fork",
     0x8d25f1092d0eecafull,
     {0xa69bb4d0e3981148ull, 0x3e56070820091d8bull, 0x3acde896fb227204ull},
     0xb84f52f0fded9cc9ull},
    {"distractors",
     0xabf2f61b474e8a86ull,
     {0x92a1d145ef3a93b4ull, 0x58c9d0c31931b995ull, 0xee85bef15d0eb024ull},
     0xd17db0377679ff12ull},
    {"slope",
     0xafd5f9247b28856dull,
     {0x5ee4c7f2e2af6125ull, 0x61fb0aff14a40dfbull, 0x2b92c585c2375e7aull},
     0x4541767dc63c6d97ull},
    {"dark",
     0xdf58e52868d2d35eull,
     {0x250d94dd22009840ull, 0xcddd84a9ab792622ull, 0xce5553f588db0019ull},
     0x1c949a65be341e83ull},
    {"wander",
     0x15ad099b8ee13981ull,
     {0x59ba63bc1fa1a668ull, 0x8f7032691963109bull, 0xbf7d83af8eb1b7eeull},
     0x88fca3e7dba79326ull},
    {"litter",
     0xb2fa2000d37d2bb9ull,
     {0xeabb7562d02ae4efull, 0xc889bdddccafd318ull, 0x06d7007ff47a021bull},
     0xcef53b18e150fbe6ull},
};

Reference Compute(const std::string& name) {
  Reference r{};
  const sim::World w = sim::make_world(sim::scenario_by_name(name), kSeed, kFrames);
  r.world = sim::testing::WorldChecksum(w);
  const sim::Renderer renderer(w, sim::camera_for_size(160, 120));
  for (int i = 0; i < 3; ++i)
    r.frames[i] = sim::testing::FrameChecksum(renderer.render(kRenderedFrames[i]));
  sim::RenderedFrame f = renderer.render(60);
  sim::apply_image_effects(renderer, f, &f.bgr);
  sim::testing::Checksum h;
  h.Mat(f.bgr);
  r.effects = h.value();
  return r;
}

}  // namespace

TEST(FrozenScenarios, EveryNamedScenarioIsBitIdenticalToItsFirstCommit) {
  const bool print = std::getenv("TRAILSIM_PRINT_CHECKSUMS") != nullptr;
  for (const Reference& ref : kReference) {
    const Reference now = Compute(ref.scenario);
    if (print)
      std::printf(
          "    {\"%s\", 0x%016llxull, {0x%016llxull, 0x%016llxull, 0x%016llxull}, "
          "0x%016llxull},\n",
          ref.scenario, static_cast<unsigned long long>(now.world),
          static_cast<unsigned long long>(now.frames[0]),
          static_cast<unsigned long long>(now.frames[1]),
          static_cast<unsigned long long>(now.frames[2]),
          static_cast<unsigned long long>(now.effects));
    EXPECT_EQ(now.world, ref.world) << ref.scenario << ": make_world changed";
    for (int i = 0; i < 3; ++i)
      EXPECT_EQ(now.frames[i], ref.frames[i])
          << ref.scenario << ": frame " << kRenderedFrames[i] << " changed";
    EXPECT_EQ(now.effects, ref.effects) << ref.scenario << ": image effects changed";
  }
}
