#include "trailscope/detector_swarm/agents.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>

namespace trailscope::detector_swarm {
namespace {

// A dark map with a bright vertical band at x ∈ [band_x0, band_x0 + width).
cv::Mat BandMap(int band_x0, int width) {
  cv::Mat m(60, 80, CV_8U, cv::Scalar(30));
  m(cv::Rect(band_x0, 0, width, 60)).setTo(200);
  return m;
}

TEST(AgentsTest, PheromoneConcentratesOnABrightVerticalBand) {
  const cv::Mat band = BandMap(44, 8);
  cv::Mat field = cv::Mat::zeros(60, 80, CV_32F);
  AgentSwarm swarm{AgentOptions{}};
  AgentFrameInput in;
  in.intensity = &band;
  in.colour = &band;
  in.field = &field;
  in.h_max = 40;
  std::mt19937_64 rng(3);
  AgentFrameOutput out;
  swarm.Run(in, &rng, &out, true);
  ASSERT_EQ(out.traces.size(), 40u);
  // Column profile of P over the agents' rows: its mass concentrates on the band (± the
  // deposit's lateral spread of 6).
  cv::Mat cols;
  cv::reduce(out.frame_pheromone, cols, 0, cv::REDUCE_SUM, CV_64F);
  double on = 0, total = 0;
  for (int x = 0; x < 80; ++x) {
    total += cols.at<double>(x);
    if (x >= 44 - 6 && x < 52 + 6) on += cols.at<double>(x);
  }
  std::printf("[ band     ] pheromone fraction on the band (±6): %.3f\n", on / total);
  EXPECT_GT(on / total, 0.6) << "fraction of pheromone on the band";
  cv::Point peak;
  cv::minMaxLoc(cols, nullptr, nullptr, nullptr, &peak);
  EXPECT_GE(peak.x, 42);
  EXPECT_LE(peak.x, 53);
  // Most agents end on the band.
  int ended_on = 0;
  for (const AgentTrace& t : out.traces) {
    if (t.path.back().x >= 42 && t.path.back().x < 54) ++ended_on;
  }
  EXPECT_GT(ended_on, 24);
}

// Issue 4 bug: the frame pheromone P (the field's input) was built from the walk maps, which start
// at 0.1·255·F, so F fed its own input and stayed wherever it first settled. P must hold the
// agents' own deposits only (authors' code keeps pheromoneMapI/C apart from the maps the p-ants
// walk on): a field blob away from the band leaves no trace in P, and the deposit-only maps equal
// the walk maps minus the feedback and the cross-deposit.
TEST(AgentsTest, FieldFeedbackGuidesAgentsButStaysOutOfTheFramePheromone) {
  const cv::Mat band = BandMap(44, 8);
  cv::Mat field = cv::Mat::zeros(60, 80, CV_32F);
  field(cv::Rect(8, 30, 10, 25)).setTo(1.0f);  // a strong field blob far left of the band
  AgentFrameInput in;
  in.intensity = &band;
  in.colour = &band;
  in.field = &field;
  in.h_max = 40;
  // No agents: P is empty (flat 0) however strong F is; with the old reading it is F's blob.
  {
    AgentOptions o;
    o.agents_per_map = 0;
    AgentFrameOutput out;
    std::mt19937_64 rng(1);
    AgentSwarm(o).Run(in, &rng, &out);
    double mx = 0;
    cv::minMaxLoc(out.frame_pheromone, nullptr, &mx);
    EXPECT_EQ(mx, 0.0);
    o.frame_pheromone = AgentOptions::FramePheromone::kWalkMaps;
    AgentSwarm(o).Run(in, &rng, &out);
    EXPECT_NEAR(out.frame_pheromone.at<float>(40, 12), 255.0f, 1e-3);
  }
  // With agents: the walk maps still start at 0.1·255·F (guidance), the deposit-only maps hold
  // exactly the own deposits: own walk map = feedback + own deposits + 0.3 x the other's deposits.
  AgentOptions o;
  o.pheromone_saturation = 1e9;  // no saturation, so the sums are exact
  AgentFrameOutput out;
  std::mt19937_64 rng(2);
  AgentSwarm(o).Run(in, &rng, &out, true);
  cv::Mat feedback = field * (0.1 * 255.0);
  for (int m = 0; m < 2; ++m) {
    cv::Mat expect = feedback + out.deposits_only[m] + 0.3 * out.deposits_only[1 - m];
    EXPECT_LT(cv::norm(out.pheromone[m], expect, cv::NORM_INF), 1e-3) << "map " << m;
  }
  // P is exactly the stretched, 7x7-blurred mean of the deposit-only maps.
  cv::Mat mean = 0.5 * (out.deposits_only[0] + out.deposits_only[1]), p;
  cv::normalize(mean, p, 0, 255, cv::NORM_MINMAX, CV_32F);
  cv::GaussianBlur(p, p, cv::Size(7, 7), 0.0);
  EXPECT_LT(cv::norm(out.frame_pheromone, p, cv::NORM_INF), 1e-3);
  // And the pheromone mass is on the band, not on the blob.
  cv::Mat cols;
  cv::reduce(out.frame_pheromone, cols, 0, cv::REDUCE_SUM, CV_64F);
  double on = 0, blob = 0;
  for (int x = 0; x < 80; ++x) {
    if (x >= 38 && x < 58) on += cols.at<double>(x);
    if (x >= 8 && x < 18) blob += cols.at<double>(x);
  }
  EXPECT_GT(on, 3.0 * blob);
}

// The launch test's pheromone term as the window maximum (authors' createPheroVect, an option):
// with φ = 1 and pheromone only in column 20 of the launch rows, every launch falls within the
// 9-wide window around it.
TEST(AgentsTest, LaunchOnTheWindowMaximumOfThePheromone) {
  const cv::Mat dark(60, 80, CV_8U, cv::Scalar(0));
  cv::Mat field = cv::Mat::zeros(60, 80, CV_32F);
  field(cv::Rect(20, 50, 1, 6)).setTo(10.0f);  // walk maps start at min(255, 0.1·255·F) = 255
  AgentOptions o;
  o.launch_pheromone_max = true;
  o.phi_initial = 1.0;
  AgentFrameInput in;
  in.intensity = &dark;
  in.colour = &dark;
  in.field = &field;
  in.h_max = 40;
  AgentFrameOutput out;
  std::mt19937_64 rng(4);
  AgentSwarm(o).Run(in, &rng, &out, true);
  ASSERT_EQ(out.traces.size(), 40u);
  double rejections = 0;
  for (const AgentTrace& t : out.traces) {
    EXPECT_GE(t.launch.x, 16);
    EXPECT_LE(t.launch.x, 24);
    rejections += t.launch_rejections / 40.0;
  }
  // Max: a draw inside the window is always accepted (p = 255), so ~61/9 ≈ 7 draws per launch;
  // the mean (255/9 ≈ 28 in the window) accepts ~11% of those, ~60 draws per launch.
  EXPECT_LT(rejections, 15.0);
  o.launch_pheromone_max = false;
  AgentSwarm(o).Run(in, &rng, &out, true);
  double mean_rejections = 0;
  for (const AgentTrace& t : out.traces) mean_rejections += t.launch_rejections / 40.0;
  EXPECT_GT(mean_rejections, 30.0);
}

// Φ = 2R/255 + 2 laid with weights max(0, 1 − 0.15|k|), k ∈ [−6, 6], cross-deposit 0.3.
TEST(AgentsTest, DepositFollowsTheFormula) {
  AgentOptions o;
  o.pheromone_saturation = 1e9;  // no saturation, so sums are exact
  AgentSwarm swarm(o);
  const cv::Mat band = BandMap(36, 8);
  cv::Mat field = cv::Mat::zeros(60, 80, CV_32F);
  AgentFrameInput in;
  in.intensity = &band;
  in.colour = &band;
  in.field = &field;
  in.h_max = 40;
  cv::Mat own = cv::Mat::zeros(60, 80, CV_32F), other = own.clone();
  std::mt19937_64 rng(5);
  const AgentTrace t = swarm.RunAgent(band, &own, &other, {40, 52}, in, &rng);
  ASSERT_TRUE(t.deposited);
  // Reward: mean over the path of C·(60 − y)/h_max.
  double r = 0;
  for (const cv::Point& p : t.path) r += band.at<uint8_t>(p) * (60.0 - p.y) / 40.0;
  r /= t.path.size();
  EXPECT_NEAR(t.reward, r, 1e-9);
  EXPECT_NEAR(t.amount, 2.0 * r / 255.0 + 2.0, 1e-9);
  double expected = 0;
  for (const cv::Point& p : t.path) {
    for (int k = -6; k <= 6; ++k) {
      if (p.x + k >= 0 && p.x + k < 80)
        expected += t.amount * std::max(0.0, 1.0 - 0.15 * std::abs(k));
    }
  }
  EXPECT_NEAR(cv::sum(own)[0], expected, 1e-3 * expected);
  EXPECT_NEAR(cv::sum(other)[0], 0.3 * expected, 1e-3 * expected);
  EXPECT_LE(static_cast<int>(t.path.size()), 50);
  // Distance form of h_max: no visited point is farther than h_max from the launch point.
  for (const cv::Point& p : t.path) EXPECT_LE(std::hypot(p.x - 40.0, p.y - 52.0), 40.0 + 1e-9);
}

// The obstacle factor: the same walk (same random stream), modulated as the formula says.
TEST(AgentsTest, ObstacleModulationLowersTheDepositAsTheFormulaSays) {
  AgentOptions o;
  o.pheromone_saturation = 1e9;
  AgentSwarm swarm(o);
  const cv::Mat band = BandMap(36, 8);
  cv::Mat field = cv::Mat::zeros(60, 80, CV_32F);
  cv::Mat mask = cv::Mat::zeros(60, 80, CV_8U);
  mask(cv::Rect(0, 0, 80, 35)).setTo(1);  // obstacles on the upper part of the walk
  for (ObstacleCombination mode : {ObstacleCombination::kMultiply, ObstacleCombination::kAdd}) {
    AgentFrameInput in;
    in.intensity = &band;
    in.colour = &band;
    in.field = &field;
    in.h_max = 40;
    cv::Mat own0 = cv::Mat::zeros(60, 80, CV_32F), oth0 = own0.clone();
    cv::Mat own1 = own0.clone(), oth1 = own0.clone();
    std::mt19937_64 rng0(9), rng1(9);
    const AgentTrace plain = swarm.RunAgent(band, &own0, &oth0, {40, 52}, in, &rng0);
    in.obstacles = &mask;
    in.combination = mode;
    const AgentTrace aided = swarm.RunAgent(band, &own1, &oth1, {40, 52}, in, &rng1);
    ASSERT_EQ(plain.path, aided.path);  // the mask changes deposits, never the walk
    int o_a = 0;
    for (const cv::Point& p : aided.path) o_a += mask.at<uint8_t>(p);
    const int m_a = static_cast<int>(aided.path.size());
    ASSERT_GT(o_a, 0);
    ASSERT_LT(o_a, m_a);
    EXPECT_EQ(aided.obstacle_steps, o_a);
    const double f = std::sqrt(1.0 - static_cast<double>(o_a) / m_a);
    const double expected_r =
        mode == ObstacleCombination::kMultiply ? plain.reward * f : plain.reward + f;
    EXPECT_NEAR(aided.modulated_reward, expected_r, 1e-9);
    EXPECT_NEAR(aided.amount, 2.0 * expected_r / 255.0 + 2.0, 1e-9);
    // The deposited mass scales with Φ: exact ratio of the sums.
    EXPECT_NEAR(cv::sum(own1)[0] / cv::sum(own0)[0], aided.amount / plain.amount, 1e-5);
    if (mode == ObstacleCombination::kMultiply) {
      EXPECT_LT(aided.amount, plain.amount);
    }
  }
  // A walk entirely on obstacles: R·0 = 0 < ε → no deposit at all.
  cv::Mat all = cv::Mat::ones(60, 80, CV_8U);
  AgentFrameInput in;
  in.intensity = &band;
  in.colour = &band;
  in.field = &field;
  in.h_max = 40;
  in.obstacles = &all;
  cv::Mat own = cv::Mat::zeros(60, 80, CV_32F), oth = own.clone();
  std::mt19937_64 rng(9);
  const AgentTrace t = swarm.RunAgent(band, &own, &oth, {40, 52}, in, &rng);
  EXPECT_FALSE(t.deposited);
  EXPECT_EQ(cv::countNonZero(own), 0);
}

// Image-row form of h_max: no agent climbs above row 60 − h_max.
TEST(AgentsTest, RowFormOfHmaxStopsAtTheRow) {
  AgentOptions o;
  o.h_max_mode = HmaxMode::kImageRow;
  AgentSwarm swarm(o);
  const cv::Mat band = BandMap(36, 8);
  cv::Mat field = cv::Mat::zeros(60, 80, CV_32F);
  AgentFrameInput in;
  in.intensity = &band;
  in.colour = &band;
  in.field = &field;
  in.h_max = 30;
  std::mt19937_64 rng(2);
  AgentFrameOutput out;
  swarm.Run(in, &rng, &out, true);
  int reached = 0;
  for (const AgentTrace& t : out.traces) {
    for (const cv::Point& p : t.path) EXPECT_GE(p.y, 30);
    if (t.path.back().y <= 32) ++reached;
  }
  EXPECT_GT(reached, 0);
}

TEST(AgentsTest, SameSeedSameOutputDifferentSeedDifferent) {
  const cv::Mat band = BandMap(20, 10);
  cv::Mat field(60, 80, CV_32F);
  cv::randu(field, 0.0, 1.0);
  AgentSwarm swarm{AgentOptions{}};
  AgentFrameInput in;
  in.intensity = &band;
  in.colour = &band;
  in.field = &field;
  in.h_max = 40;
  AgentFrameOutput a, b, c;
  std::mt19937_64 r1(1), r2(1), r3(2);
  swarm.Run(in, &r1, &a);
  swarm.Run(in, &r2, &b);
  swarm.Run(in, &r3, &c);
  EXPECT_EQ(cv::norm(a.frame_pheromone, b.frame_pheromone, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(a.frame_pheromone, c.frame_pheromone, cv::NORM_INF), 0.0);
}

TEST(AgentsTest, RejectsBadOptionsAndInputs) {
  AgentOptions o;
  o.launch_x_max = 5;
  EXPECT_FALSE(o.IsValid(nullptr));
  AgentSwarm swarm{AgentOptions{}};
  AgentFrameInput in;
  std::mt19937_64 rng(1);
  AgentFrameOutput out;
  EXPECT_THROW(swarm.Run(in, &rng, &out), std::invalid_argument);
}

}  // namespace
}  // namespace trailscope::detector_swarm
