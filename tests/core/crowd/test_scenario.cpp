// Scenario files: the bundled ones load; bad ones give the exact file: field: reason message.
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
}  // namespace

class TestScenario : public QObject {
  Q_OBJECT
 private Q_SLOTS:
  void bundledScenariosLoad() {
    for (const char* name : {"lockstep-crowd", "follow-the-leader", "meeting-emotions", "crossing-groups", "circle-swap", "plaza"}) {
      const Scenario s = load_scenario(std::string(SYNERGY_RESOURCES_DIR "/scenarios/") + name + ".json");
      QCOMPARE(s.name, std::string(name));
      QVERIFY(!s.avatars.empty());
    }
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
    QCOMPARE(message_of(bad("crossing.json")), bad("crossing.json") + ": avatars[3].goal: expected [x, y]");
    QCOMPARE(message_of(bad("bad_scale.json")), bad("bad_scale.json") + ": avatars[0].scale: expected a number in 0.2 .. 5, found -1");
    QCOMPARE(message_of(bad("bad_mode.json")),
             bad("bad_mode.json") + ": couplings[0].mode: expected \"symmetric\" or \"leader\", found \"sideways\"");
    QCOMPARE(message_of(bad("bad_leader.json")), bad("bad_leader.json") + ": avatars[0].follow.leader: no avatar 4 (there are 1)");
    QCOMPARE(message_of(bad("not_scenario.json")),
             bad("not_scenario.json") + ": format: not a scenario (expected \"synergy-scenario\")");
    QVERIFY(message_of(bad("truncated.json")).rfind(bad("truncated.json") + ": not valid JSON", 0) == 0);
    // A number too large for a double (nlohmann's out_of_range 406, not a parse_error).
    QVERIFY(message_of(bad("number_overflow.json")).rfind(bad("number_overflow.json") + ": not valid JSON", 0) == 0);
    QCOMPARE(message_of(bad("absent.json")), bad("absent.json") + ": cannot open: No such file or directory");
    // The user-settable parameters outside their documented ranges (docs/robustness.md).
    QCOMPARE(message_of(bad("bad_dt.json")), bad("bad_dt.json") + ": dt_s: expected a number in 0.0001 .. 0.1, found 0.5");
    QCOMPARE(message_of(bad("bad_alpha.json")), bad("bad_alpha.json") + ": alpha: expected a number in 0 .. 100, found 1000");
    QCOMPARE(message_of(bad("bad_speed.json")), bad("bad_speed.json") + ": avatars[0].speed: expected a number in 0.2 .. 5, found 0");
    // A few bytes must not ask for 1e9 goals (16 GB): refused before anything is allocated.
    QCOMPARE(message_of(bad("plaza_goals_absurd.json")),
             bad("plaza_goals_absurd.json") + ": generator.goals: 1000000 avatars x 1000 goals is more than 10000000 goals in all");
  }

  void unknownStyleIsNamedWhenTheSimulationIsBuilt() {
    const Model m = load_model(SYNERGY_RESOURCES_DIR "/models/default.synergy.json");
    const Scenario s = load_scenario(bad("unknown_style.json"));
    const std::vector<PhaseMaps> none;
    try {
      std::vector<PhaseMaps> maps = train_maps(m, style_mix(m, 0));
      Simulation sim(m, s, maps);
      QFAIL("no error");
    } catch (const ScenarioError& e) {
      QVERIFY2(std::string(e.what()).rfind(bad("unknown_style.json") + ": avatars[0].style: no style 'moonwalk' in the model", 0) == 0,
               e.what());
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
      QCOMPARE(std::string(e.what()), std::string("plaza.json: generator.goals: 1000000 avatars x 1000 goals is more than 10000000 goals in all"));
    }
    Scenario hand;
    try {
      with_avatar_count(hand, 5, "hand.json");
      QFAIL("no error");
    } catch (const ScenarioError& e) {
      QVERIFY(std::string(e.what()).rfind("hand.json: generator:", 0) == 0);
    }
  }
};

QTEST_GUILESS_MAIN(TestScenario)
#include "test_scenario.moc"
