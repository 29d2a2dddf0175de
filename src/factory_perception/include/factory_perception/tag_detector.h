// AprilTag detection (ROS-free): libapriltag 3.3 behind a settings struct, and the family
// data (the real tag bitmaps) the synthetic camera renders.
#ifndef FACTORY_PERCEPTION_TAG_DETECTOR_H
#define FACTORY_PERCEPTION_TAG_DETECTOR_H

#include <array>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "factory_perception/camera_image.h"

struct apriltag_family;

namespace factory_perception
{
// tag36h11 (default), tag25h9, tag16h5, tagStandard41h12.
const std::vector<std::string>& supportedFamilies();

// One libapriltag family, created and destroyed with it.
class TagFamily
{
public:
  explicit TagFamily(const std::string& name);  // TagError for an unknown name
  ~TagFamily();
  TagFamily(const TagFamily&) = delete;
  TagFamily& operator=(const TagFamily&) = delete;

  const std::string& name() const { return name_; }
  int size() const;           // number of codes: ids 0..size()-1
  int totalWidth() const;     // [bits] bitmap side, white quiet zone included
  int widthAtBorder() const;  // [bits] side of the square whose corners are detected (the tag size)
  // The family's own bitmap of tag `id` (libapriltag's apriltag_to_image): CV_8UC1, 0 or 255,
  // totalWidth() pixels a side, row 0 at the top of the printed tag.
  cv::Mat bitmap(int id) const;
  apriltag_family* raw() const { return family_; }

private:
  std::string name_;
  apriltag_family* family_ = nullptr;
  void (*destroy_)(apriltag_family*) = nullptr;
};

struct TagDetectorSettings
{
  std::string family = "tag36h11";
  double quad_decimate = 2.0;  // detect quads at 1/decimate resolution (1 = full)
  double quad_sigma = 0.0;     // [px] Gaussian blur before quad detection
  bool refine_edges = true;    // snap decimated quad edges to full-resolution gradients
  int nthreads = 1;
  double decode_sharpening = 0.25;
  int max_hamming = 1;               // bits the decoder may correct, 0..2
  double min_decision_margin = 0.0;  // detections below are dropped
};
// Decoding that keeps false tags out, per family: a family with few bits between its codes
// (tag16h5: 5) turns texture into tags when the decoder may correct bits, so it corrects none
// and needs a clear margin. The tools' and the node's defaults; docs/perception.md has the table.
struct FamilyDecoding
{
  int max_hamming = 1;
  double min_decision_margin = 0.0;
};
// The defaults for a supported family (tag36h11's for an unknown name: checkSettings names it).
FamilyDecoding familyDecoding(const std::string& family);

// "" if usable; else the setting, the rule and what was found.
std::string checkSettings(const TagDetectorSettings& settings);

// The smallest image side libapriltag 3.3 survives at this decimation: its quad detection
// reads outside its buffers (SIGSEGV) when the decimated image is under 3 px tall (a 1 or 2 px
// tall image at full resolution). Both sides are held to it; no tag fits in less anyway.
int minimumImageSide(double quad_decimate);

struct TagDetection
{
  int id = -1;
  int hamming = 0;
  double decision_margin = 0.0;
  // libapriltag's corners, unchanged: counter-clockwise in the image starting at the printed
  // tag's bottom-left, pixel (i, j) covering [i, i+1) x [j, j+1).
  std::array<cv::Point2d, 4> corners;
  cv::Point2d centre;
};

// OpenCV and camera_info put pixel centres at integer coordinates; libapriltag at +0.5.
cv::Point2d apriltagToOpenCv(const cv::Point2d& p);

struct DetectionResult
{
  bool ok = false;
  std::string error;  // why the image could not be read (checkImage)
  std::vector<TagDetection> detections;
};

// One libapriltag detector. detect() uses its internal buffers: one detector per thread.
class TagDetector
{
public:
  explicit TagDetector(const TagDetectorSettings& settings);  // TagError for bad settings
  ~TagDetector();
  TagDetector(const TagDetector&) = delete;
  TagDetector& operator=(const TagDetector&) = delete;

  const TagDetectorSettings& settings() const { return settings_; }
  const TagFamily& family() const { return *family_; }
  int minimumImageSide() const;

  // gray: CV_8UC1, each side at least minimumImageSide() (TagError otherwise). Sorted by id.
  std::vector<TagDetection> detect(const cv::Mat& gray) const;
  // "" if detect() can take the image: checkImage, then each side at least minimumImageSide().
  std::string checkInput(const RawImage& image) const;
  // Checks the image first: a bad one is an error result, never an exception.
  DetectionResult detect(const RawImage& image) const;

private:
  TagDetectorSettings settings_;
  std::unique_ptr<TagFamily> family_;
  struct Detector;
  std::unique_ptr<Detector> detector_;
};

}  // namespace factory_perception

#endif  // FACTORY_PERCEPTION_TAG_DETECTOR_H
