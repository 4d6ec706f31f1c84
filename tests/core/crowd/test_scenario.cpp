// Scenario files: the bundled ones load; bad ones give the exact "file: field: expected E, found F".
#include <QtTest>
#include <filesystem>

#include "crowd/simulation.h"
#include "test_support.h"

using namespace synergy;

namespace {
std::string bad(const char* name) { return synergy::test::test_data_dir() + "/bad/scenarios/" + name; }
std::string message_of(const std::string& path) {
  try {
    load_scenario(path);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "(no error)";
}
std::string text_message(const std::string& text) {
  try {
    scenario_from_json(text, "s.json");
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "(no error)";
}
// A small valid scenario for the message tests to break.
const std::string kOne = R"({"format": "synergy-scenario", "version": 1, "seed": 3, "give_way": true,
  "avatars": [{"start": [0, 0], "goal": [5, 0], "scale": 1}, {"start": [0, 2], "follow": {"leader": 0}}],
  "couplings": [{"group": 0, "mode": "leader", "leader": 0}],
  "emotions": [{"from": "normal", "to": "sad", "among": "all"}]})";
std::string replace_once(std::string s, const std::string& from, const std::string& to) {
  const size_t k = s.find(from);
  if (k == std::string::npos) throw std::runtime_error("fixture: '" + from + "' not found");
  return s.replace(k, from.size(), to);
}
}  // namespace

class TestScenario : public QObject {
  Q_OBJECT
 private Q_SLOTS:
  void bundledScenariosLoad() {
    for (const char* name : {"lockstep-crowd", "follow-the-leader", "meeting-emotions", "crossing-groups", "circle-swap",
                             "plaza", "corridor", "bottleneck"}) {
      const Scenario s = load_scenario(std::string(SYNERGY_RESOURCES_DIR "/scenarios/") + name + ".json");
      QCOMPARE(s.name, std::string(name));
      QVERIFY(!s.avatars.empty());
    }
    // The two with walls: a 4 m wide corridor of 2 x 40, and 60 before a 1.2 m door.
    const std::string dir = SYNERGY_RESOURCES_DIR "/scenarios/";
    const Scenario corridor = load_scenario(dir + "corridor.json");
    QCOMPARE(corridor.avatars.size(), size_t(80));
    QCOMPARE(corridor.walls.size(), size_t(2));
    QCOMPARE((corridor.walls[1].from_m - corridor.walls[0].from_m).norm(), 4.0);
    QCOMPARE((corridor.walls[0].to_m - corridor.walls[0].from_m).norm(), 30.0);
    QVERIFY(*corridor.navigation == Navigation::planner);
    const Scenario bottleneck = load_scenario(dir + "bottleneck.json");
    QCOMPARE(bottleneck.avatars.size(), size_t(60));
    QCOMPARE(bottleneck.walls.size(), size_t(2));
    QCOMPARE((bottleneck.walls[1].from_m - bottleneck.walls[0].to_m).norm(), 1.2);
    QVERIFY(*bottleneck.navigation == Navigation::planner);
  }

  void couplingPhaseGainAndSpeedFields() {
    const std::string ok = R"({"format": "synergy-scenario", "version": 1, "avatars": [{"start": [0, 0]}],
      "speed_control": false, "speed_min": 0.5, "give_way": false, "reciprocal_sides": false,
      "couplings": [{"group": 0, "strength": 1.0, "phase_gain": 0.4}]})";
    const Scenario s = scenario_from_json(ok, "s.json");
    QCOMPARE(s.couplings.at(0).phase_gain, 0.4);
    QCOMPARE(s.speed_control.value_or(true), false);
    QCOMPARE(s.speed_min.value_or(0), 0.5);
    QCOMPARE(s.give_way.value_or(true), false);
    QCOMPARE(s.reciprocal_sides.value_or(true), false);
    QVERIFY(!load_scenario(SYNERGY_RESOURCES_DIR "/scenarios/meeting-emotions.json").give_way);  // unset: the default
    QCOMPARE(load_scenario(SYNERGY_RESOURCES_DIR "/scenarios/lockstep-crowd.json").couplings.at(0).phase_gain, 0.4);
    std::string bad_gain = ok;
    bad_gain.replace(bad_gain.find("0.4"), 3, "0.9");
    try {
      scenario_from_json(bad_gain, "s.json");
      QFAIL("no error");
    } catch (const ScenarioError& e) {
      QCOMPARE(std::string(e.what()), std::string("s.json: couplings[0].phase_gain: expected a number in 0 .. 0.5, found 0.9"));
    }
  }

  void badFieldsAreNamed() {
    QCOMPARE(message_of(bad("crossing.json")), bad("crossing.json") + ": avatars[3].goal: expected [x, y], found [5]");
    QCOMPARE(message_of(bad("bad_scale.json")), bad("bad_scale.json") + ": avatars[0].scale: expected a number in 0.2 .. 5, found -1");
    QCOMPARE(message_of(bad("bad_mode.json")),
             bad("bad_mode.json") + ": couplings[0].mode: expected \"symmetric\" or \"leader\", found \"sideways\"");
    QCOMPARE(message_of(bad("bad_leader.json")),
             bad("bad_leader.json") + ": avatars[0].follow.leader: expected an avatar's index (0 .. 0), found 4");
    QCOMPARE(message_of(bad("not_scenario.json")), bad("not_scenario.json") + ": format: expected \"synergy-scenario\", found " +
                                                       "\"synergy-model\"");
    QVERIFY2(message_of(bad("truncated.json")).rfind(bad("truncated.json") + ":1: not valid JSON: ", 0) == 0,
             message_of(bad("truncated.json")).c_str());
    // A number too large for a double (nlohmann's out_of_range 406, not a parse_error).
    QVERIFY2(message_of(bad("number_overflow.json")).rfind(bad("number_overflow.json") + ":1: not valid JSON: number overflow", 0) == 0,
             message_of(bad("number_overflow.json")).c_str());
    QCOMPARE(message_of(bad("absent.json")), bad("absent.json") + ": cannot open: No such file or directory");
    // The user-settable parameters outside their documented ranges (docs/robustness.md).
    QCOMPARE(message_of(bad("bad_dt.json")), bad("bad_dt.json") + ": dt_s: expected a number in 0.0001 .. 0.1, found 0.5");
    QCOMPARE(message_of(bad("bad_alpha.json")), bad("bad_alpha.json") + ": alpha: expected a number in 0 .. 100, found 1000");
    QCOMPARE(message_of(bad("bad_speed.json")), bad("bad_speed.json") + ": avatars[0].speed: expected a number in 0.2 .. 5, found 0");
    // A few bytes must not ask for 1e9 goals (16 GB): refused before anything is allocated.
    QCOMPARE(message_of(bad("plaza_goals_absurd.json")),
             bad("plaza_goals_absurd.json") +
                 ": generator.goals: expected at most 10000000 goals in all (avatars x goals), found 1000000 x 1000 = "
                 "1000000000");
  }

  void unknownStyleIsNamedWhenTheSimulationIsBuilt() {
    const Model m = load_model(SYNERGY_RESOURCES_DIR "/models/default.synergy.json");
    const Scenario s = load_scenario(bad("unknown_style.json"));
    std::string have;
    for (const auto& st : m.styles) have += (have.empty() ? "" : ", ") + st.name;
    try {
      std::vector<PhaseMaps> maps = train_maps(m, style_mix(m, 0));
      Simulation sim(m, s, maps);
      QFAIL("no error");
    } catch (const ScenarioError& e) {
      QCOMPARE(std::string(e.what()), bad("unknown_style.json") + ": avatars[0].style: expected a style of the model (" +
                                           have + "), found \"moonwalk\" (the bundled showcase scenario walks any model's own styles)");
    }
  }

  void circleSwapGeneratorAndAvatarCount() {
    const Scenario s = circle_swap_scenario(100);
    QCOMPARE(static_cast<int>(s.avatars.size()), 100);
    for (const auto& a : s.avatars) QVERIFY((a.goals_m[0] + a.start_m).norm() < 1e-9);
    const Scenario t = with_avatar_count(s, 1000, "x.json");
    QCOMPARE(static_cast<int>(t.avatars.size()), 1000);
    QVERIFY(t.duration_s > s.duration_s);
    Scenario plaza;
    plaza.generator = ScenarioGenerator{"plaza", 10, 1.5, 40, 1000, {"normal"}};
    try {
      with_avatar_count(plaza, 1000000, "plaza.json");
      QFAIL("no error");
    } catch (const ScenarioError& e) {
      QCOMPARE(std::string(e.what()), std::string("plaza.json: generator.goals: expected at most 10000000 goals in all "
                                                  "(avatars x goals), found 1000000 x 1000 = 1000000000"));
    }
    Scenario hand;
    try {
      with_avatar_count(hand, 5, "hand.json");
      QFAIL("no error");
    } catch (const ScenarioError& e) {
      QCOMPARE(std::string(e.what()), std::string("hand.json: generator: expected a generator (\"circle-swap\", "
                                                  "\"plaza\" or \"showcase\") to change the avatar count, found nothing (the scenario "
                                                  "lists its 0 avatars)"));
    }
    try {
      with_avatar_count(s, 0, "c.json");
      QFAIL("no error");
    } catch (const ScenarioError& e) {
      QCOMPARE(std::string(e.what()), std::string("c.json: generator.avatars: expected 1 .. 1000000 avatars, found 0"));
    }
  }

  // One message style (util/json_fields.h), each rule on a small scenario: "file: field:
  // expected E, found F", numbers as a person writes them, the value found as JSON writes it,
  // "nothing" for a missing field.
  void fieldMessagesSayWhatWasExpectedAndFound_data() {
    QTest::addColumn<QString>("from");
    QTest::addColumn<QString>("to");
    QTest::addColumn<QString>("message");
    QTest::newRow("number out of range") << "\"scale\": 1" << "\"scale\": 7000"
                                         << "s.json: avatars[0].scale: expected a number in 0.2 .. 5, found 7000";
    QTest::newRow("small number out of range") << "\"seed\": 3" << "\"seed\": 3, \"dt_s\": 0.00005"
                                               << "s.json: dt_s: expected a number in 0.0001 .. 0.1, found 5e-5";
    QTest::newRow("string for an integer") << "\"seed\": 3" << "\"seed\": \"three\""
                                           << "s.json: seed: expected an integer in 0 .. 9007199254740992, found \"three\"";
    QTest::newRow("integer too large for any") << "\"seed\": 3" << "\"seed\": 18446744073709551615"
                                               << "s.json: seed: expected an integer in 0 .. 9007199254740992, found "
                                                  "18446744073709551615";
    QTest::newRow("string for a boolean") << "\"give_way\": true" << "\"give_way\": \"yes\""
                                          << "s.json: give_way: expected true or false, found \"yes\"";
    QTest::newRow("string for beta") << "\"seed\": 3" << "\"seed\": 3, \"beta\": \"fast\""
                                     << "s.json: beta: expected a number in -1 .. 1 or \"auto\", found \"fast\"";
    QTest::newRow("missing point") << "\"start\": [0, 2], " << ""
                                   << "s.json: avatars[1].start: expected [x, y], found nothing";
    QTest::newRow("missing avatars") << "\"avatars\"" << "\"people\""
                                     << "s.json: avatars: expected an array, found nothing";
    QTest::newRow("three numbers for a point") << "\"goal\": [5, 0]" << "\"goal\": [5, 0, 1]"
                                               << "s.json: avatars[0].goal: expected [x, y], found [5, 0, 1]";
    QTest::newRow("far point") << "\"goal\": [5, 0]" << "\"goal\": [2e6, 0]"
                               << "s.json: avatars[0].goal: expected [x, y] within 1e6 m, found [2000000.0, 0]";
    QTest::newRow("object for a point") << "\"goal\": [5, 0]" << "\"goal\": {\"x\": 5}"
                                        << "s.json: avatars[0].goal: expected [x, y], found an object";
    QTest::newRow("not one of the names") << "\"among\": \"all\"" << "\"among\": \"everyone\""
                                          << "s.json: emotions[0].among: expected \"other-groups\" or \"all\", found "
                                             "\"everyone\"";
    QTest::newRow("empty name") << "\"to\": \"sad\"" << "\"to\": \"\""
                                << "s.json: emotions[0].to: expected a non-empty string, found \"\"";
    QTest::newRow("number for a name") << "\"to\": \"sad\"" << "\"to\": 12"
                                       << "s.json: emotions[0].to: expected a non-empty string, found 12";
    QTest::newRow("long string") << "\"mode\": \"leader\"" << QString("\"mode\": \"%1\"").arg(QString("abcdefghij").repeated(6))
                                 << "s.json: couplings[0].mode: expected \"symmetric\" or \"leader\", found "
                                    "\"abcdefghijabcdefghijabcdefghijabcdefghij...\"";
    QTest::newRow("follows itself") << "\"follow\": {\"leader\": 0}" << "\"follow\": {\"leader\": 1}"
                                    << "s.json: avatars[1].follow.leader: expected another avatar's index, found 1, the "
                                       "avatar itself";
    QTest::newRow("leader of another group") << "\"leader\": 0}]," << "\"leader\": 0, \"group\": 1}],"
                                             << "s.json: couplings[0].leader: expected an avatar of group 1, found 0, an "
                                                "avatar of group 0";
    QTest::newRow("goal and goals") << "\"goal\": [5, 0]" << "\"goal\": [5, 0], \"goals\": [[1, 1]]"
                                    << "s.json: avatars[0].goals: expected no \"goals\" beside a \"goal\", found "
                                       "an array of 1 element";
  }

  void fieldMessagesSayWhatWasExpectedAndFound() {
    QFETCH(QString, from);
    QFETCH(QString, to);
    QFETCH(QString, message);
    QCOMPARE(text_message(kOne), std::string("(no error)"));
    QCOMPARE(text_message(replace_once(kOne, from.toStdString(), to.toStdString())), message.toStdString());
  }

  // Not JSON: the line the parser stopped on. Unknown members are not refused: a later
  // program's file still loads, and "_comment" members annotate a file.
  void notJsonAndUnknownMembers() {
    const std::string m = text_message(replace_once(kOne, "\"goal\": [5, 0],", "\"goal\": [5, 0],,"));
    QVERIFY2(m.rfind("s.json:2: not valid JSON: ", 0) == 0, m.c_str());
    QCOMPARE(text_message("[]"), std::string("s.json: expected a JSON object, found []"));
    const Scenario s = scenario_from_json(replace_once(kOne, "\"seed\": 3", "\"seed\": 3, \"_comment\": \"by hand\""), "s.json");
    QCOMPARE(s.avatars.size(), size_t(2));
    QCOMPARE(s.seed, std::uint64_t(3));
  }
};

QTEST_GUILESS_MAIN(TestScenario)
#include "test_scenario.moc"
