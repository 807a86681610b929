#include "core/render/png_writer.h"

#include <zlib.h>

#include <array>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <string>

namespace exo {
namespace {

void PutU32(std::vector<uint8_t>& out, uint32_t v) {
  out.push_back(static_cast<uint8_t>(v >> 24));
  out.push_back(static_cast<uint8_t>(v >> 16));
  out.push_back(static_cast<uint8_t>(v >> 8));
  out.push_back(static_cast<uint8_t>(v));
}

// a chunk is length, type, data, CRC-32 of type + data (PNG spec §5.3)
void PutChunk(std::vector<uint8_t>& out, const char (&type)[5], const uint8_t* data,
              std::size_t size) {
  PutU32(out, static_cast<uint32_t>(size));
  const std::size_t type_at = out.size();
  out.insert(out.end(), type, type + 4);
  out.insert(out.end(), data, data + size);
  const uLong crc = crc32(crc32(0L, Z_NULL, 0), out.data() + type_at, static_cast<uInt>(4 + size));
  PutU32(out, static_cast<uint32_t>(crc));
}

}  // namespace

std::vector<uint8_t> EncodePng(std::span<const uint8_t> rgb, int width, int height) {
  if (width <= 0 || height <= 0) {
    throw std::invalid_argument("EncodePng: image size " + std::to_string(width) + "x" +
                                std::to_string(height) + " is not positive");
  }
  const std::size_t row = static_cast<std::size_t>(width) * 3;
  if (rgb.size() != row * static_cast<std::size_t>(height)) {
    throw std::invalid_argument("EncodePng: " + std::to_string(rgb.size()) + " bytes for a " +
                                std::to_string(width) + "x" + std::to_string(height) +
                                " RGB image, expected " + std::to_string(row * height));
  }
  // scanlines, each prefixed by its filter type (0: none)
  std::vector<uint8_t> raw((row + 1) * height);
  for (int y = 0; y < height; ++y) {
    raw[y * (row + 1)] = 0;
    std::memcpy(&raw[y * (row + 1) + 1], rgb.data() + y * row, row);
  }
  uLongf packed_size = compressBound(static_cast<uLong>(raw.size()));
  std::vector<uint8_t> packed(packed_size);
  const int z = compress2(packed.data(), &packed_size, raw.data(), static_cast<uLong>(raw.size()),
                          Z_DEFAULT_COMPRESSION);
  if (z != Z_OK) {
    throw std::runtime_error("EncodePng: zlib compress2 failed with code " + std::to_string(z));
  }

  std::vector<uint8_t> png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  png.reserve(8 + 25 + 12 + packed_size + 12);
  std::vector<uint8_t> ihdr;
  PutU32(ihdr, static_cast<uint32_t>(width));
  PutU32(ihdr, static_cast<uint32_t>(height));
  ihdr.insert(ihdr.end(),
              {8, 2, 0, 0, 0});  // bit depth, colour type RGB, deflate, filter, no interlace
  PutChunk(png, "IHDR", ihdr.data(), ihdr.size());
  PutChunk(png, "IDAT", packed.data(), packed_size);
  PutChunk(png, "IEND", nullptr, 0);
  return png;
}

void WritePng(const std::filesystem::path& path, std::span<const uint8_t> rgb, int width,
              int height) {
  std::vector<uint8_t> png;
  try {
    png = EncodePng(rgb, width, height);
  } catch (const std::exception& e) {
    throw std::runtime_error("WritePng " + path.string() + ": " + e.what());
  }
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) {
    throw std::runtime_error("WritePng: cannot open " + path.string() + " for writing");
  }
  out.write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
  out.close();
  if (!out) {
    throw std::runtime_error("WritePng: writing " + path.string() + " failed");
  }
}

}  // namespace exo
