// The scan lines against their specification: FieldColor::classify (branch-free, so that the
// scanner's loop vectorises) against the rule written as branches, for every YUV value; and
// ScanLineScanner::scan (loads, classes and run-length encoding in chunks between two looks at the
// expected radius) against its walk one sample at a time (scanSampleBySample).
#include <cmath>
#include <cstdio>
#include <cstring>
#include <optional>
#include <random>
#include <string>

#include "../common/Check.h"
#include "SyntheticScene.h"
#include "eeball/perception/CandidatePipeline.h"

using namespace eeball;

namespace
{
/// The colour rule as FieldColor documents it, one test after the other.
ColorClass classifyByBranches(const FieldColor& c, int Y, int U, int V)
{
  const int cu = U - 128, cv = V - 128;
  if(Y >= c.fieldYMin && Y <= c.fieldYMax)
  {
    const int yc = std::clamp(Y, c.scaleYMin, c.scaleYMax);
    const int along = cu * c.gu + cv * c.gv;
    const int across = std::abs(cu * c.gv - cv * c.gu);
    if(along >= c.alongPerY * yc && across <= c.acrossBase + c.acrossPerY * yc)
      return ColorClass::field;
  }
  if(Y >= c.whiteYMin && cu * cu + cv * cv <= c.whiteChroma2)
    return ColorClass::white;
  if(Y <= c.darkYMax)
    return ColorClass::dark;
  return ColorClass::other;
}

/// Field colours of rendered scenes (what the estimator really produces) and random thresholds.
std::vector<FieldColor> fieldColors()
{
  std::vector<FieldColor> out;
  for(const double light : {0.45, 1.0, 1.3})
  {
    synthetic::Scene s;
    s.light = light;
    const CameraInfo ci = synthetic::info();
    const CameraMatrix cm = synthetic::pose(0.5, 0.12);
    CandidatePipeline p;
    p.run(synthetic::render(s, ci, cm), ci, cm, nullptr, false);
    CHECK(p.color.valid);
    out.push_back(p.color);
  }
  std::mt19937 rng(17);
  auto uni = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
  for(int k = 0; k < 3; ++k)
  {
    FieldColor c;
    c.valid = true;
    c.fieldYMin = uni(0, 120);
    c.fieldYMax = uni(c.fieldYMin, 255);
    c.scaleYMin = uni(1, 100);
    c.scaleYMax = uni(c.scaleYMin, 255);
    c.gu = uni(-256, 256);
    c.gv = uni(-256, 256);
    c.alongPerY = uni(-300, 300);
    c.acrossBase = uni(0, 20000);
    c.acrossPerY = uni(-100, 300);
    c.whiteYMin = uni(100, 256);
    c.whiteChroma2 = uni(0, 5000);
    c.darkYMax = uni(-1, 120);
    out.push_back(c);
  }
  out.push_back(FieldColor{});  // no field colour found: nothing is field
  return out;
}

void classifyEveryValue()
{
  long compared = 0, different = 0;
  const std::vector<FieldColor> colors = fieldColors();
  for(const FieldColor& c : colors)
    for(int Y = 0; Y < 256; ++Y)
      for(int U = 0; U < 256; ++U)
        for(int V = 0; V < 256; ++V, ++compared)
          different += c.classify(Y, U, V) != classifyByBranches(c, Y, U, V);
  std::printf("classify: %ld of %ld (colour, Y, U, V) differ from the rule\n", different, compared);
  CHECK(colors.size() == 7 && compared == static_cast<long>(colors.size()) << 24);
  CHECK(different == 0);
}

bool sameLines(const ScanLines& a, const ScanLines& b)
{
  if(a.valid != b.valid || a.spacing != b.spacing || a.lines.size() != b.lines.size() ||
     a.segments.size() != b.segments.size())
    return false;
  for(size_t i = 0; i < a.lines.size(); ++i)
  {
    const ScanLines::Line &p = a.lines[i], &q = b.lines[i];
    if(p.x != q.x || p.yTop != q.yTop || p.yBottom != q.yBottom || p.level != q.level ||
       p.firstSegment != q.firstSegment || p.segmentCount != q.segmentCount)
      return false;
  }
  for(size_t i = 0; i < a.segments.size(); ++i)
    if(a.segments[i].yStart != b.segments[i].yStart || a.segments[i].yEnd != b.segments[i].yEnd ||
       a.segments[i].color != b.segments[i].color)
      return false;
  return true;
}

void walkEqualsSampleBySample()
{
  std::mt19937 rng(29);
  auto uni = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  int scenes = 0, different = 0;
  size_t segments = 0;
  for(int k = 0; k < 60; ++k)
  {
    synthetic::Scene s;
    s.light = uni(0.4, 1.4);
    s.carpetEnd = uni(2.0, 8.0);
    for(int b = 0; b < 3; ++b)
      s.balls.push_back({Eigen::Vector3d(uni(0.3, 5.0), uni(-1.5, 1.5), 0.05), 0.05});
    const bool bottom = k % 3 == 0;
    const CameraInfo ci = bottom ? synthetic::info(320, 240, 280.0) : synthetic::info();
    const CameraMatrix cm = synthetic::pose(uni(0.4, 0.55), bottom ? uni(0.5, 0.8) : uni(-0.05, 0.4),
                                            uni(-0.5, 0.5), uni(-0.15, 0.15));
    Image img = synthetic::render(s, ci, cm);
    if(k % 4 == 1)  // noise on top: classes change from sample to sample
    {
      cv::Mat noise(img.yuyv.size(), img.yuyv.type());
      cv::randn(noise, cv::Scalar::all(0), cv::Scalar::all(25));
      cv::add(img.yuyv, noise, img.yuyv);
    }
    CandidatePipeline p;
    p.run(img, ci, cm, nullptr, false);
    ScanLineParams params;
    if(k % 5 == 2)  // other walks: finer steps, another spacing
      params.yStepPerRadius = 0.4f, params.maxYStep = 7, params.spacing = 6;
    ScanLineScanner scanner;
    scanner.params = params;
    ScanLines chunked;
    scanner.scan(img, p.camera, p.color, chunked);
    ScanLines single;
    scanner.scanSampleBySample(img, p.camera, p.color, single);
    ++scenes;
    segments += single.segments.size();
    different += !sameLines(chunked, single);
  }
  std::printf("scan lines: %d of %d scenes differ from the sample-by-sample walk (%zu segments)\n", different, scenes,
              segments);
  CHECK(segments > 1000);
  CHECK(different == 0);
}
}  // namespace

int main(int argc, char** argv)
{
  const std::string which = argc > 1 ? argv[1] : "";
  if(which.empty() || which == "classify")
    classifyEveryValue();
  if(which.empty() || which == "walk")
    walkEqualsSampleBySample();
  return testing_support::finish("perception scan_lines_test");
}
