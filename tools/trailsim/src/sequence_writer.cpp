#include "trailscope/trailsim/sequence_writer.h"

#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <opencv2/imgcodecs.hpp>
#include <thread>

#include "trailscope/records/sequence_layout.h"
#include "trailscope/trailsim/image_effects.h"

namespace trailscope::trailsim {

namespace fs = std::filesystem;

namespace {

std::string scenario_yaml(const World& w, const PinholeCamera& cam, int frames) {
  std::string s = "trailsim: 1\ntype: render\n";
  s += "scenario: " + w.params.name + "\n";
  s += "seed: " + std::to_string(w.seed) + "\n";
  s += "frames: " + std::to_string(frames) + "\n";
  s += "width: " + std::to_string(cam.width) + "\nheight: " + std::to_string(cam.height) + "\n";
  s += "world_frame: z up, x along the trail's start, metres\n";
  s += "params:\n" + scenario_to_yaml(w.params, 2);
  return s;
}

}  // namespace

WriteSummary write_sequence(const World& world, const PinholeCamera& camera, int frames,
                            const std::string& dir, const WriteOptions& options) {
  WriteSummary sum;
  if (frames < 1) {
    sum.reason = "frames must be >= 1";
    return sum;
  }
  std::error_code ec;
  for (const char* sub :
       {records::kSequenceRgbFolder, records::kSequenceDepthFolder,
        records::kSequenceTrailMaskFolder, records::kSequenceObstacleMaskFolder}) {
    fs::create_directories(fs::path(dir) / sub, ec);
    if (ec) {
      sum.reason = "cannot create " + (fs::path(dir) / sub).string() + ": " + ec.message();
      return sum;
    }
  }
  const fs::path root(dir);
  {
    std::ofstream cam(root / records::kSequenceCameraFile);
    cam << camera_info_yaml(camera, "trailsim");
    std::ofstream sc(root / records::kSequenceScenarioFile);
    sc << scenario_yaml(world, camera, frames);
    if (!cam || !sc) {
      sum.reason = "cannot write camera.yaml / scenario.yaml in " + dir;
      return sum;
    }
  }
  std::ofstream times(root / records::kSequenceTimesFile),
      gt(root / records::kSequenceGroundTruthFile), ground(root / records::kSequenceGroundFile);
  gt << records::kSequenceGroundTruthHeader << "\n";
  ground << records::kSequenceGroundHeader << "\n";
  const Renderer renderer(world, camera);
  const std::vector<int> png = {cv::IMWRITE_PNG_COMPRESSION, options.png_compression};
  using Clock = std::chrono::steady_clock;

  // The four images of a frame, encoded and written by write_images (inline or on the writer).
  struct Images {
    int index = 0;
    cv::Mat bgr, depth_mm, trail, obstacle;
  };
  auto write_images = [&](const Images& im) {
    auto path = [&](const char* folder) {
      return records::SequenceFramePath(dir, folder, im.index);
    };
    bool ok = cv::imwrite(path(records::kSequenceRgbFolder), im.bgr, png);
    ok = ok && cv::imwrite(path(records::kSequenceDepthFolder), im.depth_mm, png);
    ok = ok && cv::imwrite(path(records::kSequenceTrailMaskFolder), im.trail, png);
    ok = ok && cv::imwrite(path(records::kSequenceObstacleMaskFolder), im.obstacle, png);
    return ok;
  };
  std::mutex mu;
  std::condition_variable cv_push, cv_pop;
  std::deque<Images> queue;
  bool done = false;
  std::string writer_error;
  double writer_s = 0;
  std::thread writer;
  constexpr size_t kQueue = 4;  // frames in flight: bounds the memory
  if (options.writer_threads > 0) {
    writer = std::thread([&] {
      for (;;) {
        Images im;
        {
          std::unique_lock<std::mutex> lock(mu);
          cv_pop.wait(lock, [&] { return done || !queue.empty(); });
          if (queue.empty()) return;
          im = std::move(queue.front());
          queue.pop_front();
        }
        cv_push.notify_one();
        const auto t0 = Clock::now();
        const bool ok = write_images(im);
        std::lock_guard<std::mutex> lock(mu);
        writer_s += std::chrono::duration<double>(Clock::now() - t0).count();
        if (!ok && writer_error.empty())
          writer_error = "cannot write frame " + std::to_string(im.index) + " into " + dir;
      }
    });
  }
  auto finish_writer = [&] {
    if (!writer.joinable()) return;
    {
      std::lock_guard<std::mutex> lock(mu);
      done = true;
    }
    cv_pop.notify_all();
    writer.join();
    sum.write_s += writer_s;
    if (sum.reason.empty() && !writer_error.empty()) sum.reason = writer_error;
  };

  for (int i = 0; i < frames; ++i) {
    const auto t0 = Clock::now();
    RenderedFrame f = renderer.render(i);
    if (options.apply_effects) apply_image_effects(renderer, f, &f.bgr);
    const auto t1 = Clock::now();
    Images im;
    im.index = i;
    // Millimetres, rounded; 0 = no surface. max_range_m <= 65 keeps depths within 16 bits.
    f.depth_m.convertTo(im.depth_mm, CV_16U, 1000.0, 0.0);
    im.bgr = f.bgr, im.trail = f.trail_mask, im.obstacle = f.obstacle_mask;
    bool ok = true;
    if (writer.joinable()) {
      std::unique_lock<std::mutex> lock(mu);
      cv_push.wait(lock, [&] { return queue.size() < kQueue; });
      queue.push_back(std::move(im));
      ok = writer_error.empty();
      lock.unlock();
      cv_pop.notify_one();
    } else {
      ok = write_images(im);
    }
    times << records::SequenceTimeLine(f.t_s) << "\n";
    gt << records::SequenceGroundTruthLine(f.t_s, f.T_world_cam) << "\n";
    const GroundTruthPlane& g = f.ground;
    ground << records::SequenceGroundLine(f.t_s, g, g.pitch_rad, g.roll_rad) << "\n";
    const auto t2 = Clock::now();
    sum.render_s += std::chrono::duration<double>(t1 - t0).count();
    if (!writer.joinable()) sum.write_s += std::chrono::duration<double>(t2 - t1).count();
    if (!ok || !times || !gt || !ground) {
      sum.reason = "cannot write frame " + std::to_string(i) + " into " + dir;
      finish_writer();
      return sum;
    }
    sum.frames = i + 1;
    if (options.progress) options.progress(i + 1, frames);
  }
  finish_writer();
  return sum;
}

}  // namespace trailscope::trailsim
