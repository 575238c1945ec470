// The 2D view's tags on generated tabletop views (real renderer and visibility, Kinect-like
// sensor, objects stacked and hiding each other): each tag stands beside its object, joined by a
// leader line that ends on the object's visible pixels, never over those pixels, never over
// another tag; unselected tags are one line; tags stay where they were after an edit of the view
// and while zooming and panning, instead of jumping to another side.
#include <QtTest>
#include <algorithm>
#include <cmath>

#include <opencv2/core.hpp>

#include "gts/io/open_dataset.h"
#include "gts/ui/bundle_builder.h"
#include "gts/ui/image_view.h"
#include "ui_test_support.h"

using gts::ui::ImageView;

namespace {

// Whether the segment from `a` to `b` passes through `r`, sampled every pixel.
bool passesThrough(QPointF a, QPointF b, const QRectF& r) {
  const int steps = int(std::ceil(std::hypot(b.x() - a.x(), b.y() - a.y())));
  for (int k = 0; k <= steps; ++k)
    if (r.contains(a + (b - a) * (steps ? double(k) / steps : 0.0))) return true;
  return false;
}

double distanceBetween(QPointF a, QPointF b) {
  return std::hypot(a.x() - b.x(), a.y() - b.y());
}

}  // namespace

class ImageLabelsTest : public QObject {
  Q_OBJECT
 private:
  std::shared_ptr<const gts::Dataset> dataset_;
  std::unique_ptr<gts::ui::BundleBuilder> builder_;

  std::shared_ptr<const gts::ui::ViewBundle> bundleOf(
      int scene, int view, std::optional<std::vector<gts::GtInstance>> instances = {}) {
    gts::ui::BundleBuilder::HypothesisInput input;
    input.instances = std::move(instances);
    if (input.instances) input.revision = 1;
    return builder_->build(scene, view, input);
  }

  // Pixels of instance i's visible mask under the widget rectangle `r` of `w`.
  static int ownPixelsUnder(const ImageView& w, const gts::ui::ViewBundle& b, int i, QRectF r) {
    const cv::Mat& m = b.visibility->instances[i].maskVisib;
    const QPointF a = w.widgetToImage(r.topLeft()), z = w.widgetToImage(r.bottomRight());
    int n = 0;
    for (int v = std::max(0, int(std::floor(a.y()))); v < std::min(m.rows, int(std::ceil(z.y())));
         ++v)
      for (int u = std::max(0, int(std::floor(a.x()))); u < std::min(m.cols, int(std::ceil(z.x())));
           ++u)
        if (m.at<uchar>(v, u)) ++n;
    return n;
  }

  // The rules every painted tag obeys; `what` names the case in failure messages.
  static void checkTags(const ImageView& w, const gts::ui::ViewBundle& b, const char* what) {
    const auto& tags = w.labelTags();
    for (std::size_t k = 0; k < tags.size(); ++k) {
      const auto& t = tags[k];
      const QString where = QString("%1, instance %2").arg(what).arg(t.instance);
      QVERIFY2(QRectF(w.rect()).contains(t.tag), qPrintable(where + ": tag outside the view"));
      if (!t.overOwnPixels)
        QVERIFY2(ownPixelsUnder(w, b, t.instance, t.tag) == 0,
                 qPrintable(where + ": tag over the object's own visible pixels"));
      for (std::size_t j = 0; j < k; ++j)
        QVERIFY2(!tags[j].tag.intersects(t.tag), qPrintable(where + ": tags overlap"));
      const cv::Mat& visib = b.visibility->instances[t.instance].maskVisib;
      const QPointF a = w.widgetToImage(t.anchor);
      if (cv::countNonZero(visib) > 0 && QRectF(w.rect()).contains(t.anchor))
        QVERIFY2(visib.at<uchar>(int(a.y()), int(a.x())),
                 qPrintable(where + ": the leader does not end on the object"));
    }
  }

 private Q_SLOTS:
  void initTestCase() {
    gts::SynthOptions o = gts::SynthOptions::small();
    o.scenes = 3;
    o.viewsPerScene = 2;
    o.minObjectsPerScene = o.maxObjectsPerScene = 9;
    o.seed = 5;
    const QString path = gts::uitest::syntheticDataset("labels-crowded", o);
    dataset_ = gts::openDataset(path.toStdString());
    builder_ = std::make_unique<gts::ui::BundleBuilder>(dataset_);
  }

  void tagsStandBesideTheirObjects() {
    ImageView w;
    w.resize(800, 600);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    int tagsSeen = 0, leaders = 0, crossings = 0;
    for (int s = 0; s < int(dataset_->scenes().size()); ++s)
      for (int v = 0; v < int(dataset_->scenes()[s].views.size()); ++v) {
        auto b = bundleOf(s, v);
        w.setBundle(b);
        w.grab().save(QString(GTS_TEST_TMP) + QString("/labels_%1_%2.png").arg(s).arg(v));
        const QString what = QString("scene %1 view %2").arg(s).arg(v);
        checkTags(w, *b, qPrintable(what));
        if (QTest::currentTestFailed()) return;
        // Every instance seen in the view is named; only the selected tag has two lines.
        int seen = 0;
        for (const auto& iv : b->visibility->instances)
          if (cv::countNonZero(iv.maskVisib) > 0) ++seen;
        QVERIFY2(int(w.labelTags().size()) >= seen, qPrintable(what));
        const int line = w.fontMetrics().height();
        for (const auto& t : w.labelTags()) {
          QVERIFY2(t.tag.height() < 2 * line,
                   qPrintable(what + ": an unselected tag of two lines"));
          if (t.leader) ++leaders;
        }
        // Leader lines do not run through other tags (in these views there is room for that).
        for (const auto& t : w.labelTags()) {
          if (!t.leader) continue;
          const QPointF from(std::clamp(t.anchor.x(), t.tag.left(), t.tag.right()),
                             std::clamp(t.anchor.y(), t.tag.top(), t.tag.bottom()));
          for (const auto& other : w.labelTags())
            if (other.instance != t.instance && passesThrough(from, t.anchor, other.tag))
              ++crossings;
        }
        tagsSeen += int(w.labelTags().size());
        w.setSelectedInstance(0);
        w.grab();
        checkTags(w, *b, qPrintable(what + " (selected)"));
        QVERIFY(w.labelTags().front().instance == 0);
        QVERIFY(w.labelTags().front().tag.height() > 1.5 * line);
      }
    qInfo("%d tags, %d with a leader line, %d leaders through another tag", tagsSeen, leaders,
          crossings);
    QCOMPARE(crossings, 0);
    QVERIFY(tagsSeen >= 20);
    QVERIFY(leaders > 0);
  }

  void tagsStayPutAfterAnEditAndWhileZooming() {
    ImageView w;
    w.resize(800, 600);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    auto before = bundleOf(0, 0);
    w.setBundle(before);
    w.grab();
    const auto tags0 = w.labelTags();
    QVERIFY(!tags0.empty());

    // Nudge the first instance 4 mm sideways: its outline moves a few pixels, the others' not.
    std::vector<gts::GtInstance> moved = before->view->instances;
    moved[0].pose.translation().x() += 0.004;
    auto after = bundleOf(0, 0, moved);
    w.setBundle(after);
    w.grab();
    checkTags(w, *after, "after a nudge");
    if (QTest::currentTestFailed()) return;
    const auto tags1 = w.labelTags();
    QCOMPARE(tags1.size(), tags0.size());
    for (std::size_t k = 0; k < tags0.size(); ++k) {
      QCOMPARE(tags1[k].instance, tags0[k].instance);
      const double anchorMoved = distanceBetween(tags1[k].anchor, tags0[k].anchor);
      const double tagMoved = distanceBetween(tags1[k].tag.center(), tags0[k].tag.center());
      QVERIFY2(tagMoved <= anchorMoved + 12,
               qPrintable(QString("instance %1: the tag jumped %2 px (its object %3 px)")
                              .arg(tags0[k].instance)
                              .arg(tagMoved, 0, 'f', 1)
                              .arg(anchorMoved, 0, 'f', 1)));
    }

    // Zoomed in 2.5x about the first object, panned with it: still clear of the objects.
    w.setZoom(w.zoom() * 2.5, tags1.front().anchor);
    w.grab();
    checkTags(w, *after, "zoomed in");
    w.grab().save(QString(GTS_TEST_TMP) + "/labels_zoomed.png");
  }

  void hiddenLabelsLayerPaintsNoTag() {
    ImageView w;
    w.resize(640, 480);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    w.setBundle(bundleOf(1, 0));
    w.grab();
    QVERIFY(!w.labelTags().empty());
    w.setLayerVisible(gts::ui::ImageLayer::Labels, false);
    w.grab();
    QVERIFY(w.labelTags().empty());
  }
};

QTEST_MAIN(ImageLabelsTest)
#include "test_image_labels.moc"
