#include "facade/pcd_io.h"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <pcl/common/io.h>
#include <pcl/conversions.h>
#include <pcl/io/pcd_io.h>

#include "facade/errors.h"
#include "facade/io.h"

namespace facade {
namespace {

// PCL's PCD reader and writer report some failures by throwing (pcl::IOException, std::out_of_range) instead of
// returning a negative status.
template <typename Read>
bool pclSucceeded(const Read& read)
{
  try {
    return read() >= 0;
  } catch (const std::exception&) {
    return false;
  }
}

template <typename PointT>
void writePcdCloud(const std::string& path, const pcl::PointCloud<PointT>& cloud)
{
  writeAtomically(path, [&](const std::string& temp) {
    errno = 0;
    if (!pclSucceeded([&] { return pcl::io::savePCDFileBinary(temp, cloud); }))
      throw std::runtime_error(errno != 0 ? std::strerror(errno) : "PCL could not write the PCD file");
  });
}

/// The header's WIDTH, HEIGHT and POINTS, read by hand before PCL reads anything: PCL allocates what they claim
/// (or fails with no word on why), so a header claiming more points than the readers' limit (io.h's
/// maxImagePixels) or sizes that disagree is an InputError naming them. A header without them is left to PCL.
void checkPcdSize(const std::string& path)
{
  std::ifstream in(path, std::ios::binary);
  std::string line;
  unsigned long long width = 0, height = 0, points = 0;
  bool has_width = false, has_height = false, has_points = false;
  for (int lines = 0; lines < 64 && std::getline(in, line); ++lines) {
    std::istringstream fields(line);
    std::string key;
    fields >> key;
    if (key == "DATA")
      break;
    unsigned long long* value = key == "WIDTH"    ? &width
                                : key == "HEIGHT" ? &height
                                : key == "POINTS" ? &points
                                                  : nullptr;
    if (!value)
      continue;
    std::string number;
    fields >> number;
    if (number.empty() || number.find_first_not_of("0123456789") != std::string::npos || number.size() > 19)
      throw InputError(path + ": PCD header field " + key + " is '" + number + "', not a point count");
    *value = std::stoull(number);
    (key == "WIDTH" ? has_width : key == "HEIGHT" ? has_height : has_points) = true;
  }
  if (!has_width || !has_height)
    return;
  const long double claimed = static_cast<long double>(width) * static_cast<long double>(height);
  const std::size_t limit = maxImagePixels();
  if (limit != 0 && claimed > static_cast<long double>(limit))
    throw InputError(path + ": the PCD header claims WIDTH " + std::to_string(width) + " x HEIGHT " +
                     std::to_string(height) + " points, more than the limit of " + std::to_string(limit) +
                     " (--max-pixels)");
  if (has_points && claimed != static_cast<long double>(points))
    throw InputError(path + ": the PCD header's WIDTH x HEIGHT, " + std::to_string(width) + " x " +
                     std::to_string(height) + ", is not its POINTS, " + std::to_string(points));
}

}  // namespace

void writePcd(const std::string& path, const pcl::PointCloud<pcl::PointXYZL>& cloud)
{
  writePcdCloud(path, cloud);
}

void writePcd(const std::string& path, const pcl::PointCloud<pcl::PointXYZ>& cloud)
{
  writePcdCloud(path, cloud);
}

pcl::PointCloud<pcl::PointXYZ> readPcdXYZ(const std::string& path)
{
  requireRegularFile(path);
  checkPcdSize(path);
  pcl::PCDReader reader;
  pcl::PCLPointCloud2 blob;
  // PCL's full read crashes on a header without a DATA line (any text file), so the header is checked first.
  Eigen::Vector4f origin;
  Eigen::Quaternionf orientation;
  int version = 0;
  int data_type = 0;
  unsigned int data_index = 0;
  const auto read_header = [&] {
    return reader.readHeader(path, blob, origin, orientation, version, data_type, data_index);
  };
  if (!pclSucceeded(read_header) || data_index == 0)
    throw IoError(path + ": not a PCD file (no complete header)");
  if (!pclSucceeded([&] { return reader.read(path, blob); }))
    throw IoError(path + ": cannot read PCD (truncated or corrupt)");
  // pcl::fromPCLPointCloud2 silently leaves a field unset when its type does not match the point type.
  for (const char* name : {"x", "y", "z"}) {
    const int index = pcl::getFieldIndex(blob, name);
    if (index < 0 || blob.fields[index].datatype != pcl::PCLPointField::FLOAT32 || blob.fields[index].count != 1)
      throw InputError(path + ": PCD field '" + name + "' " + (index < 0 ? "missing" : "is not a single float32") +
                       "; expected float32 x, y and z (TYPE F, SIZE 4, COUNT 1)");
  }
  pcl::PointCloud<pcl::PointXYZ> cloud;
  // fromPCLPointCloud2 takes &data[0] even when there is no data (undefined behaviour on an empty vector).
  if (blob.data.empty())
    return cloud;
  pcl::fromPCLPointCloud2(blob, cloud);
  return cloud;
}

}  // namespace facade
