#include "facies/anim/timeline_io.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "facies/anim/animation_export.h"
#include "facies/rig/expressions.h"
#include "support/default_rig.h"
#include "support/test_meshes.h"

namespace facies {
namespace {

using ::testing::HasSubstr;

Timeline Sample() {
  Timeline timeline;
  timeline.duration = 2.5;
  timeline.fps = 24;
  Key a, b, c;
  a.time = 0.0;
  a.value = 0.1f;
  a.interpolation = KeyInterpolation::kCubic;
  a.out_tangent = 0.3f;
  b.time = 1.0 / 3.0;  // not representable in decimal: the JSON must keep it exactly
  b.value = 0.7f;
  b.interpolation = KeyInterpolation::kBezier;
  b.bezier[1] = 0.1f;
  c.time = 2.5;
  c.value = 1e-7f;
  timeline.layers = {{"base",
                      LayerMode::kOverride,
                      0.75f,
                      {"mouth"},
                      {{"jaw_open", {a, b, c}}, {"au:L12", {c}}},
                      {}},
                     {"", LayerMode::kMultiply, 1.0f, {}, {{"arkit:jawOpen", {a}}}, {}}};
  return timeline;
}

TEST(TimelineJsonTest, RoundTripIsExact) {
  const Timeline timeline = Sample();
  EXPECT_EQ(TimelineFromJson(TimelineToJson(timeline), "t.json"), timeline);
  test::TempDir dir;
  WriteTimeline(timeline, dir / "t.json");
  EXPECT_EQ(ReadTimeline(dir / "t.json"), timeline);
}

TEST(TimelineJsonTest, BadFilesNameTheField) {
  nlohmann::json j = nlohmann::json::parse(TimelineToJson(Sample()));
  j["layers"][0]["tracks"][0]["keys"][1]["t"] = -1.0;
  EXPECT_THAT(
      test::ErrorOf([&] { TimelineFromJson(j.dump(), "t.json"); }),
      HasSubstr("t.json: layer 0 ('base'): track 'jaw_open': key 1: time -1.000000 is not after"));
  j = nlohmann::json::parse(TimelineToJson(Sample()));
  j["layers"][0]["tracks"][0]["keys"][0].erase("v");
  EXPECT_THAT(test::ErrorOf([&] { TimelineFromJson(j.dump(), "t.json"); }),
              HasSubstr("t.json: layers[0].tracks[0] ('jaw_open').keys[0].v: missing"));
  EXPECT_THAT(test::ErrorOf(
                  [] { TimelineFromJson(R"({"facies_timeline": 1, "duration": NaN})", "n.json"); }),
              HasSubstr("n.json: not valid JSON"));
  EXPECT_THAT(test::ErrorOf([] {
                TimelineFromJson(R"({"facies_timeline": 3, "duration": 1, "layers": []})",
                                 "v.json");
              }),
              HasSubstr("v.json: facies_timeline: written by a newer facies (version 3; this one "
                        "reads up to 1): upgrade facies"));
}

Timeline ArkitTimeline() {
  Timeline timeline;
  timeline.duration = 1.0;
  Layer layer{"arkit", LayerMode::kAdditive, 1.0f, {}, {}, {}};
  for (size_t s = 0; s < 52; ++s) {
    Track track{"arkit:" + ArkitBlendshapeNames()[s], {}};
    for (int f = 0; f <= 60; ++f) {
      Key key;
      key.time = f / 60.0;
      key.value = static_cast<float>(0.5 + 0.5 * std::sin(0.1 * f + static_cast<double>(s)));
      track.keys.push_back(key);
    }
    layer.tracks.push_back(std::move(track));
  }
  timeline.layers.push_back(std::move(layer));
  return timeline;
}

TEST(ArkitCsvTest, RoundTripWithinAMillionth) {
  const Timeline timeline = ArkitTimeline();
  const auto frames = SampleArkitWeights(timeline, 60.0);
  ASSERT_EQ(frames.size(), 61u);
  const std::string csv = ArkitCsvToString(frames, 60.0);
  EXPECT_EQ(csv.substr(0, csv.find('\n')), ArkitCsvHeader());
  EXPECT_THAT(csv, HasSubstr("\n00:00:00:01.000,52,"));
  const Timeline back = ArkitCsvFromString(csv, "take.csv");
  const auto again = SampleArkitWeights(back, 60.0);
  ASSERT_EQ(again.size(), frames.size());
  for (size_t f = 0; f < frames.size(); ++f) {
    for (int s = 0; s < 52; ++s) ASSERT_NEAR(again[f][s], frames[f][s], 1e-6f) << f << " " << s;
  }
  // Column order is Live Link's: JawRight before JawLeft.
  EXPECT_LT(ArkitCsvHeader().find("JawRight"), ArkitCsvHeader().find("JawLeft"));
}

TEST(ArkitCsvTest, BadFilesNameTheLine) {
  const std::string csv = ArkitCsvToString(SampleArkitWeights(ArkitTimeline(), 60.0), 60.0);
  std::string wrong_header = csv;
  wrong_header.replace(wrong_header.find("JawRight"), 8, "JawLeft_");
  EXPECT_THAT(test::ErrorOf([&] { ArkitCsvFromString(wrong_header, "a.csv"); }),
              HasSubstr("a.csv:1: column 18 is 'JawLeft_', expected 'JawRight'"));
  std::string short_row = csv.substr(0, csv.find('\n', csv.find('\n') + 1));
  short_row = short_row.substr(0, short_row.rfind(',')) + "\n";
  EXPECT_THAT(test::ErrorOf([&] { ArkitCsvFromString(short_row, "b.csv"); }),
              HasSubstr("b.csv:2: 62 columns, expected 63"));
  std::string nan_row = csv;
  const size_t row = nan_row.find('\n') + 1;
  const size_t cell = nan_row.find(",52,", row) + 4;
  nan_row.replace(cell, nan_row.find(',', cell) - cell, "nan");
  EXPECT_THAT(test::ErrorOf([&] { ArkitCsvFromString(nan_row, "c.csv"); }),
              HasSubstr("c.csv:2: EyeBlinkLeft: expected a number, got 'nan'"));
  EXPECT_THAT(test::ErrorOf([] { ArkitCsvFromString("Timecode,Foo\n", "d.csv"); }),
              HasSubstr("d.csv:1: column 2 is 'Foo'"));
}

}  // namespace
}  // namespace facies
