#pragma once
// A triangle mesh in an object's frame (metres), optionally with per-vertex UVs and a texture,
// per-vertex colours and normals. Seams are represented by duplicated vertices, so every vertex
// has exactly one UV.
#include <Eigen/Core>
#include <opencv2/core/mat.hpp>
#include <vector>

namespace gts {

struct Mesh {
  std::vector<Eigen::Vector3f> vertices;
  std::vector<Eigen::Vector3i> triangles;  // counter-clockwise seen from outside
  std::vector<Eigen::Vector3f> normals;    // per vertex; empty or vertices.size()
  std::vector<Eigen::Vector2f> uvs;        // per vertex, (0,0) = bottom-left of texture as in OBJ
  std::vector<Eigen::Vector3f> colors;     // per vertex RGB in [0,1]; empty or vertices.size()
  cv::Mat texture;                         // BGR8; empty when untextured

  bool hasUv() const { return !uvs.empty() && uvs.size() == vertices.size() && !texture.empty(); }
  bool empty() const { return vertices.empty() || triangles.empty(); }

  // Axis-aligned bounds of the vertices.
  Eigen::Vector3f minCorner() const;
  Eigen::Vector3f maxCorner() const;
  // Largest distance between two vertices (BOP's "diameter"); exact for small meshes, an upper
  // bound within 1 % (from the bounding box and centroid) for large ones.
  double diameter() const;
  // Recomputes area-weighted vertex normals from the triangles.
  void computeNormals();
};

}  // namespace gts
