#include "gts/detect/features.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "gts/common/error.h"

namespace gts::detect {

namespace {

constexpr double kPi = 3.14159265358979323846;

bool hasDepth(const cv::Vec3f& p) {
  return std::isfinite(p[2]) && p[2] > 0;
}

// The grid pixels inside the mask that have depth.
int strideFor(const FeatureInput& in, const FeatureParams& p) {
  int s = std::max(1, p.stride);
  if (p.minFeatures <= 0) return s;
  int usable = 0;
  for (int y = 0; y < in.mask.rows; ++y) {
    const uchar* m = in.mask.ptr<uchar>(y);
    const cv::Vec3f* c = in.cloud.ptr<cv::Vec3f>(y);
    for (int x = 0; x < in.mask.cols; ++x)
      usable += m[x] && hasDepth(c[x]);
  }
  while (s > std::max(1, p.minStride) && usable / (s * s) < p.minFeatures)
    --s;
  return s;
}

std::vector<cv::Point> gridPixels(const FeatureInput& in, const FeatureParams& p) {
  std::vector<cv::Point> px;
  const int s = strideFor(in, p);
  // Centred grid, so that a cluster's features do not all sit on its top-left edge.
  for (int y = s / 2; y < in.mask.rows; y += s) {
    const uchar* m = in.mask.ptr<uchar>(y);
    const cv::Vec3f* c = in.cloud.ptr<cv::Vec3f>(y);
    for (int x = s / 2; x < in.mask.cols; x += s)
      if (m[x] && hasDepth(c[x])) px.emplace_back(x, y);
  }
  return px;
}

Eigen::Vector3f pointAt(const cv::Mat& cloud, cv::Point p) {
  const cv::Vec3f& v = cloud.at<cv::Vec3f>(p);
  return {v[0], v[1], v[2]};
}

// The grey image of the masked pixels alone, black elsewhere. Training views show an object
// alone (the generator's on black, a real turntable's masked), a test cluster shows it among
// table and neighbours: describing both on black keeps a descriptor near the outline the same
// in both, instead of mixing in whatever happened to be beside the object. Of the crop `around`
// of the view.
cv::Mat maskedGrey(const FeatureInput& in, const cv::Rect& around) {
  cv::Mat g, out = cv::Mat::zeros(around.size(), CV_8U);
  cv::cvtColor(in.color(around), g, cv::COLOR_BGR2GRAY);
  g.copyTo(out, in.mask(around));
  return out;
}

// The mask's bounding box grown by `margin` pixels, its corner on a multiple of `align`, within
// the image. The features of one cluster are computed on this crop rather than the whole view
// (per cluster, the whole view's filters were most of the features' time); the margins below
// reach past every filter, so the features are the whole view's.
cv::Rect neighbourhood(const cv::Mat& mask, int margin, int align = 1) {
  const cv::Rect box = cv::boundingRect(mask);
  const int x0 = std::max(0, (box.x - margin) / align * align);
  const int y0 = std::max(0, (box.y - margin) / align * align);
  return cv::Rect(x0, y0, box.br().x + margin - x0, box.br().y + margin - y0) &
         cv::Rect(0, 0, mask.cols, mask.rows);
}

std::vector<Features> describeSift(const FeatureInput& in, const FeatureParams& p,
                                   const std::vector<double>& angles) {
  std::vector<Features> out(angles.size());
  std::vector<cv::KeyPoint> kps;
  for (const cv::Point& px : gridPixels(in, p)) {
    const double z = in.cloud.at<cv::Vec3f>(px)[2];
    const double patch =
        std::clamp(p.siftPatchMetres * in.camera.fx / z, p.minSiftPatchPx, p.maxSiftPatchPx);
    // OpenCV's 4 x 4 descriptor cells are 1.5 keypoint sizes wide each: the window spans 6.
    const double size = patch / 6.0;
    // class_id names the angle's set: the sets share the pixels and their scale pyramid.
    for (std::size_t a = 0; a < angles.size(); ++a)
      kps.emplace_back(cv::Point2f(float(px.x), float(px.y)), float(size), float(angles[a]), 0.f, 0,
                       int(a));
  }
  if (kps.empty()) return out;
  // Upright descriptors (or turned by p.siftAngle): tabletop objects turn about the vertical,
  // which the training views cover, while the camera barely rolls. (Turning each to its
  // dominant orientation was measured: it found fewer objects on the default dataset; objects
  // lying on their side are met by describing the test features at several fixed turns.)
  // Described on the keypoints' neighbourhood only: SIFT builds its scale pyramid (from twice
  // the image size) over whatever it is given, and per cluster of a 640 x 480 view that was
  // most of the features' time. The crop starts on a multiple of 32 pixels so that each octave
  // samples the pixels it sampled on the whole image, and reaches past the largest patch, so
  // the descriptors are the whole image's.
  const cv::Rect around = neighbourhood(in.mask, int(std::ceil(p.maxSiftPatchPx)) + 32, 32);
  const cv::Mat grey = maskedGrey(in, around);
  for (cv::KeyPoint& k : kps)
    k.pt -= cv::Point2f(float(around.x), float(around.y));
  cv::Ptr<cv::SIFT> sift = cv::SIFT::create();
  cv::Mat desc;
  sift->compute(grey, kps, desc);
  // compute() may drop keypoints it cannot describe; the survivors keep their positions.
  std::vector<std::vector<int>> rows(angles.size());
  for (int i = 0; i < int(kps.size()); ++i)
    rows[std::size_t(kps[std::size_t(i)].class_id)].push_back(i);
  for (std::size_t a = 0; a < angles.size(); ++a) {
    Features& f = out[a];
    f.descriptors.create(int(rows[a].size()), desc.cols, desc.type());
    for (std::size_t r = 0; r < rows[a].size(); ++r) {
      const int i = rows[a][r];
      desc.row(i).copyTo(f.descriptors.row(int(r)));
      const cv::Point2f at = kps[std::size_t(i)].pt + cv::Point2f(float(around.x), float(around.y));
      const cv::Point px(cvRound(at.x), cvRound(at.y));
      f.pixels.push_back(px);
      f.points.push_back(pointAt(in.cloud, px));
    }
  }
  return out;
}

Features siftFeatures(const FeatureInput& in, const FeatureParams& p) {
  return std::move(describeSift(in, p, {p.siftAngle})[0]);
}

// Light on a surface (its shading, the exposure) scales its RGB by one factor, and so, through
// the camera's gamma curve (close to a power), its encoded RGB too. The shading-invariant
// descriptor removes that factor before L*a*b*: a* and b* are those of the colour scaled until
// its largest channel is 1 (its hue and saturation at full light), and lightness is kept only as
// the logarithm of L* + 16, which the factor shifts by a constant (L*'s cube root makes L* + 16
// scale with it, for all but the darkest colours). The logarithm's weight, 5, makes a face in
// shadow (a third of the light of a lit face, as in a room lit from one side, and as the
// generator's scenes are) move by about the colour tolerance the detector learns in this space
// (2.5 units); white and black still differ by 10. A colour darker than a quarter of full light
// is scaled up only 4 times (black stays black, without hue): beyond that the sensor's noise, not
// the light, makes its hue (and a dark object's features matched the wrong objects' more often:
// with 10 models in bench_detect, 8 of 27 declarations were wrong, 6 of 26 with the limit).
cv::Mat shadingInvariantLab(const cv::Mat& bgr, const cv::Mat& lab) {
  constexpr float kLightnessWeight = 5.0f;
  constexpr float kDarkest = 0.25f;
  cv::Mat full(bgr.size(), CV_32FC3), fullLab;
  for (int i = 0; i < bgr.rows; ++i) {
    const cv::Vec3f& c = bgr.at<cv::Vec3f>(i);
    full.at<cv::Vec3f>(i) = c / std::max({c[0], c[1], c[2], kDarkest});
  }
  cv::cvtColor(full, fullLab, cv::COLOR_BGR2Lab);
  cv::Mat out(bgr.rows, 3, CV_32F);
  for (int i = 0; i < bgr.rows; ++i) {
    const cv::Vec3f& l = lab.at<cv::Vec3f>(i);
    const cv::Vec3f& f = fullLab.at<cv::Vec3f>(i);
    float* d = out.ptr<float>(i);
    d[0] = kLightnessWeight * std::log((std::max(l[0], 0.0f) + 16.0f) / 100.0f);
    d[1] = f[1], d[2] = f[2];
  }
  return out;
}

Features colorFeatures(const FeatureInput& in, const FeatureParams& p) {
  Features f;
  const std::vector<cv::Point> px = gridPixels(in, p);
  if (px.empty()) return f;
  // The 3 x 3 blur of the mask's pixels needs one pixel around them; the crop's own border is
  // then never read, except at the image's border, where it is the image's.
  const cv::Rect around = neighbourhood(in.mask, 2);
  cv::Mat smooth;
  cv::blur(in.color(around), smooth, cv::Size(3, 3));
  cv::Mat bgr(int(px.size()), 1, CV_32FC3), lab;  // the grid pixels' colours, in [0, 1]
  for (std::size_t i = 0; i < px.size(); ++i) {
    bgr.at<cv::Vec3f>(int(i)) = cv::Vec3f(smooth.at<cv::Vec3b>(px[i] - around.tl())) / 255.0f;
    f.pixels.push_back(px[i]);
    f.points.push_back(pointAt(in.cloud, px[i]));
  }
  cv::cvtColor(bgr, lab, cv::COLOR_BGR2Lab);  // L in [0, 100], a and b about [-127, 127]
  f.descriptors = p.colorSpace == FeatureParams::ColorSpace::Lab
                      ? lab.reshape(1, int(px.size())).clone()
                      : shadingInvariantLab(bgr, lab);
  return f;
}

Features shapeFeatures(const FeatureInput& in, const FeatureParams& p) {
  Features f;
  const std::vector<cv::Point> px = gridPixels(in, p);
  if (px.empty()) return f;
  // Edge points: intensity edges inside the (slightly grown) mask, so the silhouette counts.
  // Outside the mask the grey image is black: its gradients, and so Canny's edges and their
  // hysteresis, end within a few pixels of it.
  const cv::Rect around = neighbourhood(in.mask, 8);
  cv::Mat edges, grown;
  cv::Canny(maskedGrey(in, around), edges, p.edgeLow, p.edgeHigh);
  cv::dilate(in.mask(around), grown, cv::Mat(), cv::Point(-1, -1), 2);
  std::vector<cv::Point> edgePts;
  int seen = 0;
  for (int y = 0; y < edges.rows; ++y)
    for (int x = 0; x < edges.cols; ++x)
      if (edges.at<uchar>(y, x) && grown.at<uchar>(y, x) && seen++ % std::max(1, p.edgeStride) == 0)
        edgePts.emplace_back(x + around.x, y + around.y);
  const int nr = p.shapeRadialBins, na = p.shapeAngularBins;
  const double rMax = p.shapeRadiusMetres, rMin = rMax / 16.0, logSpan = std::log(rMax / rMin);
  f.descriptors = cv::Mat::zeros(int(px.size()), nr * na, CV_32F);
  for (std::size_t i = 0; i < px.size(); ++i) {
    const double z = in.cloud.at<cv::Vec3f>(px[i])[2];
    const double metresPerPx = z / in.camera.fx;
    const double reachPx = rMax / metresPerPx;
    float* h = f.descriptors.ptr<float>(int(i));
    int count = 0;
    for (const cv::Point& e : edgePts) {
      const double dx = e.x - px[i].x, dy = e.y - px[i].y;
      if (std::fabs(dx) > reachPx || std::fabs(dy) > reachPx) continue;
      const double r = std::sqrt(dx * dx + dy * dy) * metresPerPx;
      if (r >= rMax || r == 0) continue;
      const int rb = r < rMin ? 0 : std::min(nr - 1, int(std::log(r / rMin) / logSpan * nr));
      const int ab = std::min(na - 1, int((std::atan2(dy, dx) + kPi) / (2 * kPi) * na));
      h[rb * na + ab] += 1.f;
      ++count;
    }
    if (count > 0)
      for (int b = 0; b < nr * na; ++b)
        h[b] /= float(count);
    f.pixels.push_back(px[i]);
    f.points.push_back(pointAt(in.cloud, px[i]));
  }
  return f;
}

}  // namespace

const char* toString(Modality m) {
  switch (m) {
    case Modality::Sift:
      return "sift";
    case Modality::Color:
      return "color";
    case Modality::Shape:
      return "shape";
  }
  return "?";
}

void Features::append(const Features& other) {
  if (other.size() == 0) return;
  if (descriptors.empty())
    descriptors = other.descriptors.clone();
  else
    cv::vconcat(descriptors, other.descriptors, descriptors);
  points.insert(points.end(), other.points.begin(), other.points.end());
  pixels.insert(pixels.end(), other.pixels.begin(), other.pixels.end());
}

namespace {
void checkInput(const FeatureInput& in) {
  if (in.color.type() != CV_8UC3 || in.cloud.type() != CV_32FC3 || in.mask.type() != CV_8U ||
      in.color.size() != in.cloud.size() || in.mask.size() != in.cloud.size())
    throw Error(
        "features: colour, cloud and mask must be BGR8, XYZ float and 8-bit images of "
        "one size");
}
}  // namespace

std::vector<Features> siftFeaturesAt(const FeatureInput& in, const FeatureParams& p,
                                     const std::vector<double>& angles) {
  checkInput(in);
  return describeSift(in, p, angles);
}

const char* toString(FeatureParams::ColorSpace c) {
  return c == FeatureParams::ColorSpace::Lab ? "lab" : "lab_shading_invariant";
}

FeatureParams::ColorSpace colorSpaceFromString(const std::string& s) {
  for (const auto c :
       {FeatureParams::ColorSpace::Lab, FeatureParams::ColorSpace::ShadingInvariantLab})
    if (s == toString(c)) return c;
  throw std::invalid_argument("unknown colour space \"" + s +
                              "\" (known: lab, lab_shading_invariant)");
}

Features computeFeatures(Modality m, const FeatureInput& in, const FeatureParams& p) {
  checkInput(in);
  switch (m) {
    case Modality::Sift:
      return siftFeatures(in, p);
    case Modality::Color:
      return colorFeatures(in, p);
    case Modality::Shape:
      return shapeFeatures(in, p);
  }
  return {};
}

Features voxelDownsample(const Features& f, double leaf) {
  struct KeyHash {
    std::size_t operator()(const Eigen::Vector3i& k) const {
      return std::size_t(k.x()) * 73856093u ^ std::size_t(k.y()) * 19349663u ^
             std::size_t(k.z()) * 83492791u;
    }
  };
  struct KeyEq {
    bool operator()(const Eigen::Vector3i& a, const Eigen::Vector3i& b) const { return a == b; }
  };
  std::unordered_map<Eigen::Vector3i, int, KeyHash, KeyEq> seen;
  std::vector<int> keep;
  for (int i = 0; i < f.size(); ++i) {
    const Eigen::Vector3i key = (f.points[i] / float(leaf)).array().floor().cast<int>();
    if (seen.emplace(key, i).second) keep.push_back(i);
  }
  Features out;
  out.descriptors.create(int(keep.size()), f.descriptors.cols, CV_32F);
  for (std::size_t j = 0; j < keep.size(); ++j) {
    f.descriptors.row(keep[j]).copyTo(out.descriptors.row(int(j)));
    out.points.push_back(f.points[keep[j]]);
    out.pixels.push_back(f.pixels[keep[j]]);
  }
  return out;
}

void transformPoints(Features& f, const Eigen::Isometry3f& t) {
  for (Eigen::Vector3f& p : f.points)
    p = t * p;
}

}  // namespace gts::detect
