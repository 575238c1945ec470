#include "gts/synth/meshes.h"

#include <algorithm>
#include <cmath>

namespace gts::synth {

namespace {

constexpr double kPi = 3.14159265358979323846;

// Atlas pixel rectangle + local face coordinates (s right, t up, both in [0, 1]) -> OBJ UV.
Eigen::Vector2f atlasUv(const Atlas& atlas, const cv::Rect& r, double s, double t) {
  const double u = (r.x + s * r.width) / atlas.size.width;
  const double yImage = r.y + (1.0 - t) * r.height;  // image rows grow downwards
  return {static_cast<float>(u), static_cast<float>(1.0 - yImage / atlas.size.height)};
}

int addVertex(Mesh& m, const Eigen::Vector3f& p, const Eigen::Vector3f& n,
              const Eigen::Vector2f& uv) {
  m.vertices.push_back(p);
  m.normals.push_back(n);
  m.uvs.push_back(uv);
  return static_cast<int>(m.vertices.size()) - 1;
}

}  // namespace

Atlas boxAtlas(double w, double d) {
  Atlas a;
  a.size = cv::Size(1024, 512);
  const int stripH = 384;
  // Side faces get widths proportional to their physical widths, so the strip's texel density
  // is the same on all four.
  const double total = 2 * (w + d);
  const int wFront = static_cast<int>(std::lround(1024 * w / total));
  const int wSide = (1024 - 2 * wFront) / 2;
  a.regions.resize(kBoxFaces);
  a.regions[kFront] = cv::Rect(0, 0, wFront, stripH);
  a.regions[kRight] = cv::Rect(wFront, 0, wSide, stripH);
  a.regions[kBack] = cv::Rect(wFront + wSide, 0, wFront, stripH);
  a.regions[kLeft] = cv::Rect(2 * wFront + wSide, 0, 1024 - (2 * wFront + wSide), stripH);
  a.regions[kTop] = cv::Rect(0, stripH, 512, 512 - stripH);
  a.regions[kBottom] = cv::Rect(512, stripH, 512, 512 - stripH);
  return a;
}

Atlas latheAtlas() {
  Atlas a;
  a.size = cv::Size(1024, 512);
  a.regions.resize(kLatheParts);
  a.regions[kSide] = cv::Rect(0, 0, 1024, 384);
  a.regions[kBottomCap] = cv::Rect(0, 384, 128, 128);
  a.regions[kTopCap] = cv::Rect(128, 384, 128, 128);
  return a;
}

Mesh makeBoxMesh(double w, double d, double h, const Atlas& atlas) {
  // The 8 corners are computed once and shared by the faces, so positions match bit for bit.
  auto corner = [&](int ix, int iy, int iz) {
    return Eigen::Vector3f(static_cast<float>(ix ? w / 2 : -w / 2),
                           static_cast<float>(iy ? d / 2 : -d / 2), static_cast<float>(iz ? h : 0));
  };
  // Each face: its corners at (s,t) = (0,0), (1,0), (1,1), (0,1) as seen from outside, so
  // right x up = outward normal and the quad is counter-clockwise.
  struct Face {
    int c[4][3];
    Eigen::Vector3f n;
  };
  const Face faces[kBoxFaces] = {
      {{{0, 0, 0}, {1, 0, 0}, {1, 0, 1}, {0, 0, 1}}, {0, -1, 0}},  // front: right +x, up +z
      {{{1, 0, 0}, {1, 1, 0}, {1, 1, 1}, {1, 0, 1}}, {1, 0, 0}},   // right: right +y
      {{{1, 1, 0}, {0, 1, 0}, {0, 1, 1}, {1, 1, 1}}, {0, 1, 0}},   // back: right -x
      {{{0, 1, 0}, {0, 0, 0}, {0, 0, 1}, {0, 1, 1}}, {-1, 0, 0}},  // left: right -y
      {{{0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}}, {0, 0, 1}},   // top: right +x, up +y
      {{{0, 1, 0}, {1, 1, 0}, {1, 0, 0}, {0, 0, 0}}, {0, 0, -1}},  // bottom: right +x, up -y
  };
  const double st[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  Mesh m;
  for (int f = 0; f < kBoxFaces; ++f) {
    int idx[4];
    for (int k = 0; k < 4; ++k) {
      const auto& c = faces[f].c[k];
      idx[k] = addVertex(m, corner(c[0], c[1], c[2]), faces[f].n,
                         atlasUv(atlas, atlas.regions[f], st[k][0], st[k][1]));
    }
    m.triangles.emplace_back(idx[0], idx[1], idx[2]);
    m.triangles.emplace_back(idx[0], idx[2], idx[3]);
  }
  return m;
}

Mesh makeLatheMesh(const std::vector<ProfilePoint>& profile, int segments, const Atlas& atlas) {
  Mesh m;
  const int n = static_cast<int>(profile.size());
  const double height = profile.back().z - profile.front().z;
  const double z0 = profile.front().z;
  std::vector<double> cosA(segments), sinA(segments);
  for (int j = 0; j < segments; ++j) {
    cosA[j] = std::cos(2 * kPi * j / segments);
    sinA[j] = std::sin(2 * kPi * j / segments);
  }
  auto ringPoint = [&](int i, int j) {
    const int jj = j % segments;  // the seam column reuses column 0's position exactly
    return Eigen::Vector3f(static_cast<float>(profile[i].r * cosA[jj]),
                           static_cast<float>(profile[i].r * sinA[jj]),
                           static_cast<float>(profile[i].z));
  };
  // Outward normal (in the r-z plane) of profile segment k; the profile runs bottom to top on
  // the outside, so (dz, -dr) points out of the solid.
  auto segNormal = [&](int k) {
    Eigen::Vector2d t(profile[k + 1].r - profile[k].r, profile[k + 1].z - profile[k].z);
    Eigen::Vector2d nn(t.y(), -t.x());
    return Eigen::Vector2d(nn.normalized());
  };
  // Split the profile into smooth runs at sharp corners; each run has its own rings.
  std::vector<int> breaks = {0};
  for (int i = 1; i + 1 < n; ++i)
    if (segNormal(i - 1).dot(segNormal(i)) < std::cos(35.0 * kPi / 180.0)) breaks.push_back(i);
  breaks.push_back(n - 1);
  const cv::Rect& side = atlas.regions[kSide];
  for (std::size_t b = 0; b + 1 < breaks.size(); ++b) {
    const int first = breaks[b], last = breaks[b + 1];
    std::vector<int> ringStart;
    for (int i = first; i <= last; ++i) {
      Eigen::Vector2d nrz;
      if (i == first) {
        nrz = segNormal(i);
      } else if (i == last) {
        nrz = segNormal(i - 1);
      } else {
        nrz = (segNormal(i - 1) + segNormal(i)).normalized();
      }
      ringStart.push_back(static_cast<int>(m.vertices.size()));
      const double t = (profile[i].z - z0) / height;
      for (int j = 0; j <= segments; ++j) {
        const int jj = j % segments;
        const Eigen::Vector3f nrm(static_cast<float>(nrz.x() * cosA[jj]),
                                  static_cast<float>(nrz.x() * sinA[jj]),
                                  static_cast<float>(nrz.y()));
        addVertex(m, ringPoint(i, j), nrm, atlasUv(atlas, side, double(j) / segments, t));
      }
    }
    for (int i = 0; i + 1 < static_cast<int>(ringStart.size()); ++i) {
      for (int j = 0; j < segments; ++j) {
        const int a = ringStart[i] + j, bb = ringStart[i] + j + 1;
        const int c = ringStart[i + 1] + j + 1, dd = ringStart[i + 1] + j;
        // Angle grows counter-clockwise seen from above and the profile goes up, so
        // (a, b, c, d) is counter-clockwise seen from outside.
        m.triangles.emplace_back(a, bb, c);
        m.triangles.emplace_back(a, c, dd);
      }
    }
  }
  // Caps: fans around a centre vertex, planar UVs in their atlas disks.
  for (int capIdx = 0; capIdx < 2; ++capIdx) {
    const bool top = capIdx == 1;
    const int i = top ? n - 1 : 0;
    const cv::Rect& region = atlas.regions[top ? kTopCap : kBottomCap];
    const Eigen::Vector3f nrm(0, 0, top ? 1.f : -1.f);
    const int centre = addVertex(m, Eigen::Vector3f(0, 0, static_cast<float>(profile[i].z)), nrm,
                                 atlasUv(atlas, region, 0.5, 0.5));
    const int ring = static_cast<int>(m.vertices.size());
    for (int j = 0; j < segments; ++j) {
      // Seen from outside (below), the bottom cap has right = +x and up = -y, as the box's
      // bottom face, so its texture is not mirrored.
      const double s = 0.5 + 0.5 * cosA[j];
      const double t = 0.5 + 0.5 * (top ? sinA[j] : -sinA[j]);
      addVertex(m, ringPoint(i, j), nrm, atlasUv(atlas, region, s, t));
    }
    for (int j = 0; j < segments; ++j) {
      const int p = ring + j, q = ring + (j + 1) % segments;
      if (top) {
        m.triangles.emplace_back(centre, p, q);
      } else {
        m.triangles.emplace_back(centre, q, p);
      }
    }
  }
  return m;
}

std::vector<ProfilePoint> canProfile(double radius, double height) {
  // A slight rim at the top and bottom like a real can: the body is 3 % narrower near the ends.
  const double rim = std::min(0.006, height * 0.06);
  return {{radius * 0.94, 0.0}, {radius, rim}, {radius, height - rim}, {radius * 0.94, height}};
}

std::vector<ProfilePoint> bottleProfile(double bodyRadius, double height, double neckRadius,
                                        double shoulderStart, double neckStart) {
  std::vector<ProfilePoint> p;
  p.push_back({bodyRadius * 0.92, 0.0});
  p.push_back({bodyRadius, 0.008});
  p.push_back({bodyRadius, shoulderStart});
  // Rounded shoulder: a quarter cosine from the body radius down to the neck radius.
  const int steps = 8;
  for (int k = 1; k <= steps; ++k) {
    const double a = double(k) / steps;
    const double r = neckRadius + (bodyRadius - neckRadius) * 0.5 * (1 + std::cos(kPi * a));
    p.push_back({r, shoulderStart + (neckStart - shoulderStart) * a});
  }
  const double capStart = neckStart + 0.6 * (height - neckStart);
  p.push_back({neckRadius, capStart});
  p.push_back({neckRadius + 0.002, capStart});  // the cap overhangs the neck a little
  p.push_back({neckRadius + 0.002, height});
  return p;
}

Mesh makeTableMesh(double size) {
  Mesh m;
  const float s = static_cast<float>(size / 2);
  const Eigen::Vector3f n(0, 0, 1);
  m.vertices = {{-s, -s, 0}, {s, -s, 0}, {s, s, 0}, {-s, s, 0}};
  m.normals = {n, n, n, n};
  m.uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  return m;
}

}  // namespace gts::synth
