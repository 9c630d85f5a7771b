#pragma once
// The fuzz targets' bodies, shared by the libFuzzer executables (fuzz_entry.cpp, one per body) and by
// test_fuzz_inputs, which runs every committed seed and every input a fuzzer once crashed on through them in the
// ordinary suite. A reader may refuse an input only with facade::InputError or facade::IoError (what the apps turn
// into exit 2); anything else it throws is a Finding.

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace facade::fuzz {

/// A reader let through an exception that is not facade::InputError or facade::IoError.
struct Finding : std::runtime_error
{
  using std::runtime_error::runtime_error;
};

/// The image readers of io.h: a disparity map, a gray and a colour image, a probability map, a label map, a mask.
void readImageInput(const std::uint8_t* data, std::size_t size);
/// readPcdXYZ, then, for an organised cloud, its disparity (facade_lift --cloud's path).
void readPcdInput(const std::uint8_t* data, std::size_t size);
/// BmaClassifier::load (a facade-bma/2 model file).
void readModelInput(const std::uint8_t* data, std::size_t size);
/// readPlanesJson, Dataset::load of a folder whose dataset.json is the input (and its frames read), and the
/// calibration files (KITTI calib_cam_to_cam.txt, OpenCV YAML).
void readDocumentInput(const std::uint8_t* data, std::size_t size);

}  // namespace facade::fuzz
