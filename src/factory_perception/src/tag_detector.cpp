#include "factory_perception/tag_detector.h"

#include <algorithm>
#include <sstream>

extern "C" {
#include <apriltag.h>
#include <tag16h5.h>
#include <tag25h9.h>
#include <tag36h11.h>
#include <tagStandard41h12.h>
}

namespace factory_perception
{
namespace
{
struct FamilyEntry
{
  const char* name;
  apriltag_family_t* (*create)();
  void (*destroy)(apriltag_family_t*);
  FamilyDecoding decoding;  // see familyDecoding()
};

// Measured on 640x480 renders (tags of 24..64 px, blur 0.8 px, noise 8 grey levels): real tags
// score margins of 165..180; tag16h5 at hamming 2 finds 9 false tags in 40 random-block images
// with margins up to 157 and none at hamming 0 or 1. So hamming keeps look-alikes out; the
// margin drops the faint ones.
const FamilyEntry kFamilies[] = {
  { "tag36h11", tag36h11_create, tag36h11_destroy, { 1, 20.0 } },
  { "tag25h9", tag25h9_create, tag25h9_destroy, { 1, 30.0 } },
  { "tag16h5", tag16h5_create, tag16h5_destroy, { 0, 40.0 } },
  { "tagStandard41h12", tagStandard41h12_create, tagStandard41h12_destroy, { 1, 20.0 } },
};

std::string familyList()
{
  std::string s;
  for (const auto& f : kFamilies)
    s += (s.empty() ? "" : ", ") + std::string(f.name);
  return s;
}
}  // namespace

FamilyDecoding familyDecoding(const std::string& family)
{
  for (const auto& f : kFamilies)
    if (family == f.name)
      return f.decoding;
  return kFamilies[0].decoding;
}

const std::vector<std::string>& supportedFamilies()
{
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const auto& f : kFamilies)
      n.push_back(f.name);
    return n;
  }();
  return names;
}

TagFamily::TagFamily(const std::string& name) : name_(name)
{
  for (const auto& f : kFamilies)
    if (name == f.name)
    {
      family_ = f.create();
      destroy_ = f.destroy;
      return;
    }
  throw TagError("family '" + name + "' is not supported; use one of " + familyList());
}

TagFamily::~TagFamily()
{
  if (family_)
    destroy_(family_);
}

int TagFamily::size() const
{
  return static_cast<int>(family_->ncodes);
}

int TagFamily::totalWidth() const
{
  return family_->total_width;
}

int TagFamily::widthAtBorder() const
{
  return family_->width_at_border;
}

cv::Mat TagFamily::bitmap(int id) const
{
  if (id < 0 || id >= size())
    throw TagError(name_ + ": tag id " + std::to_string(id) + " does not exist (ids 0.." + std::to_string(size() - 1) +
                   ")");
  image_u8_t* im = apriltag_to_image(family_, id);
  cv::Mat view(im->height, im->width, CV_8UC1, im->buf, im->stride);
  cv::Mat copy = view.clone();
  image_u8_destroy(im);
  return copy;
}

std::string checkSettings(const TagDetectorSettings& s)
{
  std::ostringstream out;
  if (std::find(supportedFamilies().begin(), supportedFamilies().end(), s.family) == supportedFamilies().end())
    out << "family: '" << s.family << "' is not supported; use one of " << familyList();
  else if (!(s.quad_decimate >= 1.0 && s.quad_decimate <= 8.0))
    out << "quad_decimate: " << s.quad_decimate << " is outside 1..8 (1 = full resolution)";
  else if (!(s.quad_sigma >= 0.0 && s.quad_sigma <= 10.0))
    out << "quad_sigma: " << s.quad_sigma << " is outside 0..10 px";
  else if (s.nthreads < 1 || s.nthreads > 64)
    out << "nthreads: " << s.nthreads << " is outside 1..64";
  else if (!(s.decode_sharpening >= 0.0 && s.decode_sharpening <= 10.0))
    out << "decode_sharpening: " << s.decode_sharpening << " is outside 0..10";
  else if (s.max_hamming < 0 || s.max_hamming > 2)
    out << "max_hamming: " << s.max_hamming << " is outside 0..2 (bits corrected)";
  else if (!(s.min_decision_margin >= 0.0))
    out << "min_decision_margin: " << s.min_decision_margin << " must be >= 0";
  return out.str();
}

int minimumImageSide(double quad_decimate)
{
  // libapriltag's image_u8_decimate: 1.5 keeps 2 of every 3 pixels, else factor (int) D
  // keeps 1 + (n - 1) / factor.
  const int factor = std::max(1, int(quad_decimate));
  auto decimated = [&](int side) { return quad_decimate == 1.5 ? side / 3 * 2 : 1 + (side - 1) / factor; };
  int side = 3;
  while (decimated(side) < 3)
    ++side;
  return side;
}

cv::Point2d apriltagToOpenCv(const cv::Point2d& p)
{
  return cv::Point2d(p.x - 0.5, p.y - 0.5);
}

struct TagDetector::Detector
{
  apriltag_detector_t* td = nullptr;
  ~Detector()
  {
    if (td)
      apriltag_detector_destroy(td);
  }
};

TagDetector::TagDetector(const TagDetectorSettings& settings) : settings_(settings)
{
  const std::string problem = checkSettings(settings);
  if (!problem.empty())
    throw TagError(problem);
  family_.reset(new TagFamily(settings.family));
  detector_.reset(new Detector);
  detector_->td = apriltag_detector_create();
  apriltag_detector_t* td = detector_->td;
  apriltag_detector_add_family_bits(td, family_->raw(), settings.max_hamming);
  td->quad_decimate = static_cast<float>(settings.quad_decimate);
  td->quad_sigma = static_cast<float>(settings.quad_sigma);
  td->refine_edges = settings.refine_edges;
  td->nthreads = settings.nthreads;
  td->decode_sharpening = settings.decode_sharpening;
  td->debug = false;
}

TagDetector::~TagDetector()
{
  // The detector refers to the family: destroy it first.
  detector_.reset();
  family_.reset();
}

std::vector<TagDetection> TagDetector::detect(const cv::Mat& gray) const
{
  if (gray.type() != CV_8UC1 || gray.empty())
    throw TagError("detect: needs a non-empty 8-bit single-channel image");
  const int min_side = minimumImageSide();
  if (gray.cols < min_side || gray.rows < min_side)
    throw TagError("image of " + std::to_string(gray.cols) + "x" + std::to_string(gray.rows) +
                   " px is too small: each side must be at least " + std::to_string(min_side) +
                   " px at quad_decimate " + std::to_string(settings_.quad_decimate).substr(0, 4));
  image_u8_t im = { gray.cols, gray.rows, static_cast<int32_t>(gray.step[0]), const_cast<uint8_t*>(gray.ptr()) };
  zarray_t* found = apriltag_detector_detect(detector_->td, &im);
  std::vector<TagDetection> out;
  for (int i = 0; i < zarray_size(found); ++i)
  {
    apriltag_detection_t* det = nullptr;
    zarray_get(found, i, &det);
    if (det->decision_margin < settings_.min_decision_margin)
      continue;
    TagDetection d;
    d.id = det->id;
    d.hamming = det->hamming;
    d.decision_margin = det->decision_margin;
    for (int k = 0; k < 4; ++k)
      d.corners[k] = cv::Point2d(det->p[k][0], det->p[k][1]);
    d.centre = cv::Point2d(det->c[0], det->c[1]);
    out.push_back(d);
  }
  apriltag_detections_destroy(found);
  std::sort(out.begin(), out.end(), [](const TagDetection& a, const TagDetection& b) {
    return a.id < b.id || (a.id == b.id && a.centre.x < b.centre.x);
  });
  return out;
}

int TagDetector::minimumImageSide() const
{
  return factory_perception::minimumImageSide(settings_.quad_decimate);
}

std::string TagDetector::checkInput(const RawImage& image) const
{
  const std::string bad = checkImage(image);
  const int min_side = minimumImageSide();
  if (bad.empty() && (image.width < min_side || image.height < min_side))
    return "size " + std::to_string(image.width) + "x" + std::to_string(image.height) +
           " is too small for tag detection (each side at least " + std::to_string(min_side) +
           " px at this quad_decimate)";
  return bad;
}

DetectionResult TagDetector::detect(const RawImage& image) const
{
  DetectionResult r;
  r.error = checkInput(image);
  if (!r.error.empty())
    return r;
  r.detections = detect(toGray(image));
  r.ok = true;
  return r;
}

}  // namespace factory_perception
