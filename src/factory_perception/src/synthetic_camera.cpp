#include "factory_perception/synthetic_camera.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace factory_perception
{
namespace
{
constexpr double kTagBlack = 25.0;  // printed tag: paper white and ink black are not 255 / 0
constexpr double kTagWhite = 230.0;
constexpr int kMaxTexture = 4096;  // [px] floor texture side

// Pixels in "edge" coordinates (pixel i covers [i, i+1)) from OpenCV's centre convention.
cv::Point2d toEdge(const cv::Point2d& p)
{
  return cv::Point2d(p.x + 0.5, p.y + 0.5);
}
}  // namespace

std::string checkSettings(const SyntheticCameraSettings& s)
{
  std::ostringstream out;
  if (std::find(supportedFamilies().begin(), supportedFamilies().end(), s.family) == supportedFamilies().end())
    out << "family: '" << s.family << "' is not supported";
  else if (!(s.blur_sigma >= 0.0 && s.blur_sigma <= 10.0))
    out << "blur_sigma: " << s.blur_sigma << " px is outside 0..10";
  else if (!(s.noise_sigma >= 0.0 && s.noise_sigma <= 50.0))
    out << "noise_sigma: " << s.noise_sigma << " is outside 0..50 grey levels";
  else if (!(s.lighting_amplitude >= 0.0 && s.lighting_amplitude < 0.8))
    out << "lighting_amplitude: " << s.lighting_amplitude << " is outside 0..0.8";
  else if (!(s.lighting_period > 0.0) || !(s.occluder_period > 0.0))
    out << "lighting_period and occluder_period must be > 0 s";
  else if (!(s.floor_resolution > 0.0005))
    out << "floor_resolution: " << s.floor_resolution << " m/px must be > 0.0005";
  else if (s.supersample < 1 || s.supersample > 16)
    out << "supersample: " << s.supersample << " is outside 1..16";
  return out.str();
}

struct SyntheticCamera::Impl
{
  CameraModel camera;   // as calibrated (distortion applied at the end)
  CameraModel pinhole;  // same K, no distortion: what the scene is drawn through
  cv::Affine3d optical_in_map;
  cv::Affine3d map_in_optical;
  SyntheticCameraSettings settings;
  std::unique_ptr<TagFamily> family;
  cv::Mat floor;                 // CV_32FC3 RGB, the static background
  cv::Mat ramp_x, ramp_y;        // CV_32FC1, -0.5..0.5 across the image
  cv::Mat distort_x, distort_y;  // remap from the pinhole render to the distorted image; empty = none
  cv::RNG rng;

  bool project(const std::vector<cv::Point3d>& map_points, std::vector<cv::Point2d>& px, const CameraModel& c) const
  {
    px.clear();
    for (const auto& p : map_points)
    {
      const cv::Vec3d q = map_in_optical * cv::Vec3d(p.x, p.y, p.z);
      if (q[2] <= 1e-3)
        return false;
    }
    const cv::Mat D = c.D.empty() ? cv::Mat() : cv::Mat(c.D, true).reshape(1, 1);
    cv::projectPoints(map_points, cv::Vec3d(map_in_optical.rvec()), cv::Vec3d(map_in_optical.translation()),
                      cv::Mat(c.K), D, px);
    return true;
  }

  // Map corners of the whole bitmap (quiet zone included): top-left, top-right, bottom-right,
  // bottom-left of the printed tag.
  std::vector<cv::Point3d> bitmapCorners(const SceneTag& tag) const
  {
    const double e = tag.size * family->totalWidth() / family->widthAtBorder() / 2.0;
    const cv::Vec3d local[4] = { { -e, e, 0 }, { e, e, 0 }, { e, -e, 0 }, { -e, -e, 0 } };
    std::vector<cv::Point3d> out;
    for (const auto& l : local)
    {
      const cv::Vec3d m = tag.tag_in_map * l;
      out.emplace_back(m[0], m[1], m[2]);
    }
    return out;
  }

  void makeFloor()
  {
    const int w = camera.width, h = camera.height;
    // Floor area seen: the image corners' rays on z = 0 (at most 10 m out).
    const cv::Vec3d c = optical_in_map.translation();
    double xmin = 1e9, xmax = -1e9, ymin = 1e9, ymax = -1e9;
    const cv::Matx33d Kinv = pinhole.K.inv();
    for (const auto& px : { cv::Vec3d(0, 0, 1), cv::Vec3d(w, 0, 1), cv::Vec3d(w, h, 1), cv::Vec3d(0, h, 1) })
    {
      const cv::Vec3d ray = optical_in_map.rotation() * (Kinv * px);
      double s = ray[2] < -1e-9 ? -c[2] / ray[2] : 1e9;
      const double horizontal = std::hypot(ray[0], ray[1]);
      if (horizontal > 1e-9)
        s = std::min(s, 10.0 / horizontal);
      const cv::Vec3d p = c + s * ray;
      xmin = std::min(xmin, p[0]);
      xmax = std::max(xmax, p[0]);
      ymin = std::min(ymin, p[1]);
      ymax = std::max(ymax, p[1]);
    }
    xmin -= 0.5;
    ymin -= 0.5;
    xmax += 0.5;
    ymax += 0.5;
    double res = settings.floor_resolution;
    res = std::max(res, std::max(xmax - xmin, ymax - ymin) / kMaxTexture);
    const int tw = std::max(2, static_cast<int>(std::ceil((xmax - xmin) / res)));
    const int th = std::max(2, static_cast<int>(std::ceil((ymax - ymin) / res)));
    // Concrete: a grey base, blotches of a few decimetres, fine grain.
    cv::Mat blotch(std::max(2, th / 64), std::max(2, tw / 64), CV_32FC1);
    rng.fill(blotch, cv::RNG::NORMAL, 0.0, 12.0);
    cv::resize(blotch, blotch, cv::Size(tw, th), 0, 0, cv::INTER_CUBIC);
    cv::Mat grain(th, tw, CV_32FC1);
    rng.fill(grain, cv::RNG::NORMAL, 0.0, 6.0);
    cv::GaussianBlur(grain, grain, cv::Size(0, 0), 1.0);
    cv::Mat grey = blotch + grain + 140.0;
    std::vector<cv::Mat> rgb = { grey * 1.02, grey * 1.0, grey * 0.94 };
    cv::Mat texture;
    cv::merge(rgb, texture);
    // Texture pixel (i, j) centre = floor point (xmin + (i + 0.5) res, ymax - (j + 0.5) res).
    std::vector<cv::Point3d> floor_pts = { { xmin + 0.5 * res, ymax - 0.5 * res, 0 },
                                           { xmin + (tw - 0.5) * res, ymax - 0.5 * res, 0 },
                                           { xmin + (tw - 0.5) * res, ymax - (th - 0.5) * res, 0 },
                                           { xmin + 0.5 * res, ymax - (th - 0.5) * res, 0 } };
    std::vector<cv::Point2d> img_pts;
    floor = cv::Mat(h, w, CV_32FC3, cv::Scalar(90, 90, 95));  // walls, if any are seen
    if (!project(floor_pts, img_pts, pinhole))
      return;
    const std::vector<cv::Point2f> src = { { 0.f, 0.f },
                                           { static_cast<float>(tw - 1), 0.f },
                                           { static_cast<float>(tw - 1), static_cast<float>(th - 1) },
                                           { 0.f, static_cast<float>(th - 1) } };
    std::vector<cv::Point2f> dst;
    for (const auto& p : img_pts)
      dst.emplace_back(static_cast<float>(p.x), static_cast<float>(p.y));
    cv::warpPerspective(texture, floor, cv::getPerspectiveTransform(src, dst), floor.size(), cv::INTER_LINEAR,
                        cv::BORDER_REPLICATE);
  }

  void drawBox(cv::Mat& img, const SceneBox& b) const
  {
    const double l = b.length / 2, wd = b.width / 2;
    std::vector<cv::Point3d> pts;
    for (double z : { 0.0, b.height })
      for (const auto& xy : { cv::Vec2d(l, wd), cv::Vec2d(-l, wd), cv::Vec2d(-l, -wd), cv::Vec2d(l, -wd) })
      {
        const cv::Vec3d m = b.pose_in_map * cv::Vec3d(xy[0], xy[1], z);
        pts.emplace_back(m[0], m[1], m[2]);
      }
    std::vector<cv::Point2d> px;
    if (!project(pts, px, pinhole))
      return;
    const int shift = 4;  // sub-pixel polygon vertices
    auto fixed = [&](const cv::Point2d& p) {
      return cv::Point(cvRound(p.x * (1 << shift)), cvRound(p.y * (1 << shift)));
    };
    std::vector<cv::Point> all, top;
    for (const auto& p : px)
      all.push_back(fixed(p));
    std::vector<cv::Point> hull;
    cv::convexHull(all, hull);
    const cv::Scalar side(b.rgb[0] * 0.55, b.rgb[1] * 0.55, b.rgb[2] * 0.55);
    cv::fillConvexPoly(img, hull, side, cv::LINE_AA, shift);
    for (int i = 4; i < 8; ++i)
      top.push_back(fixed(px[i]));
    cv::fillConvexPoly(img, top, cv::Scalar(b.rgb[0], b.rgb[1], b.rgb[2]), cv::LINE_AA, shift);
  }

  void drawTag(cv::Mat& img, const SceneTag& tag) const
  {
    if (tag.id < 0 || tag.id >= family->size() || !(tag.size > 0.0))
      return;
    std::vector<cv::Point2d> px;
    if (!project(bitmapCorners(tag), px, pinhole))
      return;
    double xmin = 1e9, ymin = 1e9, xmax = -1e9, ymax = -1e9;
    for (const auto& p : px)
    {
      const cv::Point2d e = toEdge(p);
      xmin = std::min(xmin, e.x);
      ymin = std::min(ymin, e.y);
      xmax = std::max(xmax, e.x);
      ymax = std::max(ymax, e.y);
    }
    const int x0 = std::max(0, static_cast<int>(std::floor(xmin)) - 1);
    const int y0 = std::max(0, static_cast<int>(std::floor(ymin)) - 1);
    const int x1 = std::min(img.cols, static_cast<int>(std::ceil(xmax)) + 1);
    const int y1 = std::min(img.rows, static_cast<int>(std::ceil(ymax)) + 1);
    if (x1 <= x0 || y1 <= y0)
      return;
    const int S = settings.supersample;
    const int T = family->totalWidth();
    // Bitmap corners (OpenCV coordinates of the bitmap's outer edges) -> supersampled patch.
    const std::vector<cv::Point2f> src = {
      { -0.5f, -0.5f }, { T - 0.5f, -0.5f }, { T - 0.5f, T - 0.5f }, { -0.5f, T - 0.5f }
    };
    std::vector<cv::Point2f> dst;
    for (const auto& p : px)
    {
      const cv::Point2d e = toEdge(p);
      dst.emplace_back(static_cast<float>((e.x - x0) * S - 0.5), static_cast<float>((e.y - y0) * S - 0.5));
    }
    const cv::Mat H = cv::getPerspectiveTransform(src, dst);
    const cv::Size big((x1 - x0) * S, (y1 - y0) * S);
    cv::Mat bitmap = family->bitmap(tag.id), ink, mask;
    bitmap.convertTo(ink, CV_32FC1, (kTagWhite - kTagBlack) / 255.0, kTagBlack);
    cv::warpPerspective(ink, ink, H, big, cv::INTER_NEAREST, cv::BORDER_CONSTANT, cv::Scalar(0));
    cv::warpPerspective(cv::Mat(T, T, CV_32FC1, cv::Scalar(1.0)), mask, H, big, cv::INTER_NEAREST, cv::BORDER_CONSTANT,
                        cv::Scalar(0));
    cv::resize(ink, ink, cv::Size(x1 - x0, y1 - y0), 0, 0, cv::INTER_AREA);
    cv::resize(mask, mask, cv::Size(x1 - x0, y1 - y0), 0, 0, cv::INTER_AREA);
    cv::Mat roi = img(cv::Rect(x0, y0, x1 - x0, y1 - y0));
    for (int r = 0; r < roi.rows; ++r)
    {
      cv::Vec3f* out = roi.ptr<cv::Vec3f>(r);
      const float* a = mask.ptr<float>(r);
      const float* v = ink.ptr<float>(r);
      for (int c = 0; c < roi.cols; ++c)
      {
        if (a[c] <= 0.f)
          continue;
        // ink holds value * coverage (outside the bitmap it is 0).
        out[c] = out[c] * (1.f - a[c]) + cv::Vec3f(v[c], v[c], v[c]);
      }
    }
  }

  void drawOccluder(cv::Mat& img, double t) const
  {
    const double phase = std::fmod(t, settings.occluder_period) / settings.occluder_period;
    const double w = 0.12 * img.cols;
    const double x = -w + (img.cols + 2 * w) * phase;
    const std::vector<cv::Point> arm = { cv::Point(cvRound(x), -1), cv::Point(cvRound(x + w), -1),
                                         cv::Point(cvRound(x + 0.8 * w), cvRound(0.6 * img.rows)),
                                         cv::Point(cvRound(x + 0.1 * w), cvRound(0.6 * img.rows)) };
    cv::fillConvexPoly(img, arm, cv::Scalar(70, 62, 58), cv::LINE_AA);
    cv::circle(img, cv::Point(cvRound(x + 0.45 * w), cvRound(0.6 * img.rows)), cvRound(0.45 * w),
               cv::Scalar(150, 110, 95), cv::FILLED, cv::LINE_AA);
  }
};

SyntheticCamera::SyntheticCamera(const CameraModel& camera, const cv::Affine3d& optical_in_map,
                                 const SyntheticCameraSettings& settings)
  : impl_(new Impl)
{
  std::string problem = checkCameraModel(camera);
  if (problem.empty())
    problem = checkSettings(settings);
  if (!problem.empty())
    throw TagError(problem);
  Impl& m = *impl_;
  m.camera = camera;
  m.pinhole = camera;
  m.pinhole.D.clear();
  m.optical_in_map = optical_in_map;
  m.map_in_optical = optical_in_map.inv();
  m.settings = settings;
  m.family.reset(new TagFamily(settings.family));
  m.rng = cv::RNG(static_cast<std::uint64_t>(settings.seed) * 2654435761u + 1u);
  m.makeFloor();
  m.ramp_x.create(camera.height, camera.width, CV_32FC1);
  m.ramp_y.create(camera.height, camera.width, CV_32FC1);
  for (int r = 0; r < camera.height; ++r)
    for (int c = 0; c < camera.width; ++c)
    {
      m.ramp_x.at<float>(r, c) = static_cast<float>((c + 0.5) / camera.width - 0.5);
      m.ramp_y.at<float>(r, c) = static_cast<float>((r + 0.5) / camera.height - 0.5);
    }
  if (std::any_of(camera.D.begin(), camera.D.end(), [](double v) { return v != 0.0; }))
  {
    // Each distorted pixel samples the pinhole render where its undistorted ray lands.
    std::vector<cv::Point2f> grid, undistorted;
    for (int r = 0; r < camera.height; ++r)
      for (int c = 0; c < camera.width; ++c)
        grid.emplace_back(static_cast<float>(c), static_cast<float>(r));
    cv::undistortPoints(grid, undistorted, cv::Mat(camera.K), cv::Mat(camera.D, true).reshape(1, 1), cv::noArray(),
                        cv::Mat(camera.K));
    m.distort_x.create(camera.height, camera.width, CV_32FC1);
    m.distort_y.create(camera.height, camera.width, CV_32FC1);
    for (int r = 0, i = 0; r < camera.height; ++r)
      for (int c = 0; c < camera.width; ++c, ++i)
      {
        m.distort_x.at<float>(r, c) = undistorted[i].x;
        m.distort_y.at<float>(r, c) = undistorted[i].y;
      }
  }
}

SyntheticCamera::~SyntheticCamera() = default;

const CameraModel& SyntheticCamera::camera() const
{
  return impl_->camera;
}

const TagFamily& SyntheticCamera::family() const
{
  return *impl_->family;
}

cv::Mat SyntheticCamera::render(const std::vector<SceneBox>& bodies, const std::vector<SceneTag>& tags, double t)
{
  Impl& m = *impl_;
  cv::Mat img = m.floor.clone();
  // Painter's order: farther bodies first.
  std::vector<const SceneBox*> order;
  for (const auto& b : bodies)
    order.push_back(&b);
  const cv::Vec3d eye = m.optical_in_map.translation();
  std::sort(order.begin(), order.end(), [&](const SceneBox* a, const SceneBox* b) {
    return cv::norm(a->pose_in_map.translation() - eye) > cv::norm(b->pose_in_map.translation() - eye);
  });
  for (const SceneBox* b : order)
    m.drawBox(img, *b);
  // Tags sit on the bodies' tops, above every body (bodies that overlap, as mock robots can,
  // do not hide each other's tags); of two tags in one place the higher one is seen.
  std::vector<const SceneTag*> by_height;
  for (const auto& t : tags)
    by_height.push_back(&t);
  std::stable_sort(by_height.begin(), by_height.end(), [](const SceneTag* a, const SceneTag* b) {
    return a->tag_in_map.translation()[2] < b->tag_in_map.translation()[2];
  });
  for (const SceneTag* t : by_height)
    m.drawTag(img, *t);
  if (m.settings.occluder)
    m.drawOccluder(img, t);
  const double a = m.settings.lighting_amplitude;
  if (a > 0.0)
  {
    const double w = 2.0 * M_PI * t / m.settings.lighting_period;
    cv::Mat gain = m.ramp_x * (a * std::cos(0.5 * w)) + m.ramp_y * (a * std::sin(0.5 * w));
    gain += 1.0 + a * std::sin(w);
    cv::Mat gain3;
    cv::merge(std::vector<cv::Mat>{ gain, gain, gain }, gain3);
    cv::multiply(img, gain3, img);
  }
  if (m.settings.blur_sigma > 0.0)
    cv::GaussianBlur(img, img, cv::Size(0, 0), m.settings.blur_sigma);
  if (m.settings.noise_sigma > 0.0)
  {
    cv::Mat noise(img.size(), CV_32FC3);
    m.rng.fill(noise, cv::RNG::NORMAL, 0.0, m.settings.noise_sigma);
    img += noise;
  }
  if (!m.distort_x.empty())
    cv::remap(img, img, m.distort_x, m.distort_y, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  cv::Mat out;
  img.convertTo(out, CV_8UC3);
  return out;
}

bool SyntheticCamera::idealCorners(const SceneTag& tag, std::array<cv::Point2d, 4>& corners) const
{
  const auto local = tagCorners(tag.size);
  std::vector<cv::Point3d> pts;
  for (const auto& l : local)
  {
    const cv::Vec3d m = tag.tag_in_map * cv::Vec3d(l.x, l.y, l.z);
    pts.emplace_back(m[0], m[1], m[2]);
  }
  std::vector<cv::Point2d> px;
  if (!impl_->project(pts, px, impl_->camera))
    return false;
  for (int i = 0; i < 4; ++i)
    corners[i] = px[i];
  return true;
}

bool SyntheticCamera::inView(const SceneTag& tag) const
{
  std::vector<cv::Point2d> px;
  if (!impl_->project(impl_->bitmapCorners(tag), px, impl_->camera))
    return false;
  for (const auto& p : px)
    if (p.x < 0 || p.y < 0 || p.x > impl_->camera.width - 1 || p.y > impl_->camera.height - 1)
      return false;
  return true;
}

}  // namespace factory_perception
