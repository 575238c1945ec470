#pragma once
// Multimodal blending (section V-C of the paper): per cluster and candidate object, a feature
// vector phi_j of the candidate's model scores (RANSAC and the three verification scores) and of
// their pairwise products with the metafeatures of Table II (feature-weighted linear stacking,
// Fig. 4); a linear ranking SVM learns w so that the true object's w.phi beats every other
// object's by a margin. At test time the candidate with the highest w.phi is the detection, and a
// threshold on that score rejects clusters that are no trained object (imposters).
//
// Scores are taken as shares of the cluster's test features of their modality (RANSAC of its
// SIFT features): a raw count grows with the cluster's size, so weights learnt on the simulated
// occlusions would not carry over to clusters of another size, and the regulariser would weigh
// modalities by how many features they happen to have.
#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "gts/detect/features.h"

namespace gts::detect {

struct CandidateResult;

// The paper's three methods: the hand-set rules (rules.h), blending of the model scores alone,
// blending of the scores and their products with the metafeatures.
enum class BlendMethod { None, Scores, ScoresAndMetafeatures };
const char* toString(BlendMethod m);  // "none", "blending", "blending+mf"
// Parses toString's names; throws gts::Error on anything else.
BlendMethod blendMethodFromString(const std::string& s);

constexpr int kBlendScores = 4;  // ransac, sift, color, shape
// Length of phi for a method: 4 scores, or 4 x (1 + 7 metafeatures); 0 for None.
int blendFeatureCount(BlendMethod m);
// "ransac", "sift", ..., "median_saturation*color", ... for reports.
std::string blendFeatureName(BlendMethod m, int i);

// A candidate's four scores as shares of the cluster's features (see above).
std::array<double, kBlendScores> blendScores(const CandidateResult& c,
                                             const std::array<int, kModalities>& clusterFeatures);
// phi for `m` (empty for None).
std::vector<double> blendFeatures(BlendMethod m, const CandidateResult& c,
                                  const std::array<int, kModalities>& clusterFeatures);

// One training cluster: phi of each of its candidates and which of them is the object really
// there (-1: none is, so the cluster teaches nothing about ranking and is left out).
struct BlendExample {
  std::vector<std::vector<double>> candidates;
  int truth = -1;
};

struct BlendTrainParams {
  // liblinear's C = 1 / lambda of the paper's objective, per ranking constraint.
  double C = 1.0;
  double epsilon = 0.01;  // the dual solver's stopping tolerance
};

struct Blender {
  BlendMethod method = BlendMethod::None;
  std::vector<double> weights;  // blendFeatureCount(method) of them
  int examples = 0, pairs = 0;  // what it was trained on
  // Share of the training clusters whose true object ranks first.
  double trainingAccuracy = 0;
  double score(const std::vector<double>& phi) const;  // w . phi
};

// Trains the ranking SVM of the paper: for every example and every candidate j other than the
// true one, the constraint w.phi_truth >= w.phi_j + 1 - xi, and one more against the objects that
// are no candidate at all (phi = 0), so that a true object scores above 0 and the imposter
// threshold means the same in every cluster. Solved as liblinear's L2-regularised hinge-loss SVM
// on the differences phi_truth - phi_j, without a bias (a bias would cancel in a difference).
// Throws gts::Error when there is no usable example.
Blender trainBlender(BlendMethod m, const std::vector<BlendExample>& examples,
                     const BlendTrainParams& params = {});

// The blenders kept with a models folder (blender.json beside models.json), for the models they
// were trained with.
struct BlenderSet {
  std::string modelsHash;  // ModelSet::inputHash of the models the examples came from
  Blender scores, scoresAndMetafeatures;
  int occlusions = 0;  // simulated occlusions run
  double seconds = 0;  // to simulate and train
  const Blender* of(BlendMethod m) const;
};

std::filesystem::path blenderFileOf(const std::filesystem::path& modelsFolder);
// Written staged and renamed into place. Throws gts::Error.
void writeBlenderSet(const BlenderSet& set, const std::filesystem::path& file);
// Throws gts::Error naming the file when it is missing, malformed, or its weights do not fit
// the methods.
BlenderSet readBlenderSet(const std::filesystem::path& file);

}  // namespace gts::detect
