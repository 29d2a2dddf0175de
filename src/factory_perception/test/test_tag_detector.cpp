// Detection on images of the synthetic camera: every family, no tags, small tags, and the
// image boundary (corrupt images are error results, not crashes).
#include <gtest/gtest.h>

#include <random>
#include <set>

#include "factory_perception/camera_image.h"
#include "factory_perception/synthetic_camera.h"
#include "factory_perception/tag_detector.h"
#include "tag_test_scene.h"

using namespace factory_perception;
using namespace factory_perception::testing;

namespace
{
RawImage view(const cv::Mat& m, const std::string& encoding)
{
  RawImage r;
  r.width = m.cols;
  r.height = m.rows;
  r.step = m.step[0];
  r.encoding = encoding;
  r.data = m.ptr();
  r.size = m.step[0] * m.rows;
  return r;
}
}  // namespace

class EveryFamily : public ::testing::TestWithParam<std::string>
{
};

TEST_P(EveryFamily, FindsEveryTagWithItsIdAndCorners)
{
  SyntheticCameraSettings ss;
  ss.family = GetParam();
  ss.seed = 7;
  SyntheticCamera cam(mockCamera(), mockOptical(), ss);
  TagDetectorSettings ds;
  ds.family = GetParam();
  ds.max_hamming = 0;
  TagDetector det(ds);
  std::mt19937 rng(3);
  for (int frame = 0; frame < 3; ++frame)
  {
    const Scene s = randomScene(rng, 8, 2 * frame);
    const auto found = det.detect(gray(cam.render(s.boxes, s.tags, frame)));
    std::set<int> ids;
    for (const auto& d : found)
    {
      ids.insert(d.id);
      const auto it = std::find_if(s.tags.begin(), s.tags.end(), [&](const SceneTag& t) { return t.id == d.id; });
      ASSERT_NE(it, s.tags.end()) << GetParam() << ": phantom tag " << d.id;
      std::array<cv::Point2d, 4> ideal;
      ASSERT_TRUE(cam.idealCorners(*it, ideal));
      for (int k = 0; k < 4; ++k)
        EXPECT_LT(cv::norm(apriltagToOpenCv(d.corners[k]) - ideal[k]), 0.35)
            << GetParam() << " tag " << d.id << " corner " << k;
    }
    EXPECT_EQ(ids.size(), s.tags.size()) << GetParam() << " frame " << frame;
  }
}

INSTANTIATE_TEST_CASE_P(Families, EveryFamily, ::testing::ValuesIn(supportedFamilies()));

TEST(TagDetector, NoTagsGivesNothing)
{
  SyntheticCamera cam(mockCamera(), mockOptical());
  std::mt19937 rng(5);
  Scene robots = randomScene(rng, 5);
  TagDetector det(TagDetectorSettings{});
  // The robots' bodies without their tags: dark boxes on the floor are no tags.
  EXPECT_TRUE(det.detect(gray(cam.render(robots.boxes, {}, 0.0))).empty());
  EXPECT_TRUE(det.detect(cv::Mat(480, 640, CV_8UC1, cv::Scalar(0))).empty());
}

TEST(TagDetector, FullResolutionFindsTwentyPixelTags)
{
  // 20 px: a 0.12 m tag seen from 3 m with f = 500 px.
  const cv::Affine3d optical = mockCameraBody(1.25, 0.75, 3.0 + kTagHeight) * opticalInBody();
  SyntheticCameraSettings ss;
  ss.seed = 11;
  SyntheticCamera cam(mockCamera(), optical, ss);
  std::mt19937 rng(9);
  const Scene s = randomScene(rng, 6);
  std::array<cv::Point2d, 4> c;
  ASSERT_TRUE(cam.idealCorners(s.tags[0], c));
  EXPECT_NEAR(cv::norm(c[1] - c[0]), 20.0, 0.5);
  const cv::Mat g = gray(cam.render(s.boxes, s.tags, 0.0));
  TagDetectorSettings full;
  full.quad_decimate = 1.0;
  EXPECT_EQ(TagDetector(full).detect(g).size(), s.tags.size());
  TagDetectorSettings coarse;
  coarse.quad_decimate = 4.0;  // why detect_tags works at full resolution by default
  EXPECT_LT(TagDetector(coarse).detect(g).size(), s.tags.size());
}

TEST(TagDetector, CorruptImagesAreErrorResults)
{
  TagDetector det(TagDetectorSettings{});
  const cv::Mat rgb(48, 64, CV_8UC3, cv::Scalar(10, 20, 30));
  RawImage ok = view(rgb, "rgb8");
  EXPECT_TRUE(det.detect(ok).ok);

  RawImage short_step = ok;
  short_step.step = 64 * 3 - 1;
  DetectionResult r = det.detect(short_step);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("step 191 bytes < width 64 x 3 bytes (rgb8)"), std::string::npos) << r.error;

  RawImage truncated = ok;
  truncated.size = ok.size - 10;
  r = det.detect(truncated);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("needs 9216"), std::string::npos) << r.error;

  RawImage encoding = ok;
  encoding.encoding = "yuv422";
  r = det.detect(encoding);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("encoding 'yuv422' is not supported"), std::string::npos) << r.error;

  RawImage empty = ok;
  empty.width = 0;
  EXPECT_NE(det.detect(empty).error.find("size 0x48"), std::string::npos);
  RawImage huge = ok;
  huge.width = 100000;
  EXPECT_FALSE(det.detect(huge).ok);
  RawImage null = ok;
  null.data = nullptr;
  EXPECT_FALSE(det.detect(null).ok);
  RawImage odd16 = ok;
  odd16.encoding = "mono16";
  odd16.step = 129;
  EXPECT_NE(det.detect(odd16).error.find("odd"), std::string::npos);
  EXPECT_THROW(toGray(short_step), TagError);
}

TEST(TagDetector, ImagesTooSmallForLibapriltagAreRefusedNotCrashed)
{
  // libapriltag 3.3 reads outside its buffers (SIGSEGV) when the image it detects quads in is
  // under 3 px tall: 1-2 px at full resolution, 3-4 px at decimation 2.
  EXPECT_EQ(minimumImageSide(1.0), 3);
  EXPECT_EQ(minimumImageSide(2.0), 5);
  EXPECT_EQ(minimumImageSide(1.5), 6);
  EXPECT_EQ(minimumImageSide(4.0), 9);
  for (double decimate : { 1.0, 1.5, 2.0, 3.0, 4.0 })
  {
    TagDetectorSettings s;
    s.quad_decimate = decimate;
    const TagDetector detector(s);
    const int min_side = detector.minimumImageSide();
    for (int tall = 1; tall < min_side; ++tall)
    {
      const cv::Mat small(tall, 50, CV_8UC1, cv::Scalar(0));
      EXPECT_THROW(detector.detect(small), TagError) << decimate << " " << tall;
      RawImage raw{ 50, tall, 50, "mono8", small.ptr(), small.total() };
      const DetectionResult r = detector.detect(raw);
      EXPECT_FALSE(r.ok);
      EXPECT_NE(r.error.find("too small for tag detection"), std::string::npos) << r.error;
    }
    // The smallest accepted size runs (a crash here would end the test binary).
    for (int fill : { 0, 255 })
      EXPECT_TRUE(detector.detect(cv::Mat(min_side, 50, CV_8UC1, cv::Scalar(fill))).empty());
  }
}

TEST(TagDetector, DecodingDefaultsArePerFamily)
{
  EXPECT_EQ(familyDecoding("tag16h5").max_hamming, 0);
  EXPECT_GT(familyDecoding("tag16h5").min_decision_margin, 0.0);
  for (const std::string& f : supportedFamilies())
  {
    TagDetectorSettings s;
    s.family = f;
    s.max_hamming = familyDecoding(f).max_hamming;
    s.min_decision_margin = familyDecoding(f).min_decision_margin;
    EXPECT_EQ(checkSettings(s), "") << f;
  }
}

TEST(CameraImage, EncodingsConvertToTheSameGrey)
{
  cv::Mat rgb(4, 5, CV_8UC3, cv::Scalar(200, 100, 20));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  const cv::Mat a = toGray(view(rgb, "rgb8")), b = toGray(view(bgr, "bgr8"));
  EXPECT_EQ(cv::countNonZero(a != b), 0);
  // Red-heavy pixel: 0.299 R + 0.587 G + 0.114 B.
  EXPECT_NEAR(a.at<uint8_t>(0, 0), 0.299 * 200 + 0.587 * 100 + 0.114 * 20, 1.0);
  const cv::Mat back = toRgb(view(bgr, "bgr8"));
  EXPECT_EQ(back.at<cv::Vec3b>(0, 0), cv::Vec3b(200, 100, 20));
  cv::Mat mono16(4, 5, CV_16UC1, cv::Scalar(256 * 77));
  EXPECT_EQ(toGray(view(mono16, "mono16")).at<uint8_t>(1, 1), 77);
}

TEST(TagDetector, BadSettingsAreNamed)
{
  TagDetectorSettings s;
  s.family = "tag99h1";
  try
  {
    TagDetector d(s);
    FAIL() << "accepted an unknown family";
  }
  catch (const TagError& e)
  {
    EXPECT_NE(std::string(e.what()).find("use one of tag36h11, tag25h9, tag16h5, tagStandard41h12"), std::string::npos);
  }
  s = TagDetectorSettings{};
  s.quad_decimate = 0.5;
  EXPECT_NE(checkSettings(s).find("quad_decimate: 0.5"), std::string::npos);
  s = TagDetectorSettings{};
  s.max_hamming = 3;
  EXPECT_NE(checkSettings(s).find("max_hamming"), std::string::npos);
  EXPECT_EQ(checkSettings(TagDetectorSettings{}), "");
}

TEST(TagFamily, BitmapsComeFromTheFamily)
{
  TagFamily f("tag36h11");
  EXPECT_EQ(f.size(), 587);
  EXPECT_EQ(f.totalWidth(), 10);
  EXPECT_EQ(f.widthAtBorder(), 8);
  const cv::Mat b0 = f.bitmap(0), b1 = f.bitmap(1);
  ASSERT_EQ(b0.rows, 10);
  EXPECT_EQ(cv::countNonZero(b0 != b1) > 0, true);
  // White quiet zone outside, black border inside it.
  EXPECT_EQ(b0.at<uint8_t>(0, 0), 255);
  EXPECT_EQ(b0.at<uint8_t>(1, 1), 0);
  EXPECT_EQ(b0.at<uint8_t>(8, 5), 0);
  EXPECT_THROW(f.bitmap(587), TagError);
  EXPECT_THROW(TagFamily("nope"), TagError);
}

int main(int argc, char** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
