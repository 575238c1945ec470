#pragma once
// The TUW (Willow / Challenge) layout shared by its reader and writer: where things are, how
// they are named, and the text files of numbers that hold poses and occlusions.
#include <Eigen/Geometry>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace gts::detail {

// The three roots of a TUW dataset, in our spelling (models/, test_set/, annotations/) or the
// distributed one (willow_models/, willow_test_set/, willow_annotations/willow/, challenge_*).
// A root that is not there is empty. `notes` says which spelling was found.
struct WillowRoots {
  std::filesystem::path models, testSet, annotations;
  std::vector<std::string> notes;
};
WillowRoots findWillowRoots(const std::filesystem::path& root);

// "object_07", "T_01_<name>", "cloud_0000000042" (10 digits), "cloud_0003" (4 digits).
std::string objectFolderName(int objectId);
std::string sceneFolderName(int sceneId, const std::string& name);
std::string testCloudStem(int viewId);
std::string trainingStem(int index);  // "0003"

// The number after `prefix` in `name` ("object_07" -> 7 for prefix "object_"); nullopt when
// `name` does not start with prefix + digits, or something follows them (allowRest: anything
// may follow after a '_', as in "T_01_willow_dataset").
std::optional<int> numberAfter(const std::string& name, const std::string& prefix,
                               bool allowRest = false);

// All numbers of a text file (whitespace or comma separated). Throws gts::Error naming the file
// when it is missing, holds a word that is not a number, or a NaN / infinity.
std::vector<double> readNumbers(const std::filesystem::path& file);
// A row-major 4x4 rigid transform of `file`. `leadingExtra` allows (and skips) one extra number in
// front, as the distributed training-view poses have; *hadExtra tells whether there was one.
// Throws gts::Error naming the file for a wrong count or a matrix that is not rigid.
Eigen::Isometry3d readPoseFile(const std::filesystem::path& file, bool leadingExtra = false,
                               bool* hadExtra = nullptr);
// Four lines of four numbers, precise enough to read back to the last bit.
std::string poseText(const Eigen::Isometry3d& pose);

}  // namespace gts::detail
