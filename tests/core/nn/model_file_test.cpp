// Tests of core/nn/model_file.h: bit-identical round trip and one clear error per corruption.

#include "core/nn/model_file.h"

#include <QtTest>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>

#include "core/nn/binary_io.h"

namespace exo {
namespace {

constexpr uint32_t kSpec = 5;

PolicyModel MakeModel(bool with_value) {
  std::mt19937_64 rng(9);
  GaussianPolicy::Options options;
  options.hidden = {16, 16};
  options.output_gain = 1.0f;
  GaussianPolicy policy(7, 3, options, rng);
  RunningNormalizer normalizer(7, 5.0f);
  normalizer.Update(Eigen::MatrixXf::Random(7, 33) * 4.0f);
  std::optional<ValueNetwork> value;
  if (with_value) {
    value.emplace(7, ValueNetwork::Options{{8}, Activation::kRelu}, rng);
  }
  return PolicyModel(kSpec, std::move(policy), std::move(normalizer), std::move(value));
}

std::string ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void WriteBytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

}  // namespace

class ModelFileTest : public QObject {
  Q_OBJECT

 private slots:
  void init() { QVERIFY(dir_.isValid()); }

  void roundTripIsBitIdentical_data() {
    QTest::addColumn<bool>("with_value");
    QTest::newRow("policy + normalizer") << false;
    QTest::newRow("with value network") << true;
  }
  void roundTripIsBitIdentical() {
    QFETCH(bool, with_value);
    const PolicyModel model = MakeModel(with_value);
    const std::string path = Path("model.exopolicy");
    model.Save(path);
    const PolicyModel loaded = PolicyModel::Load(path, {kSpec, 7, 3});
    QCOMPARE(loaded.observation_spec_version(), kSpec);
    QVERIFY(loaded.policy().Parameters() == model.policy().Parameters());
    QVERIFY(loaded.normalizer().mean() == model.normalizer().mean());
    QVERIFY(loaded.normalizer().sum_squared_deviations() ==
            model.normalizer().sum_squared_deviations());
    QCOMPARE(loaded.normalizer().count(), model.normalizer().count());
    QCOMPARE(loaded.normalizer().clip(), 5.0f);
    QCOMPARE(loaded.value().has_value(), with_value);
    if (with_value) {
      QVERIFY(loaded.value()->network().Parameters() == model.value()->network().Parameters());
      QCOMPARE(loaded.value()->network().layer(0).activation, Activation::kRelu);
    }
    PolicyModel::Workspace a = model.MakeWorkspace();
    PolicyModel::Workspace b = loaded.MakeWorkspace();
    std::mt19937_64 rng(1);
    std::normal_distribution<float> normal(0.0f, 3.0f);
    for (int trial = 0; trial < 20; ++trial) {
      float obs[7];
      for (float& o : obs) {
        o = normal(rng);
      }
      const Eigen::VectorXf& x = model.Act(obs, a);
      const Eigen::VectorXf& y = loaded.Act(obs, b);
      QVERIFY(std::memcmp(x.data(), y.data(), 3 * sizeof(float)) == 0);
    }
    // the save went through a temporary file that is gone now
    for (const auto& entry : std::filesystem::directory_iterator(dir_.path().toStdString())) {
      QVERIFY2(entry.path().string().find(".tmp") == std::string::npos,
               entry.path().string().c_str());
    }
  }

  void corruptFileGivesClearError_data() {
    QTest::addColumn<QString>("corruption");
    QTest::addColumn<QString>("expected");
    QTest::newRow("missing") << "missing"
                             << "not found";
    QTest::newRow("truncated payload") << "truncate_half"
                                       << "truncated (expected ";
    QTest::newRow("truncated header") << "truncate_10"
                                      << "truncated (expected at least 24 bytes, got 10)";
    QTest::newRow("bad magic") << "magic"
                               << "bad magic";
    QTest::newRow("wrong version") << "version"
                                   << "wrong format version (found 99, supported 1)";
    QTest::newRow("checksum") << "flip_payload"
                              << "checksum mismatch";
    QTest::newRow("trailing bytes") << "append"
                                    << "trailing bytes";
    QTest::newRow("spec mismatch") << "spec"
                                   << "observation-spec mismatch (file 5, code 6)";
    QTest::newRow("spec older than the appended range") << "spec_before_prefix"
                                                        << "observation-spec mismatch (file 5, code 7)";
    QTest::newRow("newer spec, no extra observations") << "spec_same_size"
                                                       << "observation-spec mismatch (file 5, code 6)";
    QTest::newRow("observation size") << "obs_size"
                                      << "shape mismatch: observation size is 7, expected 8";
    QTest::newRow("action size") << "act_size"
                                 << "shape mismatch: action size is 3, expected 2";
  }
  void corruptFileGivesClearError() {
    QFETCH(QString, corruption);
    QFETCH(QString, expected);
    const std::string path = Path("corrupt.exopolicy");
    MakeModel(true).Save(path);
    std::string bytes = ReadBytes(path);
    const std::size_t full_size = bytes.size();
    PolicyModel::Expectations expectations{kSpec, 7, 3};
    const std::string c = corruption.toStdString();
    if (c == "missing") {
      std::filesystem::remove(path);
    } else if (c == "truncate_half") {
      bytes.resize(bytes.size() / 2);
    } else if (c == "truncate_10") {
      bytes.resize(10);
    } else if (c == "magic") {
      bytes[0] = 'X';
    } else if (c == "version") {
      const uint32_t v = 99;
      std::memcpy(bytes.data() + 8, &v, sizeof v);
    } else if (c == "flip_payload") {
      bytes[kEnvelopeHeaderSize + (bytes.size() - kEnvelopeHeaderSize) / 2] ^= 0x10;
    } else if (c == "append") {
      bytes += "x";
    } else if (c == "spec") {
      expectations.observation_spec_version = 6;
    } else if (c == "spec_before_prefix") {
      expectations = {7, 9, 3, 6};
    } else if (c == "spec_same_size") {
      expectations = {6, 7, 3, 5};
    } else if (c == "obs_size") {
      expectations.observation_size = 8;
    } else if (c == "act_size") {
      expectations.action_size = 2;
    }
    const bool byte_corruption = c == "truncate_half" || c == "truncate_10" || c == "magic" ||
                                 c == "version" || c == "flip_payload" || c == "append";
    if (byte_corruption) {
      QVERIFY(bytes.size() != full_size || bytes != ReadBytes(path));
      WriteBytes(path, bytes);
    }
    try {
      PolicyModel::Load(path, expectations);
      QFAIL("Load accepted a bad file");
    } catch (const std::runtime_error& e) {
      const QString message = QString::fromStdString(e.what());
      QVERIFY2(message.contains(expected), qPrintable(message));
      QVERIFY2(message.contains(QString::fromStdString(path)), qPrintable(message));
      QVERIFY2(message.startsWith("policy model file"), qPrintable(message));
    }
  }

  void olderAppendedSpecIsWidenedAndActsAsBefore_data() { roundTripIsBitIdentical_data(); }
  void olderAppendedSpecIsWidenedAndActsAsBefore() {
    QFETCH(bool, with_value);
    const PolicyModel model = MakeModel(with_value);
    const std::string path = Path("old_spec.exopolicy");
    model.Save(path);
    const PolicyModel wide = PolicyModel::Load(path, {kSpec + 1, 9, 3, kSpec});
    QCOMPARE(wide.observation_spec_version(), kSpec + 1);
    QCOMPARE(wide.ObservationSize(), 9);
    QCOMPARE(wide.normalizer().size(), 9);
    QCOMPARE(wide.value().has_value(), with_value);
    if (with_value) QCOMPARE(wide.value()->ObservationSize(), 9);
    PolicyModel::Workspace a = model.MakeWorkspace();
    PolicyModel::Workspace b = wide.MakeWorkspace();
    std::mt19937_64 rng(2);
    std::normal_distribution<float> normal(0.0f, 3.0f);
    for (int trial = 0; trial < 20; ++trial) {
      float obs[9];
      for (float& o : obs) o = normal(rng);  // the two appended values are anything
      const Eigen::VectorXf& x = model.Act(obs, a);
      const Eigen::VectorXf& y = wide.Act(obs, b);
      QVERIFY(x.isApprox(y, 1e-6f));
      if (with_value) {
        Eigen::VectorXf narrow_in(7), wide_in(9);
        model.normalizer().Normalize(obs, narrow_in.data());
        wide.normalizer().Normalize(obs, wide_in.data());
        ValueNetwork narrow_value = *model.value(), wide_value = *wide.value();
        QVERIFY(wide_value.Predict(wide_in).isApprox(narrow_value.Predict(narrow_in), 1e-6f));
      }
    }
  }

  void failedSaveLeavesNoFile() {
    const std::string path = Path("no_such_dir/model.exopolicy");
    QVERIFY_THROWS_EXCEPTION(std::runtime_error, MakeModel(false).Save(path));
    QVERIFY(!std::filesystem::exists(path));
    // a second save replaces the first in one piece
    const std::string good = Path("model.exopolicy");
    MakeModel(false).Save(good);
    MakeModel(true).Save(good);
    QVERIFY(PolicyModel::Load(good, {kSpec, 7, 3}).value().has_value());
  }

  void crc32MatchesReferenceValue() {
    // the standard check value of CRC-32/ISO-HDLC
    QCOMPARE(Crc32("123456789"), 0xCBF43926u);
  }

 private:
  std::string Path(const std::string& name) const {
    return (std::filesystem::path(dir_.path().toStdString()) / name).string();
  }
  QTemporaryDir dir_;
};

}  // namespace exo

QTEST_APPLESS_MAIN(exo::ModelFileTest)
#include "model_file_test.moc"
