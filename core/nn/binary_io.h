#pragma once
// Little-endian binary encoding and the checked file envelope shared by model files
// (core/nn/model_file.h) and training checkpoints (core/learn/trpo_checkpoint.h).
//
// Envelope layout (all integers little-endian):
//   magic (8 bytes) | format version (u32) | payload size (u64) | CRC-32 of payload (u32) | payload

#include <bit>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace exo {

static_assert(std::endian::native == std::endian::little,
              "model files are written in host order, which must be little-endian");

/// Size of the envelope header in bytes.
inline constexpr std::size_t kEnvelopeHeaderSize = 8 + 4 + 8 + 4;

/// CRC-32 (IEEE 802.3, reflected polynomial 0xEDB88320) of `bytes`.
uint32_t Crc32(std::string_view bytes);

/// Appends little-endian scalars and arrays to a byte string.
class BinaryWriter {
 public:
  void U8(uint8_t v) { Raw(&v, sizeof v); }
  void U32(uint32_t v) { Raw(&v, sizeof v); }
  void U64(uint64_t v) { Raw(&v, sizeof v); }
  void I64(int64_t v) { Raw(&v, sizeof v); }
  void F32(float v) { Raw(&v, sizeof v); }
  void F64(double v) { Raw(&v, sizeof v); }
  void Floats(const float* v, std::size_t n) { Raw(v, n * sizeof(float)); }
  void Doubles(const double* v, std::size_t n) { Raw(v, n * sizeof(double)); }
  /// u32 length followed by the bytes.
  void String(std::string_view s);
  /// The bytes written so far.
  const std::string& bytes() const { return bytes_; }

 private:
  void Raw(const void* data, std::size_t n);
  std::string bytes_;
};

/// Reads what BinaryWriter wrote, with bounds checks. Every failure throws std::runtime_error
/// "<context>: <what>", where context names the file (e.g. "policy model file 'a.bin'").
class BinaryReader {
 public:
  /// Reads from `bytes` (not owned: must outlive the reader).
  BinaryReader(std::string_view bytes, std::string context);

  uint8_t U8();
  uint32_t U32();
  uint64_t U64();
  int64_t I64();
  float F32();
  double F64();
  void Floats(float* out, std::size_t n);
  void Doubles(double* out, std::size_t n);
  /// A String() of at most `max_length` bytes.
  std::string String(std::size_t max_length = 4096);
  /// Bytes not yet read.
  std::size_t remaining() const { return bytes_.size() - position_; }
  /// Throws unless every byte was read.
  void ExpectEnd();
  /// Throws std::runtime_error("<context>: <what>").
  [[noreturn]] void Fail(const std::string& what) const;
  const std::string& context() const { return context_; }

 private:
  void Raw(void* out, std::size_t n);
  std::string_view bytes_;
  std::size_t position_ = 0;
  std::string context_;
};

/// Writes envelope + `payload` to `path` atomically: to a temporary file in the same directory,
/// flushed and fsync'ed, then renamed over `path`, so `path` is either the old or the new file,
/// never a half-written one. `magic` must be 8 bytes. Throws std::runtime_error naming the file.
void WriteEnvelopedFile(const std::string& path, std::string_view magic, uint32_t format_version,
                        std::string_view payload);

/// Reads and checks an envelope written by WriteEnvelopedFile and returns the payload. `kind`
/// names the file type in messages ("policy model file"). Throws std::runtime_error
/// "<kind> '<path>': <what>" for: not found / unreadable, truncated (expected N bytes, got M),
/// bad magic, wrong format version (found X, supported Y), trailing bytes, checksum mismatch.
std::string ReadEnvelopedFile(const std::string& path, std::string_view magic,
                              uint32_t supported_version, std::string_view kind);
/// As above for a format that reads versions oldest..newest; the file's version goes to
/// `*version`. The message for another version names the supported range.
std::string ReadEnvelopedFile(const std::string& path, std::string_view magic,
                              uint32_t oldest_version, uint32_t newest_version,
                              std::string_view kind, uint32_t* version);

/// "<kind> '<path>'", the prefix of every message about a file.
std::string FileContext(std::string_view kind, const std::string& path);

}  // namespace exo
