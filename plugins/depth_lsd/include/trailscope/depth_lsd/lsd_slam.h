// LSD-style semi-dense direct monocular SLAM (ECCV14, ICCV13), framework-free core.
//
//   LsdSlam slam(options, intrinsics, seed);
//   for each frame: TrackResult r = slam.Process(grey, t_ns, seq);
//                   for (int id : r.changed_keyframes) publish(slam.Snapshot(id));
//
// Process() = Track() + Map(). Track() reads only the map's published TrackingView (immutable: the
// keyframes' tracking references and poses) and queues the frame; Map() consumes the queue (depth
// update or new keyframe, graph) and publishes a new view after every job. Inline (replay) the two
// run back to back. With StartMappingThread() (realtime) Map runs on a thread of its own, as
// LSD-SLAM runs tracking and mapping (ECCV14 §3): Track() returns as soon as the frame is tracked,
// tracking moves onto a new keyframe when mapping has made it, and mapping skips depth updates it
// has fallen behind on. The two-view start's map (a depth map per candidate motion) is mapping's
// work too: the frame whose motion it uses gets no pose then, and tracking starts on the map once
// mapping has published it.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <opencv2/core.hpp>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "trailscope/depth_lsd/depth_map.h"
#include "trailscope/depth_lsd/direct_alignment.h"
#include "trailscope/depth_lsd/image_pyramid.h"
#include "trailscope/depth_lsd/intrinsics.h"
#include "trailscope/depth_lsd/keyframe.h"
#include "trailscope/depth_lsd/lie.h"
#include "trailscope/depth_lsd/options.h"
#include "trailscope/depth_lsd/pose_graph.h"
#include "trailscope/depth_lsd/two_view_init.h"
#include "trailscope/depth_lsd/work_window.h"
#include "trailscope/types/tracking_state.h"

namespace trailscope::depth_lsd {

struct StageTimings {
  double pyramid_ms = 0, tracking_ms = 0, relocalization_ms = 0, depth_update_ms = 0,
         keyframe_ms = 0, graph_ms = 0, total_ms = 0;
};

struct TrackResult {
  int seq = -1;
  int64_t t_ns = 0;
  TrackingState state = TrackingState::kInitializing;
  std::string reason;       // why the state is what it is
  bool pose_valid = false;  // false while initialising (two-view) and when lost
  Sim3 T_world_cam;         // the frame's camera in the world (valid when pose_valid)
  bool is_new_keyframe = false;
  int keyframe_id = -1;  // the keyframe the frame was tracked against / became
  bool relocalized = false;
  AlignmentStats residuals;  // finest tracking level
  std::array<int, kPyramidLevels>
      iterations{};                      // LM iterations per level of the accepted alignment
  StereoStats stereo;                    // depth update of this frame (if any)
  std::vector<int> changed_keyframes;    // keyframes with a new revision in this call
  std::vector<int> finalized_keyframes;  // keyframes that became final in this call (also changed)
  StageTimings timings;
};

// What the mapping thread hands over after each job: the keyframes it changed, as snapshots taken
// on that thread.
struct MapUpdate {
  std::vector<KeyframeSnapshot> changed;
  StereoStats stereo;
  StageTimings timings;
};

// Mapping's bookkeeping with a mapping thread (all zero inline but `jobs`, `depth_updates` and
// `keyframes`).
struct MappingCounts {
  int64_t jobs = 0;            // tracked frames handed to mapping
  int64_t depth_updates = 0;   // of them, used for a depth update (baseline long enough or not)
  int64_t keyframes = 0;       // made into keyframes
  int64_t skipped_behind = 0;  // left out because a newer tracked frame was already waiting
  int64_t stale = 0;           // tracked against a keyframe that was no longer the active one
};

class LsdSlam {
 public:
  // Throws std::invalid_argument for invalid options or intrinsics. Any frame size of at least
  // 16x16: the core works on the centred multiple-of-16 window (WorkWindow) and returns keyframe
  // images at the intrinsics' size.
  LsdSlam(const LsdOptions& options, const PinholeCamera& intrinsics, uint64_t seed);

  ~LsdSlam();  // stops the mapping thread (maps what is queued first)
  LsdSlam(const LsdSlam&) = delete;
  LsdSlam& operator=(const LsdSlam&) = delete;

  // Tracks and maps one frame (grey CV_8U or CV_32F at the intrinsics' size; std::invalid_argument
  // otherwise). Not with a mapping thread (std::logic_error).
  TrackResult Process(const cv::Mat& grey, int64_t t_ns, int seq);

  // The two halves of Process() (see the header comment). With a mapping thread, Track()'s result
  // holds the tracking half only: `is_new_keyframe` says a keyframe was asked for (mapping always
  // makes it), `changed_keyframes` is filled only by the frame that initialises the map with
  // random depth (no mapping job exists yet then, so Snapshot() may be called for it); the
  // two-view start's keyframe comes through on_update.
  TrackResult Track(const cv::Mat& grey, int64_t t_ns, int seq);
  void Map(TrackResult* result);  // not with a mapping thread (std::logic_error)

  // Realtime: Map() on a thread of its own from now on; on_update is called on that thread after
  // every job it mapped (changed may be empty: a depth update with too short a baseline).
  // StopMappingThread() maps what is queued, then joins; after it the map may be read again
  // (Snapshot, KeyframeIds, graph).
  void StartMappingThread(std::function<void(MapUpdate)> on_update);
  void StopMappingThread();
  // Blocks until the mapping thread has mapped everything queued so far (tests, benchmarks: a
  // mapping thread waited for after every frame gives Process()'s results).
  void WaitUntilMapped();
  MappingCounts mapping_counts() const;

  // Snapshot of a keyframe's current revision; throws std::out_of_range for an unknown id. With a
  // mapping thread, only from on_update (or for the keyframes of the initialising frames).
  KeyframeSnapshot Snapshot(int id) const;
  std::vector<int> KeyframeIds() const;
  int num_keyframes() const { return static_cast<int>(keyframes_.size()); }
  int active_keyframe() const { return active_id_; }
  const PoseGraph& graph() const { return graph_; }

 private:
  // The two-view start's motion and the frames it is between: what its map needs (inline, or a
  // mapping job).
  struct TwoViewStart {
    TwoViewResult tv;
    std::shared_ptr<ImagePyramid> first_pyr, pyr;  // the first frame's, and this frame's
    cv::Mat first_input_grey;
    int first_seq = -1, seq = -1;
    int64_t first_t_ns = 0;
  };

  struct MapJob {
    int seq;
    int64_t t_ns;
    cv::Mat input_grey;  // the whole frame (CV_8U)
    cv::Mat grey;        // its work window (a view of input_grey)
    std::shared_ptr<ImagePyramid> pyramid;
    SE3 T_frame_kf;  // tracked pose against the active keyframe
    int kf_id;
    bool make_keyframe;
    bool force_keyframe;                           // after a relocalisation onto an older keyframe
    std::shared_ptr<const TwoViewStart> two_view;  // set: make the two-view start's map
  };

  // What tracking reads of the map, published by mapping after every job (and by the initialising
  // frames): immutable, so the two sides share no mutable state but the queue and this pointer.
  struct TrackingView {
    struct Entry {
      int id;
      std::shared_ptr<const TrackingReference> ref;
      Sim3 T_world_kf;
    };
    std::vector<Entry> keyframes;  // by id
    int active_id = -1;
    double active_mean_idepth = 1.0;
    int active_depth_updates = 0;
    // How the active keyframe was made: from frame `active_seq`, tracked against keyframe
    // `active_src_id` (-1: the map's first keyframe), T_src_active = that frame's pose in the
    // source's units, and f the unit change (idepth·f) of the new keyframe.
    int active_src_id = -1, active_seq = -1;
    SE3 T_src_active;
    double active_f = 1.0;
    int served_seq = -1;  // the newest frame whose keyframe request mapping has carried out
    // The two-view start: the frame that gave the motion, tracked at T_start_frame_kf against
    // the first keyframe.
    int start_seq = -1;
    SE3 T_start_frame_kf;
    const Entry& Find(int id) const;
  };

  void InitializeFirstFrame(const cv::Mat& input_grey8, const cv::Mat& grey8,
                            std::shared_ptr<ImagePyramid> pyr, int64_t t_ns, int seq,
                            TrackResult* r);
  bool TryTwoViewInit(const cv::Mat& input_grey8, const cv::Mat& grey8,
                      std::shared_ptr<ImagePyramid> pyr, int64_t t_ns, int seq, TrackResult* r);
  bool BuildTwoViewMap(const TwoViewStart& s, TrackResult* r, SE3* T_frame_kf);
  void StartOnTwoViewMap(int kf_id, int seq, const SE3& T);
  bool TwoViewMapFailed(TrackResult* r);
  bool Relocalize(const TrackingView& v, const ImagePyramid& pyr, bool tried_current,
                  TrackResult* r, SE3* T_frame_kf, int* kf_id);
  double KeyframeScore(const TrackingView& v, const SE3& T_frame_kf, double usage) const;
  void AdoptActiveKeyframe(const TrackingView& v);
  void MapOne(const MapJob& job, TrackResult* r);
  void PublishView();
  std::shared_ptr<const TrackingView> View() const;
  void MappingLoop();
  void CreateKeyframe(const MapJob& job, TrackResult* r);
  void FinishKeyframe(int id, TrackResult* r);
  void PublishReference(Keyframe* kf);
  void MarkChanged(int id, TrackResult* r);
  Keyframe& kf(int id) { return *keyframes_.at(id); }
  const Keyframe& kf(int id) const { return *keyframes_.at(id); }

  LsdOptions o_;
  WorkWindow window_;
  PinholeCamera K_;  // the work window's camera
  std::mt19937_64 rng_;
  std::map<int, std::unique_ptr<Keyframe>> keyframes_;
  int active_id_ = -1;
  int next_kf_id_ = 0;
  PoseGraph graph_;
  std::unique_ptr<TwoViewInitializer> two_view_;
  std::shared_ptr<ImagePyramid> first_pyr_;  // two-view: the first frame
  cv::Mat first_input_grey_;                 // and the whole of it
  int first_seq_ = -1;
  int64_t first_t_ns_ = 0;

  // How the active keyframe was made (mapping side; copied into the view).
  int active_src_id_ = -1, active_seq_ = -1, served_seq_ = -1;
  SE3 T_src_active_;
  double active_f_ = 1.0;
  int start_seq_ = -1;  // the two-view start (mapping side; copied into the view)
  SE3 T_start_frame_kf_;

  // The map's side of tracking: the published view.
  mutable std::mutex view_mutex_;
  std::shared_ptr<const TrackingView> view_;  // null until the map is initialised

  // Tracking state (touched by Track only).
  TrackingState state_ = TrackingState::kInitializing;
  int adopted_id_ = -1;      // the view's active keyframe when tracking last moved onto one
  int frames_on_kf_ = 0;     // frames queued for a depth update of the active keyframe
  int last_seq_ = -1;        // the last tracked frame (the one last_T_frame_kf_ is of)
  int pending_kf_seq_ = -1;  // a keyframe request mapping has not carried out yet (its frame)
  bool have_last_ = false;
  SE3 last_T_frame_kf_, prev_T_frame_kf_;
  bool have_prev_ = false;
  int last_kf_id_ = -1;
  Sim3 last_T_world_cam_;
  bool have_last_world_ = false;
  int reloc_cursor_ = 0;
  int two_view_pending_seq_ =
      -1;  // the two-view start's frame, its map asked of the mapping thread

  // The queue between the two, and the mapping thread.
  std::mutex queue_mutex_;
  std::condition_variable queue_cv_;
  std::deque<MapJob> queue_;
  bool stop_mapping_ = false;
  bool mapping_busy_ = false;     // the mapping thread is working on a job it took off the queue
  int two_view_failed_seq_ = -1;  // a two-view map the mapping thread could not make, and why
  std::string two_view_failure_;
  std::thread mapping_thread_;
  std::function<void(MapUpdate)> on_update_;
  std::atomic<int64_t> n_jobs_{0}, n_depth_updates_{0}, n_keyframes_{0}, n_skipped_{0}, n_stale_{0};
};

}  // namespace trailscope::depth_lsd
