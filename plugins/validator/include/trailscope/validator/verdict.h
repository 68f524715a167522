// The validator's verdict from its two tests: the hypothesis's overlap with obstacles
// (Validator) and the appearance check's second opinion on the ground (AppearanceCheck).
// Framework-free.
#pragma once

#include <string>

#include "trailscope/types/validation_status.h"
#include "trailscope/validator/appearance_check.h"
#include "trailscope/validator/validator.h"

namespace trailscope::validator {

struct VerdictOptions {
  // With the appearance check agreeing, the obstacle test counts only the conflict beyond the
  // obstacle fraction of the check's own trail region: obstacles the trail itself shows are noise
  // of the mask on the ground (a correct wedge over a trail the semi-dense mask speckles), not a
  // hypothesis on a trunk. false: the paper's test alone decides on the trail.
  bool relative_obstacles = true;
};

struct Verdict {
  ValidationStatus status = ValidationStatus::kNo3d;
  double confidence = 0;
};

// `obstacle`: the obstacle test's result (status kNo3d without a fresh mask); `mask`: the mask it
// ran on, or null; `appearance`: the check's verdict on the same frame, or null without a check.
// Off the trail (the check judged and disagrees) is compromised whatever the obstacle test says;
// on it, the obstacle test decides, by relative_obstacles' rule; without a mask the check alone.
Verdict CombineVerdicts(const Validator& core, const ValidationResult& obstacle,
                        const ObstacleMaskInput* mask, const AppearanceVerdict* appearance,
                        const VerdictOptions& options);

}  // namespace trailscope::validator
