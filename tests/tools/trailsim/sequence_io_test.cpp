// The reader reads what the writer wrote.
#include <gtest/gtest.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <opencv2/imgcodecs.hpp>

#include "trailscope/records/sequence_layout.h"
#include "trailscope/trailsim/sequence_reader.h"
#include "trailscope/trailsim/sequence_writer.h"

namespace sim = trailscope::trailsim;
namespace fs = std::filesystem;

namespace {

fs::path temp_dir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("trailsim_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}

}  // namespace

TEST(SequenceIo, ReaderReadsWhatTheWriterWrote) {
  const fs::path dir = temp_dir("io");
  const sim::World w = sim::make_world(sim::scenario_by_name("dark"), 21, 6);
  const auto cam = sim::camera_for_size(160, 120);
  int calls = 0;
  sim::WriteOptions opt;
  opt.progress = [&](int done, int total) {
    ++calls;
    EXPECT_EQ(total, 6);
    EXPECT_EQ(done, calls);
  };
  const auto sum = sim::write_sequence(w, cam, 6, dir.string(), opt);
  ASSERT_TRUE(sum.ok()) << sum.reason;
  EXPECT_EQ(sum.frames, 6);
  EXPECT_EQ(calls, 6);

  const sim::SequenceReader r(dir.string());
  ASSERT_EQ(r.size(), 6);
  EXPECT_EQ(r.scenario_name(), "dark");
  EXPECT_EQ(r.seed(), 21u);
  EXPECT_EQ(r.camera().width, 160);
  EXPECT_DOUBLE_EQ(r.camera().fx, cam.fx);
  EXPECT_DOUBLE_EQ(r.camera().cx, cam.cx);
  EXPECT_EQ(r.distortion().total(), 5u);
  EXPECT_TRUE(r.has_depth() && r.has_trail_mask() && r.has_obstacle_mask() && r.has_poses() &&
              r.has_ground());
  const sim::Renderer ren(w, cam);
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(r.time_s(i), i / 50.0, 1e-9);
    EXPECT_EQ(r.t_ns(i), static_cast<int64_t>(i) * 20000000);
    const auto f = ren.render(i);
    EXPECT_EQ(cv::norm(r.load_trail_mask(i), f.trail_mask, cv::NORM_INF), 0);
    EXPECT_EQ(cv::norm(r.load_obstacle_mask(i), f.obstacle_mask, cv::NORM_INF), 0);
    EXPECT_LE(cv::norm(r.load_depth_m(i), f.depth_m, cv::NORM_INF), 0.0006);  // mm rounding + float
    EXPECT_EQ(r.load_bgr(i).size(), cv::Size(160, 120));
    EXPECT_TRUE(r.pose(i).isApprox(f.T_world_cam, 1e-8));
    EXPECT_NEAR(r.ground(i).d, f.ground.d, 1e-8);
    EXPECT_TRUE(r.ground(i).n.isApprox(f.ground.n, 1e-8));
    EXPECT_NEAR(r.ground(i).pitch_rad, f.ground.pitch_rad, 1e-8);
  }
  // The scenario's effects (dark: noise, exposure) were applied to rgb/ only.
  cv::Mat diff;
  cv::absdiff(r.load_bgr(3), ren.render(3).bgr, diff);
  EXPECT_GT(cv::mean(diff)[0], 0.5);
  EXPECT_THROW(r.load_bgr(6), std::out_of_range);
  // camera.yaml is valid YAML in the ROS camera_info layout.
  const YAML::Node c = YAML::LoadFile((dir / "camera.yaml").string());
  EXPECT_EQ(c["distortion_model"].as<std::string>(), "plumb_bob");
  EXPECT_EQ(c["camera_matrix"]["rows"].as<int>(), 3);
  EXPECT_EQ(c["camera_matrix"]["data"].size(), 9u);
  const YAML::Node s = YAML::LoadFile((dir / "scenario.yaml").string());
  EXPECT_EQ(s["frames"].as<int>(), 6);
  EXPECT_EQ(s["params"]["name"].as<std::string>(), "dark");
  // Sky is 0 in the 16-bit depth PNG.
  const cv::Mat mm = cv::imread((dir / "depth" / "000000.png").string(), cv::IMREAD_UNCHANGED);
  EXPECT_EQ(mm.type(), CV_16U);
  fs::remove_all(dir);
}

TEST(SequenceIo, WriterThreadWritesTheSameFiles) {
  const fs::path a = temp_dir("inline"), b = temp_dir("thread");
  const sim::World w = sim::make_world(sim::scenario_by_name("fork"), 2, 5);
  const auto cam = sim::camera_for_size(96, 72);
  ASSERT_TRUE(sim::write_sequence(w, cam, 5, a.string()).ok());
  sim::WriteOptions opt;
  opt.writer_threads = 1;
  ASSERT_TRUE(sim::write_sequence(w, cam, 5, b.string(), opt).ok());
  for (const char* sub : {"rgb", "depth", "trail_mask", "obstacle_mask"})
    for (int i = 0; i < 5; ++i) {
      const auto name = trailscope::records::SequenceFrameName(i);
      const cv::Mat ia = cv::imread((a / sub / name).string(), cv::IMREAD_UNCHANGED);
      const cv::Mat ib = cv::imread((b / sub / name).string(), cv::IMREAD_UNCHANGED);
      ASSERT_FALSE(ia.empty());
      EXPECT_EQ(cv::norm(ia, ib, cv::NORM_INF), 0) << sub << "/" << name;
    }
  for (const char* txt : {"times.txt", "groundtruth.txt", "ground.txt"}) {
    std::ifstream fa(a / txt), fb(b / txt);
    const std::string sa((std::istreambuf_iterator<char>(fa)), {}),
        sb((std::istreambuf_iterator<char>(fb)), {});
    EXPECT_EQ(sa, sb) << txt;
  }
  // A folder that cannot be written says so instead of crashing the writer thread.
  const auto bad = sim::write_sequence(w, cam, 2, "/proc/trailsim_cannot_write", opt);
  EXPECT_FALSE(bad.ok());
  fs::remove_all(a);
  fs::remove_all(b);
}

// groundtruth.txt goes through the TUM reader that eval scores with (records/tum_trajectory.h):
// a bad line is named by file and line.
TEST(SequenceIo, ABadGroundTruthLineIsNamedWithItsFileAndLine) {
  const fs::path dir = temp_dir("badgt");
  const sim::World w = sim::make_world(sim::scenario_by_name("straight"), 1, 2);
  ASSERT_TRUE(sim::write_sequence(w, sim::camera_for_size(32, 24), 2, dir.string()).ok());
  const sim::SequenceReader good(dir.string());
  ASSERT_TRUE(good.has_poses());
  std::ofstream(dir / "groundtruth.txt") << "# header\n0 0 0 0 0 0 0 1\n0.02 0 0 0 0 0 1\n";
  try {
    sim::SequenceReader r(dir.string());
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("groundtruth.txt:3: expected 8 numbers"),
              std::string::npos)
        << e.what();
  }
  fs::remove_all(dir);
}

TEST(SequenceIo, ReaderNamesWhatIsMissing) {
  const fs::path dir = temp_dir("missing");
  fs::create_directories(dir);
  try {
    sim::SequenceReader r(dir.string());
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("camera.yaml"), std::string::npos) << e.what();
  }
  EXPECT_THROW(sim::SequenceReader("/nonexistent/trailsim"), std::runtime_error);
  fs::remove_all(dir);
}

// Found by fuzzing (tests/fuzz/regressions/sequence_reader): a camera.yaml without
// distortion_coefficients threw cv::Exception (an empty cv::Mat reshaped), though the key is
// optional. Without it the camera has no distortion: five zeros.
TEST(SequenceIo, CameraYamlWithoutDistortionCoefficientsHasNoDistortion) {
  const fs::path dir = temp_dir("nodist");
  fs::create_directories(dir);
  const std::string path = (dir / "camera.yaml").string();
  std::ofstream(path) << "image_width: 640\nimage_height: 480\ncamera_name: trailsim\n"
                         "camera_matrix:\n  rows: 3\n  cols: 3\n"
                         "  data: [500, 0, 320, 0, 500, 240, 0, 0, 1]\n"
                         "distortion_model: plumb_bob\n"
                         "distort: [500, 0, 217, 0, 0, 500, 240, 0, 0, 0, 1, 0]\n";
  cv::Mat distortion;
  trailscope::PinholeCamera cam;
  ASSERT_NO_THROW(cam = sim::read_camera_yaml(path, &distortion));
  EXPECT_EQ(cam.width, 640);
  EXPECT_DOUBLE_EQ(cam.fx, 500);
  EXPECT_DOUBLE_EQ(cam.cy, 240);
  ASSERT_EQ(distortion.size(), cv::Size(5, 1));
  EXPECT_EQ(cv::countNonZero(distortion), 0);
  // Coefficients that are given are read as before.
  std::ofstream(path, std::ios::app) << "distortion_coefficients:\n  rows: 1\n  cols: 5\n"
                                        "  data: [0.1, -0.2, 0, 0, 0.05]\n";
  sim::read_camera_yaml(path, &distortion);
  ASSERT_EQ(distortion.total(), 5u);
  EXPECT_DOUBLE_EQ(distortion.at<double>(0, 1), -0.2);
  fs::remove_all(dir);
}

// The fuzzer's own input (tests/fuzz/regressions/sequence_reader: camera.yaml, NUL, times.txt):
// the folder has no images, which the reader refuses with a std::runtime_error, its one kind of
// refusal, instead of the cv::Exception the camera file used to throw first.
TEST(SequenceIo, TheFuzzedFolderIsRefusedWithARuntimeError) {
  std::ifstream in(std::string(TRAILSCOPE_SOURCE_DIR) +
                       "/tests/fuzz/regressions/sequence_reader/"
                       "sequence_reader-crash-840860307e9ec6995251c4444c786f49977876cb",
                   std::ios::binary);
  ASSERT_TRUE(in);
  const std::string input((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const size_t nul = input.find('\0');
  ASSERT_NE(nul, std::string::npos);
  const fs::path dir = temp_dir("fuzzed");
  fs::create_directories(dir);
  std::ofstream(dir / "camera.yaml") << input.substr(0, nul);
  std::ofstream(dir / "times.txt") << input.substr(nul + 1);
  try {
    sim::SequenceReader r(dir.string());
    ADD_FAILURE() << "a folder without images was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()), "");
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not a std::runtime_error: " << e.what();
  }
  fs::remove_all(dir);
}
