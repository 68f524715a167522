#include "trailscope/validator/verdict.h"

#include <algorithm>

namespace trailscope::validator {

Verdict CombineVerdicts(const Validator& core, const ValidationResult& obstacle,
                        const ObstacleMaskInput* mask, const AppearanceVerdict* appearance,
                        const VerdictOptions& options) {
  Verdict v{obstacle.status, obstacle.confidence};
  if (!appearance || !appearance->judged) return v;
  if (appearance->disagrees) {
    v.status = ValidationStatus::kCompromised;
    v.confidence = std::min(v.confidence > 0 ? v.confidence : 1.0, appearance->agreement);
  } else if (v.status == ValidationStatus::kNo3d) {
    v.status = ValidationStatus::kOk;
    v.confidence = appearance->agreement;
  } else if (options.relative_obstacles && mask && v.status == ValidationStatus::kCompromised) {
    const double excess =
        std::max(0.0, obstacle.conflict_fraction -
                          Validator::ObstacleFraction(obstacle, appearance->region));
    if (excess <= core.options().compromised_fraction) {
      v.status = ValidationStatus::kOk;
      v.confidence = core.Confidence(excess, mask->age_ms, mask->age_frames);
    }
  }
  return v;
}

}  // namespace trailscope::validator
