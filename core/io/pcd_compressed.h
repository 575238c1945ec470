#pragma once
// A fast path for the commonest view file there is: a binary_compressed PCD of float x y z and an
// optional packed colour (every Kinect cloud PCL's grabbers write, and every Willow view).
#include <filesystem>
#include <optional>

#include "gts/io/pcd_io.h"
#include "pcd_header.h"

namespace gts::detail {

// Decodes such a file straight into the images a view uses. Empty when the file is of another
// kind (then PCL's reader is used). Throws gts::Error naming `file` when it is corrupt. The
// header and body sizes must have been checked (checkPcdBody).
std::optional<OrganizedCloud> readCompressedXyzRgb(const std::filesystem::path& file,
                                                   const PcdHeaderText& header);

}  // namespace gts::detail
