// The names of the dataset formats and the writer factory: each layout's writer lives with its
// reader (willow_*.cpp, bop_*.cpp); this file only picks one.
#include "gts/io/dataset_writer.h"

#include <algorithm>
#include <cctype>

#include "gts/common/error.h"
#include "gts/io/bop_format.h"
#include "gts/io/willow_format.h"

namespace gts {

const char* toString(DatasetFormat f) {
  switch (f) {
    case DatasetFormat::Willow:
      return "willow";
    case DatasetFormat::Bop:
      return "bop";
    case DatasetFormat::PcdFolder:
      return "pcd";
  }
  return "willow";
}

DatasetFormat datasetFormatFromString(const std::string& s) {
  std::string l = s;
  std::transform(l.begin(), l.end(), l.begin(), [](unsigned char c) { return std::tolower(c); });
  if (l == "willow" || l == "tuw" || l == "challenge") return DatasetFormat::Willow;
  if (l == "bop") return DatasetFormat::Bop;
  if (l == "pcd" || l == "pcd-folder" || l == "pcd_folder") return DatasetFormat::PcdFolder;
  throw Error("unknown dataset format '" + s + "' (expected willow, tuw, bop or pcd)");
}

std::unique_ptr<DatasetWriter> makeDatasetWriter(DatasetFormat format,
                                                 const std::filesystem::path& root,
                                                 const WriterOptions& options) {
  switch (format) {
    case DatasetFormat::Willow:
      return makeWillowWriter(root, options);
    case DatasetFormat::Bop:
      return makeBopWriter(root, options);
    case DatasetFormat::PcdFolder:
      break;
  }
  // A PCD folder holds no models and no ground truth, so it cannot carry a dataset.
  throw Error(root,
              "cannot write the PCD-folder layout: it has no place for models or ground "
              "truth (write willow or bop instead)");
}

}  // namespace gts
