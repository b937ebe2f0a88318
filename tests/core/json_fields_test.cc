// The JSON field reader behind every facies file format: typed fields whose errors name the
// file and the path, finite numbers everywhere, and the one version rule.
#include "facies_internal/json_fields.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "facies/core/error.h"
#include "support/test_meshes.h"

namespace facies::internal {
namespace {

using test::ErrorOf;
using ::testing::HasSubstr;

class JsonFieldsTest : public ::testing::Test {
 protected:
  // Keeps the parsed document alive for the Field it returns.
  Field Root(std::string_view text, std::string source = "f.json") {
    document_ = ParseJson(text, source);
    return Field(document_, std::move(source));
  }
  nlohmann::json document_;
};

TEST_F(JsonFieldsTest, ErrorsNameTheFileThePathAndTheValue) {
  const Field rig = Root(R"({"muscles": [{}, {}, {}, {"zone_deg": 120}]})", "rig.json");
  const Field muscle = rig.Get("muscles").At(3);
  EXPECT_EQ(muscle.path(), "muscles[3]");
  EXPECT_EQ(ErrorOf([&] { muscle.Float("zone_deg", Range::OpenClosed(0, 90)); }),
            "rig.json: muscles[3].zone_deg: expected a number in (0, 90], got 120");
  EXPECT_EQ(ErrorOf([&] { muscle.Number("rs", Range::Above(0), {}, "face-scale units"); }),
            "rig.json: muscles[3].rs: missing (expected face-scale units > 0)");
  EXPECT_EQ(ErrorOf([&] { rig.Get("muscles").Number("rs"); }),
            "rig.json: muscles: expected an object with rs, got [{},{},{},{\"zone_deg\":120}]");
  EXPECT_EQ(ErrorOf([&] { muscle.Noted("muscle 'zyg_left'").String("name"); }),
            "rig.json: muscles[3] (muscle 'zyg_left').name: missing (expected a string)");
  EXPECT_EQ(ErrorOf([&] { muscle.FailAt("min", "must be below max"); }),
            "rig.json: muscles[3].min: must be below max");
  EXPECT_EQ(ErrorOf([&] { rig.Fail("no muscles"); }), "rig.json: no muscles");
}

TEST_F(JsonFieldsTest, NumbersAreFiniteAndInTheirRange) {
  const Field f = Root(R"({"a": 1.5, "b": "1", "f": 1e300, "neg": -2})");
  EXPECT_EQ(f.Number("a"), 1.5);
  EXPECT_EQ(f.Number("absent", Range::Any(), 7.0), 7.0);
  EXPECT_EQ(ErrorOf([&] { f.Number("b"); }), "f.json: b: expected a finite number, got \"1\"");
  // JSON text cannot hold an infinity (nlohmann refuses 1e400), but a value made in code can.
  const nlohmann::json made = {{"big", std::numeric_limits<double>::infinity()}};
  EXPECT_EQ(ErrorOf([&] { Field(made, "m.glb").Number("big"); }),
            "m.glb: big: expected a finite number, got a number beyond the range of a double");
  EXPECT_EQ(f.Number("f"), 1e300);
  EXPECT_THAT(ErrorOf([&] { f.Float("f"); }), HasSubstr("f: expected a finite number, got 1e+300"));
  EXPECT_EQ(ErrorOf([&] { f.Number("neg", Range::Closed(0, 3600), {}, "seconds"); }),
            "f.json: neg: expected seconds in [0, 3600], got -2");
  EXPECT_EQ(ErrorOf([&] { f.Number("neg", Range::Within(1)); }),
            "f.json: neg: expected a number within +-1, got -2");
  EXPECT_EQ(ErrorOf([&] { f.Number("neg", Range::AtLeast(0)); }),
            "f.json: neg: expected a number >= 0, got -2");
  EXPECT_EQ(ErrorOf([&] { f.Number("a", Range::ClosedOpen(0, 1.5)); }),
            "f.json: a: expected a number in [0, 1.5), got 1.5");
  EXPECT_EQ(f.Get("a").AsFloat(Range::Open(1, 2)), 1.5f);
}

TEST_F(JsonFieldsTest, IntegersAreWholeNumbersAsWritten) {
  const Field f = Root(R"({"one": 1, "float": 1.0, "huge": 18446744073709551615, "neg": -3})");
  EXPECT_EQ(f.Integer("one", 0, 10), 1);
  EXPECT_EQ(f.Integer("absent", 0, 10, 4), 4);
  EXPECT_EQ(ErrorOf([&] { f.Integer("float", 0, 10); }),
            "f.json: float: expected a whole number in [0, 10], got 1.0");
  EXPECT_THAT(ErrorOf([&] { f.Integer("huge", 0, INT64_MAX); }),
              HasSubstr("huge: expected a whole number in [0, 9223372036854775807], got "
                        "18446744073709551615"));
  EXPECT_EQ(f.Integer("neg", -5, 0), -3);
  EXPECT_THAT(ErrorOf([&] { f.Integer("neg", 0, 5); }), HasSubstr("got -3"));
  EXPECT_EQ(f.Get("huge").AsUnsigned(), UINT64_MAX);
  EXPECT_THAT(ErrorOf([&] { f.Get("neg").AsUnsigned(); }),
              HasSubstr("neg: expected a whole number >= 0, got -3"));
}

TEST_F(JsonFieldsTest, StringsBoolsChoicesAndVectors) {
  const Field f = Root(R"({"s": "cubic", "b": true, "v": [1, 2.5, -3], "short": [1, 2],
                           "list": [1, "x"], "names": ["a", "b"], "odd\u0001key": 1})");
  EXPECT_EQ(f.String("s"), "cubic");
  EXPECT_EQ(f.String("absent", "fallback"), "fallback");
  EXPECT_TRUE(f.Bool("b"));
  EXPECT_FALSE(f.Bool("absent", false));
  EXPECT_EQ(ErrorOf([&] { f.Bool("s"); }), "f.json: s: expected true or false, got \"cubic\"");
  EXPECT_EQ(f.Get("s").AsChoice({"linear", "cubic"}), 1u);
  EXPECT_EQ(ErrorOf([&] {
              f.Get("s").AsChoice({"linear", "step"});
            }),
            "f.json: s: expected one of linear, step, got \"cubic\"");
  enum class Ease { kLinear, kCubic };
  EXPECT_EQ(f.Get("s").AsEnum<Ease>({{"linear", Ease::kLinear}, {"cubic", Ease::kCubic}}),
            Ease::kCubic);
  EXPECT_EQ(f.Get("v").AsVec3f(), Eigen::Vector3f(1, 2.5f, -3));
  EXPECT_EQ(f.Get("v").AsVector<3>("[x, y, z]"), Eigen::Vector3d(1, 2.5, -3));
  EXPECT_EQ(ErrorOf([&] { f.Get("short").AsVector<3>("[x, y, z]"); }),
            "f.json: short: expected [x, y, z], got [1,2]");
  EXPECT_EQ(ErrorOf([&] { f.Get("v").AsVector<3>("[x, y, z]", Range::Within(2), "coordinates"); }),
            "f.json: v: expected coordinates within +-2, got [1,2.5,-3]");
  EXPECT_EQ(ErrorOf([&] { f.Get("list").AsNumbers(); }),
            "f.json: list[1]: expected a finite number, got \"x\"");
  EXPECT_EQ(f.Get("names").AsStrings(), (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(ErrorOf([&] { f.Get("v").Elements("[a, b]", 2); }),
            "f.json: v: expected [a, b], got [1,2.5,-3]");
  // Members come in key order (nlohmann::json sorts them); a key's control characters are not
  // echoed.
  const auto members = f.Members();
  ASSERT_EQ(members.size(), 7u);
  EXPECT_EQ(members[0].first, "b");
  EXPECT_EQ(members[3].second.path(), "odd?key");
}

TEST_F(JsonFieldsTest, OneVersionRule) {
  const auto version = [&](const std::string& value) {
    return Root("{\"facies_x\": " + value + "}", "x.json").Get("facies_x").AsVersion(2);
  };
  EXPECT_EQ(version("1"), 1);
  EXPECT_EQ(version("2"), 2);
  EXPECT_EQ(ErrorOf([&] { version("3"); }),
            "x.json: facies_x: written by a newer facies (version 3; this one reads up to 2): "
            "upgrade facies");
  EXPECT_THAT(ErrorOf([&] { version("18446744073709551615"); }),
              HasSubstr("(version 18446744073709551615; this one reads up to 2)"));
  for (const char* bad : {"0", "-1", "1.5", "1.0", "\"1\"", "null"}) {
    EXPECT_EQ(ErrorOf([&] { version(bad); }),
              std::string("x.json: facies_x: expected a version number from 1 to 2, got ") + bad)
        << bad;
  }
}

TEST_F(JsonFieldsTest, ParseJsonNamesTheFile) {
  EXPECT_EQ(ErrorOf([] { ParseJson("{", "bad.json"); }), "bad.json: not valid JSON");
  EXPECT_THAT(ErrorOf([] { ParseJson(std::string(300, '['), "deep.json"); }),
              HasSubstr("deep.json:1: JSON nested more than"));
}

}  // namespace
}  // namespace facies::internal
