// Corrections in the project file: every edit survives save and reopen, version-1 projects still
// open, and malformed corrections are reported with the file and the entry.
#include <gtest/gtest.h>

#include <fstream>

#include "gts/annotate/history.h"
#include "gts/annotate/project.h"
#include "gts/common/error.h"
#include "memory_dataset.h"
#include "test_support.h"

namespace fs = std::filesystem;

namespace gts {
namespace {

void expectSameLog(const ChangeLog& a, const ChangeLog& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    const ChangeEntry &x = a.entries()[i], &y = b.entries()[i];
    EXPECT_EQ(x.time, y.time);
    EXPECT_EQ(x.action, y.action);
    EXPECT_EQ(x.reason, y.reason);
    EXPECT_EQ(x.command, y.command);
    EXPECT_EQ(x.step, y.step);  // which entries are one action travels with the project
    EXPECT_EQ(x.change.sceneId, y.change.sceneId);
    EXPECT_EQ(x.change.viewId, y.change.viewId);
    EXPECT_EQ(x.change.objectId, y.change.objectId);
    EXPECT_EQ(x.change.index, y.change.index);
    EXPECT_EQ(x.change.field, y.change.field);
    EXPECT_EQ(x.change.oldValue, y.change.oldValue);
    EXPECT_EQ(x.change.newValue, y.change.newValue);
  }
  EXPECT_EQ(a.toCsv(), b.toCsv());
}

TEST(ProjectCorrections, SavingAndReopeningRestoresEveryEdit) {
  const auto dataset = test::makeMemoryDataset();
  AnnotationDocument doc(dataset);
  History h(doc);
  h.execute(std::make_unique<SetLabelCommand>(InstanceKey{2, 0, 1, 0},
                                              VisibilityLabel::FullyOccluded, Provenance::Manual,
                                              0.0, "hidden by the mug"));
  h.execute(std::make_unique<SetPoseCommand>(
      InstanceKey{1, 10, 2, 0}, test::rigid(0.123456789, -0.2, 0.3, 0.011, -0.022, 0.733)));
  h.execute(std::make_unique<RemoveInstanceCommand>(InstanceKey{1, 12, 1, 0}));
  GtInstance added;
  added.objectId = 1;
  added.pose = test::rigid(0.1, 0.2, 0.3, 0.4, 0.5, 0.6);
  added.label = VisibilityLabel::Partial;
  added.visibleFraction = 0.5;
  h.execute(std::make_unique<AddInstanceCommand>(2, 1, added, "missed"));
  Hypothesis hyp;
  hyp.sceneId = 1;
  hyp.viewId = 11;
  hyp.objectId = 2;
  hyp.score = 0.1 + 0.2;  // not exactly representable in decimal: must still round-trip
  hyp.pose = test::rigid(0.7, 0.0, -0.1, 0.0, 0.1, 0.8);
  h.execute(std::make_unique<PromoteHypothesisCommand>(hyp, 3));
  h.execute(std::make_unique<RejectHypothesisCommand>(HypothesisKey{1, 10, 0, 1, 1.0 / 3.0}));
  h.execute(makeAutoLabelCommand(doc, {{{1, 10, 1, 0}, VisibilityLabel::Partial, 0.61},
                                       {{2, 0, 1, 0}, VisibilityLabel::Visible, 1.0}}));
  h.execute(std::make_unique<SetLabelCommand>(InstanceKey{1, 11, 1, 0}, VisibilityLabel::Ignore));
  h.undo();  // logged too, and the undone edit must not be saved

  const fs::path dir = test::freshDir("project_corrections");
  Project p;
  p.dataset = dir / "data";
  doc.storeIn(p);
  writeProject(dir / "edits.gtsproj", p);
  const Project q = readProject(dir / "edits.gtsproj");
  const AnnotationDocument back = AnnotationDocument::fromProject(dataset, q);

  for (std::size_t s = 0; s < dataset->scenes().size(); ++s)
    for (std::size_t v = 0; v < dataset->scenes()[s].views.size(); ++v) {
      const std::string what = "scene " + std::to_string(s) + " view " + std::to_string(v);
      test::expectSameInstances(back.instances(s, v), doc.instances(s, v), what);
      EXPECT_EQ(back.keys(s, v), doc.keys(s, v)) << what;
      for (const InstanceKey& k : doc.keys(s, v)) {
        EXPECT_EQ(back.isEdited(k), doc.isEdited(k));
        EXPECT_EQ(back.isAdded(k), doc.isAdded(k));
        // Poses are stored with round-trip precision: bit-identical, not just close.
        EXPECT_EQ(back.instance(k)->pose.matrix(), doc.instance(k)->pose.matrix());
      }
    }
  EXPECT_TRUE(back.isRemoved({1, 12, 1, 0}));
  EXPECT_EQ(back.rejectedHypotheses(), doc.rejectedHypotheses());
  EXPECT_TRUE(back.isRejected({1, 10, 0, 1, 1.0 / 3.0}));
  EXPECT_TRUE(back.isPromoted(hypothesisKey(hyp, 3)));
  EXPECT_EQ(back.corrections().instances.size(), doc.corrections().instances.size());
  EXPECT_FALSE(back.isEdited({1, 11, 1, 0})) << "the undone label is gone";
  expectSameLog(back.changeLog(), doc.changeLog());
  EXPECT_EQ(back.instance({2, 0, 1, 0})->provenance, Provenance::Manual)
      << "the auto label did not overwrite the manual one";
  EXPECT_EQ(back.instance({1, 10, 1, 0})->provenance, Provenance::Auto);

  // The reopened document saves the same file again.
  Project r = q;
  back.storeIn(r);
  writeProject(dir / "again.gtsproj", r);
  std::ifstream a(dir / "edits.gtsproj"), b(dir / "again.gtsproj");
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(a), {}),
            std::string(std::istreambuf_iterator<char>(b), {}));
}

TEST(ProjectCorrections, VersionOneProjectsStillOpen) {
  const fs::path dir = test::freshDir("project_v1");
  std::ofstream(dir / "old.gtsproj") << R"({"format": "gtstudio-project", "version": 1,
    "dataset": "data/willow", "results": ["det.csv"], "score_threshold": 0.5,
    "view": {"scene_index": 1, "view_index": 2}})";
  const Project p = readProject(dir / "old.gtsproj");
  EXPECT_EQ(p.dataset, dir / "data" / "willow");
  EXPECT_EQ(p.resultFiles.size(), 1u);
  EXPECT_EQ(p.viewIndex, 2);
  EXPECT_TRUE(p.corrections.empty());
  const AnnotationDocument doc = AnnotationDocument::fromProject(test::makeMemoryDataset(), p);
  EXPECT_TRUE(doc.corrections().empty());

  // Saved again, it becomes a version-2 project.
  writeProject(dir / "old.gtsproj", p);
  std::ifstream in(dir / "old.gtsproj");
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  EXPECT_NE(text.find("\"version\": 2"), std::string::npos) << text;
  EXPECT_NE(text.find("\"corrections\""), std::string::npos) << text;
}

TEST(ProjectCorrections, BadCorrectionsGiveErrorsNamingFileAndEntry) {
  const fs::path dir = test::freshDir("project_bad_corrections");
  const std::string head = R"({"format": "gtstudio-project", "version": 2, "dataset": "d", )";
  const std::string pose = "[1,0,0,0, 0,1,0,0, 0,0,1,0.5, 0,0,0,1]";
  int n = 0;
  auto expectError = [&](const std::string& corrections, const std::string& problem) {
    const std::string name = "bad" + std::to_string(++n) + ".gtsproj";
    std::ofstream(dir / name) << head << R"("corrections": )" << corrections << "}";
    try {
      readProject(dir / name);
      ADD_FAILURE() << name << ": no error for " << corrections;
    } catch (const Error& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(name), std::string::npos) << what;
      EXPECT_EQ(e.file(), dir / name);
      EXPECT_NE(what.find("invalid corrections"), std::string::npos) << what;
      EXPECT_NE(what.find(problem), std::string::npos) << what;
    }
  };
  const std::string key = R"("scene": 1, "view": 10, "obj": 2, "k": 0)";
  expectError("[]", "must be an object");
  expectError(R"({"instances": 5})", "\"instances\" must be a list");
  expectError(R"({"instances": [{"scene": 1, "view": 10, "obj": 2}]})", "instances[0]");
  expectError(R"({"instances": [{)" + key + R"(, "pose": [1, 2, 3]}]})", "16 numbers");
  expectError(R"({"instances": [{)" + key + R"(, "pose": [2,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1]}]})",
              "not a rigid transform");
  expectError(R"({"instances": [{)" + key + R"(, "label": "sort of", "provenance": "manual"}]})",
              "unknown visibility label 'sort of'");
  expectError(R"({"instances": [{)" + key + R"(, "label": "visible", "provenance": "robot"}]})",
              "unknown provenance");
  expectError(R"({"instances": [{)" + key + R"(, "visible_fraction": 1.5}]})", "[0, 1]");
  expectError(R"({"instances": [{)" + key + "}, {" + key + "}]}", "listed twice");
  expectError(R"({"instances": [{)" + key + R"(, "added": {"pose": )" + pose +
                  R"(, "label": "visible"}}]})",
              "instances[0]");
  expectError(R"({"rejected_hypotheses": [{"scene": 1, "view": 2, "index": 0, "obj": 1}]})",
              "rejected_hypotheses[0]");
  expectError(R"({"change_log": [{"time": "now", "action": 3}]})", "change_log[0]");

  // The same entries, well-formed, read.
  std::ofstream(dir / "good.gtsproj")
      << head << R"("corrections": {"instances": [{)" << key << R"(, "pose": )" << pose
      << R"(, "label": "partial", "provenance": "manual", "removed": false}]}})";
  const Project p = readProject(dir / "good.gtsproj");
  ASSERT_EQ(p.corrections.instances.size(), 1u);
  const InstanceEdit& e = p.corrections.instances.begin()->second;
  EXPECT_EQ(e.pose->translation().z(), 0.5);
  EXPECT_EQ(e.label->label, VisibilityLabel::Partial);
}

}  // namespace
}  // namespace gts
