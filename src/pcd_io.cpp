#include "facade/pcd_io.h"

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <vector>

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

/// The largest point a PCD may declare, in bytes (its fields' SIZE x COUNT summed): 256 floats, far beyond what any
/// cloud read here holds, and a bound on what PCL allocates per point.
constexpr unsigned long long kMaxPcdPointBytes = 1024;

/// A whole number of at most \p digits digits, or InputError naming the header field.
unsigned long long pcdNumber(const std::string& path, const std::string& key, const std::string& word,
                             std::size_t digits = 19)
{
  if (word.empty() || word.size() > digits || word.find_first_not_of("0123456789") != std::string::npos)
    throw InputError(path + ": PCD header field " + key + " is '" + word + "', not " +
                     (key == "WIDTH" || key == "HEIGHT" || key == "POINTS" ? "a point count" : "a small whole number"));
  return std::stoull(word);
}

/// What checkPcdHeader read: PCL's own reading of the header must agree before it reads the data.
struct PcdLayout
{
  std::size_t fields = 0;
  unsigned long long width = 0, height = 0, point_bytes = 0, data_offset = 0;
  std::string header;  ///< the header's lines as they are in the file, through the DATA line
};

/// The header, read and checked by hand before PCL reads anything. PCL's reader trusts it: it allocates what WIDTH,
/// HEIGHT and COUNT claim, and reads and writes out of bounds when FIELDS, SIZE, TYPE and COUNT disagree or the data
/// is shorter than the header says (tests/fuzz found each). Accepted: '#' comments and the lines VERSION, FIELDS,
/// SIZE, TYPE, COUNT, WIDTH, HEIGHT, VIEWPOINT, POINTS, DATA, each at most once, as PCL writes them; FIELDS, SIZE,
/// TYPE, WIDTH, HEIGHT and DATA required; one SIZE (1, 2, 4 or 8), TYPE (I, U, F; F of 4 or 8 bytes) and COUNT
/// (1-1024) per field; points of at most kMaxPcdPointBytes; WIDTH x HEIGHT within the readers' limit (io.h's
/// maxImagePixels) and equal to POINTS; DATA ascii, binary (with every point's bytes present) or binary_compressed
/// (with its sizes consistent). A file without a DATA line or with a line that is not one of those is IoError (not
/// a PCD file), truncated binary data too; the rest InputError.
PcdLayout checkPcdHeader(const std::string& path)
{
  std::ifstream in(path, std::ios::binary);
  std::map<std::string, std::vector<std::string>> fields;
  std::string data;
  std::string line, header;
  for (int lines = 0; lines < 64 && data.empty() && std::getline(in, line); ++lines) {
    header += line + "\n";
    if (!line.empty() && line.back() == '\r')
      line.pop_back();
    if (line.empty() || line[0] == '#')
      continue;
    for (const char c : line)
      if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) > 0x7e)
        throw InputError(path + ": the PCD header holds a character that is not printable ASCII");
    std::istringstream words(line);
    std::string key;
    words >> key;
    static const std::set<std::string> kKeys = {"VERSION", "FIELDS", "SIZE",      "TYPE",   "COUNT",
                                                "WIDTH",   "HEIGHT", "VIEWPOINT", "POINTS", "DATA"};
    if (!kKeys.count(key))
      throw IoError(path + ": not a PCD file (header line '" + line.substr(0, 40) + "' is not one PCL writes)");
    if (fields.count(key))
      throw InputError(path + ": PCD header field " + key + " given twice");
    std::vector<std::string>& values = fields[key];
    for (std::string word; words >> word;)
      values.push_back(word);
    if (key == "DATA")
      data = values.empty() ? std::string("?") : values[0];
  }
  if (data.empty())
    throw IoError(path + ": not a PCD file (no complete header)");
  const std::streamoff data_offset = in.tellg();
  for (const char* key : {"FIELDS", "SIZE", "TYPE", "WIDTH", "HEIGHT"})
    if (!fields.count(key))
      throw InputError(path + ": the PCD header has no " + key + " line");
  const std::size_t n = fields["FIELDS"].size();
  if (n == 0 || n > 64)
    throw InputError(path + ": the PCD header's FIELDS names " + std::to_string(n) + " fields (1-64 read here)");
  for (const char* key : {"SIZE", "TYPE", "COUNT"})
    if (fields.count(key) && fields[key].size() != n)
      throw InputError(path + ": the PCD header has " + std::to_string(fields[key].size()) + " " + key +
                       " values for " + std::to_string(n) + " FIELDS");
  unsigned long long point_bytes = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const unsigned long long size = pcdNumber(path, "SIZE", fields["SIZE"][i], 1);
    const std::string& type = fields["TYPE"][i];
    const unsigned long long count = fields.count("COUNT") ? pcdNumber(path, "COUNT", fields["COUNT"][i], 4) : 1;
    if ((size != 1 && size != 2 && size != 4 && size != 8) || (type != "I" && type != "U" && type != "F") ||
        (type == "F" && size != 4 && size != 8) || count < 1 || count > 1024)
      throw InputError(path + ": PCD field '" + fields["FIELDS"][i] + "' has SIZE " + fields["SIZE"][i] + ", TYPE " +
                       type + ", COUNT " + std::to_string(count) +
                       " (SIZE 1, 2, 4 or 8; TYPE I, U or F, F of 4 or 8 bytes; COUNT 1-1024)");
    point_bytes += size * count;
  }
  if (point_bytes > kMaxPcdPointBytes)
    throw InputError(path + ": the PCD header declares points of " + std::to_string(point_bytes) +
                     " bytes (SIZE x COUNT), more than the " + std::to_string(kMaxPcdPointBytes) + " read here");
  const auto single = [&](const char* key) -> const std::string& {
    if (fields[key].size() != 1)
      throw InputError(path + ": PCD header field " + key + " takes one value");
    return fields[key][0];
  };
  const unsigned long long width = pcdNumber(path, "WIDTH", single("WIDTH"));
  const unsigned long long height = pcdNumber(path, "HEIGHT", single("HEIGHT"));
  const long double claimed = static_cast<long double>(width) * static_cast<long double>(height);
  const std::size_t limit = maxImagePixels();
  if (limit != 0 && claimed > static_cast<long double>(limit))
    throw InputError(path + ": the PCD header claims WIDTH " + std::to_string(width) + " x HEIGHT " +
                     std::to_string(height) + " points, more than the limit of " + std::to_string(limit) +
                     " (--max-pixels)");
  if (fields.count("POINTS")) {
    const unsigned long long points = pcdNumber(path, "POINTS", single("POINTS"));
    if (claimed != static_cast<long double>(points))
      throw InputError(path + ": the PCD header's WIDTH x HEIGHT, " + std::to_string(width) + " x " +
                       std::to_string(height) + ", is not its POINTS, " + std::to_string(points));
  }
  if (fields.count("VIEWPOINT") && fields["VIEWPOINT"].size() != 7)
    throw InputError(path + ": PCD header field VIEWPOINT takes 7 numbers (tx ty tz qw qx qy qz)");
  if (fields["DATA"].size() != 1 || (data != "ascii" && data != "binary" && data != "binary_compressed"))
    throw InputError(path + ": PCD header field DATA is not ascii, binary or binary_compressed");
  PcdLayout layout{
      n, width, height, point_bytes, data_offset < 0 ? 0ULL : static_cast<unsigned long long>(data_offset), header};
  if (data == "ascii")
    return layout;
  std::error_code ec;
  const auto file_bytes = static_cast<unsigned long long>(std::filesystem::file_size(path, ec));
  const unsigned long long start = data_offset < 0 ? file_bytes : static_cast<unsigned long long>(data_offset);
  const unsigned long long available = file_bytes > start ? file_bytes - start : 0;
  const unsigned long long needed = width * height * point_bytes;
  if (data == "binary") {
    if (available < needed)
      throw IoError(path + ": cannot read PCD (truncated: its binary data needs " + std::to_string(needed) +
                    " bytes, the file has " + std::to_string(available) + ")");
    return layout;
  }
  // binary_compressed: the compressed and the uncompressed size, then the compressed bytes.
  std::uint32_t sizes[2] = {0, 0};
  in.clear();
  in.seekg(data_offset);
  if (available < 8 || !in.read(reinterpret_cast<char*>(sizes), sizeof(sizes)))
    throw IoError(path + ": cannot read PCD (truncated: no compressed sizes after DATA binary_compressed)");
  if (sizes[1] != needed || sizes[0] > available - 8)
    throw InputError(path + ": the PCD's compressed data claims " + std::to_string(sizes[0]) + " bytes of " +
                     std::to_string(available - 8) + " and " + std::to_string(sizes[1]) +
                     " bytes uncompressed, where the header gives " + std::to_string(needed));
  return layout;
}

}  // namespace

pcl::PointCloud<pcl::PointXYZ> readPcdXYZ(const std::string& path)
{
  requireRegularFile(path);
  const PcdLayout layout = checkPcdHeader(path);
  pcl::PCDReader reader;
  pcl::PCLPointCloud2 blob;
  // PCL parses only the header lines checked above (its own parser reads on past the DATA line in some files), then
  // the body from where they end: it never sees a layout the check did not pass.
  Eigen::Vector4f origin;
  Eigen::Quaternionf orientation;
  int version = 0;
  int data_type = 0;
  unsigned int data_index = 0;
  std::istringstream header(layout.header);
  if (!pclSucceeded(
          [&] { return reader.readHeader(header, blob, origin, orientation, version, data_type, data_index); }))
    throw IoError(path + ": not a PCD file (no complete header)");
  if (blob.fields.size() != layout.fields || blob.width != layout.width || blob.height != layout.height ||
      blob.point_step != layout.point_bytes)
    throw InputError(path + ": PCL reads this PCD header otherwise than its lines say (" +
                     std::to_string(blob.fields.size()) + " fields of " + std::to_string(blob.point_step) +
                     " bytes against " + std::to_string(layout.fields) + " of " + std::to_string(layout.point_bytes) +
                     "): a malformed header");
  // pcl::fromPCLPointCloud2 silently leaves a field unset when its type does not match the point type.
  for (const char* name : {"x", "y", "z"}) {
    const int index = pcl::getFieldIndex(blob, name);
    if (index < 0 || blob.fields[index].datatype != pcl::PCLPointField::FLOAT32 || blob.fields[index].count != 1)
      throw InputError(path + ": PCD field '" + name + "' " + (index < 0 ? "missing" : "is not a single float32") +
                       "; expected float32 x, y and z (TYPE F, SIZE 4, COUNT 1)");
  }
  pcl::PointCloud<pcl::PointXYZ> cloud;
  if (layout.width * layout.height == 0)
    return cloud;
  std::ifstream body(path, std::ios::binary);
  body.seekg(static_cast<std::streamoff>(layout.data_offset));
  bool read = false;
  if (data_type == 0) {
    read = pclSucceeded([&] { return reader.readBodyASCII(body, blob, version); });
  } else {
    const std::vector<char> bytes{std::istreambuf_iterator<char>(body), std::istreambuf_iterator<char>()};
    read = pclSucceeded([&] {
      return reader.readBodyBinary(reinterpret_cast<const unsigned char*>(bytes.data()), blob, version, data_type == 2,
                                   0);
    });
  }
  if (!read)
    throw IoError(path + ": cannot read PCD (truncated or corrupt)");
  // The header check fixed the layout PCL sized the data by (fields, point_step, WIDTH x HEIGHT > 0).
  pcl::fromPCLPointCloud2(blob, cloud);
  return cloud;
}

}  // namespace facade
