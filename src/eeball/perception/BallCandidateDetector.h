#pragma once
// Ball hypotheses from the scan lines. A run of non-field segments below the
// field boundary whose length fits the expected ball diameter at its centre
// (CameraModel: ray through the centre meets the plane z = ball radius, the
// sphere's image radius there) is checked by a horizontal scan through its
// centre and a second vertical scan through the refined centre. Runs too long
// for a ball (ball touching a robot, a line or a goal post) are tried at
// positions from their lower end up (a ball rests on the ground); runs cut by
// the image border are tried with the centre one radius inside. Duplicates
// are merged, the list is ordered by plausibility and capped; the prediction
// from the previous frame, when there is one, comes first.
#include <optional>
#include <vector>

#include "eeball/perception/geometry/CameraGeometry.h"
#include "eeball/representations/BallCandidates.h"
#include "eeball/representations/BallSpecification.h"
#include "eeball/representations/BallPrediction.h"
#include "eeball/representations/FieldBoundary.h"
#include "eeball/representations/FieldColor.h"
#include "eeball/representations/Image.h"
#include "eeball/representations/ScanLines.h"

namespace eeball
{
struct BallCandidateParams
{
  float ballRadius = static_cast<float>(BallSpecification::radius);  ///< m (config/ball.toml)
  float minRadius = 2.0f;          ///< px: smaller expected balls are not looked for
  float minRunRatio = 0.3f;        ///< run length / expected diameter, lower bound
  float minBorderRatio = 0.12f;    ///< lower bound for chords of balls cut by the left or right image border
  float maxRunRatio = 1.4f;        ///< upper bound; longer runs get the "resting on the ground" tries
  float maxGapRatio = 0.2f;        ///< field gaps inside a run up to this * radius (>= 1 px) are bridged
  float minWidthRatio = 0.45f;     ///< horizontal extent / expected diameter, lower bound
  float maxWidthRatio = 1.5f;      ///< upper bound
  int maxTriesPerRun = 6;          ///< positions tried along a too-long run
  int fieldStop = 2;               ///< consecutive field px (at least; 0.2 * radius for larger balls) that end a refinement scan
  float centreChordRatio = 0.85f;  ///< a bounded horizontal chord this wide (of the diameter) fixes the centre row
  float minOnLineRatio = 0.75f;    ///< height / expected diameter when the horizontal extent is unbounded
  bool allowOnLineMergedAbove = true;   ///< also try unbounded-width runs merged above (far balls at the boundary) ...
  float onLineMergedMaxRadius = 8.f;    ///< ... up to this expected radius, px
  float mergeRatio = 1.0f;         ///< candidates closer than this * radius are merged
  float boundaryMarginRatio = 1.0f;  ///< runs may start this * radius above the field boundary
  float minScore = 0.05f;          ///< weaker hypotheses are dropped
  int maxCandidates = 80;          ///< cap, prediction included
  bool usePrediction = true;

  template<class V> void visit(V&& v)
  {
    v("ballRadius", ballRadius, 0.01f, 1.f);
    v("minRadius", minRadius, 0.f, 100.f);
    v("minRunRatio", minRunRatio, 0.f, 2.f);
    v("minBorderRatio", minBorderRatio, 0.f, 2.f);
    v("maxRunRatio", maxRunRatio, 0.5f, 10.f);
    v("maxGapRatio", maxGapRatio, 0.f, 2.f);
    v("minWidthRatio", minWidthRatio, 0.f, 2.f);
    v("maxWidthRatio", maxWidthRatio, 0.5f, 10.f);
    v("maxTriesPerRun", maxTriesPerRun, 0, 50);
    v("fieldStop", fieldStop, 1, 10);
    v("centreChordRatio", centreChordRatio, 0.f, 2.f);
    v("minOnLineRatio", minOnLineRatio, 0.f, 2.f);
    v("allowOnLineMergedAbove", allowOnLineMergedAbove);
    v("onLineMergedMaxRadius", onLineMergedMaxRadius, 0.f, 1000.f);
    v("mergeRatio", mergeRatio, 0.f, 5.f);
    v("boundaryMarginRatio", boundaryMarginRatio, 0.f, 10.f);
    v("minScore", minScore, 0.f, 1.f);
    v("maxCandidates", maxCandidates, 1, 200);
    v("usePrediction", usePrediction);
  }
};

class BallCandidateDetector
{
public:
  BallCandidateParams params;
  void detect(const Image& image, const geometry::CameraModel& camera, const FieldColor& color,
              const ScanLines& lines, const FieldBoundary& boundary, const BallPrediction* prediction,
              BallCandidates& out);

private:
  struct Extent
  {
    int lo = 0, hi = 0;       ///< first and last non-field pixel (inclusive)
    bool cutLo = false, cutHi = false;  ///< reached the image border
    bool tooLongLo = false, tooLongHi = false;  ///< reached the scan limit
    int nonField = 0, whiteDark = 0;
  };
  Extent scan(int x, int y, bool horizontal, int limit, int step, int stopPx) const;
  template<bool H, class Layout>
  static Extent scanAlong(const Image& image, const FieldColor& color, int x, int y, int limit, int step, int stopPx);
  /// radiusHere: the expected radius at (x, yc) when the caller has it (the same bits as
  /// camera->expectedBallRadius(x, yc))
  void tryHypothesis(float x, float yc, bool cutBottom, std::optional<double> radiusHere = std::nullopt);

  // per-frame context
  const Image* image = nullptr;
  const geometry::CameraModel* camera = nullptr;
  const FieldColor* color = nullptr;
  const FieldBoundary* boundary = nullptr;
  std::vector<BallCandidate> raw;  ///< reused
};
}  // namespace eeball
