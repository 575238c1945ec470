#pragma once
// Value types of the 3D view's public API, in their own header so the scene internals and the
// widget can share them without including each other.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <QMetaType>

namespace gts::ui {

// What the cloud's point colours show.
enum class CloudColorMode {
  Rgb,     // the sensor's colour image
  Depth,   // camera-frame z through a colour map (near warm, far cool)
  Height,  // height above the table plane when known, else -y (camera up), colour-mapped
};

// Independently toggled groups of actors.
enum class SceneLayer { Cloud, GroundTruth, Hypotheses, Frustum, TablePlane, Axes };
constexpr int kSceneLayerCount = 6;

// The result of a pick at a widget position.
struct CloudPick {
  enum class Kind { None, Instance, Hypothesis, Point };
  Kind kind = Kind::None;
  int index = -1;                                   // instance or hypothesis index, else -1
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  // camera-frame hit: mesh surface or cloud point
};

// The pose gizmo's handles: arrows translate along, rings rotate about the object's own axes.
enum class GizmoHandle { TranslateX, TranslateY, TranslateZ, RotateX, RotateY, RotateZ };
constexpr bool isTranslateHandle(GizmoHandle h) {
  return int(h) < 3;
}
// The object axis (0 x, 1 y, 2 z) a handle moves along or turns about.
constexpr int handleAxis(GizmoHandle h) {
  return int(h) % 3;
}

}  // namespace gts::ui

// pointPicked carries a camera-frame point and the pose signals a pose; QSignalSpy and queued
// connections need the types registered with Qt's meta-type system.
Q_DECLARE_METATYPE(Eigen::Vector3d)
Q_DECLARE_METATYPE(Eigen::Isometry3d)
