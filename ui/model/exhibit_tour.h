// The attract mode's tour: every shown dataset's tour steps one after another, looping. Where
// the tour is at a time since attract mode began, and where the observer camera is then (the
// scene's camera turned about its target by the step's orbit, so the path is a function of time
// alone: an accelerated clock gives the same pictures, and a reset starts the same tour again).
// No GL, no ImGui.
#pragma once

#include <vector>

#include "vvrt/raycast/volume.h"
#include "vvrt/ui/model/exhibit_config.h"

namespace vvrt::ui {

struct TourPosition {
  std::size_t dataset = 0;  // index into the tour's datasets
  std::size_t step = 0;     // index into that dataset's tour
  double stepSeconds = 0;   // seconds into the step
  double progress = 0;      // stepSeconds / the step's length, in [0, 1)
  double turnDegrees = 0;   // the observer's turn about the target so far in this dataset
  double riseDegrees = 0;   // and its rise
};

class ExhibitTour {
 public:
  // The datasets shown (a dataset that could not be loaded is not in here).
  explicit ExhibitTour(std::vector<const ExhibitDataset*> datasets);
  double loopSeconds() const { return loop_; }
  bool empty() const { return datasets_.empty(); }
  std::size_t datasetCount() const { return datasets_.size(); }
  const ExhibitDataset& dataset(std::size_t i) const { return *datasets_[i]; }
  // Where the tour is `seconds` after attract mode began (negative counts as 0).
  TourPosition at(double seconds) const;
  const TourStep& step(const TourPosition& p) const { return datasets_[p.dataset]->tour[p.step]; }

 private:
  std::vector<const ExhibitDataset*> datasets_;
  double loop_ = 0;
};

// `start` turned by `turnDegrees` about its up axis through its target, and raised by
// `riseDegrees` towards the up axis (held short of it).
Camera touredCamera(const Camera& start, double turnDegrees, double riseDegrees);

// How far a visitor may take the view from the dataset's starting one (constrained interaction:
// the object stays the focus, a drag cannot lose it). Distances are fractions of the start's
// eye-to-target distance.
struct VisitorOrbitLimits {
  float nearest = 0.5f, farthest = 1.6f;  // the eye's distance to the target
  float panRadius = 0.35f;                // how far the target may move from the start's
  float maxElevationDegrees = 75.0f;      // above or below the horizontal through the target
};

// `c` moved back within the limits about `start` (unchanged when it is within them): the target
// pulled towards the start's, then the eye onto the allowed distance and elevation, looking the
// same way round.
Camera limitVisitorCamera(const Camera& c, const Camera& start, const VisitorOrbitLimits& limits = {});

// More freedom near a point of interest (PointOfInterest, exhibit_config.h): while the view's
// target is near one, the visitor may come closer and look from steeper angles, and the target
// may wander about the point even where it lies beyond the usual pan radius. Loosened gradually
// (full within half the radius, none beyond it), so nothing snaps as a drag goes by.
// How near `target` is to the points, 0 (beyond every radius) to 1 (within half a radius of
// one), and the limits that closeness gives (the base's, loosened towards the nearest point's).
float pointOfInterestCloseness(const glm::vec3& target, const std::vector<PointOfInterest>& points,
                               std::size_t* which = nullptr);
VisitorOrbitLimits limitsNear(const glm::vec3& target, const std::vector<PointOfInterest>& points,
                              const VisitorOrbitLimits& base = {});

// limitVisitorCamera with the points: the target may stay within the usual pan radius or within
// a point's radius; the distance and elevation limits are limitsNear's at that target.
Camera limitVisitorCamera(const Camera& c, const Camera& start, const std::vector<PointOfInterest>& points,
                          const VisitorOrbitLimits& base = {});

}  // namespace vvrt::ui
