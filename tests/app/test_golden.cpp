// Golden outputs: what `synergy` prints and writes for the bundled scenarios, the dataset-1
// walks and the default model, compared to the bit with files recorded in tests/data/golden/.
// A refactoring must leave them as they are; a change of behaviour regenerates them in a
// commit that says why (tests/data/golden/README.md says how).
//
// Each case runs the CLI as a user would and records one JSON object: the command's --json
// output without its wall-clock fields and paths, and the SHA-256 of every file it wrote. Numbers are
// compared exactly (nlohmann::json prints doubles so that they read back to the same bits).
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QTemporaryDir>
#include <QtTest>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "test_support.h"
#include "util/sha256.h"

namespace {

namespace fs = std::filesystem;

const QString kGoldenDir = QStringLiteral(SYNERGY_TEST_DATA_DIR "/golden");

struct Case {
  QString name;     // golden file: tests/data/golden/<name>.json
  QStringList args; // after the subcommand's own --json; "{out}" is replaced by a temporary dir
  bool shared_data = false;
  // Fields left out: the wall clock, and paths that depend on the checkout or the run.
  QStringList drop = {"wall_seconds", "model"};
};

QString scenario(const char* name) { return QStringLiteral(SYNERGY_RESOURCES_DIR "/scenarios/") + name + ".json"; }

// The Bandai clips whose name starts with `prefix` and contains `part`, sorted.
QStringList bandai(const std::string& prefix, const QString& part = "") {
  QStringList out;
  for (const std::string& f : synergy::test::bandai_clips(prefix))
    if (QString::fromStdString(fs::path(f).filename().string()).contains(part)) out << QString::fromStdString(f);
  return out;
}

std::string file_sha256(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return synergy::sha256_hex(s.str());
}

// Removes `keys` from the object and every object below it.
QJsonValue without(const QJsonValue& v, const QStringList& keys) {
  if (v.isObject()) {
    QJsonObject o = v.toObject();
    for (const QString& k : keys) o.remove(k);
    for (auto it = o.begin(); it != o.end(); ++it) *it = without(*it, keys);
    return o;
  }
  if (v.isArray()) {
    QJsonArray a = v.toArray();
    for (auto it = a.begin(); it != a.end(); ++it) *it = without(*it, keys);
    return a;
  }
  return v;
}

// The first place where two JSON values differ, as "path: golden X, now Y"; empty if equal.
QString first_difference(const QJsonValue& want, const QJsonValue& got, const QString& path) {
  if (want.type() != got.type() || (!want.isObject() && !want.isArray() && want != got)) {
    auto show = [](const QJsonValue& v) {
      if (v.isDouble()) return QString::number(v.toDouble(), 'g', 17);
      if (v.isObject()) return QString("{...}");
      if (v.isArray()) return QString("[...]");
      return QString::fromUtf8(QJsonDocument(QJsonArray{v}).toJson(QJsonDocument::Compact)).mid(1).chopped(1);
    };
    return path + ": golden " + show(want) + ", now " + show(got);
  }
  if (want.isObject()) {
    const QJsonObject a = want.toObject(), b = got.toObject();
    for (const QString& k : a.keys()) {
      if (!b.contains(k)) return path + "/" + k + ": in the golden output, missing now";
      const QString d = first_difference(a[k], b[k], path + "/" + k);
      if (!d.isEmpty()) return d;
    }
    for (const QString& k : b.keys())
      if (!a.contains(k)) return path + "/" + k + ": new, not in the golden output";
  }
  if (want.isArray()) {
    const QJsonArray a = want.toArray(), b = got.toArray();
    if (a.size() != b.size())
      return path + QString(": %1 entries in the golden output, %2 now").arg(a.size()).arg(b.size());
    for (qsizetype i = 0; i < a.size(); ++i) {
      const QString d = first_difference(a[i], b[i], path + QString("[%1]").arg(i));
      if (!d.isEmpty()) return d;
    }
  }
  return {};
}

}  // namespace

class TestGolden : public QObject {
  Q_OBJECT

  // Runs `synergy ARGS` (with {out} a fresh directory) and returns the recorded object.
  QJsonObject record(const Case& c) {
    QTemporaryDir out;
    if (!out.isValid()) {
      QTest::qFail("cannot make a temporary directory", __FILE__, __LINE__);
      return {};
    }
    QStringList args;
    for (const QString& a : c.args) args << QString(a).replace("{out}", out.path());
    QProcess p;
    p.start(QStringLiteral(SYNERGY_CLI), args);
    if (!p.waitForFinished(600000)) {
      p.kill();
      QTest::qFail(qPrintable("synergy " + args.join(' ') + ": no answer within 600 s"), __FILE__, __LINE__);
      return {};
    }
    const QString err = QString::fromUtf8(p.readAllStandardError());
    if (p.exitStatus() != QProcess::NormalExit || p.exitCode() != 0) {
      QTest::qFail(qPrintable("synergy " + args.join(' ') + " failed: " + err), __FILE__, __LINE__);
      return {};
    }
    QJsonParseError perr;
    const QJsonDocument doc = QJsonDocument::fromJson(p.readAllStandardOutput(), &perr);
    if (!doc.isObject()) {
      QTest::qFail(qPrintable("synergy " + args.join(' ') + ": stdout is not one JSON object: " + perr.errorString()),
                   __FILE__, __LINE__);
      return {};
    }
    QJsonObject files;
    for (const auto& e : fs::recursive_directory_iterator(out.path().toStdString()))
      if (e.is_regular_file())
        files[QString::fromStdString(fs::relative(e.path(), out.path().toStdString()).string())] =
            QString::fromStdString(file_sha256(e.path()));
    QJsonObject r;
    r["stdout"] = without(doc.object(), c.drop);
    if (!files.isEmpty()) r["files_sha256"] = files;
    return r;
  }

  void check(const Case& c) {
    if (c.shared_data) SYNERGY_REQUIRE_SHARED_DATA();
    const QJsonObject now = record(c);
    if (QTest::currentTestFailed()) return;
    const QString path = kGoldenDir + "/" + c.name + ".json";
    const QByteArray text = QJsonDocument(now).toJson(QJsonDocument::Indented);
    if (qEnvironmentVariableIsSet("SYNERGY_GOLDEN_UPDATE")) {
      QFile f(path);
      QVERIFY2(f.open(QIODevice::WriteOnly | QIODevice::Truncate), qPrintable("cannot write " + path));
      QCOMPARE(f.write(text), text.size());
      qInfo("%s written", qPrintable(path));
      return;
    }
    QFile f(path);
    QVERIFY2(f.open(QIODevice::ReadOnly),
             qPrintable(path + " missing: record it with SYNERGY_GOLDEN_UPDATE=1 (tests/data/golden/README.md)"));
    const QJsonObject want = QJsonDocument::fromJson(f.readAll()).object();
    const QString diff = first_difference(want, now, c.name);
    if (!diff.isEmpty()) {
      // Keep what the program gives now beside the test binary, for a person to compare.
      const QString actual = QCoreApplication::applicationDirPath() + "/golden-actual-" + c.name + ".json";
      QFile a(actual);
      if (a.open(QIODevice::WriteOnly | QIODevice::Truncate)) a.write(text);
      QFAIL(qPrintable("differs from the golden output: " + diff + " (now: " + actual + ")"));
    }
  }

 private Q_SLOTS:
  void simulate_data() {
    QTest::addColumn<QStringList>("args");
    for (const char* s : {"meeting-emotions", "crossing-groups", "follow-the-leader", "lockstep-crowd", "plaza",
                          "circle-swap"})
      QTest::newRow(s) << QStringList{"simulate", scenario(s), "--json", "--threads", "2", "--out", "{out}"};
    // Denser than the bundled files, and every avatar sensing at every step.
    QTest::newRow("circle-swap-200") << QStringList{"simulate", scenario("circle-swap"), "--json", "--avatars", "200",
                                                    "--duration", "20", "--threads", "2", "--out", "{out}"};
    QTest::newRow("plaza-300-every-step")
        << QStringList{"simulate", scenario("plaza"), "--json", "--avatars", "300", "--duration", "10",
                       "--sensing-hz", "0", "--threads", "2", "--out", "{out}"};
  }
  void simulate() {
    QFETCH(QStringList, args);
    check({QString("simulate-") + QTest::currentDataTag(), args});
  }

  void evaluateDataset1() {
    SYNERGY_REQUIRE_SHARED_DATA();
    check({"evaluate-dataset-1", QStringList{"evaluate", "--json"} + bandai("dataset-1_walk_"), true});
  }

  // The default model as resources/models/README.md makes it.
  void learnDefault() {
    SYNERGY_REQUIRE_SHARED_DATA();
    check({"learn-default",
           QStringList{"learn", "--balance-styles", "--json", "-o", "{out}/default.synergy.json"} +
               bandai("dataset-1_walk_") + bandai("dataset-2_walk-turn-", "_normal_"),
           true,
           {"seconds", "output"}});
  }
};

QTEST_GUILESS_MAIN(TestGolden)
#include "test_golden.moc"
