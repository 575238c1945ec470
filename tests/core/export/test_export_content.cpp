// The exported folders hold what the document says: reloaded with openDataset, willow/ and bop/
// have every corrected instance (poses, labels, recomputed fractions), willow-vis/ and
// willow-20/ exactly the instances gtRole puts in their label sets, BOP masks agree with the
// pixel counts, the source is untouched, and the change summary counts the corrections.
#include <gtest/gtest.h>

#include <algorithm>
#include <opencv2/core.hpp>

#include "export_fixture.h"
#include "gts/common/numbers.h"
#include "gts/dataset/compare.h"
#include "gts/export/export.h"
#include "gts/io/atomic_file.h"

namespace gts {
namespace {

namespace fs = std::filesystem;
using Key = std::tuple<int, int, int, int>;  // scene, view, object, K

Key keyOf(const View& v, const GtInstance& g) {
  return {v.sceneId, v.viewId, g.objectId, g.instanceIndex};
}
Key keyOf(const InstanceKey& k) {
  return {k.sceneId, k.viewId, k.objectId, k.instanceIndex};
}

// The first instance of view (s, v) for which `pick` holds.
InstanceKey pickInstance(const AnnotationDocument& doc, std::size_t s, std::size_t v,
                         const std::function<bool(const GtInstance&)>& pick) {
  const auto keys = doc.keys(s, v);
  const auto inst = doc.instances(s, v);
  for (std::size_t i = 0; i < inst.size(); ++i)
    if (pick(inst[i])) return keys[i];
  ADD_FAILURE() << "no instance to correct in view " << s << "/" << v;
  return keys.at(0);
}

Eigen::Isometry3d shifted(Eigen::Isometry3d pose, const Eigen::Vector3d& by) {
  pose.translation() += by;
  return pose;
}

struct Corrected {
  std::shared_ptr<const Dataset> source;
  std::unique_ptr<AnnotationDocument> doc;
  InstanceKey labelled, moved, removed, added, promoted;
};

// A manual label change, a pose edit, a removal, an added instance and a promoted hypothesis,
// in different views, made through a History so the log carries their reasons.
Corrected correct(std::shared_ptr<const Dataset> source) {
  Corrected c;
  c.source = source;
  c.doc = std::make_unique<AnnotationDocument>(source);
  AnnotationDocument& doc = *c.doc;
  History history(doc);
  c.labelled = pickInstance(
      doc, 0, 0, [](const GtInstance& g) { return g.visibleFraction.value_or(0) > 0.5; });
  history.execute(std::make_unique<SetLabelCommand>(c.labelled, VisibilityLabel::FullyOccluded,
                                                    Provenance::Manual, std::nullopt,
                                                    "hidden behind the cereal box"));
  c.moved = pickInstance(doc, 0, 1, [](const GtInstance& g) {
    return g.visibleFraction.value_or(0) > 0.1 && g.visibleFraction.value_or(1) < 0.95;
  });
  history.execute(
      std::make_unique<SetPoseCommand>(c.moved, shifted(doc.instance(c.moved)->pose, {0.03, 0, 0}),
                                       "snapped to the cloud", PoseScope::View));
  // The highest K of its object, so BOP's implicit K (the rank) stays the same for the rest.
  const auto view10 = doc.instances(1, 0);
  c.removed = pickInstance(doc, 1, 0, [&](const GtInstance& g) {
    for (const GtInstance& o : view10)
      if (o.objectId == g.objectId && o.instanceIndex > g.instanceIndex) return false;
    return true;
  });
  history.execute(std::make_unique<RemoveInstanceCommand>(c.removed, "not in the scene"));
  const GtInstance other = *doc.instance(pickInstance(
      doc, 1, 0, [&](const GtInstance& g) { return g.objectId != c.removed.objectId; }));
  GtInstance add = other;
  add.pose = shifted(other.pose, {0, 0.05, 0});
  add.label = VisibilityLabel::Partial;
  add.visibleFraction.reset();  // the user states presence, not a fraction
  add.stats.reset();
  auto addCommand = std::make_unique<AddInstanceCommand>(c.removed.sceneId, c.removed.viewId, add,
                                                         "missed by the annotator");
  AddInstanceCommand& added = *addCommand;
  history.execute(std::move(addCommand));
  c.added = added.key();
  const GtInstance base = doc.instances(2, 0).at(0);
  Hypothesis h;
  h.sceneId = source->scenes()[2].id;
  h.viewId = source->scenes()[2].views[0].id;
  h.objectId = base.objectId;
  h.pose = shifted(base.pose, {-0.06, 0, 0});
  h.score = 0.9;
  auto promote = std::make_unique<PromoteHypothesisCommand>(h, 0, "a real second copy");
  PromoteHypothesisCommand& promoted = *promote;
  history.execute(std::move(promote));
  c.promoted = promoted.key();
  return c;
}

class ExportContent : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    made_ = new Corrected(correct(test::generate(SynthOptions::small(), "export_source")));
    before_ = new test::Fingerprint(test::fingerprint(made_->source->root()));
    out_ = new fs::path(test::freshDir("export_content") / "out");
    NullProgress quiet;
    report_ = new ExportReport(exportCorrected(*made_->doc, *out_, ExportOptions{}, quiet));
  }
  static void TearDownTestSuite() {
    delete report_;
    delete out_;
    delete before_;
    delete made_;
  }

  // What the export must have written for every instance of the document: its pose, and the
  // visibility recomputed at that pose with the auto label unless the label is Manual.
  static std::map<Key, GtInstance> expected() {
    const AnnotationDocument& doc = *made_->doc;
    const DatasetVisibilityOptions o;
    Renderer renderer;
    std::vector<std::string> notes;
    const auto meshes = addDatasetMeshes(doc.dataset(), renderer, notes);
    std::map<Key, GtInstance> out;
    for (std::size_t s = 0; s < doc.dataset().scenes().size(); ++s)
      for (std::size_t v = 0; v < doc.dataset().scenes()[s].views.size(); ++v) {
        const auto view = doc.dataset().view(s, v);
        std::vector<GtInstance> inst = doc.instances(s, v);
        const ViewResult r = computeInstancesVisibility(*view, inst, renderer, meshes, o);
        for (std::size_t i = 0; i < inst.size(); ++i) {
          EXPECT_TRUE(r.instances[i].computed);
          if (inst[i].provenance == Provenance::Manual)
            inst[i].visibleFraction = r.instances[i].fraction;
          else
            applyPolicy(inst[i], r.instances[i].fraction, o.policy);
          out[keyOf(*view, inst[i])] = inst[i];
        }
      }
    return out;
  }

  static std::map<Key, GtInstance> reload(const char* folder) {
    const auto d = openDataset(*out_ / folder);
    EXPECT_EQ(d->format(), "willow") << folder;
    std::map<Key, GtInstance> out;
    for (std::size_t s = 0; s < d->scenes().size(); ++s)
      for (std::size_t v = 0; v < d->scenes()[s].views.size(); ++v) {
        const auto view = d->view(s, v);  // the view's cloud must be there too
        EXPECT_FALSE(view->cloud.empty()) << folder;
        for (const GtInstance& g : view->instances)
          out[keyOf(*view, g)] = g;
      }
    return out;
  }

  static void expectSame(const std::map<Key, GtInstance>& want,
                         const std::map<Key, GtInstance>& got, const std::string& what) {
    ASSERT_EQ(want.size(), got.size()) << what;
    for (const auto& [k, w] : want) {
      auto it = got.find(k);
      ASSERT_NE(it, got.end()) << what << ": missing " << std::get<2>(k) << "#" << std::get<3>(k);
      const GtInstance& g = it->second;
      EXPECT_LE((g.pose.matrix() - w.pose.matrix()).cwiseAbs().maxCoeff(), 1e-6) << what;
      EXPECT_EQ(g.label, w.label) << what;
      EXPECT_EQ(g.provenance, w.provenance) << what;
      ASSERT_TRUE(g.visibleFraction && w.visibleFraction) << what;
      EXPECT_NEAR(*g.visibleFraction, *w.visibleFraction, 1e-6) << what;
    }
  }

  static Corrected* made_;
  static test::Fingerprint* before_;
  static fs::path* out_;
  static ExportReport* report_;
};

Corrected* ExportContent::made_ = nullptr;
test::Fingerprint* ExportContent::before_ = nullptr;
fs::path* ExportContent::out_ = nullptr;
ExportReport* ExportContent::report_ = nullptr;

TEST_F(ExportContent, WillowHoldsEveryCorrectedInstance) {
  const auto want = expected();
  expectSame(want, reload(ExportLayout::kWillow), "willow");
  const AnnotationDocument& doc = *made_->doc;
  const auto labelled = want.at(keyOf(made_->labelled));
  EXPECT_EQ(labelled.label, VisibilityLabel::FullyOccluded) << "a manual label is kept";
  EXPECT_EQ(labelled.provenance, Provenance::Manual);
  EXPECT_FALSE(want.count(keyOf(made_->removed)));
  EXPECT_TRUE(want.count(keyOf(made_->added)));
  EXPECT_TRUE(want.count(keyOf(made_->promoted)));
  const GtInstance moved = want.at(keyOf(made_->moved));
  EXPECT_EQ(moved.provenance, Provenance::Auto);
  EXPECT_NE(*moved.visibleFraction, *doc.sourceInstance(made_->moved)->visibleFraction)
      << "the moved instance gets the fraction of its new pose";
  // In views without edits the recomputed fraction is close to the generator's exact one.
  int unedited = 0;
  for (const auto& [k, g] : want) {
    const InstanceKey key{std::get<0>(k), std::get<1>(k), std::get<2>(k), std::get<3>(k)};
    const auto idx = doc.indexOf(key.sceneId, key.viewId);
    if (!doc.editsOf(idx->first, idx->second).empty()) continue;
    EXPECT_NEAR(*g.visibleFraction, *doc.sourceInstance(key)->visibleFraction, 0.05);
    ++unedited;
  }
  EXPECT_GT(unedited, 20);
}

TEST_F(ExportContent, LabelSetFoldersHoldExactlyTheirInstances) {
  const auto all = expected();
  std::map<Key, GtInstance> vis, twenty;
  MatchOptions m;  // its minVisibleFraction is the policy's Willow-20 threshold, 0.2
  for (const auto& [k, g] : all) {
    if (gtRole(g, LabelSet::Vis, m) != GtRole::Absent) vis[k] = g;
    if (gtRole(g, LabelSet::Twenty, m) == GtRole::Counted) twenty[k] = g;
  }
  ASSERT_LT(vis.size(), all.size()) << "the small preset has fully occluded instances";
  ASSERT_LT(twenty.size(), vis.size());
  const auto gotVis = reload(ExportLayout::kWillowVis);
  const auto gotTwenty = reload(ExportLayout::kWillow20);
  expectSame(vis, gotVis, "willow-vis");
  expectSame(twenty, gotTwenty, "willow-20");
  for (const auto& [k, g] : gotVis)
    EXPECT_NE(g.label, VisibilityLabel::FullyOccluded);
  for (const auto& [k, g] : gotTwenty)
    EXPECT_GE(*g.visibleFraction, 0.2);
  EXPECT_EQ(report_->summary.total.vis, int(vis.size()));
  EXPECT_EQ(report_->summary.total.twenty, int(twenty.size()));
  EXPECT_EQ(report_->summary.total.original, int(all.size()));
}

TEST_F(ExportContent, LabelSetFoldersShareTheCloudsByHardLinks) {
  EXPECT_GT(report_->linkedFiles, 0u);
  EXPECT_EQ(report_->copiedFiles, 0u);
  const auto d = openDataset(*out_ / ExportLayout::kWillow);
  const fs::path cloud = d->scenes()[0].views[0].cloud;
  const fs::path rel = fs::relative(cloud, *out_ / ExportLayout::kWillow);
  for (const char* variant : {ExportLayout::kWillowVis, ExportLayout::kWillow20})
    EXPECT_TRUE(fs::equivalent(cloud, *out_ / variant / rel)) << variant;
  EXPECT_EQ(d->models().size(), openDataset(*out_ / ExportLayout::kWillow20)->models().size());
}

TEST_F(ExportContent, BopHoldsTheSameGroundTruthWithMasksMatchingTheCounts) {
  const auto willow = openDataset(*out_ / ExportLayout::kWillow);
  const auto bop = openDataset(*out_ / ExportLayout::kBop);
  ASSERT_EQ(bop->format(), "bop");
  NullProgress quiet;
  const CompareResult r = compareGroundTruth(*willow, *bop, {}, quiet);
  EXPECT_TRUE(r.equal()) << (r.differences.empty() ? "" : r.differences.front());
  EXPECT_EQ(r.instancesCompared, report_->summary.total.original);
  int masks = 0;
  for (std::size_t s = 0; s < bop->scenes().size(); ++s)
    for (std::size_t v = 0; v < bop->scenes()[s].views.size(); ++v) {
      const auto view = bop->view(s, v);
      ASSERT_EQ(view->masks.size(), view->instances.size());
      ASSERT_EQ(view->masksVisib.size(), view->instances.size());
      for (std::size_t i = 0; i < view->instances.size(); ++i) {
        const GtInstance& g = view->instances[i];
        ASSERT_TRUE(g.stats) << "scene_gt_info holds the full record";
        EXPECT_EQ(cv::countNonZero(view->masksVisib[i]), g.stats->pxCountVisib);
        EXPECT_LE(cv::countNonZero(view->masks[i]), g.stats->pxCountAll);
        EXPECT_LE(g.stats->pxCountVisib, g.stats->pxCountAll);
        ++masks;
      }
    }
  EXPECT_EQ(masks, report_->summary.total.original);
}

TEST_F(ExportContent, SourceDatasetIsUntouched) {
  EXPECT_EQ(test::fingerprint(made_->source->root()), *before_);
}

TEST_F(ExportContent, ChangeSummaryCountsTheCorrections) {
  const ChangeCounts& t = report_->summary.total;
  EXPECT_EQ(t.labelsChanged(Provenance::Manual), 1);
  EXPECT_EQ(t.labelsChanged(),
            t.labelsChanged(Provenance::Manual) + t.labelsChanged(Provenance::Auto));
  EXPECT_EQ(t.posesEdited, 1);
  EXPECT_EQ(t.removed, 1);
  EXPECT_EQ(t.added, 1);
  EXPECT_EQ(t.promoted, 1);
  int sourceInstances = 0;
  for (std::size_t s = 0; s < made_->source->scenes().size(); ++s)
    for (std::size_t v = 0; v < made_->source->scenes()[s].views.size(); ++v)
      sourceInstances += int(made_->source->instances(s, v).size());
  EXPECT_EQ(t.sourceInstances, sourceInstances);
  EXPECT_EQ(t.original, sourceInstances - 1 + 2);
  const GtInstance src = *made_->doc->sourceInstance(made_->labelled);
  EXPECT_EQ(t.labelChanges.at({src.label, VisibilityLabel::FullyOccluded, Provenance::Manual}), 1);
  // The scene rows add up to the total.
  ChangeCounts sum;
  for (const SceneChanges& s : report_->summary.scenes)
    sum.add(s.counts);
  EXPECT_EQ(sum.original, t.original);
  EXPECT_EQ(sum.labelsChanged(), t.labelsChanged());
  EXPECT_EQ(report_->summary.scenes.at(1).counts.removed, 1);

  const std::string csv = readTextFile(*out_ / ExportLayout::kChangesCsv);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), long(report_->summary.changes.size()) + 1);
  EXPECT_NE(csv.find(",removed,"), std::string::npos);
  EXPECT_NE(csv.find("not in the scene"), std::string::npos);
  EXPECT_NE(csv.find("hidden behind the cereal box"), std::string::npos);
  EXPECT_NE(csv.find("moved 30.0 mm"), std::string::npos);
  EXPECT_NE(csv.find(",promoted,hypothesis 0 (score 0.9),visible,manual,"), std::string::npos);
  const std::string md = readTextFile(*out_ / ExportLayout::kChangesMd);
  EXPECT_NE(md.find("| **total** |"), std::string::npos);
  EXPECT_NE(md.find(std::string(toString(src.label)) + " → fully_occluded | manual | 1 |"),
            std::string::npos);
  ASSERT_EQ(report_->written.size(), 6u);
  for (const fs::path& p : report_->written)
    EXPECT_TRUE(fs::exists(p)) << p;
}

// The manual "fully occluded" label on an instance computed visible: flagged as a contradiction
// in changes.md, exported as set by hand, with the measured fraction in the occlusion file.
TEST_F(ExportContent, ManualLabelsTheMeasurementContradictsAreListed) {
  const auto want = expected();
  const GtInstance exported = want.at(keyOf(made_->labelled));
  ASSERT_GE(*exported.visibleFraction, 0.01) << "the fixture labels a visible instance";
  const auto& all = report_->summary.contradictions;
  const auto it = std::find_if(all.begin(), all.end(), [](const LabelContradiction& c) {
    return c.sceneId == made_->labelled.sceneId && c.viewId == made_->labelled.viewId &&
           c.objectId == made_->labelled.objectId &&
           c.instanceIndex == made_->labelled.instanceIndex;
  });
  ASSERT_NE(it, all.end());
  const LabelContradiction& c = *it;
  EXPECT_EQ(c.label, VisibilityLabel::FullyOccluded);
  EXPECT_NEAR(*c.visibleFraction, *exported.visibleFraction, 1e-9);
  const std::string md = readTextFile(*out_ / ExportLayout::kChangesMd);
  EXPECT_NE(md.find("## Manual labels that contradict the computed visibility"), std::string::npos);
  EXPECT_NE(md.find("manual label fully_occluded but " +
                    formatFixed(*exported.visibleFraction * 100, 1) + " % is computed visible"),
            std::string::npos)
      << md;
  // The occlusion file holds 1 - the measured fraction, as the README says.
  const auto reloaded = reload(ExportLayout::kWillow);
  const GtInstance& back = reloaded.at(keyOf(made_->labelled));
  EXPECT_EQ(back.label, VisibilityLabel::FullyOccluded);
  EXPECT_NEAR(*back.visibleFraction, *exported.visibleFraction, 1e-6);
}

}  // namespace
}  // namespace gts
