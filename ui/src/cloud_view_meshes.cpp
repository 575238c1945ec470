#include "gts/ui/cloud_view_meshes.h"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkFloatArray.h>
#include <vtkMatrix4x4.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkTypeInt32Array.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <cstring>
#include <vector>

#include "gts/dataset/camera.h"
#include "gts/dataset/mesh.h"

namespace gts::ui {
namespace {

vtkSmartPointer<vtkPolyData> lineGeometry(const std::vector<Eigen::Vector3d>& points,
                                          const std::vector<std::array<int, 2>>& segments) {
  auto pts = vtkSmartPointer<vtkPoints>::New();
  pts->SetNumberOfPoints(vtkIdType(points.size()));
  for (std::size_t i = 0; i < points.size(); ++i)
    pts->SetPoint(vtkIdType(i), points[i].data());
  auto lines = vtkSmartPointer<vtkCellArray>::New();
  for (const auto& s : segments) {
    const vtkIdType ids[2] = {s[0], s[1]};
    lines->InsertNextCell(2, ids);
  }
  auto poly = vtkSmartPointer<vtkPolyData>::New();
  poly->SetPoints(pts);
  poly->SetLines(lines);
  return poly;
}

// Quantile of a copy (the inputs are small samples).
double quantile(std::vector<double> v, double q) {
  const auto k = static_cast<std::size_t>(q * double(v.size() - 1));
  std::nth_element(v.begin(), v.begin() + long(k), v.end());
  return v[k];
}

}  // namespace

MeshGeometry buildMeshGeometry(const Mesh& mesh, double inflate) {
  MeshGeometry g;
  const int nv = int(mesh.vertices.size());
  static_assert(sizeof(Eigen::Vector3f) == 3 * sizeof(float), "packed normals");

  // A triangle with an out-of-range index would make the mapper read out of bounds: drop it.
  auto connectivity = vtkSmartPointer<vtkTypeInt32Array>::New();
  connectivity->Allocate(3 * vtkIdType(mesh.triangles.size()));
  std::vector<Eigen::Vector3f> normals = mesh.normals;
  const bool haveNormals = int(normals.size()) == nv;
  if (!haveNormals) normals.assign(nv, Eigen::Vector3f::Zero());
  for (const Eigen::Vector3i& t : mesh.triangles) {
    if (t.minCoeff() < 0 || t.maxCoeff() >= nv) continue;
    for (int k = 0; k < 3; ++k)
      connectivity->InsertNextValue(t[k]);
    if (haveNormals) continue;
    // Area-weighted face normals summed per vertex (the cross product's length is twice the
    // area).
    const Eigen::Vector3f n = (mesh.vertices[t[1]] - mesh.vertices[t[0]])
                                  .cross(mesh.vertices[t[2]] - mesh.vertices[t[0]]);
    for (int k = 0; k < 3; ++k)
      normals[t[k]] += n;
  }
  for (Eigen::Vector3f& n : normals)
    n = n.norm() > 0 ? Eigen::Vector3f(n.normalized()) : n;
  auto polys = vtkSmartPointer<vtkCellArray>::New();
  polys->SetData(3, connectivity);

  // Direct writes: vertices pushed out along their normals (see the header for why).
  auto coords = vtkSmartPointer<vtkFloatArray>::New();
  coords->SetNumberOfComponents(3);
  coords->SetNumberOfTuples(nv);
  auto normalArray = vtkSmartPointer<vtkFloatArray>::New();
  normalArray->SetName("normals");
  normalArray->SetNumberOfComponents(3);
  normalArray->SetNumberOfTuples(nv);
  float* out = coords->GetPointer(0);
  for (int i = 0; i < nv; ++i) {
    const Eigen::Vector3f p = mesh.vertices[i] + float(inflate) * normals[i];
    for (int k = 0; k < 3; ++k)
      out[3 * i + k] = p[k];
  }
  if (nv > 0) std::memcpy(normalArray->GetPointer(0), normals.data(), sizeof(float) * 3 * nv);
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetData(coords);

  g.surface = vtkSmartPointer<vtkPolyData>::New();
  g.surface->SetPoints(points);
  g.surface->SetPolys(polys);
  g.surface->GetPointData()->SetNormals(normalArray);

  Eigen::Vector3d lo = Eigen::Vector3d::Zero(), hi = Eigen::Vector3d::Zero();
  if (nv > 0) {
    lo = mesh.minCorner().cast<double>();
    hi = mesh.maxCorner().cast<double>();
  }
  g.centre = 0.5 * (lo + hi);
  g.radius = std::max(0.005, 0.5 * (hi - lo).norm());
  g.outline = boxOutline(lo, hi);
  return g;
}

const MeshGeometry& MeshCache::get(const std::shared_ptr<const Mesh>& mesh) {
  Entry& e = entries_[mesh.get()];
  if (e.mesh.expired()) {  // new, or a freed mesh whose address was reused
    e.mesh = mesh;
    e.geometry = buildMeshGeometry(*mesh, kMeshInflation);
  }
  return e.geometry;
}

void MeshCache::prune() {
  for (auto it = entries_.begin(); it != entries_.end();)
    it = it->second.mesh.expired() ? entries_.erase(it) : std::next(it);
}

vtkSmartPointer<vtkPolyData> boxOutline(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  std::vector<Eigen::Vector3d> corners;
  for (int i = 0; i < 8; ++i)
    corners.emplace_back(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(), i & 4 ? hi.z() : lo.z());
  std::vector<std::array<int, 2>> edges;
  for (int i = 0; i < 8; ++i)
    for (int bit : {1, 2, 4})
      if (!(i & bit)) edges.push_back({i, i | bit});
  return lineGeometry(corners, edges);
}

vtkSmartPointer<vtkPolyData> axesGeometry() {
  auto poly = lineGeometry({Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX(),
                            Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ()},
                           {{0, 1}, {0, 2}, {0, 3}});
  auto colors = vtkSmartPointer<vtkUnsignedCharArray>::New();
  colors->SetNumberOfComponents(3);
  const unsigned char rgb[3][3] = {{230, 60, 50}, {70, 210, 80}, {70, 120, 255}};
  for (const auto& c : rgb)
    colors->InsertNextTypedTuple(c);
  poly->GetCellData()->SetScalars(colors);
  return poly;
}

vtkSmartPointer<vtkMatrix4x4> toVtkMatrix(const Eigen::Isometry3d& pose) {
  auto m = vtkSmartPointer<vtkMatrix4x4>::New();
  const Eigen::Matrix4d& a = pose.matrix();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c)
      m->SetElement(r, c, a(r, c));
  return m;
}

vtkSmartPointer<vtkPolyData> frustumGeometry(const CameraIntrinsics& camera, double depth) {
  // Pixel centres are at integers, so the image's outer edges are at -0.5 and size - 0.5.
  const double u0 = -0.5, v0 = -0.5, u1 = camera.width - 0.5, v1 = camera.height - 0.5;
  std::vector<Eigen::Vector3d> p = {
      Eigen::Vector3d::Zero(), camera.backproject(u0, v0, depth), camera.backproject(u1, v0, depth),
      camera.backproject(u1, v1, depth), camera.backproject(u0, v1, depth)};
  // The "up" marker: a triangle standing on the middle of the top edge (image y is down).
  const double um = 0.5 * (u0 + u1), w = 0.15 * (u1 - u0);
  p.push_back(camera.backproject(um - w, v0, depth));
  p.push_back(camera.backproject(um + w, v0, depth));
  p.push_back(camera.backproject(um, v0 - w, depth));
  return lineGeometry(
      p, {{0, 1}, {0, 2}, {0, 3}, {0, 4}, {1, 2}, {2, 3}, {3, 4}, {4, 1}, {5, 6}, {6, 7}, {7, 5}});
}

std::array<Eigen::Vector3d, 4> tableQuad(const Eigen::Vector4d& plane, const float* xyz, int n,
                                         double drop) {
  const double len = plane.head<3>().norm();
  const Eigen::Vector3d normal = plane.head<3>() / len;
  const double d = plane[3] / len;
  // In-plane axes: the camera's x projected onto the plane (so the quad is not spun in the
  // image), and normal x u.
  Eigen::Vector3d u = Eigen::Vector3d::UnitX() - normal.x() * normal;
  if (u.norm() < 1e-3) u = Eigen::Vector3d::UnitZ() - normal.z() * normal;
  u.normalize();
  const Eigen::Vector3d v = normal.cross(u);
  const Eigen::Vector3d origin = -d * normal;  // the plane point nearest the camera

  std::vector<double> a, b;
  const int stride = std::max(1, n / 50000);
  for (int i = 0; i < n; i += stride) {
    const Eigen::Vector3d p(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
    if (std::abs(normal.dot(p) + d) > 0.015) continue;
    a.push_back(u.dot(p - origin));
    b.push_back(v.dot(p - origin));
  }
  double a0, a1, b0, b1;
  if (a.size() >= 50) {
    // Quantiles rather than extremes: stray points that happen to lie on the plane far away
    // (walls, floor seen through a gap) must not stretch the quad.
    a0 = quantile(a, 0.01), a1 = quantile(a, 0.99);
    b0 = quantile(b, 0.01), b1 = quantile(b, 0.99);
  } else {
    Eigen::Vector3d centre = origin;
    if (std::abs(normal.z()) > 1e-3) centre = Eigen::Vector3d(0, 0, -d / normal.z());
    const double ca = u.dot(centre - origin), cb = v.dot(centre - origin);
    a0 = ca - 0.5, a1 = ca + 0.5, b0 = cb - 0.5, b1 = cb + 0.5;
  }
  const Eigen::Vector3d base = origin - drop * normal;
  return {base + a0 * u + b0 * v, base + a1 * u + b0 * v, base + a1 * u + b1 * v,
          base + a0 * u + b1 * v};
}

vtkSmartPointer<vtkPolyData> quadGeometry(const std::array<Eigen::Vector3d, 4>& corners) {
  auto pts = vtkSmartPointer<vtkPoints>::New();
  for (const auto& c : corners)
    pts->InsertNextPoint(c.data());
  auto polys = vtkSmartPointer<vtkCellArray>::New();
  const vtkIdType ids[4] = {0, 1, 2, 3};
  polys->InsertNextCell(4, ids);
  auto poly = vtkSmartPointer<vtkPolyData>::New();
  poly->SetPoints(pts);
  poly->SetPolys(polys);
  return poly;
}

}  // namespace gts::ui
