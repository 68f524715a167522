// detector_brightband node: the brightest-band baseline (bright_band.h) as a trail detector. Its
// hypothesis region is the band itself, at image size, so the trail-success rule scores exactly
// the band (masks/<seq>_trail.png with --save-masks).
#include <trailscope/option_binder.h>
#include <trailscope/packets.h>
#include <trailscope/plugin.h>

#include <opencv2/imgproc.hpp>

#include "trailscope/detector_brightband/bright_band.h"

namespace trailscope::detector_brightband {
namespace {

using O = BrightBandOptions;

// The grid of TrailEstimate::field (the detectors' 80x60 map size).
const cv::Size kFieldSize(80, 60);

const OptionBinder<O>& binder() {
  static const OptionBinder<O> b = [] {
    OptionBinder<O> b;
    b.real(
        "band_width", [](O& o) -> double& { return o.band_width_fraction; }, 0.01, 1,
        "band width as a fraction of the image width");
    b.real(
        "top", [](O& o) -> double& { return o.top_fraction; }, 0, 0.95,
        "the band spans the rows from this fraction of the image height to the bottom (0.5: the "
        "lower half)");
    return b;
  }();
  return b;
}

class DetectorBrightbandNode final : public Node {
 public:
  // The ports (trailscope/port.h): declared once, used by the contract and process().
  static constexpr InputPort<Frame> kFrames{"frames"};
  static constexpr OutputPort<TrailEstimate> kTrail{"trail"};
  static NodeContract contract() {
    NodeContract c;
    c.name = "detector_brightband";
    c.doc =
        "baseline: the trail is the brightest vertical band of the lower half of the image (no "
        "texture, geometry or memory; issue 14)";
    c.input(kFrames, "frames to guess the trail in", SyncPolicy::kTrigger);
    c.output(kTrail, "the band as the hypothesis region (at image size)");
    binder().declare(&c);
    return c;
  }

  Status configure(const Params& params, NodeContext&) override {
    options_ = binder().apply(params);
    std::string error;
    if (!binder().IsValid(options_, params, &error)) return Status::Error(error);
    return Status::Ok();
  }

  Status process(Inputs& in, Outputs& out) override {
    auto frame = in.get(kFrames);
    if (!frame || frame->grey.empty()) return Status::Error("frame without a grey image");
    const BrightBand b = FindBrightestBand(frame->grey, options_);
    auto t = std::make_shared<TrailEstimate>();
    t->seq = frame->seq;
    t->t_ns = frame->t_ns;
    t->image_size = frame->grey.size();
    t->region = BandMask(t->image_size, b.band);
    // The field on the detectors' grid: the share of each cell inside the band.
    cv::resize(t->region, t->field, kFieldSize, 0, 0, cv::INTER_AREA);
    t->field.convertTo(t->field, CV_32F, 1.0 / 255);
    t->valid = true;  // a band always exists: the baseline always guesses
    t->bbox = cv::Rect2d(b.band.x, b.band.y, b.band.width, b.band.height);
    // Pixel-centre coordinates (conventions.md): columns x .. x + w - 1, rows y .. y + h - 1.
    t->centroid = {b.band.x + 0.5 * (b.band.width - 1), b.band.y + 0.5 * (b.band.height - 1)};
    t->direction_rad = 0;  // a vertical band points up the image
    t->peak = 1;
    t->area_px = b.band.area();
    out.emit(kTrail, t);
    return Status::Ok();
  }

 private:
  BrightBandOptions options_;
};

}  // namespace
}  // namespace trailscope::detector_brightband

TRAILSCOPE_PLUGIN("detector_brightband", "1.0.0",
                  TRAILSCOPE_NODE_CLASS(trailscope::detector_brightband::DetectorBrightbandNode))
