#pragma once
// Poses found from the cluster's shape alone, for what SIFT cannot place. RANSAC needs a few
// right descriptor matches, which an object with little texture, or showing only its plain
// side, does not give (the paper, section VII: most of its remaining misses). An object
// standing on the table has only three free parameters: where on the plane and its turn about
// the normal. So each object whose height on one of its faces matches the cluster's is placed
// on the plane under the cluster at a few turns, aligned to the cluster's points by ICP, and
// judged by the share of the cluster it explains against the share of itself the sensor sees
// through (model points in front of which the sensor measured something farther away).
#include <Eigen/Geometry>
#include <array>
#include <functional>
#include <limits>
#include <vector>

#include "gts/common/progress.h"
#include "gts/detect/models.h"
#include "gts/detect/pose.h"
#include "gts/detect/refine.h"
#include "gts/detect/segment.h"

namespace gts::detect {

struct RestingFitParams {
  // 1 = on; 0 = the paper's detector, poses from descriptors only.
  int enabled = 1;
  double heightTolerance = 0.02;  // the face's height against the cluster's top, metres
  int turns = 8;                  // starting turns about the plane's normal
  int points = 300;               // cluster points aligned (an even subsample)
  int coarsePoints = 60;          // of them, to choose each object's start
  int coarseIterations = 5;       // of ICP, per start
  int settleIterations = 10;      // of ICP, for each object's best start
  double captureDistance = 0.03;  // ICP's pairing distance in its first round, then `radius`
  double radius = 0.01;           // a cluster point within this of the model is explained
  double throughDepth = 0.02;     // the sensor sees this far behind a model point: seen through
  double minExplained = 0.6;      // a fit must explain this share of the cluster
  double maxSeenThrough = 0.15;   // and show at most this share of its pixels seen through
  // A fit replaces an object's RANSAC pose when its score is this much higher.
  double margin = 0.05;
  // 1 = a fit's box twins (boxTwins) compete on appearance: a can or a box explains the cluster
  // as well upside down, turned half round or (square across) a quarter, and the shape alone
  // chose among them by chance. 0 = the fit's own pose.
  int twins = 1;
  double twinMargin = 0.02;  // a twin's score may be this much below the fit's
  // Twins of a round object (a can) are turned about its axis in steps of 360 / roundTurns
  // degrees; 0 = none (before them: a can square across the upright axis had its quarter turns).
  int roundTurns = 12;
};

struct RestingFit {
  int object = -1;  // index into the model set
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  double explained = 0;    // share of the cluster's points within radius of the model
  double seenThrough = 0;  // share of the model's projected pixels the sensor sees behind
  double score() const { return explained - seenThrough; }
};

// An even subsample of `points`: every (size / count)-th, so between `count` and twice as many
// (all of them when fewer); RestingFitParams::points is what a fit is made and judged on.
std::vector<Eigen::Vector3f> restingFitSample(const std::vector<Eigen::Vector3f>& points,
                                              int count);

// How well `pose` of object `object` fits `points` (camera frame) of `view` (RestingFit's two
// shares; the object index and pose are the arguments).
RestingFit judgeFit(const DetectionView& view, const ModelSet& models, const RefineIndex& refine,
                    int object, const Eigen::Isometry3d& pose,
                    const std::vector<Eigen::Vector3f>& points, const RestingFitParams& params);

// The poses that put the model's box (SiftIndex::faceLows: `lows`) where `pose` puts it: `pose`
// first, then turned half round about each of the box's axes through its centre (which keeps a
// box resting on a face resting on it), and, when the box's two sides across `up` (the plane's
// normal, camera frame) are as long within `square` (a share of the longer), the quarter turns
// about the upright axis with them; and about a model axis the object is `round` about
// (SiftIndex::roundAxes; the upright one first), its turns in steps of 360 / roundTurns degrees.
// Each pose once: 4 for an oblong box, 8 for a square one, 2 x roundTurns for a can.
std::vector<Eigen::Isometry3d> boxTwins(const Eigen::Isometry3d& pose,
                                        const std::array<double, 6>& lows,
                                        const std::array<bool, 3>& round, const Eigen::Vector3d& up,
                                        int roundTurns = RestingFitParams{}.roundTurns,
                                        double square = 0.1);

// Of `fit` and those of its box twins whose score is within params.twinMargin of its own (and
// that meet minExplained and maxSeenThrough), the one `appearance` rates highest (the fit's own
// pose on a tie): the shape cannot tell them apart, what the object looks like can. When neither
// the fit nor any such twin scores above `mustBeat` (what the caller would keep it for), the
// fit is returned without asking `appearance`: its answer could not change what the caller does.
RestingFit turnedByAppearance(const RestingFit& fit, const DetectionView& view,
                              const std::vector<Eigen::Vector3f>& points, const SiftIndex& index,
                              const RefineIndex& refine, const Eigen::Vector3d& up,
                              const RestingFitParams& params,
                              const std::function<double(const Eigen::Isometry3d&)>& appearance,
                              double mustBeat = -std::numeric_limits<double>::infinity());

// Per object, its best resting fit to the cluster (`points`: restingFitSample's) that meets
// minExplained and maxSeenThrough, best first. Needs the cluster's plane; none without it. Throws
// gts::Cancelled between objects.
std::vector<RestingFit> fitResting(const DetectionView& view, const Cluster& cluster,
                                   const std::vector<Eigen::Vector3f>& points,
                                   const SiftIndex& index, const RefineIndex& refine,
                                   const RestingFitParams& params,
                                   const ProgressSink* cancel = nullptr);

}  // namespace gts::detect
