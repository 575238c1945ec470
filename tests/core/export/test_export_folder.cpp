// The export's output folder: a non-empty one is refused unless forced, a forced export replaces
// it, a cancelled export leaves nothing (and with force the previous export as it was), and the
// output may not overlap the source.
#include <gtest/gtest.h>

#include <algorithm>

#include "export_fixture.h"
#include "gts/common/error.h"
#include "gts/export/export.h"
#include "gts/io/atomic_file.h"
#include "gts/io/bop_format.h"
#include "gts/io/label_sidecar.h"
#include "gts/io/willow_format.h"

namespace gts {
namespace {

namespace fs = std::filesystem;

class ExportFolder : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    source_ = new std::shared_ptr<const Dataset>(test::generate(test::tinyOptions(), "tiny"));
  }
  static void TearDownTestSuite() { delete source_; }

  ExportReport run(const fs::path& out, ExportOptions o = {}) {
    AnnotationDocument doc(*source_);
    NullProgress quiet;
    return exportCorrected(doc, out, o, quiet);
  }
  // Every entry of `dir`, hidden ones included.
  static std::vector<std::string> entries(const fs::path& dir) {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(dir))
      out.push_back(e.path().filename().string());
    std::sort(out.begin(), out.end());
    return out;
  }

  static std::shared_ptr<const Dataset>* source_;
};

std::shared_ptr<const Dataset>* ExportFolder::source_ = nullptr;

TEST_F(ExportFolder, WritesEveryFolderIntoANewOrEmptyOne) {
  const fs::path parent = test::freshDir("export_new");
  const ExportReport r = run(parent / "a" / "b");
  EXPECT_EQ(entries(parent / "a" / "b"),
            (std::vector<std::string>{"bop", "changes.csv", "changes.md", "willow", "willow-20",
                                      "willow-vis"}));
  EXPECT_EQ(entries(parent / "a"), std::vector<std::string>{"b"}) << "no working folder left";
  EXPECT_EQ(r.views, 2);
  fs::create_directories(parent / "empty");
  EXPECT_NO_THROW(run(parent / "empty/"));
  EXPECT_TRUE(fs::exists(parent / "empty" / "willow" / LabelSidecar::kFileName));
  EXPECT_EQ(entries(parent), (std::vector<std::string>{"a", "empty"}));
}

TEST_F(ExportFolder, RefusesANonEmptyFolderAndNamesIt) {
  const fs::path out = test::freshDir("export_refuse") / "out";
  fs::create_directories(out);
  writeTextAtomically(out / "keep.txt", "mine");
  try {
    run(out);
    FAIL() << "a non-empty folder must be refused";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(out.string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("not empty"), std::string::npos) << e.what();
  }
  EXPECT_EQ(entries(out), std::vector<std::string>{"keep.txt"});
  EXPECT_EQ(entries(out.parent_path()), std::vector<std::string>{"out"});
}

// Files that appear in OUT while an export runs (another export, a user's copy) are not the
// previous content the user agreed to replace: without force they stay and the export fails.
TEST_F(ExportFolder, FilesAddedDuringTheExportAreKept) {
  const fs::path out = test::freshDir("export_filled_meanwhile") / "out";
  struct FillOnce : ProgressSink {
    fs::path out;
    bool done = false;
    void report(double, const std::string&) override {
      if (done) return;
      done = true;
      fs::create_directories(out);
      writeTextAtomically(out / "theirs.txt", "not the export's");
    }
    bool cancelled() const override { return false; }
  } progress;
  progress.out = out;
  AnnotationDocument doc(*source_);
  EXPECT_THROW(exportCorrected(doc, out, {}, progress), Error);
  EXPECT_TRUE(progress.done);
  EXPECT_EQ(entries(out), std::vector<std::string>{"theirs.txt"});
  EXPECT_EQ(entries(out.parent_path()), std::vector<std::string>{"out"}) << "no working folder";
}

TEST_F(ExportFolder, ForceReplacesThePreviousContent) {
  const fs::path out = test::freshDir("export_force") / "out";
  run(out);
  writeTextAtomically(out / "stale.txt", "from before");
  ExportOptions o;
  o.force = true;
  o.bop = false;
  run(out, o);
  EXPECT_EQ(entries(out), (std::vector<std::string>{"changes.csv", "changes.md", "willow",
                                                    "willow-20", "willow-vis"}));
  EXPECT_EQ(entries(out.parent_path()), std::vector<std::string>{"out"}) << "nothing left aside";
}

TEST_F(ExportFolder, CancelLeavesNoOutputFolder) {
  const fs::path parent = test::freshDir("export_cancel");
  test::CancelAt cancel("view 1/");
  AnnotationDocument doc(*source_);
  EXPECT_THROW(exportCorrected(doc, parent / "out", {}, cancel), Cancelled);
  EXPECT_TRUE(entries(parent).empty()) << "neither the output nor its working folder";
}

TEST_F(ExportFolder, CancelledForcedExportKeepsThePreviousOne) {
  const fs::path out = test::freshDir("export_cancel_force") / "out";
  ExportOptions willowOnly;
  willowOnly.bop = false;
  run(out, willowOnly);
  const test::Fingerprint before = test::fingerprint(out);
  test::CancelAt cancel("index files");
  AnnotationDocument doc(*source_);
  ExportOptions o;
  o.force = true;
  EXPECT_THROW(exportCorrected(doc, out, o, cancel), Cancelled);
  EXPECT_EQ(test::fingerprint(out), before);
  EXPECT_EQ(entries(out.parent_path()), std::vector<std::string>{"out"});
}

TEST_F(ExportFolder, RefusesAnOutputOverlappingTheSource) {
  const fs::path src = (*source_)->root();
  EXPECT_THROW(run(src / "export"), Error);
  EXPECT_FALSE(fs::exists(src / "export"));
  ExportOptions o;
  o.force = true;
  EXPECT_THROW(run(src.parent_path(), o), Error) << "forcing would delete the source";
  EXPECT_TRUE(fs::exists(src / LabelSidecar::kFileName));
}

TEST_F(ExportFolder, NoRecomputeKeepsTheDocumentsFractionsAndLabels) {
  const fs::path out = test::freshDir("export_norecompute") / "out";
  ExportOptions o;
  o.recomputeVisibility = false;
  const ExportReport r = run(out, o);
  EXPECT_EQ(r.computedInstances, 0);
  EXPECT_EQ(r.summary.total.labelsChanged(), 0);
  const auto d = openDataset(out / ExportLayout::kWillow);
  const Dataset& src = **source_;
  for (std::size_t s = 0; s < src.scenes().size(); ++s)
    for (std::size_t v = 0; v < src.scenes()[s].views.size(); ++v) {
      const auto a = src.instances(s, v), b = d->instances(s, v);
      ASSERT_EQ(a.size(), b.size());
      for (std::size_t i = 0; i < a.size(); ++i) {
        EXPECT_EQ(a[i].label, b[i].label);
        EXPECT_EQ(a[i].provenance, b[i].provenance);
        EXPECT_NEAR(*a[i].visibleFraction, *b[i].visibleFraction, 1e-12);
      }
    }
}

// The note of a change is that of the edit in force: a pose typed in, then dragged, and the drag
// undone, is the typed pose, and says so (the undone drag's note was kept before).
TEST_F(ExportFolder, AChangesNoteIsThatOfTheEditInForceNotOfAnUndoneOne) {
  AnnotationDocument doc(*source_);
  History history(doc);
  const InstanceKey key = doc.keys(0, 0).at(0);
  Eigen::Isometry3d typed = doc.instance(key)->pose;
  typed.translation().x() += 0.02;
  Eigen::Isometry3d dragged = typed;
  dragged.translation().y() += 0.01;
  ASSERT_TRUE(
      history.execute(std::make_unique<SetPoseCommand>(key, typed, "typed", PoseScope::View)));
  ASSERT_TRUE(
      history.execute(std::make_unique<SetPoseCommand>(key, dragged, "dragged", PoseScope::View)));
  ASSERT_TRUE(history.canUndo());
  history.undo();
  ExportOptions o;
  o.recomputeVisibility = false;
  NullProgress quiet;
  const ExportReport r =
      exportCorrected(doc, test::freshDir("export_undone_note") / "out", o, quiet);
  const auto pose = std::find_if(r.summary.changes.begin(), r.summary.changes.end(),
                                 [&](const InstanceChange& c) {
                                   return c.kind == ChangeKind::Pose && c.sceneId == key.sceneId &&
                                          c.viewId == key.viewId && c.objectId == key.objectId;
                                 });
  ASSERT_NE(pose, r.summary.changes.end());
  EXPECT_EQ(pose->note, "typed");
  EXPECT_NE(pose->newValue.find("moved 20.0 mm"), std::string::npos) << pose->newValue;
  // Redone, the drag is in force again.
  ASSERT_TRUE(history.canRedo());
  history.redo();
  const ExportReport again =
      exportCorrected(doc, test::freshDir("export_redone_note") / "out", o, quiet);
  const auto redone =
      std::find_if(again.summary.changes.begin(), again.summary.changes.end(),
                   [](const InstanceChange& c) { return c.kind == ChangeKind::Pose; });
  ASSERT_NE(redone, again.summary.changes.end());
  EXPECT_EQ(redone->note, "dragged");
}

TEST_F(ExportFolder, ManualFractionGivenByTheUserIsKept) {
  AnnotationDocument doc(*source_);
  const InstanceKey key = doc.keys(0, 0).at(0);
  SetLabelCommand(key, VisibilityLabel::Partial, Provenance::Manual, 0.42).apply(doc);
  const fs::path out = test::freshDir("export_manual") / "out";
  NullProgress quiet;
  ExportOptions o;
  o.bop = false;
  exportCorrected(doc, out, o, quiet);
  const auto d = openDataset(out / ExportLayout::kWillow);
  bool found = false;
  for (const GtInstance& g : d->instances(0, 0))
    if (g.objectId == key.objectId && g.instanceIndex == key.instanceIndex) {
      found = true;
      EXPECT_EQ(g.label, VisibilityLabel::Partial);
      EXPECT_EQ(g.provenance, Provenance::Manual);
      EXPECT_NEAR(*g.visibleFraction, 0.42, 1e-12);
    }
  EXPECT_TRUE(found);
}

TEST_F(ExportFolder, OnlyTheTuwWriterWritesGroundTruthAlone) {
  WriterOptions gtOnly;
  gtOnly.groundTruthOnly = true;
  const fs::path dir = test::freshDir("export_gt_only");
  EXPECT_THROW(makeBopWriter(dir / "bop", gtOnly), Error);
  EXPECT_FALSE(fs::exists(dir / "bop"));
  auto willow = makeWillowWriter(dir / "willow", gtOnly);
  const View full = *(*source_)->view(0, 0);
  View annotationsOnly;  // no cloud: the writer must not need one
  annotationsOnly.sceneId = full.sceneId;
  annotationsOnly.viewId = full.viewId;
  annotationsOnly.instances = full.instances;
  willow->writeView((*source_)->scenes()[0], annotationsOnly);
  willow->finish();
  EXPECT_FALSE(fs::exists(dir / "willow" / "test_set"));
  std::size_t files = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir / "willow" / "annotations"))
    files += e.is_regular_file();
  EXPECT_EQ(files, 2 * full.instances.size()) << "a pose and an occlusion file per instance";
}

TEST_F(ExportFolder, NothingToExportIsAnError) {
  ExportOptions o;
  o.willow = o.bop = false;
  const fs::path out = test::freshDir("export_nothing") / "out";
  EXPECT_THROW(run(out, o), Error);
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace gts
