#include "trailscope/depth_lsd/lsd_slam.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

namespace trailscope::depth_lsd {
namespace {

using Clock = std::chrono::steady_clock;
double Ms(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

// Translation of T expressed in units scaled by `f` (X' = X·f).
SE3 ScaleTranslation(const SE3& T, double f) { return SE3(T.quaternion(), T.translation() * f); }

}  // namespace

LsdSlam::LsdSlam(const LsdOptions& options, const PinholeCamera& intrinsics, uint64_t seed)
    : o_(options),
      window_(WorkWindow::For(intrinsics)),
      K_(window_.work),
      rng_(seed),
      graph_(options.graph) {
  std::string err;
  if (!o_.IsValid(&err)) throw std::invalid_argument("lsd::LsdOptions: " + err);
  if (!IsUsableByLsd(K_, &err)) throw std::invalid_argument(err);
  if (o_.initialization == Initialization::kTwoView)
    two_view_ = std::make_unique<TwoViewInitializer>(o_.two_view, K_, seed);
}

LsdSlam::~LsdSlam() { StopMappingThread(); }

TrackResult LsdSlam::Process(const cv::Mat& grey, int64_t t_ns, int seq) {
  if (mapping_thread_.joinable())
    throw std::logic_error("lsd::LsdSlam::Process with a mapping thread: call Track()");
  const auto t0 = Clock::now();
  TrackResult r = Track(grey, t_ns, seq);
  Map(&r);
  r.timings.total_ms = Ms(t0, Clock::now());
  return r;
}

void LsdSlam::PublishReference(Keyframe* k) {
  k->ref = BuildTrackingReference(k->id, K_, k->pyramid, k->depth,
                                  std::min(o_.tracker.finest_level, o_.graph.finest_level));
}

const LsdSlam::TrackingView::Entry& LsdSlam::TrackingView::Find(int id) const {
  auto it = std::lower_bound(keyframes.begin(), keyframes.end(), id,
                             [](const Entry& e, int i) { return e.id < i; });
  if (it == keyframes.end() || it->id != id)
    throw std::out_of_range("lsd::LsdSlam: no keyframe " + std::to_string(id) + " in the view");
  return *it;
}

void LsdSlam::PublishView() {
  auto v = std::make_shared<TrackingView>();
  v->keyframes.reserve(keyframes_.size());
  for (const auto& [id, k] : keyframes_) v->keyframes.push_back({id, k->ref, k->T_world_kf});
  const Keyframe& a = kf(active_id_);
  v->active_id = active_id_;
  v->active_mean_idepth = a.mean_idepth;
  v->active_depth_updates = a.depth_updates;
  v->active_src_id = active_src_id_, v->active_seq = active_seq_;
  v->T_src_active = T_src_active_, v->active_f = active_f_;
  v->served_seq = served_seq_;
  v->start_seq = start_seq_, v->T_start_frame_kf = T_start_frame_kf_;
  std::lock_guard<std::mutex> lock(view_mutex_);
  view_ = std::move(v);
}

std::shared_ptr<const LsdSlam::TrackingView> LsdSlam::View() const {
  std::lock_guard<std::mutex> lock(view_mutex_);
  return view_;
}

// Tracking moves onto the keyframe mapping made last. Tracked against that keyframe's source (the
// usual case) the last poses are re-expressed through the exact relative pose and unit change;
// otherwise (several keyframes at once, or one made after a relocalisation elsewhere) through the
// world poses, without a motion model for the next frame.
void LsdSlam::AdoptActiveKeyframe(const TrackingView& v) {
  adopted_id_ = v.active_id;
  frames_on_kf_ = 0;
  if (have_last_ && v.active_src_id >= 0 && v.active_src_id == last_kf_id_) {
    const double to_new = 1.0 / v.active_f;
    if (have_prev_) prev_T_frame_kf_ = ScaleTranslation(prev_T_frame_kf_ * v.T_src_active, to_new);
    // Inline the new keyframe is the frame tracked last: its own pose, exactly.
    last_T_frame_kf_ = v.active_seq == last_seq_
                           ? SE3()
                           : ScaleTranslation(last_T_frame_kf_ * v.T_src_active, to_new);
  } else {
    have_prev_ = false;
    last_T_frame_kf_ = SE3();
    if (have_last_world_) {
      const Sim3 S = v.Find(v.active_id).T_world_kf.Inverse() * last_T_world_cam_;
      last_T_frame_kf_ = SE3(S.quaternion(), S.translation()).Inverse();
    }
  }
  have_last_ = true;
  last_kf_id_ = v.active_id;
}

void LsdSlam::MarkChanged(int id, TrackResult* r) {
  if (std::find(r->changed_keyframes.begin(), r->changed_keyframes.end(), id) !=
      r->changed_keyframes.end())
    return;
  ++kf(id).revision;
  r->changed_keyframes.push_back(id);
}

void LsdSlam::InitializeFirstFrame(const cv::Mat& input_grey8, const cv::Mat& grey8,
                                   std::shared_ptr<ImagePyramid> pyr, int64_t t_ns, int seq,
                                   TrackResult* r) {
  auto k = std::make_unique<Keyframe>();
  k->id = next_kf_id_++;
  k->seq = seq, k->t_ns = t_ns;
  k->input_grey = input_grey8, k->grey = grey8;
  k->pyramid = *pyr;
  k->depth = DepthMap(K_, o_);
  k->depth.SetKeyframeImage(k->pyramid);
  k->depth.InitializeRandom(&rng_);
  const int id = k->id;
  keyframes_[id] = std::move(k);
  active_id_ = id;
  graph_.AddVertex(id, Sim3(), /*fixed=*/true);  // gauge
  PublishReference(&kf(id));
  PublishView();
  adopted_id_ = id, frames_on_kf_ = 0, last_seq_ = seq;
  last_T_frame_kf_ = SE3();
  have_last_ = true, have_prev_ = false;
  last_kf_id_ = id;
  state_ = TrackingState::kInitializing;
  r->state = TrackingState::kInitializing;
  r->reason = "first frame: random inverse depth";
  r->pose_valid = true;
  r->T_world_cam = Sim3();
  r->is_new_keyframe = true;
  r->keyframe_id = id;
  kf(id).revision = -1;
  MarkChanged(id, r);
  last_T_world_cam_ = Sim3();
  have_last_world_ = true;
}

bool LsdSlam::TryTwoViewInit(const cv::Mat& input_grey8, const cv::Mat& grey8,
                             std::shared_ptr<ImagePyramid> pyr, int64_t t_ns, int seq,
                             TrackResult* r) {
  r->state = TrackingState::kInitializing;
  r->pose_valid = false;
  if (two_view_->first_frame().empty()) {
    two_view_->SetFirstFrame(grey8);
    first_pyr_ = pyr;
    first_input_grey_ = input_grey8;
    first_seq_ = seq, first_t_ns_ = t_ns;
    r->reason = "two-view: first frame stored";
    return false;
  }
  const TwoViewResult tv = two_view_->AddFrame(grey8);
  if (tv.gave_up) {
    // Start the wait again from this frame (the corners of the old first frame are gone or never
    // moved apart). Never a random-depth start: with no parallax it would report `ok` on a
    // made-up map (a still or rotating camera, issue 22).
    two_view_->SetFirstFrame(grey8);
    first_pyr_ = pyr;
    first_input_grey_ = input_grey8;
    first_seq_ = seq, first_t_ns_ = t_ns;
    r->reason = "two-view: " + tv.reason + "; this frame is the new first frame";
    return false;
  }
  if (!tv.success) {
    r->reason = "two-view: " + tv.reason;
    return false;
  }
  auto start = std::make_shared<TwoViewStart>();
  start->tv = tv;
  start->first_pyr = first_pyr_, start->pyr = pyr;
  start->first_input_grey = first_input_grey_;
  start->first_seq = first_seq_, start->first_t_ns = first_t_ns_, start->seq = seq;
  if (mapping_thread_.joinable()) {
    // The map's stereo (one depth map per candidate motion) is mapping's work: this frame goes
    // on without a pose, and tracking starts on the map when mapping has published it.
    MapJob job;
    job.seq = seq, job.t_ns = t_ns, job.kf_id = -1;
    job.make_keyframe = job.force_keyframe = false;
    job.two_view = start;
    two_view_pending_seq_ = seq;
    {
      std::lock_guard<std::mutex> lock(queue_mutex_);
      queue_.push_back(std::move(job));
    }
    queue_cv_.notify_all();
    r->reason = "two-view: motion found (" + std::to_string(tv.inliers) +
                " inliers); the map is being made";
    return false;
  }
  SE3 T;
  if (!BuildTwoViewMap(*start, r, &T)) return false;
  StartOnTwoViewMap(active_id_, seq, T);
  r->state = TrackingState::kOk;
  r->pose_valid = true;
  r->T_world_cam = Sim3(T.Inverse());
  r->keyframe_id = active_id_;
  return true;
}

// Tracking's side of the two-view start: the frame that gave the motion is tracked at T against
// the new keyframe, the first frame.
void LsdSlam::StartOnTwoViewMap(int kf_id, int seq, const SE3& T) {
  adopted_id_ = kf_id, frames_on_kf_ = 0, last_seq_ = seq;
  last_T_frame_kf_ = T;
  have_last_ = true, have_prev_ = false;
  last_kf_id_ = kf_id;
  state_ = TrackingState::kOk;
  last_T_world_cam_ = Sim3(T.Inverse());
  have_last_world_ = true;
  two_view_pending_seq_ = -1;
  two_view_.reset();
  first_pyr_.reset();
  first_input_grey_.release();
}

// The map of the two-view start: keyframe 0 is the first frame, its depth from epipolar stereo
// with the estimated motion; *T is the start frame's pose against it. Mapping's side: inline, or
// on the mapping thread.
bool LsdSlam::BuildTwoViewMap(const TwoViewStart& s, TrackResult* r, SE3* T_frame_kf) {
  const TwoViewResult& tv = s.tv;
  const std::shared_ptr<ImagePyramid>& pyr = s.pyr;
  // The motion is chosen photometrically among the well-supported candidates (planar ambiguity,
  // see TwoViewOptions): the one under which the largest fraction of searched keyframe pixels
  // finds its epipolar match.
  const TwoViewOptions& tvo = o_.two_view;
  int best = -1;
  std::vector<double> score(tv.candidates.size(), -1.0);
  std::vector<StereoStats> cand_stats(tv.candidates.size());
  std::vector<DepthMap> cand_maps(tv.candidates.size());
  for (size_t c = 0; c < tv.candidates.size(); ++c) {
    if (tv.candidate_support[c] < tvo.candidate_min_support * tv.inliers) continue;
    cand_maps[c] = DepthMap(K_, o_);
    cand_maps[c].SetKeyframeImage(*s.first_pyr);
    const StereoStats& st = cand_stats[c] =
        cand_maps[c].Update(*s.first_pyr, *pyr, tv.candidates[c], o_.stereo.init_max_epl_length);
    if (st.created + st.failed_match == 0) continue;
    score[c] = static_cast<double>(st.created) / (st.created + st.failed_match);
    if (best < 0 || score[c] > score[best]) best = static_cast<int>(c);
  }
  if (best < 0) {
    r->reason = "two-view: no candidate motion gave stereo matches";
    return false;
  }
  const double cos_amb = std::cos(tvo.ambiguity_angle_deg * M_PI / 180.0);
  for (size_t c = 0; c < tv.candidates.size(); ++c) {
    if (static_cast<int>(c) == best || score[c] < 0) continue;
    if (tv.candidates[c].translation().dot(tv.candidates[best].translation()) > cos_amb) continue;
    if (score[c] > score[best] - tvo.ambiguity_margin) {
      r->reason = "two-view: ambiguous motion (stereo match ratio " + std::to_string(score[best]) +
                  " vs " + std::to_string(score[c]) + "), waiting for parallax";
      return false;
    }
  }
  // The essential matrix is the general model (a homography is exact only for a plane): when its
  // motion agrees with the photometric winner, use it.
  if (best != 0 && score[0] >= 0 &&
      tv.candidates[0].translation().dot(tv.candidates[best].translation()) > cos_amb)
    best = 0;
  const SE3 T_frame_first = tv.candidates[best];
  auto k = std::make_unique<Keyframe>();
  k->id = next_kf_id_++;
  k->seq = s.first_seq, k->t_ns = s.first_t_ns;
  k->input_grey = s.first_input_grey;
  k->grey = s.first_input_grey(window_.rect);
  k->pyramid = *s.first_pyr;
  k->depth = std::move(cand_maps[best]);
  const StereoStats st = cand_stats[best];
  k->depth.Regularize();
  k->depth.FillHoles(k->pyramid);
  k->depth.Regularize();
  int n = 0;
  const double mean = k->depth.MeanIdepth(&n);
  if (n < o_.keyframe.min_mean_idepth_pixels || !(mean > 0)) {
    r->reason = "two-view: stereo gave too few depths (" + std::to_string(st.created) + ")";
    return false;
  }
  k->depth.ScaleIdepth(1.0 / mean);
  const int id = k->id;
  keyframes_[id] = std::move(k);
  active_id_ = id;
  graph_.AddVertex(id, Sim3(), true);
  PublishReference(&kf(id));
  kf(id).revision = -1;
  MarkChanged(id, r);
  // Refine the frame's pose against the new depth (units: mean depth 1).
  SE3 T = ScaleTranslation(T_frame_first, mean);  // coordinates scale by mean (idepth / mean)
  const SE3AlignmentResult a =
      AlignSE3(*kf(id).ref, *pyr, T, o_.tracker, o_.stereo.camera_pixel_noise);
  if (a.good) T = a.T_frame_ref;
  start_seq_ = s.seq, T_start_frame_kf_ = T;
  PublishView();
  r->reason = "two-view initialised (" + std::to_string(tv.inliers) + " inliers, parallax " +
              std::to_string(tv.median_parallax_px) + " px, " +
              std::to_string(tv.translation_parallax_px) + " px of it from translation)";
  r->residuals = a.stats;
  *T_frame_kf = T;
  return true;
}

double LsdSlam::KeyframeScore(const TrackingView& v, const SE3& T_frame_kf, double usage) const {
  const Vec3 dist = T_frame_kf.Inverse().translation() * v.active_mean_idepth;
  const double wd = o_.keyframe.kf_dist_weight, wu = o_.keyframe.kf_usage_weight;
  return dist.squaredNorm() * wd * wd + (1.0 - usage) * (1.0 - usage) * wu * wu;
}

bool LsdSlam::Relocalize(const TrackingView& v, const ImagePyramid& pyr, bool tried_current,
                         TrackResult* r, SE3* T_frame_kf, int* kf_id) {
  // Candidates: the keyframe tracked last with the last pose, then the others, most recent first,
  // cycling so that every keyframe is tried within a few frames.
  std::vector<int> ids;
  for (auto it = v.keyframes.rbegin(); it != v.keyframes.rend(); ++it)
    if (it->id != last_kf_id_) ids.push_back(it->id);
  std::vector<int> order;
  if (!tried_current) order.push_back(last_kf_id_);
  const int n_other = static_cast<int>(ids.size());
  for (int k = 0;
       k < n_other && static_cast<int>(order.size()) < o_.relocalization.max_candidates_per_frame;
       ++k)
    order.push_back(ids[(reloc_cursor_ + k) % n_other]);
  if (n_other > 0)
    reloc_cursor_ = (reloc_cursor_ + o_.relocalization.max_candidates_per_frame) % n_other;
  TrackerOptions to = o_.tracker;
  to.min_good_ratio = o_.relocalization.min_good_ratio;
  for (int id : order) {
    const TrackingView::Entry& c = v.Find(id);
    std::vector<SE3> guesses;
    if (id == last_kf_id_ && have_last_) guesses.push_back(last_T_frame_kf_);
    if (have_last_world_) {
      const Sim3 S = c.T_world_kf.Inverse() * last_T_world_cam_;  // camera → keyframe
      guesses.push_back(SE3(S.quaternion(), S.translation()).Inverse());
    }
    guesses.push_back(SE3());
    for (const SE3& g : guesses) {
      const SE3AlignmentResult a = AlignSE3(*c.ref, pyr, g, to, o_.stereo.camera_pixel_noise);
      if (a.good) {
        *T_frame_kf = a.T_frame_ref;
        *kf_id = id;
        r->residuals = a.stats;
        return true;
      }
    }
  }
  return false;
}

TrackResult LsdSlam::Track(const cv::Mat& grey, int64_t t_ns, int seq) {
  TrackResult r;
  r.seq = seq, r.t_ns = t_ns;
  const auto t0 = Clock::now();
  const cv::Mat work = window_.Crop(grey);                            // validates the size
  auto pyr = std::make_shared<ImagePyramid>(BuildPyramid(work, K_));  // validates the type
  cv::Mat input_grey8;
  if (grey.depth() == CV_8U)
    input_grey8 = grey.clone();
  else
    grey.convertTo(input_grey8, CV_8U);
  const cv::Mat grey8 = input_grey8(window_.rect);
  const auto t1 = Clock::now();
  r.timings.pyramid_ms = Ms(t0, t1);

  const std::shared_ptr<const TrackingView> view = View();
  if (view && two_view_pending_seq_ >= 0)
    StartOnTwoViewMap(view->active_id, view->start_seq, view->T_start_frame_kf);
  if (!view) {
    // No map yet: the initialising frames build it here (no mapping job exists before), but for
    // the two-view start's map, which a mapping thread makes.
    if (two_view_ && two_view_pending_seq_ >= 0 && !TwoViewMapFailed(&r)) {
      r.state = TrackingState::kInitializing;
      r.pose_valid = false;
      r.reason =
          "two-view: waiting for the map from frame " + std::to_string(two_view_pending_seq_);
    } else if (two_view_) {
      TryTwoViewInit(input_grey8, grey8, pyr, t_ns, seq, &r);
    } else {
      InitializeFirstFrame(input_grey8, grey8, pyr, t_ns, seq, &r);
    }
    r.timings.tracking_ms = Ms(t1, Clock::now());
    return r;
  }
  const TrackingView& v = *view;
  if (v.active_id != adopted_id_) AdoptActiveKeyframe(v);
  if (pending_kf_seq_ >= 0 && v.served_seq >= pending_kf_seq_) pending_kf_seq_ = -1;

  const bool init_phase = v.active_id == 0 && o_.initialization == Initialization::kRandom &&
                          v.active_depth_updates < o_.initialization_phase_updates;
  SE3 T;
  int kf_id = last_kf_id_;
  bool ok = false;
  bool tried_current = false;
  if (state_ != TrackingState::kLost) {
    tried_current = true;
    const TrackingReference& ref = *v.Find(last_kf_id_).ref;
    SE3 guess = last_T_frame_kf_;
    if (o_.use_motion_model && have_prev_) {
      // Constant velocity: T_k = (T_{k-1}·T_{k-2}⁻¹)·T_{k-1}.
      guess = (last_T_frame_kf_ * prev_T_frame_kf_.Inverse()) * last_T_frame_kf_;
    }
    SE3AlignmentResult a = AlignSE3(ref, *pyr, guess, o_.tracker, o_.stereo.camera_pixel_noise);
    if (!a.good && o_.use_motion_model && have_prev_) {
      const SE3AlignmentResult b =
          AlignSE3(ref, *pyr, last_T_frame_kf_, o_.tracker, o_.stereo.camera_pixel_noise);
      if (b.good || b.stats.good_ratio() > a.stats.good_ratio()) a = b;
    }
    r.residuals = a.stats;
    r.iterations = a.iterations;
    r.reason = a.good ? "tracked" : "tracking failed: " + a.reason;
    if (a.good || (init_phase && a.stats.used > 0)) {
      ok = true;
      T = a.T_frame_ref;
    }
  }
  const auto t2 = Clock::now();
  r.timings.tracking_ms = Ms(t1, t2);
  if (!ok) {
    if (Relocalize(v, *pyr, tried_current, &r, &T, &kf_id)) {
      ok = true;
      r.relocalized = state_ == TrackingState::kLost || kf_id != last_kf_id_;
      r.reason = "relocalised against keyframe " + std::to_string(kf_id);
    }
    r.timings.relocalization_ms = Ms(t2, Clock::now());
  }
  if (!ok) {
    state_ = TrackingState::kLost;
    r.state = TrackingState::kLost;
    r.pose_valid = false;
    r.keyframe_id = last_kf_id_;
    return r;
  }

  // Tracked: pose in the world, motion state, keyframe decision, queue for mapping.
  const TrackingView::Entry& base = v.Find(kf_id);
  r.state = init_phase ? TrackingState::kInitializing : TrackingState::kOk;
  state_ = r.state;
  r.pose_valid = true;
  r.T_world_cam = base.T_world_kf * Sim3(T.Inverse());
  r.keyframe_id = kf_id;
  if (kf_id == last_kf_id_ && have_last_) {
    prev_T_frame_kf_ = last_T_frame_kf_;
    have_prev_ = true;
  } else {
    have_prev_ = false;
  }
  last_T_frame_kf_ = T;
  have_last_ = true;
  last_kf_id_ = kf_id;
  last_seq_ = seq;
  last_T_world_cam_ = r.T_world_cam;
  have_last_world_ = true;

  MapJob job;
  job.seq = seq, job.t_ns = t_ns, job.input_grey = input_grey8, job.grey = grey8;
  job.pyramid = pyr;
  job.T_frame_kf = T;
  job.kf_id = kf_id;
  // One keyframe request at a time: until mapping has made it, the frames tracked meanwhile (on
  // the old keyframe, or the one relocalised onto) are mapping's to skip. Inline a request is
  // always carried out before the next Track.
  const bool may_ask = pending_kf_seq_ < 0;
  job.force_keyframe = may_ask && kf_id != v.active_id;
  const int n_kf = static_cast<int>(v.keyframes.size());
  const KeyframeOptions& ko = o_.keyframe;
  double threshold = std::min(
      ko.threshold_base + (1.0 - ko.threshold_base) * n_kf / ko.initialization_phase_count, 1.0);
  if (n_kf < ko.initialization_phase_count) threshold *= ko.initialization_threshold_factor;
  job.make_keyframe = may_ask && !init_phase && kf_id == v.active_id &&
                      frames_on_kf_ + 1 >= ko.min_frames_between_keyframes &&
                      KeyframeScore(v, T, r.residuals.usage()) > threshold;
  if (job.make_keyframe || job.force_keyframe) {
    pending_kf_seq_ = seq;
    r.is_new_keyframe = true;
  } else if (kf_id == v.active_id) {
    ++frames_on_kf_;
  }
  {
    std::lock_guard<std::mutex> lock(queue_mutex_);
    queue_.push_back(std::move(job));
  }
  queue_cv_.notify_all();
  return r;
}

void LsdSlam::Map(TrackResult* r) {
  if (mapping_thread_.joinable())
    throw std::logic_error("lsd::LsdSlam::Map with a mapping thread running");
  for (;;) {
    MapJob job;
    {
      std::lock_guard<std::mutex> lock(queue_mutex_);
      if (queue_.empty()) break;
      job = std::move(queue_.front());
      queue_.pop_front();
    }
    MapOne(job, r);
  }
}

// The mapping thread could not make the two-view map tracking asked for: tracking goes on
// waiting for parallax with the next frame, as inline.
bool LsdSlam::TwoViewMapFailed(TrackResult* r) {
  std::lock_guard<std::mutex> lock(queue_mutex_);
  if (two_view_failed_seq_ != two_view_pending_seq_) return false;
  r->reason = two_view_failure_;
  two_view_pending_seq_ = -1;
  return true;
}

void LsdSlam::MapOne(const MapJob& job, TrackResult* r) {
  ++n_jobs_;
  if (job.two_view) {
    const auto t0 = Clock::now();
    SE3 T;
    if (!BuildTwoViewMap(*job.two_view, r, &T)) {  // published the view when it succeeded
      std::lock_guard<std::mutex> lock(queue_mutex_);
      two_view_failed_seq_ = job.seq;
      two_view_failure_ = r->reason;
    }
    r->timings.keyframe_ms += Ms(t0, Clock::now());
    return;
  }
  if (job.make_keyframe || job.force_keyframe) {
    const auto t0 = Clock::now();
    CreateKeyframe(job, r);
    ++n_keyframes_;
    r->timings.keyframe_ms += Ms(t0, Clock::now());
  } else if (job.kf_id != active_id_) {
    // Tracked against a keyframe mapping has moved on from (a mapping thread only): its pose is
    // out, but a depth update needs the active keyframe's pose.
    ++n_stale_;
    return;
  } else {
    Keyframe& a = kf(active_id_);
    ++a.frames_tracked;
    ++n_depth_updates_;
    const auto t0 = Clock::now();
    r->stereo = a.depth.Update(a.pyramid, *job.pyramid, job.T_frame_kf);
    if (!r->stereo.skipped_baseline) {
      if (o_.regularization.fill_holes_every_update) a.depth.FillHoles(a.pyramid);
      a.depth.Regularize();
      ++a.depth_updates;
      a.mean_idepth = a.depth.MeanIdepth();
      PublishReference(&a);
      MarkChanged(a.id, r);
    }
    r->timings.depth_update_ms += Ms(t0, Clock::now());
  }
  PublishView();
}

void LsdSlam::StartMappingThread(std::function<void(MapUpdate)> on_update) {
  if (mapping_thread_.joinable()) throw std::logic_error("lsd::LsdSlam: mapping thread running");
  on_update_ = std::move(on_update);
  stop_mapping_ = false;
  mapping_thread_ = std::thread([this] { MappingLoop(); });
}

void LsdSlam::StopMappingThread() {
  if (!mapping_thread_.joinable()) return;
  {
    std::lock_guard<std::mutex> lock(queue_mutex_);
    stop_mapping_ = true;
  }
  queue_cv_.notify_all();
  mapping_thread_.join();
}

void LsdSlam::WaitUntilMapped() {
  std::unique_lock<std::mutex> lock(queue_mutex_);
  if (!mapping_thread_.joinable()) return;
  queue_cv_.wait(lock, [&] { return queue_.empty() && !mapping_busy_; });
}

void LsdSlam::MappingLoop() {
  std::unique_lock<std::mutex> lock(queue_mutex_);
  for (;;) {
    mapping_busy_ = false;
    queue_cv_.notify_all();  // WaitUntilMapped
    queue_cv_.wait(lock, [&] { return stop_mapping_ || !queue_.empty(); });
    if (queue_.empty()) return;  // asked to stop, and everything queued is mapped
    mapping_busy_ = true;
    const MapJob job = std::move(queue_.front());
    queue_.pop_front();
    // Behind: a depth update gives way to a newer tracked frame of the same keyframe already
    // waiting (more baseline, and mapping catches up). Keyframe requests are always carried out.
    const auto plain = [](const MapJob& j) {
      return !j.make_keyframe && !j.force_keyframe && !j.two_view;
    };
    const bool skip =
        plain(job) && !queue_.empty() && plain(queue_.front()) && queue_.front().kf_id == job.kf_id;
    lock.unlock();
    if (skip) {
      ++n_jobs_, ++n_skipped_;
    } else {
      TrackResult r;
      MapOne(job, &r);
      if (on_update_) {
        MapUpdate u;
        for (int id : r.changed_keyframes) u.changed.push_back(Snapshot(id));
        u.stereo = r.stereo;
        u.timings = r.timings;
        on_update_(std::move(u));
      }
    }
    lock.lock();
  }
}

MappingCounts LsdSlam::mapping_counts() const {
  MappingCounts c;
  c.jobs = n_jobs_, c.depth_updates = n_depth_updates_, c.keyframes = n_keyframes_;
  c.skipped_behind = n_skipped_, c.stale = n_stale_;
  return c;
}

void LsdSlam::CreateKeyframe(const MapJob& job, TrackResult* r) {
  Keyframe& src = kf(job.kf_id);
  auto nk = std::make_unique<Keyframe>();
  nk->id = next_kf_id_++;
  nk->seq = job.seq, nk->t_ns = job.t_ns;
  nk->input_grey = job.input_grey, nk->grey = job.grey;
  nk->pyramid = *job.pyramid;
  // Depth of the source keyframe: live hypotheses, or rebuilt from the stored images.
  cv::Mat src_image;
  if (!src.pyramid.image[0].empty())
    src_image = src.pyramid.image[0];
  else
    src.grey.convertTo(src_image, CV_32F);
  PropagationStats ps;
  if (!src.is_final && src.depth.width() > 0) {
    nk->depth = DepthMap::Propagate(src.depth, src_image, nk->pyramid, job.T_frame_kf, &ps);
  } else {
    const DepthMap tmp = DepthMap::FromImages(K_, o_, src.final_idepth, src.final_var);
    nk->depth = DepthMap::Propagate(tmp, src_image, nk->pyramid, job.T_frame_kf, &ps);
  }
  nk->depth.FillHoles(nk->pyramid);
  nk->depth.Regularize();
  int n = 0;
  const double mean = nk->depth.MeanIdepth(&n);
  double f = 1.0;  // idepth ← idepth·f so that the mean inverse depth is 1
  if (n >= o_.keyframe.min_mean_idepth_pixels && mean > 0) f = 1.0 / mean;
  nk->depth.ScaleIdepth(f);
  nk->mean_idepth = nk->depth.MeanIdepth();
  // New keyframe units: X' = X/f; its pose folds the scale f (ECCV14 §3.4).
  const SE3 T_src_new = job.T_frame_kf.Inverse();
  const Sim3 S_src_new(T_src_new.quaternion(), T_src_new.translation(), f);
  nk->T_world_kf = src.T_world_kf * S_src_new;
  const int new_id = nk->id;
  const int old_active = active_id_;
  keyframes_[new_id] = std::move(nk);
  Keyframe& k = kf(new_id);
  if (o_.graph.enabled) {
    graph_.AddVertex(new_id, k.T_world_kf, false);
    graph_.AddEdge(src.id, new_id, S_src_new);
  }
  active_id_ = new_id;
  PublishReference(&k);
  k.revision = -1;
  MarkChanged(new_id, r);
  r->is_new_keyframe = true;
  r->keyframe_id = new_id;
  // Tracking moves onto the new keyframe when it next reads the view (AdoptActiveKeyframe).
  active_src_id_ = job.kf_id, active_seq_ = job.seq, served_seq_ = job.seq;
  T_src_active_ = T_src_new, active_f_ = f;
  if (old_active != new_id && keyframes_.count(old_active)) FinishKeyframe(old_active, r);
}

void LsdSlam::FinishKeyframe(int id, TrackResult* r) {
  Keyframe& k = kf(id);
  const auto t0 = Clock::now();
  if (o_.graph.enabled && !k.is_final) {
    // Sim(3) constraints from this (now mature) keyframe to its predecessors.
    std::vector<int> nbs;
    for (auto it = keyframes_.find(id);
         it != keyframes_.begin() && static_cast<int>(nbs.size()) < o_.graph.neighbours;) {
      --it;
      nbs.push_back(it->first);
    }
    for (int nb : nbs) {
      const Keyframe& b = kf(nb);
      const Sim3 init = b.T_world_kf.Inverse() * k.T_world_kf;
      const Sim3AlignmentResult a =
          AlignSim3(*k.ref, *b.ref, init, o_.tracker, o_.graph, o_.stereo.camera_pixel_noise);
      if (a.good) graph_.AddEdge(nb, id, a.S_target_source);
    }
    graph_.Optimize();
    for (auto& [kid, kp] : keyframes_) {
      if (kp->is_final || !graph_.HasVertex(kid)) continue;
      const Sim3 before = kp->T_world_kf;
      const Sim3 after = graph_.Pose(kid);
      kp->T_world_kf = after;
      const double moved = (after.translation() - before.translation()).norm() / after.scale() +
                           (after.quaternion().angularDistance(before.quaternion())) +
                           std::abs(std::log(after.scale() / before.scale()));
      if (moved > o_.graph.revision_motion) MarkChanged(kid, r);
      if (kid != active_id_ && active_id_ - kid >= o_.graph.final_after_keyframes &&
          moved < o_.graph.final_motion) {
        kp->is_final = true;
        graph_.SetFixed(kid, true);
      }
    }
  } else {
    k.is_final = true;
  }
  // The keyframe is no longer active: keep only what relocalisation, Sim(3) alignment and
  // snapshots need.
  for (auto& [kid, kp] : keyframes_) {
    if (kid == active_id_) continue;
    if (!kp->pyramid.image[0].empty()) {
      kp->final_idepth = kp->ref->idepth[0];
      kp->final_var = kp->ref->var[0];
      kp->pyramid.image[0].release();
      kp->pyramid.igg[0].release();
      auto ref = std::make_shared<TrackingReference>(*kp->ref);
      ref->igg[0].release();
      kp->ref = ref;
    }
    if (kp->is_final && kp->depth.width() > 0) {
      kp->depth = DepthMap();
      if (std::find(r->finalized_keyframes.begin(), r->finalized_keyframes.end(), kid) ==
          r->finalized_keyframes.end()) {
        r->finalized_keyframes.push_back(kid);
        MarkChanged(kid, r);
      }
    }
  }
  r->timings.graph_ms += Ms(t0, Clock::now());
}

KeyframeSnapshot LsdSlam::Snapshot(int id) const {
  const Keyframe& k = kf(id);
  KeyframeSnapshot s;
  s.id = k.id, s.revision = k.revision, s.is_final = k.is_final, s.seq = k.seq, s.t_ns = k.t_ns;
  s.T_world_cam = k.T_world_kf;
  s.idepth = window_.Embed(k.final_idepth.empty() ? k.ref->idepth[0] : k.final_idepth, NAN);
  s.variance = window_.Embed(k.final_var.empty() ? k.ref->var[0] : k.final_var, NAN);
  s.grey = k.input_grey;
  s.points = 0;
  for (int y = 0; y < s.idepth.rows; ++y)
    for (int x = 0; x < s.idepth.cols; ++x)
      s.points += std::isnan(s.idepth.at<float>(y, x)) ? 0 : 1;
  s.coverage = static_cast<double>(s.points) / (s.idepth.rows * s.idepth.cols);
  return s;
}

std::vector<int> LsdSlam::KeyframeIds() const {
  std::vector<int> ids;
  for (const auto& [id, k] : keyframes_) ids.push_back(id);
  return ids;
}

}  // namespace trailscope::depth_lsd
