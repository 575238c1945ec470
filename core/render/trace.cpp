// Casting the primary rays of one tile as Embree ray packets and writing the hits out.
#include <algorithm>
#include <iterator>
#include <limits>

#include "render_impl.h"

#if defined(__SSE__) || defined(__x86_64__)
#include <xmmintrin.h>
#define GTS_RENDER_HAVE_MXCSR 1
#endif

namespace gts::render_detail {

namespace {

// A packet of N rays covers a kW x (N / kW) block of pixels: neighbouring rays traverse the
// same BVH nodes, which is what makes packets fast.
template <int N>
struct Packet;
template <>
struct Packet<4> {
  using RayHit = RTCRayHit4;
  static constexpr int kW = 2;
  static void intersect(const int* valid, RTCScene s, RTCIntersectContext* c, RayHit* r) {
    rtcIntersect4(valid, s, c, r);
  }
};
template <>
struct Packet<8> {
  using RayHit = RTCRayHit8;
  static constexpr int kW = 4;
  static void intersect(const int* valid, RTCScene s, RTCIntersectContext* c, RayHit* r) {
    rtcIntersect8(valid, s, c, r);
  }
};
template <>
struct Packet<16> {
  using RayHit = RTCRayHit16;
  static constexpr int kW = 4;
  static void intersect(const int* valid, RTCScene s, RTCIntersectContext* c, RayHit* r) {
    rtcIntersect16(valid, s, c, r);
  }
};

// Embree asks for flush-to-zero and denormals-are-zero on every tracing thread (denormals are
// very slow in its kernels). Set them for the scope of the work, then give the caller's thread
// its own mode back.
class FastFloatScope {
 public:
#ifdef GTS_RENDER_HAVE_MXCSR
  // 0x8040 = flush-to-zero (bit 15) | denormals-are-zero (bit 6).
  FastFloatScope() : saved_(_mm_getcsr()) {
    _mm_setcsr(saved_ | 0x8040u);
  }
  ~FastFloatScope() {
    _mm_setcsr(saved_);
  }

 private:
  unsigned saved_;
#endif
};

// Fills one packet of rays for the kW x kH pixel block whose column and row directions start at
// dx and dy; lanes at or beyond (w, h) lie outside the image and are masked off. One loop per
// field over constants or short runs, so the compiler emits whole-vector stores (the scalar
// per-lane version cost a quarter of the frame).
template <int kW, int kH, typename RayHit>
inline void setupPacket(RayHit& rh, int* valid, const float* dx, const float* dy, int w, int h) {
  constexpr int N = kW * kH;
  for (int j = 0; j < kH; ++j) {
    for (int i = 0; i < kW; ++i) {
      rh.ray.dir_x[j * kW + i] = dx[i];
      rh.ray.dir_y[j * kW + i] = dy[j];
      valid[j * kW + i] = i < w && j < h ? -1 : 0;
    }
  }
  auto fill = [](auto& lanes, auto value) { std::fill(std::begin(lanes), std::end(lanes), value); };
  fill(rh.ray.org_x, 0.f);
  fill(rh.ray.org_y, 0.f);
  fill(rh.ray.org_z, 0.f);
  fill(rh.ray.dir_z, 1.f);  // so the hit distance t is the camera-frame depth z
  fill(rh.ray.tnear, 0.f);
  fill(rh.ray.tfar, std::numeric_limits<float>::infinity());
  fill(rh.ray.time, 0.f);
  fill(rh.ray.mask, ~0u);
  fill(rh.ray.flags, 0u);
  fill(rh.hit.geomID, RTC_INVALID_GEOMETRY_ID);
  fill(rh.hit.instID[0], RTC_INVALID_GEOMETRY_ID);
  for (int k = 0; k < N; ++k)
    rh.ray.id[k] = unsigned(k);
}

// Writes the kW x kH block of pixels at (px, py) from the packet's hits, clipped to w x h. The
// output images are allocated uninitialised and every pixel is written exactly once here, misses
// included: a separate fill pass would touch each image twice. Row by row and option by option,
// so the depth and id loops are short branch-free runs.
template <int kW, int kH, typename RayHit>
void writePacket(const RayHit& rh, const Frame& f, int px, int py, int w, int h) {
  const RenderOptions& o = f.options;
  RenderOutput& out = *f.out;
  const int rows = std::min(kH, h), cols = std::min(kW, w);
  for (int j = 0; j < rows; ++j) {
    const int v = py + j;
    const int k0 = j * kW;
    if (o.depth) {
      float* depth = out.depth.ptr<float>(v) + px;
      for (int i = 0; i < cols; ++i) {
        const bool hit = rh.hit.geomID[k0 + i] != RTC_INVALID_GEOMETRY_ID;
        depth[i] = hit ? rh.ray.tfar[k0 + i] : 0.f;
      }
    }
    if (o.instanceId) {
      int* id = out.instanceId.ptr<int>(v) + px;
      for (int i = 0; i < cols; ++i) {
        const bool hit = rh.hit.geomID[k0 + i] != RTC_INVALID_GEOMETRY_ID;
        id[i] = hit ? int(rh.hit.instID[0][k0 + i]) : -1;
      }
    }
    if (!o.normals && !o.color) continue;
    for (int i = 0; i < cols; ++i) {
      const int k = k0 + i, u = px + i;
      if (rh.hit.geomID[k] == RTC_INVALID_GEOMETRY_ID) {
        if (o.normals) out.normals.ptr<cv::Vec3f>(v)[u] = cv::Vec3f(0, 0, 0);
        if (o.color) out.color.ptr<cv::Vec3b>(v)[u] = cv::Vec3b(0, 0, 0);
        continue;
      }
      const PlacedInstance& placed = f.instances[rh.hit.instID[0][k]];
      if (o.normals) {
        const Eigen::Vector3f dir(rh.ray.dir_x[k], rh.ray.dir_y[k], 1.f);
        const Eigen::Vector3f n =
            shadeNormal(placed, rh.hit.primID[k], rh.hit.u[k], rh.hit.v[k], dir);
        out.normals.ptr<cv::Vec3f>(v)[u] = cv::Vec3f(n.x(), n.y(), n.z());
      }
      if (o.color) {
        out.color.ptr<cv::Vec3b>(v)[u] =
            shadeColor(*placed.entry, rh.hit.primID[k], rh.hit.u[k], rh.hit.v[k]);
      }
    }
  }
}

template <int N>
void traceTile(const Frame& f, int tile) {
  using P = Packet<N>;
  constexpr int kW = P::kW, kH = N / kW;
  static_assert(Frame::kTile % kW == 0 && Frame::kTile % kH == 0, "tile must hold whole packets");
  const int x0 = (tile % f.tilesX()) * Frame::kTile, y0 = (tile / f.tilesX()) * Frame::kTile;
  const int x1 = std::min(x0 + Frame::kTile, f.width), y1 = std::min(y0 + Frame::kTile, f.height);
  // Padded to whole tiles by render(), so a packet never reads past the ends.
  const float* dirX = f.dirX.data();
  const float* dirY = f.dirY.data();

  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;  // primary rays from one origin

  for (int py = y0; py < y1; py += kH) {
    for (int px = x0; px < x1; px += kW) {
      alignas(64) int valid[N];
      typename P::RayHit rh;
      setupPacket<kW, kH>(rh, valid, dirX + px, dirY + py, x1 - px, y1 - py);
      P::intersect(valid, f.scene, &context, &rh);
      writePacket<kW, kH>(rh, f, px, py, x1 - px, y1 - py);
    }
  }
}

}  // namespace

void traceTiles(const Frame& frame, std::atomic<int>& nextTile) noexcept {
  [[maybe_unused]] FastFloatScope fastFloat;
  const int count = frame.tileCount();
  for (int tile = nextTile.fetch_add(1); tile < count; tile = nextTile.fetch_add(1)) {
    switch (frame.packetSize) {
      case 16:
        traceTile<16>(frame, tile);
        break;
      case 8:
        traceTile<8>(frame, tile);
        break;
      default:
        traceTile<4>(frame, tile);
        break;
    }
  }
}

}  // namespace gts::render_detail
