#include "tt/synthetic_stereo/stereo_renderer.hpp"

#include <algorithm>
#include <cmath>

namespace tt::synthetic_stereo {
namespace {

using Colour = Eigen::Vector3f;  // BGR, 0..255

// Scene geometry (world frame, metres); the table is the ITTF one.
constexpr double kHalfLength = 1.37;
constexpr double kHalfWidth = 0.7625;
constexpr double kNetHeight = 0.1525;
constexpr double kNetHalfWidth = 0.915;
constexpr double kFloorZ = -0.76;
constexpr double kBackWallX = -5.0;
constexpr double kFrontWallX = 6.0;
constexpr double kSideWallY = 4.0;
constexpr double kCeilingZ = 2.4;
constexpr double kNoHit = 1e30;

const Colour kTableBlue(105.0F, 62.0F, 28.0F);
const Colour kLineWhite(225.0F, 225.0F, 225.0F);
const Colour kNetDark(35.0F, 35.0F, 40.0F);
const Colour kFloorA(92.0F, 96.0F, 102.0F);
const Colour kFloorB(84.0F, 88.0F, 95.0F);
const Colour kWall(150.0F, 172.0F, 182.0F);
const Colour kSideWall(138.0F, 158.0F, 168.0F);
const Colour kCeiling(200.0F, 200.0F, 200.0F);
// Orange-ish distractors the detector must reject by shape, size or depth.
const Colour kPosterOrange(40.0F, 120.0F, 230.0F);
const Colour kDiscOrange(25.0F, 110.0F, 245.0F);
const Colour kMatOrange(60.0F, 135.0F, 215.0F);
const Colour kBallOrange(18.0F, 105.0F, 245.0F);
const Colour kBallWhite(232.0F, 232.0F, 232.0F);
const Colour kSkin(118.0F, 150.0F, 212.0F);

const Eigen::Vector3d kLight = Eigen::Vector3d(0.3, 0.2, 1.0).normalized();

bool planeHit(double origin, double dir, double plane, double& s) noexcept {
  if (std::abs(dir) < 1e-12) {
    return false;
  }
  s = (plane - origin) / dir;
  return s > 1e-6;
}

Colour tableColour(double x, double y) noexcept {
  const bool edge = std::abs(x) > kHalfLength - 0.02 || std::abs(y) > kHalfWidth - 0.02;
  const bool centre_line = std::abs(y) < 0.0015;
  return edge || centre_line ? kLineWhite : kTableBlue;
}

double pointSegmentDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                            const Eigen::Vector3d& b) noexcept {
  const Eigen::Vector3d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double w = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + w * ab - p).norm();
}

// Distance between the ray o + s d (|d| = 1, s >= 0) and the segment [a, b];
// `along` is the ray parameter of the closest approach.
double raySegmentDistance(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                          const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                          double& along) noexcept {
  const Eigen::Vector3d ab = b - a;
  const Eigen::Vector3d ao = a - o;
  const double len2 = ab.squaredNorm();
  const double dab = d.dot(ab);
  const double denom = len2 - dab * dab;  // |d|^2 |ab|^2 - (d.ab)^2
  double w = 0.0;
  if (len2 > 1e-18 && denom > 1e-18) {
    w = std::clamp((dab * d.dot(ao) - ao.dot(ab)) / denom, 0.0, 1.0);
  }
  const Eigen::Vector3d q = a + w * ab;
  along = std::max(0.0, (q - o).dot(d));
  return (o + along * d - q).norm();
}

bool netOpaque(double y, double z) noexcept {
  if (z > kNetHeight - 0.015) {
    return true;  // the white top tape, drawn by the caller
  }
  const double my = y / 0.012 - std::floor(y / 0.012);
  const double mz = z / 0.012 - std::floor(z / 0.012);
  return my < 0.22 || mz < 0.22;
}

}  // namespace

StereoRenderer::StereoRenderer(const camera::StereoRig& rig, const RenderSettings& settings)
    : settings_(settings),
      sample_count_(settings.spatial_samples * settings.spatial_samples * settings.time_samples),
      ball_centres_(static_cast<std::size_t>(sample_count_)),
      blob_centres_(static_cast<std::size_t>(sample_count_)),
      ball_valid_(new bool[static_cast<std::size_t>(sample_count_)]),
      blob_valid_(new bool[static_cast<std::size_t>(sample_count_)]),
      rng_(settings.seed),
      noise_(0.0F, static_cast<float>(settings.noise_sigma)) {
  std::uniform_real_distribution<double> phase(0.0, 6.283185307179586);
  blob_phase_[0] = phase(rng_);
  blob_phase_[1] = phase(rng_);
  views_[0].camera = &rig.left;
  views_[1].camera = &rig.right;
  for (View& view : views_) {
    renderStatic(view);
  }
}

Eigen::Vector2d StereoRenderer::normalizedAt(const View& view, double u, double v) const noexcept {
  const int w = view.camera->width() + 1;
  const int h = view.camera->height() + 1;
  const double gx = std::clamp(u + 0.5, 0.0, static_cast<double>(w - 1) - 1e-9);
  const double gy = std::clamp(v + 0.5, 0.0, static_cast<double>(h - 1) - 1e-9);
  const int ix = static_cast<int>(gx);
  const int iy = static_cast<int>(gy);
  const double fx = gx - ix;
  const double fy = gy - iy;
  const auto& map = view.ray_map;
  const std::size_t i00 =
      static_cast<std::size_t>(iy) * static_cast<std::size_t>(w) + static_cast<std::size_t>(ix);
  const std::size_t i10 = i00 + static_cast<std::size_t>(w);
  return (1.0 - fy) * ((1.0 - fx) * map[i00] + fx * map[i00 + 1]) +
         fy * ((1.0 - fx) * map[i10] + fx * map[i10 + 1]);
}

Eigen::Vector3f StereoRenderer::traceStatic(const Eigen::Vector3d& o,
                                            const Eigen::Vector3d& d) const noexcept {
  double best = kNoHit;
  Colour colour = kCeiling;
  double s = 0.0;
  const auto consider = [&](double distance, const Colour& c) {
    if (distance < best) {
      best = distance;
      colour = c;
    }
  };
  if (planeHit(o.z(), d.z(), 0.0, s)) {
    const Eigen::Vector3d p = o + s * d;
    if (std::abs(p.x()) <= kHalfLength && std::abs(p.y()) <= kHalfWidth) {
      consider(s, tableColour(p.x(), p.y()));
    }
  }
  if (planeHit(o.x(), d.x(), 0.0, s)) {
    const Eigen::Vector3d p = o + s * d;
    if (std::abs(p.y()) <= kNetHalfWidth && p.z() >= 0.0 && p.z() <= kNetHeight &&
        netOpaque(p.y(), p.z())) {
      consider(s, p.z() > kNetHeight - 0.015 ? kLineWhite : kNetDark);
    }
  }
  if (planeHit(o.z(), d.z(), kFloorZ, s)) {
    const Eigen::Vector3d p = o + s * d;
    const bool tile =
        (static_cast<int>(std::floor(p.x() / 0.5)) + static_cast<int>(std::floor(p.y() / 0.5))) %
            2 ==
        0;
    Colour c = tile ? kFloorA : kFloorB;
    if (std::abs(p.x()) <= kHalfLength && std::abs(p.y()) <= kHalfWidth) {
      c *= 0.55F;  // the table's shadow
    }
    if (p.x() > -1.2 && p.x() < -0.6 && p.y() > -1.55 && p.y() < -1.1 &&
        settings_.static_distractors) {
      c = kMatOrange;
    }
    consider(s, c);
  }
  if (planeHit(o.x(), d.x(), kBackWallX, s)) {
    const Eigen::Vector3d p = o + s * d;
    Colour c = kWall;
    if (settings_.static_distractors) {
      if (p.y() > -2.0 && p.y() < -1.3 && p.z() > -0.2 && p.z() < 0.5) {
        c = kPosterOrange;
      }
      if ((p.y() - 1.1) * (p.y() - 1.1) + (p.z() - 0.45) * (p.z() - 0.45) < 0.12 * 0.12) {
        c = kDiscOrange;
      }
    }
    consider(s, c);
  }
  if (planeHit(o.x(), d.x(), kFrontWallX, s)) {
    consider(s, kWall);
  }
  if (planeHit(o.y(), d.y(), d.y() > 0 ? kSideWallY : -kSideWallY, s)) {
    consider(s, kSideWall);
  }
  if (planeHit(o.z(), d.z(), kCeilingZ, s)) {
    consider(s, kCeiling);
  }
  return colour;
}

double StereoRenderer::occluderDistance(const Eigen::Vector3d& o,
                                        const Eigen::Vector3d& d) const noexcept {
  double best = kNoHit;
  double s = 0.0;
  if (planeHit(o.z(), d.z(), 0.0, s)) {
    const Eigen::Vector3d p = o + s * d;
    if (std::abs(p.x()) <= kHalfLength && std::abs(p.y()) <= kHalfWidth) {
      best = std::min(best, s);
    }
  }
  if (planeHit(o.x(), d.x(), 0.0, s)) {
    const Eigen::Vector3d p = o + s * d;
    if (std::abs(p.y()) <= kNetHalfWidth && p.z() >= 0.0 && p.z() <= kNetHeight &&
        netOpaque(p.y(), p.z())) {
      best = std::min(best, s);
    }
  }
  if (planeHit(o.z(), d.z(), kFloorZ, s)) {
    best = std::min(best, s);
  }
  return best;
}

void StereoRenderer::renderStatic(View& view) {
  const camera::CameraModel& cam = *view.camera;
  const int w = cam.width();
  const int h = cam.height();
  view.ray_map.resize(static_cast<std::size_t>(w + 1) * static_cast<std::size_t>(h + 1));
  for (int gy = 0; gy <= h; ++gy) {
    for (int gx = 0; gx <= w; ++gx) {
      view.ray_map[static_cast<std::size_t>(gy) * static_cast<std::size_t>(w + 1) +
                   static_cast<std::size_t>(gx)] = cam.undistortToNormalized({gx - 0.5, gy - 0.5});
    }
  }
  const Eigen::Matrix3d r = cam.cameraToWorld().linear();
  const Eigen::Vector3d o = cam.centreInWorld();
  view.clean_float.create(h, w, CV_32FC3);
  constexpr int kStaticSamples = 3;
  for (int v = 0; v < h; ++v) {
    auto* row = view.clean_float.ptr<cv::Vec3f>(v);
    for (int u = 0; u < w; ++u) {
      Colour sum = Colour::Zero();
      for (int sy = 0; sy < kStaticSamples; ++sy) {
        for (int sx = 0; sx < kStaticSamples; ++sx) {
          const Eigen::Vector2d xy = normalizedAt(view, u + (sx + 0.5) / kStaticSamples - 0.5,
                                                  v + (sy + 0.5) / kStaticSamples - 0.5);
          sum += traceStatic(o, r * Eigen::Vector3d(xy.x(), xy.y(), 1.0));
        }
      }
      sum /= static_cast<float>(kStaticSamples * kStaticSamples);
      row[u] = cv::Vec3f(sum.x(), sum.y(), sum.z());
    }
  }
  view.clean_float.convertTo(view.clean, CV_8UC3);
  view.noisy.resize(static_cast<std::size_t>(std::max(1, settings_.noise_variants)));
  cv::Mat noise(h, w, CV_32FC3);
  for (cv::Mat& variant : view.noisy) {
    for (int v = 0; v < h; ++v) {
      auto* row = noise.ptr<cv::Vec3f>(v);
      for (int u = 0; u < w; ++u) {
        row[u] = cv::Vec3f(noise_(rng_), noise_(rng_), noise_(rng_));
      }
    }
    cv::Mat sum = view.clean_float + noise;
    sum.convertTo(variant, CV_8UC3);  // rounds and saturates
  }
}

Eigen::Vector3d StereoRenderer::blobCentre(double t) const noexcept {
  // The opponent's hand: swings across and up and down behind the far end.
  return {-1.85, 0.30 + 0.35 * std::sin(2.0 * M_PI * 0.6 * t + blob_phase_[0]),
          0.20 + 0.20 * std::sin(2.0 * M_PI * 0.9 * t + blob_phase_[1])};
}

bool StereoRenderer::sphereRoi(const View& view, const Sphere& sphere,
                               cv::Rect& roi) const noexcept {
  const camera::CameraModel& cam = *view.camera;
  double u0 = 1e9;
  double v0 = 1e9;
  double u1 = -1e9;
  double v1 = -1e9;
  bool any = false;
  for (int k = 0; k < sample_count_; ++k) {
    if (!sphere.valid[k]) {
      continue;
    }
    const Eigen::Vector3d pc = cam.worldToCamera() * sphere.centres[k];
    if (pc.z() < 0.1) {
      continue;
    }
    Eigen::Vector2d px;
    if (!cam.project(sphere.centres[k], px)) {
      continue;
    }
    // Generous radius: the distortion scale varies across the image.
    const double r = 1.3 * cam.intrinsics().fx * sphere.radius / pc.z() + 2.0;
    u0 = std::min(u0, px.x() - r);
    v0 = std::min(v0, px.y() - r);
    u1 = std::max(u1, px.x() + r);
    v1 = std::max(v1, px.y() + r);
    any = true;
  }
  if (!any) {
    return false;
  }
  const int x0 = std::max(0, static_cast<int>(std::floor(u0)));
  const int y0 = std::max(0, static_cast<int>(std::floor(v0)));
  const int x1 = std::min(cam.width() - 1, static_cast<int>(std::ceil(u1)));
  const int y1 = std::min(cam.height() - 1, static_cast<int>(std::ceil(v1)));
  if (x1 < x0 || y1 < y0) {
    return false;
  }
  roi = cv::Rect(x0, y0, x1 - x0 + 1, y1 - y0 + 1);
  return true;
}

std::array<int, 2> StereoRenderer::renderRoi(View& view, const cv::Rect& roi, int spatial,
                                             int per_ray, cv::Mat& image) noexcept {
  const camera::CameraModel& cam = *view.camera;
  const Eigen::Matrix3d r = cam.cameraToWorld().linear();
  const Eigen::Vector3d o = cam.centreInWorld();
  const int rays = spatial * spatial;
  const int local_instants = rays * per_ray;
  const float total = static_cast<float>(rays * per_ray);
  // Each sphere's exposure sweeps a capsule: segment from the first to the
  // last centre, padded by the radius and the path's bend (a bounce).
  std::array<Eigen::Vector3d, 2> seg_a;
  std::array<Eigen::Vector3d, 2> seg_b;
  std::array<double, 2> reach{-1.0, -1.0};
  for (int j = 0; j < sphere_count_; ++j) {
    const Sphere& sphere = spheres_[static_cast<std::size_t>(j)];
    int first = -1;
    int last = -1;
    for (int k = 0; k < sample_count_; ++k) {
      if (sphere.valid[k]) {
        first = first < 0 ? k : first;
        last = k;
      }
    }
    if (first < 0 || sphere.radius <= 0.0) {
      continue;
    }
    seg_a[static_cast<std::size_t>(j)] = sphere.centres[first];
    seg_b[static_cast<std::size_t>(j)] = sphere.centres[last];
    double bend = 0.0;
    for (int k = first; k <= last; ++k) {
      if (sphere.valid[k]) {
        bend = std::max(bend, pointSegmentDistance(sphere.centres[k], sphere.centres[first],
                                                   sphere.centres[last]));
      }
    }
    reach[static_cast<std::size_t>(j)] = sphere.radius + bend;
  }
  const double footprint = 1.5 / cam.intrinsics().fx;  // a pixel's angular size, generous
  std::array<int, 2> ball_rays{0, 0};
  for (int v = roi.y; v < roi.y + roi.height; ++v) {
    const auto* background = view.clean_float.ptr<cv::Vec3f>(v);
    auto* out = image.ptr<cv::Vec3b>(v);
    for (int u = roi.x; u < roi.x + roi.width; ++u) {
      // Skip pixels no sphere can touch: they keep the pre-noised scene.
      const Eigen::Vector2d xy_centre = normalizedAt(view, u, v);
      const Eigen::Vector3d centre_ray =
          (r * Eigen::Vector3d(xy_centre.x(), xy_centre.y(), 1.0)).normalized();
      bool touched = false;
      for (int j = 0; j < sphere_count_ && !touched; ++j) {
        const std::size_t jj = static_cast<std::size_t>(j);
        if (reach[jj] < 0.0) {
          continue;
        }
        double along = 0.0;
        const double distance = raySegmentDistance(o, centre_ray, seg_a[jj], seg_b[jj], along);
        touched = distance < reach[jj] + footprint * along;
      }
      if (!touched) {
        continue;
      }
      const Colour bg(background[u][0], background[u][1], background[u][2]);
      Colour sum = Colour::Zero();
      for (int s = 0; s < rays; ++s) {
        const int sx = s % spatial;
        const int sy = s / spatial;
        const Eigen::Vector2d xy =
            normalizedAt(view, u + (sx + 0.5) / spatial - 0.5, v + (sy + 0.5) / spatial - 0.5);
        const Eigen::Vector3d d = r * Eigen::Vector3d(xy.x(), xy.y(), 1.0);
        const double dd = d.squaredNorm();
        const double occluder = occluderDistance(o, d);
        // Each sub-pixel ray sees its own exposure instants, scrambled so that
        // neighbouring rays see different ones (smooth blur, no banding).
        const int first_instant = (s * 7) % rays;
        for (int m = 0; m < per_ray; ++m) {
          // Spread this ROI's instants evenly over the exposure's samples.
          const int k = (first_instant + m * rays) * sample_count_ / local_instants;
          double nearest = kNoHit;
          int hit_sphere = -1;
          for (int j = 0; j < sphere_count_; ++j) {
            const Sphere& sphere = spheres_[static_cast<std::size_t>(j)];
            if (!sphere.valid[k]) {
              continue;
            }
            const Eigen::Vector3d oc = o - sphere.centres[k];
            const double b = oc.dot(d);
            const double c = oc.squaredNorm() - sphere.radius * sphere.radius;
            const double disc = b * b - dd * c;
            if (disc < 0.0) {
              continue;
            }
            const double t_hit = (-b - std::sqrt(disc)) / dd;
            if (t_hit > 0.0 && t_hit < nearest) {
              nearest = t_hit;
              hit_sphere = j;
            }
          }
          if (hit_sphere == 0) {
            ++ball_rays[0];
          }
          if (hit_sphere < 0 || nearest > occluder) {
            sum += bg;
            continue;
          }
          if (hit_sphere == 0) {
            ++ball_rays[1];
          }
          const Sphere& sphere = spheres_[static_cast<std::size_t>(hit_sphere)];
          const Eigen::Vector3d p = o + nearest * d;
          const Eigen::Vector3d n = (p - sphere.centres[k]) / sphere.radius;
          const Eigen::Vector3d view_dir = -d / std::sqrt(dd);
          const double diffuse = std::max(0.0, n.dot(kLight));
          const Eigen::Vector3d reflected = 2.0 * n.dot(kLight) * n - kLight;
          const double spec = std::pow(std::max(0.0, reflected.dot(view_dir)), 30.0);
          const float shade = static_cast<float>(settings_.ambient_light +
                                                 (1.0 - settings_.ambient_light) * diffuse);
          sum +=
              sphere.colour * shade + Colour::Constant(static_cast<float>(sphere.specular * spec));
        }
      }
      const Colour pixel = sum / total;
      for (int ch = 0; ch < 3; ++ch) {
        const float value = pixel[ch] + noise_(rng_);
        out[u][ch] = static_cast<unsigned char>(std::clamp(std::lround(value), 0L, 255L));
      }
    }
  }
  return ball_rays;
}

void StereoRenderer::render(camera::Side side, const ScheduledPath* ball, double exposure_start_s,
                            cv::Mat& image, CameraTruth& truth) noexcept {
  View& view = views_[static_cast<int>(side)];
  const std::size_t variant = static_cast<std::size_t>(rng_() % view.noisy.size());
  view.noisy[variant].copyTo(image);
  truth = CameraTruth{};

  sphere_count_ = 0;
  const double dt = settings_.exposure_s / sample_count_;
  if (ball != nullptr) {
    bool any = false;
    for (int k = 0; k < sample_count_; ++k) {
      const double t = exposure_start_s + (k + 0.5) * dt - ball->start_s + ball->path.startTime();
      ball_valid_[static_cast<std::size_t>(k)] =
          ball->path.positionAt(t, ball_centres_[static_cast<std::size_t>(k)]);
      any = any || ball_valid_[static_cast<std::size_t>(k)];
    }
    Eigen::Vector3d mid;
    const double t_mid =
        exposure_start_s + 0.5 * settings_.exposure_s - ball->start_s + ball->path.startTime();
    if (any && ball->path.positionAt(t_mid, mid)) {
      Eigen::Vector2d px;
      if (view.camera->project(mid, px)) {
        truth.centre = px;
        const double depth = (view.camera->worldToCamera() * mid).z();
        truth.in_view =
            view.camera->isInside(px, view.camera->intrinsics().fx * settings_.ball_radius / depth);
      }
    }
    spheres_[0] =
        Sphere{ball_centres_.data(), ball_valid_.get(), settings_.ball_radius,
               settings_.ball_colour == BallColour::kOrange ? kBallOrange : kBallWhite, 70.0F};
    sphere_count_ = any ? 1 : 0;
  }
  if (settings_.skin_blob) {
    for (int k = 0; k < sample_count_; ++k) {
      blob_centres_[static_cast<std::size_t>(k)] = blobCentre(exposure_start_s + (k + 0.5) * dt);
      blob_valid_[static_cast<std::size_t>(k)] = true;
    }
    if (sphere_count_ == 0) {
      // Keep the ball slot empty: index 0 means "ball" in renderRoi.
      spheres_[0] = Sphere{ball_centres_.data(), ball_valid_.get(), 0.0, kBallOrange, 0.0F};
      for (int k = 0; k < sample_count_; ++k) {
        ball_valid_[static_cast<std::size_t>(k)] = false;
      }
    }
    spheres_[1] = Sphere{blob_centres_.data(), blob_valid_.get(), 0.055, kSkin, 15.0F};
    sphere_count_ = 2;
  }
  std::array<int, 2> ball_rays{0, 0};
  for (int j = sphere_count_ - 1; j >= 0; --j) {
    cv::Rect roi;
    if (spheres_[static_cast<std::size_t>(j)].radius > 0.0 &&
        sphereRoi(view, spheres_[static_cast<std::size_t>(j)], roi)) {
      // The blob is a distractor: 2 x 2 rays at 2 instants are plenty; the
      // ball gets the configured sampling (its ROI is drawn last, on top).
      const auto rays =
          j == 0 ? renderRoi(view, roi, settings_.spatial_samples, settings_.time_samples, image)
                 : renderRoi(view, roi, 2, 2, image);
      if (j == 0) {
        ball_rays = rays;
      }
    }
  }
  truth.visible_fraction =
      ball_rays[0] > 0 ? static_cast<double>(ball_rays[1]) / ball_rays[0] : 0.0;
}

}  // namespace tt::synthetic_stereo
