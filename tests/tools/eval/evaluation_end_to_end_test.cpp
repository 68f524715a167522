// End to end: `trailscope eval` on two tiny rendered sequences with the original detector and the
// oracle config, and the brightest band as a baseline, run through the real `trailscope` binary and
// plugins. Checks that report.md, the
// CSV/JSON and the plots exist and hold the numbers the runs produced, recomputing one of them
// independently from a run's outputs (frames.jsonl + masks/ against trail_mask/).
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "report_differences.h"
#include "trailscope/eval/eval_file.h"
#include "trailscope/eval/evaluation_runner.h"
#include "trailscope/eval/report.h"
#include "trailscope/eval/run_masks.h"
#include "trailscope/eval/trail_success.h"
#include "trailscope/records/frames_jsonl.h"

namespace trailscope::eval {
namespace {

namespace fs = std::filesystem;

std::string ReadText(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A simple CSV (no quoted fields in the columns read here): header → values of each row.
std::vector<std::map<std::string, std::string>> ReadCsv(const fs::path& p) {
  std::ifstream in(p);
  std::string line;
  std::vector<std::string> header;
  std::vector<std::map<std::string, std::string>> rows;
  auto split = [](const std::string& l) {
    std::vector<std::string> out;
    std::stringstream s(l);
    for (std::string f; std::getline(s, f, ',');) out.push_back(f);
    if (!l.empty() && l.back() == ',') out.push_back("");
    return out;
  };
  if (!std::getline(in, line)) return rows;
  header = split(line);
  while (std::getline(in, line)) {
    const auto f = split(line);
    std::map<std::string, std::string> row;
    for (size_t i = 0; i < header.size() && i < f.size(); ++i) row[header[i]] = f[i];
    rows.push_back(row);
  }
  return rows;
}

class EvaluationEndToEndTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(fs::path(TRAILSCOPE_BINARY_DIR) / "test_tmp" / "eval_end_to_end");
    fs::remove_all(*dir_ / "out");
    fs::create_directories(*dir_);
    const fs::path configs = fs::path(TRAILSCOPE_SOURCE_DIR) / "configs";
    std::ofstream(*dir_ / "e2e.yaml")
        << "trailscope_eval: 1\n"
           "sequences:\n"
           "  - { scenario: straight, seed: 1, frames: 40, size: 320x240 }\n"
           "  - { scenario: curved, seed: 2, frames: 40, size: 320x240 }\n"
           "configs:\n"
           "  - { name: original, path: "
        << (configs / "original_detector.yaml").string()
        << " }\n"
           "  - { name: oracle, path: "
        << (configs / "oracle.yaml").string()
        << " }\n"
           "baselines:\n"
           "  - { name: brightest_band, path: "
        << (configs / "brightband.yaml").string()
        << " }\n"
           "seeds: [1]\n"
           "cache: cache\n"
           "plugin_paths: [ . ]\n";  // the eval file's folder, passed to every run
    std::vector<std::string> errors;
    spec_ = new EvalSpec;
    ASSERT_TRUE(LoadEvalFile((*dir_ / "e2e.yaml").string(), spec_, &errors));
    EvaluationOptions options;
    options.output = (*dir_ / "out").string();
    options.trailscope_exe = (fs::path(TRAILSCOPE_BINARY_DIR) / "bin" / "trailscope").string();
    options.jobs = 2;
    options.quiet = true;
    result_ = new EvaluationResult(RunEvaluation(*spec_, options, nullptr));
    WriteReport(*result_, options.output);
  }
  static void TearDownTestSuite() {
    delete result_;
    delete spec_;
    delete dir_;
  }
  static fs::path Out() { return *dir_ / "out"; }
  // The checks, each a member so that one test (one evaluation, also under ctest, which runs every
  // test in its own process) runs them all.
  void EveryRunSucceeds();
  void Table2HoldsAnIndependentlyRecomputedHitRate();
  void BaselinesStandBesideTheContenders();
  void OneSeedShowsPlainValues();
  void EachRunLogStartsWithItsCommand();
  void OracleTrajectoryMatchesGroundTruth();
  void TablesAndPlotsExist();
  void ResumeRunsOnlyTheIncompleteRuns();

  static fs::path* dir_;
  static EvalSpec* spec_;
  static EvaluationResult* result_;
};
fs::path* EvaluationEndToEndTest::dir_ = nullptr;
EvalSpec* EvaluationEndToEndTest::spec_ = nullptr;
EvaluationResult* EvaluationEndToEndTest::result_ = nullptr;

void EvaluationEndToEndTest::EveryRunSucceeds() {
  ASSERT_EQ(result_->sequences.size(), 2u);
  for (const auto& s : result_->sequences) EXPECT_TRUE(s.available) << s.skip_reason;
  ASSERT_EQ(result_->runs.size(), 6u);  // 2 sequences × (2 configs + 1 baseline) × 1 seed
  for (const auto& r : result_->runs) {
    EXPECT_TRUE(r.ok) << r.dir << ": " << r.error;
    EXPECT_EQ(r.metrics.frames, 40);
    EXPECT_TRUE(r.metrics.has_trail);
    EXPECT_EQ(r.metrics.keyframes, 4);  // every 10th of 40 frames
  }
  ASSERT_EQ(result_->speed.size(), 2u);  // one serial run per config, none for the baseline
  for (const auto& r : result_->speed) EXPECT_TRUE(r.ok) << r.error;
}

// The keyframe hit rate (%) of a run, recomputed without the evaluator: frames.jsonl →
// masks/<seq>_trail.png (or no hypothesis) vs trail_mask/.
double RecomputedKeyframeHitRate(const fs::path& run, const fs::path& seq) {
  const auto frames = records::ReadFramesJsonl((run / "frames.jsonl").string());
  EXPECT_EQ(frames.size(), 40u);
  int hits = 0, positives = 0;
  for (const auto& f : frames) {
    if (f.seq % 10 != 0) continue;
    char name[32];
    std::snprintf(name, sizeof(name), "%06lld.png", static_cast<long long>(f.seq));
    const cv::Mat gt = cv::imread((seq / "trail_mask" / name).string(), cv::IMREAD_GRAYSCALE);
    EXPECT_FALSE(gt.empty());
    cv::Mat h = cv::Mat::zeros(gt.size(), CV_8UC1);
    if (f.trail && f.trail->valid) h = ReadMask(TrailMaskPath(run.string(), f.seq));
    const TrailFrameScore s = ScoreTrailFrame(h, gt);
    if (s.negative) continue;
    ++positives;
    hits += s.hit ? 1 : 0;
  }
  EXPECT_GT(positives, 0);
  return 100.0 * hits / std::max(1, positives);
}

void EvaluationEndToEndTest::Table2HoldsAnIndependentlyRecomputedHitRate() {
  // The original detector's keyframe hit rate on `straight`, from the run's outputs.
  const double expected = RecomputedKeyframeHitRate(
      Out() / "runs" / "straight" / "original" / "seed_1", result_->sequences[0].dir);

  const auto rows = ReadCsv(Out() / "table2.csv");
  ASSERT_EQ(rows.size(), 3u);  // straight, curved, overall
  EXPECT_EQ(rows[0].at("sequence"), "straight");
  EXPECT_EQ(rows[0].at("keyframes"), "4");
  EXPECT_NEAR(std::stod(rows[0].at("original %")), expected, 1e-9);
  EXPECT_EQ(rows[2].at("sequence"), "overall");
  EXPECT_FALSE(rows[0].at("oracle %").empty());

  // The same number in report.json and (rounded to 1 decimal) in report.md's Table 2.
  const YAML::Node json = YAML::LoadFile((Out() / "report.json").string());
  const YAML::Node t2 = json["tables"]["table2"]["rows"];
  ASSERT_TRUE(t2.IsSequence());
  EXPECT_EQ(t2[0]["sequence"].as<std::string>(), "straight");
  EXPECT_NEAR(t2[0]["original %"].as<double>(), expected, 1e-9);
  const std::string md = ReadText(Out() / "report.md");
  EXPECT_NE(md.find("## Table 2: trail success on keyframes"), std::string::npos);
  char cell[32];
  std::snprintf(cell, sizeof(cell), "%.1f", expected);
  const size_t row = md.find("| straight");
  ASSERT_NE(row, std::string::npos);
  const std::string line = md.substr(row, md.find('\n', row) - row);
  EXPECT_NE(line.find(cell), std::string::npos) << line << " should hold " << cell;
  for (const char* section : {"## Trail success", "## Depth sources", "## Ground and obstacles",
                              "## Validator", "## Speed", "## Plots"})
    EXPECT_NE(md.find(section), std::string::npos) << section;
}

// One seed: plain values, no "± n/a", in report.md and one column per value in the CSV.
void EvaluationEndToEndTest::OneSeedShowsPlainValues() {
  const std::string md = ReadText(Out() / "report.md");
  EXPECT_EQ(md.find("±"), std::string::npos) << md;
  EXPECT_NE(md.find("Trail success on keyframes, % (seed 1)"), std::string::npos) << md;
  const auto rows = ReadCsv(Out() / "trajectory.csv");
  ASSERT_FALSE(rows.empty());
  EXPECT_EQ(rows[0].count("ATE rmse m"), 1u);
  EXPECT_EQ(rows[0].count("ATE rmse m_std"), 0u);
}

// Each run's log.txt starts with the command that made it, with the eval file's plugin_paths.
void EvaluationEndToEndTest::EachRunLogStartsWithItsCommand() {
  const fs::path run = Out() / "runs" / "curved" / "oracle" / "seed_1";
  const std::string log = ReadText(run / "log.txt");
  const std::string first = log.substr(0, log.find('\n'));
  const std::string exe = (fs::path(TRAILSCOPE_BINARY_DIR) / "bin" / "trailscope").string();
  EXPECT_EQ(first.rfind("$ " + exe + " run ", 0), 0u) << first;
  EXPECT_NE(first.find(" --output " + run.string() + " --seed 1 "), std::string::npos) << first;
  EXPECT_NE(first.find(" --plugin-path " + dir_->lexically_normal().string()), std::string::npos)
      << first;
  const std::string speed = ReadText(Out() / "speed" / "oracle" / "log.txt");
  EXPECT_EQ(speed.rfind("$ " + exe + " run ", 0), 0u) << speed;
  EXPECT_NE(speed.find(" --profile"), std::string::npos) << speed;
}

void EvaluationEndToEndTest::BaselinesStandBesideTheContenders() {
  // The brightest band's own hit rate, recomputed from its run, is Table 2's baseline column.
  const double band = RecomputedKeyframeHitRate(
      Out() / "runs" / "straight" / "brightest_band" / "seed_1", result_->sequences[0].dir);
  const auto rows = ReadCsv(Out() / "table2.csv");
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_NEAR(std::stod(rows[0].at("baseline brightest_band %")), band, 1e-9);
  EXPECT_FALSE(rows[0].at("baseline fixed region %").empty());
  EXPECT_FALSE(rows[2].at("baseline brightest_band %").empty());  // overall
  EXPECT_EQ(rows[0].count("brightest_band %"), 0u);               // not a contender column
  // The trail-success table: a column beside the fixed region in every contender's row, no row of
  // its own.
  const auto success = ReadCsv(Out() / "trail_success.csv");
  ASSERT_FALSE(success.empty());
  for (const auto& r : success) {
    EXPECT_NE(r.at("config"), "brightest_band");
    EXPECT_EQ(r.count("baseline brightest_band hit %"), 1u);
  }
  const std::string md = ReadText(Out() / "report.md");
  EXPECT_NE(md.find("baseline brightest_band %"), std::string::npos);
  EXPECT_NE(md.find("baseline fixed region %"), std::string::npos);
  EXPECT_NE(md.find("brightest_band = `"), std::string::npos);
}

void EvaluationEndToEndTest::OracleTrajectoryMatchesGroundTruth() {
  // The oracle publishes ground-truth poses: its ATE after Sim(3) alignment is ~0.
  const auto rows = ReadCsv(Out() / "trajectory.csv");
  bool found = false;
  for (const auto& r : rows) {
    if (r.at("config") != "oracle") continue;
    found = true;
    EXPECT_LT(std::stod(r.at("ATE rmse m")), 0.01) << r.at("sequence");
    EXPECT_NEAR(std::stod(r.at("tracked %")), 100.0, 1e-9);
    // Its keyframe inverse depth is the rendered depth: relative error ~0, keyframes 0, 10, 20, 30.
    EXPECT_GE(std::stod(r.at("depth keyframes")), 3.0) << r.at("sequence");
    EXPECT_LT(std::stod(r.at("depth rel error")), 0.01) << r.at("sequence");
  }
  EXPECT_TRUE(found);
  for (const auto& r : rows) EXPECT_NE(r.at("config"), "original");  // no depth source
}

void EvaluationEndToEndTest::TablesAndPlotsExist() {
  for (const char* csv : {"table2.csv", "trail_success.csv", "trajectory.csv", "ground.csv",
                          "validator.csv", "speed.csv", "runs.csv"})
    EXPECT_TRUE(fs::exists(Out() / csv)) << csv;
  const auto speed = ReadCsv(Out() / "speed.csv");
  std::map<std::string, int> whole;
  for (const auto& r : speed)
    if (r.at("node") == "(whole run)") {
      ++whole[r.at("config")];
      EXPECT_GT(std::stod(r.at("fps")), 0.0);
    }
  EXPECT_EQ(whole["original"], 1);
  EXPECT_EQ(whole["oracle"], 1);
  for (const char* png :
       {"trail_success_keyframes.png", "trail_success_all.png", "trajectory_straight.png",
        "trajectory_curved.png", "node_times.png", "examples.png"}) {
    const cv::Mat image = cv::imread((Out() / "plots" / png).string());
    EXPECT_FALSE(image.empty()) << png;
    EXPECT_GT(image.cols, 300) << png;
  }
}

void EvaluationEndToEndTest::ResumeRunsOnlyTheIncompleteRuns() {
  // Break two runs the ways an interrupted evaluation leaves them (a run killed mid-way:
  // frames.jsonl cut short; a run that never finished: no summary.json), mark a complete one,
  // resume.
  const fs::path runs = Out() / "runs";
  const fs::path cut = runs / "straight" / "oracle" / "seed_1";
  const fs::path unfinished = runs / "curved" / "original" / "seed_1";
  {
    std::ifstream in(cut / "frames.jsonl");
    std::string all, line;
    for (int i = 0; i < 10 && std::getline(in, line); ++i) all += line + "\n";
    in.close();
    std::ofstream(cut / "frames.jsonl") << all;
  }
  fs::remove(unfinished / "summary.json");
  std::ofstream(runs / "curved" / "oracle" / "seed_1" / "kept.marker") << "not re-run\n";
  std::ofstream(Out() / "speed" / "oracle" / "kept.marker") << "not re-run\n";
  fs::copy_file(Out() / "report.json", *dir_ / "report_before_resume.json",
                fs::copy_options::overwrite_existing);

  EvaluationOptions options;
  options.output = Out().string();
  options.trailscope_exe = (fs::path(TRAILSCOPE_BINARY_DIR) / "bin" / "trailscope").string();
  options.jobs = 2;
  options.resume = true;
  std::ostringstream log;
  const EvaluationResult resumed = RunEvaluation(*spec_, options, &log);
  EXPECT_NE(log.str().find("resume: 6 of 8 runs are complete and kept, 2 to run"),
            std::string::npos)
      << log.str();
  EXPECT_EQ(resumed.kept_runs(), 6);  // four of the six runs (two the baseline's), both speed runs
  EXPECT_EQ(resumed.failed_runs(), 0);
  for (const auto& r : resumed.runs) {
    EXPECT_TRUE(r.ok) << r.dir << ": " << r.error;
    EXPECT_EQ(r.kept, r.dir != cut.string() && r.dir != unfinished.string()) << r.dir;
  }
  EXPECT_TRUE(fs::exists(runs / "curved" / "oracle" / "seed_1" / "kept.marker"));
  EXPECT_TRUE(fs::exists(Out() / "speed" / "oracle" / "kept.marker"));
  EXPECT_EQ(records::ReadFramesJsonl((cut / "frames.jsonl").string()).size(), 40u);
  EXPECT_TRUE(fs::exists(unfinished / "summary.json"));
  // The same report: every metric, also the kept oracle runs' keyframe depth (their scored
  // keyframes stay on disk for this).
  WriteReport(resumed, Out().string());
  EXPECT_EQ(ReportDifferences((*dir_ / "report_before_resume.json").string(),
                              (Out() / "report.json").string()),
            "");
}

// One evaluation (≈ 10-20 s here), every check on it.
TEST_F(EvaluationEndToEndTest, ReportHoldsTheNumbersTheRunsProduced) {
  {
    SCOPED_TRACE("EveryRunSucceeds");
    EveryRunSucceeds();
  }
  {
    SCOPED_TRACE("Table2HoldsAnIndependentlyRecomputedHitRate");
    Table2HoldsAnIndependentlyRecomputedHitRate();
  }
  {
    SCOPED_TRACE("BaselinesStandBesideTheContenders");
    BaselinesStandBesideTheContenders();
  }
  {
    SCOPED_TRACE("OneSeedShowsPlainValues");
    OneSeedShowsPlainValues();
  }
  {
    SCOPED_TRACE("EachRunLogStartsWithItsCommand");
    EachRunLogStartsWithItsCommand();
  }
  {
    SCOPED_TRACE("OracleTrajectoryMatchesGroundTruth");
    OracleTrajectoryMatchesGroundTruth();
  }
  {
    SCOPED_TRACE("TablesAndPlotsExist");
    TablesAndPlotsExist();
  }
  {
    SCOPED_TRACE("ResumeRunsOnlyTheIncompleteRuns");  // last: it changes the runs' folders
    ResumeRunsOnlyTheIncompleteRuns();
  }
}

// An optional sequence whose input is absent (e.g. ../shared/data missing) is skipped with a
// message, and the report is still written.
TEST(EvaluationSkipTest, AbsentOptionalSequenceIsSkippedWithAMessage) {
  const fs::path dir = fs::path(TRAILSCOPE_BINARY_DIR) / "test_tmp" / "eval_skip";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "skip.yaml")
      << "trailscope_eval: 1\n"
         "sequences:\n"
         "  - { name: gone, photo: absent.jpg, mask: absent.png, optional: true }\n"
         "configs: [ { name: two_d, path: "
      << (fs::path(TRAILSCOPE_SOURCE_DIR) / "configs" / "original_detector.yaml").string()
      << " } ]\n";
  EvalSpec spec;
  std::vector<std::string> errors;
  ASSERT_TRUE(LoadEvalFile((dir / "skip.yaml").string(), &spec, &errors));
  EvaluationOptions options;
  options.output = (dir / "out").string();
  options.trailscope_exe = (fs::path(TRAILSCOPE_BINARY_DIR) / "bin" / "trailscope").string();
  std::ostringstream log;
  const EvaluationResult result = RunEvaluation(spec, options, &log);
  ASSERT_EQ(result.sequences.size(), 1u);
  EXPECT_FALSE(result.sequences[0].available);
  EXPECT_TRUE(result.runs.empty());
  EXPECT_NE(log.str().find("skipping sequence 'gone'"), std::string::npos) << log.str();
  WriteReport(result, options.output);
  const std::string md = ReadText(dir / "out" / "report.md");
  EXPECT_NE(md.find("skipped sequence `gone`"), std::string::npos) << md;
}

// Closed-loop entries (issue 21 item 7): a flights-only eval of 12 m worlds at 160x120 (≈ 10 s
// alone): every config and baseline flies each entry, a failing flight is recorded and reported,
// and the closed-loop table holds the mean ± std and the reached count of the flights' own
// flight.json.
TEST(EvaluationFlightsTest, ClosedLoopTableHoldsTheFlightsOwnDistances) {
  const fs::path dir = fs::path(TRAILSCOPE_BINARY_DIR) / "test_tmp" / "eval_flights";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path configs = fs::path(TRAILSCOPE_SOURCE_DIR) / "configs";
  std::ofstream(dir / "flights.yaml")
      << "trailscope_eval: 1\n"
         "flights:\n"
         "  - { fly: { scenario: curved, seed: 1, length_m: 12, size: 160x120 },"
         " configs: [two_d, straight] }\n"
         "  - { fly: { scenario: curved, seed: 2, length_m: 12, size: 160x120 },"
         " configs: [two_d, straight] }\n"
         "  - { fly: { scenario: curved, seed: 1, length_m: 12, size: 160x120 }, name: broken-1,"
         " configs: [broken] }\n"
         "configs:\n"
         "  - { name: two_d, path: "
      << (configs / "detector_2d.yaml").string()
      << " }\n"
         "  - { name: broken, path: "
      << (configs / "detector_2d.yaml").string()
      << ", set: { control.cruise_speed_mps: -1 } }\n"
         "baselines:\n"
         "  - { name: straight, path: "
      << (configs / "fly_straight.yaml").string() << " }\n";
  EvalSpec spec;
  std::vector<std::string> errors;
  ASSERT_TRUE(LoadEvalFile((dir / "flights.yaml").string(), &spec, &errors));
  EvaluationOptions options;
  options.output = (dir / "out").string();
  options.trailscope_exe = (fs::path(TRAILSCOPE_BINARY_DIR) / "bin" / "trailscope").string();
  options.jobs = 2;
  std::ostringstream log;
  const EvaluationResult result = RunEvaluation(spec, options, &log);
  // Two entries x (two_d, straight) + broken-1 x broken; the broken one is refused by fly.
  ASSERT_EQ(result.flights.size(), 5u);
  EXPECT_EQ(result.failed_runs(), 1);
  std::map<std::string, std::vector<double>> distance;  // config → distances, entry order
  std::map<std::string, int> reached;
  for (const auto& f : result.flights) {
    const std::string cfg = spec.configs[f.config].name;
    const fs::path out = f.dir;
    EXPECT_EQ(out.parent_path().parent_path().filename(), spec.flights[f.flight].name);
    // Every log starts with the command that flew it.
    EXPECT_EQ(ReadText(out / "log.txt").rfind("$ " + options.trailscope_exe + " fly ", 0), 0u)
        << ReadText(out / "log.txt");
    if (cfg == "broken") {
      EXPECT_FALSE(f.ok);
      EXPECT_NE(f.error.find("cruise_speed_mps"), std::string::npos) << f.error;
      continue;
    }
    ASSERT_TRUE(f.ok) << f.dir << ": " << f.error;
    const YAML::Node j = YAML::LoadFile((out / "flight.json").string());
    EXPECT_DOUBLE_EQ(f.record.distance_m, j["distance_m"].as<double>());
    EXPECT_EQ(f.record.end_reason, j["end_reason"].as<std::string>());
    EXPECT_NE(ReadText(out / "flight_graph.yaml")
                  .find("world_seed: " + std::to_string(spec.flights[f.flight].seed)),
              std::string::npos);
    distance[cfg].push_back(j["distance_m"].as<double>());
    reached[cfg] += j["end_reason"].as<std::string>() == "end_of_world" ? 1 : 0;
  }
  ASSERT_EQ(distance["two_d"].size(), 2u);
  ASSERT_EQ(distance["straight"].size(), 2u);
  EXPECT_NE(log.str().find("flight broken-1/broken/seed 7 failed"), std::string::npos) << log.str();

  WriteReport(result, options.output);
  const auto rows = ReadCsv(dir / "out" / "closed_loop.csv");
  ASSERT_EQ(rows.size(), 1u);  // one scenario
  const auto& row = rows[0];
  EXPECT_EQ(row.at("scenario"), "curved");
  EXPECT_EQ(row.at("entries"), "3");  // flights: entries of the scenario
  for (const auto& [cfg, column] : std::vector<std::pair<std::string, std::string>>{
           {"two_d", "two_d m"}, {"straight", "baseline straight m"}}) {
    const std::vector<double>& d = distance[cfg];
    const double mean = (d[0] + d[1]) / 2;
    const double sd = std::abs(d[0] - d[1]) / std::sqrt(2.0);  // sample std of two values
    EXPECT_NEAR(std::stod(row.at(column + "_mean")), mean, 0.05 + 1e-9) << cfg;
    EXPECT_NEAR(std::stod(row.at(column + "_std")), sd, 0.05 + 1e-9) << cfg;
    EXPECT_EQ(row.at(cfg + " reached"), std::to_string(reached[cfg]) + "/2") << cfg;
  }
  EXPECT_EQ(row.at("broken reached"), "0/1");
  EXPECT_EQ(ReadCsv(dir / "out" / "flights.csv").size(), 5u);
  const std::string md = ReadText(dir / "out" / "report.md");
  EXPECT_NE(md.find("## Closed loop: distance flown"), std::string::npos) << md;
  EXPECT_NE(md.find("- flights: 5 (1 failed)"), std::string::npos) << md;
  EXPECT_EQ(md.find("## Table 2"), std::string::npos) << md;  // no sequences, no Table 2
  EXPECT_NE(md.find("- flight broken-1 / broken / seed 7: "), std::string::npos) << md;

  // --resume keeps the flights that have a flight.json and flies the broken one again.
  options.resume = true;
  std::ostringstream again;
  const EvaluationResult resumed = RunEvaluation(spec, options, &again);
  EXPECT_EQ(resumed.kept_runs(), 4);
  EXPECT_EQ(resumed.failed_runs(), 1);
}

}  // namespace
}  // namespace trailscope::eval
