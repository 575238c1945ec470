// Conversion between dataset layouts: the source is read part by part (through the dataset's
// lazy caches) and handed to a streaming writer, so memory stays bounded by a few views.
#include "gts/io/convert.h"

#include <opencv2/core.hpp>

#include "gts/common/error.h"
#include "gts/io/pcd_io.h"
#include "gts/io/staged_folder.h"
#include "gts/io/training_view.h"

namespace fs = std::filesystem;

namespace gts {
namespace {

bool isInside(const fs::path& inner, const fs::path& outer) {
  auto o = outer.begin(), i = inner.begin();
  for (; o != outer.end() && !o->empty(); ++o, ++i)
    if (i == inner.end() || *i != *o) return false;
  return true;
}

// The vertices of a mesh without triangles, which is how point-only models travel in PLY.
OrganizedCloud verticesAsCloud(const Mesh& mesh) {
  OrganizedCloud c;
  c.xyz.create(int(mesh.vertices.size()), 1, CV_32FC3);
  c.color = cv::Mat::zeros(c.xyz.size(), CV_8UC3);
  for (int i = 0; i < c.xyz.rows; ++i) {
    const Eigen::Vector3f& v = mesh.vertices[i];
    c.xyz.at<cv::Vec3f>(i) = {v.x(), v.y(), v.z()};
    if (mesh.colors.size() == mesh.vertices.size()) {
      const Eigen::Vector3f& rgb = mesh.colors[i];
      c.color.at<cv::Vec3b>(i) = cv::Vec3b(cv::saturate_cast<uchar>(rgb.z() * 255),
                                           cv::saturate_cast<uchar>(rgb.y() * 255),
                                           cv::saturate_cast<uchar>(rgb.x() * 255));
    }
  }
  return c;
}

}  // namespace

// A forced run replaces its output folder, so the two folders must be disjoint: writing into the
// source would corrupt it, and a source inside the output would be deleted.
void refuseOverlap(const fs::path& sourceRoot, const fs::path& out) {
  const fs::path src = fs::weakly_canonical(fs::absolute(sourceRoot)).lexically_normal();
  const fs::path dst = fs::weakly_canonical(fs::absolute(out)).lexically_normal();
  if (isInside(dst, src))
    throw Error(out, "is the source dataset folder or inside it (" + src.string() +
                         "); choose an output folder outside the source");
  if (isInside(src, dst))
    throw Error(out, "contains the source dataset (" + src.string() +
                         "); choose an output folder outside the source");
}

std::size_t modelPartCount(const Dataset& source) {
  std::size_t n = 0;
  for (const auto& m : source.models())
    n += 1 + m.trainingViews.size();
  return n;
}

void writeModels(const Dataset& source, DatasetWriter& writer,
                 const std::function<void(const std::string&)>& step) {
  for (const ObjectModel& model : source.models()) {
    step("model " + model.name);
    const Mesh mesh = model.meshFile.empty() ? Mesh() : *source.mesh(model.id);
    OrganizedCloud cloud;
    if (!model.cloudFile.empty())
      cloud = readPcdPoints(model.cloudFile);
    else if (mesh.triangles.empty() && !mesh.vertices.empty())
      cloud = verticesAsCloud(mesh);
    writer.writeModel(model, mesh, cloud.xyz, cloud.color);
    for (std::size_t i = 0; i < model.trainingViews.size(); ++i) {
      step("training view " + std::to_string(i + 1) + "/" +
           std::to_string(model.trainingViews.size()) + " of " + model.name);
      writer.writeTrainingView(model, int(i), readTrainingView(model.trainingViews[i]));
    }
  }
}

std::vector<std::string> convertDataset(const Dataset& source, DatasetFormat format,
                                        const fs::path& out, const WriterOptions& options,
                                        ProgressSink& progress) {
  refuseOverlap(source.root(), out);
  StagedFolder staged(out, options.force, "convert");
  WriterOptions inside = options;
  inside.force = false;  // the working folder is new and empty
  std::unique_ptr<DatasetWriter> writer = makeDatasetWriter(format, staged.path(), inside);

  // + the index files at the end
  const std::size_t steps = source.viewCount() + modelPartCount(source) + 1;
  std::size_t done = 0;
  auto step = [&](const std::string& stage) {
    progress.throwIfCancelled();
    progress.report(double(done++) / double(steps), stage);
  };

  writeModels(source, *writer, step);

  const auto& scenes = source.scenes();
  for (std::size_t s = 0; s < scenes.size(); ++s) {
    for (std::size_t v = 0; v < scenes[s].views.size(); ++v) {
      step("view " + std::to_string(v + 1) + "/" + std::to_string(scenes[s].views.size()) +
           " of scene " + scenes[s].name);
      const std::shared_ptr<const View> view = source.view(s, v);
      writer->writeView(scenes[s], *view);
    }
  }
  if (source.gravity) writer->setGravity(*source.gravity);
  for (const ImposterPlacement& imposter : source.imposters)
    writer->addImposter(imposter);
  step("writing index files");
  writer->finish();
  progress.throwIfCancelled();
  staged.commit();
  progress.report(1.0, "done");
  return staged.notes();
}

}  // namespace gts
