// Internal: the `pose` object shared by frames.jsonl and keyframes.jsonl.
#pragma once

#include "json_document.h"
#include "trailscope/eval/run_records.h"

namespace trailscope::eval::internal {

Sim3 ParsePose(const JsonObject& pose);

}  // namespace trailscope::eval::internal
