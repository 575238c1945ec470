#pragma once
// Procedural, watertight, UV-mapped object meshes in metres, object origin at the bottom centre
// with z up (so an object rests on a table at z = 0). Seams duplicate vertices (one UV per
// vertex); duplicated vertices have bit-identical positions, so welding by position gives a
// closed, consistently oriented surface. UVs follow OBJ: v = 0 at the bottom of the texture.
#include <opencv2/core/types.hpp>
#include <vector>

#include "gts/dataset/mesh.h"

namespace gts::synth {

// Where each part of a mesh samples its texture atlas (pixel rectangles, y down).
struct Atlas {
  cv::Size size;
  std::vector<cv::Rect> regions;
};

// Box faces in atlas order. The four side faces form one strip (front, right, back, left) so a
// texture's horizontal bands continue around the corners.
enum BoxFace { kFront = 0, kRight, kBack, kLeft, kTop, kBottom, kBoxFaces };
// Lathe parts in atlas order.
enum LathePart { kSide = 0, kBottomCap, kTopCap, kLatheParts };

// The atlas of a box of width (x) w and depth (y) d: the side strip takes the upper 3/4 with
// face widths proportional to w, d, w, d; top and bottom share the last quarter.
Atlas boxAtlas(double w, double d);
// The atlas of a surface of revolution: side strip (u = angle, v = z / height) and two cap disks.
Atlas latheAtlas();

Mesh makeBoxMesh(double w, double d, double h, const Atlas& atlas);

struct ProfilePoint {
  double r, z;  // radius > 0 and height, listed from the bottom rim to the top rim
};
// Surface of revolution of `profile` about z with flat caps at both ends. Profile corners sharper
// than ~35 degrees get their own vertex rings so normals stay crisp there.
Mesh makeLatheMesh(const std::vector<ProfilePoint>& profile, int segments, const Atlas& atlas);

std::vector<ProfilePoint> canProfile(double radius, double height);
// A bottle: body, rounded shoulder, neck and a slightly wider cap.
std::vector<ProfilePoint> bottleProfile(double bodyRadius, double height, double neckRadius,
                                        double shoulderStart, double neckStart);

// A square table top of side `size` at z = 0, centred at the origin, facing +z, UV [0, 1]^2.
// (Not closed: the table is scenery, not an object.)
Mesh makeTableMesh(double size);

}  // namespace gts::synth
