// Patch extraction: inside the image, at the borders and corners, fully
// outside, the patch-to-image transform, and the YUYV conversion.
#include <cmath>
#include <cstdio>
#include <cstring>

#include <opencv2/imgproc.hpp>

#include "../common/Check.h"
#include "SyntheticScene.h"
#include "eeball/perception/PatchExtractor.h"
#include "eeball/perception/PatchKernels.h"
#include "eeball/image/Nv12Conversion.h"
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
/// An NV12 image of w x h (noise, or blurred noise) inside a buffer with padded rows (stride
/// w + 10), and the YUYV image of the same pixels (each block's chroma on both rows).
struct Nv12Pair
{
  std::vector<uint8_t> buffer;
  Image nv12, yuyv;
};
Nv12Pair nv12Pair(int w, int h, bool smooth, uint64_t seed)
{
  cv::RNG rng(seed);
  cv::Mat bgr(h, w, CV_8UC3);
  rng.fill(bgr, cv::RNG::UNIFORM, 0, 256);
  if(smooth)
    cv::GaussianBlur(bgr, bgr, cv::Size(0, 0), 2.0);
  Nv12Planes planes;
  bgrToNv12(bgr, planes);
  if(!smooth)
  {
    rng.fill(planes.y, cv::RNG::UNIFORM, 0, 256);  // noise in every plane: every rounding case
    rng.fill(planes.uv, cv::RNG::UNIFORM, 0, 256);
  }
  Nv12Pair p;
  const int stride = w + 10;
  p.buffer.assign(static_cast<size_t>(stride) * h * 3 / 2, 0xEE);
  Nv12Planes view = nv12View(p.buffer.data(), w, h, static_cast<size_t>(stride));
  planes.y.copyTo(view.y);
  planes.uv.copyTo(view.uv);
  CHECK(view.y.data == p.buffer.data() && view.uv.data == p.buffer.data() + static_cast<size_t>(stride) * h);
  p.nv12.setNv12(view.y, view.uv);
  p.nv12.valid = true;
  cv::Mat packed;
  nv12ToYuyv(planes, packed);
  p.yuyv.setYuyv(packed);
  p.yuyv.valid = true;
  return p;
}

/// NV12 patches at every kernel set: the same bytes as the reference path on the NV12 image and as
/// the YUYV path on the same pixels, for boxes of every side 2..300 inside, at the borders
/// (odd origins, both block parities) and outside.
void nv12()
{
  const std::vector<const char*> sets = PatchExtractor::kernelSets();
  std::printf("kernel sets:");
  for(const char* k : sets)
    std::printf(" %s", k);
  std::printf("\n");
  CHECK(!sets.empty() && std::strcmp(sets.front(), "scalar") == 0);
  {
    // the conversion: YUYV's Y plane, each block's chroma the rounded-up mean of its two rows' pairs
    cv::Mat yuyv;
    rgbToYuyv(testRgb(), yuyv);
    yuyv.ptr<uint8_t>(11)[41] = static_cast<uint8_t>(yuyv.ptr<uint8_t>(10)[41] + 3);  // rows 10, 11 differ in U
    Nv12Planes planes;
    yuyvToNv12(yuyv, planes);
    CHECK(planes.y.cols == 640 && planes.y.rows == 480 && planes.uv.cols == 320 && planes.uv.rows == 240);
    CHECK(planes.y.at<uint8_t>(11, 21) == yuyv.ptr<uint8_t>(11)[42]);
    CHECK(planes.uv.at<cv::Vec2b>(5, 10)[0] == (yuyv.ptr<uint8_t>(10)[41] + yuyv.ptr<uint8_t>(11)[41] + 1) / 2);
    CHECK(planes.uv.at<cv::Vec2b>(5, 10)[1] == (yuyv.ptr<uint8_t>(10)[43] + yuyv.ptr<uint8_t>(11)[43] + 1) / 2);
    cv::Mat back;
    nv12ToYuyv(planes, back);
    CHECK(back.ptr<uint8_t>(10)[41] == planes.uv.at<cv::Vec2b>(5, 10)[0] && back.ptr<uint8_t>(11)[41] == back.ptr<uint8_t>(10)[41]);
    cv::Mat rgb;
    nv12ToRgb(planes, rgb);
    CHECK(cv::norm(rgb, testRgb(), cv::NORM_INF) <= 4);  // smooth colours survive 4:2:0
    CHECK(!testing_support::thrownMessage([&] { yuyvToNv12(cv::Mat(3, 4, CV_8UC2), planes); }).empty());
  }
  for(int img = 0; img < 3; ++img)
  {
    const int w = img == 1 ? 320 : 640, h = img == 1 ? 240 : 480;
    const Nv12Pair pair = nv12Pair(w, h, img == 2, 777 + img);
    CHECK(pair.nv12.isNv12() && pair.nv12.hasPixels() && pair.nv12.width() == w && pair.nv12.height() == h);
    for(const char* set : sets)
    {
      CHECK(PatchExtractor::setKernelSet(set));
      PatchExtractor ex;
      ex.params.fillValue = img == 1 ? 0 : 128;
      cv::RNG rng(4242);
      long boxes = 0, differReference = 0, differYuyv = 0, differYuyvReference = 0;
      BallPatch a, b, c, d;
      for(int s = 2; s <= 300; ++s)
        for(int k = 0; k < 6; ++k)
        {
          // k 0..3 anywhere (inside, across a border or outside), k 4, 5 inside with an odd / even origin
          int x0 = rng.uniform(-s - 4, w + 4), y0 = rng.uniform(-s - 4, h + 4);
          if(k >= 4 && s < h - 2)
          {
            x0 = (rng.uniform(0, w - s - 1) & ~1) + (k == 4);
            y0 = (rng.uniform(0, h - s - 1) & ~1) + (k == 4);
          }
          ex.extractBox(pair.nv12, x0, y0, s, a);
          ex.extractBoxReference(pair.nv12, x0, y0, s, b);
          ex.extractBox(pair.yuyv, x0, y0, s, c);
          ex.extractBoxReference(pair.yuyv, x0, y0, s, d);
          ++boxes;
          differReference += a.rgb != b.rgb;
          differYuyv += a.rgb != c.rgb;
          differYuyvReference += b.rgb != d.rgb;
        }
      std::printf("image %d (%dx%d), kernel set %s: %ld boxes, %ld differ from the reference path, %ld from YUYV, "
                  "references %ld\n", img, w, h, set, boxes, differReference, differYuyv, differYuyvReference);
      CHECK(boxes == 299 * 6);
      CHECK(differReference == 0);
      CHECK(differYuyv == 0);
      CHECK(differYuyvReference == 0);
    }
  }
  PatchExtractor::setKernelSet(sets.back());
  {
    // the NV12 row samplers of every set on their own, against the scalar one: every start (both
    // parities) and length of a 64-pixel row, and the shuffle groups planned for a box inside it
    // (so the SIMD paths above were the ones that ran, not the scalar fallback)
    const auto& kernels = patch_kernels::available();
    cv::RNG rng(99);
    std::vector<uint8_t> yRow(64), uvRow(64);
    rng.fill(yRow, cv::RNG::UNIFORM, 0, 256);
    rng.fill(uvRow, cv::RNG::UNIFORM, 0, 256);
    long compared = 0, differ = 0;
    for(const patch_kernels::KernelSet& k : kernels)
      for(int x0 = 0; x0 < 64; ++x0)
        for(int n = 1; x0 + n <= 64 && n <= 32; ++n)
        {
          int16_t y[2][32], cr[2][32], cb[2][32];
          kernels.front().sampleContiguousNv12(yRow.data(), uvRow.data(), 64, x0, n, y[0], cr[0], cb[0]);
          k.sampleContiguousNv12(yRow.data(), uvRow.data(), 64, x0, n, y[1], cr[1], cb[1]);
          ++compared;
          differ += std::memcmp(y[0], y[1], 2 * n) || std::memcmp(cr[0], cr[1], 2 * n) || std::memcmp(cb[0], cb[1], 2 * n);
        }
    std::printf("NV12 row samplers: %ld rows compared with the scalar one, %ld differ\n", compared, differ);
    CHECK(compared > 3000 && differ == 0);
    int16_t y[32], cr[32], cb[32];
    kernels.front().sampleContiguousNv12(yRow.data(), uvRow.data(), 64, 5, 4, y, cr, cb);
    CHECK(y[0] == yRow[5] && cb[0] == uvRow[4] && cr[0] == uvRow[5] && cb[1] == uvRow[6] && cr[3] == uvRow[9]);
    // a 48 px box cut at n = 32 samples (cell 1.5 px) from x 3: 4 groups of 8, all inside
    int yOfs[32], pairOfs[32];
    for(int i = 0; i < 32; ++i)
    {
      const int ix = 3 + static_cast<int>(std::floor((i + 0.5) * 1.5));
      yOfs[i] = ix;
      pairOfs[i] = ix & ~1;
    }
    patch_kernels::SampleGroupNv12 groups[4];
    CHECK(patch_kernels::planGroupsNv12(yOfs, pairOfs, 32, 64, groups) == 4);
    CHECK(groups[0].ok && groups[1].ok && groups[2].ok && groups[3].ok);
    for(const patch_kernels::KernelSet& k : kernels)
      if(k.sampleGroupsNv12)
      {
        int16_t gy[32], gcr[32], gcb[32];
        k.sampleGroupsNv12(yRow.data(), uvRow.data(), groups, 4, gy, gcr, gcb);
        bool same = true;
        for(int i = 0; i < 32; ++i)
          same = same && gy[i] == yRow[yOfs[i]] && gcb[i] == uvRow[pairOfs[i]] && gcr[i] == uvRow[pairOfs[i] + 1];
        CHECK(same);
      }
    CHECK(patch_kernels::planGroupsNv12(yOfs, pairOfs, 32, 40, groups) == 4 && groups[0].ok && !groups[3].ok);  // reads past 40 bytes: not by shuffles
  }
  // an NV12 image whose planes do not fit each other gives the fill, as an empty image does
  Image broken;
  broken.setNv12(cv::Mat(4, 8, CV_8UC1, cv::Scalar(200)), cv::Mat(1, 4, CV_8UC2, cv::Scalar(0, 0)));
  CHECK(!broken.hasPixels());
  PatchExtractor ex;
  BallPatch p;
  ex.extractBox(broken, 0, 0, 8, p);
  CHECK(px(p, 0, 0) == cv::Vec3b(128, 128, 128) && px(p, 31, 31) == cv::Vec3b(128, 128, 128));
}
}  // namespace

int main(int argc, char** argv)
{
  const testing_support::Cases cases = {
      {"conversion", conversion},
      {"inside", inside},
      {"borders", borders},
      {"nv12", nv12}};
  return testing_support::runCases(argc, argv, cases);
}
