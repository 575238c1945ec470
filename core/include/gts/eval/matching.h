#pragma once
// Matching the declared hypotheses of one view to its ground truth: which detections are true or
// false positives and which objects were missed, under one of the label sets the paper evaluates
// (Willow, Willow-Vis, Willow-20).
//
// How an instance takes part, per label set (GtRole):
//   label Ignore                 DontCare in every label set.
//   Original                     every other instance is Counted.
//   Vis                          fully occluded instances are Absent, the rest Counted.
//   Twenty                       instances below 20 % visible (MatchOptions::minVisibleFraction),
//                                fully occluded ones included, are DontCare; the others are
//                                Counted. With no fraction an instance is Counted unless labelled
//                                fully occluded (the label alone cannot say whether a partly
//                                visible object reaches 20 %).
// "Fully occluded" is the label FullyOccluded, or label Unknown with a known visible fraction of
// 0. An explicit Visible / Partial label says the object is present even if the computed fraction
// is 0 (the user overrides the computation); for the 20 % rule the fraction is the measure.
//
// Why Absent and DontCare differ: the paper's Willow-Vis removes fully occluded objects from the
// labels because they are not in the image at all, so a detection there is a claim the data
// cannot support - a false positive, exactly as if the label had never existed. Willow-20 stops
// requiring objects that are less than 20 % visible; as the paper's Table IX is scored (and the
// issue states), a detection of any instance below 20 % visible - 0 % included - is neither a
// true nor a false positive (Ignored).
//
// Matching is greedy: declared hypotheses in descending score (ties: file order) each take the
// not yet matched, non-Absent instance of the same object with the smallest translation error
// within translationTolerance and rotation error within rotationTolerance (ties: lower index).
// Each instance is matched at most once, so a second detection of the same object is a false
// positive. A hypothesis on a Counted instance is a TruePositive, on a DontCare instance
// Ignored, on none a FalsePositive. Counted instances left unmatched are Missed (FN).
#include <Eigen/Geometry>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "gts/dataset/hypothesis.h"
#include "gts/dataset/mesh.h"
#include "gts/dataset/types.h"
#include "gts/eval/counts.h"

namespace gts {

enum class LabelSet { Original, Vis, Twenty };
const char* toString(LabelSet s);  // "original", "vis", "twenty"
// Parses the names toString() gives; throws gts::Error on anything else.
LabelSet labelSetFromString(const std::string& s);

struct MatchOptions {
  // Largest distance (metres) between the model centre posed by the hypothesis and by the
  // ground truth.
  double translationTolerance = 0.03;
  // Largest rotation angle (radians) between the two poses. Off by default: most household
  // objects are symmetric in some way, and a plain angle would reject correct detections.
  double rotationTolerance = std::numeric_limits<double>::infinity();
  // Hypotheses scoring below are treated as not declared, on top of Hypothesis::declared, so a
  // threshold can be swept without touching the hypotheses.
  double minScore = -std::numeric_limits<double>::infinity();
  // Twenty: the visible fraction an instance needs to count.
  double minVisibleFraction = 0.2;
  // Per object id, the point of the model frame (metres) whose distance is measured: the
  // model's centre, so an off-centre model origin does not turn rotation errors into translation
  // errors. Objects not listed use the model-frame origin.
  std::map<int, Eigen::Vector3d> modelCentres;
};

enum class GtRole { Counted, DontCare, Absent };
enum class HypothesisStatus { TruePositive, FalsePositive, Ignored, NotDeclared };
enum class GtStatus { Detected, Missed, NotCounted };
const char* toString(GtRole r);
const char* toString(HypothesisStatus s);
const char* toString(GtStatus s);

struct HypothesisMatch {
  HypothesisStatus status = HypothesisStatus::NotDeclared;
  int matchedGt = -1;  // the instance it was matched to (TruePositive, Ignored), else -1
  // The closest instance of the same object by translation, whatever its role, distance or
  // match, for showing why a hypothesis failed ("object 7 is 10 cm away"); -1 when the view has
  // no instance of the object. For a NotDeclared hypothesis this says whether it would have
  // been right.
  int nearestGt = -1;
  // Errors to matchedGt when matched, else to nearestGt; infinity when there is neither.
  double translationError = std::numeric_limits<double>::infinity();  // metres
  double rotationError = std::numeric_limits<double>::infinity();     // radians
};

struct GtMatch {
  GtRole role = GtRole::Counted;
  GtStatus status = GtStatus::Missed;
  int hypothesis = -1;  // the hypothesis matched to it, else -1
};

// Indices refer to the vectors passed to matchView (the dataset's instance order and the
// HypothesisSet::forView order).
struct ViewMatch {
  std::vector<HypothesisMatch> hypotheses;
  std::vector<GtMatch> instances;
  Counts counts;
};

GtRole gtRole(const GtInstance& instance, LabelSet labels, const MatchOptions& options = {});

ViewMatch matchView(const std::vector<GtInstance>& instances,
                    const std::vector<Hypothesis>& hypotheses, const MatchOptions& options,
                    LabelSet labels);

// Angle (radians, in [0, pi]) of the rotation taking a to b.
double rotationAngle(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b);
// Centre of the mesh's bounding box, as a MatchOptions::modelCentres entry.
Eigen::Vector3d boundingBoxCentre(const Mesh& mesh);

}  // namespace gts
