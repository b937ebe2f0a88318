#include "facies/mocap/landmark_take.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>
#include <vector>

#include "facies/core/limits.h"
#include "facies/mocap/tracking_camera.h"
#include "support/test_meshes.h"

namespace facies {
namespace {

using ::testing::HasSubstr;

// The pixel a test file writes for point i of frame f.
float X(int f, int i) { return 100.0f + 2.0f * i + 0.25f * f; }
float Y(int f, int i) { return 300.0f - 1.5f * i + 0.5f * f; }

std::string Num(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%g", x);
  return buffer;
}

// An OpenFace 2.0 FeatureExtraction header: its ", " separators and a sample of its other
// columns around the ones facies reads.
std::string OpenFaceHeader(bool with_3d = true) {
  std::string h =
      "frame, face_id, timestamp, confidence, success, gaze_0_x, gaze_0_y, gaze_0_z, "
      "gaze_angle_x, gaze_angle_y, eye_lmk_x_0, eye_lmk_y_0, eye_lmk_X_0, pose_Tx, "
      "pose_Rx";
  for (const char* axis : {"x", "y"}) {
    for (int i = 0; i < kTrackedLandmarks; ++i) h += ", " + std::string(axis) + "_" + Num(i);
  }
  if (with_3d) {
    for (const char* axis : {"X", "Y", "Z"}) {
      for (int i = 0; i < kTrackedLandmarks; ++i) h += ", " + std::string(axis) + "_" + Num(i);
    }
  }
  return h + ", p_scale, p_0, AU01_r, AU45_c";
}

std::string OpenFaceRow(int frame, int face, double time, double confidence, int success,
                        bool with_3d = true) {
  const int f = frame - 1;
  std::string r = Num(frame) + ", " + Num(face) + ", " + Num(time) + ", " + Num(confidence) + ", " +
                  Num(success) + ", 0.1, 0.2, -0.97, " + Num(0.01 * f) + ", " + Num(-0.02 * f) +
                  ", 1, 2, 3, 4, 5";
  for (int i = 0; i < kTrackedLandmarks; ++i) r += ", " + Num(X(f, i) + 1000 * face);
  for (int i = 0; i < kTrackedLandmarks; ++i) r += ", " + Num(Y(f, i));
  if (with_3d) {
    for (int i = 0; i < kTrackedLandmarks; ++i) r += ", " + Num(0.5 * i);
    for (int i = 0; i < kTrackedLandmarks; ++i) r += ", " + Num(-0.5 * i);
    for (int i = 0; i < kTrackedLandmarks; ++i) r += ", " + Num(500 + i + f);
  }
  return r + ", 1.1, 0.3, 1.5, 0";
}

TEST(LandmarkTake, ReadsOpenFaceCsvTheLowestFaceAndFailedFrames) {
  // Two faces (face 1's rows come first in each frame), frame 3 lost by the tracker.
  std::string text = OpenFaceHeader() + "\n";
  const double times[] = {0.0, 0.033, 0.067, 0.1};
  for (int frame = 1; frame <= 4; ++frame) {
    text += OpenFaceRow(frame, 1, times[frame - 1], 0.5, 1) + "\n";
    text += OpenFaceRow(frame, 0, times[frame - 1], frame == 3 ? 0.0 : 0.98, frame == 3 ? 0 : 1) +
            "\r\n";
  }
  const LandmarkTake take = LandmarkTakeFromCsv(text, "of.csv");
  ASSERT_EQ(take.NumFrames(), 4);
  EXPECT_NEAR(take.rate, 30.0, 1e-9);  // 0.1 s over 3 steps, not 1 / 0.033
  EXPECT_DOUBLE_EQ(take.times[0], 0.0);
  EXPECT_DOUBLE_EQ(take.times[3], 0.1);
  ASSERT_EQ(take.points.size(), 4u * kTrackedLandmarks);
  ASSERT_EQ(take.points_3d.size(), 4u * kTrackedLandmarks);
  ASSERT_EQ(take.gaze.size(), 4u);
  for (int f : {0, 1, 3}) {
    for (int i : {0, 30, 67}) {
      EXPECT_FLOAT_EQ(take.At(f, i).x(), X(f, i)) << f << " " << i;  // face 0, not face 1
      EXPECT_FLOAT_EQ(take.At(f, i).y(), Y(f, i));
    }
    EXPECT_FLOAT_EQ(take.points_3d[f * kTrackedLandmarks + 67].z(), 500.0f + 67 + f);
    EXPECT_FLOAT_EQ(take.confidence[f], 0.98f);
  }
  EXPECT_NEAR(take.gaze[1].x(), 0.01f, 1e-7);
  EXPECT_NEAR(take.gaze[1].y(), -0.02f, 1e-7);
  // The failed frame keeps its time and confidence; its points and gaze are NaN.
  EXPECT_FLOAT_EQ(take.confidence[2], 0.0f);
  for (int i = 0; i < kTrackedLandmarks; ++i) {
    EXPECT_TRUE(std::isnan(take.At(2, i).x()) && std::isnan(take.At(2, i).y()));
    EXPECT_TRUE(std::isnan(take.points_3d[2 * kTrackedLandmarks + i].z()));
  }
  EXPECT_TRUE(std::isnan(take.gaze[2].x()));
}

TEST(LandmarkTake, OpenFaceWithout3dOrFaceIdAndRoundedTimestamps) {
  // OpenFace's timestamps are rounded to milliseconds; one frame (the fifth) was dropped.
  std::string header = OpenFaceHeader(false);
  header.replace(header.find("face_id, "), 9, "");
  std::string text = header + "\n";
  int frame = 1;
  for (int n = 0; n < 12; ++n, ++frame) {
    if (n == 4) ++frame;
    std::string row =
        OpenFaceRow(frame, 0, std::round((frame - 1) * 1000.0 / 30.0) / 1000.0, 0.9, 1, false);
    row.erase(row.find(", 0, "), 3);  // the face_id cell
    text += row + "\n";
  }
  const LandmarkTake take = LandmarkTakeFromCsv(text, "of.csv");
  EXPECT_EQ(take.NumFrames(), 12);
  EXPECT_NEAR(take.rate, 30.0, 0.05);
  EXPECT_TRUE(take.points_3d.empty());
  EXPECT_EQ(take.gaze.size(), 12u);
}

std::string PlainHeader(bool interleaved, bool with_time = true) {
  std::string h = with_time ? "frame,time" : "frame";
  if (interleaved) {
    for (int i = 0; i < kTrackedLandmarks; ++i) h += ",x_" + Num(i) + ",y_" + Num(i);
  } else {
    for (int i = 0; i < kTrackedLandmarks; ++i) h += ",x_" + Num(i);
    for (int i = 0; i < kTrackedLandmarks; ++i) h += ",y_" + Num(i);
  }
  return h;
}

// Frame f's row; point 5 of frame 1 is missing ("nan" and an empty cell).
std::string PlainRow(int f, bool interleaved, bool with_time = true) {
  auto x = [&](int i) { return f == 1 && i == 5 ? std::string("nan") : Num(X(f, i)); };
  auto y = [&](int i) { return f == 1 && i == 5 ? std::string() : Num(Y(f, i)); };
  std::string r = Num(f) + (with_time ? "," + Num(f / 25.0) : "");
  if (interleaved) {
    for (int i = 0; i < kTrackedLandmarks; ++i) r += "," + x(i) + "," + y(i);
  } else {
    for (int i = 0; i < kTrackedLandmarks; ++i) r += "," + x(i);
    for (int i = 0; i < kTrackedLandmarks; ++i) r += "," + y(i);
  }
  return r;
}

TEST(LandmarkTake, ReadsPlainCsvInBothColumnOrders) {
  for (const bool interleaved : {true, false}) {
    std::string text = PlainHeader(interleaved) + "\n";
    for (int f = 0; f < 3; ++f) text += PlainRow(f, interleaved) + "\n";
    const LandmarkTake take = LandmarkTakeFromCsv(text, "plain.csv");
    ASSERT_EQ(take.NumFrames(), 3) << interleaved;
    EXPECT_NEAR(take.rate, 25.0, 1e-9);
    EXPECT_NEAR(take.times[2], 0.08, 1e-12);
    EXPECT_FLOAT_EQ(take.At(2, 67).x(), X(2, 67));
    EXPECT_FLOAT_EQ(take.At(2, 67).y(), Y(2, 67));
    EXPECT_TRUE(std::isnan(take.At(1, 5).x()) && std::isnan(take.At(1, 5).y()));
    EXPECT_FALSE(std::isnan(take.At(1, 6).x()));
    EXPECT_EQ(take.confidence, std::vector<float>(3, 1.0f));
    EXPECT_TRUE(take.points_3d.empty());
    EXPECT_TRUE(take.gaze.empty());
  }
}

TEST(LandmarkTake, PlainCsvWithoutTimesUsesTheFpsComment) {
  // Frames 0, 1 and 3: the frame numbers place them (frame 2 was not tracked).
  std::string text = "# tracked by my tracker\n# fps: 25\n" + PlainHeader(true, false) + "\n";
  for (int f : {0, 1, 3}) text += PlainRow(f, true, false) + "\n";
  LandmarkTake take = LandmarkTakeFromCsv(text, "plain.csv");
  EXPECT_DOUBLE_EQ(take.rate, 25.0);
  EXPECT_EQ(take.times, (std::vector<double>{0.0, 0.04, 0.12}));
  // Without a frame column, the rows are the frames.
  std::string header = PlainHeader(true, false).substr(6);
  text = "# fps: 50\n" + header + "\n";
  for (int f : {0, 1, 3}) text += PlainRow(f, true, false).substr(Num(f).size() + 1) + "\n";
  take = LandmarkTakeFromCsv(text, "plain.csv");
  EXPECT_EQ(take.times, (std::vector<double>{0.0, 0.02, 0.04}));
  // A time column and the comment: the times from the column, the rate from the comment.
  text = "# fps: 24\n" + PlainHeader(true) + "\n" + PlainRow(0, true) + "\n";
  take = LandmarkTakeFromCsv(text, "plain.csv");
  EXPECT_DOUBLE_EQ(take.rate, 24.0);
  EXPECT_EQ(take.NumFrames(), 1);
}

std::string JsonFrame(int f, bool with_time) {
  nlohmann::json points = nlohmann::json::array();
  for (int i = 0; i < kTrackedLandmarks; ++i) {
    if (f == 1 && i == 12) {
      points.push_back(nullptr);
    } else {
      points.push_back({X(f, i), Y(f, i)});
    }
  }
  nlohmann::json frame = {{"points", points}};
  if (with_time) frame["time"] = 10.0 + f / 30.0;
  if (f == 0) frame["confidence"] = 0.5;
  return frame.dump();
}

TEST(LandmarkTake, ReadsJsonWithNulls) {
  const std::string text = R"({"facies_landmarks_2d": 1, "fps": 30, "note": "mine", "frames": [)" +
                           JsonFrame(0, true) + "," + JsonFrame(1, true) + "," +
                           JsonFrame(2, true) + "]}";
  const LandmarkTake take = LandmarkTakeFromJson(text, "take.json");
  ASSERT_EQ(take.NumFrames(), 3);
  EXPECT_DOUBLE_EQ(take.rate, 30.0);
  EXPECT_DOUBLE_EQ(take.times[0], 0.0);  // relative to the first frame
  EXPECT_NEAR(take.times[2], 2.0 / 30.0, 1e-12);
  EXPECT_EQ(take.confidence, (std::vector<float>{0.5f, 1.0f, 1.0f}));
  EXPECT_TRUE(std::isnan(take.At(1, 12).x()));
  EXPECT_FLOAT_EQ(take.At(1, 13).x(), X(1, 13));
  EXPECT_FLOAT_EQ(take.At(2, 67).y(), Y(2, 67));
  // Without "time", frame i is at i / fps; without "fps", the rate comes from the times.
  const LandmarkTake untimed =
      LandmarkTakeFromJson(R"({"facies_landmarks_2d": 1, "fps": 20, "frames": [)" +
                               JsonFrame(0, false) + "," + JsonFrame(1, false) + "]}",
                           "take.json");
  EXPECT_EQ(untimed.times, (std::vector<double>{0.0, 0.05}));
  const LandmarkTake unrated =
      LandmarkTakeFromJson(R"({"facies_landmarks_2d": 1, "frames": [)" + JsonFrame(0, true) + "," +
                               JsonFrame(1, true) + "]}",
                           "take.json");
  EXPECT_NEAR(unrated.rate, 30.0, 1e-6);
}

std::string ErrorOfCsv(const std::string& text) {
  return test::ErrorOf([&] { LandmarkTakeFromCsv(text, "t.csv"); });
}
std::string ErrorOfJson(const std::string& text) {
  return test::ErrorOf([&] { LandmarkTakeFromJson(text, "t.json"); });
}

TEST(LandmarkTake, CsvErrorsNameTheLineAndColumn) {
  const std::string header = PlainHeader(true);
  const std::string row0 = PlainRow(0, true), row2 = PlainRow(2, true);
  EXPECT_EQ(ErrorOfCsv(""), "t.csv: the file is empty");
  EXPECT_EQ(ErrorOfCsv("# fps: 30\n\n"),
            "t.csv: no header line (expected frame,time,x_0,... or OpenFace's)");
  EXPECT_EQ(ErrorOfCsv(header + "\n"), "t.csv: no rows after the header");
  std::string missing = header;
  missing.replace(missing.find(",x_12,"), 6, ",x_1,");
  EXPECT_THAT(ErrorOfCsv(missing + "\n" + row0),
              HasSubstr("t.csv:1: column 'x_1' appears more than once"));
  missing = header;
  missing.replace(missing.find(",x_12,"), 6, ",z_12,");
  EXPECT_EQ(ErrorOfCsv(missing + "\n" + row0),
            "t.csv:1: no column 'x_12' (expected x_0..x_67 and y_0..y_67, the 68 landmarks in "
            "pixels)");
  EXPECT_EQ(ErrorOfCsv(PlainHeader(true, false) + "\n" + PlainRow(0, true, false)),
            "t.csv:1: no 'time' or 'timestamp' column and no '# fps: N' line before the header "
            "(expected one of them)");
  EXPECT_EQ(ErrorOfCsv("# fps: fast\n" + header),
            "t.csv:1: expected '# fps: <frames per "
            "second>', got '# fps: fast'");
  EXPECT_EQ(ErrorOfCsv("\n# fps: 5000\n" + header),
            "t.csv:2: a rate of 5000 fps, expected one in [1, 1000]");
  EXPECT_EQ(ErrorOfCsv(header + "\n" + row0 + "\n" + row2 + ",7\n"),
            "t.csv:3: 139 cells, expected 138 (as the header)");
  std::string bad = row2;
  bad.replace(bad.find(",104.5,"), 7, ",1o4.5,");  // x_2 of frame 2
  EXPECT_EQ(ErrorOfCsv(header + "\n" + row0 + "\n\n" + bad),
            "t.csv:4: x_2: expected a number within +-1e+06 or an empty cell, got '1o4.5'");
  bad = row2;
  bad.replace(0, bad.find(',', 2), "2,0");
  EXPECT_EQ(ErrorOfCsv(header + "\n" + row0 + "\n" + bad),
            "t.csv:3: time 0 is not after the previous frame's 0");
  bad = row0;
  bad.replace(0, bad.find(',', 2), "0,soon");
  EXPECT_EQ(ErrorOfCsv(header + "\n" + bad), "t.csv:2: time: expected a number, got 'soon'");
  EXPECT_EQ(ErrorOfCsv(header + "\n" + row0),
            "t.csv: one frame and no '# fps: N' line: the rate is unknown");
  // OpenFace's own columns.
  const std::string of = OpenFaceHeader() + "\n";
  EXPECT_EQ(ErrorOfCsv(of + OpenFaceRow(1, 0, 0.0, 0.9, 2)),
            "t.csv:2: success: expected 0 or 1, got '2'");
  EXPECT_EQ(ErrorOfCsv(of + OpenFaceRow(1, 0, 0.0, 1.5, 1)),
            "t.csv:2: confidence: expected a number in [0, 1], got '1.5'");
  std::string fractional_face = OpenFaceRow(2, 1, 0.1, 0.9, 1);
  fractional_face.replace(0, 5, "2, 1.5,");
  EXPECT_EQ(ErrorOfCsv(of + OpenFaceRow(1, 0, 0.0, 0.9, 1) + "\n" + fractional_face),
            "t.csv:3: face_id: expected a whole number, got '1.5'");
  std::string no_z = OpenFaceHeader();
  no_z.replace(no_z.find(", Z_40,"), 7, ", W_40,");
  EXPECT_THAT(ErrorOfCsv(no_z + "\n"), HasSubstr("t.csv:1: no column 'Z_40' (expected X_0..X_67"));
  std::string one_gaze = OpenFaceHeader();
  one_gaze.replace(one_gaze.find("gaze_angle_y"), 12, "gaze_angle_q");
  EXPECT_THAT(ErrorOfCsv(one_gaze + "\n"), HasSubstr("t.csv:1: gaze_angle_x without gaze_angle_y"));
}

TEST(LandmarkTake, CsvRefusesTooManyRowsBeforeReadingThem) {
  const std::string text = PlainHeader(true) + std::string(limits::kMaxTakeRows + 200, '\n');
  EXPECT_THAT(ErrorOfCsv(text), HasSubstr("t.csv: has 216200 frames, more than the 216000"));
}

TEST(LandmarkTake, JsonErrorsNameTheField) {
  const std::string head = R"({"facies_landmarks_2d": 1, "fps": 30, "frames": [)";
  EXPECT_EQ(ErrorOfJson(R"({"frames": []})"),
            "t.json: expected a facies 2D landmark take ({\"facies_landmarks_2d\": 1, \"frames\": "
            "[...]})");
  EXPECT_EQ(ErrorOfJson(R"({"facies_landmarks_2d": 2, "frames": []})"),
            "t.json: facies_landmarks_2d: written by a newer facies (version 2; this one reads up "
            "to 1): upgrade facies");
  EXPECT_EQ(ErrorOfJson(head + "]}"), "t.json: frames: no frames (expected at least one)");
  EXPECT_EQ(ErrorOfJson(R"({"facies_landmarks_2d": 1, "fps": 0, "frames": []})"),
            "t.json: fps: expected frames per second in [1, 1000], got 0");
  EXPECT_EQ(ErrorOfJson(R"({"facies_landmarks_2d": 1, "frames": {}})"),
            "t.json: frames: expected an array of frames, got {}");
  std::string frame = JsonFrame(0, true);
  std::string bad = JsonFrame(2, true);
  bad.replace(bad.find("[124.5,283.0]"), 13, "[124.0]");  // points[12]
  EXPECT_EQ(ErrorOfJson(head + frame + "," + bad + "]}"),
            "t.json: frames[1].points[12]: expected [x, y], got [124.0]");
  bad = frame;
  bad.replace(bad.find("[124.0,282.0]"), 13, "[124.0,2e7]");
  EXPECT_EQ(ErrorOfJson(head + bad + "]}"),
            "t.json: frames[0].points[12]: expected pixels within +-1e+06, got [124.0,20000000.0]");
  bad = frame;
  bad.replace(bad.find("[124.0,282.0],"), 14, "");
  EXPECT_THAT(ErrorOfJson(head + bad + "]}"),
              HasSubstr("t.json: frames[0].points: expected an array of 68 [x, y] or null, got"));
  bad = frame;
  bad.replace(bad.find("\"confidence\":0.5"), 16, "\"confidence\":2");
  EXPECT_EQ(ErrorOfJson(head + bad + "]}"),
            "t.json: frames[0].confidence: expected a number in [0, 1], got 2");
  EXPECT_EQ(ErrorOfJson(head + frame + "," + frame + "]}"),
            "t.json: frames[1].time: time 10 is not after the previous frame's 10");
  EXPECT_EQ(ErrorOfJson(head + frame + "," + JsonFrame(1, false) + "]}"),
            "t.json: frames[1].time: missing (expected seconds)");
  EXPECT_EQ(ErrorOfJson(head + JsonFrame(0, false) + "," + JsonFrame(1, true) + "]}"),
            "t.json: frames[1].time: frames[0] has no time, so none may have one (times are "
            "index / fps)");
  EXPECT_EQ(ErrorOfJson(R"({"facies_landmarks_2d": 1, "frames": [)" + JsonFrame(0, false) + "]}"),
            "t.json: frames[0].time: missing (expected seconds, or \"fps\" at the top level)");
  EXPECT_EQ(ErrorOfJson(R"({"facies_landmarks_2d": 1, "frames": [)" + frame + "]}"),
            "t.json: fps: missing (one frame: the rate is unknown)");
  EXPECT_EQ(ErrorOfJson(head + "[1, 2]]}"),
            "t.json: frames[0]: expected an object with \"points\", got [1,2]");
}

TEST(LandmarkTake, ReadsByExtension) {
  test::TempDir dir;
  std::string csv = PlainHeader(true) + "\n";
  for (int f = 0; f < 2; ++f) csv += PlainRow(f, true) + "\n";
  test::WriteText(dir / "take.CSV", csv);
  EXPECT_EQ(ReadLandmarkTake(dir / "take.CSV").NumFrames(), 2);
  test::WriteText(dir / "take.json", R"({"facies_landmarks_2d": 1, "fps": 30, "frames": [)" +
                                         JsonFrame(0, false) + "]}");
  EXPECT_EQ(ReadLandmarkTake(dir / "take.json").NumFrames(), 1);
  const std::string txt = (dir / "take.txt").string();
  EXPECT_EQ(test::ErrorOf([&] { ReadLandmarkTake(txt); }),
            txt + ": expected a .csv (OpenFace 2.0 or frame,time,x_0,...) or .json landmark take");
}

TEST(LandmarkTake, ValidateChecksSizesAndTimes) {
  LandmarkTake take;
  take.rate = 30;
  take.times = {0.0, 0.1};
  take.points.assign(2 * kTrackedLandmarks, Vec2f::Zero());
  take.confidence = {1.0f, 1.0f};
  EXPECT_EQ(test::ErrorOf([&] { take.Validate("w"); }), "");
  take.points.pop_back();
  EXPECT_EQ(test::ErrorOf([&] { take.Validate("w"); }),
            "w: 135 points for 2 frames, expected 68 per frame");
  take.points.push_back(Vec2f::Zero());
  take.gaze.resize(1);
  EXPECT_EQ(test::ErrorOf([&] { take.Validate("w"); }),
            "w: 1 gaze angles for 2 frames, expected none or one per frame");
  take.gaze.clear();
  take.times[1] = 0.0;
  EXPECT_EQ(test::ErrorOf([&] { take.Validate("w"); }),
            "w: frame 1: time 0 s is not after the previous frame's 0");
  take.times[1] = 0.1;
  take.rate = 0.0;
  EXPECT_EQ(test::ErrorOf([&] { take.Validate("w"); }),
            "w: a rate of 0 fps, expected one in [1, 1000]");
}

// --- tracking cameras ---

TEST(TrackingCamera, ReadsTheSingleCameraForm) {
  const TrackingCamera c = TrackingCameraFromJson(
      R"({"facies_camera": 1, "width": 1280, "height": 720, "fx": 1000, "fy": 1001,
          "cx": 641.5, "cy": 359.5, "k1": -0.1, "k2": 0.01, "skew": 0.5})",
      "cam.json");
  EXPECT_EQ(c.width, 1280);
  EXPECT_EQ(c.height, 720);
  EXPECT_EQ(c.camera.intrinsics.fx, 1000);
  EXPECT_EQ(c.camera.intrinsics.fy, 1001);
  EXPECT_EQ(c.camera.intrinsics.cx, 641.5);
  EXPECT_EQ(c.camera.intrinsics.cy, 359.5);
  EXPECT_EQ(c.camera.intrinsics.skew, 0.5);
  EXPECT_EQ(c.camera.distortion.k1, -0.1);
  EXPECT_EQ(c.camera.distortion.k2, 0.01);
  EXPECT_TRUE(c.camera.rotation.isIdentity());
  EXPECT_TRUE(c.camera.translation.isZero());
  // The principal point defaults to the centre when the size is given.
  const TrackingCamera d = TrackingCameraFromJson(
      R"({"facies_camera": 1, "width": 640, "height": 480, "fx": 500, "fy": 500})", "cam.json");
  EXPECT_EQ(d.camera.intrinsics.cx, 320);
  EXPECT_EQ(d.camera.intrinsics.cy, 240);
  EXPECT_EQ(d.camera.distortion.k1, 0.0);
}

TEST(TrackingCamera, RoundTripsACalibratedCameraAsCaptureWritesIt) {
  // The document of capture's CamerasDocument (facies calibrate): K, R, t, distortion, P.
  Camera camera;
  camera.intrinsics = {812.25, 809.5, 322.125, 241.75, 0.25};
  camera.distortion = {-0.0625, 0.015625};
  camera.rotation = Eigen::AngleAxisd(0.3, Eigen::Vector3d(0, 1, 0)).toRotationMatrix();
  camera.translation = {0.5, -1.0, 40.0};
  auto rows = [](const auto& m) {
    nlohmann::ordered_json out = nlohmann::ordered_json::array();
    for (int r = 0; r < m.rows(); ++r) {
      nlohmann::ordered_json row = nlohmann::ordered_json::array();
      for (int c = 0; c < m.cols(); ++c) row.push_back(m(r, c));
      out.push_back(row);
    }
    return out;
  };
  nlohmann::ordered_json first = {
      {"photo", "front"},
      {"K", rows(camera.intrinsics.K())},
      {"R", rows(camera.rotation)},
      {"t", {camera.translation.x(), camera.translation.y(), camera.translation.z()}},
      {"distortion", {camera.distortion.k1, camera.distortion.k2}},
      {"P", rows(camera.Projection())},
      {"rms_px", 0.4}};
  nlohmann::ordered_json second = first;
  second["K"][0][0] = 5.0;
  const nlohmann::ordered_json document = {{"facies_cameras", 1}, {"cameras", {first, second}}};
  const TrackingCamera c = TrackingCameraFromJson(document.dump(1), "cameras.json");
  EXPECT_EQ(c.camera.intrinsics.fx, camera.intrinsics.fx);  // the first camera's
  EXPECT_EQ(c.camera.intrinsics.fy, camera.intrinsics.fy);
  EXPECT_EQ(c.camera.intrinsics.cx, camera.intrinsics.cx);
  EXPECT_EQ(c.camera.intrinsics.cy, camera.intrinsics.cy);
  EXPECT_EQ(c.camera.intrinsics.skew, camera.intrinsics.skew);
  EXPECT_EQ(c.camera.distortion.k1, camera.distortion.k1);
  EXPECT_EQ(c.camera.distortion.k2, camera.distortion.k2);
  EXPECT_TRUE(c.camera.rotation.isIdentity());  // the solve works in the camera's frame
  EXPECT_EQ(c.width, 0);
  EXPECT_EQ(c.height, 0);
}

TEST(TrackingCamera, DefaultIsAPinholeWithTheFieldOfView) {
  const TrackingCamera c = DefaultTrackingCamera(1280, 720, 60.0);
  EXPECT_EQ(c.width, 1280);
  EXPECT_EQ(c.height, 720);
  EXPECT_NEAR(c.camera.intrinsics.fx, 640.0 / std::tan(std::numbers::pi / 6), 1e-9);
  EXPECT_EQ(c.camera.intrinsics.fx, c.camera.intrinsics.fy);
  // The optical axis meets the image's centre; a point at half the field of view its edge.
  EXPECT_TRUE(c.camera.Project({0, 0, 50}).isApprox(Eigen::Vector2d(640, 360)));
  const double x = 50 * std::tan(std::numbers::pi / 6);
  EXPECT_NEAR(c.camera.Project({x, 0, 50}).x(), 1280.0, 1e-9);
  EXPECT_EQ(test::ErrorOf([] { DefaultTrackingCamera(0, 720); }),
            "tracking camera: a 0 x 720 image, expected sides from 1 to 16384 pixels");
  EXPECT_EQ(test::ErrorOf([] { DefaultTrackingCamera(640, 480, 180.0); }),
            "tracking camera: a field of view of 180 degrees, expected one in [1, 170]");
}

TEST(TrackingCamera, ErrorsNameTheField) {
  auto error = [](const std::string& text) {
    return test::ErrorOf([&] { TrackingCameraFromJson(text, "cam.json"); });
  };
  EXPECT_THAT(error(R"({"fx": 1})"), HasSubstr("cam.json: expected a camera ({\"facies_camera\""));
  EXPECT_EQ(error(R"({"facies_camera": 1, "fx": 0, "fy": 1, "cx": 0, "cy": 0})"),
            "cam.json: fx: expected a focal length in pixels > 0, got 0");
  EXPECT_EQ(error(R"({"facies_camera": 1, "fx": 1, "fy": 1, "cy": 0})"),
            "cam.json: cx: missing (expected pixels within +-1e+06)");
  EXPECT_EQ(error(R"({"facies_camera": 1, "width": 20000, "fx": 1, "fy": 1})"),
            "cam.json: width: expected a whole number in [1, 16384], got 20000");
  EXPECT_EQ(error(R"({"facies_camera": 1, "fx": 1, "fy": 1, "cx": 0, "cy": 0, "k1": "a"})"),
            "cam.json: k1: expected a number within +-1000, got \"a\"");
  EXPECT_EQ(error(R"({"facies_cameras": 1, "cameras": []})"),
            "cam.json: cameras: expected an array of at least one camera, got []");
  EXPECT_EQ(error(R"({"facies_cameras": 1, "cameras": [{"K": [[1, 0, 0], [0, 1, 0]]}]})"),
            "cam.json: cameras[0].K: expected [[fx, skew, cx], [0, fy, cy], [0, 0, 1]], got "
            "[[1,0,0],[0,1,0]]");
  EXPECT_EQ(
      error(R"({"facies_cameras": 1, "cameras": [{"K": [[1, 0, 0], [0, 1, 0], [0, 0, 2]]}]})"),
      "cam.json: cameras[0].K: expected [[fx, skew, cx], [0, fy, cy], [0, 0, 1]], got "
      "[[1,0,0],[0,1,0],[0,0,2]]");
  EXPECT_EQ(
      error(R"({"facies_cameras": 1, "cameras": [{"K": [[-1, 0, 0], [0, 1, 0], [0, 0, 1]]}]})"),
      "cam.json: cameras[0].K: focal lengths must be > 0 (K[0][0] and K[1][1])");
  EXPECT_EQ(error(R"({"facies_cameras": 1, "cameras": [{"K": [[1, 0, 0], [0, 1, 0], [0, 0, 1]],
                      "distortion": [0.1]}]})"),
            "cam.json: cameras[0].distortion: expected [k1, k2], got [0.1]");
  test::TempDir dir;
  test::WriteText(dir / "cam.json", R"({"facies_camera": 1, "fx": 9, "fy": 9, "cx": 1, "cy": 2})");
  EXPECT_EQ(ReadTrackingCamera(dir / "cam.json").camera.intrinsics.fx, 9);
}

}  // namespace
}  // namespace facies
