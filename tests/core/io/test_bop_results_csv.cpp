// BOP results CSV: round trip to 1e-6 m / 1e-9 in R, the tolerated variations, and one gts::Error
// naming file and line for each kind of bad input.
#include <gtest/gtest.h>

#include <fstream>
#include <random>

#include "gts/common/error.h"
#include "gts/io/bop_results.h"
#include "test_support.h"

namespace gts {
namespace {

namespace fs = std::filesystem;

void writeFile(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

std::string readFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

const char* kHeader = "scene_id,im_id,obj_id,score,R,t,time\n";
const char* kIdentity = "1 0 0 0 1 0 0 0 1";

HypothesisSet randomSet(int count) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  HypothesisSet set;
  for (int i = 0; i < count; ++i) {
    Hypothesis h;
    h.sceneId = i % 3;
    h.viewId = 100 + i % 5;
    h.objectId = 1 + i % 7;
    h.score = 0.5 + 0.5 * u(rng);
    const Eigen::Quaterniond q = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized();
    h.pose.linear() = q.toRotationMatrix();
    // Sub-micrometre digits, so the round trip really has to keep 1e-6 m.
    h.pose.translation() =
        Eigen::Vector3d(u(rng), u(rng), 1.5 + u(rng)) + 1e-7 * Eigen::Vector3d(1, 2, 3);
    // BOP's time is per image; one image has none (-1).
    if (i % 5 != 0) h.time = 0.1 * (i % 5) + 1e-3;
    set.add(h);
  }
  return set;
}

TEST(BopResults, RoundTripKeepsPosesScoresAndTimes) {
  const fs::path file = test::freshDir("bop_results") / "method_willow-test.csv";
  const HypothesisSet written = randomSet(40);
  writeBopResults(file, written);
  EXPECT_EQ(readFile(file).rfind(kHeader, 0), 0u) << "the file starts with the BOP header";

  const BopResults read = readBopResults(file);
  EXPECT_TRUE(read.notes.empty());
  ASSERT_EQ(read.hypotheses.size(), written.size());
  for (const auto& [key, hyps] : written.byView()) {
    const auto& back = read.hypotheses.forView(key.first, key.second);
    ASSERT_EQ(back.size(), hyps.size());
    for (std::size_t i = 0; i < hyps.size(); ++i) {
      EXPECT_EQ(back[i].objectId, hyps[i].objectId);
      EXPECT_EQ(back[i].score, hyps[i].score) << "scores are written with round-trip digits";
      EXPECT_LT((back[i].pose.translation() - hyps[i].pose.translation()).cwiseAbs().maxCoeff(),
                1e-6);
      EXPECT_LT((back[i].pose.linear() - hyps[i].pose.linear()).cwiseAbs().maxCoeff(), 1e-9);
      EXPECT_EQ(back[i].time.has_value(), hyps[i].time.has_value());
      if (hyps[i].time) {
        EXPECT_EQ(*back[i].time, *hyps[i].time);
      }
      EXPECT_TRUE(back[i].declared);
      EXPECT_EQ(back[i].source, HypothesisSource::Imported);
      EXPECT_EQ(back[i].origin, file.string());
    }
  }
}

TEST(BopResults, ConvertsMillimetresToMetres) {
  const fs::path file = test::freshDir("bop_results") / "r.csv";
  writeFile(file, std::string(kHeader) + "1,2,3,0.5,0 -1 0 1 0 0 0 0 1,100 -200 1500,0.25\n");
  const auto r = readBopResults(file);
  ASSERT_EQ(r.hypotheses.forView(1, 2).size(), 1u);
  const Hypothesis& h = r.hypotheses.forView(1, 2)[0];
  EXPECT_EQ(h.objectId, 3);
  EXPECT_NEAR((h.pose.translation() - Eigen::Vector3d(0.1, -0.2, 1.5)).norm(), 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(h.pose.linear()(0, 1), -1.0) << "R is row-major";
  EXPECT_DOUBLE_EQ(h.pose.linear()(1, 0), 1.0);
  EXPECT_DOUBLE_EQ(*h.time, 0.25);
}

TEST(BopResults, WritesOnlyDeclaredUnlessAsked) {
  const fs::path dir = test::freshDir("bop_results");
  HypothesisSet set = randomSet(10);
  set.declareByThreshold(0.5);
  std::size_t declared = 0;
  for (const auto& [key, hyps] : set.byView())
    for (const auto& h : hyps)
      declared += h.declared;
  ASSERT_GT(declared, 0u);
  ASSERT_LT(declared, set.size());
  writeBopResults(dir / "a.csv", set);
  EXPECT_EQ(readBopResults(dir / "a.csv").hypotheses.size(), declared);
  writeBopResults(dir / "b.csv", set, {/*declaredOnly=*/false});
  EXPECT_EQ(readBopResults(dir / "b.csv").hypotheses.size(), set.size());
}

TEST(BopResults, ThresholdDecidesDeclared) {
  const fs::path file = test::freshDir("bop_results") / "r.csv";
  writeFile(file, std::string(kHeader) + "1,1,1,0.2," + kIdentity + ",0 0 500,-1\n" + "1,1,2,0.6," +
                      kIdentity + ",0 0 500,-1\n");
  const auto all = readBopResults(file);
  EXPECT_TRUE(all.hypotheses.forView(1, 1)[0].declared);
  EXPECT_FALSE(all.hypotheses.forView(1, 1)[0].time.has_value()) << "-1 means unknown";
  const auto some = readBopResults(file, {0.5});
  EXPECT_FALSE(some.hypotheses.forView(1, 1)[0].declared);
  EXPECT_TRUE(some.hypotheses.forView(1, 1)[1].declared);
}

TEST(BopResults, ToleratesCrlfBomBlankLinesAndSpaces) {
  const fs::path file = test::freshDir("bop_results") / "r.csv";
  writeFile(file,
            "\xEF\xBB\xBF"
            "scene_id,im_id,obj_id,score,R,t,time\r\n\r\n"
            " 1 , 2 , 3 , 0.5 ,  1 0 0  0 1 0 0 0 1 , 10 20 30 , 1.5 \r\n"
            "\r\n   \r\n"
            "1,2,4,+0.25,1 0 0 0 1 0 0 0 1,1e2 0 0,1.5\r\n");
  const auto r = readBopResults(file);
  EXPECT_TRUE(r.notes.empty());
  ASSERT_EQ(r.hypotheses.forView(1, 2).size(), 2u);
  EXPECT_NEAR(r.hypotheses.forView(1, 2)[0].pose.translation().z(), 0.03, 1e-12);
  EXPECT_DOUBLE_EQ(r.hypotheses.forView(1, 2)[1].score, 0.25);
  EXPECT_NEAR(r.hypotheses.forView(1, 2)[1].pose.translation().x(), 0.1, 1e-12);
}

TEST(BopResults, AcceptsAMissingHeaderAndSaysSo) {
  const fs::path file = test::freshDir("bop_results") / "r.csv";
  writeFile(file, std::string("1,2,3,0.5,") + kIdentity + ",0 0 0,-1\n");
  const auto r = readBopResults(file);
  EXPECT_EQ(r.hypotheses.size(), 1u);
  ASSERT_EQ(r.notes.size(), 1u);
  EXPECT_NE(r.notes[0].find("header"), std::string::npos);
}

TEST(BopResults, NotesDifferentTimesWithinAnImage) {
  const fs::path file = test::freshDir("bop_results") / "r.csv";
  writeFile(file, std::string(kHeader) + "1,2,3,0.5," + kIdentity + ",0 0 0,1\n1,2,4,0.5," +
                      kIdentity + ",0 0 0,2\n");
  EXPECT_EQ(readBopResults(file).notes.size(), 1u);
}

TEST(BopResults, ReorthonormalisesSlightlyOffRotations) {
  const fs::path file = test::freshDir("bop_results") / "r.csv";
  // A 30 degree rotation about z written with 4 decimals: off by ~3e-5.
  writeFile(file,
            std::string(kHeader) + "1,1,1,1,0.8660 -0.5000 0 0.5000 0.8660 0 0 0 1,0 0 0,1\n");
  const auto r = readBopResults(file);
  const Eigen::Matrix3d R = r.hypotheses.forView(1, 1)[0].pose.linear();
  EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
  const Eigen::Matrix3d expected = Eigen::AngleAxisd(M_PI / 6, Eigen::Vector3d::UnitZ()).matrix();
  EXPECT_LT((R - expected).cwiseAbs().maxCoeff(), 1e-4);
}

TEST(BopResults, MissingFileNamesIt) {
  const fs::path file = test::freshDir("bop_results") / "absent.csv";
  try {
    readBopResults(file);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("absent.csv"), std::string::npos);
  }
}

struct BadCase {
  const char* name;
  std::string line;        // the bad data line, written as line 3 after header and a good line
  const char* mentioning;  // what the message must say
};

class BopResultsBadInput : public ::testing::TestWithParam<BadCase> {};

TEST_P(BopResultsBadInput, ThrowsNamingFileAndLine) {
  const BadCase& c = GetParam();
  const fs::path file = test::freshDir("bop_results") / (std::string(c.name) + ".csv");
  writeFile(file, std::string(kHeader) + "1,1,1,0.5," + kIdentity + ",0 0 500,1\n" + c.line + "\n");
  try {
    readBopResults(file);
    FAIL() << c.name << ": no error";
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_EQ(e.file(), file);
    EXPECT_NE(msg.find(file.string()), std::string::npos) << msg;
    EXPECT_NE(msg.find("line 3"), std::string::npos) << msg;
    EXPECT_NE(msg.find(c.mentioning), std::string::npos) << msg;
  }
}

const std::string kId(kIdentity);
INSTANTIATE_TEST_SUITE_P(
    Cases, BopResultsBadInput,
    ::testing::Values(
        BadCase{"too_few_columns", "1,1,1,0.5," + kId + ",0 0 500", "6 columns"},
        BadCase{"too_many_columns", "1,1,1,0.5," + kId + ",0 0 500,1,", "8 columns"},
        BadCase{"score_not_a_number", "1,1,1,high," + kId + ",0 0 500,1", "score 'high'"},
        BadCase{"score_nan", "1,1,1,nan," + kId + ",0 0 500,1", "score is NaN"},
        BadCase{"t_infinite", "1,1,1,0.5," + kId + ",0 inf 500,1", "infinite"},
        BadCase{"t_nan", "1,1,1,0.5," + kId + ",0 0 NaN,1", "t number 3 is NaN"},
        BadCase{"r_eight_numbers", "1,1,1,0.5,1 0 0 0 1 0 0 0,0 0 500,1", "R has 8 numbers"},
        BadCase{"r_ten_numbers", "1,1,1,0.5,1 0 0 0 1 0 0 0 1 0,0 0 500,1", "R has 10 numbers"},
        BadCase{"t_two_numbers", "1,1,1,0.5," + kId + ",0 500,1", "t has 2 numbers"},
        BadCase{"r_garbage", "1,1,1,0.5,1 0 0 0 x 0 0 0 1,0 0 500,1", "R number 5 'x'"},
        BadCase{"r_scaled", "1,1,1,0.5,1.01 0 0 0 1.01 0 0 0 1.01,0 0 500,1", "not a rotation"},
        BadCase{"r_reflection", "1,1,1,0.5,-1 0 0 0 1 0 0 0 1,0 0 500,1", "reflection"},
        BadCase{"obj_id_fraction", "1,1,1.5,0.5," + kId + ",0 0 500,1", "obj_id '1.5'"},
        BadCase{"scene_negative", "-2,1,1,0.5," + kId + ",0 0 500,1", "scene_id is negative"},
        BadCase{"time_text", "1,1,1,0.5," + kId + ",0 0 500,soon", "time 'soon'"},
        BadCase{"decimal_comma", "1,1,1,0.5," + kId + ",0 0 500,1,5", "8 columns"}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(BopResults, BadHeaderIsNamed) {
  const fs::path file = test::freshDir("bop_results") / "r.csv";
  writeFile(file, "\nscene,image,object,score,R,t,time\n");
  try {
    readBopResults(file);
    FAIL() << "no error";
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("line 2"), std::string::npos) << msg;
    EXPECT_NE(msg.find("header"), std::string::npos) << msg;
  }
}

TEST(BopResults, WriterRefusesNonFinitePosesAndLeavesTheFile) {
  const fs::path file = test::freshDir("bop_results") / "r.csv";
  writeFile(file, "old content");
  HypothesisSet set;
  Hypothesis h;
  h.pose.translation().x() = std::numeric_limits<double>::quiet_NaN();
  set.add(h);
  EXPECT_THROW(writeBopResults(file, set), Error);
  EXPECT_EQ(readFile(file), "old content");
  EXPECT_EQ(std::distance(fs::directory_iterator(file.parent_path()), fs::directory_iterator()), 1)
      << "no temporary file is left behind";
}

}  // namespace
}  // namespace gts
