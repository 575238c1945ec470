#pragma once
// Finding things in a BOP dataset folder (private to core/io): the split that holds the scenes,
// the scene folders, the objects, and the image files of a scene.
#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "gts/dataset/types.h"

namespace gts::bop {

// Sub-folders of `folder` named by a number (BOP scene folders), sorted by that number.
std::vector<std::pair<int, std::filesystem::path>> sceneFolders(
    const std::filesystem::path& folder);
// The split folder holding the scenes: the first test*, else val*, else the root itself, else
// train* (by name), that has numbered scene folders; empty when there is none. The choice, and
// the splits left unread, are added to `notes`.
std::filesystem::path findSplit(const std::filesystem::path& root, std::vector<std::string>& notes);
// The objects of models/: from models_info.json (diameter mm -> m, optional "name"), else from
// the obj_NNNNNN.ply files present. Throws gts::Error for a bad models_info.json.
std::vector<ObjectModel> readModels(const std::filesystem::path& root,
                                    std::vector<std::string>& notes);
// The images in `folder` by stem ("000003" -> .../000003.jpg), from one listing.
std::map<std::string, std::filesystem::path> imagesIn(const std::filesystem::path& folder);

}  // namespace gts::bop
