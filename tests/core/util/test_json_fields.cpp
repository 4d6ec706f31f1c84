// The JSON field walker's pieces the model and scenario tests do not show one by one: numbers
// as a person writes them, the error's parts, and the caller's error type.
#include <QtTest>
#include <limits>

#include "util/error.h"
#include "util/json_fields.h"

using namespace synergy;

namespace {
class TestError : public FieldError {
 public:
  using FieldError::FieldError;
};
}  // namespace

class TestJsonFields : public QObject {
  Q_OBJECT
 private Q_SLOTS:
  void numbersAsAPersonWritesThem() {
    const std::pair<double, const char*> cases[] = {
        {7, "7"},          {0.5, "0.5"},        {-0.25, "-0.25"},     {7000, "7000"},  {2000000, "2000000"},
        {1e7, "1e7"},      {2e9, "2e9"},        {1e300, "1e300"},     {0.0001, "0.0001"}, {5e-5, "5e-5"},
        {1e-9, "1e-9"},    {0.1 + 0.2, "0.30000000000000004"},        {-0.5 - 1e-9, "-0.500000001"},
        {1.0 / 120, "0.008333333333333333"}, {12345678, "12345678"},  {-1e-300, "-1e-300"},
        {std::numeric_limits<double>::infinity(), "inf"},            {-std::numeric_limits<double>::infinity(), "-inf"},
        {std::numeric_limits<double>::quiet_NaN(), "nan"},
    };
    for (const auto& [v, text] : cases) QCOMPARE(QString::fromStdString(number_text(v)), QString(text));
  }

  void errorsCarryTheirParts() {
    try {
      const JsonDocument doc(R"({"a": {"b": [1, true]}})", "x.json", throw_field_error<TestError>);
      doc.root()["a"]["b"].at(1).number(0, 1);
      QFAIL("no error");
    } catch (const TestError& e) {
      QCOMPARE(std::string(e.what()), std::string("x.json: a.b[1]: expected a number in 0 .. 1, found true"));
      QCOMPARE(e.file(), std::string("x.json"));
      QCOMPARE(e.line(), 0);
      QCOMPARE(e.field(), std::string("a.b[1]"));
      QCOMPARE(e.reason(), std::string("expected a number in 0 .. 1, found true"));
    }
    try {
      const JsonDocument doc("{\n\"a\": 1\n\"b\": 2}", "y.json", throw_field_error<TestError>);
      QFAIL("no error");
    } catch (const TestError& e) {
      QCOMPARE(e.line(), 3);
      QCOMPARE(e.field(), std::string());
      QVERIFY2(std::string(e.what()).rfind("y.json:3: not valid JSON: ", 0) == 0, e.what());
    }
  }

  void readsWhatIsThere() {
    const JsonDocument doc(R"({"n": 2.5, "i": -3, "s": "é", "b": false, "v": [1, 2, 3], "o": {}})", "z.json",
                           throw_field_error<TestError>);
    const JsonField r = doc.root();
    QCOMPARE(r["n"].number(0, 3), 2.5);
    QCOMPARE(r["i"].integer(-3, -3), -3LL);
    QCOMPARE(r["s"].nonempty_string(), std::string("é"));
    QCOMPARE(r["b"].boolean(), false);
    QCOMPARE(r["v"].numbers(3, 0, 3), (std::vector<double>{1, 2, 3}));
    QCOMPARE(r["o"]["absent"].number_or(4, 0, 1), 4.0);  // the fallback need not be in range
    QCOMPARE(r["absent"].choice_or("x", {"y"}), std::string("x"));
    QCOMPARE(r["o"].found(), std::string("{}"));
    QCOMPARE(r["absent"].found(), std::string("nothing"));
    QVERIFY_THROWS_EXCEPTION(TestError, r["v"].at(3));
    QVERIFY_THROWS_EXCEPTION(TestError, r["absent"]["deeper"]);
  }
};

QTEST_GUILESS_MAIN(TestJsonFields)
#include "test_json_fields.moc"
