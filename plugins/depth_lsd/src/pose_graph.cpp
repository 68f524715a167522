#include "trailscope/depth_lsd/pose_graph.h"

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <cmath>

namespace trailscope::depth_lsd {
namespace {

// Residual of the relative similarity: E = S_meas⁻¹ · (T_i⁻¹ · T_j) should be the identity.
// r = (t_E / σ_t, 2·vec(q_E) / σ_r, log s_E / σ_s) — a first-order Sim(3) log near the identity.
struct Sim3EdgeCost {
  Sim3EdgeCost(const Sim3& meas, double st, double sr, double ss)
      : q_inv(meas.quaternion().conjugate()),
        t(meas.translation()),
        s(meas.scale()),
        st(st),
        sr(sr),
        ss(ss) {}

  template <typename T>
  bool operator()(const T* qi, const T* ti, const T* lsi, const T* qj, const T* tj, const T* lsj,
                  T* r) const {
    using Q = Eigen::Quaternion<T>;
    using V = Eigen::Matrix<T, 3, 1>;
    const Eigen::Map<const Q> Qi(qi), Qj(qj);
    const Eigen::Map<const V> Ti(ti), Tj(tj);
    const T si = ceres::exp(lsi[0]);
    // Predicted S_ij: rotation Qi⁻¹Qj, translation Qi⁻¹(tj − ti)/si, scale sj/si.
    const Q Qij = Qi.conjugate() * Qj;
    const V tij = (Qi.conjugate() * (Tj - Ti)) / si;
    const T log_sij = lsj[0] - lsi[0];
    // E = S_meas⁻¹·S_pred: rotation q_inv·Qij, translation (q_inv·(tij − t))/s, log scale.
    const Q qm = q_inv.cast<T>();
    const Q Qe = qm * Qij;
    const V te = (qm * (tij - t.cast<T>())) / T(s);
    const T lse = log_sij - T(std::log(s));
    r[0] = te.x() / T(st), r[1] = te.y() / T(st), r[2] = te.z() / T(st);
    // Sign-fix the quaternion so the residual is continuous.
    const T sign = Qe.w() < T(0) ? T(-2) : T(2);
    r[3] = sign * Qe.x() / T(sr), r[4] = sign * Qe.y() / T(sr), r[5] = sign * Qe.z() / T(sr);
    r[6] = lse / T(ss);
    return true;
  }

  Eigen::Quaterniond q_inv;
  Eigen::Vector3d t;
  double s, st, sr, ss;
};

}  // namespace

void PoseGraph::AddVertex(int id, const Sim3& T, bool fixed) {
  Vertex v;
  const Eigen::Quaterniond& q = T.quaternion();
  v.q[0] = q.x(), v.q[1] = q.y(), v.q[2] = q.z(), v.q[3] = q.w();
  for (int k = 0; k < 3; ++k) v.t[k] = T.translation()(k);
  v.log_s = std::log(T.scale());
  v.fixed = fixed;
  v_[id] = v;
}

void PoseGraph::SetFixed(int id, bool fixed) {
  auto it = v_.find(id);
  if (it != v_.end()) it->second.fixed = fixed;
}

void PoseGraph::SetPose(int id, const Sim3& T) {
  auto it = v_.find(id);
  if (it == v_.end()) return;
  const bool fixed = it->second.fixed;
  AddVertex(id, T, fixed);
}

void PoseGraph::AddEdge(int i, int j, const Sim3& S_ij, double sigma_scale) {
  e_.push_back({i, j, S_ij, sigma_scale});
}

Sim3 PoseGraph::Pose(int id) const {
  const Vertex& v = v_.at(id);
  return Sim3(Eigen::Quaterniond(v.q[3], v.q[0], v.q[1], v.q[2]), Vec3(v.t[0], v.t[1], v.t[2]),
              std::exp(v.log_s));
}

PoseGraphSummary PoseGraph::Optimize() {
  PoseGraphSummary sum;
  if (e_.empty()) {
    sum.reason = "no edges";
    return sum;
  }
  ceres::Problem::Options po;
  po.manifold_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem problem(po);
  for (const Edge& e : e_) {
    Vertex& a = v_.at(e.i);
    Vertex& b = v_.at(e.j);
    auto* cost = new ceres::AutoDiffCostFunction<Sim3EdgeCost, 7, 4, 3, 1, 4, 3, 1>(
        new Sim3EdgeCost(e.S, o_.translation_sigma * e.sigma_scale,
                         o_.rotation_sigma * e.sigma_scale, o_.log_scale_sigma * e.sigma_scale));
    problem.AddResidualBlock(cost, nullptr, a.q, a.t, &a.log_s, b.q, b.t, &b.log_s);
  }
  int free_vertices = 0;
  for (auto& [id, v] : v_) {
    if (!problem.HasParameterBlock(v.q)) continue;
    problem.SetManifold(v.q, new ceres::EigenQuaternionManifold);
    if (v.fixed) {
      problem.SetParameterBlockConstant(v.q);
      problem.SetParameterBlockConstant(v.t);
      problem.SetParameterBlockConstant(&v.log_s);
    } else {
      ++free_vertices;
    }
  }
  if (free_vertices == 0) {
    sum.reason = "all vertices fixed";
    return sum;
  }
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  so.max_num_iterations = o_.max_iterations;
  so.num_threads = 1;  // deterministic (conventions.md: replay pins library threads)
  so.logging_type = ceres::SILENT;
  ceres::Solver::Summary s;
  ceres::Solve(so, &problem, &s);
  sum.ran = true;
  sum.converged = s.termination_type == ceres::CONVERGENCE;
  sum.reason = s.message;
  sum.initial_cost = s.initial_cost;
  sum.final_cost = s.final_cost;
  sum.iterations = static_cast<int>(s.iterations.size());
  return sum;
}

}  // namespace trailscope::depth_lsd
