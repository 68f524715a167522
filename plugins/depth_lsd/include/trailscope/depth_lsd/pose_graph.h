// Keyframe pose graph with Sim(3) edges, optimised with Ceres (ECCV14 §3.5; no g2o).
// Vertex i holds T_world_kf_i; an edge (i, j) measures S_ij = T_i⁻¹·T_j (maps j's coordinates to
// i's).
#pragma once

#include <map>
#include <string>
#include <vector>

#include "trailscope/depth_lsd/lie.h"
#include "trailscope/depth_lsd/options.h"

namespace trailscope::depth_lsd {

struct PoseGraphSummary {
  bool ran = false;
  bool converged = false;
  std::string reason;  // Ceres' message or why it did not run
  double initial_cost = 0, final_cost = 0;
  int iterations = 0;
};

class PoseGraph {
 public:
  explicit PoseGraph(const GraphOptions& options) : o_(options) {}

  void AddVertex(int id, const Sim3& T_world_kf, bool fixed);
  void SetFixed(int id, bool fixed);
  // Measurement S_ij with per-edge σ multiplier (1 = the options' σ).
  void AddEdge(int i, int j, const Sim3& S_ij, double sigma_scale = 1.0);
  PoseGraphSummary Optimize();

  bool HasVertex(int id) const { return v_.count(id) != 0; }
  Sim3 Pose(int id) const;
  void SetPose(int id, const Sim3& T);
  int num_edges() const { return static_cast<int>(e_.size()); }
  int num_vertices() const { return static_cast<int>(v_.size()); }

 private:
  struct Vertex {
    double q[4];  // x y z w (Eigen order)
    double t[3];
    double log_s;
    bool fixed;
  };
  struct Edge {
    int i, j;
    Sim3 S;
    double sigma_scale;
  };
  GraphOptions o_;
  std::map<int, Vertex> v_;
  std::vector<Edge> e_;
};

}  // namespace trailscope::depth_lsd
