#include "kousen/image/image_io.h"

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfOutputFile.h>
#include <fmt/format.h>
#include <jerror.h>  // after jpeglib.h, which it needs
#include <jpeglib.h>
#include <png.h>

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cmath>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <memory>
#include <sstream>
#include <vector>

#include "kousen/util/atomic_file.h"
#include "kousen/util/error.h"

namespace kousen {

namespace {

using FilePtr = std::unique_ptr<FILE, int (*)(FILE*)>;

FilePtr openFile(const std::filesystem::path& path, const char* mode) {
  FilePtr f(std::fopen(path.c_str(), mode), &std::fclose);
  if (!f)
    throw std::runtime_error(
        fmt::format("{}: cannot open: {}", path.string(), std::strerror(errno)));
  return f;
}

// Deflate (PNG, EXR's ZIP) never expands data more than about 1032 times.
constexpr uint64_t kDeflateMaxRatio = 1032;

// Refuses, before anything is allocated, an image larger than Kousen renders, or one whose
// `decodedBytes` could not come out of a file of its size at `maxRatio`: the header lies, and
// believing it would take far more memory than the file justifies.
void checkDecodedSize(const std::filesystem::path& path, int64_t w, int64_t h,
                      uint64_t decodedBytes, uint64_t maxRatio) {
  if (w <= 0 || h <= 0 || w > kMaxImageSide || h > kMaxImageSide)
    throw InputError(fmt::format("{}: claims {} x {} pixels; images may be at most {} x {}",
                                 path.string(), w, h, kMaxImageSide, kMaxImageSide));
  std::error_code ec;
  const uint64_t fileBytes = std::filesystem::file_size(path, ec);
  if (!ec && decodedBytes / maxRatio > fileBytes)
    throw InputError(fmt::format(
        "{}: claims {} x {} pixels, more than a file of {} bytes can hold (truncated or corrupt)",
        path.string(), w, h, fileBytes));
}

// libpng reports through callbacks: keep the message for our exception instead of printing it.
void pngError(png_structp png, png_const_charp message) {
  *static_cast<std::string*>(png_get_error_ptr(png)) = message;
  png_longjmp(png, 1);
}
void pngWarning(png_structp, png_const_charp) {}

float clamp01(float v) { return std::isnan(v) ? 0.0f : std::clamp(v, 0.0f, 1.0f); }

void writePng(const Image& image, const std::filesystem::path& path, Encoding encoding) {
  std::vector<uint8_t> rgb(size_t(image.width) * image.height * 3);
  for (size_t i = 0; i < image.pixels.size(); ++i)
    for (int c = 0; c < 3; ++c) {
      const float v = image.pixels[i][c];
      rgb[3 * i + c] = encoding == Encoding::kColour ? encodeSrgb8Fast(v)
                                                     : uint8_t(std::lround(clamp01(v) * 255.0f));
    }
  FilePtr f = openFile(path, "wb");
  std::string pngMessage;
  png_structp png =
      png_create_write_struct(PNG_LIBPNG_VER_STRING, &pngMessage, pngError, pngWarning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!info) throw std::runtime_error("libpng: out of memory");
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw std::runtime_error(fmt::format("{}: PNG write failed: {}", path.string(), pngMessage));
  }
  png_init_io(png, f.get());
  // For speed over size: zlib's fastest level with every row Sub-filtered, since a render's
  // image is rewritten at every preview, and EXR is there for the archive (the time and size
  // against the defaults are in docs/performance.md).
  png_set_compression_level(png, 1);
  png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_SUB);
  png_set_IHDR(png, info, image.width, image.height, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  if (encoding == Encoding::kColour) png_set_sRGB(png, info, PNG_sRGB_INTENT_PERCEPTUAL);
  png_write_info(png, info);
  for (int y = 0; y < image.height; ++y) png_write_row(png, &rgb[size_t(y) * image.width * 3]);
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  if (std::fflush(f.get()) != 0)
    throw std::runtime_error(
        fmt::format("{}: write failed: {}", path.string(), std::strerror(errno)));
}

Image readPng(const std::filesystem::path& path) {
  FilePtr f = openFile(path, "rb");
  std::string pngMessage;
  // libpng's state is freed however this function is left: by returning, by our exceptions
  // (a header that lies) or by its error callback's longjmp.
  struct Reader {
    png_structp png = nullptr;
    png_infop info = nullptr;
    ~Reader() { png_destroy_read_struct(&png, info ? &info : nullptr, nullptr); }
  } r;
  r.png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &pngMessage, pngError, pngWarning);
  r.info = r.png ? png_create_info_struct(r.png) : nullptr;
  if (!r.info) throw std::runtime_error("libpng: out of memory");
  png_structp png = r.png;
  png_infop info = r.info;
  Image image;
  std::vector<uint8_t> row;
  if (setjmp(png_jmpbuf(png)))
    throw InputError(fmt::format("{}: not a readable PNG: {}", path.string(), pngMessage));
  png_init_io(png, f.get());
  png_read_info(png, info);
  png_set_expand(png);
  png_set_strip_16(png);
  png_set_strip_alpha(png);
  png_set_gray_to_rgb(png);
  png_read_update_info(png, info);
  checkDecodedSize(path, png_get_image_width(png, info), png_get_image_height(png, info),
                   uint64_t(png_get_rowbytes(png, info) + 1) * png_get_image_height(png, info),
                   kDeflateMaxRatio);
  image = Image(int(png_get_image_width(png, info)), int(png_get_image_height(png, info)));
  row.resize(png_get_rowbytes(png, info));
  for (int y = 0; y < image.height; ++y) {
    png_read_row(png, row.data(), nullptr);
    for (int x = 0; x < image.width; ++x)
      image.at(x, y) = {decodeSrgb8(row[3 * x]), decodeSrgb8(row[3 * x + 1]),
                        decodeSrgb8(row[3 * x + 2])};
  }
  return image;
}

// Our RGB float pixels as OpenEXR slices; `origin` is where pixel (0, 0) of the data window is.
Imf::FrameBuffer rgbSlices(char* origin, int width) {
  const size_t xStride = sizeof(Rgb), yStride = sizeof(Rgb) * size_t(width);
  Imf::FrameBuffer fb;
  fb.insert("R", Imf::Slice(Imf::FLOAT, origin, xStride, yStride));
  fb.insert("G", Imf::Slice(Imf::FLOAT, origin + sizeof(float), xStride, yStride));
  fb.insert("B", Imf::Slice(Imf::FLOAT, origin + 2 * sizeof(float), xStride, yStride));
  return fb;
}

void writeExr(const Image& image, const std::filesystem::path& path) {
  Imf::Header header(image.width, image.height);
  for (const char* c : {"R", "G", "B"}) header.channels().insert(c, Imf::Channel(Imf::FLOAT));
  Imf::OutputFile file(path.c_str(), header);
  file.setFrameBuffer(rgbSlices(
      const_cast<char*>(reinterpret_cast<const char*>(image.pixels.data())), image.width));
  file.writePixels(image.height);
}

Image readExr(const std::filesystem::path& path) {
  Imf::InputFile file(path.c_str());
  const Imath::Box2i dw = file.header().dataWindow();
  const int64_t w = int64_t(dw.max.x) - dw.min.x + 1, h = int64_t(dw.max.y) - dw.min.y + 1;
  // Half-float channels compress at most deflate's ratio: four bytes of ours per byte decoded.
  checkDecodedSize(path, w, h, uint64_t(w) * uint64_t(h) * 6, kDeflateMaxRatio);
  Image image(static_cast<int>(w), static_cast<int>(h));
  char* origin = reinterpret_cast<char*>(image.pixels.data()) -
                 (size_t(dw.min.x) + size_t(dw.min.y) * image.width) * sizeof(Rgb);
  file.setFrameBuffer(rgbSlices(origin, image.width));
  file.readPixels(dw.min.y, dw.max.y);
  return image;
}

// Portable float map: a text header, then little-endian float rows from the bottom up.
void writePfm(const Image& image, const std::filesystem::path& path) {
  FilePtr f = openFile(path, "wb");
  std::fprintf(f.get(), "PF\n%d %d\n-1.0\n", image.width, image.height);
  for (int y = image.height - 1; y >= 0; --y)
    if (std::fwrite(&image.at(0, y), sizeof(Rgb), image.width, f.get()) != size_t(image.width))
      throw std::runtime_error(
          fmt::format("{}: write failed: {}", path.string(), std::strerror(errno)));
  if (std::fflush(f.get()) != 0)
    throw std::runtime_error(
        fmt::format("{}: write failed: {}", path.string(), std::strerror(errno)));
}

Image readPfm(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::string magic;
  int w = 0, h = 0;
  double scale = 0;
  in >> magic >> w >> h >> scale;
  in.get();  // the single whitespace byte before the raster
  if (!in || magic != "PF" || w <= 0 || h <= 0 || scale >= 0)
    throw InputError(fmt::format("{}: not a little-endian colour PFM", path.string()));
  // The raster is stored raw: the file must hold all of it before we allocate it.
  checkDecodedSize(path, w, h, uint64_t(w) * uint64_t(h) * sizeof(Rgb), 1);
  Image image(w, h);
  for (int y = h - 1; y >= 0; --y)
    in.read(reinterpret_cast<char*>(&image.at(0, y)), std::streamsize(sizeof(Rgb) * w));
  if (!in) throw InputError(fmt::format("{}: truncated PFM", path.string()));
  return image;
}

// Truevision TGA: an 18-byte header, an ID field, then pixels (BGR or BGRA, or grey), raw
// (types 2, 3) or run-length encoded in packets of up to 128 pixels (10, 11); bottom-up unless
// descriptor bit 5 says top-down. Colour-mapped images are not read.
Image readTga(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  uint8_t header[18];
  if (!in.read(reinterpret_cast<char*>(header), 18))
    throw InputError(fmt::format("{}: not a readable TGA: shorter than its header", path.string()));
  const int idLength = header[0], colourMapType = header[1], type = header[2];
  const int w = header[12] | header[13] << 8, h = header[14] | header[15] << 8;
  const int bits = header[16];
  const bool topDown = header[17] & 0x20, rle = type == 10 || type == 11;
  const bool grey = type == 3 || type == 11;
  if (colourMapType != 0 || !(type == 2 || type == 3 || type == 10 || type == 11))
    throw InputError(
        fmt::format("{}: not a readable TGA: only true-colour and grey images are read (type {})",
                    path.string(), type));
  if (grey ? bits != 8 : bits != 24 && bits != 32)
    throw InputError(fmt::format("{}: not a readable TGA: {} bits per pixel", path.string(), bits));
  const int bytes = bits / 8;
  // A packet of one repeated pixel (1 + bytes) stands for 128 of them.
  checkDecodedSize(path, w, h, uint64_t(w) * uint64_t(h) * uint64_t(bytes),
                   rle ? uint64_t(128 * bytes) / uint64_t(1 + bytes) + 1 : 1);
  in.ignore(idLength);
  Image image(w, h);
  const size_t count = size_t(w) * size_t(h);
  std::vector<uint8_t> pixel(static_cast<size_t>(bytes));
  auto store = [&](size_t i) {
    const int x = int(i % size_t(w)), y = topDown ? int(i / size_t(w)) : h - 1 - int(i / size_t(w));
    image.at(x, y) = grey
                         ? Rgb{decodeSrgb8(pixel[0])}
                         : Rgb{decodeSrgb8(pixel[2]), decodeSrgb8(pixel[1]), decodeSrgb8(pixel[0])};
  };
  auto readPixel = [&] { return bool(in.read(reinterpret_cast<char*>(pixel.data()), bytes)); };
  for (size_t i = 0; i < count;) {
    int run = 1;
    bool repeated = false;
    if (rle) {
      const int packet = in.get();
      if (packet < 0) break;
      run = (packet & 0x7f) + 1, repeated = packet & 0x80;
      if (i + size_t(run) > count)
        throw InputError(fmt::format("{}: not a readable TGA: a run crosses the end of the image",
                                     path.string()));
    }
    if (repeated && !readPixel()) break;
    for (int k = 0; k < run; ++k, ++i) {
      if (!repeated && !readPixel())
        throw InputError(fmt::format("{}: not a readable TGA: truncated", path.string()));
      store(i);
    }
    if (!in) throw InputError(fmt::format("{}: not a readable TGA: truncated", path.string()));
  }
  if (!in) throw InputError(fmt::format("{}: not a readable TGA: truncated", path.string()));
  return image;
}

// Radiance RGBE (.hdr): a text header, "-Y height +X width", then scanlines of 4-byte RGBE
// pixels, each either flat or run-length encoded channel by channel.
Image readHdr(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  std::getline(in, line);
  if (!in || (line != "#?RADIANCE" && line != "#?RGBE"))
    throw InputError(fmt::format("{}: not a Radiance HDR file", path.string()));
  while (std::getline(in, line) && !line.empty())
    if (line.starts_with("FORMAT=") && line != "FORMAT=32-bit_rle_rgbe")
      throw InputError(fmt::format("{}: unsupported {}", path.string(), line));
  std::getline(in, line);
  std::istringstream size(line);
  std::string ys, xs;
  int h = 0, w = 0;
  size >> ys >> h >> xs >> w;
  if (!in || ys != "-Y" || xs != "+X")
    throw InputError(
        fmt::format("{}: unsupported orientation '{}' (only -Y H +X W)", path.string(), line));
  // A run of up to 127 bytes costs 2: no valid file decodes to more than 64 times its size.
  checkDecodedSize(path, w, h, uint64_t(w) * uint64_t(h) * 4, 64);
  Image image(w, h);
  std::vector<uint8_t> row(size_t(w) * 4);
  auto byte = [&] {
    const int c = in.get();
    if (c == EOF) throw InputError(fmt::format("{}: truncated", path.string()));
    return uint8_t(c);
  };
  for (int y = 0; y < h; ++y) {
    const uint8_t b0 = byte(), b1 = byte(), b2 = byte(), b3 = byte();
    if (w >= 8 && w < 0x8000 && b0 == 2 && b1 == 2 && ((b2 << 8) | b3) == w) {
      for (int c = 0; c < 4; ++c)
        for (int x = 0; x < w;) {
          int count = byte();
          const bool run = count > 128;
          if (run) count -= 128;
          if (count == 0 || x + count > w)
            throw InputError(
                fmt::format("{}: row {}: a run crosses the end of the row", path.string(), y));
          const uint8_t value = run ? byte() : 0;
          for (int k = 0; k < count; ++k, ++x) row[size_t(x) * 4 + c] = run ? value : byte();
        }
    } else {  // flat pixels; the four bytes read are the first one
      row[0] = b0, row[1] = b1, row[2] = b2, row[3] = b3;
      for (size_t i = 4; i < row.size(); ++i) row[i] = byte();
    }
    for (int x = 0; x < w; ++x) {
      const uint8_t* p = &row[size_t(x) * 4];
      const float f = p[3] ? std::ldexp(1.0f, int(p[3]) - (128 + 8)) : 0;
      image.at(x, y) = {p[0] * f, p[1] * f, p[2] * f};
    }
  }
  return image;
}

// JPEG codes a flat 8×8 block of three channels in a few bits, so its ratio can be far above
// deflate's; this bound only refuses headers no real file could back.
constexpr uint64_t kJpegMaxRatio = 4096;

// libjpeg reports fatal errors through error_exit, which must not return: keep the message and
// jump back to the reader, which turns it into an exception.
struct JpegError {
  jpeg_error_mgr manager;
  std::jmp_buf jump;
  char message[JMSG_LENGTH_MAX];
  bool truncated = false;
};
[[noreturn]] void jpegErrorExit(j_common_ptr cinfo) {
  auto* error = reinterpret_cast<JpegError*>(cinfo->err);
  (*cinfo->err->format_message)(cinfo, error->message);
  std::longjmp(error->jump, 1);
}

Image readJpeg(const std::filesystem::path& path) {
  FilePtr f = openFile(path, "rb");
  jpeg_decompress_struct cinfo;
  JpegError error;
  cinfo.err = jpeg_std_error(&error.manager);
  error.manager.error_exit = jpegErrorExit;
  // Warnings (stray bytes between markers and the like) are let pass, but a file that ends
  // early would come back with its missing part grey: that is refused after decoding.
  error.manager.emit_message = [](j_common_ptr c, int level) {
    if (level < 0 && c->err->msg_code == JWRN_JPEG_EOF)
      reinterpret_cast<JpegError*>(c->err)->truncated = true;
  };
  jpeg_create_decompress(&cinfo);
  struct Guard {
    jpeg_decompress_struct* cinfo;
    ~Guard() { jpeg_destroy_decompress(cinfo); }
  } guard{&cinfo};
  Image image;
  std::vector<uint8_t> row;
  if (setjmp(error.jump))
    throw InputError(fmt::format("{}: not a readable JPEG: {}", path.string(), error.message));
  jpeg_stdio_src(&cinfo, f.get());
  jpeg_read_header(&cinfo, TRUE);
  cinfo.out_color_space = JCS_RGB;
  checkDecodedSize(path, cinfo.image_width, cinfo.image_height,
                   uint64_t(cinfo.image_width) * cinfo.image_height * 3, kJpegMaxRatio);
  jpeg_start_decompress(&cinfo);
  image = Image(int(cinfo.output_width), int(cinfo.output_height));
  row.resize(size_t(cinfo.output_width) * cinfo.output_components);
  while (cinfo.output_scanline < cinfo.output_height) {
    JSAMPROW rows[1] = {row.data()};
    const int y = int(cinfo.output_scanline);
    jpeg_read_scanlines(&cinfo, rows, 1);
    for (int x = 0; x < image.width; ++x)
      image.at(x, y) = {decodeSrgb8(row[3 * x]), decodeSrgb8(row[3 * x + 1]),
                        decodeSrgb8(row[3 * x + 2])};
  }
  jpeg_finish_decompress(&cinfo);
  if (error.truncated)
    throw InputError(
        fmt::format("{}: not a readable JPEG: the file ends before the image does", path.string()));
  return image;
}

std::string lowerExtension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  return ext;
}

}  // namespace

uint8_t encodeSrgb8(float linear) {
  const float v = clamp01(linear);
  const float s = v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1 / 2.4f) - 0.055f;
  return uint8_t(std::lround(s * 255.0f));
}

uint8_t encodeSrgb8Fast(float linear) {
  // threshold[k]: the least float that encodes to k or more (encodeSrgb8 rises with its
  // argument), found by bisection on the floats' bits; start[b]: the code at the start of
  // bin b of [0, 1], from which a scan over at most a few thresholds finds the code.
  constexpr int kBins = 4096;
  struct Table {
    float threshold[257];
    uint8_t start[kBins + 1];
  };
  static const Table table = [] {
    Table t{};
    for (int k = 1; k <= 255; ++k) {
      uint32_t lo = 0, hi = std::bit_cast<uint32_t>(1.0f);  // encode(lo) < k ≤ encode(hi)
      while (hi - lo > 1) {
        const uint32_t mid = lo + (hi - lo) / 2;
        (encodeSrgb8(std::bit_cast<float>(mid)) >= k ? hi : lo) = mid;
      }
      t.threshold[k] = std::bit_cast<float>(hi);
    }
    t.threshold[0] = -std::numeric_limits<float>::infinity();
    t.threshold[256] = std::numeric_limits<float>::infinity();
    for (int b = 0; b <= kBins; ++b) t.start[b] = encodeSrgb8(float(b) / kBins);
    return t;
  }();
  const float v = clamp01(linear);
  int k = table.start[int(v * kBins)];
  while (v >= table.threshold[k + 1]) ++k;
  return uint8_t(k);
}

float decodeSrgb8(uint8_t value) {
  const float s = value / 255.0f;
  return s <= 0.04045f ? s / 12.92f : std::pow((s + 0.055f) / 1.055f, 2.4f);
}

ImageFormat imageFormatFor(const std::filesystem::path& path) {
  const std::string ext = lowerExtension(path);
  if (ext == ".png") return ImageFormat::kPng;
  if (ext == ".exr") return ImageFormat::kExr;
  if (ext == ".pfm") return ImageFormat::kPfm;
  throw InputError(
      fmt::format("{}: unknown image format '{}'; use .png, .exr or .pfm", path.string(), ext));
}

void writeImage(const Image& image, const std::filesystem::path& path, Encoding encoding) {
  const ImageFormat format = imageFormatFor(path);
  try {
    replaceAtomically(path, [&](const std::filesystem::path& tmp) {
      switch (format) {
        case ImageFormat::kPng:
          writePng(image, tmp, encoding);
          break;
        case ImageFormat::kExr:
          writeExr(image, tmp);
          break;
        case ImageFormat::kPfm:
          writePfm(image, tmp);
          break;
      }
    });
  } catch (const std::exception& e) {
    throw std::runtime_error(fmt::format("{}: cannot write image: {}", path.string(), e.what()));
  }
}

const std::vector<float>* LayeredImage::find(std::string_view name) const {
  for (const auto& [n, values] : channels)
    if (n == name) return &values;
  return nullptr;
}

Image LayeredImage::rgb(std::string_view prefix, const std::filesystem::path& path,
                        std::string_view names) const {
  Image image(width, height);
  for (int c = 0; c < 3; ++c) {
    const std::string name = fmt::format("{}{}", prefix, names[size_t(c)]);
    const std::vector<float>* values = find(name);
    if (!values) throw InputError(fmt::format("{}: has no channel {}", path.string(), name));
    for (size_t i = 0; i < image.pixels.size(); ++i) image.pixels[i][c] = (*values)[i];
  }
  return image;
}

void writeLayeredExr(const LayeredImage& image, const std::filesystem::path& path) {
  try {
    replaceAtomically(path, [&](const std::filesystem::path& tmp) {
      Imf::Header header(image.width, image.height);
      Imf::FrameBuffer fb;
      for (const auto& [name, values] : image.channels) {
        if (values.size() != size_t(image.width) * size_t(image.height))
          throw std::logic_error("writeLayeredExr: a channel is not the image's size");
        header.channels().insert(name, Imf::Channel(Imf::FLOAT));
        fb.insert(name, Imf::Slice(Imf::FLOAT,
                                   const_cast<char*>(reinterpret_cast<const char*>(values.data())),
                                   sizeof(float), sizeof(float) * size_t(image.width)));
      }
      Imf::OutputFile file(tmp.c_str(), header);
      file.setFrameBuffer(fb);
      file.writePixels(image.height);
    });
  } catch (const std::exception& e) {
    throw std::runtime_error(fmt::format("{}: cannot write image: {}", path.string(), e.what()));
  }
}

LayeredImage readLayeredExr(const std::filesystem::path& path) {
  checkReadableFile(path, "image");
  try {
    Imf::InputFile file(path.c_str());
    const Imath::Box2i dw = file.header().dataWindow();
    const int64_t w = int64_t(dw.max.x) - dw.min.x + 1, h = int64_t(dw.max.y) - dw.min.y + 1;
    size_t count = 0;
    for (auto it = file.header().channels().begin(); it != file.header().channels().end(); ++it)
      ++count;
    // As readExr: half-float channels compress at most deflate's ratio.
    checkDecodedSize(path, w, h, uint64_t(w) * uint64_t(h) * 2 * std::max<size_t>(count, 1),
                     kDeflateMaxRatio);
    LayeredImage image{int(w), int(h), {}};
    image.channels.reserve(count);
    Imf::FrameBuffer fb;
    for (auto it = file.header().channels().begin(); it != file.header().channels().end(); ++it) {
      auto& [name, values] = image.channels.emplace_back(it.name(), std::vector<float>());
      values.resize(size_t(w) * size_t(h));
      char* origin = reinterpret_cast<char*>(values.data()) -
                     (size_t(dw.min.x) + size_t(dw.min.y) * size_t(w)) * sizeof(float);
      fb.insert(name, Imf::Slice(Imf::FLOAT, origin, sizeof(float), sizeof(float) * size_t(w)));
    }
    file.setFrameBuffer(fb);
    file.readPixels(dw.min.y, dw.max.y);
    return image;
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw InputError(fmt::format("{}: not a readable EXR: {}", path.string(),
                                 std::string(e.what()).substr(0, 200)));
  }
}

Image readImage(const std::filesystem::path& path) {
  checkReadableFile(path, "image");
  // Read only, never written:
  const std::string ext = lowerExtension(path);
  if (ext == ".hdr") return readHdr(path);
  if (ext == ".jpg" || ext == ".jpeg") return readJpeg(path);
  if (ext == ".tga") return readTga(path);
  switch (imageFormatFor(path)) {
    case ImageFormat::kPng:
      return readPng(path);
    case ImageFormat::kExr:
      try {
        return readExr(path);
      } catch (const InputError&) {
        throw;
      } catch (const std::exception& e) {  // OpenEXR's own exceptions for a malformed file
        throw InputError(fmt::format("{}: not a readable EXR: {}", path.string(),
                                     std::string(e.what()).substr(0, 200)));
      }
    case ImageFormat::kPfm:
      return readPfm(path);
  }
  throw std::logic_error("unreachable");
}

}  // namespace kousen
