// Constructed images with balls at known positions: the field colour, the
// field boundary and the ball candidates.
#include <cmath>
#include <cstdio>
#include <cstring>

#include "../common/Check.h"
#include "SyntheticScene.h"
#include "eeball/perception/CandidatePipeline.h"
#include "eeball/perception/FieldColorEstimator.h"
#include "eeball/perception/ScanLineScanner.h"
#include "eeball/image/Nv12Conversion.h"

using namespace eeball;

namespace
{
/// Index of the first candidate whose patch box (side 3 r) contains (u, v), or -1.
int hit(const BallCandidates& c, double u, double v, double scale = 1.5)
{
  for(size_t i = 0; i < c.candidates.size(); ++i)
  {
    const BallCandidate& k = c.candidates[i];
    if(std::abs(k.x - u) <= scale * k.radius && std::abs(k.y - v) <= scale * k.radius)
      return static_cast<int>(i);
  }
  return -1;
}

struct Case
{
  const char* name;
  double height, pitch, yaw;
  Eigen::Vector3d ball;
  double light = 1.0;
};

void ballCases()
{
  const Case cases[] = {
    {"top camera, 2 m", 0.5, 0.12, 0.0, {2.0, 0.2, 0.05}},
    {"top camera, 4 m", 0.5, 0.12, 0.0, {4.0, -0.5, 0.05}},
    {"top camera, 1 m, on a line", 0.5, 0.12, 0.0, {1.5, 0.0, 0.05}},
    {"top camera, dark light", 0.5, 0.12, 0.0, {2.5, 0.4, 0.05}, 0.45},
    {"top camera, bright light", 0.5, 0.12, 0.0, {2.5, 0.4, 0.05}, 1.3},
    {"bottom camera, 0.35 m", 0.45, 0.7, 0.0, {0.35, 0.05, 0.05}},
    {"bottom camera, ball cut by the image bottom", 0.45, 0.7, 0.0, {0.22, -0.05, 0.05}},
    {"top camera, yawed, on the line along the view", 0.5, 0.2, -0.3, {1.8, -1.0, 0.05}},
  };
  for(const Case& c : cases)
  {
    synthetic::Scene s;
    s.light = c.light;
    s.balls.push_back({c.ball, 0.05});
    const CameraInfo ci = synthetic::info();
    const CameraMatrix cm = synthetic::pose(c.height, c.pitch, c.yaw);
    const Image img = synthetic::render(s, ci, cm);
    CandidatePipeline p;
    p.run(img, ci, cm);
    geometry::CameraModel cam;
    cam.set(ci, cm);
    const auto uv = cam.robotToImage(c.ball);
    CHECK(uv.has_value());
    if(!uv)
      continue;
    const auto r = cam.sphereRadiusInImage(c.ball, 0.05);
    const int k = hit(p.candidates, uv->x(), uv->y());
    std::printf("%-48s ball (%.1f, %.1f) r %.1f: %zu candidates, field %s (y %.0f u %.0f v %.0f), hit #%d",
                c.name, uv->x(), uv->y(), r ? *r : 0.0, p.candidates.candidates.size(),
                p.color.valid ? "ok" : "INVALID", p.color.y, p.color.u, p.color.v, k);
    if(k >= 0)
      std::printf(" at (%.1f, %.1f) r %.1f score %.2f", p.candidates.candidates[k].x, p.candidates.candidates[k].y,
                  p.candidates.candidates[k].radius, p.candidates.candidates[k].score);
    std::printf(", %.0f us\n", p.timing.totalUs());
    CHECK(p.color.valid);
    CHECK(p.boundary.valid);
    CHECK(k >= 0);
    if(k >= 0 && r && uv->y() < 480 - *r)  // fully visible: centred within half a radius
    {
      CHECK_NEAR(p.candidates.candidates[k].x, uv->x(), 0.5 * *r + 1);
      CHECK_NEAR(p.candidates.candidates[k].y, uv->y(), 0.5 * *r + 1);
      CHECK_NEAR(p.candidates.candidates[k].radius, *r, 0.2 * *r + 0.5);
    }
    CHECK(p.candidates.candidates.size() <= 80);
    CHECK(p.ballPatches.patches.size() == p.candidates.candidates.size());
  }
}

void emptyField()
{
  synthetic::Scene s;  // lines, no ball
  const CameraInfo ci = synthetic::info();
  const CameraMatrix cm = synthetic::pose(0.5, 0.12);
  CandidatePipeline p;
  p.run(synthetic::render(s, ci, cm), ci, cm);
  std::printf("empty field: %zu candidates (raw %d)\n", p.candidates.candidates.size(), p.candidates.rawCount);
  CHECK(p.color.valid);
  CHECK(p.candidates.candidates.size() <= 10);
}

void boundary()
{
  // carpet ends 3 m ahead; a white disc on the wall above must not become a candidate
  synthetic::Scene s;
  s.carpetEnd = 3.0;
  s.balls.push_back({Eigen::Vector3d(3.5, 0.0, 0.3), 0.05});   // above the field, seen against the wall
  s.balls.push_back({Eigen::Vector3d(2.0, 0.3, 0.05), 0.05});  // on the field
  const CameraInfo ci = synthetic::info();
  const CameraMatrix cm = synthetic::pose(0.5, 0.05);
  CandidatePipeline p;
  p.run(synthetic::render(s, ci, cm), ci, cm);
  geometry::CameraModel cam;
  cam.set(ci, cm);
  CHECK(p.boundary.valid);
  // the carpet edge projects to the row of the ground point (3, y, 0)
  for(double y : {-0.5, 0.0, 0.5})
  {
    const auto e = cam.robotToImage(Eigen::Vector3d(3.0, y, 0.0));
    CHECK(e.has_value());
    if(e && e->x() > 0 && e->x() < 640)
      CHECK_NEAR(p.boundary.yAt(static_cast<float>(e->x())), e->y(), 4.0);
  }
  const auto above = cam.robotToImage(Eigen::Vector3d(3.5, 0.0, 0.3));
  const auto onField = cam.robotToImage(Eigen::Vector3d(2.0, 0.3, 0.05));
  CHECK(above && onField);
  if(above && onField)
  {
    CHECK(!p.boundary.isBelow(static_cast<float>(above->x()), static_cast<float>(above->y())));
    CHECK(hit(p.candidates, above->x(), above->y()) < 0);
    CHECK(hit(p.candidates, onField->x(), onField->y()) >= 0);
    for(const BallCandidate& c : p.candidates.candidates)
      CHECK(c.y + c.radius >= p.boundary.yAt(c.x) - 1.f);
  }
}

void prediction()
{
  synthetic::Scene s;
  s.linesX.clear();
  s.linesY.clear();
  const CameraInfo ci = synthetic::info();
  const CameraMatrix cm = synthetic::pose(0.5, 0.12);
  const Image img = synthetic::render(s, ci, cm);
  BallPrediction pred;
  pred.valid = true;
  pred.x = 300;
  pred.y = 350;
  CandidatePipeline p;
  p.run(img, ci, cm, &pred);
  CHECK(!p.candidates.candidates.empty());
  if(!p.candidates.candidates.empty())
  {
    const BallCandidate& c = p.candidates.candidates.front();
    CHECK(c.source == BallCandidate::Source::prediction);
    CHECK_NEAR(c.x, 300, 1e-6);
    CHECK(c.radius > 0);
  }
  p.ballCandidates.params.usePrediction = false;
  p.run(img, ci, cm, &pred);
  CHECK(p.candidates.candidates.empty() || p.candidates.candidates.front().source != BallCandidate::Source::prediction);
  // outside the image: ignored
  pred.x = -50;
  p.ballCandidates.params.usePrediction = true;
  p.run(img, ci, cm, &pred);
  CHECK(p.candidates.candidates.empty() || p.candidates.candidates.front().source != BallCandidate::Source::prediction);
}

void cap()
{
  // many balls: the list never exceeds the cap, duplicates are merged
  synthetic::Scene s;
  for(int i = 0; i < 12; ++i)
    for(int j = 0; j < 6; ++j)
      s.balls.push_back({Eigen::Vector3d(1.0 + 0.35 * j, -1.2 + 0.2 * i, 0.05), 0.05});
  const CameraInfo ci = synthetic::info();
  const CameraMatrix cm = synthetic::pose(0.5, 0.3);
  const Image img = synthetic::render(s, ci, cm);
  CandidatePipeline p;
  p.ballCandidates.params.maxCandidates = 20;
  p.run(img, ci, cm);
  CHECK(static_cast<int>(p.candidates.candidates.size()) == 20);
  for(size_t i = 1; i < p.candidates.candidates.size(); ++i)
    CHECK(p.candidates.candidates[i - 1].score >= p.candidates.candidates[i].score);
  p.ballCandidates.params.maxCandidates = 80;
  p.run(img, ci, cm);
  std::printf("72 balls: %zu candidates (raw %d)\n", p.candidates.candidates.size(), p.candidates.rawCount);
  CHECK(p.candidates.candidates.size() <= 80);
  for(size_t i = 0; i < p.candidates.candidates.size(); ++i)
    for(size_t j = i + 1; j < p.candidates.candidates.size(); ++j)
    {
      const auto& a = p.candidates.candidates[i];
      const auto& b = p.candidates.candidates[j];
      CHECK(std::hypot(a.x - b.x, a.y - b.y) >= 0.99f * std::max(a.radius, b.radius));
    }
}

/// The scan lines walked the plain way: each check's radius computed where the walk meets it,
/// every pixel read through cv::Mat. ScanLineScanner computes the next check's radius ahead and
/// addresses the column by hand; it must equal this walk line for line and segment for segment.
void referenceScan(const ScanLineParams& params, const Image& image, const geometry::CameraModel& camera,
                   const FieldColor& color, ScanLines& out)
{
  auto clampedInt = [](double v, int lo, int hi) { return !(v > lo) ? lo : v >= hi ? hi : static_cast<int>(v); };
  out = ScanLines{};
  const int spacing = std::max(2, params.spacing & ~1);
  out.spacing = spacing;
  const int w = image.width(), h = image.height(), columns = w / spacing, maxLevel = std::max(0, params.maxLevel);
  for(int i = 0; i < columns; ++i)
  {
    int level = maxLevel;
    if(i != 0 && i != columns - 1)
      level = std::min(maxLevel, __builtin_ctz(static_cast<unsigned>(i)));
    const int x = i * spacing + spacing / 2;
    const double u = x + 0.5;
    const int yTop = clampedInt(std::ceil(camera.firstRowBelowHorizon(u)), 0, h);
    if(yTop >= h)
      continue;
    const float rStop = level < maxLevel ? static_cast<float>(spacing << (level + 1)) / params.spacingPerRadius : 1e9f;
    ScanLines::Line line{};
    line.x = static_cast<int16_t>(x);
    line.yTop = static_cast<int16_t>(yTop);
    line.level = static_cast<uint8_t>(level);
    line.firstSegment = static_cast<uint32_t>(out.segments.size());
    int y = yTop, yStep = 1, nextCheck = y, yEnd = h, segStart = y;
    uint8_t current = 255;
    while(y < yEnd)
    {
      if(y >= nextCheck)
      {
        const auto r = camera.expectedBallRadius(u, y + 0.5, params.ballRadius);
        const float rr = r ? static_cast<float>(*r) : 0.f;
        if(rr >= rStop && yEnd == h)
          yEnd = clampedInt(y + std::ceil(rStop) + 1.0, y + 1, h);
        yStep = clampedInt(params.yStepPerRadius * rr, 1, std::max(1, params.maxYStep));
        nextCheck = y + 16;
      }
      // Image's accessors: either layout, pixel by pixel
      const uint8_t c = static_cast<uint8_t>(color.classify(image.y(x, y), image.u(x, y), image.v(x, y)));
      if(c != current)
      {
        if(current != 255)
          out.segments.push_back({static_cast<int16_t>(segStart), static_cast<int16_t>(y), static_cast<ColorClass>(current)});
        current = c;
        segStart = y;
      }
      y += yStep;
    }
    const int stop = std::min(y, yEnd);
    if(current != 255)
      out.segments.push_back({static_cast<int16_t>(segStart), static_cast<int16_t>(stop), static_cast<ColorClass>(current)});
    line.yBottom = static_cast<int16_t>(stop);
    line.segmentCount = static_cast<uint32_t>(out.segments.size()) - line.firstSegment;
    out.lines.push_back(line);
  }
  out.valid = !out.lines.empty();
}

/// ScanLineScanner equals the reference walk over poses from level to tilted, rolled and looking at
/// the sky, and over parameter sets (column spacing, steps, levels, radius).
void scanLinesReference()
{
  synthetic::Scene s;
  s.balls.push_back({{1.2, 0.1, 0.05}, 0.05});
  s.balls.push_back({{3.0, -0.6, 0.05}, 0.05});
  ScanLineParams sets[4];
  sets[1].spacing = 6;
  sets[1].maxYStep = 2;
  sets[2].maxLevel = 0;
  sets[2].yStepPerRadius = 0.6f;
  sets[3].spacing = 2;
  sets[3].maxLevel = 6;
  sets[3].ballRadius = 0.2f;
  sets[3].spacingPerRadius = 0.3f;
  const CameraInfo ci = synthetic::info();
  int compared = 0, segments = 0;
  for(double pitch : {-0.3, 0.0, 0.12, 0.45, 0.9, 1.5})
    for(double roll : {0.0, 0.25, -0.6})
      for(const ScanLineParams& ps : sets)
      {
        const CameraMatrix cm = synthetic::pose(0.5, pitch, 0.1, roll);
        const Image img = synthetic::render(s, ci, cm);
        geometry::CameraModel cam;
        cam.set(ci, cm);
        FieldColorEstimator fc;
        FieldColor color;
        fc.estimate(img, cam, color);
        if(!color.valid)
          color = FieldColor{};  // the default thresholds: the walk runs all the same
        ScanLineScanner scanner;
        scanner.params = ps;
        ScanLines got, want;
        scanner.scan(img, cam, color, got);
        referenceScan(ps, img, cam, color, want);
        bool same = got.lines.size() == want.lines.size() && got.segments.size() == want.segments.size() &&
                    got.spacing == want.spacing && got.valid == want.valid;
        for(size_t i = 0; same && i < got.lines.size(); ++i)
        {
          const auto &a = got.lines[i], &b = want.lines[i];
          same = a.x == b.x && a.yTop == b.yTop && a.yBottom == b.yBottom && a.level == b.level &&
                 a.firstSegment == b.firstSegment && a.segmentCount == b.segmentCount;
        }
        for(size_t i = 0; same && i < got.segments.size(); ++i)
          same = got.segments[i].yStart == want.segments[i].yStart && got.segments[i].yEnd == want.segments[i].yEnd &&
                 got.segments[i].color == want.segments[i].color;
        if(!same)
          std::printf("pitch %.2f roll %.2f spacing %d: %zu/%zu lines, %zu/%zu segments (scanner/reference)\n", pitch,
                      roll, ps.spacing, got.lines.size(), want.lines.size(), got.segments.size(), want.segments.size());
        CHECK(same);
        ++compared;
        segments += static_cast<int>(want.segments.size());
      }
  std::printf("scan lines: %d poses x parameter sets compared, %d segments\n", compared, segments);
  CHECK(segments > 1000);  // the poses that look at the field gave lines to compare
}
bool sameLines(const ScanLines& a, const ScanLines& b)
{
  bool same = a.lines.size() == b.lines.size() && a.segments.size() == b.segments.size() && a.spacing == b.spacing &&
              a.valid == b.valid;
  for(size_t i = 0; same && i < a.lines.size(); ++i)
    same = a.lines[i].x == b.lines[i].x && a.lines[i].yTop == b.lines[i].yTop && a.lines[i].yBottom == b.lines[i].yBottom &&
           a.lines[i].level == b.lines[i].level && a.lines[i].firstSegment == b.lines[i].firstSegment &&
           a.lines[i].segmentCount == b.lines[i].segmentCount;
  for(size_t i = 0; same && i < a.segments.size(); ++i)
    same = a.segments[i].yStart == b.segments[i].yStart && a.segments[i].yEnd == b.segments[i].yEnd &&
           a.segments[i].color == b.segments[i].color;
  return same;
}

/// The candidate stage on an NV12 image gives what it gives on the YUYV image of the same pixels
/// (the same Y plane, each 2 x 2 block's chroma on both rows): field colour, scan lines, field
/// boundary, candidates and patches, exactly; and the scan lines equal the pixel-by-pixel walk on NV12.
void nv12()
{
  synthetic::Scene s;
  s.balls.push_back({{1.2, 0.1, 0.05}, 0.05});
  s.balls.push_back({{3.0, -0.6, 0.05}, 0.05});
  s.balls.push_back({{0.6, 0.3, 0.05}, 0.05});
  const CameraInfo ci = synthetic::info();
  int poses = 0, segments = 0, candidates = 0, patches = 0;
  for(double pitch : {0.0, 0.12, 0.45, 0.9})
    for(double roll : {0.0, 0.25})
      for(double light : {1.0, 0.5})
      {
        s.light = light;
        const CameraMatrix cm = synthetic::pose(0.5, pitch, 0.1, roll);
        const Image rendered = synthetic::render(s, ci, cm);
        Nv12Planes planes;
        yuyvToNv12(rendered.yuyv, planes);
        Image nv12, yuyv;
        nv12.setNv12(planes.y, planes.uv);
        cv::Mat packed;
        nv12ToYuyv(planes, packed);
        yuyv.setYuyv(packed);
        nv12.valid = yuyv.valid = true;
        CandidatePipeline a, b;
        a.run(nv12, ci, cm);
        b.run(yuyv, ci, cm);
        CHECK(a.color.valid == b.color.valid && a.color.y == b.color.y && a.color.u == b.color.u &&
              a.color.v == b.color.v && a.color.samples == b.color.samples && a.color.support == b.color.support);
        CHECK(sameLines(a.lines, b.lines));
        bool sameBoundary = a.boundary.valid == b.boundary.valid && a.boundary.points.size() == b.boundary.points.size();
        for(size_t i = 0; sameBoundary && i < a.boundary.points.size(); ++i)
          sameBoundary = a.boundary.points[i].x == b.boundary.points[i].x && a.boundary.points[i].y == b.boundary.points[i].y;
        CHECK(sameBoundary);
        bool sameCandidates = a.candidates.candidates.size() == b.candidates.candidates.size() &&
                              a.candidates.rawCount == b.candidates.rawCount;
        for(size_t i = 0; sameCandidates && i < a.candidates.candidates.size(); ++i)
        {
          const BallCandidate &p = a.candidates.candidates[i], &q = b.candidates.candidates[i];
          sameCandidates = p.x == q.x && p.y == q.y && p.radius == q.radius && p.score == q.score && p.source == q.source;
        }
        CHECK(sameCandidates);
        bool samePatches = a.ballPatches.patches.size() == b.ballPatches.patches.size();
        for(size_t i = 0; samePatches && i < a.ballPatches.patches.size(); ++i)
          samePatches = a.ballPatches.patches[i].rgb == b.ballPatches.patches[i].rgb;
        CHECK(samePatches);
        ScanLines walk;
        referenceScan(ScanLineParams{}, nv12, a.camera, a.color.valid ? a.color : FieldColor{}, walk);
        if(a.color.valid)
          CHECK(sameLines(a.lines, walk));
        ++poses;
        segments += static_cast<int>(a.lines.segments.size());
        candidates += static_cast<int>(a.candidates.candidates.size());
        patches += static_cast<int>(a.ballPatches.patches.size());
      }
  std::printf("nv12: %d poses, %d segments, %d candidates, %d patches, the same as on YUYV\n", poses, segments,
              candidates, patches);
  CHECK(segments > 1000 && candidates > 10 && patches == candidates);  // the comparison saw real work
}
}  // namespace

int main(int argc, char** argv)
{
  const testing_support::Cases cases = {
      {"balls", ballCases},
      {"empty", emptyField},
      {"boundary", boundary},
      {"prediction", prediction},
      {"cap", cap},
      {"scan_lines_reference", scanLinesReference},
      {"nv12", nv12}};
  return testing_support::runCases(argc, argv, cases);
}
