// libfacade_imgcodecs.so: OpenCV's imgcodecs behind one C function, loaded by libfacade (image_codec.cpp) only when
// a file is in a format other than PNG and PBM / PGM / PPM, so that no app pays imgcodecs' start-up otherwise.

#include <climits>
#include <cstddef>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

extern "C" __attribute__((visibility("default"))) void facade_imgcodecs_decode(const unsigned char* data,
                                                                               std::size_t size, cv::Mat* image)
{
  image->release();
  if (size == 0 || size > INT_MAX)
    return;
  try {
    *image =
        cv::imdecode(cv::Mat(1, static_cast<int>(size), CV_8U, const_cast<unsigned char*>(data)), cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception&) {
    image->release();
  }
}
