// --resume's notion of a complete run: summary.json with ok true and every frame in frames.jsonl.
#include "trailscope/eval/run_completeness.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "trailscope/records/frames_jsonl.h"
#include "trailscope/records/summary_json.h"

namespace trailscope::eval {
namespace {

namespace fs = std::filesystem;

class RunCompletenessTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(TRAILSCOPE_BINARY_DIR) / "test_tmp" / "run_completeness_test";
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  // A run folder as `trailscope run` writes it: `frames` records and a summary.
  void WriteRun(int frames, bool ok, bool summary = true) {
    std::ofstream out(dir_ / "frames.jsonl");
    for (int i = 0; i < frames; ++i) {
      records::FrameRecord f;
      f.seq = i;
      f.t_ns = i * 33333333LL;
      records::WriteFrameRecord(out, f);
    }
    if (!summary) return;
    records::SummaryRecord s;
    s.frames = frames;
    s.ok = ok;
    if (!ok) s.error = "the depth node threw";
    std::ofstream sj(dir_ / "summary.json");
    records::WriteSummaryJson(sj, s);
  }
  std::string Why(int frames) { return WhyRunIncomplete(dir_.string(), frames); }
  fs::path dir_;
};

TEST_F(RunCompletenessTest, ACompleteRunIsKept) {
  WriteRun(60, true);
  EXPECT_EQ(Why(60), "");
  EXPECT_EQ(Why(59), "");  // more frames than needed is still complete
}

TEST_F(RunCompletenessTest, MissingOrFailedOrShortRunsAreRunAgain) {
  EXPECT_EQ(WhyRunIncomplete((dir_ / "absent").string(), 60), "no run folder");
  WriteRun(60, true, /*summary=*/false);
  EXPECT_EQ(Why(60), "no summary.json");
  WriteRun(60, false);
  EXPECT_EQ(Why(60), "summary.json says ok: false");
  WriteRun(12, true);
  EXPECT_EQ(Why(60), "frames.jsonl has 12 of 60 frames");
  fs::remove(dir_ / "frames.jsonl");
  EXPECT_EQ(Why(60), "no frames.jsonl");
}

TEST_F(RunCompletenessTest, ATruncatedLineIsARunToRedo) {
  WriteRun(60, true);
  std::ofstream(dir_ / "frames.jsonl", std::ios::app) << "{\"seq\": 60, \"t_n";
  const std::string why = Why(60);
  EXPECT_NE(why.find("frames.jsonl:61"), std::string::npos) << why;
}

}  // namespace
}  // namespace trailscope::eval
