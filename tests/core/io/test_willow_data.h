#pragma once
// A small Willow dataset built in memory and written with the TUW writer, shared by the Willow
// tests: two objects (one with a textured mesh), training views, two scenes of two views.
#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <locale>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "gts/common/error.h"
#include "gts/io/pcd_io.h"
#include "gts/io/willow_format.h"

namespace gts::test {

inline CameraIntrinsics smallCamera() {
  CameraIntrinsics k;
  k.width = 64;
  k.height = 48;
  k.fx = k.fy = 52.5;
  k.cx = 31.5;
  k.cy = 23.5;
  return k;
}

// A tilted plane in front of the camera, with a colour gradient.
inline void makeViewImages(const CameraIntrinsics& k, int seed, cv::Mat& cloud, cv::Mat& color) {
  cv::Mat depth(k.height, k.width, CV_32F, cv::Scalar(0));
  color.create(k.height, k.width, CV_8UC3);
  for (int r = 0; r < k.height; ++r)
    for (int c = 0; c < k.width; ++c) {
      if ((r + c + seed) % 11 != 0) depth.at<float>(r, c) = 0.8f + 0.002f * r + 0.001f * seed;
      color.at<cv::Vec3b>(r, c) = cv::Vec3b(uchar(4 * c), uchar(5 * r), uchar(40 * seed));
    }
  cloud = cloudFromDepth(depth, k);
}

inline Eigen::Isometry3d somePose(double a, double b) {
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.rotate(Eigen::AngleAxisd(a, Eigen::Vector3d(1, 2, 3).normalized()));
  p.pretranslate(Eigen::Vector3d(0.1 * b, -0.05 * a, 0.9 + 0.01 * b));
  return p;
}

inline Mesh texturedQuad() {
  Mesh m;
  m.vertices = {{0, 0, 0}, {0.1f, 0, 0}, {0.1f, 0.1f, 0}, {0, 0.1f, 0}};
  m.uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  m.computeNormals();
  m.texture = cv::Mat(8, 8, CV_8UC3, cv::Scalar(20, 40, 60));
  return m;
}

struct WillowFixture {
  std::vector<ObjectModel> models;
  std::vector<SceneInfo> scenes;           // ids and names; views are in `views`
  std::vector<std::vector<View>> views;    // per scene
  std::vector<TrainingViewData> training;  // one per model
  Eigen::Vector3d gravity{0, 0.6, 0.8};
};

inline WillowFixture makeWillowFixture() {
  WillowFixture f;
  const CameraIntrinsics k = smallCamera();
  for (int id : {3, 12}) {
    ObjectModel m;
    m.id = id;
    m.name = "object_" + std::string(id < 10 ? "0" : "") + std::to_string(id);
    f.models.push_back(m);
    TrainingViewData t;
    t.intrinsics = k;
    makeViewImages(k, id, t.cloud, t.color);
    t.objectIndices = {5, 70, 71, 72, 1000 + id};
    t.cameraToObject = somePose(0.3 * id, 1.0);
    f.training.push_back(t);
  }
  for (int s = 0; s < 2; ++s) {
    SceneInfo scene;
    scene.id = s + 1;
    scene.name = s == 0 ? "T_01_willow_dataset" : "kitchen";  // the second gets T_02_kitchen
    f.scenes.push_back(scene);
    f.views.emplace_back();
    for (int v = 0; v < 2; ++v) {
      View view;
      view.sceneId = scene.id;
      view.viewId = v * 7;
      view.intrinsics = k;
      makeViewImages(k, 10 * s + v, view.cloud, view.color);
      if (v == 1) view.cameraToScene = somePose(0.2 * v + s, 2.0);
      GtInstance a;
      a.objectId = 3;
      a.instanceIndex = 1;
      a.pose = somePose(0.7 + s, v);
      a.visibleFraction = 0.25 * (v + 1);
      a.label = VisibilityLabel::Partial;
      a.provenance = Provenance::Manual;
      GtInstance b = a;
      b.objectId = 12;
      b.pose = somePose(-0.4, 3.0 + v);
      b.visibleFraction = std::nullopt;
      b.label = VisibilityLabel::Unknown;
      b.provenance = Provenance::Source;
      GtInstance c = a;
      c.instanceIndex = 2;
      c.pose = somePose(1.9, -1.0);
      c.visibleFraction = 0.0;
      c.label = VisibilityLabel::FullyOccluded;
      c.provenance = Provenance::Auto;
      view.instances = {a, b, c};
      f.views.back().push_back(view);
    }
  }
  return f;
}

// Writes the fixture as TUW under `root`.
inline void writeWillowFixture(const WillowFixture& f, const std::filesystem::path& root) {
  WriterOptions options;
  options.force = true;
  auto writer = makeWillowWriter(root, options);
  for (std::size_t i = 0; i < f.models.size(); ++i) {
    const Mesh mesh = i == 0 ? texturedQuad() : Mesh();
    cv::Mat xyz(5, 1, CV_32FC3, cv::Scalar(0.01 * (i + 1), 0.02, 0.03));
    cv::Mat rgb(5, 1, CV_8UC3, cv::Scalar(1, 2, 3));
    writer->writeModel(f.models[i], mesh, xyz, rgb);
    writer->writeTrainingView(f.models[i], 0, f.training[i]);
  }
  for (std::size_t s = 0; s < f.scenes.size(); ++s)
    for (const View& v : f.views[s])
      writer->writeView(f.scenes[s], v);
  writer->setGravity(f.gravity);
  writer->finish();
}

inline void expectErrorNaming(const std::function<void()>& f, const std::string& name) {
  try {
    f();
    ADD_FAILURE() << "no gts::Error for " << name;
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
  }
}

// The numbers of a small text file, for checking what the writer wrote.
inline std::vector<double> readNumbersForTest(const std::filesystem::path& file) {
  std::ifstream in(file);
  in.imbue(std::locale::classic());  // the file's numbers, whatever the test's locale
  std::vector<double> v;
  for (double x; in >> x;)
    v.push_back(x);
  return v;
}

inline double poseDistance(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return (a.matrix() - b.matrix()).cwiseAbs().maxCoeff();
}

}  // namespace gts::test
