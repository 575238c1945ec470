#pragma once
// The per-format halves of mesh_io.h, and what they share. Internal to core/io.
#include <filesystem>
#include <opencv2/core/mat.hpp>
#include <string>

#include "gts/dataset/mesh.h"

namespace gts::detail {

Mesh readPly(const std::filesystem::path& file, double scale);
Mesh readObj(const std::filesystem::path& file, double scale);

// Loads a texture named in `mesh` (relative to its folder); throws gts::Error naming both files.
cv::Mat readTexture(const std::filesystem::path& mesh, const std::string& name);
// Writes `texture` as PNG atomically (cv::imwrite picks the codec from the extension, which a
// temporary name lacks, so the image is encoded in memory first).
void writePng(const std::filesystem::path& file, const cv::Mat& texture);
// Checks that the per-vertex arrays and triangle indices of `mesh` are consistent before it is
// written; throws gts::Error naming `file`.
void checkMeshForWriting(const std::filesystem::path& file, const Mesh& mesh);

}  // namespace gts::detail
