// PCD files through PCL's own reader and writer, converted to and from OpenCV matrices here so
// that no PCL type leaves core/io. The cloud is read as a PCLPointCloud2 (not a typed
// pcl::PointCloud) so that the fields can be checked and any x/y/z/rgb(a) layout accepted.
#include "gts/io/pcd_io.h"

#include <pcl/PCLPointCloud2.h>
#include <pcl/io/pcd_io.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <exception>
#include <limits>

#include "gts/common/error.h"
#include "gts/dataset/plausible.h"
#include "gts/io/atomic_file.h"
#include "pcd_ascii.h"
#include "pcd_compressed.h"
#include "pcd_header.h"

namespace fs = std::filesystem;

namespace gts {
namespace {

const pcl::PCLPointField* findField(const pcl::PCLPointCloud2& cloud, const std::string& name) {
  for (const auto& f : cloud.fields)
    if (f.name == name) return &f;
  return nullptr;
}

std::string fieldList(const pcl::PCLPointCloud2& cloud) {
  std::string s;
  for (const auto& f : cloud.fields)
    s += (s.empty() ? "" : " ") + f.name;
  return s.empty() ? "none" : s;
}

template <typename T>
double as(const std::uint8_t* p) {
  T v;
  std::memcpy(&v, p, sizeof v);
  return static_cast<double>(v);
}

double scalarAt(const std::uint8_t* p, std::uint8_t type) {
  switch (type) {
    case pcl::PCLPointField::INT8:
      return as<std::int8_t>(p);
    case pcl::PCLPointField::UINT8:
      return as<std::uint8_t>(p);
    case pcl::PCLPointField::INT16:
      return as<std::int16_t>(p);
    case pcl::PCLPointField::UINT16:
      return as<std::uint16_t>(p);
    case pcl::PCLPointField::INT32:
      return as<std::int32_t>(p);
    case pcl::PCLPointField::UINT32:
      return as<std::uint32_t>(p);
    case pcl::PCLPointField::FLOAT32:
      return as<float>(p);
    case pcl::PCLPointField::INT64:
      return as<std::int64_t>(p);
    case pcl::PCLPointField::UINT64:
      return as<std::uint64_t>(p);
    case pcl::PCLPointField::FLOAT64:
      return as<double>(p);
    default:
      return std::numeric_limits<double>::quiet_NaN();
  }
}

// Loads the whole file and checks what every reader here relies on: the points the header
// promises are all there. The header and body size are checked by us first (PCL crashes on some
// bad files); PCL then reports some failures by return code and some by exception.
// An ASCII body read by our own reader (see pcd_ascii.h), laid out as PCL would lay it out.
pcl::PCLPointCloud2 asciiCloud(const fs::path& file, const detail::PcdHeaderText& h) {
  detail::PcdAsciiBody body = detail::readPcdAsciiBody(file, h);
  pcl::PCLPointCloud2 cloud;
  cloud.width = std::uint32_t(h.width);
  cloud.height = std::uint32_t(h.height);
  std::uint32_t offset = 0;
  for (std::size_t i = 0; i < h.fields.size(); ++i) {
    pcl::PCLPointField f;
    f.name = h.fields[i];
    f.offset = offset;
    f.datatype = std::uint8_t(pcl::getFieldType(h.sizes[i], h.types[i]));
    f.count = std::uint32_t(h.counts[i]);
    cloud.fields.push_back(f);
    offset += std::uint32_t(h.sizes[i] * h.counts[i]);
  }
  cloud.point_step = offset;
  cloud.row_step = offset * cloud.width;
  cloud.is_dense = body.dense;
  cloud.data = std::move(body.data);
  return cloud;
}

// Loads the whole file and checks what every reader here relies on: the points the header
// promises are all there. The header and body size are checked by us first (PCL crashes on some
// bad files); PCL then reports some failures by return code and some by exception.
pcl::PCLPointCloud2 loadCloud(const fs::path& file) {
  const detail::PcdHeaderText header = detail::parsePcdHeader(file);
  if (header.data == "ascii") return asciiCloud(file, header);
  detail::checkPcdBody(file, header);
  pcl::PCLPointCloud2 cloud;
  Eigen::Vector4f origin;
  Eigen::Quaternionf orientation;
  int version = 0;
  int rc = -1;
  try {
    pcl::PCDReader reader;
    rc = reader.read(file.string(), cloud, origin, orientation, version);
  } catch (const std::exception& e) {
    throw Error(file, std::string("cannot be read as a PCD file: ") + e.what());
  }
  if (rc < 0) throw Error(file, "cannot be read as a PCD file (truncated, corrupt or not PCD)");
  const std::size_t n = std::size_t(cloud.width) * cloud.height;
  if (cloud.data.size() < n * cloud.point_step)
    throw Error(file,
                "truncated: the header promises " + std::to_string(n) +
                    " points but the data holds " +
                    std::to_string(cloud.point_step ? cloud.data.size() / cloud.point_step : 0));
  return cloud;
}

void requireXyz(const pcl::PCLPointCloud2& cloud, const fs::path& file) {
  for (const char* name : {"x", "y", "z"})
    if (!findField(cloud, name))
      throw Error(file,
                  std::string("has no '") + name + "' field (fields: " + fieldList(cloud) + ")");
}

const pcl::PCLPointField* colorField(const pcl::PCLPointCloud2& cloud) {
  for (const char* name : {"rgb", "rgba"}) {
    const auto* f = findField(cloud, name);
    // Packed colour: 4 bytes B, G, R, A in memory whether the field is typed F or U.
    if (f && pcl::getFieldSize(f->datatype) == 4) return f;
  }
  return nullptr;
}

// Converts point i (row-major) of `cloud` into the pixel at the same index of xyz/color.
OrganizedCloud toMats(const pcl::PCLPointCloud2& cloud, int rows, int cols) {
  OrganizedCloud out;
  out.xyz.create(rows, cols, CV_32FC3);
  const pcl::PCLPointField* f[3] = {findField(cloud, "x"), findField(cloud, "y"),
                                    findField(cloud, "z")};
  const pcl::PCLPointField* rgb = colorField(cloud);
  if (rgb) out.color.create(rows, cols, CV_8UC3);
  const std::size_t n = std::size_t(rows) * cols;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint8_t* p = cloud.data.data() + i * cloud.point_step;
    cv::Vec3f& q = out.xyz.at<cv::Vec3f>(int(i / cols), int(i % cols));
    for (int k = 0; k < 3; ++k)
      q[k] = float(scalarAt(p + f[k]->offset, f[k]->datatype));
    // No sensor of a tabletop scene measures a point a kilometre away: such a point (x = 3e38,
    // say) is corrupt and counts as no measurement, as a NaN does.
    if (!(std::abs(q[0]) <= kMaxPlausibleDistance && std::abs(q[1]) <= kMaxPlausibleDistance &&
          std::abs(q[2]) <= kMaxPlausibleDistance))
      q = cv::Vec3f::all(std::numeric_limits<float>::quiet_NaN());
    if (rgb) {
      const std::uint8_t* c = p + rgb->offset;
      out.color.at<cv::Vec3b>(int(i / cols), int(i % cols)) = cv::Vec3b(c[0], c[1], c[2]);
    }
  }
  return out;
}

}  // namespace

OrganizedCloud readOrganizedPcd(const fs::path& file) {
  {
    // A Kinect cloud (compressed float x y z + colour) is decoded directly, without PCL's
    // intermediate copies (pcd_compressed.cpp says why).
    const detail::PcdHeaderText header = detail::parsePcdHeader(file);
    if (header.data == "binary_compressed") {
      detail::checkPcdBody(file, header);
      if (auto fast = detail::readCompressedXyzRgb(file, header)) return std::move(*fast);
    }
  }
  const pcl::PCLPointCloud2 cloud = loadCloud(file);
  requireXyz(cloud, file);
  if (cloud.height <= 1)
    throw Error(file, "not an organized cloud (height " + std::to_string(cloud.height) +
                          ", width " + std::to_string(cloud.width) +
                          "): a view needs one point per pixel");
  return toMats(cloud, int(cloud.height), int(cloud.width));
}

OrganizedCloud readPcdPoints(const fs::path& file) {
  const pcl::PCLPointCloud2 cloud = loadCloud(file);
  requireXyz(cloud, file);
  const OrganizedCloud all = toMats(cloud, int(cloud.width * cloud.height), 1);
  OrganizedCloud out;
  out.xyz.create(0, 1, CV_32FC3);
  if (!all.color.empty()) out.color.create(0, 1, CV_8UC3);
  for (int i = 0; i < all.xyz.rows; ++i) {
    const cv::Vec3f& p = all.xyz.at<cv::Vec3f>(i, 0);
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2])) continue;
    out.xyz.push_back(p);
    if (!all.color.empty()) out.color.push_back(all.color.at<cv::Vec3b>(i, 0));
  }
  return out;
}

PcdHeader readPcdHeader(const fs::path& file) {
  const detail::PcdHeaderText text = detail::parsePcdHeader(file);
  PcdHeader h;
  h.width = int(text.width);
  h.height = int(text.height);
  h.fields = text.fields;
  return h;
}

std::vector<int> readPcdIntField(const fs::path& file, const std::string& name) {
  const pcl::PCLPointCloud2 cloud = loadCloud(file);
  const pcl::PCLPointField* f = findField(cloud, name);
  if (!f) throw Error(file, "has no '" + name + "' field (fields: " + fieldList(cloud) + ")");
  const std::size_t n = std::size_t(cloud.width) * cloud.height;
  std::vector<int> values(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double v = scalarAt(cloud.data.data() + i * cloud.point_step + f->offset, f->datatype);
    if (!std::isfinite(v) || v != std::floor(v) || v < std::numeric_limits<int>::min() ||
        v > std::numeric_limits<int>::max())
      throw Error(file,
                  "field '" + name + "' of point " + std::to_string(i) + " is not an integer");
    values[i] = int(v);
  }
  return values;
}

void writePcd(const fs::path& file, const OrganizedCloud& in, PcdEncoding encoding) {
  if (in.xyz.empty()) throw Error(file, "refusing to write an empty cloud");
  if (in.xyz.type() != CV_32FC3) throw Error(file, "cloud to write is not CV_32FC3");
  const bool hasColor = !in.color.empty();
  if (hasColor && (in.color.type() != CV_8UC3 || in.color.size() != in.xyz.size()))
    throw Error(file, "colour image to write is not BGR8 of the cloud's size");

  pcl::PCLPointCloud2 cloud;
  // An N x 1 matrix is a list of points: PCD says so with height 1.
  const bool list = in.xyz.cols == 1;
  cloud.width = list ? in.xyz.rows : in.xyz.cols;
  cloud.height = list ? 1 : in.xyz.rows;
  const char* names[] = {"x", "y", "z", "rgb"};
  for (int k = 0; k < (hasColor ? 4 : 3); ++k) {
    pcl::PCLPointField f;
    f.name = names[k];
    f.offset = 4 * k;
    // "rgb" typed float is what pcl::PointXYZRGB and the TUW tools write.
    f.datatype = pcl::PCLPointField::FLOAT32;
    f.count = 1;
    cloud.fields.push_back(f);
  }
  cloud.point_step = hasColor ? 16 : 12;
  cloud.row_step = cloud.point_step * cloud.width;
  cloud.data.resize(std::size_t(cloud.row_step) * cloud.height);
  bool dense = true;
  std::uint8_t* out = cloud.data.data();
  for (int r = 0; r < in.xyz.rows; ++r) {
    for (int c = 0; c < in.xyz.cols; ++c, out += cloud.point_step) {
      const cv::Vec3f& p = in.xyz.at<cv::Vec3f>(r, c);
      dense = dense && std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]);
      std::memcpy(out, &p[0], 12);
      if (hasColor) {
        const cv::Vec3b& b = in.color.at<cv::Vec3b>(r, c);
        const std::uint32_t packed = 0xff000000u | std::uint32_t(b[2]) << 16 |
                                     std::uint32_t(b[1]) << 8 | std::uint32_t(b[0]);
        std::memcpy(out + 12, &packed, 4);
      }
    }
  }
  cloud.is_dense = dense;

  writeAtomically(file, [&](const fs::path& tmp) {
    int rc = -1;
    try {
      pcl::PCDWriter writer;
      switch (encoding) {
        // 9 significant digits, so that every float reads back bit for bit.
        case PcdEncoding::Ascii:
          rc = writer.writeASCII(tmp.string(), cloud, Eigen::Vector4f::Zero(),
                                 Eigen::Quaternionf::Identity(), 9);
          break;
        case PcdEncoding::Binary:
          rc = writer.writeBinary(tmp.string(), cloud);
          break;
        case PcdEncoding::BinaryCompressed:
          rc = writer.writeBinaryCompressed(tmp.string(), cloud);
          break;
      }
    } catch (const std::exception& e) {
      throw Error(file, std::string("cannot write the PCD file: ") + e.what());
    }
    if (rc != 0)
      throw Error(file, "cannot write the PCD file (PCL error " + std::to_string(rc) + ")");
  });
}

}  // namespace gts
