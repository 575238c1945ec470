#pragma once
// Opening a dataset folder: detects the layout and picks the reader.
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "gts/dataset/dataset.h"
#include "gts/io/dataset_writer.h"

namespace gts {

// The layout of `root`, or nullopt. `why` (when given) receives what was looked for.
std::optional<DatasetFormat> detectDatasetFormat(const std::filesystem::path& root,
                                                 std::string* why = nullptr);
// Opens `root` with the right reader; throws gts::Error listing the layouts looked for when none
// matches.
std::unique_ptr<Dataset> openDataset(const std::filesystem::path& root);

std::unique_ptr<Dataset> openWillowDataset(const std::filesystem::path& root);
std::unique_ptr<Dataset> openBopDataset(const std::filesystem::path& root);
std::unique_ptr<Dataset> openPcdFolder(const std::filesystem::path& root);

// A dataset without models of its own (a folder of PCD clouds) with the meshes of
// `modelsFolder` as its objects, so that instances can be added, posed and exported: every
// .ply / .obj file there, in name order, is object 1, 2, ... named after the file. Throws
// gts::Error naming the folder or the file when `root` has models of its own, the folder holds no
// mesh, or a mesh cannot be read.
std::unique_ptr<Dataset> openDatasetWithModels(const std::filesystem::path& root,
                                               const std::filesystem::path& modelsFolder);

}  // namespace gts
