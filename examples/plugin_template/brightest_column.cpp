// A minimal trail "detector" as a plugin template: the trail is taken to be the brightest vertical
// band of the image's lower half. It shows the whole plugin surface: typed ports, a contract with
// ports and parameters, configure/process, an output packet, and the exported descriptor.
#include <trailscope/packets.h>
#include <trailscope/plugin.h>

#include <opencv2/imgproc.hpp>

using namespace trailscope;

class BrightestColumn : public Node {
 public:
  // Each port once, with its name and packet type (trailscope/port.h): a misspelt port or a packet
  // of the wrong type is a compile error, not a run-time one.
  static constexpr InputPort<Frame> kFrames{"frames"};
  static constexpr OutputPort<TrailEstimate> kTrail{"trail"};

  static NodeContract contract() {
    NodeContract c;
    c.name = "brightest_column";
    c.doc = "toy detector: the brightest vertical band of the lower half of the image";
    c.input(kFrames, "frames to look at", SyncPolicy::kTrigger);
    c.output(kTrail, "a band-shaped hypothesis");
    c.param_double("band_fraction", 0.2, 0.01, 1.0, "band width as a fraction of the image width");
    return c;
  }

  Status configure(const Params& p, NodeContext&) override {
    band_ = p.get_double("band_fraction");
    return Status::Ok();
  }

  Status process(Inputs& in, Outputs& out) override {
    auto frame = in.get(kFrames);
    cv::Mat small;
    cv::resize(frame->grey, small, cv::Size(80, 60), 0, 0, cv::INTER_AREA);
    cv::Mat columns;
    cv::reduce(small.rowRange(30, 60), columns, 0, cv::REDUCE_AVG, CV_32F);
    const int w = std::max(1, static_cast<int>(band_ * 80));
    int best = 0;
    double best_sum = -1;
    for (int x = 0; x + w <= 80; ++x) {
      const double s = cv::sum(columns.colRange(x, x + w))[0];
      if (s > best_sum) best_sum = s, best = x;
    }
    auto t = std::make_shared<TrailEstimate>();
    t->image_size = frame->bgr.size();  // seq and t_ns left unset: emit stamps the trigger's
    t->field = cv::Mat::zeros(60, 80, CV_32F);
    t->region = cv::Mat::zeros(60, 80, CV_8U);
    t->field(cv::Rect(best, 30, w, 30)).setTo(1.0f);
    t->region(cv::Rect(best, 30, w, 30)).setTo(255);
    const double sx = frame->bgr.cols / 80.0, sy = frame->bgr.rows / 60.0;
    t->bbox = cv::Rect2d(best * sx, 30 * sy, w * sx, 30 * sy);
    t->centroid = {t->bbox.x + t->bbox.width / 2, t->bbox.y + t->bbox.height / 2};
    t->peak = 1, t->area_px = t->bbox.area(), t->valid = true;
    out.emit(kTrail, t);
    return Status::Ok();
  }

 private:
  double band_ = 0.2;
};

// Name (the file must be libtrailscope_<name>.so), version, a one-line description, and an SPDX
// licence identifier for your plugin such as "MIT" (empty here: the template states no licence of
// its own). `trailscope plugins` and `trailscope inspect` show the last two.
TRAILSCOPE_PLUGIN_WITH_INFO("brightest_column", "0.1.0",
                            "toy detector: the brightest band of the lower half", "",
                            TRAILSCOPE_NODE_CLASS(BrightestColumn))
