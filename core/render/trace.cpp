// Casting the primary rays of one tile as Embree ray packets and writing the hits out.
#include <algorithm>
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
  FastFloatScope() : saved_(_mm_getcsr()) { _mm_setcsr(saved_ | 0x8040u); }  // FTZ | DAZ
  ~FastFloatScope() { _mm_setcsr(saved_); }

 private:
  unsigned saved_;
#endif
};

template <int N>
void traceTile(const Frame& f, int tile) {
  using P = Packet<N>;
  constexpr int kW = P::kW, kH = N / kW;
  static_assert(Frame::kTile % kW == 0 && Frame::kTile % kH == 0, "tile must hold whole packets");
  const int x0 = (tile % f.tilesX()) * Frame::kTile, y0 = (tile / f.tilesX()) * Frame::kTile;
  const int x1 = std::min(x0 + Frame::kTile, f.width), y1 = std::min(y0 + Frame::kTile, f.height);
  const RenderOptions& o = f.options;
  RenderOutput& out = *f.out;
  const bool shade = o.normals || o.color;

  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;  // primary rays from one origin

  for (int py = y0; py < y1; py += kH) {
    for (int px = x0; px < x1; px += kW) {
      alignas(64) int valid[N];
      typename P::RayHit rh;
      for (int k = 0; k < N; ++k) {
        const int u = px + k % kW, v = py + k / kW;
        const bool inside = u < x1 && v < y1;  // the image edge may cut a packet
        valid[k] = inside ? -1 : 0;
        rh.ray.org_x[k] = rh.ray.org_y[k] = rh.ray.org_z[k] = 0.f;
        rh.ray.dir_x[k] = inside ? f.dirX[std::size_t(u)] : 0.f;
        rh.ray.dir_y[k] = inside ? f.dirY[std::size_t(v)] : 0.f;
        rh.ray.dir_z[k] = 1.f;  // so the hit distance t is the camera-frame depth z
        rh.ray.tnear[k] = 0.f;
        rh.ray.tfar[k] = std::numeric_limits<float>::infinity();
        rh.ray.time[k] = 0.f;
        rh.ray.mask[k] = ~0u;
        rh.ray.id[k] = unsigned(k);
        rh.ray.flags[k] = 0;
        rh.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
        rh.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
      }
      P::intersect(valid, f.scene, &context, &rh);

      for (int k = 0; k < N; ++k) {
        if (!valid[k] || rh.hit.geomID[k] == RTC_INVALID_GEOMETRY_ID) continue;
        const int u = px + k % kW, v = py + k / kW;
        const unsigned instance = rh.hit.instID[0][k];
        if (o.depth) out.depth.ptr<float>(v)[u] = rh.ray.tfar[k];
        if (o.instanceId) out.instanceId.ptr<int>(v)[u] = int(instance);
        if (!shade) continue;
        const PlacedInstance& placed = f.instances[instance];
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
