// Camera files (OpenCV FileStorage and ROS camera_info) and rectification.
#include <gtest/gtest.h>
#include <trailscope/camera.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "graph_test_util.h"
#include "shared_data.h"

using namespace trailscope;
using namespace trailscope::testing;

namespace {

TEST(Camera, ReadsRosCameraInfo) {
  TempDir dir;
  const std::string f = dir.file("c.yaml", R"(image_width: 640
image_height: 480
camera_name: test
camera_matrix: {rows: 3, cols: 3, data: [517.3, 0, 318.6, 0, 516.5, 255.3, 0, 0, 1]}
distortion_model: plumb_bob
distortion_coefficients: {rows: 1, cols: 5, data: [0.2624, -0.9531, -0.0054, 0.0026, 1.1633]}
)");
  CameraModel c;
  std::string err;
  ASSERT_TRUE(load_camera(f, &c, &err)) << err;
  EXPECT_EQ(c.width, 640);
  EXPECT_EQ(c.height, 480);
  EXPECT_DOUBLE_EQ(c.fx, 517.3);
  EXPECT_DOUBLE_EQ(c.fy, 516.5);
  EXPECT_DOUBLE_EQ(c.cx, 318.6);
  EXPECT_DOUBLE_EQ(c.cy, 255.3);
  EXPECT_DOUBLE_EQ(c.dist[0], 0.2624);
  EXPECT_DOUBLE_EQ(c.dist[4], 1.1633);
  EXPECT_TRUE(c.has_distortion());
}

TEST(Camera, ReadsOpenCvFileStorage) {
  TempDir dir;
  const std::string f = (dir.path() / "cv.yaml").string();
  {
    cv::FileStorage fs(f, cv::FileStorage::WRITE);
    fs << "image_width" << 320 << "image_height" << 240;
    fs << "camera_matrix" << cv::Mat(cv::Matx33d(250, 0, 160, 0, 251, 120, 0, 0, 1));
    fs << "distortion_coefficients" << cv::Mat(cv::Matx<double, 1, 5>(0.1, -0.05, 0, 0, 0));
  }
  CameraModel c;
  std::string err;
  ASSERT_TRUE(load_camera(f, &c, &err)) << err;
  EXPECT_EQ(c.width, 320);
  EXPECT_DOUBLE_EQ(c.fy, 251);
  EXPECT_DOUBLE_EQ(c.dist[1], -0.05);
}

TEST(Camera, RoundTripsThroughRosWriter) {
  TempDir dir;
  CameraModel c;
  c.width = 640, c.height = 480, c.fx = 500, c.fy = 501, c.cx = 319.5, c.cy = 239.5,
  c.dist = {0.01, 0, 0, 0, 0};
  std::string err;
  const std::string f = (dir.path() / "w.yaml").string();
  ASSERT_TRUE(save_camera_ros(f, c, &err)) << err;
  CameraModel r;
  ASSERT_TRUE(load_camera(f, &r, &err)) << err;
  EXPECT_DOUBLE_EQ(r.fy, 501);
  EXPECT_DOUBLE_EQ(r.dist[0], 0.01);
}

TEST(Camera, ScalingKeepsPixelCentres) {
  CameraModel c;
  c.width = 640, c.height = 480, c.fx = 500, c.fy = 500, c.cx = 319.5, c.cy = 239.5;
  const CameraModel s = c.scaled(320, 240);
  EXPECT_DOUBLE_EQ(s.fx, 250);
  EXPECT_DOUBLE_EQ(s.cx, 159.5);  // the image centre stays the image centre
  EXPECT_DOUBLE_EQ(s.cy, 119.5);
}

// Draws a dot where a known 3-D ray lands in the distorted image of `c`; after rectification it
// must sit where the ideal output camera projects the same ray.
void expect_rectified_dot_where_the_ray_lands(const CameraModel& c) {
  Rectifier r(c, 640, 480);
  const CameraModel& o = r.output_camera();
  EXPECT_FALSE(o.has_distortion());
  // Draw a dot where a known 3-D ray lands in the distorted image; after rectification it must sit
  // where the ideal output camera projects the same ray.
  const cv::Point3d ray(0.3, -0.2, 1.0);
  std::vector<cv::Point2d> distorted;
  cv::projectPoints(std::vector<cv::Point3d>{ray}, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0),
                    cv::Mat(c.K()), cv::Mat(1, 8, CV_64F, const_cast<double*>(c.dist.data())),
                    distorted);
  cv::Mat img(480, 640, CV_8U, cv::Scalar(0));
  cv::circle(img, cv::Point(cvRound(distorted[0].x), cvRound(distorted[0].y)), 3, cv::Scalar(255),
             -1);
  cv::Mat out;
  r.apply(img, &out);
  cv::Moments m = cv::moments(out, false);
  ASSERT_GT(m.m00, 0);
  const double u = m.m10 / m.m00, v = m.m01 / m.m00;
  EXPECT_NEAR(u, o.fx * ray.x + o.cx, 1.0);
  EXPECT_NEAR(v, o.fy * ray.y + o.cy, 1.0);
}

TEST(Camera, RectifierUndistortsKnownPoints) {
  CameraModel c;
  c.width = 640, c.height = 480, c.fx = 500, c.fy = 500, c.cx = 320, c.cy = 240,
  c.dist = {-0.2, 0.05, 0, 0, 0};
  expect_rectified_dot_where_the_ray_lands(c);
}

TEST(Camera, RectifierUsesAllEightRationalCoefficients) {
  CameraModel c;
  c.width = 640, c.height = 480, c.fx = 500, c.fy = 500, c.cx = 320, c.cy = 240,
  c.dist = {-0.2, 0.05, 0, 0, 0, 0.5, 0.1, 0.02};
  ASSERT_TRUE(c.rational());
  expect_rectified_dot_where_the_ray_lands(c);
  // Cut to 5 coefficients the same ray lands far away: the test above could tell a cut model.
  std::vector<cv::Point2d> full, cut;
  const std::vector<cv::Point3d> ray{{0.3, -0.2, 1.0}};
  cv::projectPoints(ray, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), cv::Mat(c.K()),
                    cv::Mat(1, 8, CV_64F, c.dist.data()), full);
  cv::projectPoints(ray, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), cv::Mat(c.K()),
                    cv::Mat(1, 5, CV_64F, c.dist.data()), cut);
  EXPECT_GT(cv::norm(full[0] - cut[0]), 5.0);
}

TEST(Camera, ReadsEightCoefficientsWholeAndRefusesOtherCountsByName) {
  TempDir dir;
  const std::string head =
      "image_width: 640\nimage_height: 480\ncamera_matrix: {rows: 3, cols: 3, data: [500, 0, 320, "
      "0, 500, 240, 0, 0, 1]}\n";
  CameraModel c;
  std::string err;
  // ROS rational_polynomial.
  const std::string ros = dir.file(
      "ros8.yaml", head +
                       "distortion_model: rational_polynomial\ndistortion_coefficients: {rows: 1, "
                       "cols: 8, data: [-0.2, 0.05, 0.001, 0.002, 0.01, 0.5, 0.1, 0.02]}\n");
  ASSERT_TRUE(load_camera(ros, &c, &err)) << err;
  EXPECT_DOUBLE_EQ(c.dist[4], 0.01);
  EXPECT_DOUBLE_EQ(c.dist[7], 0.02);
  // OpenCV 1x8.
  const std::string cv8 = (dir.path() / "cv8.yaml").string();
  {
    cv::FileStorage fs(cv8, cv::FileStorage::WRITE);
    fs << "image_width" << 640 << "image_height" << 480;
    fs << "camera_matrix" << cv::Mat(cv::Matx33d(500, 0, 320, 0, 500, 240, 0, 0, 1));
    fs << "distortion_coefficients"
       << cv::Mat(cv::Matx<double, 1, 8>(-0.2, 0.05, 0, 0, 0.01, 0.5, 0.1, 0.02));
  }
  c = CameraModel();
  ASSERT_TRUE(load_camera(cv8, &c, &err)) << err;
  EXPECT_DOUBLE_EQ(c.dist[5], 0.5);
  // And it round-trips through the writer as rational_polynomial.
  const std::string back = (dir.path() / "back.yaml").string();
  ASSERT_TRUE(save_camera_ros(back, c, &err)) << err;
  EXPECT_NE(read_file(back).find("distortion_model: rational_polynomial"), std::string::npos);
  CameraModel b;
  ASSERT_TRUE(load_camera(back, &b, &err)) << err;
  EXPECT_EQ(b.dist, c.dist);
  // Counts that are no model we know, and plumb_bob with 8, are refused naming the count.
  for (const auto& [tail, expected] : std::vector<std::pair<std::string, std::string>>{
           {"distortion_coefficients: [0.1, 0, 0, 0, 0, 0.2]",
            "'distortion_coefficients': 6 coefficients are not supported"},
           {"distortion_model: plumb_bob\ndistortion_coefficients: [1, 0, 0, 0, 0, 1, 0, 0]",
            "8 coefficients for distortion_model 'plumb_bob' are not supported"},
           {"distortion_model: rational_polynomial\ndistortion_coefficients: [0.1, 0, 0, 0, 0]",
            "5 coefficients for distortion_model 'rational_polynomial' are not supported"},
           {"distortion_model: equidistant\ndistortion_coefficients: [0.1, 0, 0, 0]",
            "distortion_model 'equidistant' is not supported"}}) {
    const std::string f = dir.file("bad.yaml", head + tail + "\n");
    EXPECT_FALSE(load_camera(f, &c, &err)) << tail;
    EXPECT_NE(err.find(expected), std::string::npos) << err;
  }
  const std::string cv14 = (dir.path() / "cv14.yaml").string();
  {
    cv::FileStorage fs(cv14, cv::FileStorage::WRITE);
    fs << "image_width" << 640 << "image_height" << 480;
    fs << "camera_matrix" << cv::Mat(cv::Matx33d(500, 0, 320, 0, 500, 240, 0, 0, 1));
    fs << "distortion_coefficients" << cv::Mat(1, 14, CV_64F, cv::Scalar(0.01));
  }
  EXPECT_FALSE(load_camera(cv14, &c, &err));
  EXPECT_NE(err.find("14 coefficients are not supported"), std::string::npos) << err;
}

TEST(Camera, AMatrixOfTheWrongShapeIsNamedWithItsShape) {
  TempDir dir;
  const std::string f = (dir.path() / "k24.yaml").string();
  {
    cv::FileStorage fs(f, cv::FileStorage::WRITE);
    fs << "image_width" << 640 << "image_height" << 480;
    const cv::Mat k24 = (cv::Mat_<double>(2, 4) << 500, 0, 320, 0, 0, 500, 240, 0);
    fs << "camera_matrix" << k24;
  }
  CameraModel c;
  std::string err;
  EXPECT_FALSE(load_camera(f, &c, &err));
  EXPECT_NE(err.find("'camera_matrix' must be a 3x3 matrix, got 2x4"), std::string::npos) << err;
}

// Found by fuzzing (tests/fuzz/regressions/camera_reader): a stray byte inside an !!opencv-matrix
// data list makes FileStorage throw cv::Exception while the matrix is read. load_camera's contract
// is false and a message naming the file and the key, never an exception.
TEST(Camera, AnOpenCvMatrixFileStorageCannotParseIsRefusedNamingTheKey) {
  TempDir dir;
  const std::string f = dir.file("stray.yaml",
                                 "%YAML:1.0\n---\nimage_width: 640\n"
                                 "image_height: 480\n"
                                 "camera_matrix: !!opencv-matrix\n"
                                 "   rows: 3\n   cols: 3\n   dt: d\n"
                                 "   data: [ 500., 0., 320., 0., 500., 240., 0., 0., 1. ]\n"
                                 "distortion_coefficients: !!opencv-matrix\n"
                                 "   rows: 1\n   cols: 5\n   dt: d\n"
                                 "   data: [ -0.2, 0.05, 0., 0.,\xa0 0.01 ]\n");
  CameraModel c;
  std::string err;
  bool loaded = true;
  EXPECT_NO_THROW(loaded = load_camera(f, &c, &err));
  EXPECT_FALSE(loaded);
  EXPECT_NE(err.find(f + ": bad value of 'distortion_coefficients': "), std::string::npos) << err;
  // The same file without the stray byte is a camera.
  const std::string good = dir.file("good.yaml",
                                    "%YAML:1.0\n---\nimage_width: 640\n"
                                    "image_height: 480\n"
                                    "camera_matrix: !!opencv-matrix\n"
                                    "   rows: 3\n   cols: 3\n   dt: d\n"
                                    "   data: [ 500., 0., 320., 0., 500., 240., 0., 0., 1. ]\n"
                                    "distortion_coefficients: !!opencv-matrix\n"
                                    "   rows: 1\n   cols: 5\n   dt: d\n"
                                    "   data: [ -0.2, 0.05, 0., 0., 0.01 ]\n");
  ASSERT_TRUE(load_camera(good, &c, &err)) << err;
  EXPECT_DOUBLE_EQ(c.dist[4], 0.01);
  // The fuzzer's own input, as tests/fuzz/regressions keeps it.
  const std::string found = std::string(TRAILSCOPE_SOURCE_DIR) +
                            "/tests/fuzz/regressions/camera_reader/"
                            "camera_reader-crash-a956210fb38a45029270bbf52c49f06328070978";
  err.clear();
  EXPECT_NO_THROW(loaded = load_camera(found, &c, &err));
  EXPECT_FALSE(loaded);
  EXPECT_NE(err.find("bad value of 'distortion_coefficients'"), std::string::npos) << err;
}

TEST(Camera, ImplausibleIntrinsicsAreRefusedWithTheValues) {
  CameraModel c;
  c.width = 640, c.height = 480, c.fx = 1e200, c.fy = 1e200, c.cx = 320, c.cy = 240;
  EXPECT_NE(c.check().find("focal lengths fx=1e+200 fy=1e+200 are implausible for a 640x480 "
                           "image (expected 64 to 64000 pixels"),
            std::string::npos)
      << c.check();
  c.fx = c.fy = 1e-300;
  EXPECT_NE(c.check().find("fx=1e-300 fy=1e-300 are implausible"), std::string::npos) << c.check();
  c.fx = 500, c.fy = 2500;
  EXPECT_NE(c.check().find("differ by more than a factor of 4"), std::string::npos) << c.check();
  c.fy = 500, c.dist = {1e6, 0, 0, 0, 0};
  EXPECT_NE(c.check().find("distortion coefficient k1=1e+06 is implausible"), std::string::npos)
      << c.check();
  // The edges of the range pass: a ~157 degree and a ~0.6 degree field of view.
  c.dist = {};
  c.fx = c.fy = 64;
  EXPECT_EQ(c.check(), "");
  c.fx = c.fy = 64000;
  EXPECT_EQ(c.check(), "");
}

TEST(Camera, ChecksValuesThatMakeNoSense) {
  CameraModel c;
  c.width = 640, c.height = 480, c.fx = -1, c.fy = 500, c.cx = 320, c.cy = 240;
  EXPECT_NE(c.check().find("focal lengths must be positive"), std::string::npos);
  c.fx = 500, c.cx = 5000;
  EXPECT_NE(c.check().find("principal point"), std::string::npos);
  c.cx = 320, c.width = 0;
  EXPECT_NE(c.check().find("image size must be positive"), std::string::npos);
}

TEST(Camera, ReadsSharedDatasetCameras) {
  TRAILSCOPE_REQUIRE_SHARED_DATA("tum_fr1_desk_9frames");
  CameraModel c;
  std::string err;
  ASSERT_TRUE(load_camera(shared_data("tum_fr1_desk_9frames/camera.yaml").string(), &c, &err))
      << err;
  EXPECT_DOUBLE_EQ(c.fx, 517.3);
}

}  // namespace
