#include "jpeg_codec.h"

#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <stdexcept>

// clang-format off
#include <jpeglib.h>
#include <png.h>
// clang-format on

namespace naovi::camera::detail {

namespace {

// libjpeg reports errors through error_exit, which must not return: jump back to the caller. The
// functions that call setjmp hold only trivially destructible locals between setjmp and longjmp.
struct JpegErr {
  jpeg_error_mgr mgr;
  std::jmp_buf jump;
  char message[JMSG_LENGTH_MAX];
  bool warned;
};

void jpegErrorExit(j_common_ptr cinfo) {
  auto* e = reinterpret_cast<JpegErr*>(cinfo->err);
  (*cinfo->err->format_message)(cinfo, e->message);
  std::longjmp(e->jump, 1);
}

// Warnings (corrupt data that libjpeg papers over with grey) count as damage: keep the first message.
void jpegEmit(j_common_ptr cinfo, int level) {
  auto* e = reinterpret_cast<JpegErr*>(cinfo->err);
  if (level < 0 && !e->warned) {
    (*cinfo->err->format_message)(cinfo, e->message);
    e->warned = true;
  }
}

// Returns 0 on success, 1 on a libjpeg error (message in err.message), 2 on a bad output buffer.
int decodeImpl(const std::uint8_t* data, std::size_t size, bool headerOnly, bool wantRgb, std::uint8_t* out,
               std::size_t outSize, std::size_t stride, DecodedJpeg* info, JpegErr* err) {
  jpeg_decompress_struct cinfo;
  std::memset(&cinfo, 0, sizeof cinfo);
  cinfo.err = jpeg_std_error(&err->mgr);
  err->mgr.error_exit = jpegErrorExit;
  err->mgr.emit_message = jpegEmit;
  err->warned = false;
  err->message[0] = 0;
  if (setjmp(err->jump)) {
    jpeg_destroy_decompress(&cinfo);
    return 1;
  }
  jpeg_create_decompress(&cinfo);
  jpeg_mem_src(&cinfo, data, static_cast<unsigned long>(size));
  jpeg_read_header(&cinfo, TRUE);
  info->width = static_cast<int>(cinfo.image_width);
  info->height = static_cast<int>(cinfo.image_height);
  info->components = cinfo.num_components;
  if (headerOnly) {
    jpeg_destroy_decompress(&cinfo);
    return 0;
  }
  if (cinfo.num_components == 3 && wantRgb)
    cinfo.out_color_space = JCS_RGB;
  else
    cinfo.out_color_space = cinfo.jpeg_color_space;  // no conversion: the components as stored
  jpeg_start_decompress(&cinfo);
  const std::size_t rowBytes = static_cast<std::size_t>(cinfo.output_width) * cinfo.output_components;
  if (stride < rowBytes || outSize < stride * (cinfo.output_height - 1) + rowBytes) {
    jpeg_destroy_decompress(&cinfo);
    return 2;
  }
  info->components = cinfo.output_components;
  while (cinfo.output_scanline < cinfo.output_height) {
    JSAMPROW row = out + stride * cinfo.output_scanline;
    jpeg_read_scanlines(&cinfo, &row, 1);
  }
  jpeg_finish_decompress(&cinfo);
  jpeg_destroy_decompress(&cinfo);
  return 0;
}

}  // namespace

DecodedJpeg jpegInfo(const std::uint8_t* data, std::size_t size, const std::string& where) {
  DecodedJpeg info;
  JpegErr err;
  if (decodeImpl(data, size, true, false, nullptr, 0, 0, &info, &err) != 0)
    throw std::runtime_error(where + ": not a readable JPEG (" + err.message + ")");
  return info;
}

DecodedJpeg decodeJpeg(const std::uint8_t* data, std::size_t size, bool wantRgb, std::uint8_t* out, std::size_t outSize,
                       std::size_t stride, const std::string& where) {
  DecodedJpeg info;
  JpegErr err;
  const int rc = decodeImpl(data, size, false, wantRgb, out, outSize, stride, &info, &err);
  if (rc == 1) throw std::runtime_error(where + ": JPEG decoding failed (" + err.message + ")");
  if (rc == 2)
    throw std::runtime_error(where + ": JPEG of " + std::to_string(info.width) + "x" + std::to_string(info.height) +
                             " does not fit the output buffer");
  if (err.warned) throw std::runtime_error(where + ": corrupt JPEG data (" + err.message + ")");
  return info;
}

namespace {

struct PngReadState {
  const std::uint8_t* data;
  std::size_t size;
  std::size_t pos;
  char message[256];
};

void pngRead(png_structp png, png_bytep out, png_size_t n) {
  auto* s = static_cast<PngReadState*>(png_get_io_ptr(png));
  if (n > s->size - s->pos) png_error(png, "file ends inside the image data");
  std::memcpy(out, s->data + s->pos, n);
  s->pos += n;
}

void pngError(png_structp png, png_const_charp msg) {
  auto* s = static_cast<PngReadState*>(png_get_error_ptr(png));
  std::snprintf(s->message, sizeof s->message, "%s", msg);
  png_longjmp(png, 1);
}

void pngWarning(png_structp, png_const_charp) {}

// Returns 0 on success, 1 on a libpng error. `rows` receives the RGB image when `pixels` is non-null
// (called twice: first for the size, then with a buffer of that size).
int pngImpl(PngReadState* s, bool headerOnly, std::uint8_t* pixels, std::size_t pixelsSize, int* w, int* h) {
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, s, pngError, pngWarning);
  if (!png) return 1;
  png_infop info = png_create_info_struct(png);
  if (!info) {
    png_destroy_read_struct(&png, nullptr, nullptr);
    return 1;
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    return 1;
  }
  png_set_read_fn(png, s, pngRead);
  png_read_info(png, info);
  *w = static_cast<int>(png_get_image_width(png, info));
  *h = static_cast<int>(png_get_image_height(png, info));
  if (headerOnly || !pixels) {
    png_destroy_read_struct(&png, &info, nullptr);
    return 0;
  }
  // Plain 8-bit RGB with no gamma or colour-space processing: the stored sample values.
  png_set_expand(png);
  png_set_strip_16(png);
  png_set_strip_alpha(png);
  png_set_gray_to_rgb(png);
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  const std::size_t rowBytes = png_get_rowbytes(png, info);
  if (rowBytes != static_cast<std::size_t>(*w) * 3 || pixelsSize < rowBytes * static_cast<std::size_t>(*h)) {
    std::snprintf(s->message, sizeof s->message, "unexpected row size %zu after conversion", rowBytes);
    png_destroy_read_struct(&png, &info, nullptr);
    return 1;
  }
  const int passes = png_set_interlace_handling(png);
  for (int p = 0; p < passes; ++p)
    for (int y = 0; y < *h; ++y) png_read_row(png, pixels + rowBytes * static_cast<std::size_t>(y), nullptr);
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  return 0;
}

}  // namespace

DecodedPng pngInfo(const std::uint8_t* data, std::size_t size, const std::string& where) {
  if (size < 8 || png_sig_cmp(data, 0, 8) != 0) throw std::runtime_error(where + ": not a PNG file (bad signature)");
  PngReadState s{data, size, 0, {0}};
  DecodedPng d;
  if (pngImpl(&s, true, nullptr, 0, &d.width, &d.height) != 0)
    throw std::runtime_error(where + ": bad PNG header at byte " + std::to_string(s.pos) + " (" + s.message + ")");
  if (d.width <= 0 || d.height <= 0) throw std::runtime_error(where + ": PNG of size 0");
  return d;
}

DecodedPng decodePng(const std::uint8_t* data, std::size_t size, const std::string& where) {
  DecodedPng d = pngInfo(data, size, where);
  d.rgb.resize(static_cast<std::size_t>(d.width) * static_cast<std::size_t>(d.height) * 3);
  PngReadState s{data, size, 0, {0}};
  if (pngImpl(&s, false, d.rgb.data(), d.rgb.size(), &d.width, &d.height) != 0)
    throw std::runtime_error(where + ": PNG decoding failed near byte " + std::to_string(s.pos) + " (" + s.message +
                             ")");
  return d;
}

std::vector<std::uint8_t> readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open (" + std::strerror(errno) + ")");
  in.seekg(0, std::ios::end);
  const std::streamoff n = in.tellg();
  if (n < 0) throw std::runtime_error(path + ": cannot read (not a regular file?)");
  in.seekg(0);
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(n));
  if (n > 0 && !in.read(reinterpret_cast<char*>(bytes.data()), n))
    throw std::runtime_error(path + ": read failed after " + std::to_string(in.gcount()) + " bytes");
  return bytes;
}

}  // namespace naovi::camera::detail
