#include "gts/ui/cloud_view_cloud.h"

#include <vtkCellArray.h>
#include <vtkFloatArray.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkTypeInt32Array.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>
#include <vector>

#include "gts/dataset/types.h"

namespace gts::ui {
namespace {

const char* arrayName(CloudColorMode mode) {
  switch (mode) {
    case CloudColorMode::Rgb:
      return "rgb";
    case CloudColorMode::Depth:
      return "depth";
    case CloudColorMode::Height:
      return "height";
  }
  return "rgb";
}

// Quantiles of a strided sample: ranges for the colour maps only need to be robust to outliers,
// not exact, and sampling keeps this O(n / stride) in the sort.
std::vector<double> quantiles(std::vector<float> values, const std::vector<double>& qs) {
  std::vector<double> out;
  if (values.empty()) return out;
  for (double q : qs) {
    const auto k = static_cast<std::size_t>(q * double(values.size() - 1));
    std::nth_element(values.begin(), values.begin() + long(k), values.end());
    out.push_back(values[k]);
  }
  return out;
}

vtkSmartPointer<vtkUnsignedCharArray> newColors(const char* name, int n) {
  auto colors = vtkSmartPointer<vtkUnsignedCharArray>::New();
  colors->SetName(name);
  colors->SetNumberOfComponents(3);
  colors->SetNumberOfTuples(n);
  return colors;
}

}  // namespace

void colorMap(double t, unsigned char rgb[3]) {
  // Hand-picked stops: dark blue -> cyan -> green -> yellow -> red, bright enough on the dark
  // background at both ends.
  static const std::array<std::array<double, 3>, 5> stops = {
      {{40, 40, 150}, {30, 170, 230}, {60, 200, 90}, {240, 220, 50}, {220, 50, 40}}};
  if (!std::isfinite(t)) t = 0;
  t = std::clamp(t, 0.0, 1.0) * double(stops.size() - 1);
  const int i = std::min(int(t), int(stops.size()) - 2);
  const double f = t - i;
  for (int c = 0; c < 3; ++c)
    rgb[c] = static_cast<unsigned char>(std::lround((1 - f) * stops[i][c] + f * stops[i + 1][c]));
}

CloudGeometry::CloudGeometry() {
  build(nullptr, std::nullopt);
}

vtkPolyData* CloudGeometry::polyData() const {
  return poly_;
}

const float* CloudGeometry::xyz() const {
  return points_->GetPointer(0);
}

void CloudGeometry::build(const View* view, const std::optional<Eigen::Vector4d>& tablePlane) {
  plane_.reset();
  if (tablePlane && tablePlane->head<3>().norm() > 0)
    plane_ = *tablePlane / tablePlane->head<3>().norm();
  count_ = 0;
  medianDepth_ = 1.0;
  const bool haveCloud = view && !view->cloud.empty() && view->cloud.type() == CV_32FC3;
  const auto valid = [](const cv::Vec3f& p) {
    return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]) && p[2] > 0;
  };
  if (haveCloud) {
    for (int r = 0; r < view->cloud.rows; ++r) {
      const auto* p = view->cloud.ptr<cv::Vec3f>(r);
      for (int x = 0; x < view->cloud.cols; ++x)
        count_ += valid(p[x]) ? 1 : 0;
    }
  }
  // Direct writes into pre-sized arrays: a 640x480 cloud is 307k points and InsertNext* would
  // dominate the view switch.
  points_ = vtkSmartPointer<vtkFloatArray>::New();
  points_->SetNumberOfComponents(3);
  points_->SetNumberOfTuples(count_);
  auto rgb = newColors(arrayName(CloudColorMode::Rgb), count_);
  if (count_ > 0) {
    const bool haveColor =
        view->color.type() == CV_8UC3 && view->color.size() == view->cloud.size();
    float* out = points_->GetPointer(0);
    unsigned char* col = rgb->GetPointer(0);
    for (int r = 0; r < view->cloud.rows; ++r) {
      const auto* p = view->cloud.ptr<cv::Vec3f>(r);
      const auto* c = haveColor ? view->color.ptr<cv::Vec3b>(r) : nullptr;
      for (int x = 0; x < view->cloud.cols; ++x) {
        if (!valid(p[x])) continue;
        *out++ = p[x][0];
        *out++ = p[x][1];
        *out++ = p[x][2];
        // BGR in the image, RGB for VTK.
        *col++ = c ? c[x][2] : 200;
        *col++ = c ? c[x][1] : 200;
        *col++ = c ? c[x][0] : 200;
      }
    }
    std::vector<float> z;
    const int stride = std::max(1, count_ / 20000);
    for (int i = 0; i < count_; i += stride)
      z.push_back(xyz()[3 * i + 2]);
    medianDepth_ = quantiles(z, {0.5})[0];
  }
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetData(points_);
  auto connectivity = vtkSmartPointer<vtkTypeInt32Array>::New();
  connectivity->SetNumberOfTuples(count_);
  std::iota(connectivity->GetPointer(0), connectivity->GetPointer(0) + count_, 0);
  auto verts = vtkSmartPointer<vtkCellArray>::New();
  verts->SetData(1, connectivity);
  poly_ = vtkSmartPointer<vtkPolyData>::New();
  poly_->SetPoints(points);
  poly_->SetVerts(verts);
  poly_->GetPointData()->AddArray(rgb);
  poly_->GetPointData()->SetActiveScalars(rgb->GetName());
}

void CloudGeometry::applyColorMode(CloudColorMode mode) {
  vtkPointData* pd = poly_->GetPointData();
  const char* name = arrayName(mode);
  if (!pd->HasArray(name)) {
    auto colors = newColors(name, count_);
    unsigned char* out = colors->GetPointer(0);
    const float* p = xyz();
    // One scalar per point, then a robust range from its quantiles, then the colour map.
    std::vector<float> s(static_cast<std::size_t>(count_));
    for (int i = 0; i < count_; ++i) {
      const Eigen::Vector3d q(p[3 * i], p[3 * i + 1], p[3 * i + 2]);
      if (mode == CloudColorMode::Depth)
        s[i] = float(q.z());
      else if (plane_)
        s[i] = float(plane_->head<3>().dot(q) + (*plane_)[3]);
      else
        s[i] = float(-q.y());
    }
    const int stride = std::max(1, count_ / 20000);
    std::vector<float> sample, above;
    for (int i = 0; i < count_; i += stride) {
      sample.push_back(s[i]);
      if (s[i] > 0.01f) above.push_back(s[i]);
    }
    double lo = 0, hi = 1;
    if (mode == CloudColorMode::Height && plane_) {
      // The table is the zero of the map; the top is what sticks out of it, at least 5 cm so
      // that a nearly empty table does not turn its noise into a rainbow.
      const auto q = quantiles(above, {0.98});
      hi = std::max(0.05, q.empty() ? 0.1 : q[0]);
    } else if (!sample.empty()) {
      const auto q = quantiles(sample, {0.02, 0.98});
      lo = q[0];
      hi = std::max(q[1], q[0] + 1e-3);
    }
    for (int i = 0; i < count_; ++i, out += 3) {
      if (mode == CloudColorMode::Height && plane_ && s[i] < -0.01f) {
        // Below the table: not part of the tabletop, shown neutral.
        out[0] = out[1] = out[2] = 90;
        continue;
      }
      double t = (s[i] - lo) / (hi - lo);
      if (mode == CloudColorMode::Depth) t = 1 - t;  // near warm
      colorMap(t, out);
    }
    pd->AddArray(colors);
  }
  pd->SetActiveScalars(name);
  poly_->Modified();
}

std::optional<Eigen::Vector3d> CloudGeometry::pickAlongRay(const Eigen::Vector3d& origin,
                                                           const Eigen::Vector3d& dir,
                                                           double tanTolerance) const {
  const float* p = xyz();
  struct Candidate {
    int index;
    double t, tan;
  };
  std::vector<Candidate> inside;
  double front = std::numeric_limits<double>::infinity();
  for (int i = 0; i < count_; ++i) {
    const Eigen::Vector3d v = Eigen::Vector3d(p[3 * i], p[3 * i + 1], p[3 * i + 2]) - origin;
    const double t = v.dot(dir);
    if (t <= 0) continue;
    const double perp = std::sqrt(std::max(0.0, v.squaredNorm() - t * t));
    if (perp > tanTolerance * t) continue;
    inside.push_back({i, t, perp / t});
    front = std::min(front, t);
  }
  if (inside.empty()) return std::nullopt;
  // "Close to the front-most" is 2 % of its distance: a surface seen at a grazing angle spans
  // a little depth inside the cone, a point behind an edge spans much more.
  const Candidate* best = nullptr;
  for (const Candidate& c : inside)
    if (c.t <= front * 1.02 && (!best || c.tan < best->tan)) best = &c;
  const int i = best->index;
  return Eigen::Vector3d(p[3 * i], p[3 * i + 1], p[3 * i + 2]);
}

}  // namespace gts::ui
