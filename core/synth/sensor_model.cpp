#include "gts/synth/sensor_model.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <opencv2/imgproc.hpp>

#include "gts/common/error.h"

namespace gts::synth {

SensorModel SensorModel::clean() {
  SensorModel s;
  s.subpixel = 0;  // no quantization
  s.minRange = 0;
  s.maxRange = 1e9;
  s.disparitySigma = s.signalLoss = 0;
  s.grazingDeg = 90;
  s.edgeJump = 0;  // no loss at edges
  s.projectorShadow = false;
  s.holeShare = 0;
  s.dropout = 0;
  return s;
}

SensorModel SensorModel::byName(const std::string& name) {
  if (name == "kinect") return kinect();
  if (name == "clean") return clean();
  throw Error("unknown sensor model '" + name + "' (expected kinect or clean)");
}

double quantizeDepth(double z, const SensorModel& s) {
  if (s.subpixel <= 0) return z;
  const double bf = s.baseline * s.disparityFocal;
  const double d = std::round(bf / z * s.subpixel) / s.subpixel;
  return d > 0 ? bf / d : 0.0;
}

namespace {

constexpr double kPi = 3.14159265358979323846;

// Standard normal draws; Box-Muller yields them in pairs, both halves are used.
class Gauss {
 public:
  explicit Gauss(Rng& rng) : rng_(rng) {}
  double operator()() {
    if (haveSpare_) {
      haveSpare_ = false;
      return spare_;
    }
    const double u1 = 1.0 - rng_.uniform(), u2 = rng_.uniform();
    const double r = std::sqrt(-2.0 * std::log(u1)), a = 2 * kPi * u2;
    spare_ = r * std::sin(a);
    haveSpare_ = true;
    return r * std::cos(a);
  }

 private:
  Rng& rng_;
  bool haveSpare_ = false;
  double spare_ = 0;
};

// A smooth random field of zero mean and unit variance whose features are about `scale`
// pixels across: white noise on a coarse grid, upsampled bicubically.
cv::Mat smoothField(int w, int h, double scale, Gauss& gauss) {
  const double cell = std::max(1.0, scale);
  const int gw = int(std::ceil(w / cell)) + 3, gh = int(std::ceil(h / cell)) + 3;
  cv::Mat grid(gh, gw, CV_32F);
  for (int y = 0; y < gh; ++y)
    for (int x = 0; x < gw; ++x)
      grid.at<float>(y, x) = float(gauss());
  cv::Mat up;
  cv::resize(grid, up, cv::Size(int(gw * cell), int(gh * cell)), 0, 0, cv::INTER_CUBIC);
  cv::Mat field = up(cv::Rect(int(cell), int(cell), w, h)).clone();
  cv::Scalar mean, sd;
  cv::meanStdDev(field, mean, sd);
  field = (field - mean[0]) / std::max(1e-6, sd[0]);
  return field;
}

// The level a unit normal value exceeds with probability p (bisection on erfc: called once
// per view, so a closed-form approximation would buy nothing).
double upperQuantile(double p) {
  double lo = -10, hi = 10;
  for (int i = 0; i < 80; ++i) {
    const double mid = 0.5 * (lo + hi);
    (0.5 * std::erfc(mid / std::sqrt(2.0)) > p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// Pixels lost at depth discontinuities (both sides), so silhouettes are ragged like a real
// structured-light sensor's. A missing neighbour (nothing hit) counts as infinitely far.
cv::Mat edgeLoss(const cv::Mat& z, double edgeJump) {
  const int w = z.cols, h = z.rows;
  cv::Mat lost(h, w, CV_8U, cv::Scalar(0));
  if (edgeJump <= 0) return lost;
  auto far = [](float v) { return v > 0 ? v : 1e9f; };
  for (int y = 0; y < h; ++y) {
    const float* row = z.ptr<float>(y);
    for (int x = 0; x < w; ++x) {
      const float a = row[x];
      if (a <= 0) continue;
      const float thr = static_cast<float>(edgeJump) * a;
      const float right = x + 1 < w ? far(row[x + 1]) : a;
      const float down = y + 1 < h ? far(z.ptr<float>(y + 1)[x]) : a;
      if (std::fabs(right - a) > thr) {
        lost.at<uchar>(y, x) = 1;
        if (x + 1 < w) lost.at<uchar>(y, x + 1) = 1;
      }
      if (std::fabs(down - a) > thr) {
        lost.at<uchar>(y, x) = 1;
        if (y + 1 < h) lost.at<uchar>(y + 1, x) = 1;
      }
    }
  }
  return lost;
}

// Pixels the projector cannot see. The projector sits `baseline` to the camera's +x, so the
// point at pixel x with disparity d = baseline * fx / z appears in the projector's image at
// x - d. Scanning a row right to left, a point is hidden from the projector when a point to its
// right already reached its projector column or beyond (the ordering constraint of rectified
// stereo): the background left of a foreground edge, as wide as the disparity step.
cv::Mat projectorShadow(const cv::Mat& z, const CameraIntrinsics& k, double baseline) {
  const int w = z.cols, h = z.rows;
  cv::Mat shadow(h, w, CV_8U, cv::Scalar(0));
  const double bf = baseline * k.fx;
  for (int y = 0; y < h; ++y) {
    const float* row = z.ptr<float>(y);
    uchar* sh = shadow.ptr<uchar>(y);
    double minU = std::numeric_limits<double>::infinity();
    for (int x = w - 1; x >= 0; --x) {
      if (row[x] <= 0) continue;
      const double u = x - bf / row[x];
      if (u >= minU)
        sh[x] = 1;
      else
        minU = u;
    }
  }
  return shadow;
}

}  // namespace

cv::Mat simulateDepth(const RenderOutput& clean, const CameraIntrinsics& k, const SensorModel& s,
                      Rng& rng) {
  const cv::Mat& z = clean.depth;
  const int w = z.cols, h = z.rows;
  cv::Mat out(h, w, CV_32F, cv::Scalar(0));
  const cv::Mat lost = edgeLoss(z, s.edgeJump);
  const cv::Mat shadow =
      s.projectorShadow ? projectorShadow(z, k, s.baseline) : cv::Mat(h, w, CV_8U, cv::Scalar(0));
  Gauss gauss(rng);
  const bool noisy = s.disparitySigma > 0 || s.signalLoss > 0;
  const double bf = s.baseline * s.disparityFocal;
  const double c = noisy ? std::clamp(s.correlatedShare, 0.0, 1.0) : 0.0;
  const cv::Mat correlated =
      c > 0 ? smoothField(w, h, s.correlationPx, gauss) : cv::Mat(h, w, CV_32F, cv::Scalar(0));
  const double whiteWeight = std::sqrt(1 - c), correlatedWeight = std::sqrt(c);
  const bool holes = s.holeShare > 0;
  const cv::Mat holeField =
      holes ? smoothField(w, h, s.holeSizePx, gauss) : cv::Mat(h, w, CV_32F, cv::Scalar(0));
  const double holeLevel = holes ? upperQuantile(s.holeShare) : 0.0;
  const double cosGrazing = std::cos(s.grazingDeg * kPi / 180.0);
  const double grazingStart = s.grazingStartDeg * kPi / 180.0;
  const double grazingSpan = std::max(1e-6, s.grazingDeg * kPi / 180.0 - grazingStart);
  const bool albedo = !clean.color.empty() && clean.color.size() == z.size();
  for (int y = 0; y < h; ++y) {
    const float* zr = z.ptr<float>(y);
    const cv::Vec3f* nr = clean.normals.empty() ? nullptr : clean.normals.ptr<cv::Vec3f>(y);
    const cv::Vec3b* cr = albedo ? clean.color.ptr<cv::Vec3b>(y) : nullptr;
    const float* corr = correlated.ptr<float>(y);
    const float* hole = holeField.ptr<float>(y);
    float* o = out.ptr<float>(y);
    const uchar* lr = lost.ptr<uchar>(y);
    const uchar* sr = shadow.ptr<uchar>(y);
    for (int x = 0; x < w; ++x) {
      // Random values are drawn only where they are used; which pixels draw depends only on
      // the clean render, so the stream stays deterministic.
      const double zc = zr[x];
      if (zc <= 0 || lr[x] || sr[x] || zc < s.minRange || zc > s.maxRange) continue;
      double cosTheta = 1;
      if (nr) {
        const Eigen::Vector3d ray((x - k.cx) / k.fx, (y - k.cy) / k.fy, 1.0);
        const Eigen::Vector3d n(nr[x][0], nr[x][1], nr[x][2]);
        const double nn = ray.norm() * n.norm();
        if (nn > 0) {
          cosTheta = std::min(1.0, std::fabs(n.dot(ray)) / nn);
          if (cosTheta < cosGrazing) continue;
        }
      }
      if (holes) {
        double level = holeLevel;
        if (cr) {
          const double lum = 0.114 * cr[x][0] + 0.587 * cr[x][1] + 0.299 * cr[x][2];
          level -= s.darkBoost * std::clamp((s.darkLevel - lum) / s.darkLevel, 0.0, 1.0);
        }
        const double theta = std::acos(cosTheta);
        level -= s.grazingBoost * std::clamp((theta - grazingStart) / grazingSpan, 0.0, 1.0);
        if (hole[x] > level) continue;
      }
      if (s.dropout > 0 && rng.uniform() < s.dropout) continue;
      if (!noisy) {
        o[x] = static_cast<float>(quantizeDepth(zc, s));
        continue;
      }
      const double loss = s.signalLoss * zc * zc / std::max(cosTheta, 1e-3);
      const double sigma =
          std::sqrt(s.disparitySigma * s.disparitySigma + loss * loss) * zc * zc / bf;
      const double e = sigma * (whiteWeight * gauss() + correlatedWeight * corr[x]);
      o[x] = static_cast<float>(quantizeDepth(zc + e, s));
    }
  }
  return out;
}

cv::Mat shadeColor(const RenderOutput& clean, const Eigen::Vector3d& lightInCamera,
                   const SensorModel& s, double exposure, const cv::Vec3b& background,
                   bool noisyBackground, Rng& rng) {
  const int w = clean.color.cols, h = clean.color.rows;
  cv::Mat out(h, w, CV_8UC3);
  const Eigen::Vector3f l = lightInCamera.cast<float>().normalized();
  // Cheap approximately normal values: the sum of the four 16-bit uniforms of one 64-bit draw,
  // variance matched (colour noise needs no exact tails and is drawn 4 times per pixel).
  auto approxNormal = [&rng]() {
    const std::uint64_t r = rng.next();
    const double sum = double(r & 0xffff) + double((r >> 16) & 0xffff) +
                       double((r >> 32) & 0xffff) + double(r >> 48);
    return (sum * (1.0 / 65536.0) - 2.0) * 1.7320508;
  };

  for (int y = 0; y < h; ++y) {
    const cv::Vec3b* c = clean.color.ptr<cv::Vec3b>(y);
    const float* z = clean.depth.ptr<float>(y);
    const cv::Vec3f* n = clean.normals.empty() ? nullptr : clean.normals.ptr<cv::Vec3f>(y);
    cv::Vec3b* o = out.ptr<cv::Vec3b>(y);
    for (int x = 0; x < w; ++x) {
      if (z[x] <= 0 && !noisyBackground) {
        o[x] = background;
        continue;
      }
      const double gain = 1.0 + s.gainSigma * approxNormal();
      double shade = 1.0;
      cv::Vec3b albedo = background;
      if (z[x] > 0) {
        albedo = c[x];
        float lambert = 1.0f;
        if (n) lambert = std::max(0.0f, n[x][0] * l.x() + n[x][1] * l.y() + n[x][2] * l.z());
        shade = s.ambient + s.diffuse * lambert;
      }
      for (int ch = 0; ch < 3; ++ch)
        o[x][ch] = cv::saturate_cast<uchar>(albedo[ch] * shade * exposure * gain +
                                            s.readNoise * approxNormal());
    }
  }
  return out;
}

}  // namespace gts::synth
