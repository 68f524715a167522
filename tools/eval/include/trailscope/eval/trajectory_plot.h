// Top view of trajectories (estimate, after alignment, against ground truth): each series a
// polyline of camera centres projected on two world axes, with equal scale on both axes, a
// circle at its start, and a legend.
//
// The default view is x (right) against z (forward, drawn up): the ground plane of the OpenCV
// camera-style world frames used here (y down), i.e. a view from above.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "trailscope/eval/plot_canvas.h"

namespace trailscope::eval {

struct TrajectorySeries {
  std::string label;
  std::vector<Eigen::Vector3d> positions;
  // Line colour (BGR); a negative first component = the palette colour of the series index.
  cv::Scalar color{-1, -1, -1};
};

struct TrajectoryPlotOptions {
  PlotStyle style{cv::Size(800, 720), 0.5, 90, 30, 50, 80};
  std::string title = "Trajectory (top view)";
  int horizontal_axis = 0;  // world axis drawn to the right (0 = x, 1 = y, 2 = z)
  int vertical_axis = 2;    // world axis drawn upwards
  std::string unit = "m";   // axis labels read "x [m]"; ground-truth units
  double padding = 0.05;    // fraction of the data extent added around it
};

// Throws std::invalid_argument when there is no point at all or the axes are invalid.
cv::Mat RenderTrajectoryPlot(const std::vector<TrajectorySeries>& series,
                             const TrajectoryPlotOptions& options = {});

}  // namespace trailscope::eval
