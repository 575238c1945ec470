// The 2D image view as a real widget: a bundle made with the real renderer and visibility (two
// labelled boxes, one partly behind the other, a fully hidden one, unlabelled clutter, a hole in
// the observed depth, an instance without a mesh and three hypotheses), grabbed to PNG and checked
// pixel by pixel: tints and hatching where instances project, the residual map after a 2 cm pose
// error, hover, clicks, layer toggles, zoom and pan.
#include <QDir>
#include <QElapsedTimer>
#include <QMouseEvent>
#include <QSignalSpy>
#include <QWheelEvent>
#include <QtTest>
#include <cmath>
#include <thread>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "gts/render/primitives.h"
#include "gts/render/renderer.h"
#include "gts/ui/image_view.h"
#include "gts/ui/object_palette.h"
#include "gts/visibility/visibility.h"

using gts::ui::ImageLayer;
using gts::ui::ImageView;

namespace {

// Object ids whose palette colours are far from each other and from the match-state colours.
constexpr int kObjA = 2, kObjB = 7, kObjD = 3, kObjE = 5, kObjFp = 4;
// Instance indices in the view.
constexpr int kA = 0, kB = 1, kD = 2, kE = 3;

Eigen::Isometry3d poseAt(double x, double y, double z) {
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.translation() = Eigen::Vector3d(x, y, z);
  return p;
}

std::shared_ptr<const gts::Mesh> share(gts::Mesh m) {
  return std::make_shared<const gts::Mesh>(std::move(m));
}

int distance(QColor a, QColor b) {
  return std::abs(a.red() - b.red()) + std::abs(a.green() - b.green()) +
         std::abs(a.blue() - b.blue());
}

// Pixels of `img` in `r` within `tolerance` (sum of channel differences) of `c`.
int countNear(const QImage& img, QRect r, QColor c, int tolerance) {
  int n = 0;
  r &= img.rect();
  for (int y = r.top(); y <= r.bottom(); ++y)
    for (int x = r.left(); x <= r.right(); ++x)
      if (distance(img.pixelColor(x, y), c) <= tolerance) ++n;
  return n;
}

void sendMove(QWidget* w, QPointF pos) {
  QMouseEvent e(QEvent::MouseMove, pos, Qt::NoButton, Qt::NoButton, Qt::NoModifier);
  QApplication::sendEvent(w, &e);
}

void sendWheel(QWidget* w, QPointF pos, int delta) {
  QWheelEvent e(pos, w->mapToGlobal(pos.toPoint()), QPoint(), QPoint(0, delta), Qt::NoButton,
                Qt::NoModifier, Qt::NoScrollPhase, false);
  QApplication::sendEvent(w, &e);
}

QString tmpPath(const QString& name) {
  return QString(GTS_TEST_TMP) + "/" + name;
}

}  // namespace

class ImageViewTest : public QObject {
  Q_OBJECT
 private:
  gts::CameraIntrinsics k_;
  std::shared_ptr<const gts::Mesh> wall_, boxA_, boxB_, clutter_, boxD_, sphere_;
  std::shared_ptr<const gts::ui::ViewBundle> exact_, shifted_;
  // Image pixels chosen from the geometry below.
  QPoint aCentre_, bRight_, dCentre_, wallPx_, holePx_, fpCentre_, aOverB_;

  QPoint project(double x, double y, double z) const {
    const Eigen::Vector2d p = k_.project(Eigen::Vector3d(x, y, z));
    return QPoint(int(std::floor(p.x() + 0.5)), int(std::floor(p.y() + 0.5)));
  }

  // The scene: a wall at 1.4 m, box A (12 cm) at 0.8 m in front of the left part of box B
  // (16 cm) at 1.0 m, box D hidden behind B, a small unlabelled box in front of B's lower right
  // corner, a hole in the observed depth on A, instance E without a mesh. The observed depth
  // and colour come from the true poses; `shiftB` moves B's labelled pose away from the camera.
  std::shared_ptr<gts::ui::ViewBundle> makeBundle(double shiftB) const {
    gts::Renderer r;
    const int wall = r.addMesh(wall_), a = r.addMesh(boxA_), b = r.addMesh(boxB_);
    const int c = r.addMesh(clutter_), d = r.addMesh(boxD_);
    Eigen::Isometry3d wallPose = poseAt(0, 0, 1.4);
    wallPose.rotate(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()));  // face the camera
    const std::vector<gts::RenderInstance> world = {{wall, wallPose},
                                                    {a, poseAt(-0.06, 0.0, 0.8)},
                                                    {b, poseAt(0.02, 0.03, 1.0)},
                                                    {c, poseAt(0.07, 0.06, 0.7)},
                                                    {d, poseAt(0.05, 0.03, 1.2)}};
    gts::RenderOptions opts;
    opts.normals = true;
    const gts::RenderOutput out = r.render(k_, world, opts);

    auto view = std::make_shared<gts::View>();
    view->intrinsics = k_;
    view->depth = out.depth.clone();
    view->depth(cv::Rect(240, 250, 30, 30)).setTo(0);  // no measurement on A
    view->color = cv::Mat(k_.height, k_.width, CV_8UC3);
    for (int v = 0; v < k_.height; ++v)
      for (int u = 0; u < k_.width; ++u) {
        const int id = out.instanceId.at<int>(v, u);
        const float nz = std::abs(out.normals.at<cv::Vec3f>(v, u)[2]);
        int g = 40;
        if (id == 0)
          g = ((u / 40 + v / 40) % 2 ? 150 : 120);  // a checkered wall
        else if (id > 0)
          g = 70 + int(130 * nz);
        view->color.at<cv::Vec3b>(v, u) = cv::Vec3b(g * 9 / 10, g * 19 / 20, g);
      }

    auto gt = [](int obj, Eigen::Isometry3d pose, gts::VisibilityLabel label) {
      gts::GtInstance g;
      g.objectId = obj;
      g.pose = pose;
      g.label = label;
      return g;
    };
    view->instances = {gt(kObjA, world[1].pose, gts::VisibilityLabel::Visible),
                       gt(kObjB, poseAt(0.02, 0.03, 1.0 + shiftB), gts::VisibilityLabel::Partial),
                       gt(kObjD, world[4].pose, gts::VisibilityLabel::FullyOccluded),
                       gt(kObjE, poseAt(-0.25, -0.15, 1.3), gts::VisibilityLabel::Unknown)};
    view->instances[kA].visibleFraction = 0.93;

    // Visibility of the instances with meshes (all but E, which is last, so indices agree), then
    // an empty entry for E, as the bundle builder does.
    gts::View meshed = *view;
    meshed.instances.pop_back();
    gts::ViewVisibility vis = gts::computeVisibility(r, meshed, {a, b, d});
    vis.instances.resize(view->instances.size());

    auto bundle = std::make_shared<gts::ui::ViewBundle>();
    bundle->view = view;
    bundle->meshes = {boxA_, boxB_, boxD_, nullptr};
    bundle->visibility = std::make_shared<const gts::ViewVisibility>(std::move(vis));
    bundle->missed = {false, true, false, false};
    gts::ui::HypothesisOverlay tp, fp, weak;
    tp.objectId = kObjA;
    tp.pose = poseAt(-0.055, 0.004, 0.8);
    tp.pose.rotate(Eigen::AngleAxisd(0.08, Eigen::Vector3d::UnitY()));
    tp.score = 0.91;
    tp.status = gts::HypothesisStatus::TruePositive;
    tp.matchedInstance = kA;
    tp.mesh = boxA_;
    fp.objectId = kObjFp;
    fp.pose = poseAt(-0.3, 0.12, 1.2);
    fp.score = 0.64;
    fp.status = gts::HypothesisStatus::FalsePositive;
    fp.mesh = sphere_;
    weak.objectId = kObjB;
    weak.pose = poseAt(0.05, 0.03, 1.0);
    weak.score = 0.2;
    weak.declared = false;
    weak.status = gts::HypothesisStatus::NotDeclared;
    weak.mesh = boxB_;
    bundle->hypotheses = {tp, fp, weak};
    return bundle;
  }

  // A shown 800x600 view (zoom 1.25 when fitted) of the exact bundle.
  std::unique_ptr<ImageView> shownView() {
    auto w = std::make_unique<ImageView>();
    w->resize(800, 600);
    w->show();
    if (!QTest::qWaitForWindowExposed(w.get())) return nullptr;
    w->setBundle(exact_);
    return w;
  }

  QColor colourAt(const QImage& img, const ImageView& w, QPoint px) const {
    return img.pixelColor(w.pixelCentre(px.x(), px.y()).toPoint());
  }

 private Q_SLOTS:
  void initTestCase() {
    QDir().mkpath(GTS_TEST_TMP);
    wall_ = share(gts::makePlane(2.4, 1.8));
    boxA_ = share(gts::makeBox(0.12f, 0.12f, 0.12f));
    boxB_ = share(gts::makeBox(0.16f, 0.16f, 0.16f));
    clutter_ = share(gts::makeBox(0.04f, 0.04f, 0.04f));
    boxD_ = share(gts::makeBox(0.05f, 0.05f, 0.05f));
    sphere_ = share(gts::makeUvSphere(0.05f, 32, 16));
    QElapsedTimer t;
    t.start();
    exact_ = makeBundle(0.0);
    shifted_ = makeBundle(0.02);
    qInfo("two bundles (render + visibility) in %lld ms", t.elapsed());

    aCentre_ = project(-0.07, 0.0, 0.74);   // A's front face, left of its centre
    bRight_ = project(0.08, -0.01, 0.92);   // B's front face, clear of A and the clutter
    dCentre_ = project(0.05, 0.03, 0.92);   // on B, in front of D
    wallPx_ = project(0.35, -0.3, 1.4);     // bare wall
    holePx_ = QPoint(255, 265);             // A, no observed depth
    fpCentre_ = project(-0.3, 0.12, 1.15);  // the false positive sphere
    aOverB_ = project(-0.015, 0.0, 0.74);   // A's right part, where it hides B
    const auto& vis = *exact_->visibility;
    QVERIFY(vis.instances[kA].mask.at<uchar>(aCentre_.y(), aCentre_.x()));
    QCOMPARE(vis.renderedId.at<int>(bRight_.y(), bRight_.x()), kB);
    QCOMPARE(vis.renderedId.at<int>(dCentre_.y(), dCentre_.x()), kB);
    QVERIFY(vis.instances[kD].mask.at<uchar>(dCentre_.y(), dCentre_.x()));
    QVERIFY(vis.instances[kB].mask.at<uchar>(aOverB_.y(), aOverB_.x()));
    QCOMPARE(vis.renderedId.at<int>(aOverB_.y(), aOverB_.x()), kA);
    QCOMPARE(vis.renderedId.at<int>(wallPx_.y(), wallPx_.x()), -1);
    QCOMPARE(vis.instances[kD].pxVisible, 0);
    QVERIFY(vis.instances[kB].pxOccludedByLabelled > 500);
    QVERIFY(vis.instances[kB].pxOccludedByUnlabelled > 50);
    QVERIFY(vis.instances[kA].pxNoDepth > 500);
  }

  void tintsAndHatchesInstances() {
    auto w = shownView();
    QVERIFY(w);
    QCOMPARE(w->zoom(), 1.25);
    w->grab().save(tmpPath("image_view_overlays.png"));
    // Tags may land anywhere there is room; the pixels below are checked without them.
    w->setLayerVisible(ImageLayer::Labels, false);
    const QImage on = w->grab().toImage();
    w->setLayerVisible(ImageLayer::VisibleParts, false);
    QVERIFY(!w->layerVisible(ImageLayer::VisibleParts));
    const QImage off = w->grab().toImage();
    off.save(tmpPath("image_view_no_fill.png"));

    // A's visible part: the image blended with A's colour, about 40 % opaque.
    const QColor a = gts::ui::objectColor(kObjA);
    const QColor base = colourAt(off, *w, aCentre_), tinted = colourAt(on, *w, aCentre_);
    const double alpha = 105 / 255.0;
    const QColor expect(int(base.red() * (1 - alpha) + a.red() * alpha),
                        int(base.green() * (1 - alpha) + a.green() * alpha),
                        int(base.blue() * (1 - alpha) + a.blue() * alpha));
    QVERIFY2(distance(tinted, expect) <= 12,
             qPrintable(QString("tinted %1 expected %2").arg(tinted.name(), expect.name())));
    // The bare wall is untouched.
    QCOMPARE(colourAt(on, *w, wallPx_), colourAt(off, *w, wallPx_));

    // Where A hides B: A's tint with B's stripes across it.
    const QColor b = gts::ui::objectColor(kObjB);
    int stripes = 0, tint = 0, total = 0;
    for (int dv = -12; dv <= 12; ++dv)
      for (int du = -4; du <= 4; ++du) {
        const QColor c = colourAt(on, *w, aOverB_ + QPoint(du, dv));
        ++total;
        if (distance(c, b) < distance(c, a) - 40) ++stripes;
        if (distance(c, a) < distance(c, b) - 40) ++tint;
      }
    QVERIFY2(stripes > total / 8 && tint > total / 4,
             qPrintable(QString("stripes %1 tint %2 of %3").arg(stripes).arg(tint).arg(total)));
    // The hole in the depth is styled differently from the visible part (dots, not a flat tint).
    QSet<QRgb> holeColours;
    for (int dv = 0; dv < 8; ++dv)
      for (int du = 0; du < 8; ++du)
        holeColours.insert(colourAt(on, *w, holePx_ + QPoint(du, dv)).rgb());
    QVERIFY(holeColours.size() >= 2);
  }

  void residualShowsPoseError() {
    auto w = shownView();
    QVERIFY(w);
    w->setLayerVisible(ImageLayer::Residual, true);
    w->grab().save(tmpPath("image_view_residual_exact_labels.png"));
    w->setLayerVisible(ImageLayer::Labels, false);
    const QImage exact = w->grab().toImage();
    exact.save(tmpPath("image_view_residual_exact.png"));
    w->setBundle(shifted_);
    const QImage shifted = w->grab().toImage();
    shifted.save(tmpPath("image_view_residual_shifted.png"));

    // B 2 cm too far: its rendered depth is behind the observed surface, red.
    const QColor bad = colourAt(shifted, *w, bRight_), good = colourAt(exact, *w, bRight_);
    QVERIFY2(bad.red() - bad.blue() > 60, qPrintable(bad.name()));
    QVERIFY2(std::abs(good.red() - good.blue()) < 30, qPrintable(good.name()));
    // A did not move: pale in both.
    const QColor aShifted = colourAt(shifted, *w, aCentre_);
    QVERIFY2(std::abs(aShifted.red() - aShifted.blue()) < 30, qPrintable(aShifted.name()));
    // At the 3 cm default the 2 cm error is not yet saturated; at 1 cm it is.
    w->setResidualRange(0.01);
    QCOMPARE(w->residualRange(), 0.01);
    const QColor saturated = colourAt(w->grab().toImage(), *w, bRight_);
    QVERIFY2(saturated.green() < bad.green() - 20 && saturated.red() > saturated.blue() + 60,
             qPrintable(saturated.name() + " vs " + bad.name()));
    // Residual off: B's pixel no longer red.
    w->setLayerVisible(ImageLayer::Residual, false);
    const QColor plain = colourAt(w->grab().toImage(), *w, bRight_);
    QVERIFY(plain.red() - plain.blue() < bad.red() - bad.blue() - 40);
  }

  void hoverReportsPixelDepthAndInstance() {
    auto w = shownView();
    QVERIFY(w);
    QSignalSpy hovered(w.get(), &ImageView::hovered);
    QSignalSpy left(w.get(), &ImageView::left);
    sendMove(w.get(), w->pixelCentre(aCentre_.x(), aCentre_.y()));
    QCOMPARE(hovered.count(), 1);
    QList<QVariant> args = hovered.takeFirst();
    QCOMPARE(args[0].toInt(), aCentre_.x());
    QCOMPARE(args[1].toInt(), aCentre_.y());
    QVERIFY(std::abs(args[2].toDouble() - 0.74) < 0.005);
    QCOMPARE(args[3].toInt(), kA);
    w->grab().save(tmpPath("image_view_hover.png"));

    sendMove(w.get(), w->pixelCentre(holePx_.x(), holePx_.y()));
    args = hovered.takeFirst();
    QCOMPARE(args[2].toDouble(), 0.0);
    QCOMPARE(args[3].toInt(), kA);

    sendMove(w.get(), w->pixelCentre(wallPx_.x(), wallPx_.y()));
    args = hovered.takeFirst();
    QVERIFY(std::abs(args[2].toDouble() - 1.4) < 0.005);
    QCOMPARE(args[3].toInt(), -1);
    // Moving within the same pixel reports nothing new.
    sendMove(w.get(), w->pixelCentre(wallPx_.x(), wallPx_.y()) + QPointF(0.2, 0.2));
    QCOMPARE(hovered.count(), 0);

    // Zoomed out, into the margin around the image, then out of the widget.
    w->setZoom(0.8);
    sendMove(w.get(), QPointF(3, 3));
    QCOMPARE(left.count(), 1);
    sendMove(w.get(), w->pixelCentre(bRight_.x(), bRight_.y()));
    QCOMPARE(hovered.takeFirst()[3].toInt(), kB);
    QEvent leave(QEvent::Leave);
    QApplication::sendEvent(w.get(), &leave);
    QCOMPARE(left.count(), 2);
  }

  void clicksSelectInstancesAndHypotheses() {
    auto w = shownView();
    QVERIFY(w);
    QSignalSpy inst(w.get(), &ImageView::instanceClicked);
    QSignalSpy hyp(w.get(), &ImageView::hypothesisClicked);
    QSignalSpy bg(w.get(), &ImageView::backgroundClicked);
    auto click = [&](QPoint px) {
      QTest::mouseClick(w.get(), Qt::LeftButton, Qt::NoModifier,
                        w->pixelCentre(px.x(), px.y()).toPoint());
    };
    click(bRight_);
    QCOMPARE(inst.count(), 1);
    QCOMPARE(inst.takeFirst()[0].toInt(), kB);
    // The not-declared hypothesis on B is under that pixel too.
    QCOMPARE(hyp.count(), 1);
    QCOMPARE(hyp.takeFirst()[0].toInt(), 2);

    // D is hidden behind B: the first click gives B, the next one at the same spot D.
    click(dCentre_);
    click(dCentre_);
    click(dCentre_);
    QCOMPARE(inst.count(), 3);
    QCOMPARE(inst[0][0].toInt(), kB);
    QCOMPARE(inst[1][0].toInt(), kD);
    QCOMPARE(inst[2][0].toInt(), kB);
    inst.clear();
    hyp.clear();

    click(fpCentre_);
    QCOMPARE(inst.count(), 0);
    QCOMPARE(hyp.count(), 1);
    QCOMPARE(hyp.takeFirst()[0].toInt(), 1);
    // With the hypotheses hidden they are not clickable.
    w->setLayerVisible(ImageLayer::Hypotheses, false);
    click(fpCentre_);
    QCOMPARE(hyp.count(), 0);
    QCOMPARE(bg.count(), 1);
    click(wallPx_);
    QCOMPARE(bg.count(), 2);

    // E has no mesh: it is drawn as a marker at its projected origin and clickable there.
    const QPoint e = project(-0.25, -0.15, 1.3);
    click(e);
    QCOMPARE(inst.count(), 1);
    QCOMPARE(inst.takeFirst()[0].toInt(), kE);
    // The view does not select by itself; selection is set from outside.
    QCOMPARE(w->selectedInstance(), -1);
  }

  void selectionHighlights() {
    auto w = shownView();
    QVERIFY(w);
    w->setLayerVisible(ImageLayer::Hypotheses, false);
    const QColor bright = gts::ui::objectColor(kObjB).lighter(135);
    const QImage before = w->grab().toImage();
    w->setSelectedInstance(kB);
    QCOMPARE(w->selectedInstance(), kB);
    const QImage after = w->grab().toImage();
    after.save(tmpPath("image_view_selected.png"));
    const QRect bBox(w->pixelCentre(280, 200).toPoint(), w->pixelCentre(385, 310).toPoint());
    const int n0 = countNear(before, bBox, bright, 30), n1 = countNear(after, bBox, bright, 30);
    QVERIFY2(n1 > n0 + 200, qPrintable(QString("%1 -> %2").arg(n0).arg(n1)));
    w->setSelectedInstance(99);
    QCOMPARE(w->selectedInstance(), -1);
    w->setLayerVisible(ImageLayer::Hypotheses, true);
    w->setSelectedHypothesis(1);
    QCOMPARE(w->selectedHypothesis(), 1);
    w->grab().save(tmpPath("image_view_selected_hypothesis.png"));
    w->setSelectedHypothesis(3);
    QCOMPARE(w->selectedHypothesis(), -1);
  }

  void layersToggle() {
    auto w = shownView();
    QVERIFY(w);
    for (ImageLayer l :
         {ImageLayer::Boxes, ImageLayer::Labels, ImageLayer::Hypotheses, ImageLayer::VisibleParts})
      w->setLayerVisible(l, false);
    // A's outline in its colour, counted around A's silhouette.
    const cv::Rect r = cv::boundingRect(exact_->visibility->instances[kA].mask);
    const QRect around(w->pixelCentre(r.x - 3, r.y - 3).toPoint(),
                       w->pixelCentre(r.x + r.width + 3, r.y + r.height + 3).toPoint());
    const QColor a = gts::ui::objectColor(kObjA);
    const QImage with = w->grab().toImage();
    with.save(tmpPath("image_view_contours_only.png"));
    w->setLayerVisible(ImageLayer::Contours, false);
    QVERIFY(!w->layerVisible(ImageLayer::Contours));
    const QImage without = w->grab().toImage();
    const int n1 = countNear(with, around, a, 60), n0 = countNear(without, around, a, 60);
    QVERIFY2(n1 > 250 && n0 < 10, qPrintable(QString("%1 with, %2 without").arg(n1).arg(n0)));

    // The false positive: a red outline around the sphere, gone with the Hypotheses layer.
    const QRect fp(w->pixelCentre(fpCentre_.x() - 30, fpCentre_.y() - 30).toPoint(),
                   w->pixelCentre(fpCentre_.x() + 30, fpCentre_.y() + 30).toPoint());
    const QColor red = gts::ui::falsePositiveColor();
    QCOMPARE(countNear(without, fp, red, 60), 0);
    w->setLayerVisible(ImageLayer::Hypotheses, true);
    QVERIFY(countNear(w->grab().toImage(), fp, red, 60) > 100);
  }

  void zoomAndPan() {
    auto w = shownView();
    QVERIFY(w);
    QSignalSpy clicked(w.get(), &ImageView::instanceClicked);
    QSignalSpy zoomed(w.get(), &ImageView::zoomChanged);
    QVERIFY(w->isFitted());
    const double fit = w->zoom();
    // Two wheel notches about A's centre: zoom by 1.25^2, A's pixel stays under the cursor.
    const QPointF cursor = w->pixelCentre(aCentre_.x(), aCentre_.y());
    sendWheel(w.get(), cursor, 240);
    QVERIFY(std::abs(w->zoom() - fit * 1.5625) < 1e-9);
    QCOMPARE(zoomed.count(), 1);
    QVERIFY(!w->isFitted());
    QCOMPARE(w->pixelAt(cursor), aCentre_);

    // Drag with the left button: the image follows the mouse, and it is not a click.
    const QPointF before = w->widgetToImage(QPointF(400, 300));
    QTest::mousePress(w.get(), Qt::LeftButton, Qt::NoModifier, QPoint(400, 300));
    for (int s = 1; s <= 5; ++s)
      sendMove(w.get(), QPointF(400 + 10 * s, 300 + 6 * s));
    QTest::mouseRelease(w.get(), Qt::LeftButton, Qt::NoModifier, QPoint(450, 330));
    const QPointF after = w->widgetToImage(QPointF(450, 330));
    QVERIFY(std::abs(after.x() - before.x()) < 1e-6 && std::abs(after.y() - before.y()) < 1e-6);
    QCOMPARE(clicked.count(), 0);
    QEvent leave(QEvent::Leave);  // no hover read-out in the grabs below
    QApplication::sendEvent(w.get(), &leave);

    // Deep zoom on the wall: nearest neighbour, one flat block per image pixel.
    w->setZoom(12.0, w->pixelCentre(wallPx_.x(), wallPx_.y()));
    QCOMPARE(w->zoom(), 12.0);
    const QImage deep = w->grab().toImage();
    deep.save(tmpPath("image_view_zoomed.png"));
    const QPointF c = w->pixelCentre(wallPx_.x(), wallPx_.y());
    QSet<QRgb> block;
    for (int dy = -4; dy <= 4; ++dy)
      for (int dx = -4; dx <= 4; ++dx)
        block.insert(deep.pixel(c.toPoint() + QPoint(dx, dy)));
    QCOMPARE(block.size(), 1);
    // Zoomed into A's edge, the outline stays a thin line while the pixels are big.
    w->fitToWindow();
    w->setZoom(8.0, w->pixelCentre(aCentre_.x() - 33, aCentre_.y() + 8));
    w->grab().save(tmpPath("image_view_zoomed_edge.png"));

    // Double-click fits again; so does a resize while fitted.
    QTest::mouseDClick(w.get(), Qt::LeftButton, Qt::NoModifier, QPoint(300, 300));
    QVERIFY(w->isFitted());
    QCOMPARE(w->zoom(), fit);
    w->resize(400, 600);
    QTRY_COMPARE(w->zoom(), 400.0 / 640.0);
    // A view of the same size keeps the zoom when not fitted.
    w->setZoom(2.0);
    w->setBundle(shifted_);
    QCOMPARE(w->zoom(), 2.0);
  }

  void hypothesisMasksOffThread() {
    std::vector<cv::Mat> masks;
    std::thread worker([&] { masks = ImageView::computeHypothesisMasks(*exact_); });
    worker.join();
    QCOMPARE(masks.size(), std::size_t(3));
    QVERIFY(masks[1].at<uchar>(fpCentre_.y(), fpCentre_.x()));
    QVERIFY(!masks[1].at<uchar>(aCentre_.y(), aCentre_.x()));
    ImageView w;
    w.resize(640, 480);
    w.setBundle(exact_, masks);
    QCOMPARE(w.hypothesisMasks().size(), std::size_t(3));
    QCOMPARE(cv::countNonZero(w.hypothesisMasks()[1] != masks[1]), 0);
    QCOMPARE(w.hypothesesAt(fpCentre_.x(), fpCentre_.y()), std::vector<int>{1});
    // Without masks the view computes the same ones itself.
    w.setBundle(exact_);
    QCOMPARE(cv::countNonZero(w.hypothesisMasks()[0] != masks[0]), 0);
    // Masks carried by the bundle are used as they are.
    auto carrying = std::make_shared<gts::ui::ViewBundle>(*exact_);
    carrying->hypothesisMasks = masks;
    carrying->hypothesisMasks[1] = cv::Mat::zeros(masks[1].size(), CV_8U);
    w.setBundle(carrying);
    QVERIFY(w.hypothesesAt(fpCentre_.x(), fpCentre_.y()).empty());
    QCOMPARE(w.hypothesisMasks()[0].data, masks[0].data);
    // Where two silhouettes cover a pixel the smaller one comes first.
    const std::vector<int> both = w.hypothesesAt(aOverB_.x(), aOverB_.y());
    QVERIFY(both.size() == 2 && both[0] == 0 && both[1] == 2);
  }

  void emptyAndPartialBundles() {
    ImageView w;
    w.resize(320, 240);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    w.setBundle(nullptr);
    QVERIFY(!w.grab().isNull());
    QCOMPARE(w.instanceAt(10, 10), -1);
    // Colour only: no depth, no visibility, meshes known. Nothing to outline, nothing crashes.
    auto b = std::make_shared<gts::ui::ViewBundle>(*exact_);
    auto v = std::make_shared<gts::View>(*exact_->view);
    v->depth = cv::Mat();
    b->view = v;
    b->visibility = nullptr;
    b->hypotheses.clear();
    w.setBundle(b);
    w.setLayerVisible(ImageLayer::Residual, true);
    QSignalSpy hovered(&w, &ImageView::hovered);
    sendMove(&w, w.pixelCentre(aCentre_.x(), aCentre_.y()));
    QCOMPARE(hovered.count(), 1);
    QCOMPARE(hovered[0][2].toDouble(), 0.0);
    QCOMPARE(hovered[0][3].toInt(), -1);
    w.grab().save(tmpPath("image_view_colour_only.png"));
    // Depth only: the depth is shown as grey.
    v = std::make_shared<gts::View>(*exact_->view);
    v->color = cv::Mat();
    b->view = v;
    w.setBundle(b);
    QCOMPARE(w.imageSize(), QSize(640, 480));
    w.grab().save(tmpPath("image_view_depth_only.png"));
  }

  void renderToImageAndPaintCost() {
    auto w = shownView();
    QVERIFY(w);
    const QImage img = w->renderToImage(QSize(640, 480));
    QCOMPARE(img.size(), QSize(640, 480));
    img.save(tmpPath("image_view_render_640.png"));
    // At 1:1 the render is the image: the bare wall pixel is the colour image's.
    const cv::Vec3b bgr = exact_->view->color.at<cv::Vec3b>(wallPx_.y(), wallPx_.x());
    QCOMPARE(img.pixelColor(wallPx_), QColor(bgr[2], bgr[1], bgr[0]));
    QCOMPARE(w->zoom(), 1.25);  // the widget's own transform is untouched

    // Figures for the record (targets live in benchmarks, not in asserts here).
    QElapsedTimer t;
    t.start();
    for (int i = 0; i < 10; ++i)
      w->setBundle(i % 2 ? shifted_ : exact_);
    const double perBundle = t.nsecsElapsed() / 10e6;
    t.restart();
    for (int i = 0; i < 20; ++i)
      w->repaint();
    qInfo("setBundle %.1f ms (incl. hypothesis masks), paint %.2f ms", perBundle,
          t.nsecsElapsed() / 20e6);
    const std::vector<cv::Mat> masks = ImageView::computeHypothesisMasks(*exact_);
    t.restart();
    for (int i = 0; i < 10; ++i)
      w->setBundle(i % 2 ? shifted_ : exact_, masks);
    qInfo("setBundle with precomputed masks %.1f ms", t.nsecsElapsed() / 10e6);
  }
};

QTEST_MAIN(ImageViewTest)
#include "test_image_view.moc"
