// The 3D view with a real widget under Xvfb: a synthetic tabletop (a table and two boxes
// ray-cast by the core renderer, back-projected into an organized cloud) with ground-truth
// meshes and hypotheses. Checks what a user sees in the framebuffer: the cloud, the sensor
// camera lining up with the image, highlighting, layer toggles, colour modes, picking by
// real mouse clicks, and dragging a pose with the gizmo's handles.
#include <QVTKOpenGLNativeWidget.h>
#include <QMouseEvent>
#include <QSignalSpy>
#include <QSurfaceFormat>
#include <QtTest>
#include <cmath>
#include <filesystem>
#include <set>

#include <vtkCamera.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>

#include "gts/dataset/types.h"
#include "gts/render/primitives.h"
#include "gts/render/renderer.h"
#include "gts/ui/cloud_view.h"
#include "gts/ui/cloud_view_cloud.h"
#include "gts/ui/object_palette.h"
#include "gts/ui/pose_gizmo.h"
#include "gts/ui/view_bundle.h"
#include "ui_test_support.h"

using gts::ui::CloudColorMode;
using gts::ui::CloudPick;
using gts::ui::CloudView;
using gts::ui::GizmoHandle;
using gts::ui::SceneLayer;

namespace {

constexpr int kWidgetW = 900, kWidgetH = 600;  // not 4:3, so the aspect handling is exercised

Eigen::Isometry3d poseOf(const Eigen::Matrix3d& r, const Eigen::Vector3d& t) {
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.linear() = r;
  p.translation() = t;
  return p;
}

// Deterministic per-pixel noise in [-1, 1], so RGB images have many distinct colours.
double noise(int u, int v) {
  unsigned h = unsigned(u) * 73856093u ^ unsigned(v) * 19349663u;
  h ^= h >> 13;
  h *= 0x5bd1e995u;
  h ^= h >> 15;
  return (h % 2001) / 1000.0 - 1.0;
}

double colourDistance(QRgb a, QRgb b) {
  return std::sqrt(std::pow(qRed(a) - qRed(b), 2) + std::pow(qGreen(a) - qGreen(b), 2) +
                   std::pow(qBlue(a) - qBlue(b), 2));
}

// Mean colour of a 5x5 patch: point splats leave single-pixel gaps at some zooms.
QRgb patch(const QImage& img, QPointF at) {
  const int cx = int(std::lround(at.x())), cy = int(std::lround(at.y()));
  int r = 0, g = 0, b = 0, n = 0;
  for (int y = cy - 2; y <= cy + 2; ++y)
    for (int x = cx - 2; x <= cx + 2; ++x) {
      if (!img.valid(x, y)) continue;
      const QRgb p = img.pixel(x, y);
      r += qRed(p), g += qGreen(p), b += qBlue(p), ++n;
    }
  return n ? qRgb(r / n, g / n, b / n) : qRgb(0, 0, 0);
}

double meanAbsDiff(const QImage& a, const QImage& b) {
  double sum = 0;
  int n = 0;
  for (int y = 0; y < std::min(a.height(), b.height()); y += 3)
    for (int x = 0; x < std::min(a.width(), b.width()); x += 3, ++n) {
      const QRgb p = a.pixel(x, y), q = b.pixel(x, y);
      sum += std::abs(qRed(p) - qRed(q)) + std::abs(qGreen(p) - qGreen(q)) +
             std::abs(qBlue(p) - qBlue(q));
    }
  return n ? sum / (3.0 * n) : 0;
}

int changedPixels(const QImage& a, const QImage& b) {
  int n = 0;
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x)
      n += colourDistance(a.pixel(x, y), b.pixel(x, y)) > 30;
  return n;
}

using gts::uitest::sendMouse;

// A hover: a move with no button down.
void hover(QWidget* w, QPoint pos) {
  QMouseEvent e(QEvent::MouseMove, pos, w->mapToGlobal(pos), Qt::NoButton, Qt::NoButton,
                Qt::NoModifier);
  QApplication::sendEvent(w, &e);
}

// Whether some pixel within 2 px of `at` satisfies `pred`: the handles' lines are 3 px wide.
template <typename Pred>
bool anyPixelNear(const QImage& img, QPointF at, Pred pred) {
  const int cx = int(std::lround(at.x())), cy = int(std::lround(at.y()));
  for (int y = cy - 2; y <= cy + 2; ++y)
    for (int x = cx - 2; x <= cx + 2; ++x)
      if (img.valid(x, y) && pred(img.pixel(x, y))) return true;
  return false;
}
bool reddish(QRgb p) {
  return qRed(p) > qGreen(p) + 60 && qRed(p) > qBlue(p) + 60;
}
bool greenish(QRgb p) {
  return qGreen(p) > qRed(p) + 60 && qGreen(p) > qBlue(p) + 40;
}
bool bluish(QRgb p) {
  return qBlue(p) > qRed(p) + 60 && qBlue(p) > qGreen(p) + 30;
}
bool yellowish(QRgb p) {
  return qRed(p) > 200 && qGreen(p) > 170 && qBlue(p) < 120;
}

// Camera pose as one vector, to tell whether anything moved it.
Eigen::Matrix<double, 9, 1> cameraState(CloudView* view) {
  vtkCamera* c = view->renderer()->GetActiveCamera();
  Eigen::Matrix<double, 9, 1> s;
  c->GetPosition(s.data());
  c->GetFocalPoint(s.data() + 3);
  c->GetViewUp(s.data() + 6);
  return s;
}

QString str(const QPointF& p) {
  return QString("(%1, %2)").arg(p.x()).arg(p.y());
}

}  // namespace

class CloudViewTest : public QObject {
  Q_OBJECT
 private:
  gts::CameraIntrinsics k_;
  Eigen::Vector3d n_;  // table normal (towards the camera) in the camera frame
  double d_ = 0;
  Eigen::Isometry3d tablePose_, poseA_, poseB_, poseC_;
  std::shared_ptr<const gts::Mesh> boxA_, boxB_, boxC_;
  std::shared_ptr<gts::ui::ViewBundle> bundle_;
  std::unique_ptr<CloudView> view_;
  int validPixels_ = 0;
  // For the gizmo: instance A again, but its model's origin is off its mesh's bounding-box
  // centre (the mesh shifted by offsetA_, the pose shifted back), so the posed mesh lies where
  // A's points are while the rotation pivot differs from the pose origin.
  std::shared_ptr<gts::ui::ViewBundle> gizmoBundle_;
  Eigen::Vector3d offsetA_ = Eigen::Vector3d(0.03, -0.02, 0.04);
  Eigen::Isometry3d shiftedA_;
  double diameterA_ = 0;

  Eigen::Vector3d pivotOf(const Eigen::Isometry3d& pose) const { return pose * offsetA_; }

  // Instance A selected with the gizmo on it, in gizmoBundle_.
  void showGizmoOnA() {
    view_->setBundle(gizmoBundle_);
    view_->setSelectedInstance(0);
    view_->showPoseGizmo(shiftedA_, diameterA_);
    view_->renderNow();
  }

  // Press at `from`, move in `steps` equal steps to `to`, optionally release there.
  void drag(QPointF from, QPointF to, int steps, bool release = true) {
    const QPoint p0 = from.toPoint();
    sendMouse(view_.get(), QEvent::MouseButtonPress, p0, Qt::LeftButton);
    for (int k = 1; k <= steps; ++k) {
      const QPointF p = from + (to - from) * (double(k) / steps);
      sendMouse(view_.get(), QEvent::MouseMove, p.toPoint(), Qt::LeftButton);
    }
    if (release) sendMouse(view_.get(), QEvent::MouseButtonRelease, to.toPoint(), Qt::NoButton);
  }

  // The pixel of a camera-frame point in the widget, from the intrinsics alone: looking through
  // the sensor, the image height spans the widget height and the image centre sits at the
  // widget centre.
  QPointF expectedWidgetPixel(const Eigen::Vector3d& p, int w = kWidgetW, int h = kWidgetH) const {
    const Eigen::Vector2d uv = k_.project(p);
    const double s = std::min(double(h) / k_.height, double(w) / k_.width);
    return {w / 2.0 - 0.5 + (uv.x() - 0.5 * (k_.width - 1)) * s,
            h / 2.0 - 0.5 + (uv.y() - 0.5 * (k_.height - 1)) * s};
  }

  QImage grab(const QString& name) {
    view_->renderNow();
    QImage img = view_->grabFramebuffer();
    img.save(QString(GTS_TEST_TMP) + "/cloud_view_" + name + ".png");
    return img;
  }

  void showAll() {
    for (SceneLayer l : {SceneLayer::Cloud, SceneLayer::GroundTruth, SceneLayer::Hypotheses,
                         SceneLayer::Frustum, SceneLayer::TablePlane, SceneLayer::Axes})
      view_->setLayerVisible(l, true);
    view_->setColorMode(CloudColorMode::Rgb);
    view_->setSelectedInstance(-1);
    view_->setSelectedHypothesis(-1);
    view_->resetCamera();
  }

  // The table, the boxes standing on it, their rendered depth back-projected into a cloud.
  void buildScene() {
    k_.cx = 315.0;  // off-centre principal point, as real sensors have
    k_.cy = 243.0;
    const double tilt = 35.0 * M_PI / 180.0;  // the camera looks down at the table
    n_ = Eigen::Vector3d(0, -std::cos(tilt), -std::sin(tilt));
    const Eigen::Vector3d p0(0, 0.05, 1.0);
    d_ = -n_.dot(p0);
    Eigen::Matrix3d rt;
    rt.col(0) = Eigen::Vector3d::UnitX();
    rt.col(2) = n_;
    rt.col(1) = n_.cross(Eigen::Vector3d::UnitX());
    const Eigen::Vector3d xt = rt.col(0), yt = rt.col(1);
    tablePose_ = poseOf(rt, p0);
    const Eigen::Matrix3d spin =
        rt * Eigen::AngleAxisd(25.0 * M_PI / 180.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    poseA_ = poseOf(spin, p0 - 0.13 * xt + 0.02 * yt + 0.05 * n_);
    poseB_ = poseOf(rt, p0 + 0.15 * xt - 0.06 * yt + 0.08 * n_);
    poseC_ = poseOf(rt, p0 - 0.02 * xt + 0.22 * yt + 0.03 * n_);
    auto table = std::make_shared<gts::Mesh>(gts::makePlane(0.9f, 0.7f, 4));
    boxA_ = std::make_shared<gts::Mesh>(gts::makeBox(0.12f, 0.08f, 0.10f, 2));
    boxB_ = std::make_shared<gts::Mesh>(gts::makeBox(0.07f, 0.07f, 0.16f, 2));
    boxC_ = std::make_shared<gts::Mesh>(gts::makeBox(0.06f, 0.06f, 0.06f, 2));

    gts::Renderer renderer;
    const int hTable = renderer.addMesh(table), hA = renderer.addMesh(boxA_),
              hB = renderer.addMesh(boxB_);
    gts::RenderOptions opt;
    opt.normals = true;
    // C is labelled fully occluded: it is in the labels but not in the sensor's picture.
    const gts::RenderOutput out =
        renderer.render(k_, {{hTable, tablePose_}, {hA, poseA_}, {hB, poseB_}}, opt);

    auto view = std::make_shared<gts::View>();
    view->intrinsics = k_;
    view->depth = out.depth.clone();
    view->cloud = cv::Mat(k_.height, k_.width, CV_32FC3, cv::Scalar::all(NAN));
    view->color = cv::Mat(k_.height, k_.width, CV_8UC3, cv::Scalar::all(0));
    const Eigen::Vector3d light = Eigen::Vector3d(0.3, -0.8, -0.5).normalized();
    for (int v = 0; v < k_.height; ++v)
      for (int u = 0; u < k_.width; ++u) {
        const float z = out.depth.at<float>(v, u);
        if (z <= 0) continue;
        ++validPixels_;
        const Eigen::Vector3d p = k_.backproject(u, v, z);
        view->cloud.at<cv::Vec3f>(v, u) = cv::Vec3f(float(p.x()), float(p.y()), float(p.z()));
        const int id = out.instanceId.at<int>(v, u);
        const double grain = 6 * noise(u, v);
        cv::Vec3d bgr;
        if (id == 0) {
          // Wood-like: a checker of two browns with smooth streaks along the table's x.
          const Eigen::Vector3d q = tablePose_.inverse() * p;
          const bool odd = (int(std::floor(q.x() / 0.1)) + int(std::floor(q.y() / 0.1))) & 1;
          const double streak = 18 * std::sin(q.x() * 90.0 + 3 * std::sin(q.y() * 25.0));
          bgr = odd ? cv::Vec3d(70, 110, 160) : cv::Vec3d(100, 150, 200);
          bgr += cv::Vec3d(streak, streak, streak);
        } else {
          // Neutral grey boxes, shaded: mesh colours must stand out against them.
          const cv::Vec3f nf = out.normals.at<cv::Vec3f>(v, u);
          const double shade =
              0.45 + 0.55 * std::max(0.0, -light.dot(Eigen::Vector3d(nf[0], nf[1], nf[2])));
          bgr = cv::Vec3d(190, 190, 190) * shade;
        }
        for (int c = 0; c < 3; ++c)
          view->color.at<cv::Vec3b>(v, u)[c] = cv::saturate_cast<uchar>(bgr[c] + grain);
      }
    auto gt = [](int objectId, const Eigen::Isometry3d& pose, gts::VisibilityLabel label) {
      gts::GtInstance g;
      g.objectId = objectId;
      g.pose = pose;
      g.label = label;
      return g;
    };
    view->instances = {gt(3, poseA_, gts::VisibilityLabel::Visible),
                       gt(8, poseB_, gts::VisibilityLabel::Partial),
                       gt(5, poseC_, gts::VisibilityLabel::FullyOccluded)};

    bundle_ = std::make_shared<gts::ui::ViewBundle>();
    bundle_->sceneIndex = 0;
    bundle_->viewIndex = 0;
    bundle_->view = view;
    bundle_->meshes = {boxA_, boxB_, boxC_};
    bundle_->missed = {false, true, false};
    bundle_->tablePlane = Eigen::Vector4d(n_.x(), n_.y(), n_.z(), d_);
    auto hyp = [](const std::shared_ptr<const gts::Mesh>& mesh, const Eigen::Isometry3d& pose,
                  gts::HypothesisStatus status, bool declared) {
      gts::ui::HypothesisOverlay h;
      h.mesh = mesh;
      h.pose = pose;
      h.status = status;
      h.declared = declared;
      return h;
    };
    const Eigen::Isometry3d nudged = poseA_ * Eigen::AngleAxisd(0.08, Eigen::Vector3d::UnitZ()) *
                                     Eigen::Translation3d(0.005, 0, 0);
    // The false positive floats in free space left of the table, where nothing else is.
    const Eigen::Isometry3d wrong = poseOf(rt, Eigen::Vector3d(-0.55, -0.05, 1.1));
    bundle_->hypotheses = {hyp(boxA_, nudged, gts::HypothesisStatus::TruePositive, true),
                           hyp(boxB_, wrong, gts::HypothesisStatus::FalsePositive, true),
                           hyp(boxC_, poseC_ * Eigen::Translation3d(0.05, 0, 0),
                               gts::HypothesisStatus::NotDeclared, false)};

    auto shiftedBox = std::make_shared<gts::Mesh>(*boxA_);
    for (Eigen::Vector3f& v : shiftedBox->vertices)
      v += offsetA_.cast<float>();
    shiftedA_ = poseA_ * Eigen::Translation3d(-offsetA_);
    diameterA_ = Eigen::Vector3d(0.12, 0.08, 0.10).norm();
    gizmoBundle_ = withPoseOfA(shiftedA_);
    auto meshes = gizmoBundle_->meshes;
    meshes[0] = shiftedBox;
    gizmoBundle_->meshes = meshes;
  }

  // A refresh of the same view with instance A at `pose` (and the shifted mesh once built).
  std::shared_ptr<gts::ui::ViewBundle> withPoseOfA(const Eigen::Isometry3d& pose) const {
    auto b = std::make_shared<gts::ui::ViewBundle>(gizmoBundle_ ? *gizmoBundle_ : *bundle_);
    auto view = std::make_shared<gts::View>(*b->view);
    view->instances[0].pose = pose;
    b->view = view;
    return b;
  }

 private Q_SLOTS:
  void initTestCase() {
    std::filesystem::create_directories(GTS_TEST_TMP);
    buildScene();
    view_ = std::make_unique<CloudView>();
    view_->resize(kWidgetW, kWidgetH);
    view_->show();
    QVERIFY(QTest::qWaitForWindowExposed(view_.get()));
    view_->setBundle(bundle_);
  }

  void init() {
    view_->hidePoseGizmo();
    showAll();
  }

  void showsTheCloud() {
    QCOMPARE(view_->pointCount(), validPixels_);
    QVERIFY(validPixels_ > 100000);
    view_->setLayerVisible(SceneLayer::GroundTruth, false);
    view_->setLayerVisible(SceneLayer::Hypotheses, false);
    const QImage img = grab("rgb_cloud_only");
    QCOMPARE(img.size(), QSize(kWidgetW, kWidgetH));
    std::set<QRgb> colours;
    for (int y = 0; y < img.height(); y += 5)
      for (int x = 0; x < img.width(); x += 5)
        colours.insert(img.pixel(x, y));
    // (About 210 without multisampling, as in software GL, over 300 with it: a flat-shaded cloud
    // would give a handful.)
    QVERIFY2(colours.size() > 150, qPrintable(QString("only %1 colours").arg(colours.size())));
    // A table pixel shows the table's colour (browns: red > blue), not the background.
    const QRgb table = patch(img, expectedWidgetPixel(tablePose_.translation()));
    QVERIFY2(qRed(table) > qBlue(table) + 40, qPrintable(QString::number(table, 16)));
    view_->setLayerVisible(SceneLayer::GroundTruth, true);
    view_->setLayerVisible(SceneLayer::Hypotheses, true);
    grab("all_layers");  // for people looking at the output
  }

  void sensorCameraLinesUpWithTheImage() {
    for (const Eigen::Isometry3d* pose : {&poseA_, &poseB_, &tablePose_}) {
      const QPointF got = view_->projectToWidget(pose->translation());
      const QPointF want = expectedWidgetPixel(pose->translation());
      QVERIFY2((got - want).manhattanLength() < 1.0, qPrintable(QString("(%1, %2) vs (%3, %4)")
                                                                    .arg(got.x())
                                                                    .arg(got.y())
                                                                    .arg(want.x())
                                                                    .arg(want.y())));
    }
    // A widget narrower than the image fits the image's width instead.
    view_->resize(450, 700);
    QTest::qWait(50);
    grab("narrow");
    for (const Eigen::Isometry3d* pose : {&poseA_, &poseB_}) {
      const QPointF got = view_->projectToWidget(pose->translation());
      const QPointF want = expectedWidgetPixel(pose->translation(), 450, 700);
      QVERIFY2((got - want).manhattanLength() < 1.0,
               qPrintable(QString("narrow: (%1, %2) vs (%3, %4)")
                              .arg(got.x())
                              .arg(got.y())
                              .arg(want.x())
                              .arg(want.y())));
    }
    view_->resize(kWidgetW, kWidgetH);
    QTest::qWait(50);
    view_->renderNow();
    // The table is where the intrinsics say: table colour inside, background outside.
    view_->setLayerVisible(SceneLayer::GroundTruth, false);
    view_->setLayerVisible(SceneLayer::Hypotheses, false);
    view_->setLayerVisible(SceneLayer::TablePlane, false);
    const QImage img = grab("sensor");
    const Eigen::Vector3d corner = tablePose_ * Eigen::Vector3d(-0.45, -0.35, 0);
    const Eigen::Vector3d inward = tablePose_ * Eigen::Vector3d(-0.43, -0.33, 0);
    const Eigen::Vector3d outward = tablePose_ * Eigen::Vector3d(-0.47, -0.37, 0);
    const QRgb in = patch(img, expectedWidgetPixel(inward));
    const QRgb out = patch(img, expectedWidgetPixel(outward));
    QVERIFY2(colourDistance(in, out) > 60, qPrintable(QString("%1 %2 at corner (%3, %4)")
                                                          .arg(in, 0, 16)
                                                          .arg(out, 0, 16)
                                                          .arg(expectedWidgetPixel(corner).x())
                                                          .arg(expectedWidgetPixel(corner).y())));
  }

  void selectionHighlightsWithoutSignals() {
    QSignalSpy picked(view_.get(), &CloudView::instancePicked);
    view_->setLayerVisible(SceneLayer::Hypotheses, false);
    const QPointF at = view_->projectToWidget(poseA_.translation());
    const QRgb before = patch(grab("unselected"), at);
    view_->setSelectedInstance(0);
    QCOMPARE(view_->selectedInstance(), 0);
    const QImage selectedImg = grab("selected_A");
    const QRgb after = patch(selectedImg, at);
    QVERIFY2(qGray(after) > qGray(before) + 20 && colourDistance(before, after) > 30,
             qPrintable(QString("%1 -> %2").arg(before, 0, 16).arg(after, 0, 16)));
    // The other instance is untouched by A's selection.
    const QPointF atB = view_->projectToWidget(poseB_.translation());
    view_->setSelectedInstance(-1);
    QVERIFY(colourDistance(patch(grab("unselected"), atB), patch(selectedImg, atB)) < 10);
    view_->setSelectedInstance(7);  // out of range clears
    QCOMPARE(view_->selectedInstance(), -1);
    QCOMPARE(picked.count(), 0);
  }

  void groundTruthLayerToggles() {
    view_->setLayerVisible(SceneLayer::Hypotheses, false);
    const QPointF at = view_->projectToWidget(poseB_.translation());
    const QRgb mesh = gts::ui::objectColor(8).rgb();
    const QRgb on = patch(grab("gt_on"), at);
    view_->setLayerVisible(SceneLayer::GroundTruth, false);
    QVERIFY(!view_->isLayerVisible(SceneLayer::GroundTruth));
    const QRgb off = patch(grab("gt_off"), at);
    QVERIFY2(colourDistance(on, mesh) + 40 < colourDistance(off, mesh),
             qPrintable(
                 QString("on %1 off %2 mesh %3").arg(on, 0, 16).arg(off, 0, 16).arg(mesh, 0, 16)));
    // Off, the pixel is the box's own grey.
    QVERIFY(std::abs(qRed(off) - qBlue(off)) < 25);
  }

  void colourModesDiffer() {
    view_->setLayerVisible(SceneLayer::GroundTruth, false);
    view_->setLayerVisible(SceneLayer::Hypotheses, false);
    const QImage rgb = grab("mode_rgb");
    view_->setColorMode(CloudColorMode::Depth);
    QCOMPARE(view_->colorMode(), CloudColorMode::Depth);
    const QImage depth = grab("mode_depth");
    view_->setColorMode(CloudColorMode::Height);
    const QImage height = grab("mode_height");
    QVERIFY(meanAbsDiff(rgb, depth) > 10);
    QVERIFY(meanAbsDiff(rgb, height) > 10);
    QVERIFY(meanAbsDiff(depth, height) > 10);
    // Height: the table is the bottom of the map (blue), the tall box's top is warm.
    unsigned char low[3];
    gts::ui::colorMap(0.0, low);
    const QRgb tableH =
        patch(height, expectedWidgetPixel(tablePose_ * Eigen::Vector3d(0.3, 0.2, 0)));
    QVERIFY2(colourDistance(tableH, qRgb(low[0], low[1], low[2])) < 40,
             qPrintable(QString::number(tableH, 16)));
    const QRgb topB = patch(height, expectedWidgetPixel(poseB_ * Eigen::Vector3d(0, 0, 0.075)));
    QVERIFY2(qRed(topB) > qBlue(topB) + 60, qPrintable(QString::number(topB, 16)));
    // Depth: the near edge of the table is warmer than the far edge.
    const QRgb nearT =
        patch(depth, expectedWidgetPixel(tablePose_ * Eigen::Vector3d(0.3, -0.3, 0)));
    const QRgb farT = patch(depth, expectedWidgetPixel(tablePose_ * Eigen::Vector3d(0.3, 0.3, 0)));
    QVERIFY2(qRed(nearT) > qRed(farT) + 60 && qBlue(farT) > qBlue(nearT) + 40,
             qPrintable(QString("%1 %2").arg(nearT, 0, 16).arg(farT, 0, 16)));
  }

  void pickingByClicks() {
    QSignalSpy instances(view_.get(), &CloudView::instancePicked);
    QSignalSpy hypotheses(view_.get(), &CloudView::hypothesisPicked);
    QSignalSpy points(view_.get(), &CloudView::pointPicked);
    view_->renderNow();
    const QPoint atB = view_->projectToWidget(poseB_.translation()).toPoint();
    const CloudPick p = view_->pickAt(atB);
    QCOMPARE(int(p.kind), int(CloudPick::Kind::Instance));
    QCOMPARE(instances.count(), 1);
    QCOMPARE(instances.last().at(0).toInt(), 1);
    // The hit is on B's surface: inside its bounding box, in front of its centre.
    const Eigen::Vector3d local = poseB_.inverse() * p.point;
    QVERIFY((local.cwiseAbs() - Eigen::Vector3d(0.040, 0.040, 0.085)).maxCoeff() < 0);

    // A real click on A (the pixel computed from the intrinsics alone).
    QTest::mouseClick(view_.get(), Qt::LeftButton, {},
                      expectedWidgetPixel(poseA_.translation()).toPoint());
    QCOMPARE(instances.count(), 2);
    QCOMPARE(instances.last().at(0).toInt(), 0);

    // A drag is an orbit, not a click: no signal, and the camera moved.
    double before[3], after[3];
    view_->renderer()->GetActiveCamera()->GetPosition(before);
    sendMouse(view_.get(), QEvent::MouseButtonPress, atB, Qt::LeftButton);
    for (int dx = 10; dx <= 80; dx += 10)
      sendMouse(view_.get(), QEvent::MouseMove, atB + QPoint(dx, dx / 4), Qt::LeftButton);
    sendMouse(view_.get(), QEvent::MouseButtonRelease, atB + QPoint(80, 20), Qt::NoButton);
    view_->renderer()->GetActiveCamera()->GetPosition(after);
    QCOMPARE(instances.count(), 2);
    QVERIFY(
        Eigen::Vector3d(after[0] - before[0], after[1] - before[1], after[2] - before[2]).norm() >
        1e-3);
    view_->resetCamera();
    view_->renderNow();

    // A click on the bare table: a cloud point on the table plane, under the cursor.
    const Eigen::Vector3d onTable = tablePose_ * Eigen::Vector3d(0.32, -0.22, 0);
    const QPoint atTable = expectedWidgetPixel(onTable).toPoint();
    QTest::mouseClick(view_.get(), Qt::LeftButton, {}, atTable);
    QCOMPARE(points.count(), 1);
    const auto q = points.last().at(0).value<Eigen::Vector3d>();
    QVERIFY2(std::abs(n_.dot(q) + d_) < 0.003, qPrintable(QString::number(n_.dot(q) + d_)));
    QVERIFY((view_->projectToWidget(q) - QPointF(atTable)).manhattanLength() < 4);

    // The background: nothing at all.
    QTest::mouseClick(view_.get(), Qt::LeftButton, {}, QPoint(8, kWidgetH / 2));
    QCOMPARE(points.count() + instances.count() + hypotheses.count(), 3);

    // The false-positive hypothesis floats where nothing else is.
    const QPoint atFp = view_->projectToWidget(bundle_->hypotheses[1].pose.translation()).toPoint();
    QTest::mouseClick(view_.get(), Qt::LeftButton, {}, atFp);
    QCOMPARE(hypotheses.count(), 1);
    QCOMPARE(hypotheses.last().at(0).toInt(), 1);
    // Hidden layers are not pickable.
    view_->setLayerVisible(SceneLayer::Hypotheses, false);
    QCOMPARE(int(view_->pick(atFp).kind), int(CloudPick::Kind::None));
    view_->setLayerVisible(SceneLayer::GroundTruth, false);
    QCOMPARE(int(view_->pick(atB).kind), int(CloudPick::Kind::Point));
  }

  void doubleClickFocusesAndRefreshKeepsCamera() {
    const QPoint atB = expectedWidgetPixel(poseB_.translation()).toPoint();
    QSignalSpy instances(view_.get(), &CloudView::instancePicked);
    // What a window system delivers for a double click: press, release, double-click, release.
    sendMouse(view_.get(), QEvent::MouseButtonPress, atB, Qt::LeftButton);
    sendMouse(view_.get(), QEvent::MouseButtonRelease, atB, Qt::NoButton);
    sendMouse(view_.get(), QEvent::MouseButtonDblClick, atB, Qt::LeftButton);
    sendMouse(view_.get(), QEvent::MouseButtonRelease, atB, Qt::NoButton);
    QCOMPARE(instances.count(), 1);
    QCOMPARE(instances.last().at(0).toInt(), 1);
    double focal[3];
    view_->renderer()->GetActiveCamera()->GetFocalPoint(focal);
    const Eigen::Vector3d centreB = poseB_.translation();  // the box is centred on its origin
    QVERIFY((Eigen::Vector3d(focal[0], focal[1], focal[2]) - centreB).norm() < 1e-6);
    // A refreshed bundle of the same view (labels edited) keeps the camera and the selection.
    view_->setSelectedInstance(1);
    auto refreshed = std::make_shared<gts::ui::ViewBundle>(*bundle_);
    view_->setBundle(refreshed);
    view_->renderer()->GetActiveCamera()->GetFocalPoint(focal);
    QVERIFY((Eigen::Vector3d(focal[0], focal[1], focal[2]) - centreB).norm() < 1e-6);
    QCOMPARE(view_->selectedInstance(), 1);
    view_->setBundle(bundle_);
  }

  void focusAndReset() {
    view_->focusInstance(1);
    const QPointF c = view_->projectToWidget(poseB_.translation());
    QVERIFY((c - QPointF(kWidgetW / 2.0, kWidgetH / 2.0)).manhattanLength() < 3);
    grab("focus_B");
    view_->resetCamera();
    const QPointF back = view_->projectToWidget(poseB_.translation());
    QVERIFY((back - expectedWidgetPixel(poseB_.translation())).manhattanLength() < 1.0);
  }

  void guidesFromAnOrbit() {
    // From beside the sensor the frustum and the table quad are visible.
    vtkCamera* cam = view_->renderer()->GetActiveCamera();
    cam->SetWindowCenter(0, 0);
    cam->Azimuth(-35);
    cam->Elevation(25);
    cam->OrthogonalizeViewUp();
    cam->Dolly(0.55);
    view_->renderer()->ResetCameraClippingRange();
    view_->setSelectedInstance(1);
    const QImage all = grab("orbit_all");
    view_->setLayerVisible(SceneLayer::Frustum, false);
    const QImage noFrustum = grab("orbit_no_frustum");
    QVERIFY2(changedPixels(all, noFrustum) > 200,
             qPrintable(QString::number(changedPixels(all, noFrustum))));
    view_->setLayerVisible(SceneLayer::Cloud, false);
    const QImage onlyMeshes = grab("orbit_no_cloud");
    view_->setLayerVisible(SceneLayer::TablePlane, false);
    const QImage noTable = grab("orbit_no_cloud_no_table");
    QVERIFY(changedPixels(onlyMeshes, noTable) > 2000);
    view_->setColorMode(CloudColorMode::Height);
    view_->setLayerVisible(SceneLayer::Cloud, true);
    view_->setLayerVisible(SceneLayer::TablePlane, true);
    view_->setLayerVisible(SceneLayer::Frustum, true);
    grab("orbit_height");
  }

  void meshGeometryIsCachedAcrossViews() {
    QCOMPARE(view_->cachedMeshCount(), 3);
    view_->setBundle(bundle_);  // the same meshes again: nothing new is built
    QCOMPARE(view_->cachedMeshCount(), 3);
    {
      // Another view with its own mesh objects: once the old bundle is gone (only the view and
      // this test hold it), its entries are dropped.
      auto other = std::make_shared<gts::ui::ViewBundle>(*bundle_);
      other->sceneIndex = 1;
      other->meshes = {std::make_shared<gts::Mesh>(*boxA_), nullptr, nullptr};
      other->hypotheses.clear();
      view_->setBundle(other);
      QCOMPARE(view_->cachedMeshCount(), 4);  // the test still holds the first three
      QCOMPARE(view_->selectedInstance(), -1);
      grab("other_view");
    }
    view_->setBundle(nullptr);
    QCOMPARE(view_->pointCount(), 0);
    grab("empty");
    view_->setBundle(bundle_);
    QCOMPARE(view_->cachedMeshCount(), 3);
    QCOMPARE(view_->pointCount(), validPixels_);
  }

  void setViewKeepsWorking() {
    // The old entry point: just a view, copied, so it may go away after the call.
    {
      gts::View copy = *bundle_->view;
      view_->setView(&copy);
    }
    QCOMPARE(view_->pointCount(), validPixels_);
    grab("set_view");
    view_->setBundle(bundle_);
  }

  void gizmoHandlesWhereTheyShouldBe() {
    QVERIFY(!view_->isPoseGizmoVisible());
    QCOMPARE(view_->gizmoHandlePosition(GizmoHandle::TranslateX), QPointF(-1, -1));
    showGizmoOnA();
    QVERIFY(view_->isPoseGizmoVisible());
    QVERIFY(view_->poseGizmoPose().isApprox(shiftedA_));
    // A's rings are larger than the on-screen minimum here, so the handles are at their
    // metric size: arrow tips kGizmoArrowLength - half a tip from the pivot, the bounding-box
    // centre (not the pose origin).
    const Eigen::Vector3d pivot = pivotOf(shiftedA_);
    QVERIFY((pivot - poseA_.translation()).norm() < 1e-12);
    const double along = (gts::ui::kGizmoArrowLength - 0.5 * gts::ui::kGizmoTipLength) * diameterA_;
    for (int i = 0; i < 3; ++i) {
      const QPointF got = view_->gizmoHandlePosition(GizmoHandle(i));
      const QPointF want = view_->projectToWidget(pivot + along * shiftedA_.linear().col(i));
      QVERIFY2((got - want).manhattanLength() < 1.0,
               qPrintable(QString("axis %1: %2 vs %3").arg(i).arg(str(got), str(want))));
    }
    // A ring's grab point lies on the projected ring.
    const double r = gts::ui::kGizmoRingRadius * diameterA_;
    for (int i = 0; i < 3; ++i) {
      const QPointF got = view_->gizmoHandlePosition(GizmoHandle(3 + i));
      const Eigen::Vector3d u = shiftedA_.linear().col((i + 1) % 3);
      const Eigen::Vector3d v = shiftedA_.linear().col((i + 2) % 3);
      double nearest = 1e9;
      for (int k = 0; k < 3600; ++k) {
        const double th = k * M_PI / 1800;
        const QPointF p = view_->projectToWidget(pivot + r * (std::cos(th) * u + std::sin(th) * v));
        nearest = std::min(nearest, std::hypot(p.x() - got.x(), p.y() - got.y()));
      }
      QVERIFY2(nearest < 1.0, qPrintable(QString("ring %1: %2 px off").arg(i).arg(nearest)));
    }

    // The handles are drawn in their axis colours on top of the mesh and the cloud: the X
    // shaft runs inside the box, yet shows red over it.
    view_->setLayerVisible(SceneLayer::Hypotheses, false);
    const QImage img = grab("gizmo");
    const QPointF shaftX = view_->projectToWidget(pivot + 0.3 * along * shiftedA_.linear().col(0));
    QVERIFY2(anyPixelNear(img, shaftX, reddish), qPrintable(str(shaftX)));
    QVERIFY(anyPixelNear(img, view_->gizmoHandlePosition(GizmoHandle::TranslateX), reddish));
    QVERIFY(anyPixelNear(img, view_->gizmoHandlePosition(GizmoHandle::TranslateY), greenish));
    QVERIFY(anyPixelNear(img, view_->gizmoHandlePosition(GizmoHandle::TranslateZ), bluish));
    QVERIFY(anyPixelNear(img, view_->gizmoHandlePosition(GizmoHandle::RotateX), reddish));
    QVERIFY(anyPixelNear(img, view_->gizmoHandlePosition(GizmoHandle::RotateY), greenish));
    QVERIFY(anyPixelNear(img, view_->gizmoHandlePosition(GizmoHandle::RotateZ), bluish));
    // Without the gizmo the same shaft pixels are the box's colours.
    view_->hidePoseGizmo();
    QVERIFY(!view_->isPoseGizmoVisible());
    QVERIFY(!anyPixelNear(grab("gizmo_hidden"), shaftX, reddish));
    view_->setBundle(bundle_);
  }

  void gizmoKeepsItsSizeOnScreenFarAway() {
    showGizmoOnA();
    const auto ringRadius = [this] {
      const QPointF c = view_->projectToWidget(pivotOf(shiftedA_));
      const QPointF p = view_->gizmoHandlePosition(GizmoHandle::RotateZ);
      return std::hypot(p.x() - c.x(), p.y() - c.y());
    };
    const double near = ringRadius();
    // Three times as far, the metric rings would be a third as large: about 25 pixels.
    vtkCamera* cam = view_->renderer()->GetActiveCamera();
    cam->SetFocalPoint(pivotOf(shiftedA_).data());
    cam->Dolly(1.0 / 3.0);
    view_->renderer()->ResetCameraClippingRange();
    const double far = ringRadius();
    QVERIFY2(near > 60 && far > 0.9 * gts::ui::kGizmoMinRingPixels && far < 0.8 * near,
             qPrintable(QString("%1 px near, %2 px far").arg(near).arg(far)));
    grab("gizmo_far");
    view_->setBundle(bundle_);
  }

  void gizmoHoverHighlights() {
    showGizmoOnA();
    const QPointF ring = view_->gizmoHandlePosition(GizmoHandle::RotateY);
    QVERIFY(!anyPixelNear(grab("gizmo_no_hover"), ring, yellowish));
    hover(view_.get(), ring.toPoint());
    const QImage hovered = grab("gizmo_hover_ring_y");
    QVERIFY(anyPixelNear(hovered, ring, yellowish));
    QVERIFY(!anyPixelNear(hovered, view_->gizmoHandlePosition(GizmoHandle::RotateX), yellowish));
    hover(view_.get(), QPoint(8, 8));
    QVERIFY(!anyPixelNear(grab("gizmo_hover_off"), ring, yellowish));
    view_->setBundle(bundle_);
  }

  void gizmoDragTranslatesAlongTheObjectsX() {
    showGizmoOnA();
    QSignalSpy started(view_.get(), &CloudView::poseDragStarted);
    QSignalSpy dragged(view_.get(), &CloudView::poseDragged);
    QSignalSpy finished(view_.get(), &CloudView::poseDragFinished);
    QSignalSpy picked(view_.get(), &CloudView::instancePicked);
    const auto camera = cameraState(view_.get());
    const Eigen::Vector3d pivot = pivotOf(shiftedA_);
    const Eigen::Vector3d xAxis = shiftedA_.linear().col(0);
    // The arrow's direction on screen, and how many pixels a centimetre along it spans there.
    const QPointF c = view_->projectToWidget(pivot);
    const QPointF tip = view_->gizmoHandlePosition(GizmoHandle::TranslateX);
    const QPointF dir = (tip - c) / std::hypot(tip.x() - c.x(), tip.y() - c.y());
    const QPointF cm = view_->projectToWidget(pivot + 0.01 * xAxis) - c;
    const double pixelsPerCm = QPointF::dotProduct(cm, dir);
    QVERIFY(pixelsPerCm > 2);

    const int n = 110;
    const QPointF to = tip + n * dir;
    drag(tip, to, 11, false);
    QCOMPARE(started.count(), 1);
    QVERIFY(started.first().at(0).value<Eigen::Isometry3d>().isApprox(shiftedA_));
    QCOMPARE(dragged.count(), 11);
    QVERIFY(view_->isDraggingPose());
    const auto end = dragged.last().at(0).value<Eigen::Isometry3d>();
    QVERIFY(view_->poseGizmoPose().isApprox(end));
    // Along the object's own x, and only x; about as far as the pixels say (perspective
    // stretches the far side a little), with the grabbed tip still under the cursor.
    const Eigen::Isometry3d delta = shiftedA_.inverse() * end;
    QVERIFY(delta.linear().isApprox(Eigen::Matrix3d::Identity(), 1e-12));
    const Eigen::Vector3d t = delta.translation();
    QVERIFY2(std::abs(t.y()) < 1e-9 && std::abs(t.z()) < 1e-9,
             qPrintable(QString("%1 %2").arg(t.y()).arg(t.z())));
    const double expected = n / pixelsPerCm * 0.01;
    QVERIFY2(t.x() > 0.85 * expected && t.x() < 1.2 * expected,
             qPrintable(QString("moved %1 m, pixels say %2 m").arg(t.x()).arg(expected)));
    const QPointF tipNow = view_->gizmoHandlePosition(GizmoHandle::TranslateX);
    QVERIFY2((tipNow - to).manhattanLength() < 2.0, qPrintable(str(tipNow) + " vs " + str(to)));

    // The mesh moved with the gizmo before any new bundle: a pick at the new centre hits A
    // inside its new box, which lies clear of where the box was.
    const auto inBox = [](const Eigen::Vector3d& local) {
      return ((local - Eigen::Vector3d(0.03, -0.02, 0.04)).cwiseAbs() -
              Eigen::Vector3d(0.065, 0.045, 0.055))
                 .maxCoeff() < 0;
    };
    const QPoint atNew = view_->projectToWidget(pivotOf(end)).toPoint();
    CloudPick p = view_->pick(atNew);
    QCOMPARE(int(p.kind), int(CloudPick::Kind::Instance));
    QCOMPARE(p.index, 0);
    QVERIFY(inBox(end.inverse() * p.point));
    QVERIFY(!inBox(shiftedA_.inverse() * p.point));
    grab("gizmo_dragging_x");

    sendMouse(view_.get(), QEvent::MouseButtonRelease, to.toPoint(), Qt::NoButton);
    QVERIFY(!view_->isDraggingPose());
    QCOMPARE(finished.count(), 1);
    QVERIFY(finished.first().at(0).value<Eigen::Isometry3d>().isApprox(shiftedA_));
    QVERIFY(finished.first().at(1).value<Eigen::Isometry3d>().isApprox(end));
    QCOMPARE(started.count(), 1);
    QCOMPARE(picked.count(), 0);  // a drag on a handle picks nothing
    QVERIFY(cameraState(view_.get()) == camera);
    // Until the caller's new bundle arrives the mesh stays where it was dropped.
    QCOMPARE(view_->pick(atNew).index, 0);

    // The caller rebuilds the bundle with the new pose and shows the gizmo there: same view,
    // so the camera and the gizmo stay.
    view_->setBundle(withPoseOfA(end));
    QVERIFY(view_->isPoseGizmoVisible());
    view_->showPoseGizmo(end, diameterA_);
    QVERIFY(cameraState(view_.get()) == camera);
    p = view_->pick(atNew);
    QCOMPARE(p.index, 0);
    QVERIFY(inBox(end.inverse() * p.point));
    // A bundle with the old pose draws the mesh at the old pose again.
    view_->setBundle(gizmoBundle_);
    QVERIFY(view_->pick(atNew).kind != CloudPick::Kind::Instance);
    QCOMPARE(view_->pick(c.toPoint()).index, 0);
    view_->setBundle(bundle_);
  }

  void gizmoDragTurnsAboutTheRingsAxis() {
    showGizmoOnA();
    QSignalSpy dragged(view_.get(), &CloudView::poseDragged);
    QSignalSpy finished(view_.get(), &CloudView::poseDragFinished);
    const auto camera = cameraState(view_.get());
    const Eigen::Vector3d pivot = pivotOf(shiftedA_);
    const Eigen::Vector3d zAxis = shiftedA_.linear().col(2);
    const QPointF c = view_->projectToWidget(pivot);
    const QPointF grabAt = view_->gizmoHandlePosition(GizmoHandle::RotateZ);
    // Round the centre by 40 degrees, clockwise on screen (widget y is down).
    const QPointF v = grabAt - c;
    const double radius = std::hypot(v.x(), v.y()), a0 = std::atan2(v.y(), v.x());
    const double sweep = 40.0 * M_PI / 180.0;
    sendMouse(view_.get(), QEvent::MouseButtonPress, grabAt.toPoint(), Qt::LeftButton);
    for (int k = 1; k <= 8; ++k) {
      const double a = a0 + sweep * k / 8;
      const QPointF p = c + radius * QPointF(std::cos(a), std::sin(a));
      sendMouse(view_.get(), QEvent::MouseMove, p.toPoint(), Qt::LeftButton);
    }
    const QPointF last = c + radius * QPointF(std::cos(a0 + sweep), std::sin(a0 + sweep));
    grab("gizmo_dragging_ring_z");
    sendMouse(view_.get(), QEvent::MouseButtonRelease, last.toPoint(), Qt::NoButton);
    QCOMPARE(dragged.count(), 8);
    QCOMPARE(finished.count(), 1);
    const auto end = finished.first().at(1).value<Eigen::Isometry3d>();
    QVERIFY(end.isApprox(dragged.last().at(0).value<Eigen::Isometry3d>()));

    // About the object's z through the pivot only. Clockwise on screen is a negative turn
    // about an axis pointing at the viewer. The angle is the one swept on screen, up to the
    // rounding of the mouse positions to whole pixels.
    const Eigen::AngleAxisd turn((shiftedA_.inverse() * end).linear());
    QVERIFY2(std::abs(std::abs(turn.axis().z()) - 1) < 1e-9, qPrintable(QString("axis %1 %2 %3")
                                                                            .arg(turn.axis().x())
                                                                            .arg(turn.axis().y())
                                                                            .arg(turn.axis().z())));
    const double signedAngle = turn.angle() * turn.axis().z();
    Eigen::Vector3d eye;
    view_->renderer()->GetActiveCamera()->GetPosition(eye.data());
    const double want = zAxis.dot(eye - pivot) > 0 ? -sweep : sweep;
    QVERIFY2(std::abs(signedAngle - want) < 1.5 * M_PI / 180,
             qPrintable(
                 QString("%1 deg, want %2").arg(signedAngle * 180 / M_PI).arg(want * 180 / M_PI)));
    // (The pivot is the box's centre from the mesh's float vertices.)
    QVERIFY2((pivotOf(end) - pivot).norm() < 1e-6,
             qPrintable(QString::number((pivotOf(end) - pivot).norm())));
    // The pose origin, off the pivot, swung round it.
    QVERIFY((end.translation() - shiftedA_.translation()).norm() > 0.01);
    QVERIFY(cameraState(view_.get()) == camera);
    view_->setBundle(bundle_);
  }

  void gizmoCtrlDragStepsInWholeMillimetresAndDegrees() {
    // Held Ctrl snaps a drag to steps counted from where it began: 1 mm along an arrow, 1 degree
    // about a ring.
    showGizmoOnA();
    QSignalSpy finished(view_.get(), &CloudView::poseDragFinished);
    const QPointF c = view_->projectToWidget(pivotOf(shiftedA_));
    const QPointF tip = view_->gizmoHandlePosition(GizmoHandle::TranslateX);
    const QPointF dir = (tip - c) / std::hypot(tip.x() - c.x(), tip.y() - c.y());
    sendMouse(view_.get(), QEvent::MouseButtonPress, tip.toPoint(), Qt::LeftButton);
    for (int k = 1; k <= 7; ++k)
      sendMouse(view_.get(), QEvent::MouseMove, (tip + 9.3 * k * dir).toPoint(), Qt::LeftButton,
                Qt::ControlModifier);
    sendMouse(view_.get(), QEvent::MouseButtonRelease, (tip + 65.1 * dir).toPoint(), Qt::NoButton);
    QCOMPARE(finished.count(), 1);
    const Eigen::Isometry3d moved = finished.first().at(1).value<Eigen::Isometry3d>();
    const double mm = (shiftedA_.inverse() * moved).translation().x() * 1e3;
    QVERIFY2(mm > 1 && std::abs(mm - std::round(mm)) < 1e-6, qPrintable(QString::number(mm)));
    QVERIFY((shiftedA_.inverse() * moved).linear().isApprox(Eigen::Matrix3d::Identity(), 1e-12));

    // A turn: about 33.4 degrees swept on screen lands on a whole number of degrees.
    showGizmoOnA();
    finished.clear();
    const QPointF ring = view_->gizmoHandlePosition(GizmoHandle::RotateZ);
    const QPointF v = ring - c;
    const double radius = std::hypot(v.x(), v.y()), a0 = std::atan2(v.y(), v.x());
    sendMouse(view_.get(), QEvent::MouseButtonPress, ring.toPoint(), Qt::LeftButton);
    for (int k = 1; k <= 6; ++k) {
      const double a = a0 + 33.4 * M_PI / 180 * k / 6;
      sendMouse(view_.get(), QEvent::MouseMove,
                (c + radius * QPointF(std::cos(a), std::sin(a))).toPoint(), Qt::LeftButton,
                Qt::ControlModifier);
    }
    sendMouse(view_.get(), QEvent::MouseButtonRelease, ring.toPoint(), Qt::NoButton);
    QCOMPARE(finished.count(), 1);
    const Eigen::AngleAxisd turn(
        (shiftedA_.inverse() * finished.first().at(1).value<Eigen::Isometry3d>()).linear());
    const double degrees = turn.angle() * 180 / M_PI;
    QVERIFY2(degrees > 25 && degrees < 40 && std::abs(degrees - std::round(degrees)) < 1e-6,
             qPrintable(QString::number(degrees, 'f', 9)));
    view_->setBundle(bundle_);
  }

  void gizmoEscapeCancels() {
    showGizmoOnA();
    QSignalSpy started(view_.get(), &CloudView::poseDragStarted);
    QSignalSpy dragged(view_.get(), &CloudView::poseDragged);
    QSignalSpy finished(view_.get(), &CloudView::poseDragFinished);
    const auto camera = cameraState(view_.get());
    const QPointF tip = view_->gizmoHandlePosition(GizmoHandle::TranslateY);
    const QPointF to = tip + QPointF(25, -30);
    drag(tip, to, 3, false);
    QCOMPARE(started.count(), 1);
    QCOMPARE(dragged.count(), 3);
    QVERIFY(!view_->poseGizmoPose().isApprox(shiftedA_));
    const QPoint atPivot = view_->projectToWidget(pivotOf(shiftedA_)).toPoint();

    QTest::keyClick(view_.get(), Qt::Key_Escape);
    QVERIFY(!view_->isDraggingPose());
    QCOMPARE(dragged.count(), 4);
    QVERIFY(dragged.last().at(0).value<Eigen::Isometry3d>().isApprox(shiftedA_));
    QVERIFY(view_->poseGizmoPose().isApprox(shiftedA_));
    QCOMPARE(view_->pick(atPivot).index, 0);  // the mesh is back too
    // The rest of that press neither drags nor orbits, and its release finishes nothing.
    sendMouse(view_.get(), QEvent::MouseMove, (to + QPointF(40, 40)).toPoint(), Qt::LeftButton);
    sendMouse(view_.get(), QEvent::MouseButtonRelease, (to + QPointF(40, 40)).toPoint(),
              Qt::NoButton);
    QCOMPARE(dragged.count(), 4);
    QCOMPARE(finished.count(), 0);
    QVERIFY(cameraState(view_.get()) == camera);
    QVERIFY(view_->isPoseGizmoVisible());
    view_->setBundle(bundle_);
  }

  void gizmoLeavesOtherClicksAlone() {
    showGizmoOnA();
    QSignalSpy started(view_.get(), &CloudView::poseDragStarted);
    QSignalSpy finished(view_.get(), &CloudView::poseDragFinished);
    QSignalSpy picked(view_.get(), &CloudView::instancePicked);
    // A click on a handle without motion: no drag, no pick.
    QTest::mouseClick(view_.get(), Qt::LeftButton, {},
                      view_->gizmoHandlePosition(GizmoHandle::RotateX).toPoint());
    QCOMPARE(started.count() + finished.count() + picked.count(), 0);
    // Off the handles clicks pick and drags orbit as before.
    const QPoint atB = view_->projectToWidget(poseB_.translation()).toPoint();
    QTest::mouseClick(view_.get(), Qt::LeftButton, {}, atB);
    QCOMPARE(picked.count(), 1);
    QCOMPARE(picked.last().at(0).toInt(), 1);
    const auto camera = cameraState(view_.get());
    drag(QPointF(atB), QPointF(atB + QPoint(60, 15)), 6);
    QVERIFY(!(cameraState(view_.get()) == camera));
    QCOMPARE(started.count(), 0);
    view_->resetCamera();
    // Selecting another instance hides the gizmo; so does another view, but not a refresh.
    view_->setBundle(withPoseOfA(shiftedA_));
    QVERIFY(view_->isPoseGizmoVisible());
    view_->setSelectedInstance(1);
    QVERIFY(!view_->isPoseGizmoVisible());
    showGizmoOnA();
    auto other = withPoseOfA(shiftedA_);
    other->viewIndex = 1;
    view_->setBundle(other);
    QVERIFY(!view_->isPoseGizmoVisible());
    view_->setBundle(bundle_);
  }

  void multisamplingOnlyOnAGpu() {
    // Xvfb's Mesa rasterises in software: there a multisampled frame costs twice a plain one.
    const QString renderer = gts::ui::CloudView::openGLRenderer();
    qInfo("OpenGL renderer: %s", qPrintable(renderer));
    QVERIFY(!renderer.isEmpty());
    if (renderer.contains("llvmpipe")) QVERIFY(gts::ui::CloudView::softwareOpenGL());
    QCOMPARE(view_->renderWindow()->GetMultiSamples() == 0, gts::ui::CloudView::softwareOpenGL());
  }
};

int main(int argc, char** argv) {
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
  QApplication app(argc, argv);
  CloudViewTest test;
  return QTest::qExec(&test, argc, argv);
}

#include "test_cloud_view.moc"
