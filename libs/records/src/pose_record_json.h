// Internal: the `pose` object shared by frames.jsonl and keyframes.jsonl.
#pragma once

#include "json_document.h"
#include "trailscope/records/run_records.h"

namespace trailscope::records::internal {

Sim3 ParsePose(const JsonObject& pose);

}  // namespace trailscope::records::internal
