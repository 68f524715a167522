// sink_run: the run outputs of conventions.md ("Run outputs") — frames.jsonl, trajectory.txt,
// keyframes.jsonl, overlay.mp4, and with the flags the mask PNGs, inverse-depth TIFFs and PLY
// clouds. Every line is written whole as it is made, so a run that fails later leaves what it wrote
// intact; every write is checked, and a failed one (full disk, read-only folder) fails the run with
// the file's name (host/output_file.h). Images and clouds go in through a temporary and a rename,
// so none is ever cut. The lines of the three text files are written in process(); the images,
// clouds and the overlay video are made on a writer thread behind a bounded queue (write_queue.h),
// which finish() and the destructor drain, so a run that ends or fails keeps every frame's files.
// A write the writer could not do fails the run at the next frame or in finish(), naming the file.
#include <trailscope/host/output_file.h>
#include <trailscope/packets.h>
#include <trailscope/plugin.h>
#include <trailscope/records/frames_jsonl.h>
#include <trailscope/records/keyframes_jsonl.h>
#include <trailscope/records/tum_trajectory.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <sstream>

#include "builtins.h"
#include "write_queue.h"

namespace fs = std::filesystem;

namespace trailscope::builtin {

namespace {

std::string seq6(int64_t seq) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%06lld", static_cast<long long>(seq));
  return buf;
}

// The record formats (libs/records) define the files: the run writes them with the writers whose
// readers `trailscope eval` uses.
records::FrameRecord frame_record(const Frame& frame, bool new_keyframe, const CameraPose* pose,
                                  const GroundEstimate* ground, const TrailEstimate* trail,
                                  const Validation* validation) {
  records::FrameRecord f;
  f.seq = frame.seq, f.t_ns = frame.t_ns, f.keyframe = new_keyframe;
  if (pose) f.tracking = pose->tracking;
  if (pose && pose->tracking == TrackingState::kOk) f.pose = pose->T_world_cam;
  if (ground) {
    records::GroundRecord g;
    g.valid = ground->valid, g.plane = ground->plane;
    g.pitch_rad = ground->pitch_rad, g.roll_rad = ground->roll_rad;
    g.horizon_row = ground->horizon_row, g.age_frames = frame.seq - ground->seq;
    g.reason = ground->reason;
    f.ground = g;
  }
  if (trail) {
    records::TrailRecord t;
    t.valid = trail->valid;
    t.centroid = {trail->centroid.x, trail->centroid.y};
    t.bbox = {static_cast<double>(trail->bbox.x), static_cast<double>(trail->bbox.y),
              static_cast<double>(trail->bbox.width), static_cast<double>(trail->bbox.height)};
    t.direction_rad = trail->direction_rad, t.peak = trail->peak, t.area_px = trail->area_px;
    t.obstacles_seq = trail->obstacles_data_seq;  // the detector's mask, not the sink's latest
    f.trail = t;
  }
  if (validation) {
    records::ValidationRecord v;
    v.status = validation->status;
    v.confidence = validation->confidence, v.conflict_fraction = validation->conflict_fraction;
    f.validation = v;
  }
  return f;
}

class SinkRun final : public Node {
 public:
  Status configure(const Params& p, NodeContext& ctx) override {
    ctx_ = &ctx;
    dir_ = p.get_string("output");
    if (dir_.empty()) dir_ = ctx.variable("output");
    if (dir_.empty())
      return Status::Error(
          "no output folder: pass --output DIR or set the sink's 'output' parameter");
    save_masks_ = p.get_bool("save_masks");
    save_keyframes_ = p.get_bool("save_keyframes");
    overlay_ = p.get_bool("overlay");
    std::error_code ec;
    fs::create_directories(dir_, ec);
    if (ec) return Status::Error("cannot create output folder '" + dir_ + "': " + ec.message());
    if (save_masks_) fs::create_directories(fs::path(dir_) / "masks", ec);
    if (save_keyframes_) fs::create_directories(fs::path(dir_) / "keyframes", ec);
    std::string err;
    if (!open(&frames_, "frames.jsonl", &err) || !open(&trajectory_, "trajectory.txt", &err) ||
        !open(&keyframes_, "keyframes.jsonl", &err))
      return Status::Error(err);
    return Status::Ok();
  }

  ~SinkRun() override { writes_.Finish(); }

  Status process(Inputs& in, Outputs&) override {
    // A write of an earlier frame that failed fails the run now (it names the file).
    std::string err = writes_.Error();
    if (!err.empty()) return Status::Error(err);
    auto frame = in.get<Frame>("frames");
    auto trail = in.get<TrailEstimate>("trail");
    auto validation = in.get<Validation>("validation");
    auto pose = in.get<CameraPose>("poses");
    auto ground = in.get<GroundEstimate>("ground");
    auto obstacles = in.get<ObstacleMask>("obstacles");
    bool new_keyframe = pose && pose->keyframe;
    for (const auto& kf : in.queue<Keyframe>("keyframes")) {
      if (kf->revision == 0 && kf->seq == frame->seq) new_keyframe = true;
      if (!write_keyframe(kf, &err)) return Status::Error(err);
    }
    if (save_keyframes_)
      for (const auto& cloud : in.queue<PointCloud>("clouds"))
        writes_.Submit([cloud, this](std::string* e) { return write_ply(*cloud, e); });

    records::FrameRecord record =
        frame_record(*frame, new_keyframe, pose.get(), ground.get(), trail.get(), validation.get());
    for (const auto& [id, ms] : ctx_->frame_timings(frame->seq)) record.timings_ms[id] = ms;
    std::ostringstream line;
    records::WriteFrameRecord(line, record);
    if (!frames_.append(line.str(), &err)) return Status::Error(err);

    if (pose && pose->tracking == TrackingState::kOk) {
      // The frame's own nanoseconds, exactly (issue 22: a Unix-epoch stamp printed with 9
      // significant digits gave ten seconds of frames one time).
      records::StampedPose stamped;
      stamped.t_ns = frame->t_ns;
      stamped.position = pose->T_world_cam.t, stamped.orientation = pose->T_world_cam.q;
      std::ostringstream tum;
      records::WriteTumPose(tum, stamped);
      if (!trajectory_.append(tum.str(), &err)) return Status::Error(err);
    }
    // The packets are immutable and shared: the writer reads them as they are.
    if (save_masks_ || overlay_)
      writes_.Submit([=](std::string* e) {
        if (save_masks_ && !write_masks(*frame, trail.get(), obstacles.get(), e)) return false;
        if (overlay_)
          draw_overlay(*frame, trail.get(), validation.get(), pose.get(), ground.get(),
                       obstacles.get());
        return true;
      });
    return Status::Ok();
  }

  Status finish(Outputs&) override {
    std::string err = writes_.Finish();
    if (!overlay_warning_.empty()) ctx_->log(LogLevel::kWarning, overlay_warning_);
    const Status overlay = finish_overlay();
    for (AppendFile* f : {&frames_, &trajectory_, &keyframes_}) {
      std::string close_error;
      if (!f->close(&close_error) && err.empty()) err = close_error;
    }
    if (!err.empty()) return Status::Error(err);
    return overlay;
  }

 private:
  using AppendFile = host::AppendFile;

  bool open(AppendFile* f, const char* name, std::string* error) {
    return f->open((fs::path(dir_) / name).string(), error);
  }

  // Encoded in memory, then written whole: cv::imwrite does not report a full disk.
  static bool write_image(const std::string& path, const cv::Mat& image, std::string* error) {
    std::vector<uchar> bytes;
    const std::string ext = fs::path(path).extension().string();
    if (!cv::imencode(ext, image, bytes)) {
      *error = "cannot encode " + path;
      return false;
    }
    return host::write_file_atomically(path, std::string(bytes.begin(), bytes.end()), false, error);
  }

  // Obstacle pixels 60 % themselves, 40 % red (0, 0, 255), rounded: in place and only where the
  // mask is set (a whole-image blend and a red image a frame cost more than the video encoder).
  static void TintRed(const cv::Mat& mask, cv::Mat* bgr) {
    for (int v = 0; v < bgr->rows; ++v) {
      const uchar* m = mask.ptr<uchar>(v);
      uchar* p = bgr->ptr<uchar>(v);
      for (int u = 0; u < bgr->cols; ++u, p += 3) {
        if (!m[u]) continue;
        p[0] = static_cast<uchar>((3 * p[0] + 2) / 5);
        p[1] = static_cast<uchar>((3 * p[1] + 2) / 5);
        p[2] = static_cast<uchar>((3 * p[2] + 2 * 255 + 2) / 5);
      }
    }
  }

  // The video writer reports no write errors, so the finished file is opened again and its frames
  // counted: a cut overlay.mp4 (full disk) is an error, not a success.
  Status finish_overlay() {
    if (!writer_.isOpened()) return Status::Ok();
    writer_.release();
    const std::string path = (fs::path(dir_) / "overlay.mp4").string();
    cv::VideoCapture check(path, cv::CAP_FFMPEG);
    const double n = check.isOpened() ? check.get(cv::CAP_PROP_FRAME_COUNT) : 0;
    if (static_cast<int64_t>(n) != overlay_frames_)
      return Status::Error("cannot write " + path + ": the finished video holds " +
                           std::to_string(static_cast<int64_t>(n)) + " of " +
                           std::to_string(overlay_frames_) + " frames (disk full?)");
    return Status::Ok();
  }

  // On the writer: masks/<seq>_trail.png and _obstacles.png at the frame's size.
  bool write_masks(const Frame& frame, const TrailEstimate* trail, const ObstacleMask* obstacles,
                   std::string* error) const {
    const std::string base = (fs::path(dir_) / "masks" / seq6(frame.seq)).string();
    cv::Mat region = trail ? trail->region_at_image_size() : cv::Mat();
    if (region.empty()) region = cv::Mat::zeros(frame.bgr.size(), CV_8U);
    cv::Mat obst = cv::Mat::zeros(frame.bgr.size(), CV_8U);
    if (trail && !trail->used_obstacles.empty())
      cv::resize(trail->used_obstacles, obst, frame.bgr.size(), 0, 0, cv::INTER_NEAREST);
    else if (!trail && obstacles && !obstacles->full.empty())
      obst = obstacles->full;
    return write_image(base + "_trail.png", region, error) &&
           write_image(base + "_obstacles.png", obst, error);
  }

  // The keyframes.jsonl line now; its images and cloud (--save-keyframes) on the writer.
  bool write_keyframe(const std::shared_ptr<const Keyframe>& keyframe, std::string* error) {
    const Keyframe& kf = *keyframe;
    records::KeyframeRecord record;
    record.id = kf.id, record.revision = kf.revision, record.final = kf.final;
    record.seq = kf.seq, record.t_ns = kf.t_ns, record.pose = kf.T_world_cam;
    record.density = kf.density, record.points = kf.points();
    record.coverage = kf.coverage();
    std::ostringstream line;
    records::WriteKeyframeRecord(line, record);
    if (!keyframes_.append(line.str(), error)) return false;
    if (!save_keyframes_ || kf.idepth.empty()) return true;
    writes_.Submit([keyframe, this](std::string* e) { return write_keyframe_files(*keyframe, e); });
    return true;
  }

  bool write_keyframe_files(const Keyframe& kf, std::string* error) const {
    const std::string base =
        (fs::path(dir_) / "keyframes" / (std::to_string(kf.id) + "_" + std::to_string(kf.revision)))
            .string();
    if (!write_image(base + "_idepth.tiff", kf.idepth, error)) return false;
    if (!kf.idepth_var.empty() && !write_image(base + "_var.tiff", kf.idepth_var, error))
      return false;
    // Unlabelled cloud now; ground_ransac's labelled cloud for the same revision replaces it when
    // it comes.
    if (kf.camera) {
      PointCloud cloud;
      cloud.keyframe_id = kf.id, cloud.revision = kf.revision;
      const CameraModel& c = *kf.camera;
      for (int v = 0; v < kf.idepth.rows; ++v)
        for (int u = 0; u < kf.idepth.cols; ++u) {
          const float id = kf.idepth.at<float>(v, u);
          if (!std::isfinite(id) || id <= 0) continue;
          cloud.points.emplace_back((u - c.cx) / c.fx / id, (v - c.cy) / c.fy / id, 1.0f / id);
          if (!kf.bgr.empty()) cloud.colours.push_back(kf.bgr.at<cv::Vec3b>(v, u));
        }
      return write_ply(cloud, error);
    }
    return true;
  }

  bool write_ply(const PointCloud& cloud, std::string* error) const {
    const std::string path =
        (fs::path(dir_) / "keyframes" /
         (std::to_string(cloud.keyframe_id) + "_" + std::to_string(cloud.revision) + "_cloud.ply"))
            .string();
    std::ostringstream f;
    const bool colours = cloud.colours.size() == cloud.points.size();
    const bool labels = cloud.labels.size() == cloud.points.size();
    f << "ply\nformat ascii 1.0\ncomment trailscope keyframe " << cloud.keyframe_id << " revision "
      << cloud.revision
      << " (camera coordinates; label 0 unlabelled, 1 ground, 2 obstacle, 3 filtered)\nelement "
         "vertex "
      << cloud.points.size() << "\nproperty float x\nproperty float y\nproperty float z\n";
    if (colours) f << "property uchar red\nproperty uchar green\nproperty uchar blue\n";
    f << "property uchar label\nend_header\n";
    for (size_t i = 0; i < cloud.points.size(); ++i) {
      const auto& p = cloud.points[i];
      f << p.x() << " " << p.y() << " " << p.z();
      if (colours)
        f << " " << int(cloud.colours[i][2]) << " " << int(cloud.colours[i][1]) << " "
          << int(cloud.colours[i][0]);
      f << " " << (labels ? int(cloud.labels[i]) : 0) << "\n";
    }
    return host::write_file_atomically(path, f.str(), false, error);
  }

  void draw_overlay(const Frame& frame, const TrailEstimate* trail, const Validation* val,
                    const CameraPose* pose, const GroundEstimate* ground,
                    const ObstacleMask* obstacles) {
    frame.bgr.copyTo(overlay_image_);  // the writer's own buffer, reused frame after frame
    cv::Mat& img = overlay_image_;
    cv::Mat obst;
    if (trail && !trail->used_obstacles.empty()) {
      cv::resize(trail->used_obstacles, overlay_mask_, img.size(), 0, 0, cv::INTER_NEAREST);
      obst = overlay_mask_;
    } else if (obstacles && !obstacles->full.empty() && obstacles->full.size() == img.size()) {
      obst = obstacles->full;
    }
    if (!obst.empty()) TintRed(obst, &img);
    if (ground && ground->valid && std::isfinite(ground->horizon_row)) {
      const int row = static_cast<int>(std::lround(ground->horizon_row));
      if (row >= 0 && row < img.rows)
        cv::line(img, {0, row}, {img.cols - 1, row}, cv::Scalar(255, 160, 0), 2);
    }
    if (trail) {
      cv::Mat region = trail->region_at_image_size();
      if (!region.empty()) {
        std::vector<std::vector<cv::Point>> contours;
        cv::findContours(region, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
        cv::drawContours(img, contours, -1,
                         trail->valid ? cv::Scalar(0, 255, 0) : cv::Scalar(0, 200, 255), 2);
      }
      if (trail->valid) {
        const cv::Point c(static_cast<int>(trail->centroid.x), static_cast<int>(trail->centroid.y));
        const double len = 0.15 * img.rows;
        const cv::Point tip(static_cast<int>(c.x + len * std::sin(trail->direction_rad)),
                            static_cast<int>(c.y - len * std::cos(trail->direction_rad)));
        cv::arrowedLine(img, c, tip, cv::Scalar(0, 255, 0), 2);
      }
    }
    std::string text = "seq " + std::to_string(frame.seq);
    if (pose) text += "  tracking " + std::string(to_string(pose->tracking));
    cv::Scalar colour(255, 255, 255);
    if (val) {
      char buf[96];
      std::snprintf(buf, sizeof buf, "  %s (%.2f)", to_string(val->status), val->confidence);
      text += buf;
      if (val->status == ValidationStatus::kCompromised)
        colour = cv::Scalar(0, 0, 255);
      else if (val->status == ValidationStatus::kOk)
        colour = cv::Scalar(0, 255, 0);
    }
    cv::putText(img, text, {8, 22}, cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(0, 0, 0), 3);
    cv::putText(img, text, {8, 22}, cv::FONT_HERSHEY_SIMPLEX, 0.6, colour, 1);
    if (!writer_.isOpened() && !overlay_failed_) {
      const std::string path = (fs::path(dir_) / "overlay.mp4").string();
      double fps = 30;
      if (last_t_ns_ > 0 && frame.t_ns > last_t_ns_) fps = 1e9 / (frame.t_ns - last_t_ns_);
      writer_.open(path, cv::VideoWriter::fourcc('m', 'p', '4', 'v'),
                   std::min(120.0, std::max(1.0, fps)), img.size());
      if (!writer_.isOpened()) {
        overlay_failed_ = true;
        overlay_warning_ =
            "cannot open " + path + " for writing (no mp4 encoder?); no overlay video";
        return;
      }
    }
    last_t_ns_ = frame.t_ns;
    if (writer_.isOpened()) {
      writer_.write(img);
      ++overlay_frames_;
    }
  }

  NodeContext* ctx_ = nullptr;
  std::string dir_;
  bool save_masks_ = false, save_keyframes_ = false, overlay_ = true, overlay_failed_ = false;
  AppendFile frames_, trajectory_, keyframes_;
  cv::VideoWriter writer_;
  int64_t last_t_ns_ = 0, overlay_frames_ = 0;  // the overlay's state: the writer's alone
  std::string overlay_warning_;                 // the writer's; logged by finish()
  cv::Mat overlay_image_, overlay_mask_;        // the writer's drawing buffers
  // Last, so that it is drained and ended before any member its jobs use goes. 16 jobs: about a
  // third of a second of frames at 50 fps, each holding its frame's packets (shared, not copied).
  WriteQueue writes_{16};

 public:
  static NodeContract contract() {
    NodeContract c;
    c.name = "sink_run";
    c.doc =
        "Writes the run outputs: frames.jsonl, trajectory.txt, keyframes.jsonl, overlay.mp4, "
        "masks, keyframes";
    // Realtime: frames wait here for their exact inputs (the depth branch's pose can lag by
    // seconds on a loaded machine); the recorder keeps them rather than drop rows of frames.jsonl.
    c.input<Frame>("frames", "every frame (triggers one line of frames.jsonl)",
                   SyncPolicy::kTrigger)
        .queue_size = 512;
    c.input<TrailEstimate>("trail", "the detector's estimate for the frame", SyncPolicy::kExact,
                           false);
    c.input<Validation>("validation", "the validator's verdict for the frame", SyncPolicy::kExact,
                        false);
    c.input<CameraPose>("poses", "the depth source's pose for the frame", SyncPolicy::kExact,
                        false);
    c.input<Keyframe>("keyframes", "keyframe revisions (keyframes.jsonl)", SyncPolicy::kQueue,
                      false)
        .queue_size = 1024;
    c.input<GroundEstimate>("ground", "the latest ground estimate", SyncPolicy::kLatestBefore,
                            false);
    c.input<ObstacleMask>("obstacles", "the latest obstacle mask", SyncPolicy::kLatestBefore,
                          false);
    c.input<PointCloud>("clouds", "labelled keyframe clouds (PLY with --save-keyframes)",
                        SyncPolicy::kQueue, false)
        .queue_size = 1024;
    c.param_path("output", "", "output folder (default: --output)");
    c.param_bool("save_masks", false,
                 "write masks/<seq>_trail.png and _obstacles.png (set by --save-masks)");
    c.param_bool(
        "save_keyframes", false,
        "write keyframes/<id>_<rev>_idepth.tiff, _var.tiff, _cloud.ply (--save-keyframes)");
    c.param_bool("overlay", true,
                 "write overlay.mp4: hypothesis, obstacles, horizon and status on each frame");
    return c;
  }
};

}  // namespace

host::NodeClassInfo sink_run_class() { return make_builtin_class<SinkRun>(); }

}  // namespace trailscope::builtin

namespace trailscope::host {

void register_builtins(PluginRegistry* registry) {
  for (auto cls : {builtin::source_video_class(), builtin::sink_run_class()}) {
    PluginInfo info;
    info.name = cls.contract.name, info.version = "built-in", info.path = "built-in";
    info.fingerprint = host_fingerprint();
    info.abi_major = TRAILSCOPE_ABI_MAJOR, info.abi_minor = TRAILSCOPE_ABI_MINOR;
    info.classes.push_back(std::move(cls));
    registry->add_builtin(std::move(info));
  }
}

}  // namespace trailscope::host
