#pragma once
// A tiny but complete dataset (two boxes in one 16x12 view, two views) written with the project's
// own writers, for the harnesses that fuzz one file of a whole dataset and for the seed corpora.
#include <Eigen/Geometry>
#include <filesystem>

#include <opencv2/core.hpp>

#include "gts/dataset/types.h"
#include "gts/io/dataset_writer.h"

namespace gts::fuzz {

// A 10 x 8 x 6 cm box: 8 corners, 12 triangles.
inline Mesh tinyBox() {
  Mesh m;
  for (int i = 0; i < 8; ++i)
    m.vertices.emplace_back(i & 1 ? 0.05f : -0.05f, i & 2 ? 0.04f : -0.04f, i & 4 ? 0.03f : -0.03f);
  m.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                 {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  m.computeNormals();
  return m;
}

inline void writeTinyDataset(DatasetFormat format, const std::filesystem::path& root) {
  auto writer = makeDatasetWriter(format, root);
  CameraIntrinsics k{20.0, 20.0, 7.5, 5.5, 16, 12};
  const Mesh box = tinyBox();
  for (int id : {1, 2}) {
    ObjectModel m;
    m.id = id;
    m.name = "box_" + std::to_string(id);
    writer->writeModel(m, box, cv::Mat(), cv::Mat());
  }
  SceneInfo scene;
  scene.id = 1;
  scene.name = "tiny";
  for (int v = 0; v < 2; ++v) {
    View view;
    view.sceneId = 1;
    view.viewId = v;
    view.intrinsics = k;
    view.color = cv::Mat(12, 16, CV_8UC3, cv::Scalar(40, 80, 120 + 40 * v));
    view.depth = cv::Mat(12, 16, CV_32F, cv::Scalar(0.9f));
    view.cameraToScene = Eigen::Isometry3d::Identity();
    for (int i = 0; i < 2; ++i) {
      GtInstance g;
      g.objectId = 1 + i;
      g.pose.translation() = Eigen::Vector3d(-0.05 + 0.1 * i, 0.0, 0.8);
      g.visibleFraction = 0.5 + 0.25 * i;
      g.label = i ? VisibilityLabel::Partial : VisibilityLabel::Visible;
      view.instances.push_back(g);
    }
    writer->writeView(scene, view);
  }
  writer->setGravity(Eigen::Vector3d(0, 1, 0));
  ImposterPlacement imposter;
  imposter.sceneId = 1;
  imposter.name = "imposter";
  imposter.modelToScene.translation() = Eigen::Vector3d(0.2, 0.0, 0.8);
  imposter.bounds =
      Eigen::AlignedBox3d(Eigen::Vector3d(-0.03, -0.03, 0), Eigen::Vector3d(0.03, 0.03, 0.1));
  writer->addImposter(imposter);
  writer->finish();
}

}  // namespace gts::fuzz
