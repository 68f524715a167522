// A whole (small, hand-made) run folder read back and turned into metrics and report files:
// the pieces fit together and the tables hold the numbers the "run" produced.
#include "trailscope/eval/run_outputs.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <string>

#include "trailscope/eval/absolute_trajectory_error.h"
#include "trailscope/eval/csv_table_writer.h"
#include "trailscope/eval/run_masks.h"
#include "trailscope/eval/tracking_loss.h"
#include "trailscope/eval/trail_success_evaluator.h"
#include "trailscope/eval/validator_metrics.h"
#include "trailscope/records/frames_jsonl.h"
#include "trailscope/records/read_error.h"
#include "trailscope/records/summary_json.h"

namespace trailscope::eval {
namespace {

namespace fs = std::filesystem;

class RunOutputsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("trailscope_eval_run_test_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "masks");
  }
  void TearDown() override { fs::remove_all(dir_); }

  // 4 frames of 160×120 with a vertical trail in columns 60..99; the hypothesis is on the trail
  // in frames 0 and 2, off it in frames 1 and 3; the validator flags frames 1 and 2.
  void WriteRun() {
    std::ofstream frames(dir_ / "frames.jsonl");
    records::Trajectory trajectory;
    for (int seq = 0; seq < 4; ++seq) {
      records::FrameRecord f;
      f.seq = seq;
      f.t_ns = seq * 100000000LL;
      f.keyframe = seq % 2 == 0;
      f.tracking = seq == 3 ? TrackingState::kLost : TrackingState::kOk;
      f.validation = records::ValidationRecord{
          seq == 1 || seq == 2 ? ValidationStatus::kCompromised : ValidationStatus::kOk, 0.5, 0.1};
      f.timings_ms["detector"] = 2.0 + seq;
      f.trail = records::TrailRecord{};
      f.trail->valid = seq != 3;  // frame 3: below min_peak, no hypothesis
      records::WriteFrameRecord(frames, f);
      cv::Mat h(120, 160, CV_8UC1, cv::Scalar(0));
      h(cv::Rect(seq % 2 == 0 ? 70 : 5, 20, 20, 60)).setTo(255);
      ASSERT_TRUE(cv::imwrite(TrailMaskPath(dir_.string(), seq), h));
      records::StampedPose p;
      p.t_ns = seq * 100000000LL;
      p.position = Eigen::Vector3d(seq, seq * seq, 0.5 * seq);
      trajectory.push_back(p);
    }
    records::WriteTumTrajectory((dir_ / "trajectory.txt").string(), trajectory);
    records::SummaryRecord s;
    s.frames = 4;
    s.nodes["detector"] = {"detector_swarm", 4, 0, 0, 3.5, 3.5, 4.85, 5.0, 0, 0, {}};
    std::ofstream summary(dir_ / "summary.json");
    records::WriteSummaryJson(summary, s);
  }

  fs::path dir_;
};

TEST_F(RunOutputsTest, ReadsAFolderAndComputesTheMetrics) {
  WriteRun();
  const RunOutputs run = ReadRunOutputs(dir_.string());
  ASSERT_EQ(run.frames.size(), 4u);
  EXPECT_FALSE(run.keyframes.has_value());
  ASSERT_TRUE(run.summary.has_value());
  EXPECT_EQ(run.summary->nodes.at("detector").p95_ms, 4.85);
  ASSERT_TRUE(run.trajectory.has_value());
  EXPECT_TRUE(run.has_masks);

  cv::Mat gt(120, 160, CV_8UC1, cv::Scalar(0));
  gt.colRange(60, 100).setTo(255);
  TrailSuccessEvaluator eval;
  for (const records::FrameRecord& f : run.frames) {
    eval.Process(f.seq, f.keyframe, ReadHypothesisMask(run.dir, f), gt);
  }
  const auto all = eval.Summarize(TrailSuccessEvaluator::Source::kHypothesis,
                                  TrailSuccessEvaluator::FrameSet::kAll);
  const auto kf = eval.Summarize(TrailSuccessEvaluator::Source::kHypothesis,
                                 TrailSuccessEvaluator::FrameSet::kKeyframes);
  EXPECT_DOUBLE_EQ(all.hit_rate, 0.5);
  EXPECT_DOUBLE_EQ(kf.hit_rate, 1.0);
  EXPECT_TRUE(eval.frames()[3].hypothesis.hypothesis_empty);  // trail.valid = false
  EXPECT_FALSE(eval.frames()[1].hypothesis.hypothesis_empty);

  std::vector<TrailFrameScore> scores;
  for (const auto& e : eval.frames()) scores.push_back(e.hypothesis);
  const ValidatorScores v =
      ScoreValidator(ValidatorFramesFromScores(scores, CompromisedFlags(run.frames)));
  EXPECT_DOUBLE_EQ(v.precision, 0.5);  // flagged 1 (wrong) and 2 (right)
  EXPECT_DOUBLE_EQ(v.recall, 0.5);     // wrong 1 (flagged) and 3 (not)
  EXPECT_EQ(CountTrackingLoss(TrackingStates(run.frames)).loss_events, 1);

  // The trajectory against itself scaled ×2: zero ATE, scale 2.
  records::Trajectory gt_traj = *run.trajectory;
  for (auto& p : gt_traj) p.position *= 2.0;
  const AteResult ate = ComputeAte(*run.trajectory, gt_traj);
  ASSERT_TRUE(ate.valid) << ate.reason;
  EXPECT_NEAR(ate.alignment.scale, 2.0, 1e-9);

  Table table;
  table.columns = {"mode", "hit_rate", "hits"};
  table.AddRow(
      {TableCell::Text("all"), TableCell::Number(all.hit_rate), TableCell::Integer(all.hits)});
  table.AddRow(
      {TableCell::Text("keyframes"), TableCell::Number(kf.hit_rate), TableCell::Integer(kf.hits)});
  std::ostringstream csv;
  WriteCsvTable(csv, table);
  EXPECT_EQ(csv.str(), "mode,hit_rate,hits\nall,0.5,2\nkeyframes,1,2\n");
}

TEST_F(RunOutputsTest, MissingFramesFileIsAReadError) {
  try {
    ReadRunOutputs(dir_.string());
    FAIL();
  } catch (const records::ReadError& e) {
    EXPECT_NE(std::string(e.what()).find("frames.jsonl: cannot open"), std::string::npos);
  }
}

TEST_F(RunOutputsTest, MalformedOptionalFileIsNamed) {
  WriteRun();
  std::ofstream(dir_ / "keyframes.jsonl") << "{\"id\":1}\n";
  try {
    ReadRunOutputs(dir_.string());
    FAIL();
  } catch (const records::ReadError& e) {
    EXPECT_NE(std::string(e.what()).find("keyframes.jsonl:1: 'revision' is missing"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace trailscope::eval
