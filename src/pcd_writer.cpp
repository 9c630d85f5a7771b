#include "facade/pcd_writer.h"

#include <sstream>
#include <string>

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

void writePcd(const std::string& path, const pcl::PointCloud<pcl::PointXYZ>& cloud)
{
  std::string file = pcdHeader(cloud, "x y z", "4 4 4", "F F F", "1 1 1");
  file.reserve(file.size() + cloud.size() * 12);
  for (const pcl::PointXYZ& p : cloud)
    append(file, p.x), append(file, p.y), append(file, p.z);
  writeTextFile(path, file);
}

}  // namespace facade
