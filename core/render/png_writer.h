#pragma once
// PNG encoding of 8-bit RGB images (offscreen renders, report figures), written with zlib only.

#include <cstdint>
#include <filesystem>
#include <span>
#include <vector>

namespace exo {

/// Encodes an 8-bit RGB image (rows top-down, width*height*3 bytes) as a complete PNG file in
/// memory: signature, IHDR (colour type 2, bit depth 8, no interlace), one IDAT (zlib stream of
/// filter-type-0 scanlines), IEND; chunk CRCs by zlib's crc32. Throws std::invalid_argument when
/// the size is not positive or rgb.size() != width*height*3, std::runtime_error if zlib fails.
/// Any thread.
std::vector<uint8_t> EncodePng(std::span<const uint8_t> rgb, int width, int height);

/// Writes EncodePng(rgb, width, height) to `path` (replacing the file). Throws
/// std::runtime_error naming the path on any failure: bad size (EncodePng's message), zlib
/// failure, or a file that cannot be opened or written. Any thread.
void WritePng(const std::filesystem::path& path, std::span<const uint8_t> rgb, int width,
              int height);

}  // namespace exo
