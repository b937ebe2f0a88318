#include "facies/mocap/marker_io.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "facies/core/error.h"
#include "facies/core/file.h"
#include "support/test_meshes.h"

namespace facies {
namespace {

using test::ErrorOf;
using ::testing::HasSubstr;

const float kNan = std::numeric_limits<float>::quiet_NaN();

// 5 markers x 40 frames at 120 fps in millimetres, from frame 11, with occlusions and events.
MarkerTake SyntheticTake(int markers = 5, int frames = 40) {
  MarkerTake take;
  take.rate = 120.0;
  take.meters_per_unit = 0.001;
  take.first_frame = 11;
  const char* names[] = {"LBRO", "RBRO", "LCHK", "RCHK", "CHIN"};
  for (int m = 0; m < markers; ++m) {
    take.labels.push_back(m < 5 ? names[m] : "M" + std::to_string(m));
  }
  for (int f = 0; f < frames; ++f) {
    for (int m = 0; m < markers; ++m) {
      if ((f * 7 + m * 3) % 11 == 0) {
        take.positions.emplace_back(kNan, kNan, kNan);
        take.residuals.push_back(-1.0f);
        continue;
      }
      const float t = static_cast<float>(f) / 40.0f;
      take.positions.emplace_back(30.0f * m - 60.0f + 5.0f * std::sin(6.0f * t + m),
                                  1650.25f + 12.5f * std::cos(3.0f * t) - 7.0f * m,
                                  80.0f + 0.37f * f - 3.3f * m);
      take.residuals.push_back(0.1f * static_cast<float>((f + m) % 9));
    }
  }
  take.events = {{"Blink", "General", 0.125}, {"Jaw Open", "Left", 0.2}};
  return take;
}

void ExpectSameShape(const MarkerTake& a, const MarkerTake& b) {
  EXPECT_EQ(a.labels, b.labels);
  EXPECT_EQ(a.rate, b.rate);
  EXPECT_EQ(a.NumFrames(), b.NumFrames());
  EXPECT_EQ(a.first_frame, b.first_frame);
  EXPECT_EQ(a.meters_per_unit, b.meters_per_unit);
}

// Positions equal within `tolerance` (0: exactly); missing samples stay missing.
void ExpectSamePositions(const MarkerTake& a, const MarkerTake& b, float tolerance) {
  ASSERT_EQ(a.positions.size(), b.positions.size());
  for (int f = 0; f < a.NumFrames(); ++f) {
    for (int m = 0; m < a.NumMarkers(); ++m) {
      ASSERT_EQ(a.Valid(f, m), b.Valid(f, m)) << "frame " << f << " marker " << m;
      if (!a.Valid(f, m)) {
        EXPECT_TRUE(std::isnan(b.At(f, m).x()) && std::isnan(b.At(f, m).y()) &&
                    std::isnan(b.At(f, m).z()));
        EXPECT_LT(b.residuals[f * a.NumMarkers() + m], 0.0f);
        continue;
      }
      for (int c = 0; c < 3; ++c) {
        if (tolerance == 0) {
          EXPECT_EQ(a.At(f, m)[c], b.At(f, m)[c]) << "frame " << f << " marker " << m;
        } else {
          EXPECT_NEAR(a.At(f, m)[c], b.At(f, m)[c], tolerance) << "frame " << f << " marker " << m;
        }
      }
    }
  }
}

// --- MarkerTake ---

TEST(MarkerTake, ValidFindAndValidate) {
  MarkerTake take = SyntheticTake();
  EXPECT_EQ(take.NumMarkers(), 5);
  EXPECT_EQ(take.NumFrames(), 40);
  EXPECT_EQ(take.FindMarker("CHIN"), 4);
  EXPECT_EQ(take.FindMarker("NOSE"), -1);
  EXPECT_FALSE(take.Valid(0, 0));  // (0 * 7 + 0) % 11 == 0
  EXPECT_TRUE(take.Valid(0, 1));
  EXPECT_NO_THROW(take.Validate("t"));

  MarkerTake bad = take;
  bad.labels[3] = "LBRO";
  EXPECT_THAT(ErrorOf([&] { bad.Validate("t"); }), HasSubstr("'LBRO' is repeated"));
  bad = take;
  bad.rate = 0.5;
  EXPECT_THAT(ErrorOf([&] { bad.Validate("t"); }), HasSubstr("t: rate 0.5"));
  bad = take;
  bad.positions[7].y() = 2e6f;
  EXPECT_THAT(ErrorOf([&] { bad.Validate("t"); }), HasSubstr("frame 12 marker 'LCHK'"));
  bad = take;
  bad.residuals.pop_back();
  EXPECT_THAT(ErrorOf([&] { bad.Validate("t"); }), HasSubstr("residuals"));
  bad = take;
  bad.positions.pop_back();
  bad.residuals.pop_back();
  EXPECT_THAT(ErrorOf([&] { bad.Validate("t"); }), HasSubstr("whole number of frames"));
  EXPECT_THAT(ErrorOf([] { CheckMarkerTakeSize(5000, 10, 60, "t"); }), HasSubstr("5000 markers"));
  EXPECT_THAT(ErrorOf([] { CheckMarkerTakeSize(5, 1000000, 60, "t"); }),
              HasSubstr("longer than the 3600 s"));
}

// --- C3D: round trips through the writer ---

struct C3dCase {
  C3dProcessor processor;
  bool float_data;
};

class C3dRoundTrip : public ::testing::TestWithParam<C3dCase> {};

TEST_P(C3dRoundTrip, KeepsTheTake) {
  const MarkerTake take = SyntheticTake();
  const C3dCase c = GetParam();
  const std::string bytes = MarkerTakeToC3d(take, {c.processor, c.float_data});
  EXPECT_EQ(bytes.size() % 512, 0u);
  const MarkerTake back = MarkerTakeFromC3d(bytes, "take.c3d");
  ExpectSameShape(take, back);
  ASSERT_EQ(back.events.size(), 2u);
  for (size_t e = 0; e < 2; ++e) {
    EXPECT_EQ(back.events[e].label, take.events[e].label);
    EXPECT_EQ(back.events[e].context, take.events[e].context);
    EXPECT_NEAR(back.events[e].time, take.events[e].time, 1e-5);
  }
  // The scale the writer picks: coordinates within +-32000 steps, residuals within a byte.
  const float scale = 1650.25f + 12.5f;  // an upper bound on |coordinate|
  const float step = std::max(scale / 32000.0f, 0.8f / 255.0f);
  ExpectSamePositions(take, back, c.float_data ? 0.0f : step);
  for (size_t i = 0; i < take.residuals.size(); ++i) {
    if (take.residuals[i] >= 0) {
      EXPECT_NEAR(back.residuals[i], take.residuals[i], step);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    AllFormats, C3dRoundTrip,
    ::testing::Values(C3dCase{C3dProcessor::kIntel, true}, C3dCase{C3dProcessor::kIntel, false},
                      C3dCase{C3dProcessor::kDec, true}, C3dCase{C3dProcessor::kDec, false},
                      C3dCase{C3dProcessor::kMips, true}, C3dCase{C3dProcessor::kMips, false}));

TEST(C3d, RoundTripsManyMarkersLongLabelsAndUnits) {
  // Over 255 points the labels go on in POINT:LABELS2.
  MarkerTake take = SyntheticTake(300, 3);
  take.labels[299] = std::string(40, 'L');
  take.meters_per_unit = 0.01;
  take.first_frame = 0;
  take.events.clear();
  const MarkerTake back = MarkerTakeFromC3d(MarkerTakeToC3d(take), "many.c3d");
  ExpectSameShape(take, back);
  ExpectSamePositions(take, back, 0.0f);
  EXPECT_TRUE(back.events.empty());

  take.meters_per_unit = 0.0;  // unknown: no POINT:UNITS
  EXPECT_EQ(MarkerTakeFromC3d(MarkerTakeToC3d(take), "u.c3d").meters_per_unit, 0.0);
  take.meters_per_unit = 0.0254;
  EXPECT_THAT(ErrorOf([&] { MarkerTakeToC3d(take); }), HasSubstr("no unit name"));
}

// --- C3D: files built byte by byte here, independently of the writer ---

// The processor's numbers as the user guide describes them.
class Bytes {
 public:
  explicit Bytes(int processor) : processor_(processor) {}
  std::string U16(int v) const {
    const char lo = static_cast<char>(v & 0xff), hi = static_cast<char>((v >> 8) & 0xff);
    return processor_ == 86 ? std::string{hi, lo} : std::string{lo, hi};
  }
  std::string F32(float v) const {
    uint32_t u = std::bit_cast<uint32_t>(v);
    if (processor_ == 85) {
      // VAX F-float: the IEEE bits of 4 v, with the two 16-bit words swapped.
      u = v == 0 ? 0 : std::bit_cast<uint32_t>(4.0f * v);
      u = (u >> 16) | (u << 16);
    }
    std::string out(4, '\0');
    for (int i = 0; i < 4; ++i) {
      out[i] = static_cast<char>(processor_ == 86 ? u >> (24 - 8 * i) : u >> (8 * i));
    }
    return out;
  }
  int processor() const { return processor_; }

 private:
  int processor_;
};

// Parameter records, each linked to the next, the last with link 0.
class Records {
 public:
  explicit Records(const Bytes& b) : b_(b) {}
  void Group(const std::string& name, int id) { Add(name, -id, std::string(1, '\0')); }
  void Param(const std::string& name, int group, int type, std::vector<int> dims,
             const std::string& data, bool locked = false) {
    std::string body{static_cast<char>(type), static_cast<char>(dims.size())};
    for (int d : dims) body.push_back(static_cast<char>(d));
    body += data;
    body += std::string{3, 'a', 'b', 'c'};  // a description
    Add(name, group, body, locked);
  }
  void Int(const std::string& name, int group, int v) { Param(name, group, 2, {}, b_.U16(v)); }
  void Float(const std::string& name, int group, float v) { Param(name, group, 4, {}, b_.F32(v)); }
  void Strings(const std::string& name, int group, const std::vector<std::string>& s, int len) {
    std::string data;
    for (const std::string& x : s) data += x + std::string(len - x.size(), ' ');
    Param(name, group, -1, {len, static_cast<int>(s.size())}, data);
  }
  // With its 4-byte header, padded to whole blocks.
  std::string Section(int blocks) const {
    std::string out =
        std::string{1, 0x50, static_cast<char>(blocks), static_cast<char>(b_.processor())} +
        records_;
    out[4 + last_link_] = out[5 + last_link_] = 0;
    out.resize(512 * blocks, '\0');
    return out;
  }

 private:
  void Add(const std::string& name, int id, const std::string& body, bool locked = false) {
    const int length = static_cast<int>(name.size());
    records_.push_back(static_cast<char>(locked ? -length : length));
    records_.push_back(static_cast<char>(id));
    records_ += name;
    last_link_ = records_.size();
    records_ += b_.U16(static_cast<int>(2 + body.size()));
    records_ += body;
  }
  const Bytes& b_;
  std::string records_;
  size_t last_link_ = 0;
};

// A header block: the parameters at block 2, the data at `data_block`.
std::string Header(const Bytes& b, int points, int analog, int first, int last, float scale,
                   int data_block, float rate) {
  std::string h{2, 0x50};
  h += b.U16(points) + b.U16(analog) + b.U16(first) + b.U16(last) + b.U16(0) + b.F32(scale) +
       b.U16(data_block) + b.U16(0) + b.F32(rate);
  h.resize(512, '\0');
  return h;
}

TEST(C3d, ReadsAHandBuiltIntelFileWithAnalogSamples) {
  const Bytes b(84);
  Records r(b);
  r.Param("USED", 1, 2, {}, b.U16(2));  // before its group, as some writers do
  r.Group("POINT", 1);
  r.Float("SCALE", 1, -0.5f);
  r.Float("RATE", 1, 100.0f);
  r.Int("DATA_START", 1, 3);
  r.Param("UNITS", 1, -1, {2}, "mm", /*locked=*/true);
  r.Strings("LABELS", 1, {"NOSE", "CHIN"}, 8);
  r.Group("ANALOG", 2);
  r.Int("USED", 2, 2);
  r.Float("RATE", 2, 200.0f);  // 2 samples of 2 channels per frame
  r.Group("TRIAL", 3);
  r.Param("ACTUAL_START_FIELD", 3, 2, {2}, b.U16(100) + b.U16(0));
  r.Param("ACTUAL_END_FIELD", 3, 2, {2}, b.U16(102) + b.U16(0));
  std::string file = Header(b, 2, 4, 100, 102, -0.5f, 3, 100.0f) + r.Section(1);
  for (int f = 0; f < 3; ++f) {
    file += b.F32(1.5f + f) + b.F32(-2.0f) + b.F32(1000.25f) + b.F32(0x0304);  // 4 cameras..
    if (f == 1) {
      file += b.F32(0) + b.F32(0) + b.F32(0) + b.F32(-1.0f);
    } else {
      file += b.F32(7.0f) + b.F32(8.0f) + b.F32(9.0f) + b.F32(2.0f);
    }
    for (int a = 0; a < 4; ++a) file += b.F32(12345.0f);  // analog, skipped
  }
  const MarkerTake take = MarkerTakeFromC3d(file, "intel.c3d");
  EXPECT_EQ(take.labels, (std::vector<std::string>{"NOSE", "CHIN"}));
  EXPECT_EQ(take.rate, 100.0);
  EXPECT_EQ(take.meters_per_unit, 0.001);
  EXPECT_EQ(take.first_frame, 100);
  ASSERT_EQ(take.NumFrames(), 3);
  EXPECT_EQ(take.At(2, 0), Vec3f(3.5f, -2.0f, 1000.25f));
  EXPECT_EQ(take.residuals[0], 4 * 0.5f);  // the low byte x |scale|
  EXPECT_FALSE(take.Valid(1, 1));
  EXPECT_LT(take.residuals[3], 0.0f);
  EXPECT_EQ(take.At(2, 1), Vec3f(7, 8, 9));
  EXPECT_EQ(take.residuals[5], 1.0f);
  EXPECT_TRUE(take.events.empty());
}

TEST(C3d, ReadsAHandBuiltDecFileOfIntegers) {
  const Bytes b(85);
  // VAX F-floats as the user guide shows them: 1.0 is 0x4080 0x0000, little-endian words.
  EXPECT_EQ(b.F32(1.0f), std::string("\x80\x40\x00\x00", 4));
  EXPECT_EQ(b.F32(-2.5f), std::string("\x20\xc1\x00\x00", 4));
  Records r(b);
  r.Group("POINT", 1);
  r.Int("USED", 1, 2);
  r.Int("FRAMES", 1, 2);
  r.Float("SCALE", 1, 0.25f);
  r.Float("RATE", 1, 60.0f);
  r.Int("DATA_START", 1, 3);
  r.Param("UNITS", 1, -1, {2}, "cm");
  r.Strings("LABELS", 1, {"A", "B"}, 4);
  std::string file = Header(b, 2, 0, 1, 2, 0.25f, 3, 60.0f) + r.Section(1);
  // X, Y, Z in steps of 0.25, then the residual word (cameras << 8 | residual / scale).
  file += b.U16(4) + b.U16(-8 & 0xffff) + b.U16(1000) + b.U16(0x0106);
  file += b.U16(0) + b.U16(0) + b.U16(0) + b.U16(0xffff);  // -1: invalid
  file += b.U16(-32000 & 0xffff) + b.U16(32000) + b.U16(1) + b.U16(0);
  file += b.U16(2) + b.U16(2) + b.U16(2) + b.U16(0x0201);
  const MarkerTake take = MarkerTakeFromC3d(file, "dec.c3d");
  EXPECT_EQ(take.meters_per_unit, 0.01);
  EXPECT_EQ(take.rate, 60.0);
  EXPECT_EQ(take.first_frame, 1);
  ASSERT_EQ(take.NumFrames(), 2);
  EXPECT_EQ(take.At(0, 0), Vec3f(1.0f, -2.0f, 250.0f));
  EXPECT_EQ(take.residuals[0], 6 * 0.25f);
  EXPECT_FALSE(take.Valid(0, 1));
  EXPECT_EQ(take.At(1, 0), Vec3f(-8000.0f, 8000.0f, 0.25f));
  EXPECT_EQ(take.residuals[2], 0.0f);
  EXPECT_EQ(take.residuals[3], 0.25f);
}

TEST(C3d, ReadsAHandBuiltMipsFileWithEvents) {
  const Bytes b(86);
  Records r(b);
  r.Group("POINT", 1);
  r.Int("USED", 1, 1);
  r.Int("FRAMES", 1, 2);
  r.Float("SCALE", 1, -1.0f);
  r.Float("RATE", 1, 50.0f);
  r.Int("DATA_START", 1, 4);  // a free block between parameters and data
  r.Param("UNITS", 1, -1, {1}, "m");
  r.Strings("LABELS", 1, {"HEAD"}, 4);
  r.Group("EVENT", 2);
  r.Int("USED", 2, 2);
  r.Strings("LABELS", 2, {"Blink", "Smile"}, 5);
  r.Strings("CONTEXTS", 2, {"General", "Left"}, 7);
  // (2, USED) minutes and seconds from frame 1; the take starts at frame 51 (1 s).
  r.Param("TIMES", 2, 4, {2, 2}, b.F32(0) + b.F32(1.5f) + b.F32(1) + b.F32(1.0f));
  std::string file = Header(b, 1, 0, 51, 52, -1.0f, 4, 50.0f) + r.Section(2);
  file += b.F32(0.5f) + b.F32(-0.25f) + b.F32(2.0f) + b.F32(0.0f);
  file += b.F32(0.75f) + b.F32(-0.25f) + b.F32(2.0f) + b.F32(3.0f);
  const MarkerTake take = MarkerTakeFromC3d(file, "mips.c3d");
  EXPECT_EQ(take.meters_per_unit, 1.0);
  EXPECT_EQ(take.first_frame, 51);
  ASSERT_EQ(take.NumFrames(), 2);
  EXPECT_EQ(take.At(1, 0), Vec3f(0.75f, -0.25f, 2.0f));
  EXPECT_EQ(take.residuals[1], 3.0f);
  ASSERT_EQ(take.events.size(), 2u);
  EXPECT_EQ(take.events[0].label, "Blink");
  EXPECT_EQ(take.events[0].context, "General");
  EXPECT_NEAR(take.events[0].time, 0.5, 1e-9);
  EXPECT_EQ(take.events[1].context, "Left");
  EXPECT_NEAR(take.events[1].time, 60.0, 1e-9);
}

TEST(C3d, ReadsHeaderEventsWithoutAnEventGroup) {
  const Bytes b(84);
  Records r(b);
  r.Group("POINT", 1);
  r.Int("USED", 1, 1);
  r.Int("FRAMES", 1, 1);
  r.Strings("LABELS", 1, {"HEAD"}, 4);
  std::string file = Header(b, 1, 0, 1, 1, -1.0f, 3, 30.0f);
  file.replace(2 * 149, 4, b.U16(12345) + b.U16(1));  // words 150, 151
  file.replace(2 * 152, 4, b.F32(0.75f));             // word 153
  file.replace(2 * 198, 4, "RHS ");                   // word 199
  file += r.Section(1) + b.F32(1) + b.F32(2) + b.F32(3) + b.F32(0);
  const MarkerTake take = MarkerTakeFromC3d(file, "h.c3d");
  EXPECT_EQ(take.rate, 30.0);  // from the header: no POINT:RATE
  ASSERT_EQ(take.events.size(), 1u);
  EXPECT_EQ(take.events[0].label, "RHS");
  EXPECT_EQ(take.events[0].time, 0.75);
}

// --- C3D: errors ---

// A two-point Intel file whose POINT parameters can be changed.
std::string SmallC3d(int used, const std::vector<std::string>& labels, int frames = 2) {
  const Bytes b(84);
  Records r(b);
  r.Group("POINT", 1);
  r.Int("USED", 1, used);
  r.Int("FRAMES", 1, frames);
  r.Float("SCALE", 1, -1.0f);
  r.Float("RATE", 1, 60.0f);
  r.Int("DATA_START", 1, 3);
  r.Strings("LABELS", 1, labels, 4);
  std::string file = Header(b, used, 0, 1, frames, -1.0f, 3, 60.0f) + r.Section(1);
  for (int i = 0; i < 2 * 2; ++i) file += b.F32(1) + b.F32(2) + b.F32(3) + b.F32(0);
  return file;
}

TEST(C3d, ErrorsNameTheSourceAndSection) {
  const std::string good = SmallC3d(2, {"A", "B"});
  EXPECT_EQ(MarkerTakeFromC3d(good, "s.c3d").NumFrames(), 2);

  EXPECT_EQ(ErrorOf([&] { MarkerTakeFromC3d(good.substr(0, 300), "s.c3d"); }),
            "s.c3d: header: the file has 300 bytes, fewer than C3D's 512-byte header block");
  // Truncated inside the data: the frame it ends in.
  EXPECT_THAT(ErrorOf([&] { MarkerTakeFromC3d(good.substr(0, good.size() - 8), "s.c3d"); }),
              HasSubstr("s.c3d: frame 2: the file ends at byte 1080, inside frame 2 of 2"));
  std::string bad = good;
  bad[1] = 0x51;
  EXPECT_THAT(ErrorOf([&] { MarkerTakeFromC3d(bad, "s.c3d"); }),
              HasSubstr("s.c3d: header: byte 2 is 81, expected 80 (0x50"));
  bad = good;
  bad[0] = 9;
  EXPECT_THAT(ErrorOf([&] { MarkerTakeFromC3d(bad, "s.c3d"); }),
              HasSubstr("s.c3d: header: the parameter section starts at block 9 (byte 4096), "
                        "beyond the end of the file"));
  bad = good;
  bad[512 + 2] = 3;  // three parameter blocks, in a file of three blocks
  EXPECT_THAT(ErrorOf([&] { MarkerTakeFromC3d(bad, "s.c3d"); }),
              HasSubstr("s.c3d: parameter section: 3 blocks from byte 512 run past the end"));
  bad = good;
  bad[512 + 3] = 83;
  EXPECT_THAT(ErrorOf([&] { MarkerTakeFromC3d(bad, "s.c3d"); }),
              HasSubstr("s.c3d: parameter section: processor type 83 is unknown, expected 84 "
                        "(Intel), 85 (DEC) or 86 (MIPS)"));
  EXPECT_THAT(ErrorOf([&] {
                MarkerTakeFromC3d(SmallC3d(5, {"A", "B", "C", "D", "E"}), "s.c3d");
              }),
              HasSubstr("s.c3d: frame 1: the file ends at byte 1088, inside frame 1 of 2 (5 "
                        "points"));
  EXPECT_THAT(ErrorOf([&] {
                MarkerTakeFromC3d(SmallC3d(2, {"A", "A"}), "s.c3d");
              }),
              HasSubstr("s.c3d: parameter POINT:LABELS: label 'A' is repeated (points 1 and 2)"));
  EXPECT_THAT(ErrorOf([&] {
                MarkerTakeFromC3d(SmallC3d(3, {"A", "B"}), "s.c3d");
              }),
              HasSubstr("s.c3d: parameter POINT:LABELS: 2 labels, expected 3 (POINT:USED)"));
  EXPECT_THAT(ErrorOf([&] {
                MarkerTakeFromC3d(SmallC3d(2, {"A", ""}), "s.c3d");
              }),
              HasSubstr("point 2 has no label"));
  // A link beyond the parameter section.
  bad = good;
  bad[512 + 4 + 2 + 5] = 0x7f, bad[512 + 4 + 2 + 6] = 0x7f;
  EXPECT_THAT(
      ErrorOf([&] { MarkerTakeFromC3d(bad, "s.c3d"); }),
      HasSubstr("s.c3d: parameter section: the record at byte 516 ('POINT') links to byte"));
  // A parameter whose data runs past its record.
  bad = good;
  const size_t used = good.find("USED", 512);
  bad[used + 4 + 3] = 9;  // one dimension of 200 int16s... in a 2-byte record
  bad[used + 4 + 4] = static_cast<char>(200);
  EXPECT_THAT(ErrorOf([&] { MarkerTakeFromC3d(bad, "s.c3d"); }), HasSubstr("('USED')"));
  // A count too large for the take's limits, before anything is reserved.
  EXPECT_THAT(ErrorOf([&] {
                MarkerTakeFromC3d(SmallC3d(2, {"A", "B"}, 60000), "s.c3d");
              }),
              HasSubstr("s.c3d: frame 3: the file ends"));
}

// --- TRC ---

TEST(Trc, RoundTrip) {
  const MarkerTake take = SyntheticTake();
  const std::string text = MarkerTakeToTrc(take);
  EXPECT_EQ(text.substr(0, 31), "PathFileType\t4\t(X/Y/Z)\ttake.trc");
  const MarkerTake back = MarkerTakeFromTrc(text, "take.trc");
  ExpectSameShape(take, back);
  ExpectSamePositions(take, back, 0.0f);
  EXPECT_TRUE(back.events.empty());  // TRC has none
  for (size_t i = 0; i < back.residuals.size(); ++i) {
    EXPECT_EQ(back.residuals[i], take.residuals[i] < 0 ? -1.0f : 0.0f);
  }
}

TEST(Trc, ReadsAnOpenSimStyleFile) {
  const std::string text =
      "PathFileType\t4\t(X/Y/Z)\tface.trc\r\n"
      "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\t"
      "OrigNumFrames\r\n"
      "60.00\t60.00\t3\t2\tmm\t60.00\t1\t3\r\n"
      "Frame#\tTime\tNOSE\t\t\tCHIN\t\t\t\r\n"
      "\t\tX1\tY1\tZ1\tX2\tY2\tZ2\t\r\n"
      "\r\n"
      "5\t0.0000\t1.5\t2\t3\t4\t5\t6\t\r\n"
      "6\t0.0167\t\t\t\t4.5\t5\t6\r\n"
      "7\t0.0333\t1.5\t2\t3\t\t\t\t\t\r\n";
  const MarkerTake take = MarkerTakeFromTrc(text, "face.trc");
  EXPECT_EQ(take.labels, (std::vector<std::string>{"NOSE", "CHIN"}));
  EXPECT_EQ(take.rate, 60.0);
  EXPECT_EQ(take.meters_per_unit, 0.001);
  EXPECT_EQ(take.first_frame, 5);
  ASSERT_EQ(take.NumFrames(), 3);
  EXPECT_EQ(take.At(0, 0), Vec3f(1.5f, 2, 3));
  EXPECT_FALSE(take.Valid(1, 0));
  EXPECT_EQ(take.At(1, 1), Vec3f(4.5f, 5, 6));
  EXPECT_FALSE(take.Valid(2, 1));
}

std::string TrcWithRow(const std::string& row, int frames = 1) {
  std::string text =
      "PathFileType\t4\t(X/Y/Z)\ttake.trc\n"
      "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\t"
      "OrigNumFrames\n"
      "120\t120\t" +
      std::to_string(frames) +
      "\t5\tmm\t120\t1\t1\n"
      "Frame#\tTime\tA\t\t\tB\t\t\tC\t\t\tD\t\t\tE\t\t\n"
      "\t\tX1\tY1\tZ1\tX2\tY2\tZ2\tX3\tY3\tZ3\tX4\tY4\tZ4\tX5\tY5\tZ5\n"
      "\n";
  return text + row;
}

TEST(Trc, ErrorsNameTheLine) {
  const std::string full = "1\t0\t1\t2\t3\t1\t2\t3\t1\t2\t3\t1\t2\t3\t1\t2\t3\n";
  EXPECT_EQ(MarkerTakeFromTrc(TrcWithRow(full), "take.trc").NumFrames(), 1);
  EXPECT_EQ(ErrorOf([] {
              MarkerTakeFromTrc(TrcWithRow("1\t0\t1\t2\t3\t1\t2\t3\t1\t2\t3\t1\n"), "take.trc");
            }),
            "take.trc:7: expected 17 columns, got 12");
  EXPECT_THAT(ErrorOf([&] { MarkerTakeFromTrc(TrcWithRow(full, 2), "take.trc"); }),
              HasSubstr("take.trc: NumFrames is 2 but 1 rows follow"));
  EXPECT_THAT(ErrorOf([&] { MarkerTakeFromTrc(TrcWithRow(full + full), "take.trc"); }),
              HasSubstr("take.trc:8: a row beyond the 1 frames of NumFrames"));
  EXPECT_THAT(ErrorOf([] {
                MarkerTakeFromTrc(TrcWithRow("1\t0\t1\t\t3\t1\t2\t3\t1\t2\t3\t1\t2\t3\t1\t2\t3\n"),
                                  "take.trc");
              }),
              HasSubstr("take.trc:7: marker 'A': some coordinates are empty"));
  EXPECT_THAT(ErrorOf([] {
                MarkerTakeFromTrc(TrcWithRow("1\t0\t1\tx\t3\t1\t2\t3\t1\t2\t3\t1\t2\t3\t1\t2\t3\n"),
                                  "take.trc");
              }),
              HasSubstr("take.trc:7: marker 'A' Y: expected a number, got 'x'"));
  EXPECT_THAT(ErrorOf([] { MarkerTakeFromTrc("Frame#\tTime\n", "take.trc"); }),
              HasSubstr("take.trc:1: expected 'PathFileType"));
  std::string text = TrcWithRow(full);
  text.replace(text.find("\tA\t"), 3, "\tB\t");
  EXPECT_THAT(ErrorOf([&] { MarkerTakeFromTrc(text, "take.trc"); }),
              HasSubstr("take.trc:4: marker name 'B' is repeated (markers 1 and 2)"));
  text = TrcWithRow(full);
  text.replace(text.find("\t5\tmm"), 5, "\t6\tmm");
  EXPECT_THAT(ErrorOf([&] { MarkerTakeFromTrc(text, "take.trc"); }),
              HasSubstr("take.trc:4: marker 6 (column 18) has no name"));
  text = TrcWithRow(full);
  text.replace(text.find("120\t120"), 3, "0.5");
  EXPECT_THAT(ErrorOf([&] { MarkerTakeFromTrc(text, "take.trc"); }),
              HasSubstr("take.trc:3: rate 0.5 is not within [1, 1000]"));
  text = TrcWithRow(full);
  text.replace(text.find("\t1\t5\tmm"), 2, "\t99999999");
  EXPECT_THAT(ErrorOf([&] { MarkerTakeFromTrc(text, "take.trc"); }),
              HasSubstr("take.trc:3: 99999999 frames at 120 fps is longer than"));
}

// --- CSV ---

TEST(Csv, RoundTrip) {
  MarkerTake take = SyntheticTake();
  const std::string text = MarkerTakeToCsv(take);
  EXPECT_EQ(text.substr(0, 37), "# units: mm\n# rate: 120\nframe,time,LB");
  MarkerTake back = MarkerTakeFromCsv(text, "take.csv");
  ExpectSameShape(take, back);
  ExpectSamePositions(take, back, 0.0f);
  // Without the comment lines: millimetres, and the rate from the times.
  back = MarkerTakeFromCsv(text.substr(text.find("frame,")), "take.csv");
  ExpectSameShape(take, back);
  take.meters_per_unit = 1.0;
  take.rate = 59.94;
  take.labels.resize(1);
  take.positions.resize(3);
  take.residuals.resize(3);
  back = MarkerTakeFromCsv(MarkerTakeToCsv(take), "one.csv");
  ExpectSameShape(take, back);
  EXPECT_EQ(back.NumFrames(), 3);
}

TEST(Csv, ReadsMissingCellsUnitsAndCrlf) {
  const std::string text =
      "# units: cm\r\n"
      "frame,time,NOSE_x,NOSE_y,NOSE_z,L_EYE_X,L_EYE_Y,L_EYE_Z\r\n"
      "0,0.000,1,2,3,4,5,6,\r\n"
      "1,0.033,nan,NaN,nan,4,5,6\r\n"
      "2,0.067,1,2,3,,,\r\n"
      "3,0.100,1,2,3,4,5,6\r\n";
  const MarkerTake take = MarkerTakeFromCsv(text, "face.csv");
  EXPECT_EQ(take.labels, (std::vector<std::string>{"NOSE", "L_EYE"}));
  EXPECT_EQ(take.meters_per_unit, 0.01);
  EXPECT_EQ(take.rate, 30.0);
  EXPECT_EQ(take.first_frame, 0);
  ASSERT_EQ(take.NumFrames(), 4);
  EXPECT_FALSE(take.Valid(1, 0));
  EXPECT_FALSE(take.Valid(2, 1));
  EXPECT_EQ(take.At(3, 1), Vec3f(4, 5, 6));
}

TEST(Csv, ErrorsNameTheLine) {
  const std::string header = "frame,time,A_x,A_y,A_z\n";
  EXPECT_THAT(ErrorOf([&] {
                MarkerTakeFromCsv(
                    header + "1,0,1,2,3\n2,0.010,1,2,3\n3,0.020,1,2,3\n4,0.040,1,2,3\n", "t.csv");
              }),
              HasSubstr("t.csv:5: time 0.04 is 0.02 s after the previous row's, expected about "
                        "0.01 (evenly spaced rows, one per frame)"));
  EXPECT_THAT(ErrorOf([&] { MarkerTakeFromCsv(header + "1,0,1,2,3\n3,0.01,1,2,3\n", "t.csv"); }),
              HasSubstr("t.csv:3: frame 3, expected 2"));
  EXPECT_THAT(ErrorOf([&] { MarkerTakeFromCsv(header + "1,0,1,2\n", "t.csv"); }),
              HasSubstr("t.csv:2: expected 5 columns, got 4"));
  EXPECT_THAT(ErrorOf([&] { MarkerTakeFromCsv(header + "1,0,1,,3\n2,0.1,1,2,3\n", "t.csv"); }),
              HasSubstr("t.csv:2: marker 'A': some coordinates are missing"));
  EXPECT_THAT(ErrorOf([&] { MarkerTakeFromCsv(header + "1,0,1,2,3\n", "t.csv"); }),
              HasSubstr("t.csv: 1 rows: the rate needs two rows' times"));
  EXPECT_THAT(ErrorOf([] { MarkerTakeFromCsv("frame,time,A_x,A_y,B_z\n", "t.csv"); }),
              HasSubstr("t.csv:1: column 5 is 'B_z', expected A_z"));
  EXPECT_THAT(ErrorOf([] { MarkerTakeFromCsv("frame,time,A_x,A_y,A_z,A_x,A_y,A_z\n", "t.csv"); }),
              HasSubstr("t.csv:1: marker 'A' is repeated"));
  EXPECT_THAT(ErrorOf([] { MarkerTakeFromCsv("# units: furlongs\nframe,time\n", "t.csv"); }),
              HasSubstr("t.csv:1: units 'furlongs', expected mm, cm, m or unknown"));
  EXPECT_THAT(ErrorOf([] { MarkerTakeFromCsv("", "t.csv"); }),
              HasSubstr("t.csv: expected the header"));
}

// --- By extension ---

TEST(MarkerIo, ReadsAndWritesByExtension) {
  const test::TempDir dir;
  const MarkerTake take = SyntheticTake();
  for (const char* name : {"a.c3d", "b.TRC", "c.Csv"}) {
    WriteMarkerTake(take, dir / name);
    const MarkerTake back = ReadMarkerTake(dir / name);
    ExpectSameShape(take, back);
    ExpectSamePositions(take, back, 0.0f);
  }
  EXPECT_EQ(ReadFileToString(dir / "b.TRC").substr(0, 28), "PathFileType\t4\t(X/Y/Z)\tb.TRC");
  EXPECT_THAT(ErrorOf([&] { WriteMarkerTake(take, dir / "x.bvh"); }),
              HasSubstr("x.bvh: unknown marker take extension '.bvh'"));
  EXPECT_THAT(ErrorOf([&] { ReadMarkerTake(dir / "missing.c3d"); }), HasSubstr("missing.c3d"));
  MarkerTake bad = take;
  bad.labels[0] = "A,B";
  EXPECT_THAT(ErrorOf([&] { WriteMarkerTake(bad, dir / "bad.csv"); }),
              HasSubstr("bad.csv: CSV: marker label 'A,B'"));
}

// Writes the fuzzers' seed files when FACIES_WRITE_MARKER_CORPUS names the fuzz/corpus folder.
TEST(MarkerIo, WritesFuzzCorpusOnRequest) {
  const char* root = std::getenv("FACIES_WRITE_MARKER_CORPUS");
  if (root == nullptr) GTEST_SKIP() << "set FACIES_WRITE_MARKER_CORPUS=fuzz/corpus to write";
  const std::filesystem::path corpus(root);
  MarkerTake take = SyntheticTake(3, 6);
  take.events.resize(1);
  const std::pair<const char*, C3dProcessor> processors[] = {
      {"intel", C3dProcessor::kIntel}, {"dec", C3dProcessor::kDec}, {"mips", C3dProcessor::kMips}};
  for (const auto& [name, processor] : processors) {
    for (bool float_data : {true, false}) {
      WriteFileAtomically(
          corpus / "c3d" / (std::string(name) + (float_data ? "_float" : "_int") + ".c3d"),
          MarkerTakeToC3d(take, {processor, float_data}));
    }
  }
  WriteFileAtomically(corpus / "trc" / "take.trc", MarkerTakeToTrc(take));
  WriteFileAtomically(corpus / "marker_csv" / "take.csv", MarkerTakeToCsv(take));
}

}  // namespace
}  // namespace facies
