#include "gts/io/mesh_io.h"

#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <functional>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "gts/common/error.h"
#include "test_support.h"

namespace fs = std::filesystem;

namespace gts {
namespace {

// A textured, coloured 3 x 3 vertex grid (8 triangles) with normals.
Mesh makeMesh() {
  Mesh m;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) {
      m.vertices.emplace_back(0.01f * c, 0.02f * r, 0.001f * (r * c));
      m.uvs.emplace_back(c / 2.0f, r / 2.0f);
      m.colors.emplace_back(c / 2.0f, r / 2.0f, 1.0f);
    }
  for (int r = 0; r < 2; ++r)
    for (int c = 0; c < 2; ++c) {
      const int i = r * 3 + c;
      m.triangles.emplace_back(i, i + 1, i + 4);
      m.triangles.emplace_back(i, i + 4, i + 3);
    }
  m.computeNormals();
  m.texture.create(16, 32, CV_8UC3);
  cv::randu(m.texture, 0, 255);
  return m;
}

void expectSameMesh(const Mesh& a, const Mesh& b, float posTol = 0) {
  ASSERT_EQ(a.vertices.size(), b.vertices.size());
  ASSERT_EQ(a.triangles.size(), b.triangles.size());
  for (std::size_t i = 0; i < a.vertices.size(); ++i) {
    EXPECT_LE((a.vertices[i] - b.vertices[i]).norm(), posTol) << i;
    if (!a.normals.empty()) {
      EXPECT_LE((a.normals[i] - b.normals[i]).norm(), 1e-6f) << i;
    }
    if (!a.uvs.empty()) {
      EXPECT_LE((a.uvs[i] - b.uvs[i]).norm(), 1e-7f) << i;
    }
    if (!a.colors.empty()) {
      EXPECT_LE((a.colors[i] - b.colors[i]).norm(), 0.5f / 255 * 2) << i;
    }
  }
  for (std::size_t i = 0; i < a.triangles.size(); ++i)
    EXPECT_EQ(a.triangles[i], b.triangles[i]);
  EXPECT_EQ(a.normals.size(), b.normals.size());
  EXPECT_EQ(a.uvs.size(), b.uvs.size());
  EXPECT_EQ(a.colors.size(), b.colors.size());
  ASSERT_EQ(a.texture.size(), b.texture.size());
  if (!a.texture.empty()) {
    EXPECT_EQ(cv::norm(a.texture, b.texture, cv::NORM_INF), 0.0);
  }
}

void expectErrorNaming(const std::function<void()>& f, const std::string& name) {
  try {
    f();
    FAIL() << "no gts::Error for " << name;
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
  }
}

TEST(MeshIo, PlyRoundTripWithUvTextureColoursNormals) {
  const fs::path dir = test::freshDir("ply_rt");
  const Mesh in = makeMesh();
  writePly(dir / "mesh.ply", in);
  EXPECT_TRUE(fs::exists(dir / "mesh.png"));
  const Mesh out = readMesh(dir / "mesh.ply");
  EXPECT_TRUE(out.hasUv());
  expectSameMesh(in, out);
}

TEST(MeshIo, PlyScaleConvertsUnits) {
  const fs::path dir = test::freshDir("ply_scale");
  const Mesh in = makeMesh();
  writePly(dir / "obj_000001.ply", in, 1000.0);  // metres -> mm as BOP stores them
  const Mesh mm = readMesh(dir / "obj_000001.ply");
  EXPECT_NEAR(mm.vertices[8].x(), 20.0f, 1e-4f);
  const Mesh out = readMesh(dir / "obj_000001.ply", 0.001);
  expectSameMesh(in, out, 1e-7f);
}

TEST(MeshIo, ObjRoundTripWithUvTextureColoursNormals) {
  const fs::path dir = test::freshDir("obj_rt");
  const Mesh in = makeMesh();
  writeObj(dir / "model.obj", in);
  EXPECT_TRUE(fs::exists(dir / "model.mtl"));
  EXPECT_TRUE(fs::exists(dir / "model.png"));
  const Mesh out = readMesh(dir / "model.obj");
  EXPECT_TRUE(out.hasUv());
  expectSameMesh(in, out);
}

TEST(MeshIo, BopStyleAsciiPlyWithTextureUv) {
  const fs::path dir = test::freshDir("ply_bop");
  cv::Mat tex(4, 4, CV_8UC3, cv::Scalar(10, 20, 30));
  cv::imwrite((dir / "obj_000005.png").string(), tex);
  std::ofstream(dir / "obj_000005.ply")
      << "ply\nformat ascii 1.0\ncomment TextureFile obj_000005.png\n"
         "element vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
         "property float nx\nproperty float ny\nproperty float nz\n"
         "property float texture_u\nproperty float texture_v\n"
         "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
         "0 0 0 0 0 1 0 0\n100 0 0 0 0 1 1 0\n100 50 0 0 0 1 1 1\n0 50 0 0 0 1 0 1\n"
         "4 0 1 2 3\n";
  const Mesh m = readMesh(dir / "obj_000005.ply", 0.001);
  ASSERT_EQ(m.vertices.size(), 4u);
  EXPECT_EQ(m.triangles.size(), 2u);  // the quad is fanned
  EXPECT_FLOAT_EQ(m.vertices[2].x(), 0.1f);
  EXPECT_FLOAT_EQ(m.vertices[2].y(), 0.05f);
  EXPECT_TRUE(m.hasUv());
  EXPECT_EQ(m.uvs[1], Eigen::Vector2f(1, 0));
  EXPECT_EQ(m.normals[3], Eigen::Vector3f(0, 0, 1));
  EXPECT_EQ(m.texture.at<cv::Vec3b>(0, 0), cv::Vec3b(10, 20, 30));
}

TEST(MeshIo, PerFaceTexcoordDuplicatesSeamVertices) {
  const fs::path dir = test::freshDir("ply_facetc");
  cv::imwrite((dir / "t.png").string(), cv::Mat(2, 2, CV_8UC3, cv::Scalar(1, 2, 3)));
  // Two triangles sharing the edge 0-2; vertex 2 has different UVs in the two faces.
  std::ofstream(dir / "seam.ply")
      << "ply\nformat ascii 1.0\ncomment TextureFile t.png\nelement vertex 4\n"
         "property float x\nproperty float y\nproperty float z\n"
         "property uchar red\nproperty uchar green\nproperty uchar blue\n"
         "element face 2\nproperty list uchar int vertex_indices\n"
         "property list uchar float texcoord\nend_header\n"
         "0 0 0 255 0 0\n1 0 0 0 255 0\n1 1 0 0 0 255\n0 1 0 255 255 255\n"
         "3 0 1 2 6 0 0 1 0 1 1\n3 0 2 3 6 0 0 0.5 0.5 0 1\n";
  const Mesh m = readMesh(dir / "seam.ply");
  EXPECT_EQ(m.vertices.size(), 5u);  // 0 shared (same uv), 2 split
  ASSERT_EQ(m.triangles.size(), 2u);
  EXPECT_TRUE(m.hasUv());
  ASSERT_EQ(m.colors.size(), 5u);
  const auto& t1 = m.triangles[1];
  EXPECT_EQ(t1[0], m.triangles[0][0]);
  EXPECT_NE(t1[1], m.triangles[0][2]);
  EXPECT_EQ(m.vertices[t1[1]], m.vertices[m.triangles[0][2]]);
  EXPECT_EQ(m.uvs[t1[1]], Eigen::Vector2f(0.5f, 0.5f));
  EXPECT_EQ(m.colors[t1[1]], Eigen::Vector3f(0, 0, 1));
}

TEST(MeshIo, BigEndianBinaryPly) {
  const fs::path dir = test::freshDir("ply_be");
  std::string s =
      "ply\nformat binary_big_endian 1.0\nelement vertex 3\nproperty double x\n"
      "property double y\nproperty double z\nelement face 1\n"
      "property list uchar ushort vertex_indices\nend_header\n";
  const auto putBe = [&](const void* p, int n) {
    for (int i = n - 1; i >= 0; --i)
      s.push_back(static_cast<const char*>(p)[i]);
  };
  for (double v : {0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 2.5, 0.0})
    putBe(&v, 8);
  s.push_back(3);
  for (std::uint16_t i : {0, 1, 2})
    putBe(&i, 2);
  std::ofstream(dir / "be.ply", std::ios::binary) << s;
  const Mesh m = readMesh(dir / "be.ply");
  ASSERT_EQ(m.vertices.size(), 3u);
  EXPECT_EQ(m.vertices[2], Eigen::Vector3f(0, 2.5f, 0));
  ASSERT_EQ(m.triangles.size(), 1u);
  EXPECT_EQ(m.triangles[0], Eigen::Vector3i(0, 1, 2));
}

TEST(MeshIo, ObjPolygonsNegativeIndicesAndSeams) {
  const fs::path dir = test::freshDir("obj_poly");
  cv::imwrite((dir / "wood.png").string(), cv::Mat(2, 2, CV_8UC3, cv::Scalar(7, 8, 9)));
  std::ofstream(dir / "box.mtl")
      << "newmtl other\nKd 1 0 0\nnewmtl wood\nmap_Kd -s 1 1 1 wood.png\n";
  std::ofstream(dir / "box.obj") << "mtllib box.mtl\nusemtl wood\n"
                                    "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\n"
                                    "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvt 0.5 0.5\n"
                                    "vn 0 0 1\n"
                                    "f 1/1/1 2/2/1 3/3/1 4/4/1\n"
                                    "f -4/5/1 -1/2/-1 -3/3/1\n";  // v2 again, with another uv
  const Mesh m = readMesh(dir / "box.obj");
  EXPECT_EQ(m.triangles.size(), 3u);
  EXPECT_EQ(m.vertices.size(), 6u);  // 4 + v5 + v2 with uv (0.5, 0.5)
  EXPECT_TRUE(m.hasUv());
  EXPECT_EQ(m.texture.at<cv::Vec3b>(1, 1), cv::Vec3b(7, 8, 9));
  EXPECT_EQ(m.vertices[m.triangles[2][0]], Eigen::Vector3f(1, 0, 0));
  EXPECT_EQ(m.uvs[m.triangles[2][0]], Eigen::Vector2f(0.5f, 0.5f));
  EXPECT_EQ(m.normals.size(), m.vertices.size());
}

TEST(MeshIo, BadInputNamesTheFile) {
  const fs::path dir = test::freshDir("mesh_bad");
  expectErrorNaming([&] { readMesh(dir / "absent.ply"); }, "absent.ply");
  expectErrorNaming([&] { readMesh(dir / "absent.obj"); }, "absent.obj");

  writePly(dir / "full.ply", makeMesh());
  std::string bytes;
  {
    std::ifstream in(dir / "full.ply", std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  std::ofstream(dir / "cut.ply", std::ios::binary) << bytes.substr(0, bytes.size() - 20);
  fs::copy_file(dir / "full.png", dir / "cut.png");
  expectErrorNaming([&] { readMesh(dir / "cut.ply"); }, "cut.ply");

  std::ofstream(dir / "notply.ply") << "hello\n";
  expectErrorNaming([&] { readMesh(dir / "notply.ply"); }, "notply.ply");
  std::ofstream(dir / "range.ply") << "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"
                                      "property float y\nproperty float z\nelement face 1\n"
                                      "property list uchar int vertex_indices\nend_header\n"
                                      "0 0 0\n3 0 1 2\n";
  expectErrorNaming([&] { readMesh(dir / "range.ply"); }, "range.ply");
  std::ofstream(dir / "word.ply") << "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"
                                     "property float y\nproperty float z\nend_header\n0 zero 0\n";
  expectErrorNaming([&] { readMesh(dir / "word.ply"); }, "word.ply");
  std::ofstream(dir / "notex.ply") << "ply\nformat ascii 1.0\ncomment TextureFile gone.png\n"
                                      "element vertex 0\nproperty float x\nproperty float y\n"
                                      "property float z\nend_header\n";
  expectErrorNaming([&] { readMesh(dir / "notex.ply"); }, "gone.png");
  // A texture name the system refuses (longer than NAME_MAX) made the existence check throw
  // std::filesystem::filesystem_error instead of the reader's error.
  const std::string longName(300, 't');
  std::ofstream(dir / "longtex.ply") << "ply\nformat ascii 1.0\ncomment TextureFile " << longName
                                     << "\nelement vertex 0\nproperty float x\nproperty float y\n"
                                        "property float z\nend_header\n";
  expectErrorNaming([&] { readMesh(dir / "longtex.ply"); }, "longtex.ply");
  std::ofstream(dir / "longtex.mtl") << "newmtl a\nmap_Kd " << longName << ".png\n";
  std::ofstream(dir / "longtex.obj") << "mtllib longtex.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  expectErrorNaming([&] { readMesh(dir / "longtex.obj"); }, "longtex.mtl");
  std::ofstream(dir / "bad.obj") << "v 0 0 0\nv 1 0 0\nf 1 2 7\n";
  expectErrorNaming([&] { readMesh(dir / "bad.obj"); }, "bad.obj");
  std::ofstream(dir / "mesh.stl") << "solid\n";
  expectErrorNaming([&] { readMesh(dir / "mesh.stl"); }, "mesh.stl");
}

}  // namespace
}  // namespace gts
