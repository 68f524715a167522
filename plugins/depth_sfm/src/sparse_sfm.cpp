#include "trailscope/depth_sfm/sparse_sfm.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <exception>
#include <limits>
#include <map>
#include <mutex>
#include <optional>
#include <random>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <utility>

#include "trailscope/depth_sfm/absolute_pose.h"
#include "trailscope/depth_sfm/bundle_adjustment.h"
#include "trailscope/depth_sfm/feature_tracker.h"
#include "trailscope/depth_sfm/relative_pose.h"
#include "trailscope/depth_sfm/triangulation.h"

namespace trailscope::depth_sfm {

namespace {

using Clock = std::chrono::steady_clock;
double MsSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

double Median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

Eigen::Vector2d ToEigen(const cv::Point2f& p) { return Eigen::Vector2d(p.x, p.y); }

// A feature followed by KLT. Observations are kept only at keyframes (kf_obs), the frames bundle
// adjustment and triangulation use.
struct Track {
  int64_t id = 0;
  cv::Point2f px;      // position in the latest frame
  cv::Point2f ref_px;  // position in the initialisation reference frame
  int64_t point = -1;  // attached map point, -1 if none yet
  std::vector<std::pair<int64_t, Eigen::Vector2d>> kf_obs;  // (keyframe id, pixel)
  int outlier_frames = 0;    // consecutive frames as an absolute-pose outlier
  bool pose_inlier = false;  // inlier of the current frame's pose
};

struct MapPoint {
  Eigen::Vector3d X = Eigen::Vector3d::Zero();
  std::map<int64_t, Eigen::Vector2d> obs;  // keyframe id -> pixel
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  bool has_cov = false;
  int64_t track = -1;  // live track following it, -1 if none
};

struct Keyframe {
  int64_t id = 0;
  int seq = 0;
  int64_t t_ns = 0;
  Eigen::Quaterniond q_cw = Eigen::Quaterniond::Identity();  // camera-from-world
  Eigen::Vector3d t_cw = Eigen::Vector3d::Zero();
  cv::Mat grey;       // released once final
  int revision = -1;  // last emitted revision, -1 = never emitted
  bool final = false;
  // What was last emitted, to decide whether BA changed the keyframe enough for a new revision.
  std::map<int64_t, double> emitted_idepth;
  Eigen::Quaterniond emitted_q = Eigen::Quaterniond::Identity();
  Eigen::Vector3d emitted_t = Eigen::Vector3d::Zero();

  Eigen::Isometry3d T_cam_world() const {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = q_cw.toRotationMatrix();
    T.translation() = t_cw;
    return T;
  }
};

Sim3 ToSim3(const Eigen::Isometry3d& T_world_cam) {
  return Sim3(Eigen::Quaterniond(T_world_cam.linear()).normalized(), T_world_cam.translation(),
              1.0);
}

}  // namespace

struct SparseSfm::State {
  State(const SfmOptions& o, const PinholeCamera& k, uint64_t seed)
      : opt(o), K(k), tracker(o.features), rng(seed) {}

  SfmOptions opt;
  PinholeCamera K;
  FeatureTracker tracker;
  std::mt19937_64 rng;  // every random choice (RANSAC seeds) comes from here

  Pyramid prev_pyr;
  bool has_prev = false;
  std::vector<Track> tracks;
  int64_t next_track_id = 0;

  // Initialisation reference.
  cv::Mat ref_grey;
  int ref_seq = 0;
  int64_t ref_t_ns = 0;
  int ref_frames = 0;

  // Map.
  bool mapped = false;
  int map_id = -1;
  std::map<int64_t, Keyframe> keyframes;  // of the current map, by id (ordered: deterministic)
  std::map<int64_t, MapPoint> points;
  int64_t next_kf_id = 0;
  int64_t next_point_id = 0;
  Eigen::Isometry3d T_cw_last = Eigen::Isometry3d::Identity();  // last good camera-from-world
  Eigen::Isometry3d velocity = Eigen::Isometry3d::Identity();   // T_cw(k) * T_cw(k-1)^-1
  int lost_count = 0;
  int frames_since_kf = 0;
  int tracked_at_last_kf = 0;

  // Where the next map starts (after a loss): last good pose and the old map's median depth.
  bool has_anchor = false;
  Eigen::Isometry3d anchor_T_world_cam = Eigen::Isometry3d::Identity();
  double anchor_scale = 1.0;

  // The mapping thread (null inline) and what the tracking side keeps of it.
  SparseSfm::Mapper* mapper = nullptr;
  int T_cw_last_seq = -1;  // frame whose pose T_cw_last is
  MappingCounts counts;
  std::vector<KeyframeSnapshot> pending;  // taken back by StopMappingThread, not yet returned
  bool MappingBusy() const;
  void SubmitMapping(int kf_seq);
  void TakeMapping(bool wait, std::vector<KeyframeSnapshot>* out, StageTimings* timings);

  // ---------------------------------------------------------------------------------------------
  void StartReference(const cv::Mat& image, int seq, int64_t t_ns) {
    tracks.clear();
    ref_grey = image;
    ref_seq = seq;
    ref_t_ns = t_ns;
    ref_frames = 0;
    for (const cv::Point2f& p : tracker.Detect(image, {})) {
      Track t;
      t.id = next_track_id++;
      t.px = t.ref_px = p;
      tracks.push_back(std::move(t));
    }
  }

  void DropTrackLink(const Track& t) {
    if (t.point < 0) return;
    auto it = points.find(t.point);
    if (it != points.end() && it->second.track == t.id) it->second.track = -1;
  }

  // KLT from the previous pyramid; dead tracks are removed.
  void TrackFeatures(const Pyramid& pyr) {
    std::vector<cv::Point2f> prev, predicted, next;
    prev.reserve(tracks.size());
    for (const Track& t : tracks) prev.push_back(t.px);
    if (mapped && opt.tracking.constant_velocity_prediction) {
      const Eigen::Isometry3d T_cw_pred = velocity * T_cw_last;
      const Eigen::Matrix3d R_rel = velocity.linear();  // rotation-only guess for unmapped tracks
      predicted.reserve(tracks.size());
      for (const Track& t : tracks) {
        Eigen::Vector2d guess = ToEigen(t.px);
        auto it = t.point >= 0 ? points.find(t.point) : points.end();
        if (it != points.end()) {
          const Eigen::Vector3d Xc = T_cw_pred * it->second.X;
          if (Xc.z() > 1e-9) guess = K.Project(Xc);
        } else {
          const Eigen::Vector3d b = R_rel * K.Bearing(t.px.x, t.px.y);
          if (b.z() > 1e-9) guess = K.Project(b);
        }
        if (!(guess.x() >= 0 && guess.y() >= 0 && guess.x() < K.width && guess.y() < K.height))
          guess = ToEigen(t.px);
        predicted.emplace_back(static_cast<float>(guess.x()), static_cast<float>(guess.y()));
      }
    }
    std::vector<unsigned char> ok;
    tracker.Track(prev_pyr, pyr, prev, predicted, &next, &ok);
    std::vector<Track> alive;
    alive.reserve(tracks.size());
    for (size_t i = 0; i < tracks.size(); ++i) {
      if (!ok[i]) {
        DropTrackLink(tracks[i]);
        continue;
      }
      tracks[i].px = next[i];
      alive.push_back(std::move(tracks[i]));
    }
    tracks = std::move(alive);
  }

  // ---------------------------------------------------------------------------------------------
  // Inverse depth and variance of every point a keyframe sees, at its (rounded) feature pixel.
  struct PixelDepth {
    int64_t point;
    int u, v;
    double idepth, variance;
  };
  std::vector<PixelDepth> KeyframeDepths(const Keyframe& kf) const {
    std::vector<PixelDepth> out;
    for (const auto& [pid, p] : points) {
      auto o = p.obs.find(kf.id);
      if (o == p.obs.end() || !p.has_cov) continue;
      const Eigen::Vector3d Xc = kf.q_cw * p.X + kf.t_cw;
      if (Xc.z() <= opt.triangulation.min_depth) continue;
      const int u = static_cast<int>(std::lround(o->second.x()));
      const int v = static_cast<int>(std::lround(o->second.y()));
      if (u < 0 || v < 0 || u >= K.width || v >= K.height) continue;
      out.push_back({pid, u, v, 1.0 / Xc.z(), InverseDepthVariance(p.cov, kf.q_cw, kf.t_cw, p.X)});
    }
    return out;
  }

  // The images are built only for a revision that is emitted: fresh image-sized buffers are the
  // expensive part of a snapshot.
  KeyframeSnapshot snapshot(const Keyframe& kf, bool final,
                            const std::vector<PixelDepth>& depths) const {
    KeyframeSnapshot s;
    s.id = kf.id;
    s.seq = kf.seq;
    s.t_ns = kf.t_ns;
    s.map_id = map_id;
    s.final = final;
    s.T_world_cam = ToSim3(kf.T_cam_world().inverse());
    s.density = DepthDensity::kSparse;
    // Filled with std::fill_n: OpenCV's fill with a non-zero scalar (cv::Mat(..., cv::Scalar))
    // copies it 48 bytes at a time and took most of a snapshot's time.
    const float nan = std::numeric_limits<float>::quiet_NaN();
    s.inverse_depth.create(K.height, K.width, CV_32F);
    s.variance.create(K.height, K.width, CV_32F);
    std::fill_n(s.inverse_depth.ptr<float>(), s.inverse_depth.total(), nan);
    std::fill_n(s.variance.ptr<float>(), s.variance.total(), nan);
    s.grey = kf.grey.clone();
    for (const PixelDepth& d : depths) {
      float& cell_var = s.variance.at<float>(d.v, d.u);
      if (!std::isnan(cell_var) && cell_var <= d.variance) continue;  // one pixel: keep the best
      if (std::isnan(cell_var)) ++s.points;
      cell_var = static_cast<float>(d.variance);
      s.inverse_depth.at<float>(d.v, d.u) = static_cast<float>(d.idepth);
    }
    return s;
  }

  // Emits kf if it is new, final, or changed: its pose, or more than
  // BundleOptions::revision_min_changed_fraction of its points (moved beyond
  // revision_min_relative_change, added or removed).
  void MaybeEmit(Keyframe& kf, bool final, std::vector<KeyframeSnapshot>* out) {
    if (kf.final) return;
    const std::vector<PixelDepth> depths = KeyframeDepths(kf);
    std::map<int64_t, double> idepth;
    for (const PixelDepth& d : depths) idepth[d.point] = d.idepth;
    bool changed = kf.revision < 0 || final;
    if (!changed) {
      std::vector<double> values;
      for (const auto& [pid, d] : idepth) values.push_back(d);
      const double scale = std::max(Median(values), 1e-12);
      const double tol = opt.bundle.revision_min_relative_change;
      // Points that moved by more than tol, appeared or disappeared since the last revision.
      size_t differ = 0;
      for (const auto& [pid, d] : idepth) {
        auto e = kf.emitted_idepth.find(pid);
        differ += e == kf.emitted_idepth.end() || std::abs(e->second - d) > tol * scale;
      }
      for (const auto& [pid, d] : kf.emitted_idepth) differ += idepth.count(pid) == 0;
      const size_t n = std::max(idepth.size(), kf.emitted_idepth.size());
      if (differ > opt.bundle.revision_min_changed_fraction * n) changed = true;
      // Pose change: rotation angle (rad) or camera-centre shift relative to the median depth.
      const double angle = kf.emitted_q.angularDistance(kf.q_cw);
      const Eigen::Vector3d c_old = -(kf.emitted_q.conjugate() * kf.emitted_t);
      const Eigen::Vector3d c_new = -(kf.q_cw.conjugate() * kf.t_cw);
      if (angle > tol || (c_old - c_new).norm() * scale > tol) changed = true;
    }
    if (!changed) return;
    KeyframeSnapshot s = snapshot(kf, final, depths);
    s.revision = ++kf.revision;
    kf.emitted_idepth = std::move(idepth);
    kf.emitted_q = kf.q_cw;
    kf.emitted_t = kf.t_cw;
    if (final) {
      kf.final = true;
      kf.grey.release();
    }
    out->push_back(std::move(s));
  }

  // Median depth of the points a keyframe sees (the map's scale at that keyframe).
  double MedianDepth(const Keyframe& kf) const {
    std::vector<double> z;
    for (const auto& [pid, p] : points)
      if (p.obs.count(kf.id)) {
        const double d = (kf.q_cw * p.X + kf.t_cw).z();
        if (d > 0) z.push_back(d);
      }
    return z.empty() ? 1.0 : Median(z);
  }

  // Closes the map: every keyframe not yet final is emitted final; the next map will start at the
  // last good pose.
  void ResetMap(std::vector<KeyframeSnapshot>* out) {
    if (!keyframes.empty()) {
      anchor_scale = MedianDepth(keyframes.rbegin()->second);
      anchor_T_world_cam = T_cw_last.inverse();
      has_anchor = true;
    }
    for (auto& [id, kf] : keyframes) MaybeEmit(kf, /*final=*/true, out);
    keyframes.clear();
    points.clear();
    for (Track& t : tracks) t.point = -1;
    mapped = false;
    lost_count = 0;
    velocity = Eigen::Isometry3d::Identity();
  }

  // ---------------------------------------------------------------------------------------------
  // Local BA of the newest keyframes, culling, revisions and finalisation.
  void LocalBundleAdjustment(std::vector<KeyframeSnapshot>* out, double* ba_ms,
                             double* snapshot_ms) {
    std::vector<int64_t> window;
    for (auto it = keyframes.rbegin(); it != keyframes.rend(); ++it) {
      if (static_cast<int>(window.size()) >= opt.bundle.window_keyframes) break;
      window.push_back(it->first);
    }
    const int64_t window_start = window.empty() ? 0 : window.back();
    BaProblem problem;
    std::map<int64_t, int> cam_index;
    std::vector<int64_t> cam_ids, point_ids;
    auto add_camera = [&](int64_t id, bool fixed) {
      auto it = cam_index.find(id);
      if (it != cam_index.end()) return it->second;
      const Keyframe& kf = keyframes.at(id);
      BaCamera c;
      c.q_cam_world = kf.q_cw;
      c.t_cam_world = kf.t_cw;
      c.fixed = fixed;
      problem.cameras.push_back(c);
      cam_ids.push_back(id);
      return cam_index[id] = static_cast<int>(problem.cameras.size()) - 1;
    };
    for (auto it = window.rbegin(); it != window.rend(); ++it) add_camera(*it, false);
    for (const auto& [pid, p] : points) {
      if (p.obs.empty() || p.obs.rbegin()->first < window_start) continue;  // not seen by window
      const int pi = static_cast<int>(problem.points.size());
      problem.points.push_back({p.X});
      point_ids.push_back(pid);
      for (const auto& [kid, px] : p.obs) {
        if (!keyframes.count(kid)) continue;
        const int ci = add_camera(kid, /*fixed=*/kid < window_start);
        problem.observations.push_back({ci, pi, px});
      }
    }
    bool any_fixed = false;
    for (const BaCamera& c : problem.cameras) any_fixed |= c.fixed;
    // Gauge: without keyframes outside the window, hold the oldest one (the map's first).
    if (!any_fixed && !problem.cameras.empty()) problem.cameras[0].fixed = true;
    const auto t0 = Clock::now();
    const BundleSummary summary = BundleAdjust(&problem, K, opt.bundle);
    *ba_ms += MsSince(t0);
    if (summary.ok) {
      for (size_t c = 0; c < cam_ids.size(); ++c) {
        Keyframe& kf = keyframes.at(cam_ids[c]);
        kf.q_cw = problem.cameras[c].q_cam_world;
        kf.t_cw = problem.cameras[c].t_cam_world;
      }
      for (size_t i = 0; i < point_ids.size(); ++i) {
        MapPoint& p = points.at(point_ids[i]);
        p.X = problem.points[i].X_world;
        p.cov = summary.point_covariance[i];
        p.has_cov = summary.covariance_valid[i] != 0;
      }
      // Culling: observations with a large error after BA (outliers, or behind the camera).
      for (size_t i = 0; i < problem.observations.size(); ++i) {
        if (summary.residual_px[i] <= opt.bundle.outlier_threshold_px) continue;
        const BaObservation& o = problem.observations[i];
        points.at(point_ids[o.point]).obs.erase(cam_ids[o.camera]);
      }
    }
    CullPoints();
    const Keyframe& newest = keyframes.rbegin()->second;
    T_cw_last = newest.T_cam_world();
    // Revisions of the window, final revisions of keyframes that just left it.
    const auto t1 = Clock::now();
    for (auto& [id, kf] : keyframes) {
      if (kf.final) continue;
      MaybeEmit(kf, /*final=*/id < window_start, out);
    }
    *snapshot_ms += MsSince(t1);
    RetirePoints();
  }

  // Points seen by too few keyframes are erased; the tracks following them are dropped.
  void CullPoints() {
    std::vector<int64_t> erase;
    for (const auto& [pid, p] : points)
      if (static_cast<int>(p.obs.size()) < opt.map.min_observations) erase.push_back(pid);
    if (erase.empty()) return;
    for (int64_t pid : erase) points.erase(pid);
    std::vector<Track> keep;
    keep.reserve(tracks.size());
    for (Track& t : tracks) {
      if (t.point >= 0 && !points.count(t.point)) continue;
      keep.push_back(std::move(t));
    }
    tracks = std::move(keep);
  }

  // Points only final keyframes see and no track follows can never change again: forget them.
  void RetirePoints() {
    for (auto it = points.begin(); it != points.end();) {
      bool live = it->second.track >= 0;
      for (const auto& [kid, px] : it->second.obs) {
        auto k = keyframes.find(kid);
        if (k != keyframes.end() && !k->second.final) live = true;
      }
      it = live ? std::next(it) : points.erase(it);
    }
  }

  // ---------------------------------------------------------------------------------------------
  void MakeKeyframe(const cv::Mat& image, int seq, int64_t t_ns, const Eigen::Isometry3d& T_cw,
                    FrameResult* res, double* mapping_ms, double* ba_ms) {
    const auto t0 = Clock::now();
    Keyframe kf;
    kf.id = next_kf_id++;
    kf.seq = seq;
    kf.t_ns = t_ns;
    kf.q_cw = Eigen::Quaterniond(T_cw.linear()).normalized();
    kf.t_cw = T_cw.translation();
    kf.grey = image;
    const int64_t kid = kf.id;
    keyframes.emplace(kid, std::move(kf));
    res->is_new_keyframe = true;
    res->keyframe_id = kid;

    std::vector<Track> keep;
    keep.reserve(tracks.size());
    for (Track& t : tracks) {
      const Eigen::Vector2d px = ToEigen(t.px);
      t.kf_obs.emplace_back(kid, px);
      if (t.point >= 0) {
        if (t.pose_inlier) points.at(t.point).obs[kid] = px;
        keep.push_back(std::move(t));
        continue;
      }
      if (t.kf_obs.size() < 2) {
        keep.push_back(std::move(t));
        continue;
      }
      std::vector<TriangulationView> views;
      for (const auto& [k, p] : t.kf_obs) {
        auto it = keyframes.find(k);
        if (it != keyframes.end()) views.push_back({it->second.T_cam_world(), p});
      }
      const TriangulationResult tr = Triangulate(views, K, opt.triangulation);
      if (tr.status == TriangulationStatus::kLowParallax) {  // wait for more baseline
        keep.push_back(std::move(t));
        continue;
      }
      if (!tr.ok()) continue;  // behind a camera or inconsistent: a bad track
      MapPoint p;
      p.X = tr.X_world;
      for (const auto& [k, pxk] : t.kf_obs)
        if (keyframes.count(k)) p.obs[k] = pxk;
      p.track = t.id;
      t.point = next_point_id++;
      points.emplace(t.point, std::move(p));
      keep.push_back(std::move(t));
    }
    tracks = std::move(keep);
    AddNewTracks(image, kid);
    if (mapper) SubmitMapping(seq);  // bundle adjustment, culling, snapshots on the thread
    *mapping_ms += MsSince(t0);
    if (!mapper) LocalBundleAdjustment(&res->keyframes, ba_ms, &res->timings.snapshot_ms);
    tracked_at_last_kf = 0;
    for (const Track& t : tracks) tracked_at_last_kf += t.point >= 0;
    frames_since_kf = 0;
  }

  void AddNewTracks(const cv::Mat& image, int64_t kid) {
    std::vector<cv::Point2f> existing;
    existing.reserve(tracks.size());
    for (const Track& t : tracks) existing.push_back(t.px);
    for (const cv::Point2f& p : tracker.Detect(image, existing)) {
      Track t;
      t.id = next_track_id++;
      t.px = t.ref_px = p;
      t.kf_obs.emplace_back(kid, ToEigen(p));
      tracks.push_back(std::move(t));
    }
  }

  // ---------------------------------------------------------------------------------------------
  void initialize(const cv::Mat& image, int seq, int64_t t_ns, FrameResult* res) {
    ++ref_frames;
    std::ostringstream why;
    res->state = TrackingState::kInitializing;
    if (static_cast<int>(tracks.size()) < opt.init.min_tracks) {
      why << "initialising: " << tracks.size() << " tracks from the reference < "
          << opt.init.min_tracks << ", new reference";
      res->reason = why.str();
      StartReference(image, seq, t_ns);
      return;
    }
    std::vector<Eigen::Vector2d> a, b;
    std::vector<double> flow;
    for (const Track& t : tracks) {
      a.push_back(ToEigen(t.ref_px));
      b.push_back(ToEigen(t.px));
      flow.push_back((a.back() - b.back()).norm());
    }
    const double med_flow = Median(flow);
    if (med_flow < opt.init.min_median_flow_px) {
      why << "initialising: median flow " << med_flow << " px < " << opt.init.min_median_flow_px;
    } else {
      const auto t0 = Clock::now();
      const TwoViewResult tv = InitializeTwoView(a, b, K, opt.init, opt.triangulation, rng());
      if (tv.ok) {
        CreateMap(image, seq, t_ns, tv, res);
        res->timings.init_ms = MsSince(t0) - res->timings.ba_ms;
        return;
      }
      res->timings.init_ms = MsSince(t0);
      why << "initialising: " << tv.reason;
    }
    if (ref_frames >= opt.init.max_frames) {
      why << "; no initialisation after " << ref_frames << " frames, new reference";
      StartReference(image, seq, t_ns);
    }
    res->reason = why.str();
  }

  void CreateMap(const cv::Mat& image, int seq, int64_t t_ns, const TwoViewResult& tv,
                 FrameResult* res) {
    ++map_id;
    mapped = true;
    const Eigen::Isometry3d T_world_ref =
        has_anchor ? anchor_T_world_cam : Eigen::Isometry3d::Identity();
    const double s = has_anchor ? anchor_scale : 1.0;
    Eigen::Isometry3d T_ref_cur = tv.T_ref_cur;
    T_ref_cur.translation() *= s;
    const Eigen::Isometry3d T_world_cur = T_world_ref * T_ref_cur;

    Keyframe ref;
    ref.id = next_kf_id++;
    ref.seq = ref_seq;
    ref.t_ns = ref_t_ns;
    const Eigen::Isometry3d T_cw_ref = T_world_ref.inverse();
    ref.q_cw = Eigen::Quaterniond(T_cw_ref.linear()).normalized();
    ref.t_cw = T_cw_ref.translation();
    ref.grey = ref_grey;
    Keyframe cur;
    cur.id = next_kf_id++;
    cur.seq = seq;
    cur.t_ns = t_ns;
    const Eigen::Isometry3d T_cw_cur = T_world_cur.inverse();
    cur.q_cw = Eigen::Quaterniond(T_cw_cur.linear()).normalized();
    cur.t_cw = T_cw_cur.translation();
    cur.grey = image;
    const int64_t rid = ref.id, cid = cur.id;
    keyframes.emplace(rid, std::move(ref));
    keyframes.emplace(cid, std::move(cur));

    std::vector<int> point_of(tracks.size(), -1);
    for (size_t k = 0; k < tv.point_index.size(); ++k)
      point_of[tv.point_index[k]] = static_cast<int>(k);
    std::vector<Track> keep;
    for (size_t i = 0; i < tracks.size(); ++i) {
      if (point_of[i] < 0) continue;  // RANSAC outlier or failed triangulation: not trusted
      Track t = std::move(tracks[i]);
      MapPoint p;
      p.X = T_world_ref * (s * tv.points_ref[point_of[i]]);
      p.obs[rid] = ToEigen(t.ref_px);
      p.obs[cid] = ToEigen(t.px);
      p.track = t.id;
      t.kf_obs = {{rid, ToEigen(t.ref_px)}, {cid, ToEigen(t.px)}};
      t.point = next_point_id++;
      t.pose_inlier = true;
      points.emplace(t.point, std::move(p));
      keep.push_back(std::move(t));
    }
    tracks = std::move(keep);
    const auto t0 = Clock::now();
    AddNewTracks(image, cid);
    if (mapper) SubmitMapping(seq);  // the two keyframes' first bundle adjustment on the thread
    res->timings.mapping_ms += MsSince(t0);
    T_cw_last = T_cw_cur;
    T_cw_last_seq = seq;
    velocity = Eigen::Isometry3d::Identity();
    if (!mapper)
      LocalBundleAdjustment(&res->keyframes, &res->timings.ba_ms, &res->timings.snapshot_ms);
    tracked_at_last_kf = 0;
    for (const Track& t : tracks) tracked_at_last_kf += t.point >= 0;
    frames_since_kf = 0;
    lost_count = 0;
    res->state = TrackingState::kOk;
    res->is_new_keyframe = true;
    res->keyframe_id = cid;
    res->pose_valid = true;
    std::ostringstream why;
    why << "initialised map " << map_id << ": " << points.size() << " points, median parallax "
        << tv.median_parallax_deg << " deg";
    res->reason = why.str();
  }

  // ---------------------------------------------------------------------------------------------
  void TrackPose(const cv::Mat& image, int seq, int64_t t_ns, FrameResult* res) {
    std::vector<Eigen::Vector2d> px;
    std::vector<Eigen::Vector3d> X;
    std::vector<size_t> index;
    for (size_t i = 0; i < tracks.size(); ++i) {
      tracks[i].pose_inlier = false;
      if (tracks[i].point < 0) continue;
      px.push_back(ToEigen(tracks[i].px));
      X.push_back(points.at(tracks[i].point).X);
      index.push_back(i);
    }
    auto t0 = Clock::now();
    const AbsolutePoseResult ap = EstimateAbsolutePose(px, X, K, opt.tracking, rng());
    res->timings.pose_ms = MsSince(t0);
    res->pose_inliers = ap.num_inliers;
    if (!ap.ok) {
      ++lost_count;
      res->state = TrackingState::kLost;
      std::ostringstream why;
      why << "lost: " << ap.reason;
      const bool nothing_left = static_cast<int>(tracks.size()) < opt.init.min_tracks;
      if (lost_count >= opt.map.reinit_after_lost_frames || nothing_left) {
        why << "; map " << map_id << " closed, re-initialising";
        TakeMapping(/*wait=*/true, &res->keyframes, &res->timings);  // the map to close
        ResetMap(&res->keyframes);
        StartReference(image, seq, t_ns);
      }
      res->reason = why.str();
      return;
    }
    lost_count = 0;
    for (size_t k = 0; k < index.size(); ++k) {
      Track& t = tracks[index[k]];
      t.pose_inlier = ap.inlier[k] != 0;
      t.outlier_frames = t.pose_inlier ? 0 : t.outlier_frames + 1;
    }
    // Tracks that keep disagreeing with the pose are drifting or on moving things: detach.
    std::vector<Track> keep;
    keep.reserve(tracks.size());
    for (Track& t : tracks) {
      if (t.point >= 0 && t.outlier_frames >= opt.tracking.max_outlier_frames) {
        DropTrackLink(t);
        continue;
      }
      keep.push_back(std::move(t));
    }
    tracks = std::move(keep);
    const Eigen::Isometry3d T_cw = ap.T_world_cam.inverse();
    velocity = T_cw * T_cw_last.inverse();
    T_cw_last = T_cw;
    T_cw_last_seq = seq;
    res->state = TrackingState::kOk;
    res->pose_valid = true;
    res->reason = "ok";

    // Keyframe decision.
    ++frames_since_kf;
    int tracked = 0;
    for (const Track& t : tracks) tracked += t.point >= 0 && t.pose_inlier;
    const Keyframe& last = keyframes.rbegin()->second;
    const Eigen::Matrix3d R_wk = last.q_cw.conjugate().toRotationMatrix();
    const Eigen::Matrix3d R_wc = ap.T_world_cam.linear();
    std::vector<double> parallax;
    for (const Track& t : tracks) {
      if (t.kf_obs.empty() || t.kf_obs.back().first != last.id) continue;
      const Eigen::Vector2d& pk = t.kf_obs.back().second;
      parallax.push_back(
          RayAngleDeg(R_wk * K.Bearing(pk.x(), pk.y()), R_wc * K.Bearing(t.px.x, t.px.y)));
    }
    const double med_parallax = Median(parallax);
    const KeyframeOptions& ko = opt.keyframes;
    const char* why_kf = nullptr;
    if (frames_since_kf >= ko.min_frames_between) {
      if (med_parallax >= ko.min_parallax_deg)
        why_kf = "parallax";
      else if (tracked < ko.min_tracked_ratio * tracked_at_last_kf ||
               tracked < ko.min_tracked_points)
        why_kf = "track loss";
      else if (ko.max_frames_between > 0 && frames_since_kf >= ko.max_frames_between)
        why_kf = "interval";
    }
    if (why_kf && MappingBusy()) {
      ++counts.deferred;  // asked again at the next frame
      res->reason = std::string("ok, keyframe (") + why_kf + ") waits for the mapping thread";
    } else if (why_kf) {
      MakeKeyframe(image, seq, t_ns, T_cw, res, &res->timings.mapping_ms, &res->timings.ba_ms);
      res->reason = std::string("ok, keyframe (") + why_kf + ")";
    }
  }
};

// -----------------------------------------------------------------------------------------------
// The mapping thread: a keyframe's local bundle adjustment, culling, revisions and retirement on a
// copy of the map (State::LocalBundleAdjustment on a State of its own, without tracks), so
// tracking goes on against the map it has meanwhile. The copy costs far less than the bundle
// adjustment and the snapshots (docs/notes/2026-12-22-realtime-sfm.md).
struct SparseSfm::Mapper {
  struct Job {
    std::map<int64_t, Keyframe> keyframes;
    std::map<int64_t, MapPoint> points;
    int map_id = 0;
    int kf_seq = 0;  // the frame that made the newest keyframe
  };
  struct Result {
    std::map<int64_t, Keyframe> keyframes;
    std::map<int64_t, MapPoint> points;
    std::vector<KeyframeSnapshot> snapshots;
    double ba_ms = 0, snapshot_ms = 0;
    int kf_seq = 0;
    std::exception_ptr error;
  };

  Mapper(const SfmOptions& o, const PinholeCamera& k, std::function<void()> before)
      : work(o, k, 0), before_job(std::move(before)) {
    thread = std::thread([this] { Loop(); });
  }
  ~Mapper() {
    {
      std::lock_guard<std::mutex> lock(m);
      stop = true;
    }
    cv.notify_all();
    thread.join();
  }

  void Loop() {
    std::unique_lock<std::mutex> lock(m);
    for (;;) {
      cv.wait(lock, [&] { return stop || job.has_value(); });
      if (!job) return;  // stopped with nothing left to do
      Job j = std::move(*job);
      job.reset();
      lock.unlock();
      Result r = Run(std::move(j));
      lock.lock();
      result = std::move(r);
      cv.notify_all();
    }
  }

  Result Run(Job j) {
    if (before_job) before_job();
    Result r;
    r.kf_seq = j.kf_seq;
    try {
      work.keyframes = std::move(j.keyframes);
      work.points = std::move(j.points);
      work.map_id = j.map_id;
      work.tracks.clear();  // tracking's; CullPoints only drops points here
      work.LocalBundleAdjustment(&r.snapshots, &r.ba_ms, &r.snapshot_ms);
      r.keyframes = std::move(work.keyframes);
      r.points = std::move(work.points);
    } catch (...) {
      r.error = std::current_exception();
    }
    return r;
  }

  State work;  // the thread's: only keyframes, points and map_id are used
  std::function<void()> before_job;
  std::mutex m;
  std::condition_variable cv;
  bool stop = false;
  std::optional<Job> job;        // handed over, not started
  std::optional<Result> result;  // done, not taken back
  bool in_flight = false;        // from SubmitMapping until TakeMapping (tracking side only)
  std::thread thread;
};

bool SparseSfm::State::MappingBusy() const { return mapper && mapper->in_flight; }

void SparseSfm::State::SubmitMapping(int kf_seq) {
  Mapper::Job j;
  j.keyframes = keyframes;  // the grey images are shared, never written
  j.points = points;
  j.map_id = map_id;
  j.kf_seq = kf_seq;
  {
    std::lock_guard<std::mutex> lock(mapper->m);
    mapper->job = std::move(j);
  }
  mapper->in_flight = true;
  mapper->cv.notify_all();
  ++counts.jobs;
}

// Takes the thread's map back: the adjusted keyframes and points replace tracking's copy; tracks
// whose point was culled are dropped, as inline. If no frame has been posed since the keyframe,
// the last pose becomes the adjusted keyframe's, as inline; otherwise tracking keeps its own.
void SparseSfm::State::TakeMapping(bool wait, std::vector<KeyframeSnapshot>* out,
                                   StageTimings* timings) {
  if (!mapper || !mapper->in_flight) return;
  std::optional<Mapper::Result> r;
  {
    std::unique_lock<std::mutex> lock(mapper->m);
    if (wait) mapper->cv.wait(lock, [&] { return mapper->result.has_value(); });
    if (!mapper->result) return;
    r = std::move(mapper->result);
    mapper->result.reset();
  }
  mapper->in_flight = false;
  if (r->error) std::rethrow_exception(r->error);
  keyframes = std::move(r->keyframes);
  points = std::move(r->points);
  for (auto& [pid, p] : points) p.track = -1;  // relinked from the live tracks
  std::vector<Track> keep;
  keep.reserve(tracks.size());
  int dropped = 0;
  for (Track& t : tracks) {
    if (t.point >= 0) {
      auto it = points.find(t.point);
      if (it == points.end()) {
        ++dropped;
        continue;
      }
      it->second.track = t.id;
    }
    keep.push_back(std::move(t));
  }
  tracks = std::move(keep);
  counts.culled_tracks += dropped;
  tracked_at_last_kf = std::max(0, tracked_at_last_kf - dropped);
  if (T_cw_last_seq == r->kf_seq && !keyframes.empty())
    T_cw_last = keyframes.rbegin()->second.T_cam_world();
  for (KeyframeSnapshot& k : r->snapshots) out->push_back(std::move(k));
  timings->ba_ms += r->ba_ms;
  timings->snapshot_ms += r->snapshot_ms;
}

// -----------------------------------------------------------------------------------------------
SparseSfm::SparseSfm(const SfmOptions& options, const PinholeCamera& intrinsics, uint64_t seed) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("SparseSfm: " + error);
  if (!intrinsics.IsValid(&error)) throw std::invalid_argument("SparseSfm: camera: " + error);
  s_ = std::make_unique<State>(options, intrinsics, seed);
}
SparseSfm::~SparseSfm() = default;
SparseSfm::SparseSfm(SparseSfm&&) noexcept = default;
SparseSfm& SparseSfm::operator=(SparseSfm&&) noexcept = default;

FrameResult SparseSfm::Process(const cv::Mat& grey, int64_t t_ns, int seq) {
  State& s = *s_;
  if (grey.empty() || grey.type() != CV_8UC1)
    throw std::invalid_argument("SparseSfm::process: expected a non-empty CV_8UC1 image");
  if (grey.cols != s.K.width || grey.rows != s.K.height) {
    std::ostringstream msg;
    msg << "SparseSfm::process: image is " << grey.cols << "x" << grey.rows << ", intrinsics say "
        << s.K.width << "x" << s.K.height;
    throw std::invalid_argument(msg.str());
  }
  const auto t_start = Clock::now();
  FrameResult res;
  res.seq = seq;
  res.t_ns = t_ns;
  if (!s.pending.empty()) res.keyframes = std::move(s.pending), s.pending.clear();
  s.TakeMapping(/*wait=*/false, &res.keyframes, &res.timings);
  const cv::Mat image = grey.clone();  // keyframes keep it; the caller may reuse its buffer
  auto t0 = Clock::now();
  Pyramid pyr = s.tracker.BuildPyramid(image);
  res.timings.pyramid_ms = MsSince(t0);
  if (!s.has_prev) {
    s.StartReference(image, seq, t_ns);
    res.state = TrackingState::kInitializing;
    res.reason = "initialising: first frame is the reference";
  } else {
    t0 = Clock::now();
    s.TrackFeatures(pyr);
    res.timings.tracking_ms = MsSince(t0);
    if (!s.mapped)
      s.initialize(image, seq, t_ns, &res);
    else
      s.TrackPose(image, seq, t_ns, &res);
  }
  s.prev_pyr = std::move(pyr);
  s.has_prev = true;
  res.map_id = s.map_id;
  res.T_world_cam =
      ToSim3(s.mapped ? s.T_cw_last.inverse()
                      : (s.has_anchor ? s.anchor_T_world_cam : Eigen::Isometry3d::Identity()));
  res.tracked_features = static_cast<int>(s.tracks.size());
  for (const Track& t : s.tracks) res.tracked_points += t.point >= 0;
  res.timings.total_ms = MsSince(t_start);
  return res;
}

std::vector<KeyframeSnapshot> SparseSfm::Finish() {
  StopMappingThread();
  std::vector<KeyframeSnapshot> out = std::move(s_->pending);
  s_->pending.clear();
  for (auto& [id, kf] : s_->keyframes) s_->MaybeEmit(kf, /*final=*/true, &out);
  return out;
}

void SparseSfm::StartMappingThread(std::function<void()> before_job) {
  if (m_) throw std::logic_error("SparseSfm: the mapping thread already runs");
  m_ = std::make_unique<Mapper>(s_->opt, s_->K, std::move(before_job));
  s_->mapper = m_.get();
  s_->counts = MappingCounts();
}

void SparseSfm::StopMappingThread() {
  if (!m_) return;
  StageTimings unused;
  s_->TakeMapping(/*wait=*/true, &s_->pending, &unused);
  s_->mapper = nullptr;
  m_.reset();  // joins
}

void SparseSfm::WaitUntilMapped() {
  if (!m_ || !m_->in_flight) return;
  std::unique_lock<std::mutex> lock(m_->m);
  m_->cv.wait(lock, [&] { return m_->result.has_value(); });
}

MappingCounts SparseSfm::mapping_counts() const { return s_->counts; }

int SparseSfm::NumKeyframes() const { return static_cast<int>(s_->keyframes.size()); }
int SparseSfm::NumMapPoints() const { return static_cast<int>(s_->points.size()); }
int SparseSfm::MapId() const { return s_->map_id; }
const SfmOptions& SparseSfm::options() const { return s_->opt; }
const PinholeCamera& SparseSfm::intrinsics() const { return s_->K; }

}  // namespace trailscope::depth_sfm
