#include "image_codec.h"

#include <algorithm>
#include <climits>
#include <csetjmp>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include <dlfcn.h>
#include <png.h>
#include <zlib.h>

#include "image_header.h"

namespace facade::detail {

namespace {

// ---- PNG through libpng ----
//
// libpng reports errors by longjmp. The functions that call it hold no C++ object with a destructor between their
// setjmp and the libpng calls (the rows they fill belong to the caller's cv::Mat), so a jump skips nothing.

struct PngErrorState
{
  char message[200] = "";
};

void pngError(png_structp png, png_const_charp message)
{
  auto* state = static_cast<PngErrorState*>(png_get_error_ptr(png));
  std::snprintf(state->message, sizeof state->message, "%s", message);
  png_longjmp(png, 1);
}

void pngWarning(png_structp, png_const_charp) {}  // warnings (CRC of an ancillary chunk, ...) are not errors

struct PngSource
{
  const unsigned char* data;
  std::size_t size, at;
};

void pngRead(png_structp png, png_bytep out, png_size_t count)
{
  auto* source = static_cast<PngSource*>(png_get_io_ptr(png));
  if (count > source->size - source->at)
    png_error(png, "the file ends inside the image data");
  std::memcpy(out, source->data + source->at, count);
  source->at += count;
}

/// What the header and the transforms give: the Mat to allocate.
struct PngLayout
{
  png_uint_32 width = 0, height = 0;
  int depth = 8, channels = 1;
};

/// Reads the header and sets the transforms that give OpenCV's IMREAD_UNCHANGED layout. False with state.message on
/// a libpng error.
bool readPngHeader(png_structp png, png_infop info, PngLayout& layout)
{
  if (setjmp(png_jmpbuf(png)))
    return false;
  png_read_info(png, info);
  int bit_depth = 0, colour = 0, interlace = 0;
  png_get_IHDR(png, info, &layout.width, &layout.height, &bit_depth, &colour, &interlace, nullptr, nullptr);
  const bool trns = png_get_valid(png, info, PNG_INFO_tRNS) != 0;
  switch (colour) {
    case PNG_COLOR_TYPE_GRAY:
      layout.channels = 1;
      if (bit_depth < 8)
        png_set_expand_gray_1_2_4_to_8(png);
      break;
    case PNG_COLOR_TYPE_GRAY_ALPHA:
      layout.channels = 4;
      png_set_gray_to_rgb(png);
      break;
    case PNG_COLOR_TYPE_PALETTE:
      layout.channels = trns ? 4 : 3;
      png_set_palette_to_rgb(png);
      if (trns)
        png_set_tRNS_to_alpha(png);
      break;
    case PNG_COLOR_TYPE_RGB:
      layout.channels = trns ? 4 : 3;
      if (trns)
        png_set_tRNS_to_alpha(png);
      break;
    case PNG_COLOR_TYPE_RGB_ALPHA:
      layout.channels = 4;
      break;
    default:
      png_error(png, "unknown PNG colour type");
  }
  layout.depth = bit_depth == 16 ? 16 : 8;
  if (layout.depth == 16)
    png_set_swap(png);  // PNG samples are big-endian; the Mat's are the machine's (little-endian here)
  if (layout.channels >= 3)
    png_set_bgr(png);
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  const png_size_t expected = static_cast<png_size_t>(layout.width) * static_cast<png_size_t>(layout.channels) *
                              static_cast<png_size_t>(layout.depth / 8);
  if (png_get_channels(png, info) != layout.channels || png_get_rowbytes(png, info) != expected)
    png_error(png, "unexpected PNG sample layout");
  return true;
}

bool readPngRows(png_structp png, png_infop info, png_bytep* rows)
{
  if (setjmp(png_jmpbuf(png)))
    return false;
  png_read_image(png, rows);
  png_read_end(png, info);
  return true;
}

struct PngSink
{
  std::vector<unsigned char>* out;
};

void pngWrite(png_structp png, png_bytep data, png_size_t count)
{
  auto* sink = static_cast<PngSink*>(png_get_io_ptr(png));
  try {
    sink->out->insert(sink->out->end(), data, data + count);
  } catch (const std::bad_alloc&) {
    png_error(png, "out of memory");
  }
}

void pngFlush(png_structp) {}

bool writePngRows(png_structp png, png_infop info, const cv::Mat& image, png_bytep* rows)
{
  if (setjmp(png_jmpbuf(png)))
    return false;
  // OpenCV's encoder settings, tuned for speed: zlib level 1, run-length strategy, the Sub filter on every row.
  png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_SUB);
  png_set_compression_level(png, Z_BEST_SPEED);
  png_set_compression_strategy(png, Z_RLE);
  const int channels = image.channels();
  const int colour = channels == 1 ? PNG_COLOR_TYPE_GRAY : channels == 3 ? PNG_COLOR_TYPE_RGB : PNG_COLOR_TYPE_RGBA;
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.cols), static_cast<png_uint_32>(image.rows),
               image.depth() == CV_16U ? 16 : 8, colour, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  png_set_bgr(png);
  if (image.depth() == CV_16U)
    png_set_swap(png);
  png_write_image(png, rows);
  png_write_end(png, info);
  return true;
}

// ---- PBM / PGM / PPM ----

class PnmReader
{
public:
  explicit PnmReader(const std::string& bytes) : bytes_(bytes) {}

  /// The next decimal number (image_header.h's readPnmNumber).
  std::uint64_t number(const char* what)
  {
    std::uint64_t value = 0;
    if (!readPnmNumber(bytes_, at_, value))
      throw std::runtime_error(std::string("no ") + what + " where one was expected");
    return value;
  }

  /// One ASCII PBM sample: a single 0 or 1, whitespace and comments between them.
  int bit()
  {
    skipPnmSpace(bytes_, at_);
    if (at_ >= bytes_.size() || (bytes_[at_] != '0' && bytes_[at_] != '1'))
      throw std::runtime_error("the bitmap's pixels are cut short or not 0 / 1");
    return bytes_[at_++] - '0';
  }

  /// \p count bytes of binary pixel data, from where the header ended.
  const unsigned char* take(std::size_t count)
  {
    if (count > bytes_.size() - at_)
      throw std::runtime_error("the file ends inside the pixel data");
    const auto* data = reinterpret_cast<const unsigned char*>(bytes_.data() + at_);
    at_ += count;
    return data;
  }

private:
  const std::string& bytes_;
  std::size_t at_ = 2;  // after "Pn"
};

using Imdecode = void (*)(const unsigned char* data, std::size_t size, cv::Mat* image);

Imdecode loadImgcodecsPlugin()
{
  // The plugin lies beside this library (build tree and install tree alike).
  Dl_info self{};
  std::string directory;
  if (dladdr(reinterpret_cast<void*>(&loadImgcodecsPlugin), &self) != 0 && self.dli_fname) {
    directory = self.dli_fname;
    const std::size_t slash = directory.rfind('/');
    directory = slash == std::string::npos ? std::string() : directory.substr(0, slash + 1);
  }
  const std::string path = directory + "libfacade_imgcodecs.so";
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle)
    throw std::runtime_error(std::string("formats other than PNG and PBM / PGM / PPM need ") + path + ": " + dlerror());
  void* symbol = dlsym(handle, "facade_imgcodecs_decode");
  if (!symbol)
    throw std::runtime_error(path + " has no facade_imgcodecs_decode");
  return reinterpret_cast<Imdecode>(symbol);
}

}  // namespace

cv::Mat decodePng(const std::string& bytes)
{
  PngErrorState state;
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &state, pngError, pngWarning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!info) {
    png_destroy_read_struct(&png, nullptr, nullptr);
    throw std::runtime_error("cannot start libpng");
  }
  PngSource source{reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size(), 0};
  png_set_read_fn(png, &source, pngRead);
  png_set_crc_action(png, PNG_CRC_DEFAULT, PNG_CRC_WARN_USE);  // as OpenCV: an ancillary chunk's CRC is a warning
  PngLayout layout;
  cv::Mat image;
  std::vector<png_bytep> rows;
  bool ok = readPngHeader(png, info, layout);
  if (ok && (layout.width > INT_MAX || layout.height > INT_MAX))
    std::snprintf(state.message, sizeof state.message, "the image is too large"), ok = false;
  if (ok) {
    image.create(static_cast<int>(layout.height), static_cast<int>(layout.width),
                 CV_MAKETYPE(layout.depth == 16 ? CV_16U : CV_8U, layout.channels));
    rows.resize(layout.height);
    for (int v = 0; v < image.rows; ++v)
      rows[static_cast<std::size_t>(v)] = image.ptr<png_byte>(v);
    ok = readPngRows(png, info, rows.data());
  }
  png_destroy_read_struct(&png, &info, nullptr);
  if (!ok)
    throw std::runtime_error(state.message[0] != '\0' ? state.message : "not a PNG file");
  return image;
}

cv::Mat decodePnm(const std::string& bytes)
{
  if (!isPnm(bytes))
    throw std::runtime_error("not a PBM / PGM / PPM file");
  const int kind = bytes[1] - '0';
  const bool bitmap = kind == 1 || kind == 4, ascii = kind <= 3, colour = kind == 3 || kind == 6;
  PnmReader reader(bytes);
  const std::uint64_t width = reader.number("width"), height = reader.number("height");
  const std::uint64_t maxval = bitmap ? 1 : reader.number("maxval");
  if (width == 0 || height == 0 || width > INT_MAX || height > INT_MAX)
    throw std::runtime_error("the image size " + std::to_string(width) + "x" + std::to_string(height) + " is not one");
  if (maxval == 0 || maxval > 65535)
    throw std::runtime_error("maxval " + std::to_string(maxval) + " is not in 1..65535");
  const int channels = colour ? 3 : 1;
  const bool sixteen = maxval > 255;
  cv::Mat image(static_cast<int>(height), static_cast<int>(width), CV_MAKETYPE(sixteen ? CV_16U : CV_8U, channels));
  for (int v = 0; v < image.rows; ++v) {
    if (bitmap) {
      auto* row = image.ptr<std::uint8_t>(v);
      const unsigned char* packed = ascii ? nullptr : reader.take((static_cast<std::size_t>(width) + 7) / 8);
      for (int u = 0; u < image.cols; ++u) {
        const int black = ascii ? reader.bit() : (packed[u / 8] >> (7 - u % 8)) & 1;
        row[u] = black ? 0 : 255;
      }
      continue;
    }
    const std::size_t samples = static_cast<std::size_t>(width) * static_cast<std::size_t>(channels);
    const unsigned char* raw = ascii ? nullptr : reader.take(samples * (sixteen ? 2 : 1));
    for (std::size_t s = 0; s < samples; ++s) {
      std::uint64_t value = 0;
      if (ascii) {
        // As OpenCV: an ASCII sample is clamped to maxval, and an 8-bit one scaled to 0..255 (floor).
        value = std::min(reader.number("sample"), maxval);
        if (!sixteen)
          value = value * 255 / maxval;
      } else
        value = sixteen ? (std::uint64_t{raw[2 * s]} << 8) | raw[2 * s + 1] : raw[s];
      // PPM is RGB; the Mat is BGR.
      const std::size_t at = colour ? s - s % 3 + (2 - s % 3) : s;
      if (sixteen)
        image.ptr<std::uint16_t>(v)[at] = static_cast<std::uint16_t>(value);
      else
        image.ptr<std::uint8_t>(v)[at] = static_cast<std::uint8_t>(value);
    }
  }
  return image;
}

std::vector<unsigned char> encodePng(const cv::Mat& image)
{
  const int channels = image.channels();
  if (image.empty() || !(image.depth() == CV_8U || image.depth() == CV_16U) ||
      !(channels == 1 || channels == 3 || channels == 4))
    throw std::runtime_error("only 8- or 16-bit images with 1, 3 or 4 channels are written as PNG");
  PngErrorState state;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &state, pngError, pngWarning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!info) {
    png_destroy_write_struct(&png, nullptr);
    throw std::runtime_error("cannot start libpng");
  }
  std::vector<unsigned char> out;
  PngSink sink{&out};
  png_set_write_fn(png, &sink, pngWrite, pngFlush);
  std::vector<png_bytep> rows(static_cast<std::size_t>(image.rows));
  for (int v = 0; v < image.rows; ++v)
    rows[static_cast<std::size_t>(v)] = const_cast<png_bytep>(image.ptr<png_byte>(v));
  const bool ok = writePngRows(png, info, image, rows.data());
  png_destroy_write_struct(&png, &info);
  if (!ok)
    throw std::runtime_error(state.message);
  return out;
}

cv::Mat decodeWithImgcodecs(const std::string& bytes)
{
  static const Imdecode decode = loadImgcodecsPlugin();  // once, thread-safe; a failed load is retried next call
  cv::Mat image;
  decode(reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size(), &image);
  return image;
}

}  // namespace facade::detail
