// The synergy command line, run as a user would: exit codes, stdout, stderr, JSON.
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QElapsedTimer>
#include <QProcess>
#include <QRegularExpression>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QtTest>
#include <csignal>
#include <signal.h>
#include <sys/resource.h>

#include <sys/stat.h>

#include <filesystem>

#include "mocap/bvh.h"
#include "model/model.h"
#include "test_support.h"

namespace {

struct Run {
  int code = -1;
  QString out, err;
};

Run run_synergy(const QStringList& args) {
  QProcess p;
  p.start(QStringLiteral(SYNERGY_CLI), args);
  Run r;
  if (!p.waitForFinished(120000)) {
    p.kill();
    return r;
  }
  r.code = p.exitStatus() == QProcess::NormalExit ? p.exitCode() : -1;
  r.out = QString::fromUtf8(p.readAllStandardOutput());
  r.err = QString::fromUtf8(p.readAllStandardError());
  return r;
}

QString bad(const char* name) {
  return QString::fromStdString(synergy::test::test_data_dir() + "/bad/") + name;
}
QString good() {
  return QString::fromStdString(synergy::test::test_data_dir() + "/good/small_crlf_tabs.bvh");
}

}  // namespace

class TestCli : public QObject {
  Q_OBJECT
 private Q_SLOTS:
  void versionAndHelp() {
    Run v = run_synergy({"--version"});
    QCOMPARE(v.code, 0);
    QVERIFY(v.out.startsWith("synergy " SYNERGY_VERSION_FOR_TEST));
    Run h = run_synergy({"--help"});
    QCOMPARE(h.code, 0);
    QVERIFY(h.out.contains("info"));
    QVERIFY(h.out.contains("bench"));
    Run ih = run_synergy({"info", "--help"});
    QCOMPARE(ih.code, 0);
    QVERIFY(ih.out.contains("--json"));
    QVERIFY(ih.out.contains("--left-foot"));
  }

  void usageErrors() {
    Run u = run_synergy({"info", "--frobnicate", good()});
    QCOMPARE(u.code, 2);
    QVERIFY2(u.err.contains("unknown option --frobnicate"), qPrintable(u.err));
    Run n = run_synergy({"info"});
    QCOMPARE(n.code, 2);
    QVERIFY(n.err.contains("no input file"));
    Run c = run_synergy({"dance"});
    QCOMPARE(c.code, 2);
    QVERIFY(c.err.contains("unknown command 'dance'"));
    // compare takes synergy learn's fitting options (one table) but --sources: it fits 1..K.
    Run balance = run_synergy({"compare", "--balance-styles"});
    QCOMPARE(balance.code, 2);
    QVERIFY2(balance.err.contains("no input file"), qPrintable(balance.err));
    Run sources = run_synergy({"compare", "--sources", "3", good()});
    QCOMPARE(sources.code, 2);
    QVERIFY2(sources.err.contains("unknown option --sources"), qPrintable(sources.err));
  }

  // Every malformed BVH of tests/data/bad/, a directory and a named pipe: exit 1 and the reader's
  // own message (file, line, reason) on stderr, word for word; the pipe is refused at once by
  // every loader, not waited on.
  void everyBadCaptureGivesTheReadersMessage() {
    QTemporaryDir dir;
    const QString fifo = dir.filePath("pipe.bvh");
    QCOMPARE(::mkfifo(fifo.toLocal8Bit().constData(), 0600), 0);
    QStringList files = {fifo, dir.path()};
    for (const auto& e : std::filesystem::directory_iterator(synergy::test::test_data_dir() + "/bad"))
      if (e.path().extension() == ".bvh") files << QString::fromStdString(e.path().string());
    QVERIFY(files.size() >= 29);
    for (const QString& f : files) {
      QString expected;
      try {
        synergy::read_bvh(f.toStdString());
      } catch (const std::exception& e) {
        expected = QString::fromStdString(e.what());
      }
      QVERIFY2(expected.startsWith(f + ":"), qPrintable(f + " gave " + expected));
      Run r = run_synergy({"info", f});
      QCOMPARE(r.code, 1);
      QCOMPARE(r.err.trimmed(), expected);
    }
    const QString clip = good();
    Run sim = run_synergy({"simulate", fifo});
    QCOMPARE(sim.code, 1);
    QVERIFY2(sim.err.trimmed().endsWith(fifo + ": is not a regular file"), qPrintable(sim.err));
    Run ev = run_synergy({"evaluate", "--model", fifo, clip});
    QCOMPARE(ev.code, 1);
    QVERIFY2(ev.err.trimmed().endsWith(fifo + ": is not a regular file"), qPrintable(ev.err));
  }

  void badFileIsReportedAndOthersStillAre() {
    Run r = run_synergy({"info", bad("short_row.bvh"), good()});
    QCOMPARE(r.code, 1);
    const QStringList lines = r.err.trimmed().split('\n');
    QCOMPARE(lines.size(), 1);
    QVERIFY2(lines[0].startsWith(bad("short_row.bvh") + ":25: frame 2 has 11 values, expected 12"),
             qPrintable(lines[0]));
    QVERIFY(r.out.contains("small_crlf_tabs.bvh"));
    QVERIFY(r.out.contains("frames     2"));

    Run j = run_synergy({"info", "--json", bad("nan_value.bvh"), good()});
    QCOMPARE(j.code, 1);
    const QJsonObject o = QJsonDocument::fromJson(j.out.toUtf8()).object();
    QCOMPARE(o["files"].toArray().size(), 1);
    QCOMPARE(o["errors"].toArray().size(), 1);
    const QJsonObject e = o["errors"].toArray()[0].toObject();
    QCOMPARE(e["path"].toString(), bad("nan_value.bvh"));
    QVERIFY(e["message"].toString().contains("'nan' is not a finite number"));
    // The small file (2 frames, no feet) is reported, with the reason it has no cycles.
    const QJsonObject f = o["files"].toArray()[0].toObject();
    QCOMPARE(f["frames"].toInt(), 2);
    QCOMPARE(f["cycles"].toInt(), 0);
    QVERIFY(f["analysis_error"].toString().contains("2 frames; at least 3 are needed"));
  }

  void infoJsonOnTheBandaiClips() {
    SYNERGY_REQUIRE_SHARED_DATA();
    QStringList args = {"info", "--json"};
    for (const auto& p : synergy::test::bandai_clips()) args << QString::fromStdString(p);
    Run r = run_synergy(args);
    QCOMPARE(r.code, 0);
    const QJsonObject o = QJsonDocument::fromJson(r.out.toUtf8()).object();
    QCOMPARE(o["errors"].toArray().size(), 0);
    const QJsonArray files = o["files"].toArray();
    QCOMPARE(files.size(), args.size() - 2);  // every clip read, none refused
    int walks = 0;
    for (const auto& v : files) {
      const QJsonObject f = v.toObject();
      QCOMPARE(f["joints"].toInt(), 22);
      QVERIFY(std::abs(f["fps"].toDouble() - 30) < 0.01);
      QCOMPARE(f["feet"].toObject()["left"].toString(), QString("Foot_L"));
      if (!f["path"].toString().contains("dataset-1_walk_")) continue;
      ++walks;
      QVERIFY2(f["cycles"].toInt() >= 3, qPrintable(f["path"].toString()));
      QVERIFY(f["period_s"].toDouble() > 0.7 && f["period_s"].toDouble() < 1.8);
      QVERIFY(f["contact_fraction"].toObject()["left"].toDouble() > 0.2);
      QVERIFY(std::abs(f["hip_height"].toDouble() - 90) < 5);
    }
    QCOMPARE(walks, 15);
  }

  void infoOnAsfAmc() {
    const QString amc = QString::fromStdString(synergy::test::shared_data_dir() + "/asf-amc/walking.amc");
    if (!QFile::exists(amc)) QSKIP("shared ASF/AMC capture not found beside the project");
    Run r = run_synergy({"info", "--json", "--amc-fps", "120", amc});
    QCOMPARE(r.code, 0);
    const QJsonObject f = QJsonDocument::fromJson(r.out.toUtf8()).object()["files"].toArray()[0].toObject();
    QCOMPARE(f["joints"].toInt(), 34);
    QCOMPARE(f["frames"].toInt(), 1741);
    QCOMPARE(f["fps"].toDouble(), 120.0);
    QCOMPARE(f["feet"].toObject()["left"].toString(), QString("LeftAnkleJoint"));
    QVERIFY(f["cycles"].toInt() >= 8);
    QVERIFY(f["period_s"].toDouble() > 0.9 && f["period_s"].toDouble() < 1.3);
    QVERIFY(std::abs(f["hip_height"].toDouble() - 0.9) < 0.1);  // this file is in metres
    // A skeleton alone is refused with the reason.
    const QString asf = QString(amc).replace(".amc", ".asf");
    Run s = run_synergy({"info", asf});
    QCOMPARE(s.code, 1);
    QVERIFY(s.err.contains("give the .amc file"));
  }

  void learnCompareAndExport() {
    SYNERGY_REQUIRE_SHARED_DATA();
    // A fresh directory per run: several checkouts may run this test at once.
    QTemporaryDir temp;
    QVERIFY(temp.isValid());
    const QString dir = temp.path();
    const QString model = dir + "/m.synergy.json";
    QStringList clips;
    for (const char* s : {"normal", "sad", "happy", "angry"})
      clips << QString::fromStdString(synergy::test::bandai_dir()) + "/dataset-1_walk_" + s + "_001.bvh";
    Run l = run_synergy(QStringList{"learn", "--json", "--sources", "2", "--restarts", "2", "-o", model} + clips);
    QCOMPARE(l.code, 0);
    const QJsonObject o = QJsonDocument::fromJson(l.out.toUtf8()).object();
    QCOMPARE(o["sources"].toInt(), 2);
    QCOMPARE(o["styles"].toArray().size(), 4);
    QVERIFY(o["vaf"].toDouble() > 0.85);
    QVERIFY(o["seconds"].toDouble() > 0);
    QVERIFY(l.err.contains("learning: 100 %"));
    QVERIFY(QFile::exists(model));

    Run c = run_synergy(QStringList{"compare", "--json", "--max-sources", "2", "--restarts", "1"} + clips);
    QCOMPARE(c.code, 0);
    const QJsonObject t = QJsonDocument::fromJson(c.out.toUtf8()).object();
    for (const char* k : {"anechoic", "pca", "ica", "fourier"}) QCOMPARE(t[k].toArray().size(), 2);
    QVERIFY(t["anechoic"].toArray()[1].toDouble() > t["pca"].toArray()[1].toDouble());

    Run x = run_synergy({"export-csv", model, dir + "/csv"});
    QCOMPARE(x.code, 0);
    for (const char* f : {"sources.csv", "delays.csv", "weights.csv", "means.csv", "styles.csv", "skeleton.csv",
                          "signals.csv", "README.txt"})
      QVERIFY2(QFile::exists(dir + "/csv/" + f), f);
    const auto read = [&](const char* f) {
      QFile file(dir + "/csv/" + f);
      return file.open(QIODevice::ReadOnly) ? QString::fromUtf8(file.readAll()) : QString();
    };
    QCOMPARE(read("weights.csv").count('\n'), 1 + 4 * 64);  // header + styles x signals
    // The motion can be rebuilt from the files: the skeleton (22 Bandai joints), every signal's
    // joint and reference rotation, each style's speed and hip height, and the units named.
    QCOMPARE(read("skeleton.csv").count('\n'), 1 + 22);
    QCOMPARE(read("signals.csv").count('\n'), 1 + 64);
    QVERIFY(read("signals.csv").contains("\"Hips.height\",pelvis_height,\"Hips\""));
    QVERIFY(read("styles.csv").startsWith("style,frequency_hz,vaf,turn_deg_per_cycle,files,speed,hip_height,travel_deg\n"));
    QVERIFY(read("README.txt").contains("Lengths are in centimetres"));
    QVERIFY(read("README.txt").contains("q = q_ref exp(v)"));
  }

  void learnSkipsUnusableClipsAndAddsStylesOnto() {
    SYNERGY_REQUIRE_SHARED_DATA();
    QTemporaryDir temp;
    QVERIFY(temp.isValid());
    const QString dir = temp.path(), bandai = QString::fromStdString(synergy::test::bandai_dir()) + "/";
    const QString one_step = bandai + "dataset-1_walk-back_normal_001.bvh";  // no complete cycle (data README)
    QStringList forward;
    for (const char* s : {"normal", "sad", "happy", "angry"}) forward << bandai + "dataset-1_walk_" + s + "_001.bvh";
    // Learning goes on without the unusable clip, and says which and why.
    const QString model = dir + "/forward.synergy.json";
    Run l = run_synergy(QStringList{"learn", "--json", "--restarts", "1", "--role", "turn-left=angry", "-o", model} +
                        forward + QStringList{one_step});
    QCOMPARE(l.code, 0);
    QVERIFY2(l.err.contains("synergy learn: skipped " + one_step + ": no accepted gait cycle to learn from"), qPrintable(l.err));
    const QJsonObject o = QJsonDocument::fromJson(l.out.toUtf8()).object();
    QCOMPARE(o["styles"].toArray().size(), 4);
    const QJsonArray skipped = o["skipped"].toArray(), clips = o["clips"].toArray();
    QCOMPARE(skipped.size(), 1);
    QCOMPARE(skipped[0].toObject()["file"].toString(), QString("dataset-1_walk-back_normal_001.bvh"));
    QCOMPARE(clips.size(), 5);
    for (int k = 0; k < 4; ++k) {
      const QJsonObject c = clips[k].toObject();
      QVERIFY(c["used"].toBool());
      QVERIFY(c["cycles_accepted"].toInt() > 0 && c["cycles_accepted"].toInt() <= c["cycles_found"].toInt());
    }
    QVERIFY(!clips[4].toObject()["used"].toBool());
    // --role set angry's role; the others keep their names' (straight), in the summary and file.
    for (const auto& st : o["styles"].toArray())
      QCOMPARE(st.toObject()["role"].toString(),
               st.toObject()["name"].toString() == "angry" ? QString("turn-left") : QString("straight"));
    const synergy::Model learnt = synergy::load_model(model.toStdString());
    QCOMPARE(learnt.find_role(synergy::StyleRole::turn_left), learnt.find_style("angry"));
    QCOMPARE(learnt.find_role(synergy::StyleRole::turn_right), -1);
    // With one curved walk only, the showcase still runs: the avatars pivot.
    Run show = run_synergy({"simulate", SYNERGY_RESOURCES_DIR "/scenarios/showcase.json", "--model", model, "--duration", "5", "--json"});
    QCOMPARE(show.code, 0);
    QCOMPARE(QJsonDocument::fromJson(show.out.toUtf8()).object()["avatars"].toInt(), 3);
    Run role = run_synergy(QStringList{"learn", "--role", "sideways=angry", "-o", dir + "/r.json"} + forward);
    QCOMPARE(role.code, 2);
    QVERIFY2(role.err.contains("--role: expected ROLE=STYLE with ROLE straight, turn-left or turn-right, found \"sideways=angry\""),
             qPrintable(role.err));
    Run absent = run_synergy(QStringList{"learn", "--role", "turn-left=moonwalk", "-o", dir + "/r.json"} + forward);
    QCOMPARE(absent.code, 2);
    QVERIFY2(absent.err.contains("no style \"moonwalk\" in the model"), qPrintable(absent.err));
    QVERIFY(!QFileInfo::exists(dir + "/r.json"));
    Run strict = run_synergy(QStringList{"learn", "--strict", "--restarts", "1", "-o", dir + "/x.json", one_step} + forward);
    QCOMPARE(strict.code, 1);
    // The error is the last line (progress lines come before it).
    QCOMPARE(strict.err.trimmed().split('\n').last(), "synergy learn: " + one_step + ": no accepted gait cycle to learn from");
    QVERIFY(!QFile::exists(dir + "/x.json"));

    // Sideways walks onto the forward model's sources and delays.
    auto bytes = [](const QString& path) {
      QFile f(path);
      return f.open(QIODevice::ReadOnly) ? f.readAll() : QByteArray();
    };
    const QByteArray before = bytes(model);
    const QString onto = dir + "/with-sideways.synergy.json";
    const QStringList sideways{bandai + "dataset-1_walk-left_normal_001.bvh", bandai + "dataset-1_walk-right_normal_001.bvh",
                               bandai + "dataset-1_walk-left_happy_001.bvh"};
    Run a = run_synergy(QStringList{"learn", "--onto", model, "--json", "-o", onto} + sideways);
    QCOMPARE(a.code, 0);
    QCOMPARE(bytes(model), before);  // the input model is left as it was
    const QJsonObject j = QJsonDocument::fromJson(a.out.toUtf8()).object();
    QCOMPARE(j["model_styles"].toInt(), 7);
    const QJsonArray styles = j["styles"].toArray();
    QCOMPARE(styles.size(), 3);
    const char* names[] = {"left", "right", "left-happy"};
    for (int k = 0; k < 3; ++k) {
      const QJsonObject st = styles[k].toObject();
      QCOMPARE(st["name"].toString(), QString(names[k]));
      QVERIFY(!st["replaced"].toBool());
      // Measured 0.972, 0.974, 0.943 on 3 sources of these four forward styles (--restarts 1).
      // 0.90 is the synthesis VAF the sideways clips must reach (issue 25's targets): the
      // synthesis cannot do better than the model's fit, so a fit below it would already fail.
      QVERIFY2(st["vaf"].toDouble() >= 0.90, qPrintable(st["name"].toString() + ": " + QString::number(st["vaf"].toDouble())));
      qInfo("%s onto the forward sources: VAF %.4f", names[k], st["vaf"].toDouble());
    }
    const QJsonObject saved = QJsonDocument::fromJson(bytes(onto)).object();
    QCOMPARE(saved["styles"].toArray().size(), 7);
    QCOMPARE(saved["provenance"].toObject()["inputs"].toArray().size(), 7);  // 4 + the 3 new files
    QCOMPARE(saved["sources"], QJsonDocument::fromJson(before).object()["sources"]);

    // A style the model has: an error unless --replace, which says so.
    Run again = run_synergy({"learn", "--onto", onto, "-o", dir + "/y.json", sideways[0]});
    QCOMPARE(again.code, 1);
    QVERIFY2(again.err.contains(onto + ": style \"left\" is already in the model (learned from "
                                       "dataset-1_walk-left_normal_001.bvh): give the new clips another label, or replace "
                                       "it with --replace"),
             qPrintable(again.err));
    QVERIFY(!QFile::exists(dir + "/y.json"));
    Run replace = run_synergy({"learn", "--onto", onto, "--replace", "-o", dir + "/y.json", sideways[0]});
    QCOMPARE(replace.code, 0);
    QVERIFY2(QRegularExpression("left +straight +0\\.9[0-9]{3} .*\\(replaced the model's\\)").match(replace.out).hasMatch(),
             qPrintable(replace.out));
    QVERIFY2(QRegularExpression("dataset-1_walk-left_normal_001\\.bvh +left +3 of 3 accepted").match(replace.out).hasMatch(),
             qPrintable(replace.out));

    // Another skeleton: the shared ASF/AMC capture onto the Bandai model.
    const QString amc = QString::fromStdString(synergy::test::shared_data_dir() + "/asf-amc/walking.amc");
    if (QFile::exists(amc)) {
      Run other = run_synergy({"learn", "--onto", model, "-o", dir + "/z.json", amc});
      QCOMPARE(other.code, 1);
      QVERIFY2(other.err.contains("synergy learn: " + amc + ": skeleton has 34 joints, the model's 22"), qPrintable(other.err));
      QVERIFY(!QFile::exists(dir + "/z.json"));
    }
    // The fitting options belong to learning sources; --replace to --onto.
    Run fit = run_synergy({"learn", "--onto", model, "--sources", "2", "-o", dir + "/z.json", sideways[0]});
    QCOMPARE(fit.code, 2);
    QVERIFY2(fit.err.contains("--sources: not with --onto"), qPrintable(fit.err));
    Run lone = run_synergy({"learn", "--replace", "-o", dir + "/z.json", sideways[0]});
    QCOMPARE(lone.code, 2);
    QVERIFY2(lone.err.contains("--replace: only with --onto"), qPrintable(lone.err));
  }

  void learnRejectsBadInput() {
    Run none = run_synergy({"learn", good()});
    QCOMPARE(none.code, 2);
    QVERIFY(none.err.contains("no output file"));
    QTemporaryDir temp;
    Run bad_file = run_synergy({"learn", "-o", temp.filePath("x.synergy.json"), bad("short_row.bvh")});
    QCOMPARE(bad_file.code, 1);
    QVERIFY2(bad_file.err.contains("short_row.bvh:25: frame 2 has 11 values"), qPrintable(bad_file.err));
    Run range = run_synergy({"learn", "--sources", "0", "-o", temp.filePath("x.json"), good()});
    QCOMPARE(range.code, 2);
    QVERIFY(range.err.contains("--sources: 0 is outside 1..16"));
    Run model = run_synergy({"export-csv", bad("short_row.bvh"), temp.filePath("csv")});
    QCOMPARE(model.code, 1);
    QVERIFY2(model.err.contains("not valid JSON"), qPrintable(model.err));
  }

  void evaluateReportsFidelity() {
    SYNERGY_REQUIRE_SHARED_DATA();
    const QString dir = QString::fromStdString(synergy::test::bandai_dir());
    Run r = run_synergy({"evaluate", "--json", dir + "/dataset-1_walk_sad_001.bvh",
                         dir + "/dataset-2_walk-turn-left_normal_001.bvh",
                         dir + "/dataset-2_walk-turn-left_normal_002.bvh",
                         dir + "/dataset-2_walk-turn-left_normal_003.bvh"});
    QCOMPARE(r.code, 0);
    const QJsonArray styles = QJsonDocument::fromJson(r.out.toUtf8()).object()["styles"].toArray();
    QCOMPARE(styles.size(), 2);
    for (const auto& v : styles) {
      const QJsonObject s = v.toObject();
      QVERIFY(s["model_vaf"].toDouble() > 0.85);
      // The oscillators and maps add almost nothing to the model's own error.
      QVERIFY(std::abs(s["synthesis_vaf"].toDouble() - s["model_vaf"].toDouble()) < 0.01);
      QVERIFY(s["svr_rms_max"].toDouble() < 0.02);
      // The fidelity targets (docs/drive.md): the captured speed within 10 %, no more foot skate than the
      // capture's own + 1 cm/s.
      const QString name = s["name"].toString();
      QVERIFY2(std::abs(s["speed_ratio"].toDouble() - 1) <= 0.1, qPrintable(name + " speed_ratio"));
      QVERIFY2(s["foot_skate_cm_s"].isDouble() && s["reference_foot_skate_cm_s"].isDouble(), qPrintable(name));
      QVERIFY2(s["foot_skate_cm_s"].toDouble() <= s["reference_foot_skate_cm_s"].toDouble() + 1,
               qPrintable(name + " foot_skate_cm_s"));
      QVERIFY(s["reference_foot_skate_cm_s"].toDouble() > 0);
      QVERIFY(!s.contains("foot_skate_reason") && !s.contains("reference_foot_skate_reason"));
      QVERIFY(s.contains("captured_cycle_speed_ratio") && s.contains("captured_cycle_turn_deg_per_cycle"));
    }
    QCOMPARE(styles[0].toObject()["name"].toString(), QString("sad"));
    QVERIFY(std::abs(styles[0].toObject()["turn_deg_per_cycle"].toDouble()) < 5);  // sad walks straight
    // turn-left curves left, within 20 % of the captured curvature.
    const QJsonObject left = styles[1].toObject();
    QVERIFY(std::abs(left["turn_deg_per_cycle"].toDouble() / left["reference_turn_deg_per_cycle"].toDouble() - 1) <= 0.2);
    // The summary of the targets agrees with the rows: the pooled VAF lies between the two
    // styles', the lowest is named, the curved walk (only turn-left) is listed with its error.
    const QJsonObject sum = QJsonDocument::fromJson(r.out.toUtf8()).object()["summary"].toObject();
    QCOMPARE(sum["styles"].toInt(), 2);
    const double v0 = styles[0].toObject()["synthesis_vaf"].toDouble(), v1 = left["synthesis_vaf"].toDouble();
    const double pooled = sum["pooled_synthesis_vaf"].toDouble();
    QVERIFY2(pooled >= std::min(v0, v1) - 1e-12 && pooled <= std::max(v0, v1) + 1e-12, qPrintable(QString::number(pooled)));
    QCOMPARE(sum["min_synthesis_vaf"].toDouble(), std::min(v0, v1));
    QCOMPARE(sum["min_synthesis_vaf_style"].toString(), v0 < v1 ? QString("sad") : QString("turn-left"));
    QCOMPARE(sum["styles_speed_within_target"].toInt(), 2);
    const QJsonArray curved = sum["curved_walks"].toArray();
    QCOMPARE(curved.size(), 1);
    QCOMPARE(curved[0].toObject()["name"].toString(), QString("turn-left"));
    QVERIFY(std::abs(curved[0].toObject()["relative_error"].toDouble() -
                     (left["turn_deg_per_cycle"].toDouble() / left["reference_turn_deg_per_cycle"].toDouble() - 1)) < 1e-12);
    // A style the model does not know is skipped with a message.
    Run u = run_synergy({"evaluate", "--label", "moonwalk", dir + "/dataset-1_walk_sad_001.bvh"});
    QCOMPARE(u.code, 1);
    QVERIFY(u.err.contains("no style 'moonwalk'"));
    // A clip without a complete cycle is named and left out, as synergy learn does; --strict
    // makes it an error.
    const QString one_step = dir + "/dataset-1_walk-back_normal_001.bvh";
    Run k = run_synergy({"evaluate", "--json", dir + "/dataset-1_walk_sad_001.bvh", one_step});
    QCOMPARE(k.code, 0);
    QVERIFY2(k.err.contains("synergy evaluate: skipped " + one_step + ": no accepted gait cycle"), qPrintable(k.err));
    QCOMPARE(QJsonDocument::fromJson(k.out.toUtf8()).object()["styles"].toArray().size(), 1);
    Run strict = run_synergy({"evaluate", "--strict", dir + "/dataset-1_walk_sad_001.bvh", one_step});
    QVERIFY(strict.code != 0);
    QVERIFY2(strict.err.contains(one_step + ": no accepted gait cycle"), qPrintable(strict.err));
  }

  // The normal walk made to slide (its pelvis drifting sideways at 80 cm/s, so the feet in
  // stance too) and made unit-less (scaled to a hip height of about 3.6, which no common unit
  // makes human): info and evaluate show the slide, and say why there is no figure.
  void slidingAndUnscaledClipsShowTheirSkate() {
    SYNERGY_REQUIRE_SHARED_DATA();
    QTemporaryDir temp;
    QVERIFY(temp.isValid());
    const std::string name = "/dataset-1_walk_normal_001.bvh";  // the style label: normal
    const synergy::Clip clip = synergy::read_bvh(synergy::test::bandai_dir() + name);
    synergy::Clip slid = clip, unscaled = clip;
    const int hips = clip.skeleton.find("Hips");
    for (int f = 0; f < clip.frame_count(); ++f) slid.translation(f, hips).x() += 80.0 * f * clip.frame_time_s;
    for (synergy::Joint& j : unscaled.skeleton.joints) {
      j.offset *= 0.04;
      if (j.end_site) *j.end_site *= 0.04;
    }
    for (Eigen::Vector3d& t : unscaled.translations) t *= 0.04;
    QVERIFY(QDir().mkpath(temp.filePath("slid")) && QDir().mkpath(temp.filePath("unscaled")));
    const QString slid_path = temp.filePath("slid") + QString::fromStdString(name);
    const QString unscaled_path = temp.filePath("unscaled") + QString::fromStdString(name);
    synergy::write_bvh(slid, slid_path.toStdString());
    synergy::write_bvh(unscaled, unscaled_path.toStdString());

    Run own = run_synergy({"info", "--json", QString::fromStdString(synergy::test::bandai_dir() + name)});
    Run info = run_synergy({"info", "--json", slid_path, unscaled_path});
    QCOMPARE(own.code, 0);
    QCOMPARE(info.code, 0);
    const double own_skate = QJsonDocument::fromJson(own.out.toUtf8())["files"][0]["foot_skate_cm_s"].toDouble();
    const QJsonArray files = QJsonDocument::fromJson(info.out.toUtf8())["files"].toArray();
    const QJsonObject s = files[0].toObject(), u = files[1].toObject();
    // The issue's target: the drift within 10 % plus the clip's own skate.
    QVERIFY2(std::abs(s["foot_skate_cm_s"].toDouble() - 80) <= 8 + own_skate, qPrintable(info.out));
    QVERIFY(s["contact_fraction"]["left"].toDouble() > 0.2 && s["contact_fraction"]["right"].toDouble() > 0.2);
    QCOMPARE(s["touchdowns_from"].toString(), QString("stance"));
    QVERIFY(s["cycles"].toInt() >= 3);
    QVERIFY(!s.contains("foot_skate_reason"));
    QVERIFY(u["foot_skate_cm_s"].isNull());
    QVERIFY2(u["foot_skate_reason"].toString().startsWith("no unit scale: a hip height of 3."), qPrintable(info.out));
    Run text = run_synergy({"info", slid_path, unscaled_path});
    QCOMPARE(text.code, 0);
    QVERIFY2(text.out.contains(QRegularExpression("skate      [0-9.]+ cm/s in stance")), qPrintable(text.out));
    QVERIFY2(text.out.contains("skate      not measured: no unit scale: a hip height of 3."), qPrintable(text.out));
    QVERIFY2(text.out.contains("cut at the touch-downs of the stance"), qPrintable(text.out));

    // evaluate cuts the sliding clip into cycles and reads its skate; the unit-less clip's is
    // null with the reason, and the summary does not count it as within the target.
    Run ev = run_synergy({"evaluate", "--json", slid_path});
    QCOMPARE(ev.code, 0);
    const QJsonObject e = QJsonDocument::fromJson(ev.out.toUtf8())["styles"][0].toObject();
    QVERIFY2(std::abs(e["reference_foot_skate_cm_s"].toDouble() - 80) <= 8 + own_skate, qPrintable(ev.out));
    Run eu = run_synergy({"evaluate", "--json", unscaled_path});
    QCOMPARE(eu.code, 0);
    const QJsonObject eo = QJsonDocument::fromJson(eu.out.toUtf8()).object();
    const QJsonObject es = eo["styles"][0].toObject();
    QVERIFY(es["reference_foot_skate_cm_s"].isNull());
    QVERIFY2(es["reference_foot_skate_reason"].toString().contains("no unit scale: a hip height of 3."), qPrintable(eu.out));
    QCOMPARE(eo["summary"]["styles_skate_within_target"].toInt(), 0);
    Run et = run_synergy({"evaluate", unscaled_path});
    QCOMPARE(et.code, 0);
    QVERIFY2(et.out.contains("normal: the clips' foot skate not measured: "), qPrintable(et.out));
    QVERIFY2(et.out.contains("foot skate <= 2 cm/s and <= the clip's + 1: 0 of 1; not: normal"), qPrintable(et.out));
  }

  void benchIoPrintsThroughput() {
    Run r = run_synergy({"bench", "io", "--mb", "2", "--repeat", "1", "--json"});
    QCOMPARE(r.code, 0);
    const QJsonObject o = QJsonDocument::fromJson(r.out.toUtf8()).object();
    QCOMPARE(o["bench"].toString(), QString("io"));
    QVERIFY(o["bytes"].toDouble() > 1.9e6);
    QVERIFY(o["mb_per_s"].toDouble() > 0);
  }

  void benchRuntimeReportsFootLocking() {
    // The crowd's steps with the legs' foot locking (the default) and without it; each rate
    // the best of --repeat runs, with their median.
    for (bool off : {false, true}) {
      QStringList a{"bench", "runtime", "--avatars", "20", "--threads", "1", "--seconds", "0.05", "--repeat", "2", "--json"};
      if (off) a << "--no-foot-lock";
      Run r = run_synergy(a);
      QCOMPARE(r.code, 0);
      const QJsonObject o = QJsonDocument::fromJson(r.out.toUtf8()).object();
      QCOMPARE(o["foot_lock"].toBool(), !off);
      const QJsonArray results = o["results"].toArray();
      QCOMPARE(results.size(), 1);
      const QJsonObject res = results[0].toObject();
      QCOMPARE(res["repeats"].toInt(), 2);
      QVERIFY(res["median_avatar_steps_per_s"].toDouble() > 0);
      QVERIFY(res["avatar_steps_per_s"].toDouble() > 0);
    }
    // The text gives the figures and the machine they were measured on, and no verdict on them.
    Run text = run_synergy({"bench", "runtime", "--avatars", "20", "--threads", "2", "--seconds", "0.05", "--repeat", "1"});
    QCOMPARE(text.code, 0);
    QVERIFY2(text.out.contains("median of 1"), qPrintable(text.out));
    QVERIFY2(text.out.contains(QRegularExpression("^machine: .+, [0-9]+ cores? online, load average( [0-9.]+){3}\n")),
             qPrintable(text.out));
    QVERIFY2(!text.out.contains("target") && !text.out.contains(" met"), qPrintable(text.out));
  }

  // Every benchmark's --help is its own, from its option table; an option of another benchmark is
  // refused with the benchmark named. --json carries the machine.
  void benchHelpIsEachBenchmarksOwn() {
    Run all = run_synergy({"bench", "--help"});
    QCOMPARE(all.code, 0);
    for (const char* b : {"io", "learn", "starts", "stability", "maps", "runtime", "navigation", "soak", "video",
                          "avoidance"}) {
      QVERIFY2(all.out.contains(QString("synergy bench %1 [").arg(b)), b);
      Run one = run_synergy({"bench", b, "--help"});
      QCOMPARE(one.code, 0);
      QVERIFY2(one.out.startsWith(QString("Usage: synergy bench %1 ").arg(b)), qPrintable(one.out));
      QVERIFY2(one.out.contains("--json"), b);
    }
    Run io = run_synergy({"bench", "io", "--help"});
    QVERIFY2(io.out.contains(QRegularExpression("--mb SIZE +Size of the generated BVH in MB \\(1\\.\\.2000, default 50\\)")),
             qPrintable(io.out));
    QVERIFY(!io.out.contains("--avatars"));
    Run other = run_synergy({"bench", "io", "--avatars", "3"});
    QCOMPARE(other.code, 2);
    QCOMPARE(other.err, QString("synergy bench io: unknown option --avatars (see synergy bench io --help)\n"));
    Run which = run_synergy({"bench"});
    QCOMPARE(which.code, 2);
    QVERIFY2(which.err.startsWith("synergy bench: which benchmark? (io, learn, "), qPrintable(which.err));
    Run json = run_synergy({"bench", "io", "--mb", "1", "--repeat", "1", "--json"});
    QCOMPARE(json.code, 0);
    const QJsonObject machine = QJsonDocument::fromJson(json.out.toUtf8()).object()["machine"].toObject();
    QVERIFY2(machine["cores_online"].toInt() >= 1, qPrintable(json.out));
    QCOMPARE(machine["load_average"].toArray().size(), 3);
    QVERIFY(machine.contains("cpu"));
  }

  void benchAvoidanceSummarisesPerturbedRuns() {
    // Three whole runs of meeting-emotions: run 0 as bundled (the same closest approach that
    // synergy simulate reports), runs 1 and 2 with the seed + 1, + 2 and moved starts.
    const QString scenario = QStringLiteral(SYNERGY_RESOURCES_DIR "/scenarios/meeting-emotions.json");
    Run r = run_synergy({"bench", "avoidance", scenario, "--runs", "3", "--json"});
    QCOMPARE(r.code, 0);
    const QJsonObject o = QJsonDocument::fromJson(r.out.toUtf8()).object();
    QCOMPARE(o["bench"].toString(), QString("avoidance"));
    QCOMPARE(o["runs"].toInt(), 3);
    QCOMPARE(o["jitter_m"].toDouble(), 0.3);
    const QJsonArray runs = o["results"].toArray();
    QCOMPARE(runs.size(), 3);
    for (int k = 0; k < 3; ++k) {
      QCOMPARE(runs[k].toObject()["run"].toInt(), k);
      QCOMPARE(runs[k].toObject()["seed"].toInt(), 3 + k);  // the file's seed is 3
      QCOMPARE(runs[k].toObject()["goals_reached"].toInt(), 4);
    }
    QCOMPARE(o["runs_with_collisions"].toInt(), 0);
    QCOMPARE(o["runs_missing_goals"].toInt(), 0);
    double worst = 1e9;
    for (const auto& v : runs) worst = std::min(worst, v.toObject()["min_distance_m"].toDouble());
    QCOMPARE(o["worst_min_distance_m"].toDouble(), worst);
    Run sim = run_synergy({"simulate", scenario, "--json"});
    QCOMPARE(sim.code, 0);
    const double simulated = QJsonDocument::fromJson(sim.out.toUtf8()).object()["min_distance_m"].toDouble();
    QCOMPARE(runs[0].toObject()["min_distance_m"].toDouble(), simulated);
    // Without the two pairing rules the bundled run passes closer (by more than 5 cm).
    Run off = run_synergy({"bench", "avoidance", scenario, "--runs", "1", "--no-give-way", "--no-reciprocal-sides", "--json"});
    QCOMPARE(off.code, 0);
    const QJsonObject f = QJsonDocument::fromJson(off.out.toUtf8()).object();
    QCOMPARE(f["give_way"].toBool(), false);
    QCOMPARE(f["reciprocal_sides"].toBool(), false);
    QVERIFY(f["worst_min_distance_m"].toDouble() < simulated - 0.05);
    // Bad input: no scenario, a negative jitter.
    Run none = run_synergy({"bench", "avoidance"});
    QCOMPARE(none.code, 2);
    QVERIFY2(none.err.contains("expected one scenario file"), qPrintable(none.err));
    Run neg = run_synergy({"bench", "avoidance", scenario, "--jitter", "-1"});
    QCOMPARE(neg.code, 2);
    QVERIFY2(neg.err.contains("--jitter: -1 is outside 0..100"), qPrintable(neg.err));
    // A scenario the model cannot run fails before any run starts, with the reason.
    QTemporaryDir dir;
    QFile moon_file(dir.path() + "/moon.json");
    QVERIFY(moon_file.open(QIODevice::WriteOnly));
    moon_file.write(R"({"format": "synergy-scenario", "version": 1, "avatars": [{"start": [0, 0], "style": "moonwalk"}]})");
    moon_file.close();
    Run moon = run_synergy({"bench", "avoidance", moon_file.fileName(), "--runs", "4"});
    QCOMPARE(moon.code, 1);
    QVERIFY2(moon.err.contains("moonwalk"), qPrintable(moon.err));
  }

  void simulatePrintsMetricsAndExports() {
    const QString scenario = QStringLiteral(SYNERGY_RESOURCES_DIR "/scenarios/meeting-emotions.json");
    QTemporaryDir dir;
    Run r = run_synergy({"simulate", scenario, "--duration", "3", "--json", "--out", dir.path() + "/out"});
    QCOMPARE(r.code, 0);
    const QJsonObject o = QJsonDocument::fromJson(r.out.toUtf8()).object();
    for (const char* key : {"avatars", "steps", "collisions", "min_distance_m", "goals_reached", "sync_cycles",
                            "follow_distance_error", "seconds"})
      QVERIFY2(o.contains(key), key);
    QCOMPARE(o["avatars"].toInt(), 4);
    QCOMPARE(o["steps"].toInt(), 360);
    QVERIFY(o["sync_cycles"].isNull());
    QCOMPARE(o["sensing_hz"].toDouble(), 30.0);  // the default, a quarter of the 120 Hz steps
    Run every = run_synergy({"simulate", scenario, "--duration", "1", "--json", "--sensing-hz", "0"});
    QCOMPARE(every.code, 0);
    QCOMPARE(QJsonDocument::fromJson(every.out.toUtf8()).object()["sensing_hz"].toDouble(), 120.0);
    QVERIFY(QFile::exists(dir.path() + "/out/avatar_3.bvh"));
    QVERIFY(QFile::exists(dir.path() + "/out/paths.csv"));
    Run info = run_synergy({"info", dir.path() + "/out/avatar_0.bvh"});
    QCOMPARE(info.code, 0);

    Run bad = run_synergy({"simulate", QString::fromStdString(synergy::test::test_data_dir() + "/bad/scenarios/crossing.json")});
    QCOMPARE(bad.code, 1);
    QVERIFY2(bad.err.trimmed().endsWith("crossing.json: avatars[3].goal: expected [x, y], found [5]"), qPrintable(bad.err));
    // Out-of-range settings are refused with the range.
    Run zero = run_synergy({"simulate", QStringLiteral(SYNERGY_RESOURCES_DIR "/scenarios/plaza.json"), "--avatars", "0"});
    QCOMPARE(zero.code, 2);
    QVERIFY2(zero.err.contains("--avatars: 0 is outside 1..1000000"), qPrintable(zero.err));
    Run soak = run_synergy({"bench", "soak", "--simulated-seconds", "0"});
    QCOMPARE(soak.code, 2);
    QVERIFY2(soak.err.contains("--simulated-seconds: 0 is outside 1..1000000"), qPrintable(soak.err));
    Run count = run_synergy({"simulate", scenario, "--avatars", "10"});
    QCOMPARE(count.code, 1);
    QVERIFY2(count.err.contains("generator: expected a generator (\"circle-swap\", \"plaza\" or \"showcase\") to change the avatar "
                                "count, found nothing (the scenario lists its "),
             qPrintable(count.err));
  }

  void simulateExportUnitsAndRate() {
    // --units cm writes the same walk 100 times larger; --fps 25 gives 25 frames a second from
    // the 120 Hz steps, frame 0 the start (1 s: 26 frames); another unit is a usage error.
    const QString scenario = QStringLiteral(SYNERGY_RESOURCES_DIR "/scenarios/meeting-emotions.json");
    QTemporaryDir dir;
    for (const char* unit : {"m", "cm"}) {
      Run r = run_synergy({"simulate", scenario, "--duration", "1", "--fps", "25", "--units", unit, "--out",
                           dir.path() + "/" + unit});
      QVERIFY2(r.code == 0, qPrintable(r.err));
    }
    const synergy::Clip m = synergy::read_bvh((dir.path() + "/m/avatar_0.bvh").toStdString());
    const synergy::Clip cm = synergy::read_bvh((dir.path() + "/cm/avatar_0.bvh").toStdString());
    QCOMPARE(m.frame_count(), 26);
    QVERIFY(std::abs(m.frame_time_s - 0.04) < 1e-12);
    QCOMPARE(cm.frame_count(), 26);
    for (int f = 0; f < m.frame_count(); ++f)  // 1e-6 m: 9 significant digits of both files
      QVERIFY((cm.translation(f, 0) / 100 - m.translation(f, 0)).norm() < 1e-6);
    for (int j = 1; j < m.joint_count(); ++j)
      QVERIFY((cm.skeleton.joints[j].offset / 100 - m.skeleton.joints[j].offset).norm() < 1e-9);
    Run bad = run_synergy({"simulate", scenario, "--duration", "1", "--units", "ft", "--out", dir.path() + "/ft"});
    QCOMPARE(bad.code, 2);
    QVERIFY2(bad.err.contains("--units: expected m or cm, found \"ft\""), qPrintable(bad.err));
    QVERIFY(!QFileInfo::exists(dir.path() + "/ft"));
    // --format glb: one crowd.glb beside paths.csv, nothing else.
    Run glb = run_synergy({"simulate", scenario, "--duration", "1", "--fps", "25", "--format", "glb", "--out", dir.path() + "/glb"});
    QVERIFY2(glb.code == 0, qPrintable(glb.err));
    QVERIFY2(glb.out.contains("crowd.glb (4 avatars, 26 frames at 25 fps) and paths.csv"), qPrintable(glb.out));
    QCOMPARE(QDir(dir.path() + "/glb").entryList(QDir::Files | QDir::Hidden), (QStringList{"crowd.glb", "paths.csv"}));
    Run fbx = run_synergy({"simulate", scenario, "--duration", "1", "--format", "fbx", "--out", dir.path() + "/fbx"});
    QCOMPARE(fbx.code, 2);
    QVERIFY2(fbx.err.contains("--format: expected bvh, glb or gltf, found \"fbx\""), qPrintable(fbx.err));
    Run gltf_cm = run_synergy({"simulate", scenario, "--duration", "1", "--format", "gltf", "--units", "cm", "--out", dir.path() + "/cm2"});
    QCOMPARE(gltf_cm.code, 2);
    QVERIFY2(gltf_cm.err.contains("--units: glTF is in metres"), qPrintable(gltf_cm.err));
    QVERIFY(!QFileInfo::exists(dir.path() + "/fbx") && !QFileInfo::exists(dir.path() + "/cm2"));
  }

  void synthesizeWritesOneWalk() {
    // One figure, no scenario: a straight walk from the origin along the floor's x (the file's
    // X), 25 fps from the 120 Hz steps with frame 0 the start; what it prints is the file's walk.
    QTemporaryDir dir;
    const QString straight = dir.filePath("straight.bvh");
    Run r = run_synergy({"synthesize", "--style", "normal", "--duration", "4", "--fps", "25", "-o", straight});
    QVERIFY2(r.code == 0, qPrintable(r.err));
    const synergy::Clip c = synergy::read_bvh(straight.toStdString());
    QCOMPARE(c.frame_count(), 101);
    QVERIFY(std::abs(c.frame_time_s - 0.04) < 1e-12);
    QCOMPARE(c.skeleton.joints[0].name, std::string("Hips"));
    const Eigen::Vector3d start = c.translation(0, 0), end = c.translation(100, 0);
    QVERIFY2(std::abs(start.x()) < 1e-9 && std::abs(start.z()) < 1e-9, "starts at the origin");
    const QRegularExpression from(R"(([0-9.]+) m from the start)");
    const double printed = from.match(r.out).captured(1).toDouble();
    qInfo("straight: %.3f m along X, %.3f m aside; printed %.2f m", end.x() - start.x(), end.z() - start.z(), printed);
    QVERIFY2(end.x() - start.x() > 3, qPrintable(r.out));              // about 1.1 m/s for 4 s
    QVERIFY2(std::abs(end.z() - start.z()) < 0.3, qPrintable(r.out));  // straight: the start's sway only
    QVERIFY(std::abs(Eigen::Vector2d(end.x() - start.x(), end.z() - start.z()).norm() - printed) < 0.006);  // 2 decimals

    // In place: the pelvis stays over the start; the legs walk as before.
    const QString in_place = dir.filePath("in-place.bvh");
    Run p = run_synergy({"synthesize", "--style", "normal", "--duration", "4", "--fps", "25", "--in-place", "-o", in_place});
    QVERIFY2(p.code == 0, qPrintable(p.err));
    const synergy::Clip ip = synergy::read_bvh(in_place.toStdString());
    QCOMPARE(ip.frame_count(), 101);
    for (int f = 0; f < ip.frame_count(); ++f) {
      QVERIFY(std::abs(ip.translation(f, 0).x()) < 1e-9 && std::abs(ip.translation(f, 0).z()) < 1e-9);
      QCOMPARE(ip.translation(f, 0).y(), c.translation(f, 0).y());
    }

    // A curved path: 15 deg/s to the left, reached within 2 % after the first 2 s (the start's
    // turn-in), the floor's y (the file's -Z) growing.
    const QString curve = dir.filePath("curve.bvh");
    Run t = run_synergy({"synthesize", "--style", "normal", "--turn", "15", "--duration", "12", "-o", curve});
    QVERIFY2(t.code == 0, qPrintable(t.err));
    const double rate = QRegularExpression(R"(([-0-9.]+) deg/s after)").match(t.out).captured(1).toDouble();
    qInfo("--turn 15: %.2f deg/s", rate);
    QVERIFY2(std::abs(rate - 15) <= 0.3, qPrintable(t.out));
    const synergy::Clip k = synergy::read_bvh(curve.toStdString());
    QVERIFY(-k.translation(k.frame_count() - 1, 0).z() > 2);

    // glTF, binary and JSON: the same walk (test_gltf reads the files back joint by joint;
    // scripts/check-clients validates them and reads them with three.js).
    for (const char* name : {"straight.glb", "straight.gltf"}) {
      Run g = run_synergy({"synthesize", "--style", "normal", "--duration", "4", "--fps", "25", "-o", dir.filePath(name)});
      QVERIFY2(g.code == 0, qPrintable(g.err));
      QVERIFY2(g.out.contains("101 frames at 25 fps, metres, a skinned mannequin (glTF 2.0)"), qPrintable(g.out));
      QFile f(dir.filePath(name));
      QVERIFY(f.open(QIODevice::ReadOnly));
      const QByteArray head = f.read(4);
      QCOMPARE(head, QByteArray(QString(name).endsWith(".glb") ? "glTF" : "{\n  "));
      // The bundled model's motion data credit travels with the walk (asset.copyright).
      QVERIFY(f.readAll().contains("Motion data: Bandai Namco Research Motion Dataset, Bandai Namco Research Inc., CC BY-NC 4.0."));
    }
    {
      QFile f(dir.filePath("straight.gltf"));
      QVERIFY(f.open(QIODevice::ReadOnly));
      const QJsonObject asset = QJsonDocument::fromJson(f.readAll()).object()["asset"].toObject();
      QCOMPARE(asset["copyright"].toString(),
               QString("Motion data: Bandai Namco Research Motion Dataset, Bandai Namco Research Inc., CC BY-NC 4.0."));
    }
  }

  void synthesizeRefusesBadInput() {
    QTemporaryDir dir;
    const QString out = dir.filePath("walk.bvh");
    Run moon = run_synergy({"synthesize", "--style", "moonwalk", "-o", out});
    QCOMPARE(moon.code, 1);
    QCOMPARE(moon.err.count('\n'), 1);
    QVERIFY2(moon.err.startsWith("synergy synthesize: --style moonwalk: the model has active, angry, childish, "),
             qPrintable(moon.err));
    QVERIFY2(moon.err.contains(", normal, ") && moon.err.trimmed().endsWith("turn-right"), qPrintable(moon.err));
    Run to = run_synergy({"synthesize", "--style", "sad", "--to", "elated", "-o", out});
    QCOMPARE(to.code, 1);
    QVERIFY2(to.err.startsWith("synergy synthesize: --to elated: the model has active,"), qPrintable(to.err));
    Run turn = run_synergy({"synthesize", "--style", "normal", "--turn", "90", "-o", out});
    QCOMPARE(turn.code, 1);
    QVERIFY2(turn.err.contains("--turn: 90 is outside the model's range -26.1..35.1 deg/s at --speed 1"), qPrintable(turn.err));
    Run speed = run_synergy({"synthesize", "--style", "normal", "--speed", "9", "-o", out});
    QCOMPARE(speed.code, 2);
    QVERIFY2(speed.err.contains("--speed: 9 is outside 0.2..5"), qPrintable(speed.err));
    Run mu = run_synergy({"synthesize", "--style", "normal", "--mu", "0.3", "-o", out});
    QCOMPARE(mu.code, 2);
    QVERIFY2(mu.err.contains("--mu: needs --to"), qPrintable(mu.err));
    Run fbx = run_synergy({"synthesize", "--style", "normal", "-o", dir.filePath("walk.fbx")});
    QCOMPARE(fbx.code, 2);
    QVERIFY2(fbx.err.contains("-o: expected a file name ending in .bvh, .glb or .gltf"), qPrintable(fbx.err));
    Run cm = run_synergy({"synthesize", "--style", "normal", "--units", "cm", "-o", dir.filePath("walk.glb")});
    QCOMPARE(cm.code, 2);
    QVERIFY2(cm.err.contains("--units: glTF is in metres"), qPrintable(cm.err));
    Run none = run_synergy({"synthesize", "-o", out});
    QCOMPARE(none.code, 2);
    QVERIFY2(none.err.contains("--style: which style?"), qPrintable(none.err));
    // An unwritable output (its directory is a file) fails naming it and leaves nothing.
    QFile blocker(dir.filePath("file"));
    QVERIFY(blocker.open(QIODevice::WriteOnly));
    blocker.close();
    Run unwritable = run_synergy({"synthesize", "--style", "normal", "--duration", "1", "-o", dir.filePath("file/walk.bvh")});
    QCOMPARE(unwritable.code, 1);
    QVERIFY2(unwritable.err.contains(dir.filePath("file/walk.bvh")), qPrintable(unwritable.err));
    QCOMPARE(QDir(dir.path()).entryList(QDir::Files | QDir::NoDotAndDotDot), QStringList{"file"});
  }

  // The same scenario, model and seed give bit-identical exported files (avatar BVHs and
  // paths.csv) run after run and for any thread count. 64 avatars, so that 2 threads really split
  // the crowd (the runtime uses one thread per 32 avatars at most).
  void simulateNavigationModes() {
    // --navigation chooses the planner over the scenario's mode and says so; a mode that does
    // not exist is a usage error naming the choices. meeting-emotions' four walkers keep clear
    // of each other in planner mode too (docs/scenarios.md).
    const QString scenario = QStringLiteral(SYNERGY_RESOURCES_DIR "/scenarios/meeting-emotions.json");
    Run bad_mode = run_synergy({"simulate", scenario, "--navigation", "fly"});
    QCOMPARE(bad_mode.code, 2);
    QVERIFY2(bad_mode.err.contains("--navigation: expected heading or planner, found \"fly\""), qPrintable(bad_mode.err));
    Run planner = run_synergy({"simulate", scenario, "--navigation", "planner", "--json"});
    QCOMPARE(planner.code, 0);
    const QJsonObject o = QJsonDocument::fromJson(planner.out.toUtf8()).object();
    QCOMPARE(o["navigation"].toString(), QString("planner"));
    QCOMPARE(o["collisions"].toInt(-1), 0);
    QCOMPARE(o["goals_reached"].toInt(), o["goals_total"].toInt());
  }

  void simulateExportIsDeterministic() {
    const QString scenario = QStringLiteral(SYNERGY_RESOURCES_DIR "/scenarios/circle-swap.json");
    QTemporaryDir dir;
    auto export_files = [&](const QString& name, const char* threads) {
      const QString out = dir.path() + "/" + name;
      // 200 avatars: more than one chunk of 128, so two threads do split the crowd.
      Run r = run_synergy({"simulate", scenario, "--avatars", "200", "--duration", "2", "--fps", "30", "--threads",
                           threads, "--out", out});
      if (r.code != 0) qWarning("%s", qPrintable(r.err));
      QMap<QString, QByteArray> files;
      for (const QFileInfo& f : QDir(out).entryInfoList(QDir::Files)) {
        QFile in(f.filePath());
        if (in.open(QIODevice::ReadOnly)) files[f.fileName()] = in.readAll();
      }
      return files;
    };
    const QMap<QString, QByteArray> one = export_files("one", "1");
    QCOMPARE(one.size(), 201);  // avatar_0..199.bvh and paths.csv
    QVERIFY(one["paths.csv"].count('\n') > 60 * 200);
    const QMap<QString, QByteArray> again = export_files("again", "1");
    const QMap<QString, QByteArray> two = export_files("two", "2");
    QCOMPARE(again.keys(), one.keys());
    QCOMPARE(two.keys(), one.keys());
    for (const QString& name : one.keys()) {
      QVERIFY2(again[name] == one[name], qPrintable(name + " differs between two runs"));
      QVERIFY2(two[name] == one[name], qPrintable(name + " differs between 1 and 2 threads"));
    }
  }

  // The stiffest settings a scenario may ask for (dt 0.1 s, alpha 100, coupling 100/s): the
  // oscillator guard sub-steps them and says so, and no NaN or infinity reaches the exported
  // files. (Without the guard the oscillators are NaN after 3 steps; the phase maps happen to
  // turn that into a frozen but finite pose, so the files alone would not show it.)
  void simulateStiffScenarioExportsNoNaN() {
    QTemporaryDir dir;
    Run r = run_synergy({"simulate", bad("scenarios/stiff.json"), "--out", dir.path() + "/out", "--json"});
    QCOMPARE(r.code, 0);
    const QJsonObject o = QJsonDocument::fromJson(r.out.toUtf8()).object();
    QCOMPARE(o["substepped_steps"].toInt(), 120);  // 60 steps of 2 avatars
    QCOMPARE(o["oscillator_resets"].toInt(), 0);
    const QStringList names = QDir(dir.path() + "/out").entryList(QDir::Files);
    QCOMPARE(names.size(), 3);
    for (const QString& name : names) {
      QFile f(dir.path() + "/out/" + name);
      QVERIFY(f.open(QIODevice::ReadOnly));
      const QByteArray text = f.readAll().toLower();
      QVERIFY2(!text.contains("nan") && !text.contains("inf"), qPrintable(name));
    }
  }

  // A bad model given to simulate or evaluate, or a bad scenario given to simulate: one line on
  // stderr, "synergy CMD: FILE: FIELD: REASON", exit status 1, no crash and nothing on stdout.
  void simulateAndEvaluateNameTheBadFileAndField() {
    const QString scenario = QStringLiteral(SYNERGY_RESOURCES_DIR "/scenarios/meeting-emotions.json");
    const QString clip = good();
    auto expect = [](const Run& r, const QString& command, const QString& message) {
      const QString line = "synergy " + command + ": " + message + "\n";
      QVERIFY2(r.code == 1, qPrintable(QString("exit %1 for %2: %3").arg(r.code).arg(message, r.err)));
      QVERIFY2(r.err == line, qPrintable("expected: " + line + "found:    " + r.err));
      QVERIFY2(r.out.isEmpty(), qPrintable(r.out));
    };
    const std::pair<const char*, const char*> models[] = {
        {"samples_absurd.json", "samples: expected an integer in 8 .. 100000, found 2000000000"},
        {"sources_mismatch.json", "sources[0]: expected 8 values, found 7"},
        {"delay_out_of_range.json", "delays[1][0]: expected a number in -0.500000001 .. 0.500000001, found 3.5"},
        {"frequency_zero.json", "styles[0].frequency_hz: expected a number in 0.05 .. 20, found 0"},
        {"parent_forward.json", "skeleton.joints[1].parent: expected the index of an earlier joint (0), found 2"},
        {"weights_null.json", "styles[0].weights[2]: expected 1 value, found null"},
        {"too_many_sources.json", "sources: expected 1 to 64 sources, found 65"},
        {"newer_version.json",
         "version: expected at most 1 (the newest version this program reads), found 2; update Synergy Studio"},
    };
    for (const auto& [name, reason] : models) {
      const QString model = bad("models/") + name;
      expect(run_synergy({"simulate", scenario, "--model", model, "--duration", "0.1"}), "simulate",
             model + ": " + reason);
      expect(run_synergy({"evaluate", "--model", model, clip}), "evaluate", model + ": " + reason);
    }
    // Valid, but one source: the crowd runtime needs three, and the message names the file.
    const QString tiny = bad("models/tiny.synergy.json");
    expect(run_synergy({"simulate", scenario, "--model", tiny, "--duration", "0.1"}), "simulate",
           tiny + ": sources: expected 3 sources (the crowd runtime drives three oscillators), found 1");
    // A hip height that fits no length unit: the crowd cannot place the figures in metres.
    QTemporaryDir odd_dir;
    const QString odd = odd_dir.filePath("odd.synergy.json");
    {
      QFile in(QStringLiteral(SYNERGY_RESOURCES_DIR "/models/default.synergy.json"));
      QVERIFY(in.open(QIODevice::ReadOnly));
      QByteArray text = in.readAll();
      QVERIFY(text.contains("\"hip_height\": 89.3702,"));
      text.replace("\"hip_height\": 89.3702,", "\"hip_height\": 5,");
      QFile out(odd);
      QVERIFY(out.open(QIODevice::WriteOnly));
      out.write(text);
    }
    Run o = run_synergy({"simulate", scenario, "--model", odd, "--duration", "0.1"});
    QCOMPARE(o.code, 1);
    QVERIFY2(o.err.startsWith("synergy simulate: " + odd + ": skeleton.hip_height: ") &&
                 o.err.contains("fits no length unit"),
             qPrintable(o.err));
    // Not JSON, a directory, absent.
    Run trunc = run_synergy({"evaluate", "--model", bad("models/truncated_styles.json"), clip});
    QCOMPARE(trunc.code, 1);
    QVERIFY2(trunc.err.startsWith("synergy evaluate: " + bad("models/truncated_styles.json") + ":") &&
                 trunc.err.contains(": not valid JSON: ") && trunc.err.count('\n') == 1,
             qPrintable(trunc.err));
    expect(run_synergy({"simulate", scenario, "--model", bad("models")}), "simulate",
           bad("models") + ": is a directory, not a file");
    expect(run_synergy({"evaluate", "--model", bad("models/absent.json"), clip}), "evaluate",
           bad("models/absent.json") + ": cannot open: No such file or directory");
    // A clip too short for gait cycles is named once.
    expect(run_synergy({"evaluate", clip}), "evaluate",
           clip + ": 2 frames; at least 3 are needed to find gait cycles");

    const std::pair<const char*, const char*> scenarios[] = {
        {"bad_alpha.json", "alpha: expected a number in 0 .. 100, found 1000"},
        {"bad_dt.json", "dt_s: expected a number in 0.0001 .. 0.1, found 0.5"},
        {"bad_speed.json", "avatars[0].speed: expected a number in 0.2 .. 5, found 0"},
        {"bad_leader.json", "avatars[0].follow.leader: expected an avatar's index (0 .. 0), found 4"},
        {"bad_mode.json", "couplings[0].mode: expected \"symmetric\" or \"leader\", found \"sideways\""},
        {"not_scenario.json", "format: expected \"synergy-scenario\", found \"synergy-model\""},
        {"plaza_goals_absurd.json",
         "generator.goals: expected at most 10000000 goals in all (avatars x goals), found 1000000 x 1000 = 1000000000"},
    };
    for (const auto& [name, reason] : scenarios) {
      const QString file = bad("scenarios/") + name;
      expect(run_synergy({"simulate", file, "--duration", "0.1"}), "simulate", file + ": " + reason);
    }
    Run overflow = run_synergy({"simulate", bad("scenarios/number_overflow.json")});
    QCOMPARE(overflow.code, 1);
    QVERIFY2(overflow.err.startsWith("synergy simulate: " + bad("scenarios/number_overflow.json") +
                                     ":1: not valid JSON: number overflow parsing '1e99999'"),
             qPrintable(overflow.err));
    Run style = run_synergy({"simulate", bad("scenarios/unknown_style.json")});
    QCOMPARE(style.code, 1);
    QVERIFY2(style.err.startsWith("synergy simulate: " + bad("scenarios/unknown_style.json") +
                                  ": avatars[0].style: expected a style of the model (") &&
                 style.err.endsWith("), found \"moonwalk\" (the bundled showcase scenario walks any model's own styles)\n"),
             qPrintable(style.err));
  }

  // `synergy` starts without the rendering libraries: render and bench video run in the
  // synergy-render helper beside it, which says clearly when there is no X display (rather than
  // VTK aborting the process).
  void renderWithoutDisplaySaysSo() {
#ifndef SYNERGY_TEST_RENDER
    QSKIP("this build has no renderer (SYNERGY_BUILD_GUI=OFF)");
#else
    const QString scenario = QStringLiteral(SYNERGY_RESOURCES_DIR "/scenarios/follow-the-leader.json");
    QTemporaryDir dir;
    for (const QString& display : {QString(), QStringLiteral(":97")}) {
      QProcess p;
      QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
      if (display.isEmpty()) env.remove("DISPLAY");
      else env.insert("DISPLAY", display);
      p.setProcessEnvironment(env);
      p.start(QStringLiteral(SYNERGY_CLI), {"render", scenario, "-o", dir.filePath("x.mp4"), "--duration", "1"});
      QVERIFY(p.waitForFinished(60000));
      const QString err = QString::fromUtf8(p.readAllStandardError());
      QCOMPARE(p.exitStatus(), QProcess::NormalExit);
      QCOMPARE(p.exitCode(), 1);
      QVERIFY2(err.startsWith(display.isEmpty() ? "synergy render: no X display (DISPLAY is not set); "
                                                : "synergy render: cannot open the X display :97; "),
               qPrintable(err));
      QVERIFY(err.contains("xvfb-run"));
      QVERIFY(!QFile::exists(dir.filePath("x.mp4")));
    }
    // The CLI itself links no VTK: its other commands start without loading it.
    QProcess ldd;
    ldd.start("ldd", {QStringLiteral(SYNERGY_CLI)});
    if (ldd.waitForFinished(10000) && ldd.exitCode() == 0)
      QVERIFY2(!ldd.readAllStandardOutput().contains("libvtk"), "synergy links VTK");
#endif
  }

  // --figure takes mannequin or skeleton; anything else is a usage error naming the choices,
  // before the renderer looks for a display.
  void renderFigureModeIsChecked() {
#ifndef SYNERGY_TEST_RENDER
    QSKIP("this build has no renderer (SYNERGY_BUILD_GUI=OFF)");
#else
    const QString scenario = QStringLiteral(SYNERGY_RESOURCES_DIR "/scenarios/follow-the-leader.json");
    QTemporaryDir dir;
    for (const QStringList& command : {QStringList{"render", scenario, "-o", dir.filePath("x.mp4")},
                                       QStringList{"bench", "video"}}) {
      QProcess p;
      QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
      env.remove("DISPLAY");
      p.setProcessEnvironment(env);
      p.start(QStringLiteral(SYNERGY_CLI), command + QStringList{"--figure", "wire"});
      QVERIFY(p.waitForFinished(60000));
      const QString err = QString::fromUtf8(p.readAllStandardError());
      QCOMPARE(p.exitCode(), 2);
      QVERIFY2(err.contains("--figure: expected mannequin or skeleton, got 'wire'"), qPrintable(err));
      QVERIFY(!QFile::exists(dir.filePath("x.mp4")));
    }
    // --camera too is checked before anything else (its framing: test_crowd_view).
    for (const char* bad : {"side", "follow:", "follow:-1", "follow:x"}) {
      Run r = run_synergy({"render", scenario, "-o", dir.filePath("x.mp4"), "--camera", bad});
      QCOMPARE(r.code, 2);
      QVERIFY2(r.err.contains(QString("--camera: expected overview, orbit or follow:N (N an avatar's index), found \"") +
                              bad + "\""),
               qPrintable(r.err));
    }
    if (!qEnvironmentVariableIsEmpty("DISPLAY")) {
      Run r = run_synergy({"render", scenario, "-o", dir.filePath("x.mp4"), "--camera", "follow:2", "--duration", "0.2"});
      QCOMPARE(r.code, 1);
      QVERIFY2(r.err.contains("no avatar 2 to follow: the scenario has 2 (0 .. 1)"), qPrintable(r.err));
      QVERIFY(!QFile::exists(dir.filePath("x.mp4")));
      Run ok = run_synergy({"render", scenario, "-o", dir.filePath("y.mp4"), "--camera", "follow:1", "--duration", "0.2",
                            "--size", "320x180", "--overlay"});  // the overlay's text: test_bodies
      QCOMPARE(ok.code, 0);
      QVERIFY(QFile::exists(dir.filePath("y.mp4")));
    }
#endif
  }

  // synergy render --compare CLIP: a capture beside the model's synergies fitted to it, three
  // captured cycles long by default, both VAFs printed; a scenario or a camera with it is a
  // usage error, a missing clip an error naming it, and neither leaves a file.
  void renderCompareShowsAClipBesideItsFit() {
#ifndef SYNERGY_TEST_RENDER
    QSKIP("this build has no renderer (SYNERGY_BUILD_GUI=OFF)");
#else
    SYNERGY_REQUIRE_SHARED_DATA();
    if (qEnvironmentVariableIsEmpty("DISPLAY")) QSKIP("synergy render needs an X display (run under xvfb-run)");
    const QString clip = QString::fromStdString(synergy::test::bandai_dir() + "/dataset-1_walk_sad_001.bvh");
    QTemporaryDir dir;
    const QString video = dir.filePath("sad.mp4");
    Run r = run_synergy({"render", "--compare", clip, "-o", video, "--size", "320x180", "--fps", "10", "--json"});
    QVERIFY2(r.code == 0, qPrintable(r.err));
    const QJsonObject o = QJsonDocument::fromJson(r.out.toUtf8()).object();
    QCOMPARE(o["style"].toString(), QString("sad"));
    const double period = o["period_s"].toDouble();
    QVERIFY2(period > 0.8 && period < 2.0, qPrintable(r.out));  // a walking stride (sad: 1.66 s)
    QCOMPARE(o["frames"].toInt(), static_cast<int>(std::lround(3 * period * 10)));
    // The bundled model learned this clip: its own style and the fit explain it about as well.
    QVERIFY2(o["fit_vaf"].toDouble() > 0.9 && o["style_vaf"].toDouble() > 0.9, qPrintable(r.out));
    QVERIFY(o["fit_vaf"].toDouble() >= o["style_vaf"].toDouble() - 1e-9);  // least squares is never worse
    QVERIFY(QFileInfo(video).size() > 1000);
    // Readable text, and a label the model lacks: no style VAF, the fit still.
    Run text = run_synergy({"render", "--compare", clip, "--label", "moonwalk", "-o", dir.filePath("m.mp4"), "--size",
                            "320x180", "--duration", "0.5"});
    QVERIFY2(text.code == 0, qPrintable(text.err));
    QVERIFY2(text.out.contains("right: the model's sources and delays fitted to it, VAF 0.") &&
                 text.out.contains("the model's style \"moonwalk\": none in the model"),
             qPrintable(text.out));
    // Refusals.
    const QString scenario = QStringLiteral(SYNERGY_RESOURCES_DIR "/scenarios/follow-the-leader.json");
    Run both = run_synergy({"render", scenario, "--compare", clip, "-o", dir.filePath("x.mp4")});
    QCOMPARE(both.code, 2);
    QVERIFY2(both.err.contains("--compare renders a capture file, not a scenario: give one or the other"), qPrintable(both.err));
    Run camera = run_synergy({"render", "--compare", clip, "--camera", "orbit", "-o", dir.filePath("x.mp4")});
    QCOMPARE(camera.code, 2);
    QVERIFY2(camera.err.contains("--camera does not apply"), qPrintable(camera.err));
    Run overlay = run_synergy({"render", "--compare", clip, "--overlay", "-o", dir.filePath("x.mp4")});
    QCOMPARE(overlay.code, 2);
    QVERIFY2(overlay.err.contains("--overlay does not apply"), qPrintable(overlay.err));
    Run label = run_synergy({"render", scenario, "--label", "sad", "-o", dir.filePath("x.mp4")});
    QCOMPARE(label.code, 2);
    QVERIFY2(label.err.contains("--label names the clip of --compare"), qPrintable(label.err));
    Run missing = run_synergy({"render", "--compare", dir.filePath("none.bvh"), "-o", dir.filePath("x.mp4")});
    QCOMPARE(missing.code, 1);
    QVERIFY2(missing.err.contains(dir.filePath("none.bvh")), qPrintable(missing.err));
    QVERIFY(!QFile::exists(dir.filePath("x.mp4")));
#endif
  }

  // synergy render interrupted (SIGINT, as Ctrl-C) stops after the current frame and keeps what
  // it wrote as a finalised, playable file, says so and exits 130; a write that fails part-way
  // (a 64 KiB file-size limit: write(2) fails with EFBIG) leaves no new file and the older one as
  // it was, and says so.
  void renderInterruptedOrFailedLosesNothing() {
#ifndef SYNERGY_TEST_RENDER
    QSKIP("this build has no renderer (SYNERGY_BUILD_GUI=OFF)");
#else
    if (qEnvironmentVariableIsEmpty("DISPLAY")) QSKIP("synergy render needs an X display (run under xvfb-run)");
    const QString scenario = QStringLiteral(SYNERGY_RESOURCES_DIR "/scenarios/follow-the-leader.json");
    QTemporaryDir dir;
    const QString cut = dir.filePath("cut.mp4");
    QProcess p;
    p.start(QStringLiteral(SYNERGY_CLI),
            {"render", scenario, "-o", cut, "--size", "320x240", "--fps", "10", "--duration", "600"});
    QVERIFY(p.waitForStarted());
    QByteArray err;
    QElapsedTimer clock;
    clock.start();
    while (!err.contains("rendering frame 30 of 6000") && clock.elapsed() < 300000 && p.state() == QProcess::Running) {
      p.waitForReadyRead(1000);
      err += p.readAllStandardError();
    }
    QVERIFY2(err.contains("rendering frame 30 of 6000"), err.constData());
    QVERIFY(::kill(static_cast<pid_t>(p.processId()), SIGINT) == 0);
    QVERIFY(p.waitForFinished(120000));
    err += p.readAllStandardError();
    QCOMPARE(p.exitStatus(), QProcess::NormalExit);
    QCOMPARE(p.exitCode(), 130);
    const QRegularExpression said(QRegularExpression::escape(cut) +
                                  ": interrupted after (\\d+) of 6000 frames; kept as a finalised, playable video\n");
    const QRegularExpressionMatch m = said.match(QString::fromUtf8(err));
    QVERIFY2(m.hasMatch(), err.constData());
    const int kept = m.captured(1).toInt();
    QVERIFY2(kept >= 30 && kept < 6000, qPrintable(QString::number(kept)));
    QVERIFY(QFile::exists(cut));
    QVERIFY(!QFile::exists(dir.filePath(".cut.partial.mp4")));
    const QString ffprobe = QStandardPaths::findExecutable("ffprobe");
    if (!ffprobe.isEmpty()) {  // decoded to the end by another program: every frame kept is there
      QProcess probe;
      probe.start(ffprobe, {"-v", "error", "-count_frames", "-select_streams", "v:0", "-show_entries",
                            "stream=nb_read_frames", "-of", "csv=p=0", cut});
      QVERIFY(probe.waitForFinished(60000));
      QCOMPARE(probe.exitCode(), 0);
      QCOMPARE(QString::fromUtf8(probe.readAllStandardOutput()).trimmed().toInt(), kept);
    }

    // The file-size limit: the writer fails part-way, the file does not read back, it is removed.
    const QString full = dir.filePath("full.mkv");
    {
      QFile old(full);
      QVERIFY(old.open(QIODevice::WriteOnly));
      old.write("an older video");
    }
    QProcess limited;
    limited.setChildProcessModifier([] {
      ::signal(SIGXFSZ, SIG_IGN);
      const rlimit limit{64 * 1024, 64 * 1024};
      ::setrlimit(RLIMIT_FSIZE, &limit);
    });
    limited.start(QStringLiteral(SYNERGY_CLI),
                  {"render", scenario, "-o", full, "--size", "320x240", "--fps", "10", "--duration", "3"});
    QVERIFY(limited.waitForFinished(300000));
    const QString lerr = QString::fromUtf8(limited.readAllStandardError());
    QCOMPARE(limited.exitStatus(), QProcess::NormalExit);
    QVERIFY2(limited.exitCode() == 1, qPrintable(lerr));
    QVERIFY2(lerr.contains(QRegularExpression("synergy render: " + QRegularExpression::escape(full) +
                                              ": the video could not be written \\(.+; disk full\\?\\); no file was kept\n$")),
             qPrintable(lerr));
    QFile old(full);
    QVERIFY(old.open(QIODevice::ReadOnly));
    QCOMPARE(old.readAll(), QByteArray("an older video"));
    QVERIFY(!QFile::exists(dir.filePath(".full.partial.mkv")));
#endif
  }

  // An installed synergy (<prefix>/bin/synergy) takes its default model from
  // <prefix>/share/synergy-studio, whatever the prefix, and SYNERGY_RESOURCES_DIR overrides it.
  void resourcesFromInstallPrefix() {
    QTemporaryDir prefix;
    QVERIFY(QDir(prefix.path()).mkpath("bin") && QDir(prefix.path()).mkpath("share/synergy-studio/models"));
    const QString exe = prefix.path() + "/bin/synergy";
    const QString model = prefix.path() + "/share/synergy-studio/models/default.synergy.json";
    QVERIFY(QFile::copy(QStringLiteral(SYNERGY_CLI), exe));
    QVERIFY(QFile::copy(QStringLiteral(SYNERGY_RESOURCES_DIR "/models/default.synergy.json"), model));
    const QString scenario = QStringLiteral(SYNERGY_RESOURCES_DIR "/scenarios/meeting-emotions.json");
    const QStringList args{"simulate", scenario, "--duration", "0.1", "--json"};
    auto model_used = [&](const QString& resources_env) {
      QProcess p;
      QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
      env.remove("SYNERGY_RESOURCES_DIR");
      if (!resources_env.isEmpty()) env.insert("SYNERGY_RESOURCES_DIR", resources_env);
      p.setProcessEnvironment(env);
      p.start(exe, args);
      if (!p.waitForFinished(120000) || p.exitCode() != 0) return QString("failed: ") + p.readAllStandardError();
      return QJsonDocument::fromJson(p.readAllStandardOutput()).object()["model"].toString();
    };
    QCOMPARE(QFileInfo(model_used({})).canonicalFilePath(), QFileInfo(model).canonicalFilePath());
    QCOMPARE(model_used(QStringLiteral(SYNERGY_RESOURCES_DIR)),
             QStringLiteral(SYNERGY_RESOURCES_DIR "/models/default.synergy.json"));
  }
};

QTEST_GUILESS_MAIN(TestCli)
#include "test_cli.moc"
