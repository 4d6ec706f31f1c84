// Model files: round trip, validation messages, atomic saves, and the bundled default model
// (re-learned from the shared clips when they are present).
#include <QTemporaryDir>
#include <QtTest>
#include <algorithm>
#include <deque>
#include <filesystem>

#include "model/model.h"
#include "synergy/anechoic.h"
#include "synergy/learn.h"
#include "test_support.h"
#include "util/file_io.h"
#include "util/sha256.h"

using namespace synergy;

namespace {

std::string default_model_path() { return SYNERGY_RESOURCES_DIR "/models/default.synergy.json"; }

// The files the default model is learned from (resources/models/README.md).
std::vector<std::string> default_inputs() {
  std::vector<std::string> files = test::bandai_clips("dataset-1_walk_");
  for (const auto& f : test::bandai_clips("dataset-2_walk-turn-")) files.push_back(f);
  return files;
}

// The default inputs learnt with these parameters, once per test run (learning takes seconds).
const Model& learnt(const LearnParameters& p) {
  static std::deque<std::pair<LearnParameters, Model>> done;  // references stay valid
  for (const auto& [q, m] : done)
    if (q == p) return m;
  LearnOptions o;
  o.parameters = p;
  done.emplace_back(p, learn_model(default_inputs(), o));
  return done.back().second;
}

std::string replace_once(std::string s, const std::string& from, const std::string& to) {
  const size_t k = s.find(from);
  if (k == std::string::npos) throw std::runtime_error("fixture: '" + from + "' not found");
  return s.replace(k, from.size(), to);
}

// The 1-based line of the first `what` in `text`.
int line_of(const std::string& text, const std::string& what) {
  const size_t k = text.find(what);
  if (k == std::string::npos) throw std::runtime_error("fixture: '" + what + "' not found");
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(k), '\n'));
}

std::string tiny_model_path() { return test::test_data_dir() + "/bad/models/tiny.synergy.json"; }

std::string model_message(const std::string& text) {
  try {
    model_from_json(text, "t.json");
  } catch (const ModelError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

class TestModel : public QObject {
  Q_OBJECT
 private Q_SLOTS:
  void sha256KnownVectors() {
    QCOMPARE(sha256_hex(""), std::string("e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855"));
    QCOMPARE(sha256_hex("abc"), std::string("ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"));
    QCOMPARE(sha256_hex(std::string(1000000, 'a')),
             std::string("cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0"));
    QCOMPARE(sha256_hex(std::string(56, 'x')).size(), size_t(64));  // padding across a block
  }

  void bundledModelLoads() {
    const Model m = load_model(default_model_path());
    QCOMPARE(m.source_count(), 3);
    QCOMPARE(m.signal_count(), 64);
    QCOMPARE(m.sample_count(), 100);
    QCOMPARE(m.styles.size(), size_t(17));
    for (const char* s : {"normal", "sad", "happy", "angry", "turn-left", "turn-right"})
      QVERIFY2(m.find_style(s) >= 0, s);
    QVERIFY(m.vaf >= 0.96);  // the paper's "> 96 %" with three sources
    QVERIFY(m.styles[m.find_style("turn-left")].turn_deg_per_cycle > 15);
    QVERIFY(m.styles[m.find_style("turn-right")].turn_deg_per_cycle < -15);
    QCOMPARE(m.inputs.size(), size_t(21));
    QCOMPARE(m.software_version.empty(), false);
    QCOMPARE(m.skeleton.joints[m.pelvis].name, std::string("Hips"));
    // The motion data's credit and licence (CC BY-NC 4.0 asks for it with what is made from it).
    QCOMPARE(m.data_attribution,
             std::string("Motion data: Bandai Namco Research Motion Dataset, Bandai Namco Research Inc., CC BY-NC 4.0."));
  }

  void roundTripIsExact() {
    const Model a = load_model(default_model_path());
    const std::string text = model_to_json(a);
    const Model b = model_from_json(text, "again.json");
    QCOMPARE(model_to_json(b), text);
    QCOMPARE(b.data_attribution, a.data_attribution);
    QVERIFY(a.sources == b.sources);
    QVERIFY(a.delays == b.delays);
    QVERIFY(a.styles[3].weights == b.styles[3].weights);
  }

  // A style's direction of travel (StyleModel::travel_deg) is written only where it is not
  // forwards, and read back; a file without it walks forwards.
  void travelDirectionRoundTrips() {
    Model a = load_model(default_model_path());
    QCOMPARE(a.styles[0].travel_deg, 0.0);
    QVERIFY(model_to_json(a).find("travel_deg") == std::string::npos);
    a.styles[1].travel_deg = 180;
    const std::string text = model_to_json(a);
    const Model b = model_from_json(text, "back.json");
    QCOMPARE(b.styles[1].travel_deg, 180.0);
    QCOMPARE(b.styles[0].travel_deg, 0.0);
    const std::string bad = replace_once(text, "\"travel_deg\": 180.0", "\"travel_deg\": 270");
    QVERIFY(bad != text);
    try {
      model_from_json(bad, "m.json");
      QFAIL("no error");
    } catch (const ModelError& e) {
      QVERIFY2(std::string(e.what()).rfind("m.json: styles[1].travel_deg: expected a number in -180 .. 180, found 270", 0) == 0,
               e.what());
    }
  }

  // A style's role (StyleRole): a file without it takes the role the name suggests (the
  // bundled model's curved walks turn); a role set is written and read back; an unknown one is
  // an error naming the field.
  void rolesRoundTrip() {
    Model a = load_model(default_model_path());
    QVERIFY(a.find_role(StyleRole::turn_left) == a.find_style("turn-left"));
    QVERIFY(a.find_role(StyleRole::turn_right) == a.find_style("turn-right"));
    QVERIFY(a.styles[static_cast<size_t>(a.find_style("normal"))].role == StyleRole::straight);
    QVERIFY(default_role("turn-left-happy") == StyleRole::turn_left);
    QVERIFY(default_role("turn-leftish") == StyleRole::straight);
    a.styles[0].role = StyleRole::turn_right;
    const std::string text = model_to_json(a);
    const Model b = model_from_json(text, "roles.json");
    QVERIFY(b.styles[0].role == StyleRole::turn_right);
    QCOMPARE(b.find_role(StyleRole::turn_right), 0);
    const std::string bad = replace_once(text, "\"role\": \"turn-right\"", "\"role\": \"sideways\"");
    QVERIFY(bad != text);
    try {
      model_from_json(bad, "m.json");
      QFAIL("no error");
    } catch (const ModelError& e) {
      QVERIFY2(std::string(e.what()).rfind("m.json: styles[0].role: expected", 0) == 0, e.what());
      QVERIFY2(std::string(e.what()).find("sideways") != std::string::npos, e.what());
    }
  }

  void validationNamesTheField_data() {
    QTest::addColumn<QString>("from");
    QTest::addColumn<QString>("to");
    QTest::addColumn<QString>("message");
    QTest::newRow("format") << "\"format\": \"synergy-model\"" << "\"format\": \"other\""
                            << "m.json: format: expected \"synergy-model\", found \"other\"";
    QTest::newRow("newer") << "\"version\": 1," << "\"version\": 7,"
                           << "m.json: version: expected at most 1 (the newest version this program reads), "
                              "found 7; update Synergy Studio";
    QTest::newRow("missing") << "\"styles\":" << "\"stiles\":" << "m.json: styles: expected an array, found nothing";
    QTest::newRow("type") << "\"samples\": 100" << "\"samples\": \"many\""
                          << "m.json: samples: expected an integer in 8 .. 100000, found \"many\"";
    QTest::newRow("joint") << "\"joint\": \"Spine\"" << "\"joint\": \"Tail\""
                           << "m.json: signals[3].joint: expected the name of a joint of the skeleton, found \"Tail\"";
    // The value is the file's first frequency with 99 before it.
    QTest::newRow("range") << "\"frequency_hz\": " << "\"frequency_hz\": 99"
                           << "m.json: styles[0].frequency_hz: expected a number in 0.05 .. 20, found 99";
    QTest::newRow("json") << "{" << "[" << "m.json:2: not valid JSON: syntax error while parsing array";
    // Found by fuzz_model in CI: a number too large for a double threw past the parser's catch.
    // The line is found from the number.
    QTest::newRow("overflow") << "\"frequency_hz\": " << "\"frequency_hz\": 1e99999"
                              << "m.json:LINE: not valid JSON: number overflow parsing '1e99999";
  }

  void validationNamesTheField() {
    QFETCH(QString, from);
    QFETCH(QString, to);
    QFETCH(QString, message);
    const std::string text = read_text_file(default_model_path());
    const std::string bad = replace_once(text, from.toStdString(), to.toStdString());
    const std::string expected =
        message.replace("LINE", QString::number(line_of(text, from.toStdString()))).toStdString();
    try {
      model_from_json(bad, "m.json");
      QFAIL("no error");
    } catch (const ModelError& e) {
      QVERIFY2(std::string(e.what()).rfind(expected, 0) == 0, e.what());
    }
  }

  void wrongMatrixSizeIsReported() {
    Model m = load_model(default_model_path());
    m.styles[2].weights.conservativeResize(63, 3);
    const std::string text = model_to_json(m);
    try {
      model_from_json(text, "m.json");
      QFAIL("no error");
    } catch (const ModelError& e) {
      QCOMPARE(std::string(e.what()), std::string("m.json: styles[2].weights: expected 64 rows, found 63"));
    }
  }

  // tests/data/bad/models (make_bad_models.py): each malformed file gives its exact message.
  void badModelFilesGiveTheirMessage() {
    const std::string dir = test::test_data_dir() + "/bad/models/";
    const Model tiny = load_model(dir + "tiny.synergy.json");
    QCOMPARE(tiny.signal_count(), 4);
    QCOMPARE(tiny.source_count(), 1);
    auto message = [&](const std::string& name) -> std::string {
      try {
        load_model(dir + name);
      } catch (const std::runtime_error& e) {
        return std::string(e.what()).substr(dir.size());
      }
      return "(no error)";
    };
    const std::pair<const char*, const char*> cases[] = {
        {"wrong_format.json", "wrong_format.json: format: expected \"synergy-model\", found \"synergy-scenario\""},
        {"newer_version.json",
         "newer_version.json: version: expected at most 1 (the newest version this program reads), found 2; "
         "update Synergy Studio"},
        {"samples_string.json", "samples_string.json: samples: expected an integer in 8 .. 100000, found \"8\""},
        {"samples_absurd.json", "samples_absurd.json: samples: expected an integer in 8 .. 100000, found 2000000000"},
        {"sources_mismatch.json", "sources_mismatch.json: sources[0]: expected 8 values, found 7"},
        // The delays' range allows 1e-9 of rounding either side.
        {"delay_out_of_range.json",
         "delay_out_of_range.json: delays[1][0]: expected a number in -0.500000001 .. 0.500000001, found 3.5"},
        {"frequency_zero.json", "frequency_zero.json: styles[0].frequency_hz: expected a number in 0.05 .. 20, found 0"},
        {"unknown_pelvis.json",
         "unknown_pelvis.json: skeleton.pelvis: expected the name of a joint of the skeleton, found \"chest\""},
        {"parent_forward.json",
         "parent_forward.json: skeleton.joints[1].parent: expected the index of an earlier joint (0), found 2"},
        {"not_unit_quaternion.json",
         "not_unit_quaternion.json: reference_rotations[0]: expected a unit quaternion [w, x, y, z], found one of "
         "length 0.5"},
        {"no_styles.json", "no_styles.json: styles: expected at least one style, found none"},
        {"weights_null.json", "weights_null.json: styles[0].weights[2]: expected 1 value, found null"},
        {"too_many_sources.json", "too_many_sources.json: sources: expected 1 to 64 sources, found 65"},
        {"absent.json", "absent.json: cannot open: No such file or directory"},
    };
    for (const auto& [name, expected] : cases) QCOMPARE(message(name), std::string(expected));
    // Not JSON: "file:line: not valid JSON: " and the parser's words; the line is where it stopped
    // (the end of the truncated files, their last line).
    const auto last_line = [&](const char* name) {
      const std::string text = read_text_file(dir + name);
      return 1 + static_cast<int>(std::count(text.begin(), text.end(), '\n'));
    };
    const std::pair<const char*, int> not_json[] = {
        {"truncated_skeleton.json", last_line("truncated_skeleton.json")},
        {"truncated_styles.json", last_line("truncated_styles.json")},
        {"non_utf8_name.json", line_of(read_text_file(dir + "non_utf8_name.json"), "\"lf\xff")},
    };
    for (const auto& [name, line] : not_json) {
      const std::string prefix = std::string(name) + ":" + std::to_string(line) + ": not valid JSON: ";
      QVERIFY2(message(name).rfind(prefix, 0) == 0, (message(name) + " does not start with " + prefix).c_str());
    }
    // A directory where the file should be.
    QCOMPARE(message(""), std::string(": is a directory, not a file"));
  }

  // One message style (util/json_fields.h), each rule on the tiny model: "file: field: expected
  // E, found F", the field's path, numbers as a person writes them, the value found as JSON
  // writes it (strings quoted, 8.0 where an integer was expected), "nothing" for a missing field.
  void fieldMessagesSayWhatWasExpectedAndFound_data() {
    QTest::addColumn<QString>("from");
    QTest::addColumn<QString>("to");
    QTest::addColumn<QString>("message");
    QTest::newRow("number out of range") << "\"frequency_hz\": 1.0" << "\"frequency_hz\": 7000"
                                         << "t.json: styles[0].frequency_hz: expected a number in 0.05 .. 20, found 7000";
    QTest::newRow("fraction out of range") << "\"delay_window\": 0.5" << "\"delay_window\": 0.75"
                                           << "t.json: provenance.parameters.delay_window: expected a number in 0 .. "
                                              "0.5, found 0.75";
    QTest::newRow("integer out of range") << "\"up_axis\": 1" << "\"up_axis\": 3"
                                          << "t.json: skeleton.up_axis: expected an integer in 0 .. 2, found 3";
    QTest::newRow("string for a number") << "\"samples\": 8" << "\"samples\": \"8\""
                                         << "t.json: samples: expected an integer in 8 .. 100000, found \"8\"";
    QTest::newRow("fraction for an integer") << "\"samples\": 8" << "\"samples\": 8.0"
                                             << "t.json: samples: expected an integer in 8 .. 100000, found 8.0";
    QTest::newRow("null for a number") << "\"hip_height\": 90.0" << "\"hip_height\": null"
                                       << "t.json: skeleton.hip_height: expected a number in 1e-9 .. 1e9, found null";
    QTest::newRow("array for an integer") << "\"up_axis\": 1" << "\"up_axis\": [1, 2]"
                                          << "t.json: skeleton.up_axis: expected an integer in 0 .. 2, found [1, 2]";
    QTest::newRow("number for a string") << "\"pelvis\": \"hips\"" << "\"pelvis\": 3"
                                         << "t.json: skeleton.pelvis: expected a string, found 3";
    QTest::newRow("string for a boolean") << "\"per_cycle\": false" << "\"per_cycle\": \"no\""
                                          << "t.json: provenance.parameters.per_cycle: expected true or false, found \"no\"";
    QTest::newRow("missing number") << "\"speed\": 100.0," << ""
                                    << "t.json: styles[0].speed: expected a number in 0 .. 1e9, found nothing";
    QTest::newRow("missing object") << "\"provenance\":" << "\"origin\":"
                                    << "t.json: provenance: expected an object, found nothing";
    QTest::newRow("not one of the names") << "\"Xrotation\"" << "\"Wrotation\""
                                          << "t.json: skeleton.joints[0].channels[4]: expected \"Xposition\", "
                                             "\"Yposition\", \"Zposition\", \"Xrotation\", \"Yrotation\" or "
                                             "\"Zrotation\", found \"Wrotation\"";
    QTest::newRow("wrong count") << "\"reference_rotations\": [" << "\"reference_rotations\": [[1, 0, 0, 0],"
                                 << "t.json: reference_rotations: expected 1 rotation (one per rotating joint), found 2";
    QTest::newRow("duplicate name") << "\"name\": \"rfoot\"" << "\"name\": \"lfoot\""
                                    << "t.json: skeleton.joints[2].name: expected a name no other joint has, found "
                                       "\"lfoot\", the name of joints[1]";
  }

  void fieldMessagesSayWhatWasExpectedAndFound() {
    QFETCH(QString, from);
    QFETCH(QString, to);
    QFETCH(QString, message);
    const std::string text = read_text_file(tiny_model_path());
    QCOMPARE(model_message(replace_once(text, from.toStdString(), to.toStdString())), message.toStdString());
  }

  // Text that is not JSON is named with the line the parser stopped on; a top level that is no
  // object is described.
  void notJsonGivesTheLine() {
    const std::string text = read_text_file(tiny_model_path());
    const std::string prefix = "t.json:" + std::to_string(line_of(text, "\"samples\": 8,")) + ": not valid JSON: ";
    const std::string m = model_message(replace_once(text, "\"samples\": 8,", "\"samples\": 8,,"));
    QVERIFY2(m.rfind(prefix, 0) == 0, m.c_str());
    QCOMPARE(model_message("[1, 2, 3]"), std::string("t.json: expected a JSON object, found [1, 2, 3]"));
    QVERIFY2(model_message("").rfind("t.json:1: not valid JSON: ", 0) == 0, model_message("").c_str());
  }

  // The walker does not refuse members it does not know: a file of a later program that adds
  // one (as "balance_styles" was added to format version 1) still loads here.
  void unknownMembersAreIgnored() {
    const std::string text = read_text_file(tiny_model_path());
    const Model with = model_from_json(
        replace_once(text, "\"samples\": 8,", "\"samples\": 8, \"comment\": {\"by\": \"hand\"},"), "t.json");
    QCOMPARE(model_to_json(with), model_to_json(model_from_json(text, "t.json")));
  }

  // A progress callback returning false stops learning with Cancelled (util/error.h), at once
  // or from inside the fit.
  void learningIsCancelledByType() {
    SYNERGY_REQUIRE_SHARED_DATA();
    const std::vector<std::string> files = test::bandai_clips("dataset-1_walk_normal_00");
    QVERIFY(!files.empty());
    QVERIFY_THROWS_EXCEPTION(Cancelled, learn_model(files, {}, [](double) { return false; }));
    int calls = 0;
    QVERIFY_THROWS_EXCEPTION(Cancelled, learn_model(files, {}, [&](double) { return ++calls < 3; }));
    QCOMPARE(calls, 3);
  }

  void saveIsAtomic() {
    const QTemporaryDir temp;  // unique per run: checkouts running this test at once do not meet
    QVERIFY(temp.isValid());
    const std::string dir = temp.path().toStdString();
    const std::string path = dir + "/m.synergy.json";
    const Model m = load_model(default_model_path());
    save_model(m, path);
    QCOMPARE(read_text_file(path), model_to_json(m));
    // A save that cannot complete leaves the old file as it was and no temporary behind.
    std::filesystem::create_directories(dir + "/blocker.synergy.json");  // a directory in the way
    QVERIFY_THROWS_EXCEPTION(std::runtime_error, save_model(m, dir + "/blocker.synergy.json"));
    QCOMPARE(read_text_file(path), model_to_json(m));
    int entries = 0;
    for (const auto& e : std::filesystem::directory_iterator(dir)) {
      ++entries;
      QVERIFY2(e.path().filename().string().find(".tmp-") == std::string::npos, e.path().c_str());
    }
    QCOMPARE(entries, 2);
  }

  void defaultModelIsReproducible() {
    SYNERGY_REQUIRE_SHARED_DATA();
    const Model bundled = load_model(default_model_path());
    const std::vector<std::string> files = default_inputs();
    QCOMPARE(files.size(), bundled.inputs.size());
    for (size_t i = 0; i < files.size(); ++i) {
      QCOMPARE(file_name_of(files[i]), bundled.inputs[i].name);
      QCOMPARE(sha256_hex(read_text_file(files[i])), bundled.inputs[i].sha256);
    }
    // Learnt with the parameters the bundled model records (its provenance), as
    // resources/models/README.md says it was made.
    const Model& again = learnt(bundled.parameters);
    // What does not depend on the optimiser matches exactly: styles, their files, frequencies,
    // means, the reference rotations and the baselines.
    QCOMPARE(again.styles.size(), bundled.styles.size());
    for (size_t s = 0; s < again.styles.size(); ++s) {
      QCOMPARE(again.styles[s].name, bundled.styles[s].name);
      QVERIFY(again.styles[s].files == bundled.styles[s].files);
      QVERIFY(std::abs(again.styles[s].frequency_hz - bundled.styles[s].frequency_hz) < 1e-9);
      QVERIFY((again.styles[s].means - bundled.styles[s].means).cwiseAbs().maxCoeff() < 1e-9);
      // The demixing has several optima of nearly equal fit (a different build may settle in
      // another): each style's fit matches within a tolerance.
      QVERIFY2(std::abs(again.styles[s].vaf - bundled.styles[s].vaf) < 0.03, again.styles[s].name.c_str());
    }
    for (size_t k = 0; k < again.reference_rotations.size(); ++k)
      QVERIFY(again.reference_rotations[k].angularDistance(bundled.reference_rotations[k]) < 1e-9);
    for (size_t k = 0; k < bundled.vaf_table.pca.size(); ++k)
      QVERIFY(std::abs(again.vaf_table.pca[k] - bundled.vaf_table.pca[k]) < 1e-9);
    // The optima that a small change of the data or the rounding reaches lie within 0.005 of
    // each other in VAF (docs/learning.md, Stability).
    QVERIFY2(std::abs(again.vaf - bundled.vaf) < 0.005,
             qPrintable(QString("VAF %1 vs bundled %2").arg(again.vaf).arg(bundled.vaf)));
  }

  // Sources limited to the harmonics holding 99.99 % of their variance (the default,
  // LearnParameters::harmonic_energy): the same fit before the limit, the limited sources hold
  // nothing above their harmonics, the weights refitted cost at most 0.002 of VAF on the
  // bundled model's data, and the model file keeps the harmonics.
  void sourcesKeepTheirHarmonics() {
    SYNERGY_REQUIRE_SHARED_DATA();
    LearnParameters p;
    p.balance_styles = true;  // as the bundled model
    const Model& limited = learnt(p);
    p.harmonic_energy = 0;
    const Model& full = learnt(p);
    QVERIFY(full.source_harmonics.empty());
    QCOMPARE(limited.source_harmonics.size(), size_t{3});
    QCOMPARE(limited.vaf_unlimited, full.vaf);
    qInfo("harmonics %d, %d, %d; VAF %.4f limited, %.4f not", limited.source_harmonics[0], limited.source_harmonics[1],
          limited.source_harmonics[2], limited.vaf, full.vaf);
    QVERIFY(limited.vaf > full.vaf - 0.002);
    for (int j = 0; j < 3; ++j) {
      const int h = limited.source_harmonics[static_cast<size_t>(j)];
      QVERIFY(h >= 1 && h < limited.sample_count() / 2);
      QCOMPARE(h, harmonics_holding(full.sources.col(j), 0.9999));
      const Eigen::VectorXd s = limited.sources.col(j);
      QVERIFY((through_harmonics(s, h) - s).cwiseAbs().maxCoeff() < 1e-9);
      QVERIFY(std::abs(s.squaredNorm() / s.size() - 1) < 1e-9);  // unit RMS
    }
    const Model again = model_from_json(model_to_json(limited), "limited.json");
    QVERIFY(again.source_harmonics == limited.source_harmonics);
    QCOMPARE(again.vaf_unlimited, limited.vaf_unlimited);
    QCOMPARE(again.parameters.harmonic_energy, 0.9999);
  }

  // --balance-styles (docs/learning.md; the bundled model is learnt so): with every style counted
  // equally the worst-fitted style is fitted better, at little cost to the pooled fit.
  void balancedFitLiftsTheWorstStyle() {
    SYNERGY_REQUIRE_SHARED_DATA();
    LearnParameters p;
    const Model& pooled = learnt(p);
    p.balance_styles = true;
    const Model& balanced = learnt(p);
    auto worst = [](const Model& m) {
      double w = 1;
      for (const auto& s : m.styles) w = std::min(w, s.vaf);
      return w;
    };
    const QString msg = QString("worst style %1 balanced, %2 pooled; VAF %3 balanced, %4 pooled")
                            .arg(worst(balanced))
                            .arg(worst(pooled))
                            .arg(balanced.vaf)
                            .arg(pooled.vaf);
    qInfo("%s", qPrintable(msg));
    QVERIFY2(worst(balanced) > worst(pooled) + 0.01, qPrintable(msg));
    QVERIFY2(balanced.vaf > pooled.vaf - 0.01, qPrintable(msg));
    QVERIFY(balanced.parameters.balance_styles && !pooled.parameters.balance_styles);
  }
};

QTEST_GUILESS_MAIN(TestModel)
#include "test_model.moc"
