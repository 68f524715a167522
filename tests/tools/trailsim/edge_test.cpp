// trailsim at the edges of its declared ranges (issue 18 item 6): 16x16 renders of every named
// scenario, cameras at and beyond the declared focal bounds, scenario parameters at the ends of
// their ranges, and extreme image effects. Each render is clean (an image of the camera's size,
// depth finite and 0 or within the rendered range, masks 0/255) or a clean
// std::invalid_argument naming the value.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <opencv2/core.hpp>

#include "trailscope/trailsim/image_effects.h"
#include "trailscope/trailsim/renderer.h"
#include "trailscope/trailsim/world.h"

namespace sim = trailscope::trailsim;

namespace {

void ExpectClean(const sim::RenderedFrame& f, const trailscope::PinholeCamera& cam,
                 double max_range, const std::string& what) {
  ASSERT_EQ(f.bgr.cols, cam.width) << what;
  ASSERT_EQ(f.bgr.rows, cam.height) << what;
  ASSERT_EQ(f.bgr.type(), CV_8UC3) << what;
  for (int y = 0; y < f.depth_m.rows; ++y)
    for (int x = 0; x < f.depth_m.cols; ++x) {
      const float d = f.depth_m.at<float>(y, x);
      ASSERT_TRUE(d == 0 || (std::isfinite(d) && d > 0 && d <= max_range + 1e-3))
          << what << " depth (" << x << ", " << y << ") = " << d;
    }
  for (const cv::Mat* m : {&f.trail_mask, &f.obstacle_mask})
    EXPECT_EQ(cv::countNonZero((*m != 0) & (*m != 255)), 0) << what;
  EXPECT_TRUE(f.T_world_cam.matrix().allFinite()) << what;
}

void RenderSome(const sim::ScenarioParams& p, const trailscope::PinholeCamera& cam,
                const std::string& what, int frames = 3) {
  const sim::World w = sim::make_world(p, 1, frames);
  const sim::Renderer r(w, cam);
  for (int i = 0; i < frames; ++i) {
    const sim::RenderedFrame f = r.render(i);
    ExpectClean(f, cam, p.lighting.max_range_m, what + " frame " + std::to_string(i));
    cv::Mat bgr = f.bgr.clone();
    sim::apply_image_effects(r, f, &bgr);
    ASSERT_EQ(bgr.size(), f.bgr.size()) << what;
  }
}

TEST(TrailsimEdges, EveryScenarioRendersCleanAtSixteenBySixteen) {
  for (const std::string& name : sim::scenario_names())
    RenderSome(sim::scenario_by_name(name), sim::camera_for_size(16, 16), name);
  EXPECT_THROW(sim::camera_for_size(15, 16), std::invalid_argument);
}

TEST(TrailsimEdges, CamerasOutsideTheDeclaredRangeAreRefusedWithTheirValues) {
  const sim::World w = sim::make_world(sim::scenario_by_name("straight"), 1, 2);
  const double inf = std::numeric_limits<double>::infinity(),
               nan = std::numeric_limits<double>::quiet_NaN();
  // 0.1 and 100 x the larger side (64): 6.4 to 6400 pixels.
  const std::pair<double, const char*> cases[] = {{1e200, "fx=1e+200"}, {1e-300, "fx=1e-300"},
                                                  {6.3, "fx=6.3"},      {6401, "fx=6401"},
                                                  {inf, "fx=inf"},      {nan, "fx=nan"}};
  for (const auto& [f, says] : cases) {
    trailscope::PinholeCamera cam = sim::camera_for_size(64, 48);
    cam.fx = cam.fy = f;
    try {
      sim::Renderer r(w, cam);
      ADD_FAILURE() << "f=" << f << " was accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
    }
  }
}

TEST(TrailsimEdges, FocalLengthsAtTheDeclaredBoundsRenderClean) {
  for (double per_side : {0.1, 100.0}) {
    trailscope::PinholeCamera cam = sim::camera_for_size(64, 48);
    cam.fx = cam.fy = per_side * 64;
    RenderSome(sim::scenario_by_name("fork"), cam, "f=" + std::to_string(cam.fx));
  }
}

TEST(TrailsimEdges, ParametersAtTheEndsOfTheirRangesRenderClean) {
  struct Case {
    const char* name;
    void (*set)(sim::ScenarioParams*);
  };
  const Case cases[] = {
      {"widest, most curved trail",
       [](sim::ScenarioParams* p) {
         p->trail.width_m = 5.0, p->trail.width_variation_m = 2.49;
         p->trail.curvature_max_per_m = 0.2, p->trail.curvature_wavelength_m = 1.001;
       }},
      {"narrowest trail, no contrast",
       [](sim::ScenarioParams* p) {
         p->trail.width_m = 0.3, p->trail.width_variation_m = 0, p->trail.contrast = 0;
         p->trail.edge_softness_m = 1e-9;
       }},
      {"steepest slopes, largest undulation",
       [](sim::ScenarioParams* p) {
         p->terrain.slope_deg = -30, p->terrain.undulation_amplitude_m = 2;
         p->terrain.undulation_wavelength_m = 2, p->terrain.grass_texture_m = 0.1001;
       }},
      {"densest forest",
       [](sim::ScenarioParams* p) {
         p->vegetation.tree_density_per_m2 = 1, p->vegetation.bush_density_per_m2 = 1;
         p->vegetation.foliage_fraction = 1;
       }},
      {"shortest range, no light",
       [](sim::ScenarioParams* p) {
         p->lighting.max_range_m = 5.001, p->lighting.fog_distance_m = 1e-9;
         p->lighting.ambient = 0, p->lighting.sun_intensity = 0, p->lighting.canopy_sun = 0;
         p->lighting.exposure = 1e-300;
       }},
      {"longest range, overexposed",
       [](sim::ScenarioParams* p) {
         p->lighting.max_range_m = 65, p->lighting.fog_distance_m = 1e300;
         p->lighting.exposure = 1e300, p->lighting.sun_elevation_deg = 90;
       }},
      {"looking up, lowest flight",
       [](sim::ScenarioParams* p) {
         p->flight.pitch_deg = -30, p->flight.height_m = 0.5, p->flight.height_variation_m = 0;
         p->flight.heading_offset_max_deg = 60, p->flight.wander_gain = 10;
       }},
      {"looking down, hovering",
       [](sim::ScenarioParams* p) { p->flight.pitch_deg = 80, p->flight.speed_mps = 0; }},
      {"extreme effects",
       [](sim::ScenarioParams* p) {
         p->effects.noise_sigma = 1e30, p->effects.motion_blur = 1;
         p->effects.exposure_variation = 0.999, p->effects.jpeg_quality = 1;
       }},
  };
  for (const Case& c : cases) {
    sim::ScenarioParams p = sim::scenario_by_name("straight");
    c.set(&p);
    std::string why;
    ASSERT_TRUE(p.IsValid(&why)) << c.name << ": " << why;
    RenderSome(p, sim::camera_for_size(32, 32), c.name);
  }
}

TEST(TrailsimEdges, AFrameRateSoLowTheFlightCannotBeBuiltIsRefused) {
  sim::ScenarioParams p = sim::scenario_by_name("straight");
  p.flight.fps = 1e-300;  // valid on its own; 3 frames then span 3e300 s of flight
  EXPECT_THROW(sim::make_world(p, 1, 3), std::invalid_argument);
}

}  // namespace
