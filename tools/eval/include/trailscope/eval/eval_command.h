// `trailscope eval EVAL.yaml --output D [--jobs N] [--quiet]`: the command line of the evaluation
// (evaluation_runner.h does the work, report.h writes the report).
#pragma once

namespace trailscope::eval {

// argv[0] is "eval" (the command), the rest its options. Returns the exit status: 0 when every run
// succeeded and the report was written, 1 when a run failed (the report is still written) or the
// report could not be written, 2 for bad usage or an invalid eval file.
int RunEvalCommand(int argc, char** argv);

}  // namespace trailscope::eval
