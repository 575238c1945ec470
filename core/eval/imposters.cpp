#include "gts/eval/imposters.h"

namespace gts {

const ImposterPlacement* imposterAt(const std::vector<ImposterPlacement>& imposters, int sceneId,
                                    const Eigen::Vector3d& pointInScene, double margin) {
  for (const ImposterPlacement& p : imposters) {
    if (p.sceneId != sceneId) continue;
    const Eigen::Vector3d local = p.modelToScene.inverse() * pointInScene;
    const Eigen::Vector3d grow = Eigen::Vector3d::Constant(margin);
    if (Eigen::AlignedBox3d(p.bounds.min() - grow, p.bounds.max() + grow).contains(local))
      return &p;
  }
  return nullptr;
}

}  // namespace gts
