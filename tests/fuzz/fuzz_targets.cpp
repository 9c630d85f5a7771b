#include "fuzz_targets.h"

#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>

#include <unistd.h>

#include <pcl/console/print.h>
#include <opencv2/core.hpp>

#include "facade/bma_classifier.h"
#include "facade/calibration.h"
#include "facade/dataset.h"
#include "facade/errors.h"
#include "facade/io.h"
#include "facade/pcd_io.h"
#include "facade/uvd_cloud.h"

namespace facade::fuzz {

namespace {

// /dev/shm when there is one: no disk traffic for the thousands of inputs a second.
std::string scratchFolder()
{
  return ::access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp";
}

// A file holding one input (the readers take paths), removed on destruction.
class InputFile
{
public:
  InputFile(const std::uint8_t* data, std::size_t size, const std::string& suffix)
      : path_(scratchFolder() + "/facade-fuzz-" + std::to_string(::getpid()) + suffix)
  {
    std::ofstream out(path_, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  ~InputFile() { std::remove(path_.c_str()); }
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;
  const std::string& path() const { return path_; }

private:
  std::string path_;
};

template <typename Read>
void expectCleanRefusal(const char* what, Read&& read)
{
  try {
    read();
  } catch (const InputError&) {
  } catch (const IoError&) {
  } catch (const std::exception& e) {
    throw Finding(std::string(what) + ": not an InputError / IoError: " + e.what());
  }
}

// A dataset folder whose frame files exist, for dataset.json's content alone to decide.
const std::filesystem::path& datasetFolder()
{
  static const std::filesystem::path folder = [] {
    std::filesystem::path path = scratchFolder() + "/facade-fuzz-dataset-" + std::to_string(::getpid());
    std::filesystem::create_directories(path);
    writePng((path / "a_image.png").string(), cv::Mat(8, 8, CV_8UC1, cv::Scalar(100)));
    writePng((path / "a_disparity.png").string(), cv::Mat(8, 8, CV_16UC1, cv::Scalar(64)));
    return path;
  }();
  return folder;
}

// What a small input may claim to hold before it is refused (the apps' default is 16 Mpx).
constexpr std::size_t kPixelLimit = 1 << 20;

}  // namespace

void readImageInput(const std::uint8_t* data, std::size_t size)
{
  setMaxImagePixels(kPixelLimit);
  const InputFile file(data, size, ".img");
  expectCleanRefusal("readImageSize", [&] { readImageSize(file.path()); });
  expectCleanRefusal("readDisparity", [&] { readDisparity(file.path(), DisparityEncoding{16.0, 0}); });
  expectCleanRefusal("readGrayImage", [&] { readGrayImage(file.path()); });
  expectCleanRefusal("readColorImage", [&] { readColorImage(file.path()); });
  expectCleanRefusal("readProbabilityMap", [&] { readProbabilityMap(file.path()); });
  expectCleanRefusal("readLabelMap", [&] { readLabelMap(file.path()); });
  expectCleanRefusal("readMask", [&] { readMask(file.path()); });
}

void readPcdInput(const std::uint8_t* data, std::size_t size)
{
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);  // PCL's own complaints are not what is measured
  setMaxImagePixels(kPixelLimit);
  const InputFile file(data, size, ".pcd");
  expectCleanRefusal("readPcdXYZ", [&] {
    const pcl::PointCloud<pcl::PointXYZ> cloud = readPcdXYZ(file.path());
    if (cloud.isOrganized() && !cloud.empty())
      disparityFromMetricCloud(cloud, StereoCalibration{412.6, 0.14, 255.9, 155.8});
  });
}

void readModelInput(const std::uint8_t* data, std::size_t size)
{
  const InputFile file(data, size, ".yml");
  expectCleanRefusal("BmaClassifier::load", [&] { BmaClassifier::load(file.path()); });
}

void readDocumentInput(const std::uint8_t* data, std::size_t size)
{
  setMaxImagePixels(kPixelLimit);
  {
    const InputFile file(data, size, ".json");
    expectCleanRefusal("readPlanesJson", [&] { readPlanesJson(file.path()); });
  }
  {
    const std::filesystem::path& folder = datasetFolder();
    {
      std::ofstream out(folder / "dataset.json", std::ios::binary | std::ios::trunc);
      out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    }
    expectCleanRefusal("Dataset::load", [&] {
      const Dataset dataset = Dataset::load(folder.string());
      for (std::size_t i = 0; i < dataset.frames.size(); ++i)
        dataset.readFrame(i);
    });
  }
  {
    const InputFile file(data, size, ".txt");
    expectCleanRefusal("readKittiCalibration", [&] { readKittiCalibration(file.path()); });
  }
  {
    const InputFile file(data, size, ".yml");
    expectCleanRefusal("readOpenCvCalibration", [&] { readOpenCvCalibration(file.path()); });
  }
}

}  // namespace facade::fuzz
