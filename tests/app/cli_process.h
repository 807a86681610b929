#pragma once
// Running exobalance-cli and exobalance-lab as a user does (QProcess), for the tests of
// tests/app: the exit code and both output streams, and a scratch folder under the test tree
// (CTest sets EXO_TEST_TMP).

#include <QDir>
#include <QProcess>
#include <QString>
#include <QStringList>

namespace exo::test {

/// What one run of the CLI did: `code` is its exit code, or -2 (did not start), -3 (timed out,
/// killed), -4 (crashed).
struct CliResult {
  int code = -1;
  QString out, err;
};

/// Runs `program` with `args`, stdin at EOF (nothing may wait for input), waits up to
/// `timeout_ms`.
inline CliResult RunProgram(const QString& program, const QStringList& args, int timeout_ms = 120000) {
  QProcess p;
  p.start(program, args);
  if (!p.waitForStarted(10000)) return {-2, {}, "did not start: " + p.errorString()};
  p.closeWriteChannel();
  if (!p.waitForFinished(timeout_ms)) {
    p.kill();
    p.waitForFinished();
    return {-3, {}, "timed out"};
  }
  CliResult r;
  r.code = p.exitStatus() == QProcess::NormalExit ? p.exitCode() : -4;
  r.out = QString::fromUtf8(p.readAllStandardOutput());
  r.err = QString::fromUtf8(p.readAllStandardError());
  return r;
}

/// Runs EXO_CLI (exobalance-cli, the clinic's program) with `args`.
inline CliResult Cli(const QStringList& args, int timeout_ms = 120000) {
  return RunProgram(QStringLiteral(EXO_CLI), args, timeout_ms);
}

#ifdef EXO_LAB
/// Runs EXO_LAB (exobalance-lab, the research commands) with `args`.
inline CliResult Lab(const QStringList& args, int timeout_ms = 120000) {
  return RunProgram(QStringLiteral(EXO_LAB), args, timeout_ms);
}
#endif

/// The exit code and the start of both streams, for a failure message.
inline QString Describe(const CliResult& r) {
  return QString("exit %1\nstdout: %2\nstderr: %3").arg(r.code).arg(r.out.left(3000), r.err.left(3000));
}

/// A QTemporaryDir template `<prefix>-XXXXXX` in the test tree's scratch folder.
inline QString ScratchTemplate(const QString& prefix) {
  const QString base = qEnvironmentVariable("EXO_TEST_TMP", QDir::tempPath());
  QDir().mkpath(base);
  return QDir(base).filePath(prefix + "-XXXXXX");
}

}  // namespace exo::test
