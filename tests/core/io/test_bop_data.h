#pragma once
// A small dataset built in memory for the BOP, open and convert tests: two box-shaped objects and
// one scene of two views whose instances carry every kind of ground truth (full BOP stats, a
// visible fraction only, nothing; labels of each provenance; masks), written with makeBopWriter.
#include <Eigen/Geometry>
#include <filesystem>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "gts/dataset/mesh.h"
#include "gts/dataset/types.h"
#include "gts/io/bop_format.h"

namespace gts::test {

inline Mesh boxMesh(float sx, float sy, float sz) {
  Mesh m;
  for (int i = 0; i < 8; ++i)
    m.vertices.emplace_back((i & 1 ? 0.5f : -0.5f) * sx, (i & 2 ? 0.5f : -0.5f) * sy,
                            (i & 4 ? 0.5f : -0.5f) * sz);
  const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : faces) {
    m.triangles.emplace_back(f[0], f[1], f[2]);
    m.triangles.emplace_back(f[0], f[2], f[3]);
  }
  return m;
}

struct BopTestData {
  std::vector<ObjectModel> models;
  std::vector<Mesh> meshes;
  SceneInfo scene;
  std::vector<View> views;
};

inline Eigen::Isometry3d testPose(double angle, const Eigen::Vector3d& axis,
                                  const Eigen::Vector3d& t) {
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.linear() = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  p.translation() = t;
  return p;
}

inline cv::Mat rectMask(cv::Size size, cv::Rect r) {
  cv::Mat m = cv::Mat::zeros(size, CV_8U);
  m(r).setTo(255);
  return m;
}

inline BopTestData makeBopTestData() {
  BopTestData d;
  d.models.resize(2);
  d.models[0].id = 1;
  d.models[0].name = "cereal_box";  // not obj_000001: must survive through models_info
  d.models[1].id = 2;
  d.models[1].name = bop::defaultObjectName(2);
  d.meshes = {boxMesh(0.10f, 0.06f, 0.04f), boxMesh(0.05f, 0.05f, 0.05f)};
  d.scene.id = 3;
  d.scene.name = "000003";

  CameraIntrinsics k;
  k.fx = 60;
  k.fy = 61;
  k.cx = 31.5;
  k.cy = 23.5;
  k.width = 64;
  k.height = 48;
  const cv::Size size(k.width, k.height);
  for (int viewId : {0, 5}) {
    View v;
    v.sceneId = d.scene.id;
    v.viewId = viewId;
    v.intrinsics = k;
    v.color.create(size, CV_8UC3);
    v.depth.create(size, CV_32F);
    for (int r = 0; r < size.height; ++r)
      for (int c = 0; c < size.width; ++c) {
        v.color.at<cv::Vec3b>(r, c) = cv::Vec3b(uchar(4 * c), uchar(5 * r), uchar(viewId * 20));
        // A tilted plane with a hole of missing measurements.
        v.depth.at<float>(r, c) =
            (r > 10 && r < 15 && c < 8) ? 0.f : 0.7f + 0.003f * c + 0.0021f * r;
      }
    v.cameraToScene = testPose(0.3 + viewId, {0.2, 1, 0.1}, {0.1 * viewId, -0.2, 1.1});

    GtInstance a;  // full BOP stats, source label
    a.objectId = 1;
    a.instanceIndex = 0;
    a.pose = testPose(0.7 + viewId, {1, 2, 3}, {0.05, -0.02, 0.75});
    a.label = VisibilityLabel::Visible;
    a.visibleFraction = 0.875;
    VisibilityStats s;
    s.pxCountAll = 400;
    s.pxCountValid = 380;
    s.pxCountVisib = 350;
    s.visibFract = 0.875;
    s.bboxObj = {10, 12, 20, 20};
    s.bboxVisib = {10, 14, 20, 18};
    a.stats = s;

    GtInstance b;  // a visible fraction only, manual label
    b.objectId = 2;
    b.instanceIndex = 0;
    b.pose = testPose(-1.2, {0, 1, 0.5}, {-0.08, 0.03, 0.9 + 0.01 * viewId});
    b.label = VisibilityLabel::Partial;
    b.provenance = Provenance::Manual;
    b.visibleFraction = 0.4;

    GtInstance c;  // second instance of object 1, nothing but pose and an automatic label
    c.objectId = 1;
    c.instanceIndex = 1;
    c.pose = testPose(2.5, {-1, 0.3, 0.2}, {0.1, 0.08, 1.2});
    c.label = VisibilityLabel::FullyOccluded;
    c.provenance = Provenance::Auto;

    v.instances = {a, b, c};
    v.masks = {rectMask(size, {10, 12, 20, 20}), rectMask(size, {40, 5, 10, 8 + viewId}),
               rectMask(size, {2, 30, 6, 6})};
    v.masksVisib = {rectMask(size, {10, 14, 20, 18}), rectMask(size, {40, 5, 5, 8}),
                    cv::Mat::zeros(size, CV_8U)};
    ViewInfo info;
    info.id = viewId;
    d.scene.views.push_back(info);
    d.views.push_back(v);
  }
  return d;
}

// Writes `d` (models, the scene, gravity) as a BOP dataset under `root`.
inline void writeBopTestData(const BopTestData& d, const std::filesystem::path& root,
                             const Eigen::Vector3d& gravity = {0, 0.6, 0.8}) {
  auto writer = makeBopWriter(root, {true});
  for (std::size_t i = 0; i < d.models.size(); ++i)
    writer->writeModel(d.models[i], d.meshes[i], cv::Mat(), cv::Mat());
  for (const View& v : d.views)
    writer->writeView(d.scene, v);
  writer->setGravity(gravity);
  writer->finish();
}

}  // namespace gts::test
