// Why our own decoder for this one case: PCL's reader unpacks the LZF body, transposes its
// field-by-field (SoA) layout into a PCLPointCloud2 point by point, and the view then copies
// that again into its XYZ and colour images - three passes over 5 MB for a 640 x 480 cloud, most
// of a cold view switch. The body is a plain SoA array after decompression, so it is read once
// into the images here; decompression stays PCL's (pcl::lzfDecompress). Every other file, and
// any field layout other than float x y z (+ a 4-byte colour), goes through PCL's reader.
#include "pcd_compressed.h"

#include <pcl/io/lzf.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <vector>

#include "gts/common/error.h"
#include "gts/dataset/plausible.h"

namespace gts::detail {

namespace {

// Index of field `name` in the header, or -1.
int fieldIndex(const PcdHeaderText& h, const char* name) {
  for (std::size_t i = 0; i < h.fields.size(); ++i)
    if (h.fields[i] == name) return int(i);
  return -1;
}

}  // namespace

std::optional<OrganizedCloud> readCompressedXyzRgb(const std::filesystem::path& file,
                                                   const PcdHeaderText& h) {
  if (h.data != "binary_compressed" || h.height <= 1 || h.points != h.width * h.height)
    return std::nullopt;
  const int ix = fieldIndex(h, "x"), iy = fieldIndex(h, "y"), iz = fieldIndex(h, "z");
  if (ix < 0 || iy < 0 || iz < 0) return std::nullopt;
  for (int i : {ix, iy, iz})
    if (h.types[std::size_t(i)] != 'F' || h.sizes[std::size_t(i)] != 4 ||
        h.counts[std::size_t(i)] != 1)
      return std::nullopt;
  int icolor = fieldIndex(h, "rgb");
  if (icolor < 0) icolor = fieldIndex(h, "rgba");
  if (icolor >= 0 && (h.sizes[std::size_t(icolor)] != 4 || h.counts[std::size_t(icolor)] != 1))
    return std::nullopt;  // not a packed colour: PCL's reader says what it is

  // The body: two little-endian uint32 sizes (compressed, unpacked), then the LZF stream.
  std::ifstream in(file, std::ios::binary);
  in.seekg(std::streamoff(h.bodyOffset));
  std::uint32_t sizes[2] = {0, 0};
  in.read(reinterpret_cast<char*>(sizes), sizeof sizes);
  std::vector<char> packed(sizes[0]);
  in.read(packed.data(), std::streamsize(packed.size()));
  if (!in) throw Error(file, "truncated: the compressed body cannot be read in full");
  std::vector<char> body(sizes[1]);
  const unsigned unpacked =
      sizes[1] == 0 ? 0 : pcl::lzfDecompress(packed.data(), sizes[0], body.data(), sizes[1]);
  if (unpacked != sizes[1])
    throw Error(file, "corrupt compressed body: it unpacks to " + std::to_string(unpacked) +
                          " bytes, not the " + std::to_string(sizes[1]) + " its header gives");

  // Field k's values for all points lie together, in header order.
  const std::size_t n = std::size_t(h.points);
  std::vector<std::size_t> start(h.fields.size(), 0);
  for (std::size_t k = 1; k < h.fields.size(); ++k)
    start[k] = start[k - 1] + n * std::size_t(h.sizes[k - 1]) * std::size_t(h.counts[k - 1]);
  const auto column = [&](int k) { return body.data() + start[std::size_t(k)]; };
  const char *xs = column(ix), *ys = column(iy), *zs = column(iz);
  const auto* colours =
      icolor >= 0 ? reinterpret_cast<const std::uint8_t*>(column(icolor)) : nullptr;

  OrganizedCloud out;
  const int rows = int(h.height), cols = int(h.width);
  out.xyz.create(rows, cols, CV_32FC3);
  if (colours) out.color.create(rows, cols, CV_8UC3);
  auto* xyz = reinterpret_cast<cv::Vec3f*>(out.xyz.data);  // continuous: just created
  auto* bgr = colours ? reinterpret_cast<cv::Vec3b*>(out.color.data) : nullptr;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (std::size_t i = 0; i < n; ++i) {
    float p[3];
    std::memcpy(&p[0], xs + 4 * i, 4);
    std::memcpy(&p[1], ys + 4 * i, 4);
    std::memcpy(&p[2], zs + 4 * i, 4);
    // As the PCL path does: a point a kilometre away is corrupt and counts as no measurement.
    if (std::abs(p[0]) <= kMaxPlausibleDistance && std::abs(p[1]) <= kMaxPlausibleDistance &&
        std::abs(p[2]) <= kMaxPlausibleDistance)
      xyz[i] = cv::Vec3f(p[0], p[1], p[2]);
    else
      xyz[i] = cv::Vec3f(nan, nan, nan);
    // Packed colour: bytes B, G, R, A in memory, whether the field is typed F or U.
    if (bgr) bgr[i] = cv::Vec3b(colours[4 * i], colours[4 * i + 1], colours[4 * i + 2]);
  }
  return out;
}

}  // namespace gts::detail
