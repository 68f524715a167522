// trailscope_ros end to end: a rosmaster on localhost that the test starts and stops, the node
// started through its launch file (roslaunch trailscope paper.launch), 100 frames of a trailsim
// flight published at 10 Hz with their camera_info (results + drops = 100, at least 90 results),
// then a burst the graph cannot keep up with (drops counted), SIGINT, summary.json, and no process
// left behind.
#include <arpa/inet.h>
#include <diagnostic_msgs/DiagnosticArray.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <trailscope/records/summary_json.h>
#include <trailscope/ros/camera_info.h>
#include <trailscope/ros/image_message.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <thread>

#include "ros_test_util.h"

namespace fs = std::filesystem;
using namespace trailscope;
using namespace trailscope::rostest;
using Clock = std::chrono::steady_clock;

namespace {

constexpr int kFrames = 100;
constexpr double kRateHz = 10;

int FreePort() {
  const int s = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET, a.sin_addr.s_addr = htonl(INADDR_LOOPBACK), a.sin_port = 0;
  bind(s, reinterpret_cast<sockaddr*>(&a), sizeof a);
  socklen_t n = sizeof a;
  getsockname(s, reinterpret_cast<sockaddr*>(&a), &n);
  close(s);
  return ntohs(a.sin_port);
}

// A child process in its own process group, its output into a log file.
pid_t Spawn(const std::vector<std::string>& argv, const std::string& log) {
  const pid_t pid = fork();
  if (pid == 0) {
    setpgid(0, 0);
    FILE* f = std::fopen(log.c_str(), "w");
    if (f) dup2(fileno(f), 1), dup2(fileno(f), 2);
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    execvp(args[0], args.data());
    _exit(127);
  }
  return pid;
}

// Waits up to `seconds` for the child; true when it exited (its status in *status).
bool WaitFor(pid_t pid, double seconds, int* status) {
  const auto until = Clock::now() + std::chrono::duration<double>(seconds);
  while (Clock::now() < until) {
    if (waitpid(pid, status, WNOHANG) == pid) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return false;
}

// Stops a child's process group when the test ends early (a failed assertion): nothing is left.
struct Reaper {
  pid_t pid = -1;
  ~Reaper() {
    if (pid <= 0) return;
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) return;
    kill(-pid, SIGINT);
    if (!WaitFor(pid, 10, &status)) kill(-pid, SIGKILL), waitpid(pid, &status, 0);
  }
};

// Processes whose command line mentions `token` (the test's port or folder).
std::vector<std::string> ProcessesWith(const std::string& token) {
  std::vector<std::string> found;
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::string cmd = ReadFile(e.path().string() + "/cmdline");
    std::replace(cmd.begin(), cmd.end(), '\0', ' ');
    if (cmd.find(token) != std::string::npos && std::stoi(name) != getpid())
      found.push_back(name + ": " + cmd);
  }
  return found;
}

TEST(LiveNode, ResultsForEveryFrameNotDroppedAndACleanShutdown) {
  if (std::system("command -v rosmaster >/dev/null && command -v roslaunch >/dev/null") != 0)
    GTEST_SKIP() << "rosmaster or roslaunch not installed (python3-rosmaster, python3-roslaunch)";
  const std::string sequence = CachedSequence("straight", kFrames, 320, 240);
  const std::string dir = WorkDir("live_node");
  const int port = FreePort();
  const std::string uri = "http://127.0.0.1:" + std::to_string(port);
  setenv("ROS_MASTER_URI", uri.c_str(), 1);
  setenv("ROS_HOSTNAME", "127.0.0.1", 1);
  setenv("ROS_HOME", (dir + "/ros_home").c_str(), 1);
  setenv("ROS_LOG_DIR", (dir + "/ros_log").c_str(), 1);
  setenv("ROS_PACKAGE_PATH", (std::string(TRAILSCOPE_BINARY_DIR) + "/ros_package").c_str(), 1);

  const pid_t master =
      Spawn({"rosmaster", "--core", "-p", std::to_string(port)}, dir + "/rosmaster.log");
  Reaper master_reaper{master};
  int argc = 1;
  char name[] = "live_node_test";
  char* argv[] = {name, nullptr};
  ::ros::init(argc, argv, "live_node_test", ::ros::init_options::NoSigintHandler);
  auto until = Clock::now() + std::chrono::seconds(30);
  while (!::ros::master::check() && Clock::now() < until)
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  ASSERT_TRUE(::ros::master::check()) << ReadFile(dir + "/rosmaster.log");

  const std::string out = dir + "/out";
  const pid_t launch = Spawn({"roslaunch", "trailscope", "paper.launch", "image:=/cam/image_raw",
                              "output:=" + out, "set:=[out.overlay=false]"},
                             dir + "/roslaunch.log");
  Reaper launch_reaper{launch};
  {
    ::ros::NodeHandle node;
    std::atomic<int> masks{0}, statuses{0};
    ::ros::Subscriber mask_sub = node.subscribe<sensor_msgs::Image>(
        "/trailscope/trail/mask", 200,
        boost::function<void(const sensor_msgs::Image::ConstPtr&)>(
            [&](const sensor_msgs::Image::ConstPtr&) { ++masks; }));
    ::ros::Subscriber status_sub = node.subscribe<diagnostic_msgs::DiagnosticArray>(
        "/trailscope/status", 200,
        boost::function<void(const diagnostic_msgs::DiagnosticArray::ConstPtr&)>(
            [&](const diagnostic_msgs::DiagnosticArray::ConstPtr&) { ++statuses; }));
    std::atomic<int64_t> diag_received{-1}, diag_dropped{-1};  // the node's /diagnostics
    ::ros::Subscriber diag_sub = node.subscribe<diagnostic_msgs::DiagnosticArray>(
        "/diagnostics", 10,
        boost::function<void(const diagnostic_msgs::DiagnosticArray::ConstPtr&)>(
            [&](const diagnostic_msgs::DiagnosticArray::ConstPtr& a) {
              for (const auto& st : a->status)
                if (st.name == "trailscope: frames")
                  for (const auto& kv : st.values) {
                    if (kv.key == "received") diag_received = std::stoll(kv.value);
                    if (kv.key == "dropped") diag_dropped = std::stoll(kv.value);
                  }
            }));
    ::ros::Publisher image_pub = node.advertise<sensor_msgs::Image>("/cam/image_raw", 200);
    ::ros::Publisher info_pub =
        node.advertise<sensor_msgs::CameraInfo>("/cam/camera_info", 1, /*latch=*/true);
    ::ros::AsyncSpinner spinner(1);
    spinner.start();
    CameraModel camera;
    std::string err;
    ASSERT_TRUE(load_camera(sequence + "/camera.yaml", &camera, &err)) << err;
    info_pub.publish(ros1::InfoFromCamera(camera));
    // The node is up when it listens to the images and publishes results.
    until = Clock::now() + std::chrono::seconds(60);
    int early = 0;
    while ((image_pub.getNumSubscribers() == 0 || mask_sub.getNumPublishers() == 0) &&
           Clock::now() < until) {
      ASSERT_NE(waitpid(launch, &early, WNOHANG), launch) << "roslaunch ended early\n"
                                                          << ReadFile(dir + "/roslaunch.log");
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    ASSERT_GT(image_pub.getNumSubscribers(), 0u) << ReadFile(dir + "/roslaunch.log");
    ASSERT_GT(mask_sub.getNumPublishers(), 0u) << ReadFile(dir + "/roslaunch.log");
    std::this_thread::sleep_for(std::chrono::milliseconds(500));  // graph configured

    std::vector<sensor_msgs::Image> images;
    for (int i = 0; i < kFrames; ++i) {
      char file[32];
      std::snprintf(file, sizeof file, "/rgb/%06d.png", i);
      images.push_back(ros1::ImageFromMat(cv::imread(sequence + file, cv::IMREAD_COLOR)));
      images.back().header.frame_id = "camera";
    }
    auto publish = [&](sensor_msgs::Image& msg) {
      msg.header.stamp = ::ros::Time::now();
      image_pub.publish(msg);
    };
    // Results of the last frames: wait until nothing new arrives for 2 s and the node's
    // diagnostics have counted every frame sent.
    auto settle = [&](int64_t sent) {
      int seen = -1;
      const auto limit = Clock::now() + std::chrono::seconds(30);
      while ((masks != seen || diag_received < sent) && Clock::now() < limit) {
        seen = masks;
        std::this_thread::sleep_for(std::chrono::seconds(2));
      }
    };
    // 1. The flight at 10 Hz: every frame's results, or counted as dropped.
    auto next = Clock::now();
    for (auto& msg : images) {
      publish(msg);
      next += std::chrono::microseconds(static_cast<int64_t>(1e6 / kRateHz));
      std::this_thread::sleep_until(next);
    }
    settle(kFrames);
    const int paced_masks = masks;
    const int64_t paced_dropped = diag_dropped;
    EXPECT_EQ(diag_received.load(), kFrames);
    EXPECT_EQ(paced_masks + paced_dropped, kFrames)
        << "received " << paced_masks << ", dropped " << paced_dropped;
    EXPECT_GE(paced_masks, 90) << ReadFile(dir + "/roslaunch.log");
    // 2. A burst faster than any graph: the latest-only input drops, and counts what it drops.
    constexpr int kBurst = 30;
    for (int i = 0; i < kBurst; ++i) publish(images[kFrames - 1 - i % 10]);
    settle(kFrames + kBurst);
    EXPECT_GT(diag_dropped - paced_dropped, 0);
    // While running, the leftover check below sees roslaunch and the node (it is not vacuous).
    EXPECT_GE(ProcessesWith(dir).size(), 2u);
    kill(launch, SIGINT);  // roslaunch passes it on to the node
    int status = 0;
    const bool exited = WaitFor(launch, 40, &status);
    if (!exited) kill(-launch, SIGKILL), waitpid(launch, &status, 0);
    launch_reaper.pid = -1;
    EXPECT_TRUE(exited) << "roslaunch did not stop on SIGINT\n" << ReadFile(dir + "/roslaunch.log");

    const std::string log = ReadFile(dir + "/roslaunch.log");
    ASSERT_TRUE(fs::exists(out + "/summary.json")) << log;
    const records::SummaryRecord summary = records::ReadSummaryJson(out + "/summary.json");
    EXPECT_TRUE(summary.ok) << summary.error;
    const int64_t dropped = summary.nodes.at("video").dropped;
    EXPECT_EQ(masks + dropped, kFrames + kBurst) << "received " << masks << ", dropped " << dropped;
    EXPECT_EQ(dropped, diag_dropped.load());
    EXPECT_EQ(statuses.load(), masks.load());
    EXPECT_EQ(summary.frames, masks.load());
    std::printf(
        "live node: at 10 Hz %d of %d frames' results received, %lld dropped; burst of %d: %d "
        "received, %lld dropped\n",
        paced_masks, kFrames, static_cast<long long>(paced_dropped), kBurst, masks - paced_masks,
        static_cast<long long>(dropped - paced_dropped));
    spinner.stop();
  }
  ::ros::shutdown();
  kill(master, SIGINT);
  int status = 0;
  if (!WaitFor(master, 20, &status)) kill(-master, SIGKILL), waitpid(master, &status, 0);
  master_reaper.pid = -1;
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  // rosmaster and roslaunch name the port; the node's and roslaunch's log arguments name `dir`.
  for (const std::string& token : {":" + std::to_string(port), std::to_string(port) + " ", dir}) {
    const auto left = ProcessesWith(token);
    EXPECT_TRUE(left.empty()) << left.size() << " processes left, e.g. " << left[0];
  }
}

}  // namespace
