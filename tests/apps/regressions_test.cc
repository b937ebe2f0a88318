// The inputs that broke facies (tests/data/regressions/, from issue #21), each run the way it
// broke, as a user runs the program: under a 4 GB address-space limit and a hang guard, each must
// end in a clean error (exit 1) that names the file and what was expected, with nothing written.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <ostream>
#include <string>

#include "support/cli.h"

namespace facies {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

const std::string kData = FACIES_SOURCE_DIR "/tests/data/regressions/";

struct Regression {
  const char* name;     // the file in tests/data/regressions/, or what the case is
  std::string args;     // the command line; FILE stands for the file's path
  std::string message;  // a part of the one-line error
};

void PrintTo(const Regression& r, std::ostream* os) { *os << r.name; }

std::string Expand(std::string args, const std::string& file) {
  const size_t at = args.find("FILE");
  if (at != std::string::npos) args.replace(at, 4, "'" + kData + file + "'");
  return args;
}

// 4 GB of address space, as the runs that found these had; a hang is killed after 120 s (the
// fixed program answers each in well under a second).
test::CliRun Bounded(const std::string& args, const test::TempDir& dir) {
  return test::Facies(args, dir, "ulimit -v 4000000; timeout -k 5 120");
}

class RegressionTest : public ::testing::TestWithParam<Regression> {};

TEST_P(RegressionTest, EndsInACleanErrorAndWritesNothing) {
  const Regression& r = GetParam();
  if (!test::InThisBuild(r.args)) GTEST_SKIP() << "left out of this build: " << r.args;
  test::TempDir dir;
  const test::CliRun run = Bounded(Expand(r.args, r.name), dir);
  EXPECT_EQ(run.code, 1) << run.err;
  EXPECT_THAT(run.err, HasSubstr("facies: error: ")) << run.err;
  EXPECT_THAT(run.err, HasSubstr(r.message));
  EXPECT_THAT(run.err, Not(HasSubstr("internal error")));
  EXPECT_LT(run.err.size(), 600u) << "the message echoes too much";
  EXPECT_TRUE(std::filesystem::is_empty(dir.path())) << "something was written";
}

INSTANTIATE_TEST_SUITE_P(
    Files, RegressionTest,
    ::testing::Values(
        Regression{"ply-metadata-crash.ply", "info FILE",
                   "ply-metadata-crash.ply:4: expected 'element <name> <count>'"},
        Regression{"surf_implicit_sp_deep_union_100k.json", "surface FILE -o o.ply",
                   "surf_implicit_sp_deep_union_100k.json:1: JSON nested more than 256 deep"},
        Regression{"landmarks_sp_point_1e300.json",
                   "rig fit '" FACIES_SOURCE_DIR "/data/head.glb' --landmarks FILE -o o.ply",
                   "landmarks_sp_point_1e300.json: landmarks.nose_tip: expected coordinates "
                   "within +-1e+06, got [1e+300,0,0]"},
        Regression{"ssml_sp_audio_src.txt", "say --ssml \"$(cat FILE)\" -o o.json",
                   "SSML at character 8: element <audio> is not accepted (it reads a file)"},
        Regression{"scene_sp_duration_1e9.json", "animate FILE -o o.json",
                   "scene_sp_duration_1e9.json: duration: expected seconds in (0, 3600], got "
                   "1000000000.0"},
        Regression{"scene_sp_duration_1e300.json", "animate FILE -o o.json",
                   "scene_sp_duration_1e300.json: duration: expected seconds in (0, 3600], got "
                   "1e+300"},
        Regression{"scene_type_duration_big.json", "animate FILE -o o.json",
                   "scene_type_duration_big.json: duration: expected seconds in (0, 3600], got "
                   "2147483648"},
        Regression{"scene_type_duration_num.json", "animate FILE -o o.json",
                   "scene_type_duration_num.json: duration: "},
        Regression{"scene_mut015.json", "animate FILE -o o.json",
                   "scene_mut015.json: duration: expected seconds in (0, 3600], got "
                   "9223372036854775807"},
        Regression{"scene_sp_say_start_1e6.json", "animate FILE -o o.json",
                   "scene_sp_say_start_1e6.json: say[0].start: expected seconds in [0, 3600], got "
                   "1000000.0"},
        Regression{"scene_sp_say_start_1e300.json", "animate FILE -o o.json",
                   "scene_sp_say_start_1e300.json: say[0].start: expected seconds in [0, "
                   "3600], got 1e+300"},
        Regression{"scene_sp_say_long_1MB.json", "animate FILE -o o.json",
                   "scene_sp_say_long_1MB.json: say[0].text: the scene's lines add up to more "
                   "than the 20000 bytes"},
        Regression{"gltf_sp_acc_count_2p31.gltf", "convert FILE o.obj",
                   "gltf_sp_acc_count_2p31.gltf: accessor 0 (primitive 0 POSITION): 2147483648 "
                   "elements run past the end of buffer view"},
        Regression{"gltf_sp_acc_count_2p32m1.gltf", "convert FILE o.obj",
                   "gltf_sp_acc_count_2p32m1.gltf: accessor 4 (primitive 0 indices): 4294967295 "
                   "elements run past the end of buffer view"},
        Regression{"gltf_trunc50.gltf", "convert FILE o.obj",
                   "gltf_trunc50.gltf: not a valid glTF file: "},
        Regression{"surf_bump_seed.json", "surface FILE --tolerance 1e-300 -o o.ply",
                   "surf_bump_seed.json: tessellation: tolerance 1e-300 needs more than 1048576 "
                   "cells"},
        Regression{"surf_nurbs_sp_tol_1e-300.json", "surface FILE -o o.ply",
                   "surf_nurbs_sp_tol_1e-300.json: tessellation: tolerance 1e-300 needs more"},
        Regression{"surf_implicit_sp_grid_1e300.json", "surface FILE -o o.ply",
                   "surf_implicit_sp_grid_1e300.json: grid.min: expected coordinates within "
                   "+-1e+06, got [-1e+300,-1,-1]"},
        Regression{"surf_nurbs_midnum_2147483648.json", "surface FILE -o o.ply",
                   "surf_nurbs_midnum_2147483648.json: points[14]: expected coordinates within "
                   "+-1e+06"},
        Regression{"surf_nurbs_midnum_4294967296.json", "surface FILE -o o.ply",
                   "surf_nurbs_midnum_4294967296.json: points[14]: expected coordinates within "
                   "+-1e+06"},
        Regression{"tsv_sp_id_long.tsv", "say --batch FILE --format tsv -o .",
                   "tsv_sp_id_long.tsv:1: id 'AAAAAAAAAA"}),
    [](const ::testing::TestParamInfo<Regression>& info) {
      std::string name;
      for (const char c : std::string(info.param.name)) name += std::isalnum(c) ? c : '_';
      return name;
    });

// make_csv_rows_500k.py's take: take_seed.csv's header and 500,000 rows (65 MB).
TEST(RegressionTest, AHalfMillionRowTakeIsRefusedBeforeItIsRead) {
  if (!test::InThisBuild("animate")) GTEST_SKIP() << "left out of this build";
  test::TempDir dir;
  std::ifstream seed(kData + "take_seed.csv");
  std::string header, row;
  std::getline(seed, header);
  std::getline(seed, row);
  std::ofstream out(dir / "csv_rows_500k.csv");
  out << header << '\n';
  char timecode[32];
  const size_t at = row.find("00:00:00:00.000");
  ASSERT_NE(at, std::string::npos);
  for (int i = 0; i < 500000; ++i) {
    std::snprintf(timecode, sizeof timecode, "%02d:%02d:%02d:%02d.000", i / 216000, i / 3600 % 60,
                  i / 60 % 60, i % 60);
    row.replace(at, 15, timecode);
    out << row << '\n';
  }
  out.close();
  const test::CliRun run = Bounded("animate csv_rows_500k.csv -o o.json", dir);
  EXPECT_EQ(run.code, 1) << run.err;
  EXPECT_THAT(run.err, HasSubstr("csv_rows_500k.csv: has 500001 rows, more than the 216000"));
  EXPECT_FALSE(std::filesystem::exists(dir / "o.json"));
}

// A FIFO would block a reader forever: refused at once, saying what it is.
TEST(RegressionTest, AFifoIsRefusedNotWaitedOn) {
  test::TempDir dir;
  ASSERT_EQ(test::Shell("mkfifo pipe", dir), 0);
  for (const char* args : {"info pipe", "say --audio pipe --text 'Hi.' -o o.json",
                           "animate pipe -o o.json", "rig fit pipe --landmarks pipe -o o.ply"}) {
    if (!test::InThisBuild(args)) continue;
    const test::CliRun run = Bounded(args, dir);
    EXPECT_EQ(run.code, 1) << args << ": " << run.err;
    EXPECT_THAT(run.err, HasSubstr("pipe: is a FIFO (named pipe), expected a regular file"))
        << args;
  }
  if (!test::InThisBuild("say")) return;
  const test::CliRun run = Bounded("say --audio /dev/zero --text 'Hi.' -o o.json", dir);
  EXPECT_EQ(run.code, 1);
  EXPECT_THAT(run.err, HasSubstr("/dev/zero: is a character device, expected a regular file"));
}

// Values that were accepted although wrong, and messages that blamed the wrong thing.
TEST(RegressionTest, WrongValuesAreRefusedNamingTheOption) {
  test::TempDir dir;
  const std::pair<const char*, const char*> cases[] = {
      {"render --size 4294967360x64 -o f.png", "--size: width 4294967360"},
      {"render --yaw nan -o f.png", "--yaw: expected a number in [-360, 360], got 'nan'"},
      {"render '" FACIES_SOURCE_DIR "/examples/scenes/greeting.json' --fps nan -o f.mp4",
       "--fps: expected a number in [1, 240], got 'nan'"},
      {"animate '" FACIES_SOURCE_DIR "/examples/scenes/greeting.json' --fps nan -o f.json",
       "--fps: expected a number in [1, 240], got 'nan'"},
      {"say --batch x.tsv -j 0 -o .", "--jobs: expected a whole number in 1..256, got '0'"},
      {"say --batch x.tsv -j -5 -o .", "expected a whole number in 1..256, got '-5'"},
      {"say --batch x.tsv -j 100000 -o .", "got '100000'"},
      {"head --identity-seed 18446744073709551616 -o h.obj", "got '18446744073709551616'"},
      {"head --identity-seed -1 -o h.obj", "got '-1'"},
      {"surface '" FACIES_SOURCE_DIR "/examples/surfaces/bump.json' --tolerance nan -o s.obj",
       "--tolerance: expected a number in (0, 1e+06], got 'nan'"},
      {"pose --muscle jaw_open=nan --clamp -o p.obj",
       "--muscle: expected NAME=VALUE with a finite number, got 'jaw_open=nan'"},
  };
  for (const auto& [args, message] : cases) {
    if (!test::InThisBuild(args)) continue;
    const test::CliRun run = Bounded(args, dir);
    EXPECT_NE(run.code, 0) << args;
    EXPECT_NE(run.code, 3) << args << ": " << run.err;
    EXPECT_THAT(run.err, HasSubstr(message)) << args;
  }
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
}

TEST(RegressionTest, LongValuesAreCutInMessages) {
  test::TempDir dir;
  const std::string long_value(5000, 'q');
  for (const std::string option : {"--camera", "--shading"}) {
    if (!test::InThisBuild("render")) break;
    const test::CliRun run = Bounded("render " + option + " " + long_value + " -o f.png", dir);
    EXPECT_EQ(run.code, 1) << run.err;
    EXPECT_THAT(run.err, HasSubstr("... (5000 characters)"));
    EXPECT_LT(run.err.size(), 400u);
  }
  if (!test::InThisBuild("say")) return;
  const test::CliRun run = Bounded("say --voice " + long_value + " 'Hi.' -o o.json", dir);
  EXPECT_EQ(run.code, 1) << run.err;
  EXPECT_LT(run.err.size(), 400u);
}

}  // namespace
}  // namespace facies
