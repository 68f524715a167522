// trailscope-sim: renders a trailsim sequence (or turns a photo into a hovering sequence).
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <stdexcept>
#include <string>

#include "trailscope/trailsim/photo_sequence.h"
#include "trailscope/trailsim/sequence_writer.h"

namespace {

using trailscope::trailsim::ScenarioParams;

const char* kUsage =
    "usage: trailscope-sim --scenario NAME --frames N --seed S [--size WxH] --output DIR "
    "[effects]\n"
    "       trailscope-sim --photo IMG [--mask MASK] --frames N --seed S --output DIR\n"
    "\n"
    "Renders a procedural forest-trail flight with full ground truth (rgb/, depth/, trail_mask/,\n"
    "obstacle_mask/, times.txt, groundtruth.txt, ground.txt, camera.yaml, scenario.yaml).\n"
    "\n"
    "  --scenario NAME   straight | curved | fork | distractors | slope | dark | wander | litter\n"
    "  --frames N        number of frames (50 fps)\n"
    "  --seed S          world and flight seed (unsigned integer)\n"
    "  --size WxH        image size, default 640x480 (fx = fy = 500 W/640, principal point W/2, "
    "H/2)\n"
    "  --output DIR      output folder (created)\n"
    "  --list            print the scenario names and exit\n"
    "effects (override the scenario's; ground truth is never affected):\n"
    "  --noise SIGMA     Gaussian sensor noise, grey levels\n"
    "  --blur F          motion blur, exposure time as a fraction of the frame interval (0..1)\n"
    "  --exposure V      relative exposure variation over time (0..1)\n"
    "  --jpeg Q          JPEG round trip at quality Q (1..100, 0 = off)\n"
    "  --no-effects      switch all effects off (noise-free renders)\n"
    "  --png-level L     PNG compression level 0..9 (default 1)\n"
    "  --writer-thread   encode PNGs on a second thread (same files; faster on 2+ cores)\n"
    "photos as sequences (conventions.md): largest 4:3 window scaled to 92%, random-walk jitter,\n"
    "640x480, fx = fy = 500, cx = 320, cy = 240; writes rgb/, trail_mask/, times.txt, camera.yaml\n"
    "  --photo IMG       the photo\n"
    "  --mask MASK       its trail mask (optional)\n"
    "  --help            this text\n";

struct Args {
  std::string scenario, output, photo, mask;
  int frames = -1, width = 640, height = 480, png_level = 1;
  long long seed = -1;
  bool no_effects = false, writer_thread = false;
  double noise = -1, blur = -1, exposure = -1;
  int jpeg = -1;
};

[[noreturn]] void usage_error(const std::string& msg) {
  std::cerr << "trailscope-sim: " << msg << "\n(see trailscope-sim --help)\n";
  std::exit(2);
}

double to_double(const std::string& flag, const std::string& v) {
  try {
    size_t pos = 0;
    const double d = std::stod(v, &pos);
    if (pos != v.size()) throw std::invalid_argument("");
    return d;
  } catch (...) {
    usage_error(flag + " needs a number, got '" + v + "'");
  }
}

long long to_int(const std::string& flag, const std::string& v) {
  try {
    size_t pos = 0;
    const long long d = std::stoll(v, &pos);
    if (pos != v.size()) throw std::invalid_argument("");
    return d;
  } catch (...) {
    usage_error(flag + " needs an integer, got '" + v + "'");
  }
}

Args parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string f = argv[i];
    if (f == "--help" || f == "-h") {
      std::cout << kUsage;
      std::exit(0);
    }
    if (f == "--list") {
      for (const auto& n : trailscope::trailsim::scenario_names()) std::cout << n << "\n";
      std::exit(0);
    }
    if (f == "--no-effects") {
      a.no_effects = true;
      continue;
    }
    if (f == "--writer-thread") {
      a.writer_thread = true;
      continue;
    }
    if (i + 1 >= argc) usage_error("missing value after " + f);
    const std::string v = argv[++i];
    if (f == "--scenario")
      a.scenario = v;
    else if (f == "--output")
      a.output = v;
    else if (f == "--photo")
      a.photo = v;
    else if (f == "--mask")
      a.mask = v;
    else if (f == "--frames")
      a.frames = static_cast<int>(to_int(f, v));
    else if (f == "--seed")
      a.seed = to_int(f, v);
    else if (f == "--noise")
      a.noise = to_double(f, v);
    else if (f == "--blur")
      a.blur = to_double(f, v);
    else if (f == "--exposure")
      a.exposure = to_double(f, v);
    else if (f == "--jpeg")
      a.jpeg = static_cast<int>(to_int(f, v));
    else if (f == "--png-level")
      a.png_level = static_cast<int>(to_int(f, v));
    else if (f == "--size") {
      const auto x = v.find('x');
      if (x == std::string::npos) usage_error("--size needs WxH, got '" + v + "'");
      a.width = static_cast<int>(to_int(f, v.substr(0, x)));
      a.height = static_cast<int>(to_int(f, v.substr(x + 1)));
    } else {
      usage_error("unknown option " + f);
    }
  }
  if (a.output.empty()) usage_error("--output DIR is required");
  if (a.frames < 1) usage_error("--frames N (N >= 1) is required");
  if (a.seed < 0) usage_error("--seed S (S >= 0) is required");
  if (a.png_level < 0 || a.png_level > 9) usage_error("--png-level must be 0..9");
  if (a.photo.empty() == a.scenario.empty())
    usage_error("give exactly one of --scenario or --photo");
  return a;
}

}  // namespace

int main(int argc, char** argv) {
  const Args a = parse(argc, argv);
  const bool tty = isatty(STDERR_FILENO);
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  auto progress = [&](int done, int total) {
    if (!tty) return;
    const double s = std::chrono::duration<double>(Clock::now() - start).count();
    std::fprintf(stderr, "\rframe %d/%d  %.1f fps", done, total, done / std::max(s, 1e-9));
    if (done == total) std::fprintf(stderr, "\n");
  };
  try {
    namespace sim = trailscope::trailsim;
    if (!a.photo.empty()) {
      sim::PhotoSequenceOptions po;
      po.frames = a.frames;
      const auto r = sim::write_photo_sequence(a.photo, a.mask, a.output,
                                               static_cast<uint64_t>(a.seed), po, progress);
      if (!r.ok()) {
        std::cerr << "trailscope-sim: " << r.reason << "\n";
        return 1;
      }
      std::cerr << "wrote " << r.frames << " frames to " << a.output << "\n";
      return 0;
    }
    ScenarioParams p = sim::scenario_by_name(a.scenario);
    if (a.no_effects) p.effects = sim::EffectParams{};
    if (a.noise >= 0) p.effects.noise_sigma = a.noise;
    if (a.blur >= 0) p.effects.motion_blur = a.blur;
    if (a.exposure >= 0) p.effects.exposure_variation = a.exposure;
    if (a.jpeg >= 0) p.effects.jpeg_quality = a.jpeg;
    std::string err;
    if (!p.IsValid(&err)) usage_error(err);
    const trailscope::PinholeCamera cam = sim::camera_for_size(a.width, a.height);
    const sim::World world = sim::make_world(p, static_cast<uint64_t>(a.seed), a.frames);
    sim::WriteOptions wo;
    wo.png_compression = a.png_level;
    wo.writer_threads = a.writer_thread ? 1 : 0;
    wo.progress = progress;
    const auto sum = sim::write_sequence(world, cam, a.frames, a.output, wo);
    if (!sum.ok()) {
      std::cerr << "trailscope-sim: " << sum.reason << "\n";
      return 1;
    }
    const double wall = std::chrono::duration<double>(Clock::now() - start).count();
    std::fprintf(stderr,
                 "wrote %d frames to %s in %.1f s (%.1f fps overall; rendering %.1f fps, "
                 "PNG writing %.1f ms/frame)\n",
                 sum.frames, a.output.c_str(), wall, sum.frames / std::max(wall, 1e-9),
                 sum.frames / std::max(sum.render_s, 1e-9),
                 1e3 * sum.write_s / std::max(sum.frames, 1));
  } catch (const std::invalid_argument& e) {
    usage_error(e.what());
  } catch (const std::exception& e) {
    std::cerr << "trailscope-sim: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
