// Synthetic stereo renderer and source: the rendered ball is where the ground
// truth says, with the right size, blur, noise and occlusion; the source
// triggers, stamps, drops and records truth as documented.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "tt/synthetic_stereo/synthetic_source.hpp"

namespace tt::synthetic_stereo {
namespace {

using camera::Side;

camera::StereoRig defaultRig() {
  return camera::loadStereoRig(std::string(TT_CONFIG_DIR) + "/cameras.yaml");
}

RenderSettings quietSettings() {
  RenderSettings s;
  s.noise_sigma = 0.0;
  s.skin_blob = false;
  s.static_distractors = false;
  return s;
}

ScheduledPath linePath(const Eigen::Vector3d& start, const Eigen::Vector3d& velocity,
                       double duration = 1.0) {
  std::vector<PathSample> samples;
  for (int i = 0; i <= static_cast<int>(duration * 1000); ++i) {
    const double t = i * 1e-3;
    samples.push_back({t, start + t * velocity});
  }
  return ScheduledPath{0.0, BallPath(samples)};
}

struct Blob {
  Eigen::Vector2d centroid{0.0, 0.0};
  double area = 0.0;  // pixels whose difference exceeds the threshold
  double extent_x = 0.0;
  double extent_y = 0.0;
};

// Centroid of |image - background| (summed over channels), an estimate of the
// ball's image centre independent of the renderer's own geometry.
Blob measure(const cv::Mat& image, const cv::Mat& background, double threshold = 30.0) {
  cv::Mat diff;
  cv::absdiff(image, background, diff);
  cv::Mat gray;
  cv::transform(diff, gray, cv::Matx13f(1.0F, 1.0F, 1.0F));
  gray.convertTo(gray, CV_64F);
  Blob blob;
  double sum = 0.0;
  double min_x = 1e9;
  double max_x = -1e9;
  double min_y = 1e9;
  double max_y = -1e9;
  for (int v = 0; v < gray.rows; ++v) {
    for (int u = 0; u < gray.cols; ++u) {
      const double w = gray.at<double>(v, u);
      if (w <= 3.0) {
        continue;
      }
      sum += w;
      blob.centroid += w * Eigen::Vector2d(u, v);
      if (w > threshold) {
        blob.area += 1.0;
        min_x = std::min(min_x, static_cast<double>(u));
        max_x = std::max(max_x, static_cast<double>(u));
        min_y = std::min(min_y, static_cast<double>(v));
        max_y = std::max(max_y, static_cast<double>(v));
      }
    }
  }
  if (sum > 0.0) {
    blob.centroid /= sum;
  }
  blob.extent_x = max_x - min_x + 1.0;
  blob.extent_y = max_y - min_y + 1.0;
  return blob;
}

TEST(SyntheticStereoTest, StillBallIsWhereTheTruthSaysWithTheRightSize) {
  const camera::StereoRig rig = defaultRig();
  StereoRenderer renderer(rig, quietSettings());
  // Across the table, including image corners where distortion is strongest.
  const std::vector<Eigen::Vector3d> positions = {
      {-1.2, -0.6, 0.3}, {-1.2, 0.6, 0.3}, {0.6, -0.7, 0.2},  {0.6, 0.7, 0.2},
      {1.2, 0.0, 0.45},  {-0.4, 0.1, 0.5}, {1.25, -0.7, 0.05}};
  for (const auto& p : positions) {
    const ScheduledPath still = linePath(p, Eigen::Vector3d::Zero());
    for (Side side : {Side::kLeft, Side::kRight}) {
      cv::Mat image;
      CameraTruth truth;
      renderer.render(side, &still, 0.1, image, truth);
      const camera::CameraModel& cam = rig.camera(side);
      Eigen::Vector2d expected;
      ASSERT_TRUE(cam.project(p, expected));
      EXPECT_LT((truth.centre - expected).norm(), 1e-9);
      EXPECT_TRUE(truth.in_view);
      EXPECT_DOUBLE_EQ(truth.visible_fraction, 1.0);
      const Blob blob = measure(image, renderer.staticScene(side));
      // Shading (lit from above) pulls the centroid up by a fraction of a pixel.
      EXPECT_LT((blob.centroid - expected).norm(), 0.6)
          << sideName(side) << " at " << p.transpose() << ": centroid " << blob.centroid.transpose()
          << " truth " << expected.transpose();
      const double depth = (cam.worldToCamera() * p).z();
      const double radius_px = cam.intrinsics().fx * 0.02 / depth;
      const double area = M_PI * radius_px * radius_px;
      EXPECT_NEAR(blob.area, area, 0.25 * area + 4.0) << p.transpose();
    }
  }
}

TEST(SyntheticStereoTest, MotionBlurSpansTheExposure) {
  const camera::StereoRig rig = defaultRig();
  RenderSettings settings = quietSettings();
  settings.exposure_s = 0.004;
  StereoRenderer renderer(rig, settings);
  // 10 m/s across the image (along world y), in front of the net.
  const Eigen::Vector3d start(0.7, -0.3, 0.3);
  const Eigen::Vector3d velocity(0.0, 10.0, 0.0);
  const ScheduledPath moving = linePath(start, velocity, 0.1);
  const ScheduledPath still = linePath(start + 0.022 * velocity, Eigen::Vector3d::Zero(), 0.1);
  cv::Mat blurred;
  cv::Mat sharp;
  CameraTruth blurred_truth;
  CameraTruth sharp_truth;
  renderer.render(Side::kLeft, &moving, 0.020, blurred, blurred_truth);
  renderer.render(Side::kLeft, &still, 0.020, sharp, sharp_truth);
  // The truth is the mid-exposure centre: t = 0.022 s.
  EXPECT_LT((blurred_truth.centre - sharp_truth.centre).norm(), 1e-9);
  const Blob b = measure(blurred, renderer.staticScene(Side::kLeft), 15.0);
  const Blob s = measure(sharp, renderer.staticScene(Side::kLeft), 15.0);
  EXPECT_LT((b.centroid - blurred_truth.centre).norm(), 0.7);
  const camera::CameraModel& cam = rig.left;
  Eigen::Vector2d a;
  Eigen::Vector2d e;
  ASSERT_TRUE(cam.project(start + 0.020 * velocity, a));
  ASSERT_TRUE(cam.project(start + 0.024 * velocity, e));
  const double smear = std::abs(e.x() - a.x());
  EXPECT_GT(smear, 8.0);  // the test means something
  EXPECT_NEAR(b.extent_x - s.extent_x, smear, 3.0);
}

TEST(SyntheticStereoTest, NoiseHasTheConfiguredSigma) {
  const camera::StereoRig rig = defaultRig();
  RenderSettings settings = quietSettings();
  settings.noise_sigma = 3.0;
  StereoRenderer renderer(rig, settings);
  cv::Mat image;
  CameraTruth truth;
  renderer.render(Side::kRight, nullptr, 0.0, image, truth);
  EXPECT_FALSE(truth.in_view);
  cv::Mat diff;
  cv::subtract(image, renderer.staticScene(Side::kRight), diff, cv::noArray(), CV_32F);
  cv::Scalar mean;
  cv::Scalar stddev;
  cv::meanStdDev(diff.reshape(1), mean, stddev);
  EXPECT_NEAR(stddev[0], 3.0, 0.3);  // rounding adds 1/12 in variance
  EXPECT_NEAR(mean[0], 0.0, 0.1);
}

TEST(SyntheticStereoTest, TableAndNetOcclude) {
  const camera::StereoRig rig = defaultRig();
  StereoRenderer renderer(rig, quietSettings());
  cv::Mat image;
  CameraTruth truth;
  const ScheduledPath under = linePath({0.5, 0.0, -0.2}, Eigen::Vector3d::Zero());
  renderer.render(Side::kLeft, &under, 0.1, image, truth);
  EXPECT_EQ(truth.visible_fraction, 0.0);
  EXPECT_EQ(cv::norm(image, renderer.staticScene(Side::kLeft), cv::NORM_INF), 0.0);
  // Low behind the net as seen from the robot's side: partly hidden by the mesh.
  const ScheduledPath behind_net = linePath({-0.08, 0.2, 0.05}, Eigen::Vector3d::Zero());
  renderer.render(Side::kLeft, &behind_net, 0.1, image, truth);
  EXPECT_GT(truth.visible_fraction, 0.2);
  EXPECT_LT(truth.visible_fraction, 0.95);
  const ScheduledPath in_front = linePath({0.08, 0.2, 0.05}, Eigen::Vector3d::Zero());
  renderer.render(Side::kLeft, &in_front, 0.1, image, truth);
  EXPECT_DOUBLE_EQ(truth.visible_fraction, 1.0);
}

TEST(SyntheticStereoTest, SameSeedSameImages) {
  const camera::StereoRig rig = defaultRig();
  RenderSettings settings;  // default noise, distractors and blob
  StereoRenderer a(rig, settings);
  StereoRenderer b(rig, settings);
  settings.seed = 2;
  StereoRenderer c(rig, settings);
  const ScheduledPath path = linePath({-1.0, 0.0, 0.3}, {6.0, 0.5, 0.0});
  cv::Mat ia;
  cv::Mat ib;
  cv::Mat ic;
  CameraTruth truth;
  for (double t : {0.05, 0.1}) {
    a.render(Side::kLeft, &path, t, ia, truth);
    b.render(Side::kLeft, &path, t, ib, truth);
    c.render(Side::kLeft, &path, t, ic, truth);
    EXPECT_EQ(cv::norm(ia, ib, cv::NORM_INF), 0.0);
    EXPECT_GT(cv::norm(ia, ic, cv::NORM_INF), 0.0);
  }
}

TEST(SyntheticStereoTest, SourceTriggersStampsAndRecordsTruth) {
  const camera::StereoRig rig = defaultRig();
  RenderSettings settings = quietSettings();
  settings.drop_probability = 0.2;
  const Nanos start = 5'000'000'000;
  std::vector<ScheduledPath> paths;
  paths.push_back(linePath({-1.2, 0.0, 0.3}, {5.0, 0.0, 0.0}, 0.3));
  paths.back().start_s = 0.1;
  SyntheticStereoSource source(rig, settings, std::move(paths), 0.5, false, start);
  capture::Frame frame;
  std::array<std::uint64_t, 2> delivered{0, 0};
  std::uint64_t last_id = 0;
  while (source.read(frame) == capture::ReadStatus::kFrame) {
    const FrameTruth& truth = source.truth().at(frame.frame_id);
    EXPECT_EQ(truth.frame_id, frame.frame_id);
    EXPECT_EQ(frame.capture_time,
              start + fromSeconds(static_cast<double>(frame.frame_id) / 125.0 + 0.001));
    EXPECT_EQ(frame.image.cols, 640);
    EXPECT_TRUE(truth.delivered[static_cast<std::size_t>(frame.side)]);
    EXPECT_GE(frame.frame_id, last_id);
    last_id = frame.frame_id;
    ++delivered[static_cast<std::size_t>(frame.side)];
  }
  ASSERT_EQ(source.truth().size(), 62U);  // floor(0.5 * 125)
  std::array<std::uint64_t, 2> expected{0, 0};
  int in_play = 0;
  for (const FrameTruth& t : source.truth()) {
    for (int s = 0; s < 2; ++s) {
      expected[static_cast<std::size_t>(s)] += t.delivered[static_cast<std::size_t>(s)] ? 1 : 0;
    }
    const bool should = t.session_time_s >= 0.1 && t.session_time_s <= 0.4;
    EXPECT_EQ(t.ball_in_play, should) << t.session_time_s;
    in_play += t.ball_in_play ? 1 : 0;
    if (t.ball_in_play) {
      EXPECT_NEAR(t.position.x(), -1.2 + 5.0 * (t.session_time_s - 0.1), 1e-9);
    }
  }
  EXPECT_EQ(delivered, expected);
  EXPECT_LT(delivered[0], 62U);  // some were dropped
  EXPECT_GT(delivered[0], 30U);
  EXPECT_NEAR(in_play, 38, 1);
  EXPECT_EQ(source.read(frame), capture::ReadStatus::kEndOfStream);
}

TEST(SyntheticStereoTest, BallPathInterpolatesAndValidates) {
  BallPath path({{0.0, {0, 0, 0}}, {1.0, {1, 2, 3}}, {3.0, {1, 2, -1}}});
  Eigen::Vector3d p;
  ASSERT_TRUE(path.positionAt(0.25, p));
  EXPECT_LT((p - Eigen::Vector3d(0.25, 0.5, 0.75)).norm(), 1e-12);
  ASSERT_TRUE(path.positionAt(2.0, p));
  EXPECT_LT((p - Eigen::Vector3d(1, 2, 1)).norm(), 1e-12);
  ASSERT_TRUE(path.positionAt(3.0, p));
  EXPECT_FALSE(path.positionAt(3.01, p));
  EXPECT_FALSE(path.positionAt(-0.01, p));
  EXPECT_THROW(BallPath({{0.0, {0, 0, 0}}}), std::invalid_argument);
  EXPECT_THROW(BallPath({{0.0, {0, 0, 0}}, {0.0, {1, 0, 0}}}), std::invalid_argument);
  EXPECT_THROW(BallPath({{0.0, {0, 0, 0}}, {1.0, {NAN, 0, 0}}}), std::invalid_argument);
  std::vector<ScheduledPath> overlapping;
  overlapping.push_back(ScheduledPath{0.0, path});
  overlapping.push_back(ScheduledPath{2.0, path});
  EXPECT_THROW(SyntheticStereoSource(defaultRig(), quietSettings(), overlapping, 1.0, false),
               std::invalid_argument);
}

TEST(SyntheticStereoTest, DefaultSettingsFileLoads) {
  const RenderSettings s =
      loadRenderSettings(std::string(TT_CONFIG_DIR) + "/synthetic_stereo.yaml");
  EXPECT_EQ(s.fps, 125.0);
  EXPECT_DOUBLE_EQ(s.exposure_s, 0.002);
  EXPECT_EQ(s.noise_sigma, 2.0);
  EXPECT_EQ(s.ball_colour, BallColour::kOrange);
}

}  // namespace
}  // namespace tt::synthetic_stereo
