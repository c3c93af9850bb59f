#include "platform/sim/image_read.h"

#include <png.h>

#include <cctype>
#include <csetjmp>
#include <cstdio>
#include <memory>

namespace zvp {

namespace {

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
using File = std::unique_ptr<std::FILE, FileCloser>;

// Grey from B, G, R with the 14-bit fixed-point weights 0.299, 0.587, 0.114 rounded to nearest
// (the conversion of cv::imread's grey mode).
uint8_t grey_of(unsigned b, unsigned g, unsigned r) {
  constexpr unsigned kR = 4899, kG = 9617, kB = (1u << 14) - kR - kG;
  return static_cast<uint8_t>((b * kB + g * kG + r * kR + (1u << 13)) >> 14);
}

// `src` (1 or 3 channels, B, G, R) into the channels `mode` asks for.
Image convert(Image src, ImageLoad mode) {
  const unsigned want = mode == ImageLoad::kGrey ? 1 : mode == ImageLoad::kColour ? 3 : src.channels;
  if (want == src.channels) return src;
  Image out;
  out.width = src.width, out.height = src.height, out.channels = want;
  const size_t n = static_cast<size_t>(src.width) * src.height;
  out.data.resize(n * want);
  for (size_t i = 0; i < n; ++i) {
    if (want == 1) {
      const uint8_t* p = &src.data[3 * i];
      out.data[i] = grey_of(p[0], p[1], p[2]);
    } else {
      for (unsigned c = 0; c < 3; ++c) out.data[3 * i + c] = src.data[i];
    }
  }
  return out;
}

// ---- PNG ----

[[noreturn]] void png_quiet_error(png_structp png, png_const_charp) { std::longjmp(png_jmpbuf(png), 1); }
void png_quiet_warning(png_structp, png_const_charp) {}

Image read_png(std::FILE* f, ImageLoad mode) {
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, png_quiet_error, png_quiet_warning);
  if (!png) return {};
  png_infop info = png_create_info_struct(png);
  // Declared before setjmp and not changed after it: valid when longjmp returns here.
  Image img;
  std::vector<png_bytep> rows;
  if (!info || setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, info ? &info : nullptr, nullptr);
    return {};
  }
  png_init_io(png, f);
  png_read_info(png, info);
  const int colour = png_get_color_type(png, info);
  const int depth = png_get_bit_depth(png, info);
  if (depth == 16) png_set_strip_16(png);
  if (colour == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if (colour == PNG_COLOR_TYPE_GRAY && depth < 8) png_set_expand_gray_1_2_4_to_8(png);
  png_set_strip_alpha(png);
  bool is_colour = (colour & PNG_COLOR_MASK_COLOR) != 0;
  if (is_colour && mode == ImageLoad::kGrey) {
    // libpng's own conversion with the weights 0.299, 0.587 (and 0.114): cv::imread's.
    png_set_rgb_to_gray(png, 1, 0.299, 0.587);
    is_colour = false;
  }
  if (is_colour) png_set_bgr(png);
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  img.width = png_get_image_width(png, info);
  img.height = png_get_image_height(png, info);
  img.channels = is_colour ? 3 : 1;
  if (png_get_rowbytes(png, info) != static_cast<size_t>(img.width) * img.channels) {
    png_destroy_read_struct(&png, &info, nullptr);
    return {};
  }
  img.data.resize(static_cast<size_t>(img.width) * img.height * img.channels);
  rows.resize(img.height);
  for (unsigned r = 0; r < img.height; ++r) rows[r] = &img.data[static_cast<size_t>(r) * img.width * img.channels];
  png_read_image(png, rows.data());
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  return img;
}

// ---- PNM ----

// The next header or ASCII-sample integer (comments from '#' to the end of the line skipped);
// -1 at the end of the file or on anything else.
long pnm_int(std::FILE* f) {
  int ch = std::fgetc(f);
  for (;;) {
    while (ch != EOF && std::isspace(ch)) ch = std::fgetc(f);
    if (ch != '#') break;
    while (ch != EOF && ch != '\n' && ch != '\r') ch = std::fgetc(f);
  }
  if (ch == EOF || !std::isdigit(ch)) return -1;
  long v = 0;
  while (ch != EOF && std::isdigit(ch)) {
    v = v * 10 + (ch - '0');
    if (v > (1l << 24)) return -1;
    ch = std::fgetc(f);
  }
  // The single whitespace after the header's maxval is consumed here; the samples follow it.
  if (ch != EOF && !std::isspace(ch)) return -1;
  return v;
}

Image read_pnm(std::FILE* f, int kind) {
  const bool ascii = kind == '2' || kind == '3';
  Image img;
  img.channels = kind == '3' || kind == '6' ? 3 : 1;
  const long w = pnm_int(f), h = pnm_int(f), maxval = pnm_int(f);
  if (w <= 0 || h <= 0 || maxval <= 0 || maxval > 255 || w * h > (1l << 28)) return {};
  img.width = static_cast<unsigned>(w), img.height = static_cast<unsigned>(h);
  img.data.resize(static_cast<size_t>(w) * h * img.channels);
  if (ascii) {
    for (auto& v : img.data) {
      const long x = pnm_int(f);
      if (x < 0 || x > maxval) return {};
      v = static_cast<uint8_t>(x);
    }
  } else if (std::fread(img.data.data(), 1, img.data.size(), f) != img.data.size()) {
    return {};
  }
  for (auto& v : img.data) {
    if (v > maxval) return {};
    if (maxval != 255) v = static_cast<uint8_t>((v * 255u + static_cast<unsigned>(maxval) / 2) / maxval);
  }
  if (img.channels == 3)  // R, G, B in the file
    for (size_t i = 0; i < img.data.size(); i += 3) std::swap(img.data[i], img.data[i + 2]);
  return img;
}

}  // namespace

Image read_image(const std::string& path, ImageLoad mode) {
  File f(std::fopen(path.c_str(), "rb"));
  if (!f) return {};
  unsigned char magic[8] = {};
  const size_t got = std::fread(magic, 1, sizeof magic, f.get());
  Image img;
  if (got == sizeof magic && png_sig_cmp(magic, 0, sizeof magic) == 0) {
    std::rewind(f.get());
    img = read_png(f.get(), mode);
  } else if (got >= 2 && magic[0] == 'P' && magic[1] >= '2' && magic[1] <= '6' && magic[1] != '4') {
    std::fseek(f.get(), 2, SEEK_SET);
    img = read_pnm(f.get(), magic[1]);
  }
  if (img.empty()) return {};
  return convert(std::move(img), mode);
}

bool write_png(const std::string& path, const Image& img) {
  if (img.empty() || (img.channels != 1 && img.channels != 3)) return false;
  png_image out{};
  out.version = PNG_IMAGE_VERSION;
  out.width = img.width;
  out.height = img.height;
  out.format = img.channels == 1 ? PNG_FORMAT_GRAY : PNG_FORMAT_BGR;
  const int ok = png_image_write_to_file(&out, path.c_str(), 0, img.data.data(),
                                         static_cast<png_int_32>(img.width * img.channels), nullptr);
  png_image_free(&out);
  return ok != 0;
}

}  // namespace zvp
