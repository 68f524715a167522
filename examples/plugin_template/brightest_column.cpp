// A minimal trail "detector" as a plugin template: the trail is taken to be the brightest vertical
// band of the image's lower half. It shows the whole plugin surface: typed ports, a contract with
// ports, parameters and an optional input, configure/process/finish, the NodeContext, an error
// Status, an output packet, and the exported descriptor. Its test: brightest_column_test.cpp.
#include <trailscope/packets.h>
#include <trailscope/plugin.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <string>

namespace brightest_column {

// The detector grid every detector works on (conventions.md): 80x60 cells, the image reduced by
// area. The lower half, where a trail seen from a drone lies, starts at its middle row.
constexpr int kGridWidth = 80, kGridHeight = 60;
constexpr int kLowerHalfRow = kGridHeight / 2;
constexpr unsigned char kObstacle = 255;  // ObstacleMask::detector's obstacle cells

class BrightestColumn : public trailscope::Node {
 public:
  // Each port once, with its name and packet type (trailscope/port.h): a misspelt port or a packet
  // of the wrong type is a compile error, not a run-time one.
  static constexpr trailscope::InputPort<trailscope::Frame> kFrames{"frames"};
  static constexpr trailscope::InputPort<trailscope::ObstacleMask> kObstacles{"obstacles"};
  static constexpr trailscope::OutputPort<trailscope::TrailEstimate> kTrail{"trail"};

  static trailscope::NodeContract contract() {
    trailscope::NodeContract c;
    c.name = "brightest_column";
    c.doc = "toy detector: the brightest vertical band of the lower half of the image";
    c.input(kFrames, "frames to look at", trailscope::SyncPolicy::kTrigger);
    // Optional (required = false): the node runs without it; connected, the latest mask at most
    // max_age_ms old keeps the band off obstacles.
    c.input(kObstacles, "obstacle mask: bands over an obstacle are not the trail",
            trailscope::SyncPolicy::kLatestBefore, false)
        .max_age_ms = 2000;
    c.output(kTrail, "a band-shaped hypothesis");
    // The default is stated here only: configure() reads every value from the parameters.
    c.param_double("band_fraction", 0.2, 0.01, 1.0, "band width as a fraction of the image width");
    return c;
  }

  trailscope::Status configure(const trailscope::Params& p, trailscope::NodeContext& ctx) override {
    band_ = std::max(1, static_cast<int>(p.get_double("band_fraction") * kGridWidth));
    ctx_ = &ctx;  // the context outlives the node: keep it for logging in process() and finish()
    ctx.log(trailscope::LogLevel::kDebug, "band of " + std::to_string(band_) + " grid columns");
    return trailscope::Status::Ok();
  }

  trailscope::Status process(trailscope::Inputs& in, trailscope::Outputs& out) override {
    auto frame = in.get(kFrames);
    // Bad input is an error Status naming the frame: the run stops (or skips, with on_error: skip)
    // and says why, instead of emitting a made-up estimate.
    if (frame->grey.cols < kGridWidth || frame->grey.rows < kGridHeight)
      return trailscope::Status::Error(
          "frame " + std::to_string(frame->seq) + " is " + std::to_string(frame->grey.cols) + "x" +
          std::to_string(frame->grey.rows) + ", smaller than the detector grid");
    cv::Mat grid;
    cv::resize(frame->grey, grid, cv::Size(kGridWidth, kGridHeight), 0, 0, cv::INTER_AREA);
    cv::Mat columns;  // mean grey level of each column of the lower half
    cv::reduce(grid.rowRange(kLowerHalfRow, kGridHeight), columns, 0, cv::REDUCE_AVG, CV_32F);
    auto obstacles = in.get(kObstacles);  // null when absent or too old
    if (obstacles && !obstacles->detector.empty()) {
      cv::Mat blocked;  // columns with an obstacle cell in the lower half
      cv::reduce(obstacles->detector.rowRange(kLowerHalfRow, kGridHeight), blocked, 0,
                 cv::REDUCE_MAX);
      columns.setTo(-std::numeric_limits<float>::infinity(), blocked == kObstacle);
    }
    int best = -1;
    double best_sum = -std::numeric_limits<double>::infinity();
    for (int x = 0; x + band_ <= kGridWidth; ++x) {
      const double s = cv::sum(columns.colRange(x, x + band_))[0];
      if (s > best_sum) best_sum = s, best = x;
    }
    auto t = std::make_shared<trailscope::TrailEstimate>();
    t->image_size = frame->bgr.size();  // seq and t_ns left unset: emit stamps the trigger's
    t->field = cv::Mat::zeros(kGridHeight, kGridWidth, CV_32F);
    t->region = cv::Mat::zeros(kGridHeight, kGridWidth, CV_8U);
    if (best >= 0 && std::isfinite(best_sum)) {  // every band over an obstacle: no hypothesis
      const cv::Rect band(best, kLowerHalfRow, band_, kGridHeight - kLowerHalfRow);
      t->field(band).setTo(1.0f);
      t->region(band).setTo(255);
      const double sx = frame->bgr.cols / static_cast<double>(kGridWidth);
      const double sy = frame->bgr.rows / static_cast<double>(kGridHeight);
      t->bbox = cv::Rect2d(band.x * sx, band.y * sy, band.width * sx, band.height * sy);
      t->centroid = {t->bbox.x + t->bbox.width / 2, t->bbox.y + t->bbox.height / 2};
      t->peak = 1, t->area_px = t->bbox.area(), t->valid = true;
      ++found_;
    }
    ++frames_;
    out.emit(kTrail, t);
    return trailscope::Status::Ok();
  }

  // End of stream: a node with work in flight emits it here; this one only reports.
  trailscope::Status finish(trailscope::Outputs&) override {
    if (ctx_)
      ctx_->log(trailscope::LogLevel::kInfo, "a band on " + std::to_string(found_) + " of " +
                                                 std::to_string(frames_) + " frames");
    return trailscope::Status::Ok();
  }

 private:
  int band_ = 1;  // in grid columns, from band_fraction
  trailscope::NodeContext* ctx_ = nullptr;
  int64_t frames_ = 0, found_ = 0;
};

}  // namespace brightest_column

// Name (the file must be libtrailscope_<name>.so), version, a one-line description, and an SPDX
// licence identifier for your plugin such as "MIT" (empty here: the template states no licence of
// its own). `trailscope plugins` and `trailscope inspect` show the last two.
TRAILSCOPE_PLUGIN_WITH_INFO("brightest_column", "0.1.0",
                            "toy detector: the brightest band of the lower half", "",
                            TRAILSCOPE_NODE_CLASS(brightest_column::BrightestColumn))
