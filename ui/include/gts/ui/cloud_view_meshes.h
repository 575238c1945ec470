#pragma once
// Internal to CloudView: VTK geometry of gts::Mesh, built once per mesh and shared by every
// actor (and every view) that shows it, plus the small line geometries the scene draws.
#include <vtkSmartPointer.h>
#include <Eigen/Geometry>
#include <array>
#include <memory>
#include <optional>
#include <unordered_map>

class vtkMatrix4x4;
class vtkPolyData;

namespace gts {
struct Mesh;
struct CameraIntrinsics;
namespace ui {

// How far (metres) the drawn surfaces lie outside the true ones. Cloud points sit on a
// correct model's surface and would z-fight with it; a fixed metric offset resolves that from
// every viewpoint and at every depth, where depth-buffer offsets (VTK's coincident-topology
// units) vary with the near plane by orders of magnitude. 4 mm is about twice a Kinect's axial
// noise at 1 m, so few points of a well-posed object poke through, and about 2 px at 1 m,
// too little to read as a bigger object.
constexpr double kMeshInflation = 0.004;

struct MeshGeometry {
  vtkSmartPointer<vtkPolyData> surface;  // triangles and normals, inflated by kMeshInflation
  vtkSmartPointer<vtkPolyData> outline;  // the 12 edges of the model-frame bounding box
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // bounding-box centre, model frame
  double radius = 0.05;                              // half the bounding-box diagonal
};

// Keyed by the Mesh's address; the weak_ptr tells a live entry from a stale one whose address
// a new mesh now reuses. Entries stay as long as their mesh is alive anywhere (the loader's
// model cache keeps meshes across views), so walking views does not rebuild VTK geometry, and
// the VTK arrays stay the same objects, so the render window's buffer cache keeps their GPU
// copies too.
class MeshCache {
 public:
  const MeshGeometry& get(const std::shared_ptr<const Mesh>& mesh);
  // Drops the entries whose mesh has been freed.
  void prune();
  int size() const { return int(entries_.size()); }

 private:
  struct Entry {
    std::weak_ptr<const Mesh> mesh;
    MeshGeometry geometry;
  };
  std::unordered_map<const Mesh*, Entry> entries_;
};

// Vertices are moved `inflate` metres along their normals (given, or area-weighted ones).
MeshGeometry buildMeshGeometry(const Mesh& mesh, double inflate);
vtkSmartPointer<vtkPolyData> boxOutline(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi);
// Unit x, y, z axes from the origin as three lines with red, green, blue cell colours.
vtkSmartPointer<vtkPolyData> axesGeometry();
vtkSmartPointer<vtkMatrix4x4> toVtkMatrix(const Eigen::Isometry3d& pose);

// The camera's frustum up to `depth` metres: edges from the optical centre to the image
// corners, the image rectangle, and a small triangle over its top edge that marks "up".
vtkSmartPointer<vtkPolyData> frustumGeometry(const CameraIntrinsics& camera, double depth);

// Corners of a rectangle on the plane (n.x + d = 0) covering its inliers among the n points of
// xyz (3 floats each), pushed `drop` metres below the plane so the points lying on it stay in
// front. Falls back to a 1 m square around where the optical axis meets the plane.
std::array<Eigen::Vector3d, 4> tableQuad(const Eigen::Vector4d& plane, const float* xyz, int n,
                                         double drop);
vtkSmartPointer<vtkPolyData> quadGeometry(const std::array<Eigen::Vector3d, 4>& corners);

}  // namespace ui
}  // namespace gts
