#pragma once
// Training data for blending, made as the paper makes it (section V-C): each trained object is
// seen from about ten poses around its training views, occluding objects from a separate set
// (procedural boxes, cans and bottles of the generator, seeded apart from any dataset's objects:
// the paper's Challenge models) are stood at random poses between it and the camera, the scene is
// rendered on a table through the Kinect-like sensor model, and the detector's stages after
// segmentation run on the object's visible pixels. Each run gives a cluster with every
// candidate's scores and metafeatures and which object is really there.
//
// The views are rendered from each object's mesh (at tabletop distances, not the training
// views' close-ups, so that cluster sizes and the visible-ratio metafeature are those of a test
// scene), so an object needs a coloured mesh; one without is left out with a note.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "gts/common/progress.h"
#include "gts/dataset/dataset.h"
#include "gts/detect/blend.h"
#include "gts/detect/detector.h"

namespace gts::detect {

struct OcclusionParams {
  int viewsPerObject = 10;
  int occlusionsPerView = 8;
  int occluders = 8;  // objects in the separate occluder set
  // Occlusions leaving less of the object visible are drawn again (a cluster that small is
  // dropped by segmentation at test time).
  double minVisible = 0.2;
  double minDistance = 0.7, maxDistance = 1.3;  // camera to object, metres
  std::uint64_t seed = 1;
};

struct OcclusionSample {
  int objectId = 0;
  double visibleFraction = 1;
  ClusterResult cluster;  // the detector's result; candidates' objectId name the candidates
  // Index into cluster.candidates of the object really there; -1 when no candidate is.
  int truth() const;
};

struct OcclusionRun {
  std::vector<OcclusionSample> samples;  // object by object, view by view
  std::vector<std::string> notes;        // objects left out, and why
  double seconds = 0;                    // wall clock
  // Thread seconds spent making the views (render, sensor) and running the detector on them.
  double renderSeconds = 0, detectSeconds = 0;
  StageTimes stages;  // the detector's part, by stage (thread seconds)
};

// An object's mesh by id; null (or a gts::Error) when it has none.
using MeshOf = std::function<std::shared_ptr<const Mesh>(int objectId)>;

// Runs every object of the detector's models that has a coloured mesh. Reports per sample;
// cancellable (gts::Cancelled).
OcclusionRun simulateOcclusions(const MeshOf& meshOf, const Detector& detector,
                                const OcclusionParams& params, ProgressSink& progress,
                                int threads = 0);
// With the meshes of `dataset`.
OcclusionRun simulateOcclusions(const Dataset& dataset, const Detector& detector,
                                const OcclusionParams& params, ProgressSink& progress,
                                int threads = 0);

// The samples as ranking examples for one method.
std::vector<BlendExample> blendExamples(BlendMethod m, const std::vector<OcclusionSample>& samples);

}  // namespace gts::detect
