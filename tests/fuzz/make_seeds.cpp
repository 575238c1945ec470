// Makes the seed corpora of the harnesses (tests/fuzz/corpus/<harness>/) from what the project's
// own writers produce for a tiny dataset, plus a few spellings other tools write. Run it after a
// format changes: `build/fuzz/tests/fuzz/make_seeds tests/fuzz/corpus`.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include "gts/annotate/commands.h"
#include "gts/annotate/document.h"
#include "gts/annotate/history.h"
#include "gts/annotate/project.h"
#include "gts/io/atomic_file.h"
#include "gts/io/bop_results.h"
#include "gts/io/mesh_io.h"
#include "gts/io/open_dataset.h"
#include "gts/io/pcd_io.h"
#include "tiny_dataset.h"

namespace fs = std::filesystem;
using namespace gts;

namespace {

void copyInto(const fs::path& corpus, const std::string& harness, const fs::path& file,
              const std::string& name, const std::string& prefix = "") {
  fs::create_directories(corpus / harness);
  writeTextAtomically(corpus / harness / name, prefix + readTextFile(file));
}

void text(const fs::path& corpus, const std::string& harness, const std::string& name,
          const std::string& content) {
  fs::create_directories(corpus / harness);
  writeTextAtomically(corpus / harness / name, content);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_seeds CORPUS_FOLDER\n");
    return 2;
  }
  const fs::path corpus = argv[1];
  const fs::path work = fs::temp_directory_path() / "gts_make_seeds";
  fs::remove_all(work);
  fuzz::writeTinyDataset(DatasetFormat::Willow, work / "willow");
  fuzz::writeTinyDataset(DatasetFormat::Bop, work / "bop");

  // PCD: a 4 x 3 organized cloud with a hole, in every encoding, an unorganized one, an index
  // PCD as the distributed TUW copies have, and the tiny dataset's view cloud.
  OrganizedCloud c;
  c.xyz.create(3, 4, CV_32FC3);
  c.color.create(3, 4, CV_8UC3);
  for (int r = 0; r < 3; ++r)
    for (int u = 0; u < 4; ++u) {
      c.xyz.at<cv::Vec3f>(r, u) = cv::Vec3f(0.01f * (u - 1.5f), 0.01f * (r - 1), 1.f);
      c.color.at<cv::Vec3b>(r, u) = cv::Vec3b(uchar(60 * u), uchar(80 * r), 200);
    }
  c.xyz.at<cv::Vec3f>(1, 2) = cv::Vec3f::all(std::numeric_limits<float>::quiet_NaN());
  const std::pair<PcdEncoding, const char*> encodings[] = {
      {PcdEncoding::Ascii, "ascii.pcd"},
      {PcdEncoding::Binary, "binary.pcd"},
      {PcdEncoding::BinaryCompressed, "compressed.pcd"}};
  for (const auto& [encoding, name] : encodings) {
    writePcd(work / name, c, encoding);
    copyInto(corpus, "pcd", work / name, name);
  }
  OrganizedCloud list;
  list.xyz = c.xyz.reshape(3, 12);
  writePcd(work / "points.pcd", list, PcdEncoding::Ascii);
  copyInto(corpus, "pcd", work / "points.pcd", "points.pcd");
  text(corpus, "pcd", "index.pcd",
       "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS idx\nSIZE 4\nTYPE I\n"
       "COUNT 1\nWIDTH 3\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 3\nDATA ascii\n5\n6\n9\n");
  copyInto(corpus, "pcd", work / "willow/test_set/T_01_tiny/cloud_0000000000.pcd", "view.pcd");

  // Meshes: binary PLY and OBJ as written here, an ASCII PLY in BOP's spelling (texture).
  const Mesh box = fuzz::tinyBox();
  writePly(work / "box.ply", box);
  copyInto(corpus, "ply", work / "box.ply", "binary_le.ply");
  text(corpus, "ply", "ascii_bop.ply",
       "ply\nformat ascii 1.0\ncomment TextureFile tex.png\nelement vertex 3\nproperty float x\n"
       "property float y\nproperty float z\nproperty float nx\nproperty float ny\n"
       "property float nz\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n"
       "property float texture_u\nproperty float texture_v\nelement face 1\n"
       "property list uchar int vertex_indices\nend_header\n0 0 0 0 0 1 255 0 0 0 0\n"
       "10 0 0 0 0 1 0 255 0 1 0\n0 10 0 0 0 1 0 0 255 0 1\n3 0 1 2\n");
  writeObj(work / "box.obj", box);
  copyInto(corpus, "obj", work / "box.obj", "box.obj");
  text(corpus, "obj", "polygons.obj",
       "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0 0.5 0.5 0.5\nvt 0 0\nvt 1 0\nvt 1 1\nvn 0 0 1\n"
       "f 1/1/1 2/2/1 3/3/1 4//1\nf -1 -2 -3\n");

  // TUW text files.
  const fs::path ann = work / "willow/annotations/T_01_tiny";
  for (const auto& e : fs::directory_iterator(ann)) {
    const std::string n = e.path().filename().string();
    copyInto(corpus, "willow_text", e.path(),
             n.find("occlusion") == std::string::npos ? "pose.txt" : "occlusion.txt");
  }
  copyInto(corpus, "willow_text", work / "willow/test_set/T_01_tiny/pose_0000000000.txt",
           "pose17.txt", "42\n");
  text(corpus, "willow_text", "indices.txt", "5\n6\n7\n100\n");

  // BOP: each JSON file behind the byte that selects it; images.
  const fs::path scene = work / "bop/test/000001";
  const std::pair<const char*, fs::path> json[] = {{"\x00", scene / "scene_camera.json"},
                                                   {"\x01", scene / "scene_gt.json"},
                                                   {"\x02", scene / "scene_gt_info.json"},
                                                   {"\x03", work / "bop/models/models_info.json"},
                                                   {"\x04", work / "bop/camera.json"}};
  for (const auto& [selector, file] : json)
    copyInto(corpus, "bop_json", file, file.filename().string(), std::string(selector, 1));
  copyInto(corpus, "png", scene / "depth/000000.png", "depth.png");
  cv::Mat mask = cv::Mat::zeros(12, 16, CV_8U);
  mask(cv::Rect(3, 2, 6, 5)).setTo(255);
  cv::imwrite((work / "mask.png").string(), mask);
  copyInto(corpus, "png", work / "mask.png", "mask.png");
  copyInto(corpus, "png", scene / "rgb/000000.png", "rgb.png");

  // Results, a project with corrections, the sidecar.
  HypothesisSet hyps;
  Hypothesis h;
  h.sceneId = 1;
  h.viewId = 0;
  h.objectId = 2;
  h.pose.translation() = Eigen::Vector3d(0.05, 0, 0.8);
  h.score = 0.75;
  h.time = 0.5;
  hyps.add(h);
  writeBopResults(work / "results.csv", hyps);
  copyInto(corpus, "results_csv", work / "results.csv", "results.csv");
  auto dataset = std::shared_ptr<const Dataset>(openDataset(work / "willow"));
  AnnotationDocument doc(dataset);
  History history(doc);
  const InstanceKey key = doc.keys(0, 0).at(0);
  history.execute(std::make_unique<SetLabelCommand>(key, VisibilityLabel::FullyOccluded,
                                                    Provenance::Manual, std::nullopt, "why"));
  Project project;
  project.dataset = work / "willow";
  project.resultFiles = {work / "results.csv"};
  project.sceneIndex = project.viewIndex = 0;
  doc.storeIn(project);
  writeProject(work / "p.gtsproj", project);
  copyInto(corpus, "project", work / "p.gtsproj", "project.gtsproj");
  copyInto(corpus, "sidecar", work / "willow/gtstudio_dataset.json", "sidecar.json");
  fs::remove_all(work);
  std::printf("seed corpora written to %s\n", corpus.c_str());
  return 0;
}
