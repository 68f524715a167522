// validator node: tells navigation when the detector's trail hypothesis overlaps obstacles seen in
// 3-D (paper, "Validating Path Presence"), on the Validator core, and, with the frames connected,
// when it lies off the trail that the AppearanceCheck core follows in the image.
#include <trailscope/option_binder.h>
#include <trailscope/packets.h>
#include <trailscope/plugin.h>

#include <algorithm>
#include <memory>
#include <opencv2/imgproc.hpp>

#include "trailscope/validator/appearance_check.h"
#include "trailscope/validator/validator.h"
#include "trailscope/validator/verdict.h"

namespace trailscope::validator {
namespace {

using O = ValidatorOptions;

const OptionBinder<O>& binder() {
  static const OptionBinder<O> b = [] {
    OptionBinder<O> b;
    b.real(
        "nu", [](O& o) -> double& { return o.trail_fraction_of_max; }, 0, 1,
        "a pixel is trail when F > nu * max F (0.5)");
    b.integer(
        "median", [](O& o) -> int& { return o.median_kernel; }, 1, 15,
        "median filter on the trail and obstacle masks (5: 5x5)");
    b.real(
        "compromised_fraction", [](O& o) -> double& { return o.compromised_fraction; }, 0, 1,
        "compromised when conflict pixels / trail pixels exceeds this (0.2)");
    b.real(
        "max_mask_age_ms", [](O& o) -> double& { return o.max_mask_age_ms; }, 0, 1e9,
        "an older mask is stale: no_3d (0 disables)");
    b.integer(
        "max_mask_age_frames", [](O& o) -> int& { return o.max_mask_age_frames; }, 0, 1000000000,
        "an older mask (frames) is stale (0 disables)");
    b.integer(
        "min_component_pixels", [](O& o) -> int& { return o.min_component_pixels; }, 1, 1000000,
        "smaller conflict components get no rectangle");
    return b;
  }();
  return b;
}

class ValidatorNode final : public Node {
 public:
  // The ports (trailscope/port.h): declared once, used by the contract and process().
  static constexpr InputPort<TrailEstimate> kTrail{"trail"};
  static constexpr InputPort<trailscope::ObstacleMask> kObstacles{"obstacles"};
  static constexpr InputPort<Frame> kFrames{"frames"};
  static constexpr InputPort<GroundEstimate> kGround{"ground"};
  static constexpr OutputPort<Validation> kValidation{"validation"};
  static NodeContract contract() {
    NodeContract c;
    c.name = "validator";
    c.doc =
        "flags frames whose trail hypothesis overlaps obstacles: ok | compromised | no_3d, with a "
        "confidence";
    c.input(kTrail, "the detector's estimate (its neural field)", SyncPolicy::kTrigger);
    c.input(kObstacles, "the latest obstacle mask", SyncPolicy::kLatestBefore, false).max_age_ms =
        2000;
    c.input(kFrames, "the frames, for the appearance check (absent: obstacle overlap only)",
            SyncPolicy::kExact, false);
    c.input(kGround,
            "ground plane: its horizon bounds the appearance check's wedge as it "
            "does the detector's",
            SyncPolicy::kLatestBefore, false)
        .max_age_ms = 2000;
    c.param_bool("appearance_check", true,
                 "with frames connected: compromised also when the hypothesis lies off the trail "
                 "that the validator's own contrast-wedge tracker follows");
    c.param_double("appearance_min_agreement", AppearanceCheckOptions().min_agreement, 0, 1,
                   "the hypothesis agrees when this fraction of it lies inside that wedge");
    c.param_double("appearance_margin", AppearanceCheckOptions().margin, 0, 2,
                   "that wedge is widened by this fraction of its width on each side");
    c.param_bool("appearance_consider_hypothesis", AppearanceCheckOptions().consider_hypothesis,
                 "the hypothesis, fitted with a wedge, is offered to that tracker each frame and "
                 "taken when it scores higher than the tracker's own pick");
    c.param_bool("appearance_offer_without_memory", AppearanceCheckOptions().offer_without_memory,
                 "the offered hypothesis is also taken when it scores higher than the tracker's "
                 "pick without the memory term (the check's own history cannot out-vote it)");
    c.param_double("appearance_min_memory_similarity",
                   AppearanceCheckOptions().min_memory_similarity, 0, 1,
                   "the check judges only while its wedge resembles the trail it remembers at "
                   "least this much; 0: always");
    c.param_bool("appearance_memory_learns_when_lost",
                 AppearanceCheckOptions().memory_learns_when_lost,
                 "false: the check's memory learns only from wedges above "
                 "appearance_min_memory_similarity (a check whose first pick was wrong then never "
                 "takes the trail)");
    c.param_bool("appearance_relative_obstacles", VerdictOptions().relative_obstacles,
                 "with the appearance check agreeing, the obstacle test counts only the conflict "
                 "beyond the obstacle fraction of the check's own trail region (false: the "
                 "paper's fraction alone)");
    c.output(kValidation, "status, confidence, conflict fraction and rectangles");
    binder().declare(&c);
    return c;
  }

  trailscope::Status configure(const Params& p, NodeContext& ctx) override {
    const O o = binder().apply(p);
    std::string err;
    if (!binder().IsValid(o, p, &err)) return trailscope::Status::Error(err);
    core_ = std::make_unique<Validator>(o);
    if (p.get_bool("appearance_check")) {
      AppearanceCheckOptions a;
      a.min_agreement = p.get_double("appearance_min_agreement");
      a.margin = p.get_double("appearance_margin");
      a.consider_hypothesis = p.get_bool("appearance_consider_hypothesis");
      a.offer_without_memory = p.get_bool("appearance_offer_without_memory");
      a.min_memory_similarity = p.get_double("appearance_min_memory_similarity");
      a.memory_learns_when_lost = p.get_bool("appearance_memory_learns_when_lost");
      if (!a.IsValid(&err)) return trailscope::Status::Error(err);
      appearance_ = std::make_unique<AppearanceCheck>(a, ctx.seed());
      verdict_options_.relative_obstacles = p.get_bool("appearance_relative_obstacles");
    }
    return trailscope::Status::Ok();
  }

  trailscope::Status process(Inputs& in, Outputs& out) override {
    auto trail = in.get(kTrail);
    auto mask = in.get(kObstacles);
    std::optional<ObstacleMaskInput> m;
    if (mask && !mask->detector.empty() && !trail->field.empty()) {
      ObstacleMaskInput mi;
      mi.mask = mask->detector;
      if (mi.mask.size() != trail->field.size())
        cv::resize(mask->detector, mi.mask, trail->field.size(), 0, 0, cv::INTER_AREA);
      mi.age_ms = (trail->t_ns - mask->data_t_ns) / 1e6;
      mi.age_frames = static_cast<int>(trail->seq - mask->data_seq);
      m = mi;
    }
    auto v = std::make_shared<Validation>();
    v->seq = trail->seq, v->t_ns = trail->t_ns;
    if (trail->field.empty()) {
      v->status = ValidationStatus::kNo3d;
    } else {
      const ValidationResult r = core_->Validate(trail->field, m);
      v->conflict_fraction = r.conflict_fraction, v->conflicts = r.conflict_rects;
      v->grid_size = trail->field.size();
      std::optional<AppearanceVerdict> a;
      auto frame = in.get(kFrames);
      if (appearance_ && frame) {
        double horizon = trail_wedge::WedgeTracker::kNoHorizon;
        if (auto g = in.get(kGround); g && g->valid) horizon = g->horizon_row;
        a = appearance_->Judge(frame->bgr, core_->TrailRegion(trail->field),
                               m ? m->mask : cv::Mat(), horizon);
      }
      const Verdict verdict =
          CombineVerdicts(*core_, r, m ? &*m : nullptr, a ? &*a : nullptr, verdict_options_);
      v->status = verdict.status, v->confidence = verdict.confidence;
    }
    out.emit(kValidation, v);
    return trailscope::Status::Ok();
  }

 private:
  std::unique_ptr<Validator> core_;
  std::unique_ptr<AppearanceCheck> appearance_;
  VerdictOptions verdict_options_;
};

}  // namespace
}  // namespace trailscope::validator

TRAILSCOPE_PLUGIN("validator", "0.1.0", TRAILSCOPE_NODE_CLASS(trailscope::validator::ValidatorNode))
