// Per-node time bars (from summary.json): one horizontal bar per node, its length the mean time
// per call, with a whisker to the p95 time; value labels at the bar ends.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "trailscope/eval/plot_canvas.h"

namespace trailscope::eval {

struct NodeTimingBar {
  std::string node;
  double mean_ms = 0.0;
  double p95_ms = 0.0;  // NaN = no whisker
};

struct TimingPlotOptions {
  PlotStyle style{cv::Size(960, 480), 0.5, 150, 40, 50, 80};
  std::string title = "Time per node";
};

// Nodes are drawn top to bottom in the order given. Throws std::invalid_argument for no node.
cv::Mat RenderTimingPlot(const std::vector<NodeTimingBar>& nodes,
                         const TimingPlotOptions& options = {});

}  // namespace trailscope::eval
