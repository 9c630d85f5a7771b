// pcl_baseline_run: one of PCL's plane pipelines (pcl_baselines.h) as a whole process on files, the way
// facade_planes and facade_detect run, so that their whole-process times have a baseline measured the same way
// (docs/benchmarks.md, "Whole process"). Reads a 16-bit disparity PNG (raw / 16 px), segments its metric cloud and
// writes DIR/labels.png (16-bit plane ids) and DIR/planes.txt (one metric plane a line: nx ny nz d pixels). Like
// the apps it first applies their heap policy (app_common.h, useHugePageHeap; FACADE_PLAIN_HEAP=1: glibc's defaults).
//
//   pcl_baseline_run omps|sac D.png f,B,cx,cy DIR

#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>

#include "facade/errors.h"
#include "facade/io.h"
#include "facade/pcl_baselines.h"
#ifdef FACADE_APP_HEAP_POLICY
#include "app_common.h"
#endif

int main(int argc, char** argv)
{
#ifdef FACADE_APP_HEAP_POLICY
  facade::app::useHugePageHeap();
#endif
  if (argc != 5) {
    std::fprintf(stderr, "usage: pcl_baseline_run omps|sac D.png f,B,cx,cy DIR\n");
    return 1;
  }
  try {
    const std::string method = argv[1];
    if (method != "omps" && method != "sac")
      throw facade::InputError("method must be omps or sac, not '" + method + "'");
    const facade::StereoCalibration calibration = facade::StereoCalibration::parse(argv[3]);
    const cv::Mat disparity_px = facade::readDisparity(argv[2]);
    const facade::PclPlaneBaseline baseline(method == "omps" ? facade::PclPlaneBaseline::Options::organized()
                                                             : facade::PclPlaneBaseline::Options::sacNormals());
    const facade::BaselineSegmentation result = baseline.segment(disparity_px, calibration);
    const std::string out = argv[4];
    std::filesystem::create_directories(out);
    facade::writePng(out + "/labels.png", result.labels);
    std::ostringstream planes;
    for (std::size_t k = 0; k < result.metric.size(); ++k)
      planes << result.metric[k].normal.x() << " " << result.metric[k].normal.y() << " " << result.metric[k].normal.z()
             << " " << result.metric[k].distance_m << " " << result.pixels[k] << "\n";
    facade::writeTextFile(out + "/planes.txt", planes.str());
    std::printf("pcl_baseline_run %s: %zu planes (normals %.1f ms, segmentation %.1f ms)\n", method.c_str(),
                result.metric.size(), result.normals_ms, result.segmentation_ms);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pcl_baseline_run: %s\n", e.what());
    return 2;
  }
}
