#include "eeball/perception/BallCandidateDetector.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "eeball/perception/ImageLines.h"

namespace eeball
{
namespace
{
// EEBALL_CANDIDATE_TRACE=1: print every hypothesis and why it was dropped (debugging only)
const bool trace = std::getenv("EEBALL_CANDIDATE_TRACE") != nullptr;
#define TRACE(...) do { if(trace) std::fprintf(stderr, __VA_ARGS__); } while(0)

float fit(float ratio, float sigma = 0.35f)
{
  const float d = (ratio - 1.f) / sigma;
  return std::exp(-d * d);
}
}  // namespace

/// Compiled once per direction and image layout (image_lines: YUYV or NV12): along a row the pixel
/// moves, along a column the row.
template<bool H, class Layout>
BallCandidateDetector::Extent BallCandidateDetector::scanAlong(const Image& image, const FieldColor& color, int x, int y,
                                                               int limit, int step, int stopPx)
{
  Extent e;
  const int start = H ? x : y;
  const int size = H ? image.width() : image.height();
  const FieldColor fc = color;  // a local copy: the thresholds stay in registers
  // H: row y, indexed by the pixel; else: column x, indexed by the row
  const typename Layout::template Line<H> line(image, x, y);
  auto cls = [&](int p) {
    return line.at(p, [&](int Y, int U, int V) { return static_cast<uint8_t>(fc.classify(Y, U, V)); });
  };
  const int stopNeed = std::max(2, (stopPx + step - 1) / step);
  for(int dir = -1; dir <= 1; dir += 2)
  {
    int last = start, streak = 0, k = 1;
    bool cut = false, tooLong = true;
    for(; k <= limit; ++k)
    {
      const int p = start + dir * k * step;
      if(p < 0 || p >= size)
      {
        cut = true;
        tooLong = false;
        last = dir < 0 ? 0 : size - 1;  // the ball continues beyond the border
        break;
      }
      const uint8_t c = cls(p);
      if(c == static_cast<uint8_t>(ColorClass::field))
      {
        if(++streak >= stopNeed)
        {
          tooLong = false;
          break;
        }
      }
      else
      {
        streak = 0;
        last = p;
        ++e.nonField;
        if(c == static_cast<uint8_t>(ColorClass::white) || c == static_cast<uint8_t>(ColorClass::dark))
          ++e.whiteDark;
      }
    }
    if(dir < 0)
    {
      e.lo = last;
      e.cutLo = cut;
      e.tooLongLo = tooLong;
    }
    else
    {
      e.hi = last;
      e.cutHi = cut;
      e.tooLongHi = tooLong;
    }
  }
  return e;
}

BallCandidateDetector::Extent BallCandidateDetector::scan(int x, int y, bool horizontal, int limit, int step,
                                                          int stopPx) const
{
  if(image->isNv12())
    return horizontal ? scanAlong<true, image_lines::Nv12Layout>(*image, *color, x, y, limit, step, stopPx)
                      : scanAlong<false, image_lines::Nv12Layout>(*image, *color, x, y, limit, step, stopPx);
  return horizontal ? scanAlong<true, image_lines::YuyvLayout>(*image, *color, x, y, limit, step, stopPx)
                    : scanAlong<false, image_lines::YuyvLayout>(*image, *color, x, y, limit, step, stopPx);
}

void BallCandidateDetector::tryHypothesis(float x, float yc, bool /*cutBottom*/, std::optional<double> radiusHere)
{
  const int w = image->width(), h = image->height();
  if(x < 0 || x >= w || !(yc > -h) || !(yc < 2 * h))
    return;
  // skip what an earlier hypothesis already covered
  for(auto it = raw.rbegin(); it != raw.rend() && it - raw.rbegin() < 12; ++it)
    if(std::abs(it->x - x) < 0.5f * it->radius && std::abs(it->y - yc) < 0.5f * it->radius)
      return;
  const auto r0 = radiusHere ? radiusHere : camera->expectedBallRadius(x, yc, params.ballRadius);
  if(!r0 || *r0 < params.minRadius)
    return;
  float r = static_cast<float>(*r0);

  const int step = std::max(1, static_cast<int>(r / 6.f));
  const int limit = static_cast<int>(std::ceil(params.maxWidthRatio * 2.f * r / step)) + 1;

  // horizontal extent through the hypothesised centre row
  // a centre outside the image (ball cut by the top or bottom border): scan the visible chord
  const int scanRow = std::clamp(static_cast<int>(yc), 0, h - 1);
  const int stopPx = std::max(params.fieldStop, static_cast<int>(0.2f * r));
  const Extent eh = scan(static_cast<int>(x), scanRow, true, limit, step, stopPx);
  TRACE("hyp (%.0f, %.0f) r %.1f: h [%d, %d] cut %d%d long %d%d", x, yc, r, eh.lo, eh.hi, eh.cutLo, eh.cutHi,
        eh.tooLongLo, eh.tooLongHi);
  const float width = static_cast<float>(eh.hi - eh.lo + step);
  float xc;
  float sW;
  bool onLine = false, mergedSide = false;
  float widthRatio = 0.f;  ///< of a horizontal extent bounded on both sides, else 0
  if(eh.tooLongLo && eh.tooLongHi)
  {
    // inside a long horizontal non-field stretch (a ball on a line, in front of a robot): keep the column
    xc = x;
    sW = 0.35f;
    onLine = true;
  }
  else if(eh.tooLongLo || eh.tooLongHi)
  {
    // merged on one side: the ball ends where the field starts on the other
    if((eh.tooLongHi && eh.cutLo) || (eh.tooLongLo && eh.cutHi))
    {
      // cut by the border on one side, merged (a line, a robot) on the other: keep the column
      xc = x;
      sW = 0.3f;
    }
    else
    {
      xc = eh.tooLongHi ? eh.lo + r : eh.hi + step - r;
      sW = 0.5f;
    }
    mergedSide = true;
  }
  else if(eh.cutLo != eh.cutHi)
  {
    xc = eh.cutLo ? eh.hi + 0.5f * step - r : eh.lo + 0.5f * step + r;
    sW = width >= 0.3f * r ? 0.7f : 0.f;
  }
  else
  {
    xc = 0.5f * (eh.lo + eh.hi + step);
    const float ratio = width / (2.f * r);
    if(ratio < params.minWidthRatio)
    {
      TRACE(" -> width ratio %.2f\n", ratio);
      return;
    }
    if(ratio > params.maxWidthRatio)
    {
      // wider than a ball (on a line, beside a robot's foot): keep the column, the height must fit
      xc = x;
      sW = 0.35f;
      onLine = true;
    }
    else
    {
      sW = fit(ratio);
      widthRatio = ratio;
    }
  }
  // the centre may lie outside the image (a ball cut by the border), by less than a radius
  xc = std::clamp(xc, -r, w + r);

  // vertical extent through the refined column
  if(auto r1 = camera->expectedBallRadius(xc, yc, params.ballRadius))
    r = static_cast<float>(*r1);
  const int vstep = std::max(1, static_cast<int>(r / 6.f));
  const int vlimit = static_cast<int>(std::ceil(params.maxRunRatio * 2.f * r / vstep)) + 1;
  const int scanX = std::clamp(static_cast<int>(xc), 0, w - 1);
  const Extent ev = scan(scanX, scanRow, false, vlimit, vstep, stopPx);
  const float height = static_cast<float>(ev.hi - ev.lo + vstep);
  float ycNew = 0.5f * (ev.lo + ev.hi + vstep);
  float sH;
  if(ev.cutHi && !ev.cutLo)
  {
    ycNew = ev.lo + r;  // cut by the image bottom
    if(height > params.maxRunRatio * 2.f * r)  // and merged above: not above the hypothesis
      ycNew = std::max(ycNew, yc);
    sH = height >= 0.3f * r ? 0.7f : 0.f;
  }
  else if(ev.cutLo && !ev.cutHi)
  {
    ycNew = ev.hi + vstep - r;  // cut by the image top
    if(height > params.maxRunRatio * 2.f * r)
      ycNew = std::min(ycNew, yc);
    sH = height >= 0.3f * r ? 0.7f : 0.f;
  }
  else if(ev.tooLongLo || ev.tooLongHi)
  {
    // merged vertically too: only a ball in front of something above it (resting on the field
    // below) is plausible, and only when the horizontal extent was bounded
    const bool centreChord = widthRatio >= params.centreChordRatio && widthRatio <= 1.25f;
    if(centreChord && yc >= 0 && yc < h)
    {
      ycNew = yc;  // the chord through the hypothesis row is a diameter: that row is the centre
      sH = 0.5f;
    }
    else if((onLine && !(params.allowOnLineMergedAbove && r <= params.onLineMergedMaxRadius)) || !ev.tooLongLo ||
            ev.tooLongHi || ev.cutHi)
    {
      TRACE(" v [%d, %d] long %d%d -> no bounded extent\n", ev.lo, ev.hi, ev.tooLongLo, ev.tooLongHi);
      return;
    }
    else
    {
      ycNew = ev.hi + vstep - r;  // in front of a goal or robot: merged above (and on one side)
      sH = onLine ? 0.4f : mergedSide ? 0.3f : 0.5f;
    }
  }
  else
  {
    const float ratio = height / (2.f * r);
    const bool sideCut = eh.cutLo || eh.cutHi;
    if(ratio < (onLine ? params.minOnLineRatio : sideCut ? params.minBorderRatio : params.minRunRatio))
    {
      TRACE(" v [%d, %d] -> height ratio %.2f\n", ev.lo, ev.hi, ratio);
      return;
    }
    if(onLine && ratio > params.maxRunRatio)
    {
      TRACE(" v [%d, %d] -> on-line height ratio %.2f\n", ev.lo, ev.hi, ratio);
      return;
    }
    sH = ratio > params.maxRunRatio ? 0.3f : fit(ratio);
  }
  // a full-width chord is (nearly) through the centre: trust it over a vertical extent that was
  // cut by the border or merged with a shadow, a line or a robot
  const bool verticalBounded = !(ev.cutLo || ev.cutHi || ev.tooLongLo || ev.tooLongHi);
  if(!verticalBounded && widthRatio >= params.centreChordRatio && widthRatio <= 1.25f && yc >= 0 && yc < h)
  {
    ycNew = yc;
    sH = std::max(sH, 0.6f);
  }
  ycNew = std::clamp(ycNew, -r, h + r);
  auto r2 = camera->expectedBallRadius(xc, ycNew, params.ballRadius);
  if(!r2 || *r2 < params.minRadius)
    return;
  r = static_cast<float>(*r2);
  // the ball's lower half must be on the field
  if(ycNew + r < boundary->yAt(xc))
  {
    TRACE(" -> above the boundary\n");
    return;
  }
  const int nonField = eh.nonField + ev.nonField;
  const float content = nonField > 0 ? static_cast<float>(eh.whiteDark + ev.whiteDark) / nonField : 0.f;
  const float score = sW * sH * (0.3f + 0.7f * content);
  TRACE(" v [%d, %d] cut %d%d long %d%d -> (%.1f, %.1f) r %.1f score %.2f (w %.2f h %.2f content %.2f)\n", ev.lo, ev.hi,
        ev.cutLo, ev.cutHi, ev.tooLongLo, ev.tooLongHi, xc, ycNew, r, score, sW, sH, content);
  if(score < params.minScore)
    return;
  raw.push_back({xc, ycNew, r, score, BallCandidate::Source::scanline});
}

void BallCandidateDetector::detect(const Image& img, const geometry::CameraModel& cam, const FieldColor& col,
                                   const ScanLines& lines, const FieldBoundary& fb, const BallPrediction* prediction,
                                   BallCandidates& out)
{
  out.candidates.clear();
  out.rawCount = 0;
  raw.clear();
  image = &img;
  camera = &cam;
  color = &col;
  boundary = &fb;
  if(!img.valid || !img.hasPixels() || !cam.valid || cam.width != img.width() || cam.height != img.height())
    return;
  const int h = img.height();

  if(lines.valid && fb.valid && col.valid)
  {
    for(const ScanLines::Line& line : lines.lines)
    {
      const float u = line.x + 0.5f;
      const float by = fb.yAt(u);
      const geometry::ColumnRadius radiusAt(cam, u, params.ballRadius);  // == cam.expectedBallRadius(u, ...)
      const auto rb = radiusAt.at(std::max(by, static_cast<float>(line.yTop)) + 0.5f);
      const float yLim = by - params.boundaryMarginRatio * (rb ? static_cast<float>(*rb) : 0.f);
      int runStart = -1, runEnd = -1;
      auto closeRun = [&](int y0, int y1) {
        TRACE("run x %d [%d, %d)\n", line.x, y0, y1);
        const bool cutBottom = y1 >= h;
        const float mid = 0.5f * (y0 + y1);
        const auto rm = radiusAt.at(mid);
        if(!rm)
          return;
        const float r = static_cast<float>(*rm);
        const float ratio = (y1 - y0) / (2.f * r);
        const bool cutTop = y0 <= 0;
        const bool borderColumn = line.x < lines.spacing || line.x >= img.width() - lines.spacing;
        if(borderColumn && ratio >= params.minBorderRatio && ratio < params.minRunRatio)
        {
          tryHypothesis(u, mid, cutBottom, rm);  // a chord of a ball cut by the left or right border
          return;
        }
        if(ratio < params.minRunRatio)
        {
          // a ball cut by the image border: the centre one radius inside the visible end
          if(cutBottom && (y1 - y0) >= 0.3f * r)
            tryHypothesis(u, static_cast<float>(y0) + r, true);
          else if(cutTop && y1 >= 0.3f * r)
            tryHypothesis(u, static_cast<float>(y1) - r, false);
          return;
        }
        if(ratio <= params.maxRunRatio)
        {
          tryHypothesis(u, mid, cutBottom, rm);
          return;
        }
        // too long: a ball resting on the ground at the lower end, then further up
        float yc = static_cast<float>(y1);
        for(int k = 0; k < params.maxTriesPerRun; ++k)
        {
          const auto rr = radiusAt.at(std::min(yc, h - 1.f));
          if(!rr)
            break;
          yc -= static_cast<float>(*rr);
          if(yc < y0)
            break;
          tryHypothesis(u, yc, cutBottom && k == 0);
        }
      };
      for(uint32_t s = 0; s < line.segmentCount; ++s)
      {
        const ScanLines::Segment& seg = lines.segments[line.firstSegment + s];
        if(seg.yEnd <= yLim)
          continue;
        if(seg.color != ColorClass::field)
        {
          if(runStart < 0)
            runStart = std::max(static_cast<int>(seg.yStart), static_cast<int>(std::ceil(yLim)));
          runEnd = seg.yEnd;
        }
        else if(runStart >= 0)
        {
          const int gap = seg.yEnd - seg.yStart;
          bool bridge = false;
          if(gap <= 16 && s + 1 < line.segmentCount)
          {
            const auto rg = radiusAt.at(seg.yStart + 0.5f);
            bridge = rg && gap <= std::max(1.f, params.maxGapRatio * static_cast<float>(*rg));
          }
          if(!bridge)
          {
            closeRun(runStart, runEnd);
            runStart = -1;
          }
        }
      }
      if(runStart >= 0)
        closeRun(runStart, line.yBottom >= h ? h : runEnd);
    }
  }
  out.rawCount = static_cast<int>(raw.size());

  // order by plausibility, merge duplicates, cap
  // (std::sort: no temporary buffer; ties broken by position, so the order is deterministic)
  std::sort(raw.begin(), raw.end(), [](const BallCandidate& a, const BallCandidate& b) {
    return a.score != b.score ? a.score > b.score : a.y != b.y ? a.y > b.y : a.x < b.x;
  });
  const int cap = std::max(1, params.maxCandidates);
  if(params.usePrediction && prediction && prediction->valid && std::isfinite(prediction->x) &&
     std::isfinite(prediction->y) && prediction->x >= 0 && prediction->y >= 0 && prediction->x < img.width() &&
     prediction->y < h)
  {
    float r = prediction->radius;
    if(!(r > 0.f))
    {
      const auto re = cam.expectedBallRadius(prediction->x, prediction->y, params.ballRadius);
      r = re ? static_cast<float>(*re) : 0.f;
    }
    if(r > 0.f && std::isfinite(r))
      out.candidates.push_back({prediction->x, prediction->y, r, 1.f, BallCandidate::Source::prediction});
  }
  for(const BallCandidate& c : raw)
  {
    if(static_cast<int>(out.candidates.size()) >= cap)
      break;
    bool dup = false;
    for(const BallCandidate& k : out.candidates)
    {
      const float d = (k.source == BallCandidate::Source::prediction ? 0.5f : params.mergeRatio) * std::max(k.radius, c.radius);
      const float dx = k.x - c.x, dy = k.y - c.y;
      if(dx * dx + dy * dy < d * d)
      {
        dup = true;
        break;
      }
    }
    if(!dup)
      out.candidates.push_back(c);
  }
}
}  // namespace eeball
