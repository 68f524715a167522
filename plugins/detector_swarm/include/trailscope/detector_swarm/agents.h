// The p-ants of the original detector (Santana et al. 2013; algorithms.md "Agents" and
// "Pheromone"), with the paper's obstacle-modulated deposit.
#pragma once

#include <array>
#include <cstdint>
#include <opencv2/core.hpp>
#include <random>
#include <string>
#include <vector>

#include "trailscope/detector_swarm/obstacle_aid.h"

namespace trailscope::detector_swarm {

// How h_max limits an agent's climb.
enum class HmaxMode {
  kDistanceFromLaunch,  // stop when the distance from the launch point exceeds h_max (authors'
                        // code)
  kImageRow,            // stop above the row reward_row_origin − h_max (the paper's text)
};

// Where an agent samples the five regions around it.
enum class RegionSampling {
  // The twelve neighbours at 2, 4, 6 px shared out over the five regions (the layout of the
  // authors' code): left (−2,0) (−4,0) (−6,0); up-left (−2,−2) (−4,−2); up (0,−2) (0,−4);
  // up-right (2,−2) (4,−2); right (2,0) (4,0) (6,0).
  kTwelveNeighbours,
  // rays_per_region rays spread evenly over each region's 45° sector, sampled at each of
  // sample_distances (4 x 3 = 12 samples per region).
  kSectorRays,
};

struct AgentOptions {
  // Agents per map per frame; agents alternate intensity, colour, intensity, ... (algorithms.md:
  // 20).
  int agents_per_map = 20;
  // Launch region in map coordinates, inclusive (algorithms.md: x ∈ [10, 70], y ∈ [50, 55]).
  int launch_x_min = 10;
  int launch_x_max = 70;
  int launch_y_min = 50;
  int launch_y_max = 55;
  // Width of the window over which pheromone and conspicuity are averaged (over the launch rows)
  // for the launch test (algorithms.md: 9).
  int launch_window = 9;
  // The launch test's pheromone term: the mean over the window and launch rows (false, default,
  // algorithms.md "averaged"), or the maximum there (true; the authors' createPheroVect takes the
  // max of the walk map over the 9-wide window and 5 rows). Measured neutral on trailsim, so the
  // default stays with algorithms.md (docs/notes/2026-12-14-detector-swarm-options.md).
  bool launch_pheromone_max = false;
  // Launch test U(0,255) < φ·pheromone + (1−φ)·conspicuity; φ starts at phi_initial every frame and
  // grows by phi_step per colour agent up to phi_max (algorithms.md: 0.3, 0.05, 1).
  double phi_initial = 0.3;
  double phi_step = 0.05;
  double phi_max = 1.0;
  // After this many rejected launch points the next one is accepted anyway (algorithms.md: 1000).
  int max_launch_rejections = 1000;
  // Length of one move in map pixels, along x and/or y (algorithms.md: 2).
  int step_px = 2;
  // A region's value is the mean of its samples (algorithms.md: "12 samples at 2, 4, 6 px").
  RegionSampling region_sampling = RegionSampling::kTwelveNeighbours;
  // For kSectorRays only: distances and rays per region.
  std::vector<int> sample_distances = {2, 4, 6};
  int rays_per_region = 4;
  // At most this many steps per agent (algorithms.md: 50).
  int max_steps = 50;
  // Vote weights (algorithms.md): greedy 0.45, track 0.35, centre 0.10, commit 0.05, ahead 0.05.
  double weight_greedy = 0.45;
  double weight_track = 0.35;
  double weight_centre = 0.10;
  double weight_commit = 0.05;
  double weight_ahead = 0.05;
  // Random vote ρ·U(0,1) per region; ρ starts at random_initial for each agent and is multiplied
  // by random_decay after every step (algorithms.md: 0.4, 0.998).
  double random_initial = 0.4;
  double random_decay = 0.998;
  // Centre vote: the row is scanned left and right for the first pixel differing by at least this
  // from the agent's (algorithms.md: 50).
  double centre_edge_delta = 50.0;
  // Centre vote: within this normalised offset from the midpoint the vote prefers "up" (not in
  // algorithms.md; a 5% dead band).
  double centre_deadband = 0.05;
  // Move score = vote_share·(weighted votes) + (1 − vote_share)·pheromone/255 (algorithms.md: 0.5).
  double vote_share = 0.5;
  // h_max in the learning phase and after it (algorithms.md: 25, 40) and how it is applied.
  double h_max_learning = 25.0;
  double h_max = 40.0;
  HmaxMode h_max_mode = HmaxMode::kDistanceFromLaunch;
  // Reward R = mean over the steps of C(x,y)·(reward_row_origin − y)/h_max (algorithms.md: 60).
  double reward_row_origin = 60.0;
  // Deposit only if R > epsilon (algorithms.md: ε = 1).
  double epsilon = 1.0;
  // Deposit amount Φ = deposit_gain·R + deposit_base (algorithms.md: 2/255, 2).
  double deposit_gain = 2.0 / 255.0;
  double deposit_base = 2.0;
  // Lateral spread k ∈ [−lateral_spread, lateral_spread], weight max(0, 1 − lateral_decay·|k|)
  // (algorithms.md: 6, 0.15).
  int lateral_spread = 6;
  double lateral_decay = 0.15;
  // Fraction of Φ laid into the other modality's map (algorithms.md: 0.3).
  double cross_deposit = 0.3;
  // Pheromone maps saturate at this value, as 8-bit maps do (authors' maps are 8-bit).
  double pheromone_saturation = 255.0;
  // Pheromone maps start each frame at field_feedback·255·F, clamped to [0, saturation]
  // (algorithms.md: 0.1).
  double field_feedback = 0.1;
  // What the frame pheromone P (the neural field's input) is built from. The agents always walk on
  // maps that start at field_feedback·255·F and receive their own deposits plus the cross-deposit.
  // kDeposits (default): P comes from separate maps holding only each population's own deposits,
  // as in the authors' code (AntSystem keeps pheromoneMapI/C apart from the nf_phMap the p-ants
  // walk on: "neural field activity is used to guide p-ants but should not directly propagate to
  // the saliency map, which will in turn feed the neural field"). kWalkMaps: P from the walk maps
  // themselves (another reading of algorithms.md): F then feeds its own input directly, a
  // positive loop that keeps the field wherever the learning phase put it
  // (docs/notes/2026-12-14-detector-swarm-options.md).
  enum class FramePheromone { kDeposits, kWalkMaps };
  FramePheromone frame_pheromone = FramePheromone::kDeposits;
  // Gaussian blur of the frame pheromone P = blur(stretch(mean of both maps)) (algorithms.md: 7x7).
  int pheromone_blur_ksize = 7;

  bool IsValid(std::string* error) const;
};

// One agent's run, for diagnostics and tests.
struct AgentTrace {
  int map = 0;       // 0 intensity, 1 colour
  cv::Point launch;  // map coordinates
  int launch_rejections = 0;
  std::vector<cv::Point> path;    // positions at which the agent stood (m_a = path.size())
  int obstacle_steps = 0;         // o_a
  double reward = 0.0;            // R of the original detector
  double modulated_reward = 0.0;  // after the obstacle factor (== reward without a mask)
  bool deposited = false;
  double amount = 0.0;  // Φ (0 when not deposited)
};

struct AgentFrameInput {
  const cv::Mat* intensity = nullptr;  // CV_8U map the intensity agents walk on
  const cv::Mat* colour = nullptr;     // CV_8U map the colour agents walk on
  const cv::Mat* field = nullptr;      // CV_32F neural field (feedback into the pheromone maps)
  const cv::Mat* obstacles = nullptr;  // CV_8U 0/1 mask or null (then no modulation at all)
  ObstacleCombination combination = ObstacleCombination::kMultiply;
  double h_max = 40.0;  // this frame's h_max
};

struct AgentFrameOutput {
  std::array<cv::Mat, 2> pheromone;  // CV_32F per-modality walk maps (feedback + deposits + cross)
  std::array<cv::Mat, 2> deposits_only;  // CV_32F per-modality maps of the own deposits alone
  cv::Mat frame_pheromone;               // P: CV_32F 0..255, blurred
  std::vector<AgentTrace> traces;        // filled only when requested
  int deposits = 0;                      // agents that deposited
};

class AgentSwarm {
 public:
  // Throws std::invalid_argument on bad options.
  explicit AgentSwarm(const AgentOptions& options);

  // Runs both populations on one frame. All randomness comes from `rng`.
  void Run(const AgentFrameInput& input, std::mt19937_64* rng, AgentFrameOutput* out,
           bool keep_traces = false) const;

  // Runs a single agent on `consp` with pheromone `own` (and `other` for the cross-deposit),
  // launched at `launch`; exposed for tests. Returns its trace; deposits into own/other, and the
  // own deposit alone also into `record` when given.
  AgentTrace RunAgent(const cv::Mat& consp, cv::Mat* own, cv::Mat* other, cv::Point launch,
                      const AgentFrameInput& input, std::mt19937_64* rng,
                      cv::Mat* record = nullptr) const;

  const AgentOptions& options() const { return options_; }

 private:
  struct Offset {
    int dx, dy;
  };
  // Launch point selection (the φ-weighted acceptance test).
  cv::Point Launch(const cv::Mat& consp, const cv::Mat& own, double phi, std::mt19937_64* rng,
                   int* rejections) const;
  void Deposit(const std::vector<cv::Point>& path, double amount, cv::Mat* own, cv::Mat* other,
               cv::Mat* record) const;

  AgentOptions options_;
  std::array<std::vector<Offset>, 5> region_samples_;  // left, up-left, up, up-right, right
  std::array<Offset, 5> moves_;
};

// U[0, 1) with 53 random bits; used instead of std distributions so the stream is the same on every
// standard library.
inline double Uniform01(std::mt19937_64* rng) {
  return static_cast<double>((*rng)() >> 11) * (1.0 / 9007199254740992.0);
}
// Integer uniform in [lo, hi].
inline int UniformInt(std::mt19937_64* rng, int lo, int hi) {
  const int v = lo + static_cast<int>(Uniform01(rng) * (hi - lo + 1));
  return v > hi ? hi : v;
}

}  // namespace trailscope::detector_swarm
