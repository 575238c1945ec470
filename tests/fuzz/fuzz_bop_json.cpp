// The JSON files of a BOP dataset (scene_camera.json, scene_gt.json, scene_gt_info.json,
// models_info.json, camera.json): the first input byte picks the file of a tiny complete dataset
// that the rest replaces; the dataset is then opened and every view's ground truth and images
// read, as the GUI and `info` do.
#include <array>
#include <filesystem>
#include <string>

#include "fuzz_support.h"
#include "gts/io/atomic_file.h"
#include "gts/io/open_dataset.h"
#include "tiny_dataset.h"

namespace {

namespace fs = std::filesystem;

struct Template {
  fs::path root;
  std::array<fs::path, 5> files;
  std::array<std::string, 5> original;
  Template() {
    root = gts::fuzz::scratchDir() / "bop";
    fs::remove_all(root);
    gts::fuzz::writeTinyDataset(gts::DatasetFormat::Bop, root);
    const fs::path scene = root / "test" / "000001";
    files = {scene / "scene_camera.json", scene / "scene_gt.json", scene / "scene_gt_info.json",
             root / "models" / "models_info.json", root / "camera.json"};
    for (std::size_t i = 0; i < files.size(); ++i)
      original[i] = gts::readTextFile(files[i]);
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const Template t;
  if (size == 0) return 0;
  const std::size_t which = data[0] % t.files.size();
  {
    std::ofstream out(t.files[which], std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data + 1), std::streamsize(size - 1));
  }
  gts::fuzz::refusedOnlyWithError([&] {
    const auto dataset = gts::openBopDataset(t.root);
    for (std::size_t s = 0; s < dataset->scenes().size(); ++s)
      for (std::size_t v = 0; v < dataset->scenes()[s].views.size(); ++v) {
        gts::fuzz::refusedOnlyWithError([&] { dataset->instances(s, v); });
        gts::fuzz::refusedOnlyWithError([&] { dataset->view(s, v); });
      }
  });
  std::ofstream(t.files[which], std::ios::binary | std::ios::trunc) << t.original[which];
  return 0;
}
