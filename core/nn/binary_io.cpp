#include "core/nn/binary_io.h"

#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <stdexcept>
#include <thread>
#include <utility>

namespace exo {
namespace {

constexpr std::array<uint32_t, 256> MakeCrcTable() {
  std::array<uint32_t, 256> table{};
  for (uint32_t i = 0; i < 256; ++i) {
    uint32_t c = i;
    for (int k = 0; k < 8; ++k) {
      c = (c & 1u) ? (0xEDB88320u ^ (c >> 1)) : (c >> 1);
    }
    table[i] = c;
  }
  return table;
}

constexpr std::array<uint32_t, 256> kCrcTable = MakeCrcTable();

std::string Hex32(uint32_t v) {
  char buffer[16];
  std::snprintf(buffer, sizeof buffer, "0x%08x", v);
  return buffer;
}

std::string Printable(std::string_view s) {
  std::string out;
  for (char c : s) {
    if (c >= 0x20 && c < 0x7f) {
      out += c;
    } else {
      char buffer[8];
      std::snprintf(buffer, sizeof buffer, "\\x%02x", static_cast<unsigned char>(c));
      out += buffer;
    }
  }
  return out;
}

}  // namespace

uint32_t Crc32(std::string_view bytes) {
  uint32_t c = 0xFFFFFFFFu;
  for (char ch : bytes) {
    c = kCrcTable[(c ^ static_cast<unsigned char>(ch)) & 0xFFu] ^ (c >> 8);
  }
  return c ^ 0xFFFFFFFFu;
}

void BinaryWriter::String(std::string_view s) {
  U32(static_cast<uint32_t>(s.size()));
  Raw(s.data(), s.size());
}

void BinaryWriter::Raw(const void* data, std::size_t n) {
  bytes_.append(static_cast<const char*>(data), n);
}

BinaryReader::BinaryReader(std::string_view bytes, std::string context)
    : bytes_(bytes), context_(std::move(context)) {}

uint8_t BinaryReader::U8() {
  uint8_t v;
  Raw(&v, sizeof v);
  return v;
}
uint32_t BinaryReader::U32() {
  uint32_t v;
  Raw(&v, sizeof v);
  return v;
}
uint64_t BinaryReader::U64() {
  uint64_t v;
  Raw(&v, sizeof v);
  return v;
}
int64_t BinaryReader::I64() {
  int64_t v;
  Raw(&v, sizeof v);
  return v;
}
float BinaryReader::F32() {
  float v;
  Raw(&v, sizeof v);
  return v;
}
double BinaryReader::F64() {
  double v;
  Raw(&v, sizeof v);
  return v;
}
void BinaryReader::Floats(float* out, std::size_t n) { Raw(out, n * sizeof(float)); }
void BinaryReader::Doubles(double* out, std::size_t n) { Raw(out, n * sizeof(double)); }

std::string BinaryReader::String(std::size_t max_length) {
  const uint32_t n = U32();
  if (n > max_length) {
    Fail("string of " + std::to_string(n) + " bytes, at most " + std::to_string(max_length) +
         " expected");
  }
  std::string s(n, '\0');
  Raw(s.data(), n);
  return s;
}

void BinaryReader::ExpectEnd() {
  if (remaining() != 0) {
    Fail(std::to_string(remaining()) + " unexpected bytes at the end of the payload");
  }
}

void BinaryReader::Fail(const std::string& what) const {
  throw std::runtime_error(context_ + ": " + what);
}

void BinaryReader::Raw(void* out, std::size_t n) {
  if (n > remaining()) {
    Fail("payload ends early (needed " + std::to_string(n) + " bytes at offset " +
         std::to_string(position_) + ", " + std::to_string(remaining()) + " left)");
  }
  std::memcpy(out, bytes_.data() + position_, n);
  position_ += n;
}

std::string FileContext(std::string_view kind, const std::string& path) {
  return std::string(kind) + " '" + path + "'";
}

void WriteEnvelopedFile(const std::string& path, std::string_view magic, uint32_t format_version,
                        std::string_view payload) {
  if (magic.size() != 8) {
    throw std::invalid_argument("WriteEnvelopedFile: magic must be 8 bytes");
  }
  BinaryWriter header;
  header.U32(format_version);
  header.U64(payload.size());
  header.U32(Crc32(payload));

  // unique per thread so that concurrent writers of the same path never share a temporary
  const std::string temp = path + ".tmp" + std::to_string(::getpid()) + "-" +
                           std::to_string(std::hash<std::thread::id>{}(std::this_thread::get_id()));
  auto fail = [&](const std::string& what) {
    std::remove(temp.c_str());
    throw std::runtime_error("cannot write '" + path + "': " + what);
  };
  std::FILE* f = std::fopen(temp.c_str(), "wb");
  if (f == nullptr) {
    fail(std::string("cannot create temporary file: ") + std::strerror(errno));
  }
  const bool written =
      std::fwrite(magic.data(), 1, 8, f) == 8 &&
      std::fwrite(header.bytes().data(), 1, header.bytes().size(), f) == header.bytes().size() &&
      std::fwrite(payload.data(), 1, payload.size(), f) == payload.size() && std::fflush(f) == 0 &&
      ::fsync(::fileno(f)) == 0;
  const int saved_errno = errno;
  if (std::fclose(f) != 0 || !written) {
    fail(std::string("write failed: ") + std::strerror(written ? errno : saved_errno));
  }
  std::error_code ec;
  std::filesystem::rename(temp, path, ec);
  if (ec) {
    fail("rename failed: " + ec.message());
  }
}

std::string ReadEnvelopedFile(const std::string& path, std::string_view magic,
                              uint32_t supported_version, std::string_view kind) {
  uint32_t version = 0;
  return ReadEnvelopedFile(path, magic, supported_version, supported_version, kind, &version);
}

std::string ReadEnvelopedFile(const std::string& path, std::string_view magic,
                              uint32_t oldest_version, uint32_t newest_version,
                              std::string_view kind, uint32_t* file_version) {
  const std::string context = FileContext(kind, path);
  auto fail = [&](const std::string& what) { throw std::runtime_error(context + ": " + what); };
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    fail("not found (no such regular file)");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    fail(std::string("cannot open: ") + std::strerror(errno));
  }
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) {
    fail("read error");
  }
  if (bytes.size() < kEnvelopeHeaderSize) {
    fail("truncated (expected at least " + std::to_string(kEnvelopeHeaderSize) + " bytes, got " +
         std::to_string(bytes.size()) + ")");
  }
  if (std::string_view(bytes).substr(0, 8) != magic) {
    fail("bad magic (expected '" + Printable(magic) + "', found '" +
         Printable(std::string_view(bytes).substr(0, 8)) + "'): not a " + std::string(kind));
  }
  BinaryReader header(std::string_view(bytes).substr(8, kEnvelopeHeaderSize - 8), context);
  const uint32_t version = header.U32();
  const uint64_t payload_size = header.U64();
  const uint32_t stored_crc = header.U32();
  if (version < oldest_version || version > newest_version) {
    const std::string supported =
        oldest_version == newest_version
            ? std::to_string(newest_version)
            : std::to_string(oldest_version) + ".." + std::to_string(newest_version);
    fail("wrong format version (found " + std::to_string(version) + ", supported " + supported +
         ")");
  }
  *file_version = version;
  const uint64_t expected = kEnvelopeHeaderSize + payload_size;
  if (bytes.size() < expected) {
    fail("truncated (expected " + std::to_string(expected) + " bytes, got " +
         std::to_string(bytes.size()) + ")");
  }
  if (bytes.size() > expected) {
    fail("trailing bytes (expected " + std::to_string(expected) + " bytes, got " +
         std::to_string(bytes.size()) + ")");
  }
  std::string payload = bytes.substr(kEnvelopeHeaderSize);
  const uint32_t crc = Crc32(payload);
  if (crc != stored_crc) {
    fail("checksum mismatch (stored " + Hex32(stored_crc) + ", computed " + Hex32(crc) +
         "): the file is corrupt");
  }
  return payload;
}

}  // namespace exo
