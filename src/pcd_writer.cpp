#include "facade/pcd_writer.h"

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <sstream>
#include <stdexcept>
#include <vector>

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

void writeFile(const std::string& path, const std::string& header, const std::vector<unsigned char>& body)
{
  writeAtomically(path, [&](const std::string& temp) {
    std::FILE* file = std::fopen(temp.c_str(), "wb");
    if (!file)
      throw std::runtime_error(std::strerror(errno));
    bool written = std::fwrite(header.data(), 1, header.size(), file) == header.size();
    // An empty cloud has no body (and an empty vector's data() may be null, which fwrite must not get).
    written = written && (body.empty() || std::fwrite(body.data(), 1, body.size(), file) == body.size());
    const int write_errno = errno;
    if (std::fclose(file) != 0 || !written)
      throw std::runtime_error(std::strerror(written ? errno : write_errno));
  });
}

/// Appends the 4 bytes of \p value as they are in memory (PCL's binary PCD: the machine's byte order).
template <typename T>
void append(std::vector<unsigned char>& body, const T& value)
{
  static_assert(sizeof(T) == 4);
  const auto* bytes = reinterpret_cast<const unsigned char*>(&value);
  body.insert(body.end(), bytes, bytes + 4);
}

}  // namespace

void writePcd(const std::string& path, const pcl::PointCloud<pcl::PointXYZL>& cloud)
{
  std::vector<unsigned char> body;
  body.reserve(cloud.size() * 16);
  for (const pcl::PointXYZL& p : cloud) {
    append(body, p.x), append(body, p.y), append(body, p.z);
    append(body, p.label);
  }
  writeFile(path, pcdHeader(cloud, "x y z label", "4 4 4 4", "F F F U", "1 1 1 1"), body);
}

void writePcd(const std::string& path, const pcl::PointCloud<pcl::PointXYZ>& cloud)
{
  std::vector<unsigned char> body;
  body.reserve(cloud.size() * 12);
  for (const pcl::PointXYZ& p : cloud)
    append(body, p.x), append(body, p.y), append(body, p.z);
  writeFile(path, pcdHeader(cloud, "x y z", "4 4 4", "F F F", "1 1 1"), body);
}

}  // namespace facade
