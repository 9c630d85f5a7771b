#include "facade/pcd_writer.h"

#include <cstdint>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "facade/errors.h"
#include "facade/io.h"

namespace facade {
namespace {

/// The header PCL's PCDWriter writes for these fields (all 4 bytes, one each), through "DATA binary".
template <typename PointT>
std::string pcdHeader(const pcl::PointCloud<PointT>& cloud, const char* fields, const char* sizes, const char* types,
                      const char* counts)
{
  std::ostringstream out;
  out << "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS " << fields << "\nSIZE " << sizes << "\nTYPE "
      << types << "\nCOUNT " << counts << "\nWIDTH " << cloud.width << "\nHEIGHT " << cloud.height << "\nVIEWPOINT "
      << cloud.sensor_origin_[0] << " " << cloud.sensor_origin_[1] << " " << cloud.sensor_origin_[2] << " "
      << cloud.sensor_orientation_.w() << " " << cloud.sensor_orientation_.x() << " " << cloud.sensor_orientation_.y()
      << " " << cloud.sensor_orientation_.z() << "\nPOINTS " << cloud.size() << "\nDATA binary\n";
  return out.str();
}

/// Appends the 4 bytes of \p value as they are in memory (PCL's binary PCD: the machine's byte order).
template <typename T>
void append(std::string& file, const T& value)
{
  static_assert(sizeof(T) == 4);
  file.append(reinterpret_cast<const char*>(&value), 4);
}

}  // namespace

void writePcd(const std::string& path, const pcl::PointCloud<pcl::PointXYZL>& cloud)
{
  std::string file = pcdHeader(cloud, "x y z label", "4 4 4 4", "F F F U", "1 1 1 1");
  file.reserve(file.size() + cloud.size() * 16);
  for (const pcl::PointXYZL& p : cloud) {
    append(file, p.x), append(file, p.y), append(file, p.z);
    append(file, p.label);
  }
  writeTextFile(path, file);
}

void writePcd(const std::string& path, const pcl::PointCloud<pcl::PointXYZ>& cloud, const cv::Mat& labels)
{
  if (cloud.height <= 1 || cloud.size() != static_cast<std::size_t>(cloud.width) * cloud.height)
    throw InputError(path + ": writePcd with labels needs an organised cloud");
  if (labels.type() != CV_16UC1 || labels.cols != static_cast<int>(cloud.width) ||
      labels.rows != static_cast<int>(cloud.height))
    throw InputError(path + ": writePcd: labels must be CV_16UC1 of the cloud's width and height");
  const std::string header = pcdHeader(cloud, "x y z label", "4 4 4 4", "F F F U", "1 1 1 1");
  // Row by row through one buffer of 16 bytes a point: the points as PCL's binary PCD holds them (x y z as floats,
  // the label as an unsigned 32-bit integer), never the whole file in memory.
  writeChunks(path, [&](const ByteSink& put) {
    put(header.data(), header.size());
    std::vector<char> row(static_cast<std::size_t>(cloud.width) * 16);
    for (int v = 0; v < labels.rows; ++v) {
      const std::uint16_t* label = labels.ptr<std::uint16_t>(v);
      char* out = row.data();
      for (int u = 0; u < labels.cols; ++u, out += 16) {
        const pcl::PointXYZ& p = cloud.at(u, v);
        const std::uint32_t l = label[u];
        std::memcpy(out, &p.x, 4);
        std::memcpy(out + 4, &p.y, 4);
        std::memcpy(out + 8, &p.z, 4);
        std::memcpy(out + 12, &l, 4);
      }
      put(row.data(), row.size());
    }
  });
}

void writePcd(const std::string& path, const pcl::PointCloud<pcl::PointXYZ>& cloud)
{
  std::string file = pcdHeader(cloud, "x y z", "4 4 4", "F F F", "1 1 1");
  file.reserve(file.size() + cloud.size() * 12);
  for (const pcl::PointXYZ& p : cloud)
    append(file, p.x), append(file, p.y), append(file, p.z);
  writeTextFile(path, file);
}

}  // namespace facade
