#include "facade/calibration.h"

#include <cmath>
#include <sstream>
#include <vector>

#include "facade/errors.h"

namespace facade {

void StereoCalibration::validate(const std::string& what) const
{
  const bool finite =
      std::isfinite(focal_px) && std::isfinite(baseline_m) && std::isfinite(cx_px) && std::isfinite(cy_px);
  if (!finite || focal_px <= 0.0 || baseline_m <= 0.0) {
    std::ostringstream msg;
    msg << what << ": invalid calibration f=" << focal_px << " B=" << baseline_m << " cx=" << cx_px << " cy=" << cy_px
        << " (need finite values, f > 0 px, B > 0 m)";
    throw InputError(msg.str());
  }
}

StereoCalibration StereoCalibration::parse(const std::string& text)
{
  std::vector<double> values;
  std::stringstream stream(text);
  std::string field;
  while (std::getline(stream, field, ',')) {
    size_t used = 0;
    double value = 0.0;
    try {
      value = std::stod(field, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || field.find_first_not_of(" \t", used) != std::string::npos)
      throw InputError("calibration '" + text + "': '" + field + "' is not a number (expected f,B,cx,cy)");
    values.push_back(value);
  }
  if (values.size() != 4 || (!text.empty() && text.back() == ','))
    throw InputError("calibration '" + text + "': expected four comma-separated numbers f,B,cx,cy");
  StereoCalibration calibration{values[0], values[1], values[2], values[3]};
  calibration.validate("calibration '" + text + "'");
  return calibration;
}

StereoCalibration StereoCalibration::scaled(double factor) const
{
  // Pixel centres sit at integer coordinates, so the principal point scales about -0.5.
  return {focal_px * factor, baseline_m, (cx_px + 0.5) * factor - 0.5, (cy_px + 0.5) * factor - 0.5};
}

}  // namespace facade
