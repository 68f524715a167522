// Issue 22 item 1: times leave a run exactly. A trailsim flight re-stamped in Unix time with odd
// nanoseconds (as EuRoC stamps are) runs through source_video -> depth_oracle -> sink_run; every
// time in trajectory.txt, frames.jsonl and keyframes.jsonl must be the input's to the nanosecond,
// and the eval's ATE must pair every pose with its own ground truth. trajectory.txt printed with 9
// significant digits (1.40371527e+09) before: twenty frames 1 s apart shared one time.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "integration_util.h"
#include "trailscope/eval/absolute_trajectory_error.h"
#include "trailscope/records/time_text.h"
#include "trailscope/records/tum_trajectory.h"

namespace trailscope::integration {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> Lines(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::string> out;
  for (std::string line; std::getline(in, line);)
    if (!line.empty() && line[0] != '#') out.push_back(line);
  return out;
}

TEST(UnixTime, RunOutputsKeepEveryNanosecondOfUnixEpochStamps) {
  constexpr int kFrames = 20;
  const std::string rendered = CachedSequence("straight", 1, kFrames, 160, 120);
  ASSERT_FALSE(rendered.empty());
  const fs::path seq = RunDir("unix_time_sequence");
  std::error_code ec;
  fs::remove_all(seq, ec);
  fs::create_directories(seq.parent_path());
  fs::copy(rendered, seq, fs::copy_options::recursive);
  // EuRoC V1_01's first stamp, frames ~1 s apart with odd nanoseconds.
  std::vector<int64_t> t_ns;
  for (int i = 0; i < kFrames; ++i)
    t_ns.push_back(1403715274312143104LL + i * 1000000007LL + (i * 7919) % 1000);
  const std::vector<std::string> gt_rows = Lines(seq / "groundtruth.txt");
  ASSERT_EQ(gt_rows.size(), static_cast<size_t>(kFrames));
  {
    std::ofstream times(seq / "times.txt"), gt(seq / "groundtruth.txt");
    for (int i = 0; i < kFrames; ++i) {
      times << records::FormatSeconds(t_ns[i]) << "\n";
      gt << records::FormatSeconds(t_ns[i]) << gt_rows[i].substr(gt_rows[i].find(' ')) << "\n";
    }
  }
  const std::string graph = (seq / "graph.yaml").string();
  std::ofstream(graph) << R"(trailscope: 1
seed: 7
nodes:
  - id: video
    plugin: source_video
  - id: depth
    plugin: depth_oracle
    params: { ground_truth: "${input}", keyframe_every: 5 }
    inputs: { frames: video/frames }
  - id: out
    plugin: sink_run
    inputs: { frames: video/frames, poses: depth/poses, keyframes: depth/keyframes }
)";
  RunSpec spec;
  spec.config = graph;  // absolute: RunConfig's source-dir prefix leaves it as it is
  spec.input = seq.string();
  spec.output = RunDir("unix_time_run");
  const RunReport r = RunConfig(spec);
  ASSERT_TRUE(r.ok) << r.error;

  // trajectory.txt: the first column is the input's text, all nine decimals.
  const std::vector<std::string> traj = Lines(fs::path(spec.output) / "trajectory.txt");
  ASSERT_EQ(traj.size(), static_cast<size_t>(kFrames));
  EXPECT_EQ(traj[0].substr(0, traj[0].find(' ')), "1403715274.312143104");
  for (int i = 0; i < kFrames; ++i)
    EXPECT_EQ(traj[i].substr(0, traj[i].find(' ')), records::FormatSeconds(t_ns[i])) << traj[i];
  const eval::RunOutputs run = eval::ReadRunOutputs(spec.output);
  ASSERT_TRUE(run.trajectory);
  ASSERT_EQ(run.frames.size(), static_cast<size_t>(kFrames));
  for (int i = 0; i < kFrames; ++i) {
    EXPECT_EQ((*run.trajectory)[i].t_ns, t_ns[i]);
    EXPECT_EQ(run.frames[i].t_ns, t_ns[i]);
  }
  ASSERT_TRUE(run.keyframes);
  ASSERT_GE(run.keyframes->size(), 4u);
  for (const auto& k : *run.keyframes) EXPECT_EQ(k.t_ns, t_ns[k.seq]) << "keyframe " << k.id;

  // The eval pairs each pose with its own ground-truth row (dt exactly 0) and the oracle's ATE is
  // 0.
  const eval::AteResult ate = eval::ComputeAte(
      *run.trajectory, records::ReadTumTrajectory((seq / "groundtruth.txt").string()));
  ASSERT_TRUE(ate.valid) << ate.reason;
  ASSERT_EQ(ate.pairs.size(), static_cast<size_t>(kFrames));
  for (const auto& p : ate.pairs) {
    EXPECT_EQ(p.estimate, p.ground_truth);
    EXPECT_EQ(p.dt, 0.0);
  }
  EXPECT_LT(ate.error.rmse, 1e-6);
}

}  // namespace
}  // namespace trailscope::integration
