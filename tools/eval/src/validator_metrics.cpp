#include "trailscope/eval/validator_metrics.h"

#include <stdexcept>

#include "trailscope/eval/statistics.h"

namespace trailscope::eval {

ValidatorScores ScoreValidator(const std::vector<ValidatorFrame>& frames) {
  ValidatorScores s;
  for (const ValidatorFrame& f : frames) {
    ++s.frames;
    s.compromised += f.compromised;
    s.wrong += f.wrong;
    s.compromised_and_wrong += f.compromised && f.wrong;
  }
  s.precision = RatioOrNaN(s.compromised_and_wrong, s.compromised);
  s.recall = RatioOrNaN(s.compromised_and_wrong, s.wrong);
  return s;
}

std::vector<ValidatorFrame> ValidatorFramesFromScores(const std::vector<TrailFrameScore>& scores,
                                                      const std::vector<bool>& compromised) {
  if (scores.size() != compromised.size()) {
    throw std::invalid_argument("ValidatorFramesFromScores: scores and flags differ in length");
  }
  std::vector<ValidatorFrame> frames;
  for (size_t i = 0; i < scores.size(); ++i) {
    if (scores[i].negative) continue;
    frames.push_back({compromised[i], !scores[i].hit});
  }
  return frames;
}

}  // namespace trailscope::eval
