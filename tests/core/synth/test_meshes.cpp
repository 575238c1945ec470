// Meshes: closed, consistently oriented, outward, UV-mapped, resting on z = 0; and the RNG.
#include <gtest/gtest.h>

#include <map>
#include <tuple>

#include "gts/synth/meshes.h"
#include "gts/synth/objects.h"
#include "gts/synth/rng.h"

namespace gts::synth {
namespace {

using Key = std::tuple<float, float, float>;

// Welds vertices by exact position (seams duplicate vertices with identical positions) and
// checks that every undirected edge is used by exactly two triangles, once in each direction
// (which is what a closed, consistently oriented surface means).
::testing::AssertionResult isClosedAndOriented(const Mesh& m) {
  std::map<Key, int> weld;
  std::vector<int> id(m.vertices.size());
  for (std::size_t i = 0; i < m.vertices.size(); ++i) {
    const auto& v = m.vertices[i];
    id[i] = weld.emplace(Key(v.x(), v.y(), v.z()), static_cast<int>(weld.size())).first->second;
  }
  std::map<std::pair<int, int>, int> directed;
  for (const auto& t : m.triangles) {
    for (int k = 0; k < 3; ++k) {
      const int a = id[t[k]], b = id[t[(k + 1) % 3]];
      if (a == b) return ::testing::AssertionFailure() << "degenerate triangle edge";
      ++directed[{a, b}];
    }
  }
  for (const auto& [e, n] : directed) {
    if (n != 1) return ::testing::AssertionFailure() << "directed edge used " << n << " times";
    auto it = directed.find({e.second, e.first});
    if (it == directed.end())
      return ::testing::AssertionFailure()
             << "edge " << e.first << "-" << e.second << " is a border (no opposite triangle)";
  }
  return ::testing::AssertionSuccess();
}

// Signed volume by the divergence theorem: positive when triangles face outwards.
double signedVolume(const Mesh& m) {
  double v = 0;
  for (const auto& t : m.triangles) {
    const Eigen::Vector3d a = m.vertices[t[0]].cast<double>(), b = m.vertices[t[1]].cast<double>(),
                          c = m.vertices[t[2]].cast<double>();
    v += a.dot(b.cross(c)) / 6.0;
  }
  return v;
}

void expectGoodObjectMesh(const Mesh& m, double expectedVolume, double tolerance) {
  EXPECT_TRUE(isClosedAndOriented(m));
  EXPECT_NEAR(signedVolume(m), expectedVolume, tolerance);
  ASSERT_EQ(m.uvs.size(), m.vertices.size());
  ASSERT_EQ(m.normals.size(), m.vertices.size());
  for (const auto& uv : m.uvs) {
    EXPECT_GE(uv.x(), 0.f);
    EXPECT_LE(uv.x(), 1.f);
    EXPECT_GE(uv.y(), 0.f);
    EXPECT_LE(uv.y(), 1.f);
  }
  for (const auto& n : m.normals)
    EXPECT_NEAR(n.norm(), 1.0, 1e-5);
  EXPECT_FLOAT_EQ(m.minCorner().z(), 0.f);                   // rests on the table
  EXPECT_NEAR(m.minCorner().x(), -m.maxCorner().x(), 1e-6);  // bottom centre is the origin
  EXPECT_NEAR(m.minCorner().y(), -m.maxCorner().y(), 1e-6);
}

TEST(SynthMeshes, BoxIsClosedOutwardAndUvMapped) {
  const Mesh m = makeBoxMesh(0.2, 0.07, 0.25, boxAtlas(0.2, 0.07));
  expectGoodObjectMesh(m, 0.2 * 0.07 * 0.25, 1e-8);
  EXPECT_EQ(m.triangles.size(), 12u);
}

TEST(SynthMeshes, BoxFrontFaceTextureIsUpright) {
  // The front face's top edge must sample the top of its atlas region (v larger in OBJ UVs).
  const Atlas atlas = boxAtlas(0.2, 0.07);
  const Mesh m = makeBoxMesh(0.2, 0.07, 0.25, atlas);
  for (std::size_t i = 0; i < 4; ++i) {  // the front face's 4 vertices come first
    const bool top = m.vertices[i].z() > 0.1f;
    EXPECT_NEAR(m.uvs[i].y(), top ? 1.0 : 1.0 - 384.0 / 512.0, 1e-6);
    EXPECT_FLOAT_EQ(m.vertices[i].y(), -0.035f);
  }
}

TEST(SynthMeshes, CanAndBottleAreClosedAndOutward) {
  const Mesh can = makeLatheMesh(canProfile(0.04, 0.12), 48, latheAtlas());
  // Polygonal (48 sides) cylinder with slightly narrower rims: a bit less than pi r^2 h.
  const double cyl = 3.14159265 * 0.04 * 0.04 * 0.12;
  expectGoodObjectMesh(can, 0.98 * cyl, 0.03 * cyl);
  const Mesh bottle = makeLatheMesh(bottleProfile(0.04, 0.25, 0.014, 0.14, 0.2), 48, latheAtlas());
  EXPECT_TRUE(isClosedAndOriented(bottle));
  EXPECT_GT(signedVolume(bottle), 0.0);
  EXPECT_LT(signedVolume(bottle), 3.14159265 * 0.04 * 0.04 * 0.25);
}

TEST(SynthMeshes, EveryCatalogueObjectIsWatertightAndTextured) {
  SynthOptions o = SynthOptions::small();
  o.objects = 12;  // one whole period of the object pattern
  const auto catalogue = buildCatalogue(o, PhotoLibrary());
  ASSERT_EQ(catalogue.size(), 14u);
  int boxes = 0, cans = 0, bottles = 0, plain = 0, lookAlikes = 0;
  for (const auto& obj : catalogue) {
    SCOPED_TRACE(obj.name);
    EXPECT_TRUE(isClosedAndOriented(*obj.mesh));
    EXPECT_GT(signedVolume(*obj.mesh), 0.0);
    EXPECT_TRUE(obj.mesh->hasUv());
    EXPECT_EQ(obj.mesh->texture.type(), CV_8UC3);
    boxes += obj.kind == ObjectKind::Box;
    cans += obj.kind == ObjectKind::Can;
    bottles += obj.kind == ObjectKind::Bottle;
    plain += obj.design.lowTexture;
    if (obj.family >= 0) {
      ++lookAlikes;
      // Same shape, different hue.
      const ObjectSpec& base = catalogue[obj.family];
      EXPECT_EQ(obj.kind, base.kind);
      EXPECT_DOUBLE_EQ(obj.height, base.height);
      EXPECT_NE(obj.design.hue, base.design.hue);
      EXPECT_GT(cv::norm(obj.mesh->texture, base.mesh->texture, cv::NORM_L1), 0.0);
    }
  }
  EXPECT_GE(boxes, 4);
  EXPECT_GE(cans, 3);
  EXPECT_GE(bottles, 2);
  EXPECT_GE(plain, 2);
  EXPECT_GE(lookAlikes, 2);
  EXPECT_TRUE(catalogue[12].imposter);
}

TEST(SynthMeshes, PhotoTexturesAreUsedWhenGiven) {
  const PhotoLibrary photos(GTS_SHARED_DIR "/data/textures");
  ASSERT_GT(photos.size(), 5u);
  SynthOptions o = SynthOptions::small();
  o.objects = 12;
  const auto catalogue = buildCatalogue(o, photos);
  int withPhoto = 0;
  for (const auto& obj : catalogue)
    withPhoto += obj.design.photo >= 0;
  EXPECT_GT(withPhoto, 0);
}

TEST(SynthRng, SameSeedSameStreamAndOwnDistributions) {
  Rng a(42), b(42), c(43);
  for (int i = 0; i < 100; ++i) {
    const double x = a.uniform();
    EXPECT_EQ(x, b.uniform());
    EXPECT_GE(x, 0.0);
    EXPECT_LT(x, 1.0);
  }
  EXPECT_NE(a.next(), c.next());
  // mt19937_64's 10000th output is fixed by the C++ standard; our uniform() is built on it.
  std::mt19937_64 ref;
  ref.discard(9999);
  EXPECT_EQ(ref(), 9981545732273789042ULL);
  double sum = 0, sq = 0;
  Rng n(7);
  for (int i = 0; i < 20000; ++i) {
    const double g = n.normal();
    sum += g;
    sq += g * g;
  }
  EXPECT_NEAR(sum / 20000, 0.0, 0.03);
  EXPECT_NEAR(sq / 20000, 1.0, 0.05);
  for (int i = 0; i < 1000; ++i) {
    const int k = n.uniformInt(3, 5);
    EXPECT_GE(k, 3);
    EXPECT_LE(k, 5);
  }
  EXPECT_NE(mixSeed(1, 2), mixSeed(2, 1));
}

}  // namespace
}  // namespace gts::synth
