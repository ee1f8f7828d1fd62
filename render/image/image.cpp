#include "render/image/image.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <exception>
#include <string>

#include <Imath/half.h>
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfIO.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfOutputFile.h>

#define STB_IMAGE_WRITE_STATIC
#define STB_IMAGE_WRITE_IMPLEMENTATION
#include "stb_image_write.h"

#include "sim/core/error.h"
#include "sim/io/atomic_file.h"

namespace bubbles::render {

float aces_fitted(float x) {
  // Narkowicz 2015, "ACES Filmic Tone Mapping Curve".
  const float a = 2.51f, b = 0.03f, c = 2.43f, d = 0.59f, e = 0.14f;
  x = std::max(x, 0.0f);
  return clampv((x * (a * x + b)) / (x * (c * x + d) + e), 0.0f, 1.0f);
}

float srgb_oetf(float linear) {
  const float v = clampv(linear, 0.0f, 1.0f);
  return v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f;
}

std::vector<uint8_t> tonemap_srgb8(const Image& img, float exposure_stops) {
  const float scale = std::exp2(exposure_stops);
  std::vector<uint8_t> out(img.beauty.size() * 3);
  for (size_t i = 0; i < img.beauty.size(); ++i) {
    for (int c = 0; c < 3; ++c) {
      float v = img.beauty[i][c];
      if (!std::isfinite(v)) v = v > 0 ? 1e30f : 0.0f;  // +inf -> white, NaN/-inf -> black
      const float s = srgb_oetf(aces_fitted(scale * v));
      out[3 * i + size_t(c)] = uint8_t(std::lround(255.0f * s));
    }
  }
  return out;
}

void write_png(const std::string& path, int width, int height, const std::vector<uint8_t>& rgb8) {
  BUBBLES_CHECK_EQ(rgb8.size(), size_t(width) * size_t(height) * 3);
  std::string bytes;
  auto sink = [](void* ctx, void* data, int size) {
    static_cast<std::string*>(ctx)->append(static_cast<const char*>(data), size_t(size));
  };
  if (stbi_write_png_to_func(sink, &bytes, width, height, 3, rgb8.data(), width * 3) == 0)
    throw WriteError("cannot encode PNG " + path);
  write_file_atomic(path, bytes);
}

namespace {

/// In-memory EXR output, handed to write_file_atomic once complete.
class MemoryOStream : public Imf::OStream {
 public:
  MemoryOStream() : Imf::OStream("memory") {}
  void write(const char c[], int n) override {
    if (pos_ + size_t(n) > bytes_.size()) bytes_.resize(pos_ + size_t(n));
    std::memcpy(&bytes_[pos_], c, size_t(n));
    pos_ += size_t(n);
  }
  uint64_t tellp() override { return pos_; }
  void seekp(uint64_t pos) override { pos_ = size_t(pos); }
  const std::string& bytes() const { return bytes_; }

 private:
  std::string bytes_;
  size_t pos_ = 0;
};

const char* const kHalfChannels[6] = {"R", "G", "B", "N.X", "N.Y", "N.Z"};

}  // namespace

void write_exr(const std::string& path, const Image& img) {
  const size_t n = size_t(img.width) * size_t(img.height);
  BUBBLES_CHECK_EQ(img.beauty.size(), n);
  BUBBLES_CHECK_EQ(img.depth.size(), n);
  BUBBLES_CHECK_EQ(img.normal.size(), n);
  BUBBLES_CHECK_EQ(img.mask.size(), n);
  // Planar channel buffers: 6 half (R, G, B, N.X, N.Y, N.Z), 2 float (Z, mask).
  std::vector<half> hbuf(6 * n);
  std::vector<float> fbuf(2 * n);
  for (size_t i = 0; i < n; ++i) {
    for (int c = 0; c < 3; ++c) {
      hbuf[size_t(c) * n + i] = half(img.beauty[i][c]);
      hbuf[size_t(3 + c) * n + i] = half(img.normal[i][c]);
    }
    fbuf[i] = img.depth[i];
    fbuf[n + i] = float(img.mask[i]);
  }
  MemoryOStream os;
  try {
    Imf::Header header(img.width, img.height);
    header.compression() = Imf::ZIP_COMPRESSION;
    for (const char* name : kHalfChannels) header.channels().insert(name, Imf::Channel(Imf::HALF));
    header.channels().insert("Z", Imf::Channel(Imf::FLOAT));
    header.channels().insert("mask", Imf::Channel(Imf::FLOAT));
    Imf::FrameBuffer fb;
    const size_t hx = sizeof(half), fx = sizeof(float);
    for (int c = 0; c < 6; ++c)
      fb.insert(kHalfChannels[c], Imf::Slice(Imf::HALF, reinterpret_cast<char*>(&hbuf[size_t(c) * n]), hx,
                                              hx * size_t(img.width)));
    fb.insert("Z", Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(&fbuf[0]), fx, fx * size_t(img.width)));
    fb.insert("mask", Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(&fbuf[n]), fx, fx * size_t(img.width)));
    Imf::OutputFile file(os, header);
    file.setFrameBuffer(fb);
    file.writePixels(img.height);
  } catch (const std::exception& e) {
    throw WriteError("cannot encode EXR " + path + ": " + e.what());
  }
  // Temporary name + rename (atomic_temp_path), temporary removed on failure.
  write_file_atomic(path, os.bytes());
}

Image read_exr(const std::string& path) {
  try {
    Imf::InputFile file(path.c_str());
    const Imath::Box2i dw = file.header().dataWindow();
    const int w = dw.max.x - dw.min.x + 1, h = dw.max.y - dw.min.y + 1;
    const Imf::ChannelList& ch = file.header().channels();
    for (const char* name : {"R", "G", "B", "N.X", "N.Y", "N.Z", "Z", "mask"})
      if (ch.findChannel(name) == nullptr)
        throw InputError(path, 0, "", std::string("EXR has no channel '") + name + "'",
                         "an EXR written by bubbles (R, G, B, Z, N.X, N.Y, N.Z, mask)");
    const size_t n = size_t(w) * size_t(h);
    std::vector<float> buf(8 * n);
    const char* names[8] = {"R", "G", "B", "N.X", "N.Y", "N.Z", "Z", "mask"};
    Imf::FrameBuffer fb;
    const size_t fx = sizeof(float);
    // Slices are addressed from the data window's origin (dw.min may be non-zero).
    const ptrdiff_t origin = ptrdiff_t(dw.min.x) + ptrdiff_t(dw.min.y) * w;
    for (int c = 0; c < 8; ++c)
      fb.insert(names[c], Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(&buf[size_t(c) * n] - origin), fx,
                                     fx * size_t(w)));
    file.setFrameBuffer(fb);
    file.readPixels(dw.min.y, dw.max.y);
    Image img(w, h);
    for (size_t i = 0; i < n; ++i) {
      img.beauty[i] = Vec3f(buf[i], buf[n + i], buf[2 * n + i]);
      img.normal[i] = Vec3f(buf[3 * n + i], buf[4 * n + i], buf[5 * n + i]);
      img.depth[i] = buf[6 * n + i];
      img.mask[i] = uint8_t(std::lround(clampv(buf[7 * n + i], 0.0f, 255.0f)));
    }
    return img;
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw InputError(path, 0, "", std::string("cannot read EXR: ") + e.what(), "an OpenEXR file");
  }
}

}  // namespace bubbles::render
