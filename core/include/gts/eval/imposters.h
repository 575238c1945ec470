#pragma once
// Where a detection stands relative to the imposters a dataset records: a false positive whose
// posed model centre lies on an imposter is a detection of something that is none of the
// dataset's objects, the failure the paper's colour check and ratio test are there to prevent.
#include <vector>

#include <Eigen/Geometry>

#include "gts/dataset/types.h"

namespace gts {

// The imposter of scene `sceneId` whose box, grown by `margin` metres on every side, holds
// `pointInScene` (scene frame); nullptr when none does.
const ImposterPlacement* imposterAt(const std::vector<ImposterPlacement>& imposters, int sceneId,
                                    const Eigen::Vector3d& pointInScene, double margin = 0.02);

}  // namespace gts
