#include "gts/synth/sensor_model.h"

#include <algorithm>
#include <cmath>

namespace gts::synth {

double quantizeDepth(double z, const SensorModel& s) {
  const double bf = s.baseline * s.disparityFocal;
  const double d = std::round(bf / z * s.subpixel) / s.subpixel;
  return d > 0 ? bf / d : 0.0;
}

cv::Mat simulateDepth(const RenderOutput& clean, const CameraIntrinsics& k, const SensorModel& s,
                      Rng& rng) {
  const cv::Mat& z = clean.depth;
  const int w = z.cols, h = z.rows;
  cv::Mat out(h, w, CV_32F, cv::Scalar(0));
  // Pixels lost at depth discontinuities (both sides), so silhouettes are ragged like a real
  // structured-light sensor's. A missing neighbour (nothing hit) counts as infinitely far.
  cv::Mat lost(h, w, CV_8U, cv::Scalar(0));
  auto far = [](float v) { return v > 0 ? v : 1e9f; };
  for (int y = 0; y < h; ++y) {
    const float* row = z.ptr<float>(y);
    for (int x = 0; x < w; ++x) {
      const float a = row[x];
      if (a <= 0) continue;
      const float thr = static_cast<float>(s.edgeJump) * a;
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
  // Box-Muller yields normals in pairs; use both halves (half the log/sqrt/cos work).
  bool haveSpare = false;
  double spare = 0;
  auto gauss = [&]() {
    if (haveSpare) {
      haveSpare = false;
      return spare;
    }
    const double u1 = 1.0 - rng.uniform(), u2 = rng.uniform();
    const double r = std::sqrt(-2.0 * std::log(u1)), a = 6.283185307179586 * u2;
    spare = r * std::sin(a);
    haveSpare = true;
    return r * std::cos(a);
  };
  const double cosGrazing = std::cos(s.grazingDeg * 3.14159265358979323846 / 180.0);
  for (int y = 0; y < h; ++y) {
    const float* zr = z.ptr<float>(y);
    const cv::Vec3f* nr = clean.normals.empty() ? nullptr : clean.normals.ptr<cv::Vec3f>(y);
    float* o = out.ptr<float>(y);
    const uchar* lr = lost.ptr<uchar>(y);
    for (int x = 0; x < w; ++x) {
      // Random values are drawn only where they are used; which pixels draw depends only on
      // the clean render, so the stream stays deterministic.
      const double zc = zr[x];
      if (zc <= 0) continue;
      if (lr[x]) {
        // Left of a foreground edge the background often loses one more pixel, like the
        // projector's shadow of a real structured-light sensor.
        const bool foregroundRight =
            x + 1 < w && zr[x + 1] > 0 && zr[x + 1] < zc * (1 - s.edgeJump);
        if (x > 0 && foregroundRight && rng.uniform() < s.edgeShadow) o[x - 1] = 0;
        continue;
      }
      if (rng.uniform() < s.dropout || zc < s.minRange || zc > s.maxRange) continue;
      if (nr) {
        const Eigen::Vector3d ray((x - k.cx) / k.fx, (y - k.cy) / k.fy, 1.0);
        const Eigen::Vector3d n(nr[x][0], nr[x][1], nr[x][2]);
        if (std::fabs(n.dot(ray)) < cosGrazing * ray.norm() * n.norm()) continue;
      }
      const double sigma = s.sigma0 + s.sigma2 * (zc - 0.4) * (zc - 0.4);
      o[x] = static_cast<float>(quantizeDepth(zc + sigma * gauss(), s));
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
