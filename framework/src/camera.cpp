#include <trailscope/camera.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <vector>

namespace trailscope {

bool CameraModel::has_distortion() const {
  for (double d : dist)
    if (d != 0.0) return true;
  return false;
}

bool CameraModel::rational() const { return dist[5] != 0 || dist[6] != 0 || dist[7] != 0; }

cv::Matx33d CameraModel::K() const { return {fx, 0, cx, 0, fy, cy, 0, 0, 1}; }

std::string CameraModel::check() const {
  std::ostringstream os;
  if (width <= 0 || height <= 0)
    os << "image size must be positive, got " << width << "x" << height;
  else if (!(fx > 0) || !(fy > 0) || !std::isfinite(fx) || !std::isfinite(fy))
    os << "focal lengths must be positive, got fx=" << fx << " fy=" << fy;
  else if (const double side = std::max(width, height);
           fx < kMinFocalPerSize * side || fx > kMaxFocalPerSize * side ||
           fy < kMinFocalPerSize * side || fy > kMaxFocalPerSize * side)
    os << "focal lengths fx=" << fx << " fy=" << fy << " are implausible for a " << width << "x"
       << height << " image (expected " << kMinFocalPerSize * side << " to "
       << kMaxFocalPerSize * side << " pixels: a field of view between ~0.6 and ~160 degrees)";
  else if (fx > 4 * fy || fy > 4 * fx)
    os << "focal lengths fx=" << fx << " fy=" << fy
       << " differ by more than a factor of 4 (pixels that much taller than wide?)";
  else if (!std::isfinite(cx) || !std::isfinite(cy) || cx < -0.5 * width || cx > 1.5 * width ||
           cy < -0.5 * height || cy > 1.5 * height)
    os << "principal point (" << cx << ", " << cy << ") is far outside the " << width << "x"
       << height << " image";
  else
    for (size_t i = 0; i < dist.size(); ++i)
      if (!std::isfinite(dist[i]) || std::abs(dist[i]) > kMaxDistortion) {
        static const char* names[] = {"k1", "k2", "p1", "p2", "k3", "k4", "k5", "k6"};
        os << "distortion coefficient " << names[i] << "=" << dist[i]
           << " is implausible (must be finite, at most " << kMaxDistortion << " in size)";
        break;
      }
  return os.str();
}

CameraModel CameraModel::scaled(int w, int h) const {
  CameraModel c = *this;
  const double sx = static_cast<double>(w) / width, sy = static_cast<double>(h) / height;
  // Pixel centres at integers: a pixel's centre maps as (u + 0.5)·s − 0.5.
  c.fx = fx * sx, c.fy = fy * sy;
  c.cx = (cx + 0.5) * sx - 0.5, c.cy = (cy + 0.5) * sy - 0.5;
  c.width = w, c.height = h;
  return c;
}

namespace {

const char* kSupportedDistortion =
    " (supported: plumb_bob / radtan with 4 or 5 coefficients k1 k2 p1 p2 [k3], "
    "rational_polynomial "
    "with 8: k1 k2 p1 p2 k3 k4 k5 k6; rectify other models, e.g. equidistant, first)";

// The coefficients in OpenCV's order; `model` (may be empty) is the file's distortion_model. Every
// count but 0, 4, 5 and 8 is refused: cutting a model short would change it without a word.
bool set_distortion(const std::vector<double>& d, const std::string& model, CameraModel* cam,
                    std::string* error) {
  const size_t n = d.size();
  const bool rational = model == "rational_polynomial";
  const bool ok =
      rational ? (n == 8 || n == 0) : (n == 0 || n == 4 || n == 5 || (model.empty() && n == 8));
  if (!ok) {
    *error = std::to_string(n) + " coefficients" +
             (model.empty() ? std::string() : " for distortion_model '" + model + "'") +
             " are not supported" + kSupportedDistortion;
    return false;
  }
  cam->dist = {};
  for (size_t i = 0; i < n; ++i) cam->dist[i] = d[i];
  return true;
}

bool read_ros(const std::string& path, CameraModel* cam, std::string* error) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    *error = path + ": not valid YAML: " + e.what();
    return false;
  }
  auto need = [&](const char* key) -> YAML::Node {
    YAML::Node n = root[key];
    if (!n) *error = path + ": missing key '" + key + "'";
    return n;
  };
  try {
    YAML::Node w = need("image_width"), h = need("image_height"), k = need("camera_matrix");
    if (!w || !h || !k) return false;
    cam->width = w.as<int>(), cam->height = h.as<int>();
    YAML::Node data = k["data"];
    if (!data || !data.IsSequence() || data.size() != 9) {
      *error = path + ": 'camera_matrix.data' must hold 9 numbers";
      return false;
    }
    cam->fx = data[0].as<double>(), cam->cx = data[2].as<double>();
    cam->fy = data[4].as<double>(), cam->cy = data[5].as<double>();
    cam->dist = {};
    std::string model;
    if (YAML::Node m = root["distortion_model"]) {
      model = m.as<std::string>();
      if (model != "plumb_bob" && model != "radtan" && model != "rational_polynomial" &&
          model != "none") {
        *error =
            path + ": distortion_model '" + model + "' is not supported" + kSupportedDistortion;
        return false;
      }
    }
    if (YAML::Node d = root["distortion_coefficients"]) {
      // A map {rows, cols, data} or a plain list (a non-const [] would turn a list into a map).
      const YAML::Node dd = d.IsMap() ? d["data"] : d;
      if (!dd.IsSequence()) {
        *error = path + ": 'distortion_coefficients' must be a list of numbers";
        return false;
      }
      std::vector<double> values;
      for (const auto& v : dd) values.push_back(v.as<double>());
      if (!set_distortion(values, model, cam, error)) {
        *error = path + ": 'distortion_coefficients': " + *error;
        return false;
      }
    }
  } catch (const YAML::Exception& e) {
    *error = path + ":" + std::to_string(e.mark.line + 1) + ": bad camera value: " + e.msg;
    return false;
  }
  return true;
}

// Reads the keys of an open FileStorage into *cam. FileStorage throws cv::Exception on values it
// cannot parse (a stray byte in a matrix's data list, a string where a number is expected);
// *reading names the key being read when it does.
bool read_opencv_keys(const std::string& path, const cv::FileStorage& fs, CameraModel* cam,
                      std::string* error, std::string* reading) {
  cv::Mat K, D;
  std::string k_key = "camera_matrix";
  for (const char* key : {"camera_matrix", "K", "cameraMatrix"}) {
    *reading = key;
    if (!fs[key].empty()) fs[key] >> K, k_key = key;
  }
  std::string d_key = "distortion_coefficients";
  for (const char* key : {"distortion_coefficients", "D", "dist_coeffs", "distCoeffs"}) {
    *reading = key;
    if (!fs[key].empty()) fs[key] >> D, d_key = key;
  }
  *reading = "Camera.*";
  if (K.empty() && !fs["Camera.fx"].empty()) {  // ORB-SLAM style settings files
    K = (cv::Mat_<double>(3, 3) << static_cast<double>(fs["Camera.fx"]), 0,
         static_cast<double>(fs["Camera.cx"]), 0, static_cast<double>(fs["Camera.fy"]),
         static_cast<double>(fs["Camera.cy"]), 0, 0, 1);
    D = (cv::Mat_<double>(1, 5) << static_cast<double>(fs["Camera.k1"]),
         static_cast<double>(fs["Camera.k2"]), static_cast<double>(fs["Camera.p1"]),
         static_cast<double>(fs["Camera.p2"]), static_cast<double>(fs["Camera.k3"]));
  }
  if (K.empty()) {
    *error = path + ": missing key 'camera_matrix' (a 3x3 matrix)";
    return false;
  }
  if (K.rows != 3 || K.cols != 3) {
    *error = path + ": '" + k_key + "' must be a 3x3 matrix, got " + std::to_string(K.rows) + "x" +
             std::to_string(K.cols);
    return false;
  }
  *reading = k_key;
  K.convertTo(K, CV_64F);
  cam->fx = K.at<double>(0, 0), cam->cx = K.at<double>(0, 2);
  cam->fy = K.at<double>(1, 1), cam->cy = K.at<double>(1, 2);
  cam->dist = {};
  if (!D.empty()) {
    *reading = d_key;
    D.convertTo(D, CV_64F);
    std::vector<double> values;
    for (size_t i = 0; i < D.total(); ++i) values.push_back(D.at<double>(static_cast<int>(i)));
    if (!set_distortion(values, "", cam, error)) {
      *error = path + ": 'distortion_coefficients': " + *error;
      return false;
    }
  }
  for (const char* key : {"image_width", "width", "Camera.width"}) {
    *reading = key;
    if (!fs[key].empty()) cam->width = static_cast<int>(fs[key]);
  }
  for (const char* key : {"image_height", "height", "Camera.height"}) {
    *reading = key;
    if (!fs[key].empty()) cam->height = static_cast<int>(fs[key]);
  }
  if (cam->width <= 0 || cam->height <= 0) {
    *error = path + ": missing key 'image_width' / 'image_height'";
    return false;
  }
  return true;
}

bool read_opencv(const std::string& path, CameraModel* cam, std::string* error) {
  cv::FileStorage fs;
  try {
    if (!fs.open(path, cv::FileStorage::READ)) {
      *error = path + ": cannot be read as OpenCV FileStorage";
      return false;
    }
  } catch (const cv::Exception& e) {
    *error = path + ": not valid OpenCV FileStorage: " + e.msg;
    return false;
  }
  std::string reading;
  try {
    return read_opencv_keys(path, fs, cam, error, &reading);
  } catch (const cv::Exception& e) {
    *error = path + ": bad value of '" + reading + "': " + e.msg;
    return false;
  }
}

}  // namespace

bool load_camera(const std::string& path, CameraModel* camera, std::string* error) {
  std::ifstream in(path);
  if (!in) {
    *error = "camera file '" + path + "' cannot be opened";
    return false;
  }
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  CameraModel cam;
  const bool opencv = text.rfind("%YAML", 0) == 0 ||
                      text.find("!!opencv-matrix") != std::string::npos ||
                      text.find("Camera.fx") != std::string::npos;
  if (!(opencv ? read_opencv(path, &cam, error) : read_ros(path, &cam, error))) return false;
  cam.source = path;
  if (auto problem = cam.check(); !problem.empty()) {
    *error = "camera file '" + path + "': " + problem;
    return false;
  }
  *camera = cam;
  return true;
}

bool save_camera_ros(const std::string& path, const CameraModel& c, std::string* error) {
  std::ofstream out(path);
  if (!out) {
    *error = "cannot write camera file '" + path + "'";
    return false;
  }
  out.precision(10);
  out << "image_width: " << c.width << "\nimage_height: " << c.height << "\ncamera_name: camera\n"
      << "camera_matrix: {rows: 3, cols: 3, data: [" << c.fx << ", 0, " << c.cx << ", 0, " << c.fy
      << ", " << c.cy
      << ", 0, 0, 1]}\ndistortion_model: " << (c.rational() ? "rational_polynomial" : "plumb_bob")
      << "\ndistortion_coefficients: {rows: 1, cols: " << (c.rational() ? 8 : 5) << ", data: [";
  for (int i = 0; i < (c.rational() ? 8 : 5); ++i) out << (i ? ", " : "") << c.dist[i];
  out << "]}\n";
  return static_cast<bool>(out);
}

Rectifier::Rectifier(const CameraModel& in, int out_width, int out_height) : in_(in) {
  if (out_width <= 0) out_width = in.width;
  if (out_height <= 0) out_height = in.height;
  if (!in.has_distortion()) {
    out_ = in.scaled(out_width, out_height);
    identity_ = out_width == in.width && out_height == in.height;
    return;
  }
  const cv::Mat K(in.K()), D(1, in.rational() ? 8 : 5, CV_64F, const_cast<double*>(in.dist.data()));
  // alpha 0: every output pixel sees the scene (no black borders), at the cost of the extreme
  // corners.
  cv::Mat newK = cv::getOptimalNewCameraMatrix(K, D, cv::Size(in.width, in.height), 0.0,
                                               cv::Size(out_width, out_height));
  cv::initUndistortRectifyMap(K, D, cv::Mat(), newK, cv::Size(out_width, out_height), CV_16SC2,
                              map1_, map2_);
  out_ = in;
  out_.width = out_width, out_.height = out_height;
  out_.fx = newK.at<double>(0, 0), out_.fy = newK.at<double>(1, 1);
  out_.cx = newK.at<double>(0, 2), out_.cy = newK.at<double>(1, 2);
  out_.dist = {};
}

void Rectifier::apply(const cv::Mat& src, cv::Mat* dst) const {
  if (identity_) {
    *dst = src;
  } else if (map1_.empty()) {
    cv::resize(src, *dst, cv::Size(out_.width, out_.height), 0, 0, cv::INTER_AREA);
  } else {
    cv::remap(src, *dst, map1_, map2_, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  }
}

}  // namespace trailscope
