#pragma once
// What a tabletop RGB-D dataset can plausibly hold. Every value that reaches the renderer (and
// through it Embree, which aborts on rays or bounds it cannot represent) passes these checks:
// the readers apply them where the numbers come from, so their errors name the file; Dataset and
// Renderer apply them again, so a reader that forgets cannot crash the program.
//
// Each function returns an empty string when the value is fine, else what is wrong, in words.
#include <Eigen/Geometry>
#include <string>

#include "gts/dataset/camera.h"
#include "gts/dataset/mesh.h"

namespace gts {

// Metres. No object, camera or point of an RGB-D scene is a kilometre from the camera; a value
// beyond this is corrupt data (a unit mix-up of mm and m is 1000x, which still passes for a
// tabletop scene of a few metres).
constexpr double kMaxPlausibleDistance = 1000.0;
// Pixels: the largest image side and focal length accepted.
constexpr int kMaxImageSide = 1 << 15;
constexpr double kMaxFocalLength = 1e6;

// A dataset's camera: image size, focal lengths, and a principal point near the image.
std::string problemWithIntrinsics(const CameraIntrinsics& k);
// A camera the renderer may cast rays of: the same, except that the principal point may lie far
// outside (the visibility code renders crops of a padded canvas), as long as every ray stays
// representable.
std::string problemWithRenderCamera(const CameraIntrinsics& k);
// A rigid transform: finite, a rotation (to the tolerance single-precision files allow), last row
// 0 0 0 1, translation within kMaxPlausibleDistance.
std::string problemWithPose(const Eigen::Isometry3d& pose);
// Finite vertices within kMaxPlausibleDistance of the origin, triangles indexing them.
std::string problemWithMesh(const Mesh& mesh);
// A direction: finite and not (near) zero.
std::string problemWithDirection(const Eigen::Vector3d& d);

}  // namespace gts
