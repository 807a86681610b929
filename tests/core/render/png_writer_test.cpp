// PNG writer: the file is a valid PNG whose decoded pixels equal the input (decoded here with
// zlib, independently of the writer's chunk code).
#include "core/render/png_writer.h"

#include <zlib.h>

#include <QTemporaryDir>
#include <QtTest>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

uint32_t ReadU32(const std::vector<uint8_t>& b, std::size_t at) {
  return (uint32_t{b[at]} << 24) | (uint32_t{b[at + 1]} << 16) | (uint32_t{b[at + 2]} << 8) |
         uint32_t{b[at + 3]};
}

struct DecodedPng {
  uint32_t width = 0, height = 0;
  int bit_depth = 0, colour_type = 0, interlace = 0;
  std::vector<uint8_t> rgb;
  std::vector<std::string> chunks;
};

// minimal decoder for what the writer produces: checks signature and every chunk CRC, inflates
// the IDAT stream and undoes filter type 0 (fails the test on anything else)
DecodedPng Decode(const std::vector<uint8_t>& file) {
  DecodedPng png;
  const uint8_t signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (file.size() < 8 || !std::equal(signature, signature + 8, file.begin())) {
    throw std::runtime_error("bad signature");
  }
  std::vector<uint8_t> idat;
  std::size_t at = 8;
  while (at + 12 <= file.size()) {
    const uint32_t length = ReadU32(file, at);
    const std::string type(file.begin() + at + 4, file.begin() + at + 8);
    if (at + 12 + length > file.size()) {
      throw std::runtime_error("truncated chunk " + type);
    }
    const uLong crc = crc32(crc32(0L, Z_NULL, 0), file.data() + at + 4, 4 + length);
    if (crc != ReadU32(file, at + 8 + length)) {
      throw std::runtime_error("bad CRC in " + type);
    }
    const uint8_t* data = file.data() + at + 8;
    png.chunks.push_back(type);
    if (type == "IHDR") {
      png.width = ReadU32(file, at + 8);
      png.height = ReadU32(file, at + 12);
      png.bit_depth = data[8];
      png.colour_type = data[9];
      png.interlace = data[12];
    } else if (type == "IDAT") {
      idat.insert(idat.end(), data, data + length);
    }
    at += 12 + length;
  }
  if (at != file.size()) {
    throw std::runtime_error("trailing bytes");
  }
  const std::size_t row = png.width * 3;
  std::vector<uint8_t> raw((row + 1) * png.height);
  uLongf raw_size = raw.size();
  if (uncompress(raw.data(), &raw_size, idat.data(), idat.size()) != Z_OK ||
      raw_size != raw.size()) {
    throw std::runtime_error("IDAT does not inflate to the image size");
  }
  for (uint32_t y = 0; y < png.height; ++y) {
    if (raw[y * (row + 1)] != 0) {
      throw std::runtime_error("unexpected filter type");
    }
    png.rgb.insert(png.rgb.end(), raw.begin() + y * (row + 1) + 1,
                   raw.begin() + (y + 1) * (row + 1));
  }
  return png;
}

std::vector<uint8_t> ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace

class PngWriterTest : public QObject {
  Q_OBJECT

 private slots:
  void roundTrip_data() {
    QTest::addColumn<int>("width");
    QTest::addColumn<int>("height");
    QTest::newRow("1x1") << 1 << 1;
    QTest::newRow("3x2 odd row length") << 3 << 2;
    QTest::newRow("1x17 column") << 1 << 17;
    QTest::newRow("640x480") << 640 << 480;
  }
  void roundTrip() {
    QFETCH(int, width);
    QFETCH(int, height);
    std::mt19937 rng(7);
    std::vector<uint8_t> rgb(static_cast<std::size_t>(width) * height * 3);
    for (auto& v : rgb) {
      v = static_cast<uint8_t>(rng());
    }
    QTemporaryDir dir;
    QVERIFY(dir.isValid());
    const std::string path = dir.filePath("image.png").toStdString();
    exo::WritePng(path, rgb, width, height);

    const DecodedPng png = Decode(ReadFile(path));
    QCOMPARE(png.width, static_cast<uint32_t>(width));
    QCOMPARE(png.height, static_cast<uint32_t>(height));
    QCOMPARE(png.bit_depth, 8);
    QCOMPARE(png.colour_type, 2);
    QCOMPARE(png.interlace, 0);
    QCOMPARE(png.chunks.front(), std::string("IHDR"));
    QCOMPARE(png.chunks.back(), std::string("IEND"));
    QVERIFY(png.rgb == rgb);
  }

  void encodeMatchesFile() {
    const std::vector<uint8_t> rgb = {255, 0, 0, 0, 255, 0, 0, 0, 255, 10, 20, 30};
    QTemporaryDir dir;
    const std::string path = dir.filePath("2x2.png").toStdString();
    exo::WritePng(path, rgb, 2, 2);
    QVERIFY(ReadFile(path) == exo::EncodePng(rgb, 2, 2));
    QVERIFY(Decode(exo::EncodePng(rgb, 2, 2)).rgb == rgb);
  }

  void wrongSizeThrows_data() {
    QTest::addColumn<int>("width");
    QTest::addColumn<int>("height");
    QTest::addColumn<int>("bytes");
    QTest::newRow("too few bytes") << 2 << 2 << 11;
    QTest::newRow("too many bytes") << 2 << 2 << 13;
    QTest::newRow("zero width") << 0 << 2 << 0;
    QTest::newRow("negative height") << 2 << -1 << 0;
  }
  void wrongSizeThrows() {
    QFETCH(int, width);
    QFETCH(int, height);
    QFETCH(int, bytes);
    const std::vector<uint8_t> rgb(bytes, 0);
    QVERIFY_THROWS_EXCEPTION(std::invalid_argument, exo::EncodePng(rgb, width, height));
    try {
      exo::WritePng("/tmp/exo-never-written.png", rgb, width, height);
      QFAIL("WritePng accepted a wrong size");
    } catch (const std::runtime_error& e) {
      QVERIFY(std::string(e.what()).find("/tmp/exo-never-written.png") != std::string::npos);
    }
  }

  void unwritablePathThrowsNamingIt() {
    const std::vector<uint8_t> rgb(3, 0);
    const std::string path = "/nonexistent-dir-for-exo-test/out.png";
    try {
      exo::WritePng(path, rgb, 1, 1);
      QFAIL("WritePng did not throw");
    } catch (const std::runtime_error& e) {
      QVERIFY2(std::string(e.what()).find(path) != std::string::npos, e.what());
    }
  }
};

QTEST_GUILESS_MAIN(PngWriterTest)
#include "png_writer_test.moc"
