// Patch extraction: inside the image, at the borders and corners, fully
// outside, the patch-to-image transform, and the YUYV conversion.
#include <cmath>
#include <cstdio>
#include <cstring>

#include <opencv2/imgproc.hpp>

#include "../common/Check.h"
#include "SyntheticScene.h"
#include "eeball/perception/PatchExtractor.h"
#include "eeball/image/YuyvConversion.h"

using namespace eeball;

namespace
{
cv::Mat testRgb()
{
  // smooth colours (chroma subsampling leaves them intact), 640 x 480
  cv::Mat rgb(480, 640, CV_8UC3);
  for(int y = 0; y < 480; ++y)
    for(int x = 0; x < 640; ++x)
      rgb.at<cv::Vec3b>(y, x) = cv::Vec3b(static_cast<uint8_t>(40 + x / 4), static_cast<uint8_t>(30 + y / 3),
                                          static_cast<uint8_t>(100));
  return rgb;
}

cv::Vec3b px(const BallPatch& p, int x, int y)
{
  const uint8_t* q = p.rgb.data() + (y * 32 + x) * 3;
  return cv::Vec3b(q[0], q[1], q[2]);
}

void conversion()
{
  const cv::Mat rgb = testRgb();
  cv::Mat yuyv, back;
  rgbToYuyv(rgb, yuyv);
  CHECK(yuyv.type() == CV_8UC2 && yuyv.cols == 640 && yuyv.rows == 480);
  yuyvToRgb(yuyv, back);
  std::printf("rgb -> yuyv -> rgb: max error %.0f\n", cv::norm(rgb, back, cv::NORM_INF));
  CHECK(cv::norm(rgb, back, cv::NORM_INF) <= 4);
  // the same as OpenCV's per-pixel RGB -> YCrCb (JPEG YCbCr) with the pair's chroma averaged
  cv::Mat ycrcb;
  cv::cvtColor(rgb, ycrcb, cv::COLOR_RGB2YCrCb);
  const cv::Vec3b a = ycrcb.at<cv::Vec3b>(10, 20), b = ycrcb.at<cv::Vec3b>(10, 21);
  const uint8_t* q = yuyv.ptr<uint8_t>(10) + 40;
  CHECK(q[0] == a[0] && q[2] == b[0]);
  CHECK(q[1] == (a[2] + b[2] + 1) / 2 && q[3] == (a[1] + b[1] + 1) / 2);  // U = Cb, V = Cr
  cv::Mat bgr, yuyv2;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  bgrToYuyv(bgr, yuyv2);
  CHECK(cv::norm(yuyv, yuyv2, cv::NORM_INF) <= 1);
  CHECK(!testing_support::thrownMessage([&] { rgbToYuyv(cv::Mat(4, 5, CV_8UC3), yuyv); }).empty());
}

void inside()
{
  const cv::Mat rgb = testRgb();
  const Image img = synthetic::toImage(rgb);
  cv::Mat ref;
  yuyvToRgb(img.yuyv, ref);
  PatchExtractor ex;
  BallPatch p;
  // 32 px box: a plain copy
  ex.extractBox(img, 101, 50, 32, p);
  CHECK(p.originX == 101 && p.originY == 50 && p.size == 32);
  CHECK(px(p, 0, 0) == ref.at<cv::Vec3b>(50, 101));
  CHECK(px(p, 31, 31) == ref.at<cv::Vec3b>(81, 132));
  // 64 px box: area average of 2x2 blocks
  ex.extractBox(img, 200, 100, 64, p);
  for(int c = 0; c < 3; ++c)
  {
    const double mean = (ref.at<cv::Vec3b>(110, 220)[c] + ref.at<cv::Vec3b>(110, 221)[c] +
                         ref.at<cv::Vec3b>(111, 220)[c] + ref.at<cv::Vec3b>(111, 221)[c]) / 4.0;
    CHECK_NEAR(px(p, 10, 5)[c], mean, 1.0);
  }
  // transform: patch pixel centre (10.5, 5.5) is image (221, 111)
  CHECK_NEAR(p.toImageX(10.5f), 221.0, 1e-4);
  CHECK_NEAR(p.toImageY(5.5f), 111.0, 1e-4);
  CHECK_NEAR(p.toPatchX(p.toImageX(7.25f)), 7.25, 1e-4);
  // candidates: box side 2 * 1.5 * radius, centred
  BallCandidates cands;
  cands.candidates.push_back({320.f, 240.f, 10.f, 1.f, BallCandidate::Source::scanline});
  cands.candidates.push_back({100.f, 100.f, 3.f, 0.5f, BallCandidate::Source::scanline});
  BallPatches patches;
  ex.extract(img, cands, patches);
  CHECK(patches.patches.size() == 2);
  CHECK_NEAR(patches.patches[0].size, 30, 1e-6);
  CHECK_NEAR(patches.patches[0].originX + patches.patches[0].size / 2, 320, 0.5);
  CHECK_NEAR(patches.patches[0].toImageX(16), 320, 0.5);
  CHECK_NEAR(patches.patches[1].size, 9, 1e-6);
  CHECK(patches.patches[1].candidateIndex == 1);
  CHECK(reinterpret_cast<uintptr_t>(patches.patches[0].rgb.data()) % 32 == 0);
  CHECK(reinterpret_cast<uintptr_t>(patches.patches[1].rgb.data()) % 32 == 0);
  // capacity is reused
  const BallPatch* before = patches.patches.data();
  cands.candidates.pop_back();
  ex.extract(img, cands, patches);
  CHECK(patches.patches.size() == 1 && patches.patches.data() == before);
}

void borders()
{
  const cv::Mat rgb = testRgb();
  const Image img = synthetic::toImage(rgb);
  cv::Mat ref;
  yuyvToRgb(img.yuyv, ref);
  PatchExtractor ex;
  BallPatch p;
  const cv::Vec3b grey(128, 128, 128);
  // top-left corner, half outside in both directions: the outer quadrants are grey
  ex.extractBox(img, -16, -16, 32, p);
  CHECK(px(p, 0, 0) == grey && px(p, 15, 15) == grey && px(p, 31, 0) == grey && px(p, 0, 31) == grey);
  CHECK(px(p, 16, 16) == ref.at<cv::Vec3b>(0, 0));
  CHECK(px(p, 31, 31) == ref.at<cv::Vec3b>(15, 15));
  // bottom-right corner
  ex.extractBox(img, 640 - 10, 480 - 20, 32, p);
  CHECK(px(p, 9, 19) == ref.at<cv::Vec3b>(479, 639));
  CHECK(px(p, 10, 0) == grey && px(p, 0, 20) == grey && px(p, 31, 31) == grey);
  // odd origin at the left border (YUYV pixel pairs)
  ex.extractBox(img, -3, 100, 32, p);
  CHECK(px(p, 2, 0) == grey && px(p, 3, 0) == ref.at<cv::Vec3b>(100, 0) && px(p, 4, 5) == ref.at<cv::Vec3b>(105, 1));
  ex.extractBox(img, 611, 100, 32, p);  // right border, odd start: image columns 611..639, then 3 outside
  CHECK(px(p, 0, 0) == ref.at<cv::Vec3b>(100, 611) && px(p, 28, 0) == ref.at<cv::Vec3b>(100, 639));
  CHECK(px(p, 29, 0) == grey && px(p, 31, 7) == grey);
  // larger than the image and fully outside
  ex.extractBox(img, -1000, -1000, 3000, p);
  CHECK(px(p, 0, 0) == grey && px(p, 31, 31) == grey);
  ex.extractBox(img, 700, 10, 40, p);
  for(int y = 0; y < 32; ++y)
    for(int x = 0; x < 32; ++x)
      CHECK(px(p, x, y) == grey);
  // configurable fill; a candidate centred on the corner pixel
  ex.params.fillValue = 0;
  BallCandidates cands;
  cands.candidates.push_back({0.f, 0.f, 8.f, 1.f, BallCandidate::Source::scanline});
  cands.candidates.push_back({640.f, 480.f, 30.f, 1.f, BallCandidate::Source::scanline});
  BallPatches patches;
  ex.extract(img, cands, patches);
  CHECK(patches.patches.size() == 2);
  CHECK(px(patches.patches[0], 0, 0) == cv::Vec3b(0, 0, 0));
  CHECK(px(patches.patches[0], 31, 31) != cv::Vec3b(0, 0, 0));
  CHECK(px(patches.patches[1], 31, 31) == cv::Vec3b(0, 0, 0));
  CHECK(px(patches.patches[1], 0, 0) != cv::Vec3b(0, 0, 0));
  CHECK_NEAR(patches.patches[1].toImageX(16), 640, 0.5);
  // a non-finite radius does not crash
  cands.candidates[0].radius = std::nanf("");
  ex.extract(img, cands, patches);
  CHECK(patches.patches.size() == 2);
}
}  // namespace

int main(int argc, char** argv)
{
  const testing_support::Cases cases = {
      {"conversion", conversion},
      {"inside", inside},
      {"borders", borders}};
  return testing_support::runCases(argc, argv, cases);
}
