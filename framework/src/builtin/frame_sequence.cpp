#include "frame_sequence.h"

#include <trailscope/records/sequence_layout.h>
#include <trailscope/records/time_text.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "png_decoder.h"

namespace fs = std::filesystem;

namespace trailscope::builtin {

namespace {

cv::Mat to_bgr(const cv::Mat& img) {
  if (img.channels() == 3) return img;
  cv::Mat out;
  if (img.channels() == 1)
    cv::cvtColor(img, out, cv::COLOR_GRAY2BGR);
  else if (img.channels() == 4)
    cv::cvtColor(img, out, cv::COLOR_BGRA2BGR);
  return out;
}

bool read_bytes(const std::string& path, std::vector<uint8_t>* bytes) {
  std::unique_ptr<FILE, int (*)(FILE*)> f(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!f || std::fseek(f.get(), 0, SEEK_END) != 0) return false;
  const long size = std::ftell(f.get());
  if (size <= 0 || std::fseek(f.get(), 0, SEEK_SET) != 0) return false;
  bytes->resize(static_cast<size_t>(size));
  return std::fread(bytes->data(), 1, bytes->size(), f.get()) == bytes->size();
}

bool is_image(const fs::path& p) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), ::tolower);
  return e == ".png" || e == ".jpg" || e == ".jpeg" || e == ".bmp" || e == ".tif" || e == ".tiff" ||
         e == ".pgm" || e == ".ppm" || e == ".webp";
}

// A list of image files with timestamps.
class FileList : public FrameSequence {
 public:
  FileList(std::string what, std::vector<std::string> files, std::vector<int64_t> t_ns,
           std::vector<std::string> origin)
      : what_(std::move(what)),
        files_(std::move(files)),
        t_ns_(std::move(t_ns)),
        origin_(std::move(origin)) {}
  std::string describe() const override {
    return what_ + " (" + std::to_string(files_.size()) + " frames)";
  }
  int64_t size() const override { return static_cast<int64_t>(files_.size()); }
  bool read(int64_t i, cv::Mat* bgr, int64_t* t_ns, std::string* error) override {
    if (i < 0 || i >= size()) return false;
    const std::string& f = files_[i];
    std::error_code ec;
    if (!fs::exists(f, ec)) {
      *error = "frame " + std::to_string(i) + ": image '" + f + "' does not exist" + origin_[i];
      return false;
    }
    // One read of the file; PNGs (trailsim's and most image folders') go through the fast
    // decoder, everything else (and any PNG it does not handle) through OpenCV.
    cv::Mat img;
    if (read_bytes(f, &bytes_)) {
      const PngDecode png = DecodePng(bytes_, &img, &scratch_);
      if (png != PngDecode::kDecoded) img = cv::imdecode(bytes_, cv::IMREAD_UNCHANGED);
    }
    if (img.empty()) {
      *error = "frame " + std::to_string(i) + ": image '" + f +
               "' cannot be read (corrupt or unsupported)" + origin_[i];
      return false;
    }
    if (img.depth() != CV_8U) img.convertTo(img, CV_8U, img.depth() == CV_16U ? 1.0 / 257 : 1.0);
    *bgr = to_bgr(img);
    *t_ns = t_ns_[i];
    return true;
  }

 private:
  std::string what_;
  std::vector<std::string> files_;
  std::vector<int64_t> t_ns_;
  std::vector<std::string> origin_;       // " (listed at rgb.txt:12)" for messages
  std::vector<uint8_t> bytes_, scratch_;  // the file, the inflated rows: reused frame to frame
};

class Video : public FrameSequence {
 public:
  Video(std::string path, double fps) : path_(std::move(path)), fps_(fps) {}
  bool open(std::string* error) {
    std::error_code ec;
    if (!fs::exists(path_, ec)) {
      *error = "video '" + path_ + "' does not exist";
      return false;
    }
    cap_.open(path_, cv::CAP_FFMPEG);
    if (!cap_.isOpened()) cap_.open(path_);
    if (!cap_.isOpened()) {
      *error = "video '" + path_ +
               "' cannot be opened (missing, corrupt, truncated or unsupported format)";
      return false;
    }
    count_ = static_cast<int64_t>(cap_.get(cv::CAP_PROP_FRAME_COUNT));
    const double f = cap_.get(cv::CAP_PROP_FPS);
    if (f > 0 && f < 1000) fps_ = f;
    cv::Mat probe;
    if (!cap_.read(probe) || probe.empty()) {
      *error = "video '" + path_ + "' holds no decodable frame (corrupt or truncated)";
      return false;
    }
    first_ = probe;
    return true;
  }
  std::string describe() const override {
    return "video " + path_ + " (" + (count_ > 0 ? std::to_string(count_) : std::string("?")) +
           " frames)";
  }
  int64_t size() const override { return count_ > 0 ? count_ : -1; }
  bool read(int64_t i, cv::Mat* bgr, int64_t* t_ns, std::string* error) override {
    cv::Mat img;
    if (!first_.empty())
      img = first_, first_.release();
    else if (!cap_.read(img) || img.empty()) {
      // Containers often over-state their frame count by a frame or two; more than that is a broken
      // file.
      if (count_ > 0 && i + 2 < count_) {
        *error = "video '" + path_ + "': cannot decode frame " + std::to_string(i) + " of " +
                 std::to_string(count_) + " (truncated or corrupt file)";
      }
      return false;
    }
    *bgr = to_bgr(img);
    *t_ns = static_cast<int64_t>(std::llround(i * 1e9 / fps_));
    return true;
  }

 private:
  std::string path_;
  double fps_;
  cv::VideoCapture cap_;
  cv::Mat first_;
  int64_t count_ = -1;
};

std::unique_ptr<FrameSequence> open_images(const fs::path& dir, double fps, std::string* error) {
  std::vector<std::string> files;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.is_regular_file() && is_image(e.path())) files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  if (files.empty()) {
    *error = "folder '" + dir.string() + "' holds no images (png, jpg, bmp, tiff, pgm, ppm)";
    return nullptr;
  }
  std::vector<int64_t> t;
  for (size_t i = 0; i < files.size(); ++i)
    t.push_back(static_cast<int64_t>(std::llround(i * 1e9 / fps)));
  return std::make_unique<FileList>("image folder " + dir.string(), files, t,
                                    std::vector<std::string>(files.size()));
}

// A frame listing: one frame per non-empty, non-'#' line of `list`, which `parse` turns into an
// image file and a timestamp (or an error message). Shared by the TUM, EuRoC and trailsim layouts.
using LineParser = std::function<bool(const std::string& line, size_t index, std::string* file,
                                      int64_t* t_ns, std::string* why)>;

std::unique_ptr<FrameSequence> read_listing(const std::string& what, const fs::path& root,
                                            const fs::path& list, const LineParser& parse,
                                            std::string* error) {
  std::ifstream in(list);
  if (!in) {
    *error = what + " '" + root.string() + "': cannot read " + list.string();
    return nullptr;
  }
  std::vector<std::string> files, origin;
  std::vector<int64_t> t;
  std::string line, file, why;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty() || line[0] == '#') continue;
    int64_t t_ns = 0;
    if (!parse(line, files.size(), &file, &t_ns, &why)) {
      *error = list.string() + ":" + std::to_string(n) + ": " + why + ", got '" + line + "'";
      return nullptr;
    }
    files.push_back(file);
    t.push_back(t_ns);
    origin.push_back(" (listed at " + list.string() + ":" + std::to_string(n) + ")");
  }
  if (files.empty()) {
    *error = list.string() + " lists no frames";
    return nullptr;
  }
  return std::make_unique<FileList>(what + " " + root.string(), files, t, origin);
}

// TUM: rgb.txt with "timestamp filename" lines.
std::unique_ptr<FrameSequence> open_tum(const fs::path& dir, std::string* error) {
  return read_listing(
      "TUM sequence", dir, dir / "rgb.txt",
      [&](const std::string& line, size_t, std::string* file, int64_t* t_ns, std::string* why) {
        std::istringstream ss(line);
        std::string ts, f;
        if (!(ss >> ts >> f) || !records::ParseSeconds(ts, t_ns))
          return *why = "expected 'timestamp filename' (timestamp in seconds)", false;
        *file = (dir / f).string();
        return true;
      },
      error);
}

// EuRoC: mav0/cam0/data.csv with "#timestamp [ns],filename" and mav0/cam0/data/.
std::unique_ptr<FrameSequence> open_euroc(const fs::path& root, std::string* error) {
  fs::path cam = root;
  std::error_code ec;
  if (fs::exists(root / "mav0" / "cam0" / "data.csv", ec))
    cam = root / "mav0" / "cam0";
  else if (fs::exists(root / "cam0" / "data.csv", ec))
    cam = root / "cam0";
  return read_listing(
      "EuRoC sequence", root, cam / "data.csv",
      [&](const std::string& line, size_t, std::string* file, int64_t* t_ns, std::string* why) {
        const size_t comma = line.find(',');
        char* end = nullptr;
        const long long ts = comma == std::string::npos ? 0 : std::strtoll(line.c_str(), &end, 10);
        if (comma == std::string::npos || end != line.c_str() + comma)
          return *why = "expected 'timestamp_ns,filename'", false;
        std::string f = line.substr(comma + 1);
        while (!f.empty() && (f.back() == '\r' || f.back() == ' ')) f.pop_back();
        *file = (cam / "data" / f).string(), *t_ns = ts;
        return true;
      },
      error);
}

// trailsim: rgb/000000.png ... and times.txt (one timestamp in seconds per frame), as
// records/sequence_layout.h lays them out.
std::unique_ptr<FrameSequence> open_trailsim(const fs::path& dir, std::string* error) {
  return read_listing(
      "trailsim sequence", dir, dir / records::kSequenceTimesFile,
      [&](const std::string& line, size_t index, std::string* file, int64_t* t_ns,
          std::string* why) {
        std::string ts;
        if (!(std::istringstream(line) >> ts) || !records::ParseSeconds(ts, t_ns))
          return *why = "expected a timestamp in seconds", false;
        *file = records::SequenceFramePath(dir.string(), records::kSequenceRgbFolder,
                                           static_cast<int64_t>(index));
        return true;
      },
      error);
}

}  // namespace

std::unique_ptr<FrameSequence> open_sequence(const SequenceRequest& request,
                                             const std::string& format_in, double fps,
                                             std::string* error) {
  const std::string& path_in = request.path;
  const fs::path path(path_in);
  std::error_code ec;
  if (path_in.empty()) {
    *error = "no input given: pass --input or set the source's 'path' parameter";
    return nullptr;
  }
  if (format_in == "ros_topic") {  // live topics: the path is a topic name (trailscope_ros)
    if (host::SequenceOpener open = host::FindSequenceFormat(format_in))
      return open(request, error);
    *error = "format 'ros_topic' (live ROS topics) is available only in trailscope_ros";
    return nullptr;
  }
  if (!fs::exists(path, ec)) {
    *error = "input '" + path_in + "' does not exist";
    return nullptr;
  }
  std::string format = format_in;
  if (format == "auto") {
    if (!fs::is_directory(path, ec))
      format = host::IsRosBag(path_in) ? "rosbag" : is_image(path) ? "images" : "video";
    else if (fs::exists(path / "rgb.txt", ec))
      format = "tum";
    else if (fs::exists(path / "mav0", ec) || fs::exists(path / "cam0" / "data.csv", ec) ||
             fs::exists(path / "data.csv", ec))
      format = "euroc";
    else if (fs::exists(path / records::kSequenceTimesFile, ec) &&
             fs::is_directory(path / records::kSequenceRgbFolder, ec))
      format = "trailsim";
    else
      format = "images";
  }
  if (format == "rosbag") {
    // Read by a component built apart from the core (ros/), registered by the program.
    if (host::SequenceOpener open = host::FindSequenceFormat(format)) return open(request, error);
    *error = "input '" + path_in +
             "' is a ROS bag, but this program was built without ROS support (install the ROS "
             "packages of the Makefile's DEBS and reconfigure with -DTRAILSCOPE_WITH_ROS=ON; see "
             "README, \"ROS\")";
    return nullptr;
  }
  if (format == "video") {
    auto v = std::make_unique<Video>(path_in, fps);
    if (!v->open(error)) return nullptr;
    return v;
  }
  if (format == "images") {
    if (!fs::is_directory(path, ec)) {
      const std::vector<std::string> one{path_in};
      return std::make_unique<FileList>("image " + path_in, one, std::vector<int64_t>{0},
                                        std::vector<std::string>(1));
    }
    return open_images(path, fps, error);
  }
  if (!fs::is_directory(path, ec)) {
    *error = "input '" + path_in + "' must be a folder for format '" + format + "'";
    return nullptr;
  }
  if (format == "tum") return open_tum(path, error);
  if (format == "euroc") return open_euroc(path, error);
  if (format == "trailsim") return open_trailsim(path, error);
  *error = "unknown input format '" + format + "'";
  return nullptr;
}

}  // namespace trailscope::builtin
