// facies track and facies markers as a user runs them: every take format in, every animation
// format out, the solve's result against the animation that made the take, another head, a
// face tracker's landmarks through a camera; and every malformed input, option or path refused
// with exit code 1, one line naming what is wrong, the inputs untouched and nothing left behind.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "facies/anim/animation_io.h"
#include "facies/mocap/synthetic_take.h"
#include "facies/mocap/tracking_camera.h"
#include "support/cli.h"
#include "support/default_rig.h"
#include "support/test_meshes.h"

namespace facies {
namespace {

namespace fs = std::filesystem;
using test::CliRun;
using test::Facies;
using ::testing::HasSubstr;
using ::testing::StartsWith;

// One second at 30 fps: a neutral quarter second (the actor's calibration window), the jaw
// opening and closing, a smile that stays.
constexpr const char* kTimeline = R"({"facies_timeline": 1, "duration": 1.0, "fps": 30,
 "layers": [{"name": "face", "tracks": [
  {"name": "jaw_open", "keys": [{"t": 0.25, "v": 0}, {"t": 0.6, "v": 0.5}, {"t": 0.95, "v": 0}]},
  {"name": "emotion:happiness",
   "keys": [{"t": 0.2, "v": 0}, {"t": 0.5, "v": 0.8}, {"t": 1.0, "v": 0.3}]}]}]})";
constexpr int kFrames = 31;
// The default layout's rigid markers (head band and nasion).
const char* const kRigid[] = {"LHBD", "RHBD", "FHBD", "NASN"};

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    lines.push_back(line);
  }
  return lines;
}

// What the program said on stderr, less the progress lines ("solving: 40% (13/31 frames, ...").
std::vector<std::string> Messages(const std::string& err) {
  static const std::regex progress(R"(^[a-z ]+: \d+% \(.*)");
  std::vector<std::string> messages;
  for (const std::string& line : Lines(err)) {
    if (!std::regex_match(line, progress)) messages.push_back(line);
  }
  return messages;
}

std::vector<std::string> Split(const std::string& line, char separator) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, separator)) cells.push_back(cell);
  if (!line.empty() && line.back() == separator) cells.emplace_back();
  return cells;
}

std::string Join(const std::vector<std::string>& cells, char separator) {
  std::string out;
  for (size_t i = 0; i < cells.size(); ++i) out += (i ? std::string(1, separator) : "") + cells[i];
  return out;
}

std::string JoinLines(const std::vector<std::string>& lines) {
  std::string out;
  for (const std::string& line : lines) out += line + "\n";
  return out;
}

// Every entry of the folder: a regular file's bytes, "<special>" for anything else.
std::map<std::string, std::string> Snapshot(const test::TempDir& dir) {
  std::map<std::string, std::string> files;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir.path())) {
    const std::string name = entry.path().filename().string();
    if (name == ".stderr") continue;
    files[name] = entry.is_regular_file() && !entry.is_symlink() ? test::ReadBytes(entry.path())
                                                                 : "<special>";
  }
  return files;
}

std::vector<std::string> Changes(const std::map<std::string, std::string>& before,
                                 const std::map<std::string, std::string>& after) {
  std::vector<std::string> changes;
  for (const auto& [name, bytes] : after) {
    const auto it = before.find(name);
    if (it == before.end()) {
      changes.push_back("new " + name);
    } else if (it->second != bytes) {
      changes.push_back("changed " + name);
    }
  }
  for (const auto& [name, bytes] : before) {
    if (!after.count(name)) changes.push_back("removed " + name);
  }
  return changes;
}

// `facies ARGS` fails as a user's mistake should: exit code 1 (no crash, no usage error), one
// line on stderr, "facies: error: ..." holding `expected`, and the folder as it was.
CliRun ExpectRefused(const test::TempDir& dir, const std::string& args,
                     const std::string& expected) {
  SCOPED_TRACE("facies " + args);
  const auto before = Snapshot(dir);
  CliRun run = Facies(args, dir, "timeout 60");
  EXPECT_EQ(run.code, 1) << run.err;
  const std::vector<std::string> messages = Messages(run.err);
  EXPECT_EQ(messages.size(), 1u) << run.err;
  if (!messages.empty()) {
    EXPECT_THAT(messages.back(), StartsWith("facies: error: "));
    EXPECT_THAT(messages.back(), HasSubstr(expected));
  }
  EXPECT_EQ(Changes(before, Snapshot(dir)), std::vector<std::string>{});
  return run;
}

CliRun ExpectRuns(const test::TempDir& dir, const std::string& args) {
  CliRun run = Facies(args, dir, "timeout 60");
  EXPECT_EQ(run.code, 0) << "facies " << args << "\n" << run.err;
  return run;
}

// A folder with the timeline (face.json) and the take sampled from it (take.c3d, 30 fps).
class Take {
 public:
  explicit Take(const std::string& options = "") {
    test::WriteText(dir / "face.json", kTimeline);
    const CliRun run = Facies("markers face.json --rate 30 " + options + " -o take.c3d", dir);
    EXPECT_EQ(run.code, 0) << run.err;
  }
  test::TempDir dir;
};

// An ARKit / Live Link CSV: the header's names and the rows' numbers from column 2 on.
struct ArkitCurves {
  std::vector<std::string> names;
  std::vector<std::vector<double>> rows;
  std::vector<double> Curve(const std::string& name) const {
    std::vector<double> curve;
    for (size_t i = 2; i < names.size(); ++i) {
      if (names[i] != name) continue;
      for (const auto& row : rows) curve.push_back(row[i]);
    }
    return curve;
  }
};

ArkitCurves ReadArkitCsv(const fs::path& path) {
  ArkitCurves curves;
  const std::vector<std::string> lines = Lines(test::ReadBytes(path));
  if (lines.empty()) return curves;
  curves.names = Split(lines[0], ',');
  for (size_t l = 1; l < lines.size(); ++l) {
    std::vector<double> row(curves.names.size(), 0.0);
    const std::vector<std::string> cells = Split(lines[l], ',');
    for (size_t i = 2; i < cells.size() && i < row.size(); ++i) row[i] = std::stod(cells[i]);
    curves.rows.push_back(row);
  }
  return curves;
}

double MaxDifference(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size() || a.empty()) return INFINITY;
  double worst = 0.0;
  for (size_t i = 0; i < a.size(); ++i) worst = std::max(worst, std::abs(a[i] - b[i]));
  return worst;
}

double Max(const std::vector<double>& values) {
  double m = -INFINITY;
  for (double v : values) m = std::max(m, v);
  return m;
}

// A PC2 point cache's header: points and samples (docs: "POINTCACHE2\0", version, points,
// start frame, sample rate, samples), and its frames' floats.
struct PointCache {
  int32_t points = 0, samples = 0;
  std::vector<float> values;
};

PointCache ReadPc2(const fs::path& path) {
  const std::string bytes = test::ReadBytes(path);
  PointCache cache;
  if (bytes.size() < 32 || bytes.compare(0, 12, std::string("POINTCACHE2\0", 12)) != 0)
    return cache;
  std::memcpy(&cache.points, bytes.data() + 16, 4);
  std::memcpy(&cache.samples, bytes.data() + 28, 4);
  cache.values.resize((bytes.size() - 32) / 4);
  std::memcpy(cache.values.data(), bytes.data() + 32, cache.values.size() * 4);
  return cache;
}

// The marker CSV with the columns of `drop` left out and the samples of `blank` emptied (all
// rows), as a capture system writes a take where markers are missing or never seen.
std::string EditMarkerCsv(const std::string& csv, const std::vector<std::string>& drop,
                          const std::vector<std::string>& blank) {
  std::vector<std::string> lines = Lines(csv), out;
  std::vector<std::string> header;
  auto marker_of = [](const std::string& column) { return column.substr(0, column.rfind('_')); };
  auto listed = [](const std::vector<std::string>& names, const std::string& name) {
    return std::find(names.begin(), names.end(), name) != names.end();
  };
  for (const std::string& line : lines) {
    if (line.starts_with("#")) {
      out.push_back(line);
      continue;
    }
    const std::vector<std::string> cells = Split(line, ',');
    const bool is_header = header.empty();
    if (is_header) header = cells;
    std::vector<std::string> kept;
    for (size_t i = 0; i < cells.size(); ++i) {
      const std::string marker = i >= 2 ? marker_of(header[i]) : "";
      if (listed(drop, marker)) continue;
      kept.push_back(!is_header && listed(blank, marker) ? "" : cells[i]);
    }
    out.push_back(Join(kept, ','));
  }
  return JoinLines(out);
}

TEST(TrackTest, MarkersWritesEveryTakeFormat) {
  test::TempDir dir;
  test::WriteText(dir / "face.json", kTimeline);
  CliRun run = ExpectRuns(dir, "markers face.json --rate 30 -o take.c3d");
  EXPECT_THAT(run.out, HasSubstr("wrote take.c3d (30 markers, 31 frames at 30 fps)"));
  const std::string c3d = test::ReadBytes(dir / "take.c3d");
  ASSERT_GE(c3d.size(), 1024u);
  EXPECT_EQ(static_cast<unsigned char>(c3d[1]), 0x50);  // C3D's key
  run = ExpectRuns(dir, "markers face.json --rate 30 --noise 0 -o take.trc");
  EXPECT_THAT(run.out, HasSubstr("31 frames at 30 fps"));
  const std::vector<std::string> trc = Lines(test::ReadBytes(dir / "take.trc"));
  ASSERT_GE(trc.size(), 6u);
  EXPECT_EQ(trc[0], "PathFileType\t4\t(X/Y/Z)\ttake.trc");
  EXPECT_THAT(trc[2], StartsWith("30\t30\t31\t30\tmm"));
  run = ExpectRuns(dir, "markers face.json --rate 60 --dropout 0.1 --head-turn 5 -o take.csv");
  EXPECT_THAT(run.out, HasSubstr("61 frames at 60 fps"));
  const std::vector<std::string> csv = Lines(test::ReadBytes(dir / "take.csv"));
  ASSERT_GE(csv.size(), 3u);
  EXPECT_EQ(csv[0], "# units: mm");
  EXPECT_EQ(csv[1], "# rate: 60");
  EXPECT_THAT(csv[2], StartsWith("frame,time,LHBD_x,LHBD_y,LHBD_z,"));
  EXPECT_EQ(csv.size(), 3u + 61u);
  EXPECT_EQ(Split(csv[2], ',').size(), 2u + 3u * 30u);
  // Lost samples are empty cells, all three at once.
  EXPECT_THAT(test::ReadBytes(dir / "take.csv"), HasSubstr(",,,"));
  // The same seed, the same take; another seed, another noise.
  ExpectRuns(dir, "markers face.json --rate 30 -o again.c3d");
  EXPECT_EQ(test::ReadBytes(dir / "again.c3d"), c3d);
  ExpectRuns(dir, "markers face.json --rate 30 --seed 2 -o seed2.c3d");
  EXPECT_NE(test::ReadBytes(dir / "seed2.c3d"), c3d);
  // The extension in any case.
  ExpectRuns(dir, "markers face.json --rate 30 -o upper.C3D");
  EXPECT_EQ(test::ReadBytes(dir / "upper.C3D"), c3d);
}

TEST(TrackTest, SolvesEveryTakeFormatIntoEveryAnimationFormat) {
  Take take;
  const test::TempDir& dir = take.dir;
  ExpectRuns(dir, "markers face.json --rate 30 -o take.trc");
  ExpectRuns(dir, "markers face.json --rate 30 -o take.csv");
  CliRun run = ExpectRuns(dir, "track take.c3d -o take.json");
  EXPECT_THAT(run.out, HasSubstr("31 frames in"));
  EXPECT_THAT(run.out, HasSubstr("0 frames held"));
  EXPECT_THAT(run.out, HasSubstr("actor: neutral markers"));
  EXPECT_THAT(run.out, HasSubstr("wrote take.json (timeline"));
  EXPECT_EQ(Messages(run.err), std::vector<std::string>{}) << run.err;
  const std::string timeline = test::ReadBytes(dir / "take.json");
  EXPECT_THAT(timeline, HasSubstr("\"facies_timeline\""));
  EXPECT_THAT(timeline, HasSubstr("\"jaw_open\""));
  EXPECT_THAT(timeline, HasSubstr("\"head_yaw\""));
  // The three formats hold the same take: the same solve, give or take their precision.
  std::vector<ArkitCurves> solved;
  for (const char* input : {"take.c3d", "take.trc", "take.csv"}) {
    const std::string out = std::string(input).replace(4, 1, "_") + ".csv";
    run = ExpectRuns(dir, std::string("track ") + input + " --neutral-frame -1 -o " + out);
    EXPECT_THAT(run.out, HasSubstr("wrote " + out + " (ARKit CSV, 31 frames at 30 fps"));
    solved.push_back(ReadArkitCsv(dir / out));
    ASSERT_EQ(solved.back().rows.size(), static_cast<size_t>(kFrames)) << input;
    EXPECT_EQ(
        Join(std::vector<std::string>(solved.back().names.begin(), solved.back().names.begin() + 3),
             ','),
        "Timecode,BlendShapeCount,EyeBlinkLeft");
  }
  for (const char* name : {"JawOpen", "MouthSmileLeft", "BrowInnerUp"}) {
    EXPECT_LT(MaxDifference(solved[0].Curve(name), solved[1].Curve(name)), 0.01) << name;
    EXPECT_LT(MaxDifference(solved[0].Curve(name), solved[2].Curve(name)), 0.01) << name;
  }

  // The report: a header and a row per frame.
  run = ExpectRuns(dir, "track take.c3d --report frames.tsv --targets arkit -o take.glb");
  EXPECT_THAT(run.out, HasSubstr("wrote frames.tsv (31 frames)"));
  EXPECT_THAT(run.out, HasSubstr("52 ARKit morph targets, 31 frames at 30 fps"));
  const std::vector<std::string> report = Lines(test::ReadBytes(dir / "frames.tsv"));
  ASSERT_EQ(report.size(), 1u + kFrames);
  EXPECT_EQ(report[0],
            "time_s\trms\tworst\tworst_residual\tused\thead_yaw_deg\thead_pitch_deg\t"
            "head_roll_deg\thead_rms");
  for (size_t r = 1; r < report.size(); ++r) {
    const std::vector<std::string> cells = Split(report[r], '\t');
    ASSERT_EQ(cells.size(), 9u) << report[r];
    EXPECT_NEAR(std::stod(cells[0]), (r - 1) / 30.0, 1e-4);
    EXPECT_LT(std::stod(cells[1]), 2.0) << report[r];  // RMS, mm (0.5 mm noise)
    EXPECT_EQ(std::stoi(cells[4]), 26) << report[r];   // every skin marker
  }
  const std::string glb = test::ReadBytes(dir / "take.glb");
  ASSERT_GT(glb.size(), 20u);
  EXPECT_EQ(glb.substr(0, 4), "glTF");
  EXPECT_NE(glb.find("\"animations\""), std::string::npos);

  // ARKit curves at another rate.
  ExpectRuns(dir, "track take.c3d --neutral-frame -1 --fps 60 -o sixty.csv");
  EXPECT_EQ(ReadArkitCsv(dir / "sixty.csv").rows.size(), 61u);

  // A point cache of the head's every vertex per frame.
  run = ExpectRuns(dir, "track take.trc --neutral-frame -1 --fps 10 -o take.pc2");
  const PointCache cache = ReadPc2(dir / "take.pc2");
  EXPECT_EQ(cache.points, 26719);
  EXPECT_EQ(cache.samples, 11);
  EXPECT_EQ(cache.values.size(), 3u * 26719u * 11u);
}

TEST(TrackTest, RecoversTheAnimationThatMadeTheTake) {
  if (!test::InThisBuild("animate")) GTEST_SKIP() << "left out of this build";
  Take take("--noise 0.2");
  const test::TempDir& dir = take.dir;
  ExpectRuns(dir, "animate face.json -o truth.csv");
  ExpectRuns(dir, "track take.c3d --no-head -o solved.csv");
  const ArkitCurves truth = ReadArkitCsv(dir / "truth.csv"),
                    solved = ReadArkitCsv(dir / "solved.csv");
  ASSERT_EQ(truth.names, solved.names);
  EXPECT_GT(Max(truth.Curve("JawOpen")), 0.3);
  EXPECT_LT(MaxDifference(truth.Curve("JawOpen"), solved.Curve("JawOpen")), 0.1);
  for (const char* smile : {"MouthSmileLeft", "MouthSmileRight"}) {
    EXPECT_GT(Max(truth.Curve(smile)), 0.5) << smile;
    EXPECT_NEAR(Max(solved.Curve(smile)), Max(truth.Curve(smile)), 0.15) << smile;
  }
  // No head motion in the take, none in the solve.
  EXPECT_LT(Max(solved.Curve("HeadYaw")), 1e-6);
}

TEST(TrackTest, FollowsTheHeadsTurn) {
  Take take("--head-turn 10 --head-sway 20");
  const test::TempDir& dir = take.dir;
  ExpectRuns(dir, "track take.c3d --report turn.tsv -o turn.json");
  const std::vector<std::string> report = Lines(test::ReadBytes(dir / "turn.tsv"));
  ASSERT_EQ(report.size(), 1u + kFrames);
  double yaw = 0.0;
  for (size_t r = 1; r < report.size(); ++r)
    yaw = std::max(yaw, std::abs(std::stod(Split(report[r], '\t')[5])));
  EXPECT_GT(yaw, 5.0);
  EXPECT_LT(yaw, 15.0);
  EXPECT_THAT(test::ReadBytes(dir / "turn.json"), HasSubstr("\"head_yaw\""));
  ExpectRuns(dir, "track take.c3d --neutral-frame -1 --no-head -o still.json");
  const std::string still = test::ReadBytes(dir / "still.json");
  EXPECT_THAT(still, HasSubstr("\"jaw_open\""));
  EXPECT_THAT(still, ::testing::Not(HasSubstr("\"head_yaw\"")));
}

// The ARKit curves of a take with a turning head: the turn is no blendshape, so it must not
// come out as mouth shapes (JawLeft, MouthLeft, CheekPuff ... at 1, as it once did).
TEST(TrackTest, ArkitCurvesOfATurningHeadKeepTheMouth) {
  Take take("--head-turn 10");
  const test::TempDir& dir = take.dir;
  ExpectRuns(dir, "track take.c3d -o turn.csv");
  ExpectRuns(dir, "track take.c3d --no-head -o still.csv");
  const ArkitCurves turn = ReadArkitCsv(dir / "turn.csv"), still = ReadArkitCsv(dir / "still.csv");
  for (size_t i = 2; i < turn.names.size(); ++i) {
    if (turn.names[i].starts_with("Head") || turn.names[i].find("Eye") != std::string::npos)
      continue;
    EXPECT_LT(MaxDifference(turn.Curve(turn.names[i]), still.Curve(turn.names[i])), 0.1)
        << turn.names[i];
  }
}

TEST(TrackTest, ReadsTheTakesUnit) {
  Take take;
  const test::TempDir& dir = take.dir;
  ExpectRuns(dir, "markers face.json --rate 30 -o mm.csv");
  // The same take in metres, and without its comment lines (millimetres, the rate from the
  // times).
  std::vector<std::string> metres, bare;
  for (const std::string& line : Lines(test::ReadBytes(dir / "mm.csv"))) {
    if (line.starts_with("#")) {
      metres.push_back(line == "# units: mm" ? "# units: m" : line);
      continue;
    }
    bare.push_back(line);
    if (line.starts_with("frame")) {
      metres.push_back(line);
      continue;
    }
    std::vector<std::string> cells = Split(line, ',');
    for (size_t i = 2; i < cells.size(); ++i) {
      char text[40];
      std::snprintf(text, sizeof text, "%.9g", std::stod(cells[i]) / 1000.0);
      cells[i] = text;
    }
    metres.push_back(Join(cells, ','));
  }
  test::WriteText(dir / "m.csv", JoinLines(metres));
  test::WriteText(dir / "bare.csv", JoinLines(bare));
  ExpectRuns(dir, "track mm.csv --neutral-frame -1 -o mm_out.csv");
  ExpectRuns(dir, "track m.csv --neutral-frame -1 -o m_out.csv");
  ExpectRuns(dir, "track bare.csv --neutral-frame -1 -o bare_out.csv");
  const ArkitCurves mm = ReadArkitCsv(dir / "mm_out.csv"), m = ReadArkitCsv(dir / "m_out.csv"),
                    none = ReadArkitCsv(dir / "bare_out.csv");
  ASSERT_EQ(mm.rows.size(), static_cast<size_t>(kFrames));
  for (const char* name : {"JawOpen", "MouthSmileLeft", "BrowInnerUp"}) {
    EXPECT_LT(MaxDifference(mm.Curve(name), m.Curve(name)), 0.01) << name;
    EXPECT_LT(MaxDifference(mm.Curve(name), none.Curve(name)), 1e-6) << name;
  }
}

// A take whose unit is wrong or unknown (metres read as millimetres: a head 0.16 mm wide) is
// refused at the actor's calibration, not solved.
TEST(TrackTest, ATakeInTheWrongUnitIsCaught) {
  Take take;
  const test::TempDir& dir = take.dir;
  ExpectRuns(dir, "markers face.json --rate 30 -o mm.csv");
  std::vector<std::string> lines;
  for (const std::string& line : Lines(test::ReadBytes(dir / "mm.csv"))) {
    if (line.starts_with("#") || line.starts_with("frame")) {
      lines.push_back(line == "# units: mm" ? "# units: unknown" : line);
      continue;
    }
    std::vector<std::string> cells = Split(line, ',');
    for (size_t i = 2; i < cells.size(); ++i) cells[i] = std::to_string(std::stod(cells[i]) / 1e3);
    lines.push_back(Join(cells, ','));
  }
  test::WriteText(dir / "tiny.csv", JoinLines(lines));
  const CliRun run = Facies("track tiny.csv -o tiny.json", dir);
  EXPECT_TRUE(run.code == 1 || run.err.find("unit") != std::string::npos) << run.out << run.err;
}

TEST(TrackTest, DrivesAnotherHead) {
  Take take;
  const test::TempDir& dir = take.dir;
  CliRun run = ExpectRuns(dir, "head --identity-seed 7 -o seven.glb");
  run = ExpectRuns(dir, "track take.c3d --neutral-frame -1 --fps 10 --mesh seven.glb -o seven.pc2");
  EXPECT_EQ(Messages(run.err), std::vector<std::string>{}) << run.err;
  ExpectRuns(dir, "track take.c3d --neutral-frame -1 --fps 10 -o builtin.pc2");
  const PointCache seven = ReadPc2(dir / "seven.pc2"), builtin = ReadPc2(dir / "builtin.pc2");
  EXPECT_EQ(seven.points, 26719);
  EXPECT_EQ(seven.samples, 11);
  ASSERT_EQ(seven.values.size(), builtin.values.size());
  double moved = 0.0;
  for (size_t i = 0; i < seven.values.size(); ++i)
    moved = std::max(moved, static_cast<double>(std::abs(seven.values[i] - builtin.values[i])));
  EXPECT_GT(moved, 0.1);  // cm: another face
  // The built-in head read back from a file is the built-in head.
  ExpectRuns(dir, "head -o neutral.obj");
  ExpectRuns(dir, "track take.c3d --neutral-frame -1 --fps 10 --mesh neutral.obj -o neutral.pc2");
  const PointCache neutral = ReadPc2(dir / "neutral.pc2");
  ASSERT_EQ(neutral.values.size(), builtin.values.size());
  double off = 0.0;
  for (size_t i = 0; i < neutral.values.size(); ++i)
    off = std::max(off, static_cast<double>(std::abs(neutral.values[i] - builtin.values[i])));
  EXPECT_LT(off, 1e-3);
  // A take of that other actor, solved on the built-in head: the calibration fits their head.
  run = ExpectRuns(dir, "markers face.json --mesh seven.glb --rate 30 -o actor.c3d");
  run = ExpectRuns(dir, "track actor.c3d --mesh seven.glb -o actor.json");
  EXPECT_THAT(run.out, HasSubstr("after fitting the identity"));
}

TEST(TrackTest, NotesLabelsTheSetDoesNotPlace) {
  Take take;
  const test::TempDir& dir = take.dir;
  ExpectRuns(dir, "markers face.json --rate 30 -o take.csv");
  // A 31st marker, EXTRA, a copy of the chin.
  std::vector<std::string> lines;
  for (const std::string& line : Lines(test::ReadBytes(dir / "take.csv"))) {
    if (line.starts_with("#")) {
      lines.push_back(line);
    } else if (line.starts_with("frame")) {
      lines.push_back(line + ",EXTRA_x,EXTRA_y,EXTRA_z");
    } else {
      const std::vector<std::string> cells = Split(line, ',');
      lines.push_back(line + "," + cells[2] + "," + cells[3] + "," + cells[4]);
    }
  }
  test::WriteText(dir / "extra.csv", JoinLines(lines));
  const CliRun run = ExpectRuns(dir, "track extra.csv -o extra.json");
  EXPECT_THAT(
      Messages(run.err),
      ::testing::ElementsAre("facies: note: marker 'EXTRA' is not in the marker set; left out"));
}

// A face tracker's take of the timeline: the rig's 68 landmarks through a 1280x720 camera at
// 60 cm, as OpenFace 2.0 writes them (", " separators, columns it has that the reader skips).
void WriteOpenFaceTake(const fs::path& path, const LandmarkTake& take, bool lost = false) {
  std::string text = "frame, face_id, timestamp, confidence, success, gaze_0_x, pose_Tx";
  for (const char axis : {'x', 'y'}) {
    for (int i = 0; i < kTrackedLandmarks; ++i)
      text += std::string(", ") + axis + "_" + std::to_string(i);
  }
  text += ", AU01_r\n";
  char cell[64];
  for (int f = 0; f < take.NumFrames(); ++f) {
    std::snprintf(cell, sizeof cell, "%d, 0, %.3f, 0.98, %d, 0.1, 12.5", f + 1, take.times[f],
                  lost ? 0 : 1);
    text += cell;
    for (int axis = 0; axis < 2; ++axis) {
      for (int i = 0; i < kTrackedLandmarks; ++i) {
        std::snprintf(cell, sizeof cell, ", %.3f", take.At(f, i)(axis));
        text += cell;
      }
    }
    text += ", 0.5\n";
  }
  test::WriteText(path, text);
}

void WriteLandmarkJson(const fs::path& path, const LandmarkTake& take) {
  std::string text = "{\"facies_landmarks_2d\": 1, \"fps\": 30, \"frames\": [";
  char cell[64];
  for (int f = 0; f < take.NumFrames(); ++f) {
    text += f ? ",\n" : "\n";
    text += "{\"points\": [";
    for (int i = 0; i < kTrackedLandmarks; ++i) {
      std::snprintf(cell, sizeof cell, "%s[%.3f, %.3f]", i ? ", " : "", take.At(f, i).x(),
                    take.At(f, i).y());
      text += cell;
    }
    text += "]}";
  }
  text += "]}\n";
  test::WriteText(path, text);
}

LandmarkTake SampleTrackedTake(const test::TempDir& dir) {
  test::WriteText(dir / "face.json", kTimeline);
  const Rig& rig = test::DefaultRig();
  const Animation animation = ReadAnimation(dir / "face.json", rig);
  SyntheticTakeOptions options;
  options.rate = 30.0;
  options.noise = 0.5;  // pixels
  return SampleLandmarkTake(animation, rig, DefaultTrackingCamera(1280, 720), 60.0, options);
}

TEST(TrackTest, SolvesAFaceTrackersLandmarks) {
  if (!test::InThisBuild("animate")) GTEST_SKIP() << "left out of this build";
  test::TempDir dir;
  const LandmarkTake take = SampleTrackedTake(dir);
  ASSERT_EQ(take.NumFrames(), kFrames);
  WriteOpenFaceTake(dir / "openface.csv", take);
  WriteLandmarkJson(dir / "landmarks.json", take);
  ExpectRuns(dir, "animate face.json -o truth.csv");
  CliRun run = ExpectRuns(dir, "track openface.csv --video-size 1280x720 --no-head -o of.csv");
  EXPECT_THAT(run.out, HasSubstr("31 frames in"));
  EXPECT_THAT(run.out, HasSubstr("0 frames held"));
  EXPECT_THAT(run.out, ::testing::Not(HasSubstr("actor:")));  // marker takes only
  const ArkitCurves truth = ReadArkitCsv(dir / "truth.csv"), solved = ReadArkitCsv(dir / "of.csv");
  ASSERT_EQ(solved.rows.size(), static_cast<size_t>(kFrames));
  EXPECT_LT(MaxDifference(truth.Curve("JawOpen"), solved.Curve("JawOpen")), 0.15);
  EXPECT_GT(Max(solved.Curve("MouthSmileLeft")), 0.3);
  // The JSON take, the same points.
  run = ExpectRuns(dir, "track landmarks.json --video-size 1280x720 --no-head -o json.csv");
  EXPECT_LT(MaxDifference(solved.Curve("JawOpen"), ReadArkitCsv(dir / "json.csv").Curve("JawOpen")),
            0.02);
  // The camera as a file is the camera the size gives.
  const TrackingCamera camera = DefaultTrackingCamera(1280, 720);
  char json[200];
  std::snprintf(json, sizeof json,
                "{\"facies_camera\": 1, \"width\": 1280, \"height\": 720, \"fx\": %.17g, "
                "\"fy\": %.17g}\n",
                camera.camera.intrinsics.fx, camera.camera.intrinsics.fy);
  test::WriteText(dir / "camera.json", json);
  ExpectRuns(dir, "track openface.csv --camera camera.json --no-head -o camera.csv");
  EXPECT_LT(
      MaxDifference(solved.Curve("JawOpen"), ReadArkitCsv(dir / "camera.csv").Curve("JawOpen")),
      1e-3);
  // A report and a timeline; a take of another extension is not told apart by its header.
  run = ExpectRuns(dir, "track openface.csv --video-size 1280x720 --report lm.tsv -o lm.json");
  const std::vector<std::string> report = Lines(test::ReadBytes(dir / "lm.tsv"));
  EXPECT_EQ(report.size(), 1u + kFrames);
  EXPECT_THAT(test::ReadBytes(dir / "lm.json"), HasSubstr("\"jaw_open\""));
  fs::copy_file(dir / "openface.csv", dir / "openface.txt");
  ExpectRefused(dir, "track openface.txt -o txt.json", "unknown marker take extension '.txt'");
  ExpectRefused(dir, "track openface.txt --kind landmarks -o txt.json",
                "openface.txt: expected a .csv");
}

// --camera says the video's size: --video-size beside it is refused, not ignored.
TEST(TrackTest, ACameraAndAVideoSizeAreNotBothTaken) {
  test::TempDir dir;
  WriteOpenFaceTake(dir / "openface.csv", SampleTrackedTake(dir));
  test::WriteText(dir / "camera.json",
                  "{\"facies_camera\": 1, \"fx\": 1000, \"fy\": 1000, "
                  "\"cx\": 640, \"cy\": 360}");
  ExpectRefused(dir, "track openface.csv --camera camera.json --video-size 640x480 -o out.json",
                "--video-size");
}

TEST(TrackTest, RefusesMalformedLandmarkTakes) {
  test::TempDir dir;
  const LandmarkTake take = SampleTrackedTake(dir);
  WriteOpenFaceTake(dir / "openface.csv", take);
  const std::vector<std::string> lines = Lines(test::ReadBytes(dir / "openface.csv"));
  // A column missing.
  std::string header = lines[0];
  header.replace(header.find(", y_67"), 6, ", y_x67");
  std::vector<std::string> edited = lines;
  edited[0] = header;
  test::WriteText(dir / "no_y67.csv", JoinLines(edited));
  ExpectRefused(dir, "track no_y67.csv -o out.json", "no_y67.csv:1: no column 'y_67'");
  // A row with a cell too many.
  edited = lines;
  edited[3] += ", 7";
  test::WriteText(dir / "long_row.csv", JoinLines(edited));
  ExpectRefused(dir, "track long_row.csv -o out.json", "long_row.csv:4: ");
  // A garbled number.
  edited = lines;
  std::vector<std::string> cells = Split(edited[2], ',');
  cells[10] = " 1o4.5";
  edited[2] = Join(cells, ',');
  test::WriteText(dir / "garbled.csv", JoinLines(edited));
  ExpectRefused(dir, "track garbled.csv -o out.json", "garbled.csv:3: x_3: expected a number");
  // Times that go back.
  edited = lines;
  cells = Split(edited[3], ',');
  cells[2] = " 0.000";
  edited[3] = Join(cells, ',');
  test::WriteText(dir / "back.csv", JoinLines(edited));
  ExpectRefused(dir, "track back.csv -o out.json", "back.csv:4: time 0");
  // Only a header.
  test::WriteText(dir / "header_only.csv", lines[0] + "\n");
  ExpectRefused(dir, "track header_only.csv -o out.json", "header_only.csv");
  // JSON with a point short of a coordinate.
  test::WriteText(dir / "short.json",
                  "{\"facies_landmarks_2d\": 1, \"fps\": 30, \"frames\": [{\"points\": [[1, 2], "
                  "[3]]}]}");
  ExpectRefused(dir, "track short.json -o out.json", "short.json: frames[0].points");
  test::WriteText(dir / "not.json", "{\"facies_landmarks_2d\": 1, \"fps\": 30, \"frames\": [");
  ExpectRefused(dir, "track not.json -o out.json", "not.json");
  // Options that are not for a landmark take, or out of it.
  ExpectRefused(dir, "track openface.csv --markers face.json -o out.json", "--markers");
  ExpectRefused(dir, "track openface.csv --neutral-frame 31 -o out.json",
                "--neutral-frame 31: the take has");
  ExpectRefused(dir, "track openface.csv --video-size 1280 -o out.json", "--video-size");
  ExpectRefused(dir, "track openface.csv --video-size 0x720 -o out.json", "--video-size");
  ExpectRefused(dir, "track openface.csv --camera nowhere.json -o out.json",
                "nowhere.json: no such file");
  test::WriteText(dir / "bad_camera.json", "{\"facies_camera\": 1, \"fx\": -5, \"fy\": 100}");
  ExpectRefused(dir, "track openface.csv --camera bad_camera.json -o out.json",
                "bad_camera.json: fx");
}

// A take in which no frame can be solved is refused (not an animation at rest): a marker take
// whose rigid markers (two of the four) are never seen, an OpenFace take with success 0 on every
// row.
TEST(TrackTest, ATakeWithNoSolvableFrameIsRefused) {
  Take take;
  const test::TempDir& dir = take.dir;
  ExpectRuns(dir, "markers face.json --rate 30 -o take.csv");
  test::WriteText(dir / "unseen.csv",
                  EditMarkerCsv(test::ReadBytes(dir / "take.csv"), {}, {"FHBD", "NASN"}));
  ExpectRefused(dir, "track unseen.csv -o unseen.json", "unseen.csv");
  const LandmarkTake tracked = SampleTrackedTake(dir);
  WriteOpenFaceTake(dir / "lost.csv", tracked, /*lost=*/true);
  ExpectRefused(dir, "track lost.csv -o lost.json", "lost.csv");
}

TEST(TrackTest, RefusesMalformedMarkerTakes) {
  Take take;
  const test::TempDir& dir = take.dir;
  ExpectRuns(dir, "markers face.json --rate 30 -o take.trc");
  ExpectRuns(dir, "markers face.json --rate 30 -o take.csv");
  const std::string c3d = test::ReadBytes(dir / "take.c3d");
  const std::string trc = test::ReadBytes(dir / "take.trc");
  const std::string csv = test::ReadBytes(dir / "take.csv");

  // C3D: short of its header, its parameters, its frames; garbage; empty.
  test::WriteText(dir / "header.c3d", c3d.substr(0, 100));
  ExpectRefused(dir, "track header.c3d -o out.json",
                "header.c3d: header: the file has 100 bytes, fewer than C3D's 512-byte header");
  test::WriteText(dir / "params.c3d", c3d.substr(0, 700));
  ExpectRefused(dir, "track params.c3d -o out.json", "params.c3d: parameter section: ");
  test::WriteText(dir / "frames.c3d", c3d.substr(0, c3d.size() - 3000));
  ExpectRefused(dir, "track frames.c3d -o out.json", "frames.c3d: frame ");
  std::string garbage(2000, '\0');
  uint32_t state = 12345;
  for (char& c : garbage) c = static_cast<char>((state = state * 1664525u + 1013904223u) >> 24);
  garbage[1] = 0x51;
  test::WriteText(dir / "garbage.c3d", garbage);
  ExpectRefused(dir, "track garbage.c3d -o out.json", "garbage.c3d: header: byte 2 is 81");
  test::WriteText(dir / "empty.c3d", "");
  ExpectRefused(dir, "track empty.c3d -o out.json", "empty.c3d: header: the file has 0 bytes");

  // TRC: a row short of a marker, NumFrames against the rows, a garbled number.
  std::vector<std::string> lines = Lines(trc);
  ASSERT_GT(lines.size(), 10u);
  std::vector<std::string> edited = lines;
  std::vector<std::string> cells = Split(edited[7], '\t');
  cells.resize(cells.size() - 3);
  edited[7] = Join(cells, '\t');
  test::WriteText(dir / "columns.trc", JoinLines(edited));
  ExpectRefused(dir, "track columns.trc -o out.json", "columns.trc:8: expected 92 columns, got 89");
  edited = lines;
  edited.pop_back();
  test::WriteText(dir / "rows.trc", JoinLines(edited));
  ExpectRefused(dir, "track rows.trc -o out.json", "rows.trc: NumFrames is 31 but 30 rows follow");
  edited = lines;
  cells = Split(edited[8], '\t');
  cells[4] = "1o4";
  edited[8] = Join(cells, '\t');
  test::WriteText(dir / "number.trc", JoinLines(edited));
  ExpectRefused(dir, "track number.trc -o out.json", "number.trc:9: marker 'LHBD' Z");
  test::WriteText(dir / "empty.trc", "");
  ExpectRefused(dir, "track empty.trc -o out.json", "empty.trc:1: expected 'PathFileType");

  // CSV: uneven times, frames out of order, a marker with one coordinate, a short row.
  lines = Lines(csv);
  edited = lines;
  cells = Split(edited[6], ',');
  cells[1] = "0.19";
  edited[6] = Join(cells, ',');
  test::WriteText(dir / "uneven.csv", JoinLines(edited));
  ExpectRefused(dir, "track uneven.csv -o out.json",
                "uneven.csv:7: time 0.19 is 0.123333 s after the previous row's, expected about "
                "0.0333333");
  edited = lines;
  cells = Split(edited[6], ',');
  cells[0] = "77";
  edited[6] = Join(cells, ',');
  test::WriteText(dir / "order.csv", JoinLines(edited));
  ExpectRefused(dir, "track order.csv -o out.json", "order.csv:7: frame 77, expected 4");
  edited = lines;
  cells = Split(edited[4], ',');
  cells[2] = "";
  edited[4] = Join(cells, ',');
  test::WriteText(dir / "partial.csv", JoinLines(edited));
  ExpectRefused(dir, "track partial.csv -o out.json",
                "partial.csv:5: marker 'LHBD': some coordinates are missing");
  edited = lines;
  edited[9] = edited[9].substr(0, edited[9].rfind(','));
  test::WriteText(dir / "short.csv", JoinLines(edited));
  ExpectRefused(dir, "track short.csv -o out.json", "short.csv:10: ");
  test::WriteText(dir / "empty.csv", "");
  ExpectRefused(dir, "track empty.csv -o out.json", "empty.csv: expected the header");
  // A landmark take's extension, the wrong kind.
  ExpectRefused(dir, "track take.csv --kind landmarks -o out.json", "take.csv:3: no column 'x_0'");
}

TEST(TrackTest, RefusesWhatIsNotAFile) {
  Take take;
  const test::TempDir& dir = take.dir;
  fs::create_directory(dir / "folder.c3d");
  ASSERT_EQ(mkfifo((dir / "pipe.c3d").c_str(), 0600), 0);
  ASSERT_EQ(mkfifo((dir / "pipe.json").c_str(), 0600), 0);
  ExpectRefused(dir, "track folder.c3d -o out.json", "folder.c3d: is a directory");
  ExpectRefused(dir, "track pipe.c3d -o out.json", "pipe.c3d: is a FIFO");
  ExpectRefused(dir, "track missing.c3d -o out.json", "missing.c3d: no such file");
  ExpectRefused(dir, "track take.c3d --markers folder.c3d -o out.json", "folder.c3d");
  ExpectRefused(dir, "track take.c3d --markers pipe.json -o out.json", "pipe.json: is a FIFO");
  ExpectRefused(dir, "track take.c3d --mesh pipe.json --neutral-frame -1 -o out.json", "pipe.json");
  ExpectRefused(dir, "markers folder.c3d -o out.c3d", "folder.c3d: is a directory");
  ExpectRefused(dir, "markers pipe.json -o out.c3d", "pipe.json: is a FIFO");
  ExpectRefused(dir, "markers face.json --markers pipe.json -o out.c3d", "pipe.json");
  // Not an animation, not a take format.
  ExpectRefused(dir, "markers take.c3d -o out.c3d", "take.c3d");
  ExpectRefused(dir, "markers face.json -o out.xyz", "unknown marker take extension '.xyz'");
}

TEST(TrackTest, RefusesMarkerSetsThatDoNotFitTheTake) {
  Take take;
  const test::TempDir& dir = take.dir;
  const std::string rigid_band =
      R"({"name": "LHBD", "point": [7.561, 7.599, 5.869], "rigid": true})";
  test::WriteText(dir / "typo.json", R"({"facies_markers": 1, "markers": [)" + rigid_band +
                                         R"(, {"name": "N", "landmark": "nose_tpi"}]})");
  ExpectRefused(dir, "track take.c3d --markers typo.json -o out.json",
                "typo.json: markers[1] (marker 'N').landmark: unknown landmark 'nose_tpi'; did you "
                "mean 'nose_tip'?");
  ExpectRefused(dir, "markers face.json --markers typo.json -o out.c3d", "did you mean 'nose_tip'");
  test::WriteText(dir / "none.json", R"({"facies_markers": 1, "markers": []})");
  ExpectRefused(dir, "track take.c3d --markers none.json -o out.json", "none.json: markers");
  test::WriteText(dir / "version.json",
                  R"({"facies_markers": 7, "markers": [)" + rigid_band + "]}");
  ExpectRefused(dir, "track take.c3d --markers version.json -o out.json", "version.json");
  // The default set with two rigid markers renamed: the take shares 2 with it. (--no-identity
  // here and below: the same checks, without loading the morphable model first.)
  std::string set = test::ReadBytes(fs::path(FACIES_TEST_DATA_DIR) / "mocap" / "face30.json");
  for (const char* rigid : {"FHBD", "NASN"}) {
    const std::string quoted = std::string("\"") + rigid + "\"";
    ASSERT_NE(set.find(quoted), std::string::npos) << rigid;
    set.replace(set.find(quoted), quoted.size(), std::string("\"X") + rigid + "\"");
  }
  test::WriteText(dir / "renamed.json", set);
  ExpectRefused(
      dir, "track take.c3d --markers renamed.json --no-identity -o out.json",
      "the take has 2 of the marker set's rigid markers (LHBD, RHBD, XFHBD, XNASN; not in "
      "the take or never seen: XFHBD, XNASN): the head's pose needs at least 3");
  // The take without two of its rigid markers, or without any skin marker.
  ExpectRuns(dir, "markers face.json --rate 30 -o take.csv");
  const std::string csv = test::ReadBytes(dir / "take.csv");
  test::WriteText(dir / "two_rigid.csv", EditMarkerCsv(csv, {"FHBD", "NASN"}, {}));
  ExpectRefused(dir, "track two_rigid.csv --no-identity -o out.json",
                "the take has 2 of the marker set's rigid markers");
  std::vector<std::string> skin;
  for (const std::string& cell : Split(Lines(csv)[2], ',')) {
    const std::string marker = cell.substr(0, cell.rfind('_'));
    if (cell.ends_with("_x") &&
        std::find(std::begin(kRigid), std::end(kRigid), marker) == std::end(kRigid))
      skin.push_back(marker);
  }
  test::WriteText(dir / "rigid_only.csv", EditMarkerCsv(csv, skin, {}));
  ExpectRefused(dir, "track rigid_only.csv --no-identity -o out.json",
                "none of the marker set's skin markers");
  // Every marker lost at the neutral frame.
  std::vector<std::string> lines = Lines(csv);
  std::vector<std::string> cells = Split(lines[3], ',');
  for (size_t i = 2; i < cells.size(); ++i) cells[i] = "";
  lines[3] = Join(cells, ',');
  test::WriteText(dir / "lost_neutral.csv", JoinLines(lines));
  ExpectRefused(dir, "track lost_neutral.csv --no-identity -o out.json",
                "neutral frame 0: too few markers to place the head");
  ExpectRuns(dir, "track lost_neutral.csv --neutral-frame 5 --no-identity -o out.json");
}

// The errors about the take name its file, and the option where one is at fault.
TEST(TrackTest, ErrorsAboutTheTakeNameItsFileAndOption) {
  Take take;
  const test::TempDir& dir = take.dir;
  ExpectRuns(dir, "markers face.json --rate 30 -o take.csv");
  test::WriteText(dir / "two_rigid.csv",
                  EditMarkerCsv(test::ReadBytes(dir / "take.csv"), {"FHBD", "NASN"}, {}));
  ExpectRefused(dir, "track two_rigid.csv -o out.json", "two_rigid.csv");
  ExpectRefused(dir, "track take.c3d --neutral-frame 31 -o out.json", "--neutral-frame");
  ExpectRefused(dir, "track take.c3d --neutral-frame 31 -o out.json", "take.c3d");
}

TEST(TrackTest, RefusesOptionsThatDoNotFitTheTake) {
  Take take;
  const test::TempDir& dir = take.dir;
  ExpectRefused(dir, "track take.c3d --neutral-frame 31 --no-identity -o out.json",
                "take.c3d: --neutral-frame 31: the take has 31 frames (0..30)");
  ExpectRuns(dir, "track take.c3d --neutral-frame 30 --no-identity -o last.json");
  ExpectRuns(dir, "track take.c3d --neutral-frame -1 -o none.json");
  ExpectRefused(dir, "track take.c3d --camera camera.json -o out.json",
                "--camera and --video-size are for landmark takes; this is a marker take");
  ExpectRefused(dir, "track take.c3d --video-size 640x480 -o out.json",
                "--camera and --video-size are for landmark takes");
  ExpectRefused(dir, "track take.c3d --targets morphs -o out.glb",
                "--targets: unknown value 'morphs' (expected params, arkit or baked)");
  ExpectRefused(dir, "track take.c3d -o out.xyz", "out.xyz: unknown animation format '.xyz'");
  ExpectRefused(dir, "track take.c3d --rig nowhere.json -o out.json", "nowhere.json: no such file");
  test::WriteText(dir / "triangle.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  ExpectRefused(dir, "markers face.json --mesh triangle.obj -o out.c3d", "unknown landmark");
}

// A failure with --mesh or the output (a missing or broken --mesh, an -o a take cannot be
// written as: .wav, .tsv) leaves no report behind.
TEST(TrackTest, AFailingOutputLeavesNoReport) {
  Take take;
  const test::TempDir& dir = take.dir;
  ExpectRefused(dir, "track take.c3d --mesh nowhere.glb --report r1.tsv -o out.json",
                "nowhere.glb: no such file");
  test::WriteText(dir / "broken.glb", "glTF, not");
  ExpectRefused(dir, "track take.c3d --mesh broken.glb --report r2.tsv -o out.glb", "broken.glb");
  ExpectRefused(dir, "track take.c3d --report r3.tsv -o out.wav", "out.wav");
  ExpectRefused(dir, "track take.c3d --report r4.tsv -o out.tsv", "out.tsv");
}

// `--report X -o X` with X not there yet is refused before anything is written.
TEST(TrackTest, ReportAndOutputOnOnePathAreRefusedUpFront) {
  Take take;
  ExpectRefused(take.dir, "track take.c3d --report out.json -o out.json", "out.json");
}

TEST(TrackTest, NeverOverwritesAnInput) {
  Take take;
  const test::TempDir& dir = take.dir;
  fs::create_symlink("take.c3d", dir / "link.c3d");
  fs::create_hard_link(dir / "take.c3d", dir / "hard.c3d");
  for (const char* args :
       {"track take.c3d -o take.c3d", "track take.c3d -o ./take.c3d", "track link.c3d -o take.c3d",
        "track hard.c3d -o take.c3d", "track take.c3d -o link.c3d",
        "track take.c3d --report take.c3d -o out.json",
        "track take.c3d --report face.json --markers face.json -o out.json",
        "track take.c3d --mesh face.json -o face.json", "markers face.json -o face.json",
        "markers take.c3d -o take.c3d", "markers face.json --markers take.c3d -o take.c3d"}) {
    ExpectRefused(dir, args, "refusing to overwrite the input file");
  }
  const std::string nested = "../" + dir.path().filename().string() + "/take.c3d";
  ExpectRefused(dir, "track take.c3d -o " + nested, "refusing to overwrite the input file");
  // Over an older output, though, it writes.
  ExpectRuns(dir, "track take.c3d --neutral-frame -1 -o out.json");
  const std::string first = test::ReadBytes(dir / "out.json");
  ExpectRuns(dir, "track take.c3d --neutral-frame -1 --no-head -o out.json");
  EXPECT_NE(test::ReadBytes(dir / "out.json"), first);
}

TEST(TrackTest, RefusesAnOutputInAMissingFolder) {
  Take take;
  const test::TempDir& dir = take.dir;
  ExpectRefused(dir, "track take.c3d -o nowhere/out.json",
                "cannot write 'nowhere/out.json': the folder 'nowhere' does not exist");
  ExpectRefused(dir, "track take.c3d --report nowhere/r.tsv -o out.json",
                "cannot write 'nowhere/r.tsv': the folder 'nowhere' does not exist");
  ExpectRefused(dir, "markers face.json -o nowhere/take.c3d",
                "cannot write 'nowhere/take.c3d': the folder 'nowhere' does not exist");
  // A file where the folder should be.
  ExpectRefused(dir, "track take.c3d -o take.c3d/out.json", "take.c3d/out.json");
}

TEST(TrackTest, UsageErrorsExitTwo) {
  Take take;
  const test::TempDir& dir = take.dir;
  for (const char* args :
       {"track", "track take.c3d", "track take.c3d --neutral-frame -2 -o out.json",
        "track take.c3d --kind video -o out.json", "track take.c3d --fps 0 -o out.json",
        "track take.c3d --filter -1 -o out.json", "track take.c3d --smoothness nan -o out.json",
        "markers face.json", "markers face.json --rate 0.5 -o out.c3d",
        "markers face.json --dropout 1 -o out.c3d", "markers face.json --head-turn 90 -o out.c3d",
        "markers face.json --seed -1 -o out.c3d"}) {
    const auto before = Snapshot(dir);
    const CliRun run = Facies(args, dir);
    EXPECT_EQ(run.code, 2) << args << "\n" << run.err;
    EXPECT_EQ(Changes(before, Snapshot(dir)), std::vector<std::string>{}) << args;
  }
  EXPECT_EQ(Facies("track --help", dir).code, 0);
  EXPECT_EQ(Facies("markers --help", dir).code, 0);
}

// Takes damaged at random (bytes changed, inserted, repeated, cut short): each is read or
// refused, never a crash, and a refusal leaves nothing.
TEST(TrackTest, DamagedTakesNeverCrash) {
  Take take;
  const test::TempDir& dir = take.dir;
  ExpectRuns(dir, "markers face.json --rate 30 -o take.trc");
  ExpectRuns(dir, "markers face.json --rate 30 -o take.csv");
  const std::string originals[] = {test::ReadBytes(dir / "take.c3d"),
                                   test::ReadBytes(dir / "take.trc"),
                                   test::ReadBytes(dir / "take.csv")};
  const char* const extensions[] = {"c3d", "trc", "csv"};
  uint64_t state = 42;
  auto next = [&](uint64_t n) {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return (state >> 33) % n;
  };
  int refused = 0;
  for (int trial = 0; trial < 9; ++trial) {
    std::string bytes = originals[trial % 3];
    switch (next(4)) {
      case 0:
        for (uint64_t k = 0, n = 1 + next(8); k < n; ++k)
          bytes[next(bytes.size())] = static_cast<char>(next(256));
        break;
      case 1:
        bytes.resize(next(bytes.size()));
        break;
      case 2: {
        std::string noise(1 + next(20), '\0');
        for (char& c : noise) c = static_cast<char>(next(256));
        bytes.insert(next(bytes.size()), noise);
        break;
      }
      default: {
        const size_t at = next(bytes.size());
        bytes.insert(at, bytes.substr(at, 1 + next(200)));
      }
    }
    const std::string name = "damaged" + std::to_string(trial) + "." + extensions[trial % 3];
    test::WriteText(dir / name, bytes);
    SCOPED_TRACE(name);
    const CliRun run =
        Facies("track " + name + " --neutral-frame -1 -o out.json", dir, "timeout 60");
    ASSERT_TRUE(run.code == 0 || run.code == 1) << run.code << "\n" << run.err;
    if (run.code == 1) {
      ++refused;
      const std::vector<std::string> messages = Messages(run.err);
      ASSERT_FALSE(messages.empty());
      EXPECT_THAT(messages.back(), StartsWith("facies: error: "));
      EXPECT_FALSE(fs::exists(dir / "out.json"));
    }
    fs::remove(dir / "out.json");
  }
  EXPECT_GT(refused, 4);
}

}  // namespace
}  // namespace facies
