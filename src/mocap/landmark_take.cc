#include "facies/mocap/landmark_take.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>

#include "facies/core/error.h"
#include "facies/core/file.h"
#include "facies/core/json_text.h"
#include "facies/core/limits.h"
#include "facies_internal/json_fields.h"
#include "text_cells.h"

namespace facies {

namespace {

using namespace mocap_text;

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr int kLandmarkTakeVersion = 1;

// The rate of frames at `times` (seconds): the median step, refined by the mean of the steps
// near it, so that timestamps rounded to milliseconds (0.033, 0.034, ...) give 30 rather than
// 1 / 0.033 and a dropped frame does not count.
double RateOfTimes(const std::vector<double>& times) {
  std::vector<double> steps;
  for (size_t i = 1; i < times.size(); ++i) steps.push_back(times[i] - times[i - 1]);
  std::vector<double> sorted = steps;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const double median = sorted[sorted.size() / 2];
  double sum = 0.0;
  int count = 0;
  for (const double step : steps) {
    if (std::abs(step - median) <= 0.25 * median) {
      sum += step;
      ++count;
    }
  }
  return count / sum;
}

void CheckRate(double rate, const std::string& where) {
  if (!(rate >= limits::kMinFps && rate <= limits::kMaxFps)) {
    Fail(where, "a rate of " + FormatNumber(rate) + " fps, expected one in [" +
                    FormatNumber(limits::kMinFps) + ", " + FormatNumber(limits::kMaxFps) + "]");
  }
}

void CheckFrameCount(int64_t frames, const std::string& source) {
  if (frames > limits::kMaxTakeRows) {
    Fail(source, "has " + std::to_string(frames) + " frames, more than the " +
                     std::to_string(limits::kMaxTakeRows) +
                     " facies reads in one take (an hour at 60 fps); split the take");
  }
}

// The columns the CSV reader uses, by name (-1: absent).
struct CsvColumns {
  int frame = -1, face_id = -1, time = -1, confidence = -1, success = -1;
  int gaze_x = -1, gaze_y = -1;
  int x[kTrackedLandmarks], y[kTrackedLandmarks];
  int x3[kTrackedLandmarks], y3[kTrackedLandmarks], z3[kTrackedLandmarks];
  bool has_3d = false;
};

CsvColumns FindColumns(const std::vector<std::string_view>& header, const std::string& where) {
  std::map<std::string, int, std::less<>> index;
  for (size_t c = 0; c < header.size(); ++c) {
    // Only the columns read must be unique; a tracker's other columns are its own business.
    const auto [it, added] = index.emplace(std::string(header[c]), static_cast<int>(c));
    if (!added) it->second = -2;  // repeated
  }
  auto find = [&](const std::string& name) {
    const auto it = index.find(name);
    if (it == index.end()) return -1;
    if (it->second == -2) Fail(where, "column '" + Excerpt(name) + "' appears more than once");
    return it->second;
  };
  auto need = [&](const std::string& name, const char* what) {
    const int c = find(name);
    if (c < 0) Fail(where, "no column '" + name + "' (expected " + what + ")");
    return c;
  };
  CsvColumns columns;
  columns.frame = find("frame");
  columns.face_id = find("face_id");
  columns.time = find("timestamp");
  const int time = find("time");
  if (columns.time >= 0 && time >= 0) Fail(where, "both 'timestamp' and 'time' columns");
  if (columns.time < 0) columns.time = time;
  columns.confidence = find("confidence");
  columns.success = find("success");
  columns.gaze_x = find("gaze_angle_x");
  columns.gaze_y = find("gaze_angle_y");
  if ((columns.gaze_x < 0) != (columns.gaze_y < 0))
    Fail(where, "gaze_angle_x without gaze_angle_y or the other way round (expected both)");
  constexpr const char* kPoints = "x_0..x_67 and y_0..y_67, the 68 landmarks in pixels";
  constexpr const char* kPoints3d = "X_0..X_67, Y_0..Y_67 and Z_0..Z_67 (OpenFace's 3D landmarks)";
  columns.has_3d = find("X_0") >= 0 || find("Y_0") >= 0 || find("Z_0") >= 0;
  for (int i = 0; i < kTrackedLandmarks; ++i) {
    const std::string n = std::to_string(i);
    columns.x[i] = need("x_" + n, kPoints);
    columns.y[i] = need("y_" + n, kPoints);
    if (columns.has_3d) {
      columns.x3[i] = need("X_" + n, kPoints3d);
      columns.y3[i] = need("Y_" + n, kPoints3d);
      columns.z3[i] = need("Z_" + n, kPoints3d);
    }
  }
  return columns;
}

}  // namespace

void LandmarkTake::Validate(const std::string& where) const {
  const size_t frames = times.size();
  const size_t samples = frames * kTrackedLandmarks;
  if (points.size() != samples) {
    Fail(where, std::to_string(points.size()) + " points for " + std::to_string(frames) +
                    " frames, expected " + std::to_string(kTrackedLandmarks) + " per frame");
  }
  if (confidence.size() != frames) {
    Fail(where, std::to_string(confidence.size()) + " confidences for " + std::to_string(frames) +
                    " frames");
  }
  if (!points_3d.empty() && points_3d.size() != samples) {
    Fail(where, std::to_string(points_3d.size()) + " 3D points for " + std::to_string(frames) +
                    " frames, expected none or " + std::to_string(kTrackedLandmarks) +
                    " per frame");
  }
  if (!gaze.empty() && gaze.size() != frames) {
    Fail(where, std::to_string(gaze.size()) + " gaze angles for " + std::to_string(frames) +
                    " frames, expected none or one per frame");
  }
  if (frames == 0) Fail(where, "no frames");
  CheckRate(rate, where);
  for (size_t f = 0; f < frames; ++f) {
    const double t = times[f];
    if (!(t >= 0.0 && t <= limits::kMaxDurationSeconds)) {
      Fail(where, "frame " + std::to_string(f) + ": time " + FormatNumber(t) +
                      " s, expected one in [0, " + FormatNumber(limits::kMaxDurationSeconds) + "]");
    }
    if (f > 0 && !(t > times[f - 1])) {
      Fail(where, "frame " + std::to_string(f) + ": time " + FormatNumber(t) +
                      " s is not after the previous frame's " + FormatNumber(times[f - 1]));
    }
    if (!(confidence[f] >= 0.0f && confidence[f] <= 1.0f)) {
      Fail(where, "frame " + std::to_string(f) + ": confidence " + FormatNumber(confidence[f]) +
                      ", expected one in [0, 1]");
    }
  }
}

LandmarkTake LandmarkTakeFromCsv(std::string_view text, std::string_view source_view) {
  const std::string source(source_view);
  if (text.empty()) Fail(source, "the file is empty");
  // Counted before anything is reserved; a few lines of comments and the header come on top.
  const int64_t line_count = std::count(text.begin(), text.end(), '\n');
  if (line_count > limits::kMaxTakeRows + 100) CheckFrameCount(line_count, source);
  std::vector<std::string_view> lines;
  lines.reserve(static_cast<size_t>(line_count) + 1);
  Lines reader(text);
  for (std::string_view line; reader.Next(&line);) lines.push_back(line);
  // Comments before the header: '#' lines, of which "# fps: 30" gives the rate.
  std::optional<double> fps;
  size_t h = 0;
  for (; h < lines.size(); ++h) {
    const std::string_view line = Trim(lines[h]);
    if (line.empty()) continue;
    if (line.front() != '#') break;
    const std::string_view comment = Trim(line.substr(1));
    if (comment.substr(0, 4) == "fps:") {
      const std::string where = source + ":" + std::to_string(h + 1);
      const std::optional<double> value = ParseNumber(Trim(comment.substr(4)));
      if (!value) Fail(where, "expected '# fps: <frames per second>', got '" + Excerpt(line) + "'");
      CheckRate(*value, where);
      fps = *value;
    }
  }
  if (h == lines.size()) Fail(source, "no header line (expected frame,time,x_0,... or OpenFace's)");
  const std::string header_where = source + ":" + std::to_string(h + 1);
  const std::vector<std::string_view> header = SplitCells(lines[h], ',');
  const CsvColumns columns = FindColumns(header, header_where);
  if (columns.time < 0 && !fps) {
    Fail(header_where,
         "no 'time' or 'timestamp' column and no '# fps: N' line before the header "
         "(expected one of them)");
  }

  // Rows are read one at a time into `cells` (an OpenFace row has some 700).
  std::vector<std::string_view> cells;
  std::string where;
  auto split_row = [&](size_t l) {
    where = source + ":" + std::to_string(l + 1);
    cells = SplitCells(lines[l], ',');
    if (cells.size() != header.size()) {
      Fail(where, std::to_string(cells.size()) + " cells, expected " +
                      std::to_string(header.size()) + " (as the header)");
    }
  };
  auto number = [&](int column, std::string_view name) {
    const std::string_view cell = cells[column];
    const std::optional<double> value = ParseNumber(cell);
    if (!value) Fail(where, std::string(name) + ": expected a number, got '" + Excerpt(cell) + "'");
    return *value;
  };
  auto whole = [&](int column, std::string_view name) {
    const double value = number(column, name);
    if (value != std::floor(value) || std::abs(value) > 1e9) {
      Fail(where,
           std::string(name) + ": expected a whole number, got '" + Excerpt(cells[column]) + "'");
    }
    return static_cast<int64_t>(value);
  };
  // A coordinate, or NaN for an empty or "nan" cell.
  auto coordinate = [&](int column) {
    const std::string_view cell = cells[column];
    if (IsMissing(cell)) return kNaN;
    const std::optional<double> value = ParseNumber(cell);
    if (!value || std::abs(*value) > limits::kMaxCoordinate) {
      Fail(where, std::string(header[column]) + ": expected a number within +-" +
                      FormatNumber(limits::kMaxCoordinate) + " or an empty cell, got '" +
                      Excerpt(cell) + "'");
    }
    return static_cast<float>(*value);
  };

  // OpenFace tracking several faces writes a row per face and frame: the lowest face_id wins.
  int64_t face = 0;
  size_t rows = 0;
  if (columns.face_id >= 0) face = std::numeric_limits<int64_t>::max();
  for (size_t l = h + 1; l < lines.size(); ++l) {
    if (Trim(lines[l]).empty()) continue;
    split_row(l);
    if (columns.face_id >= 0) face = std::min(face, whole(columns.face_id, "face_id"));
    ++rows;
  }
  if (rows == 0) Fail(source, "no rows after the header");
  CheckFrameCount(static_cast<int64_t>(rows), source);

  LandmarkTake take;
  take.points.reserve(rows * kTrackedLandmarks);
  if (columns.has_3d) take.points_3d.reserve(rows * kTrackedLandmarks);
  std::optional<int64_t> first_frame;
  std::optional<double> first_time;
  for (size_t l = h + 1; l < lines.size(); ++l) {
    if (Trim(lines[l]).empty()) continue;
    split_row(l);
    if (columns.face_id >= 0 && whole(columns.face_id, "face_id") != face) continue;
    double time = 0.0;
    if (columns.time >= 0) {
      time = number(columns.time, header[columns.time]);
    } else if (columns.frame >= 0) {
      const int64_t frame = whole(columns.frame, "frame");
      if (!first_frame) first_frame = frame;
      time = static_cast<double>(frame - *first_frame) / *fps;
    } else {
      time = static_cast<double>(take.times.size()) / *fps;
    }
    if (!first_time) first_time = time;
    if (!take.times.empty() && !(time - *first_time > take.times.back())) {
      Fail(where, "time " + FormatNumber(time) + " is not after the previous frame's " +
                      FormatNumber(take.times.back() + *first_time));
    }
    time -= *first_time;
    if (!(time <= limits::kMaxDurationSeconds)) {
      Fail(where, "time " + FormatNumber(time) + " s after the first frame, more than the " +
                      FormatNumber(limits::kMaxDurationSeconds) + " s facies reads in one take");
    }
    take.times.push_back(time);
    float confidence = 1.0f;
    if (columns.confidence >= 0) {
      const double value = number(columns.confidence, "confidence");
      if (!(value >= 0.0 && value <= 1.0)) {
        Fail(where, "confidence: expected a number in [0, 1], got '" +
                        Excerpt(cells[columns.confidence]) + "'");
      }
      confidence = static_cast<float>(value);
    }
    take.confidence.push_back(confidence);
    bool success = true;
    if (columns.success >= 0) {
      const int64_t value = whole(columns.success, "success");
      if (value != 0 && value != 1)
        Fail(where, "success: expected 0 or 1, got '" + Excerpt(cells[columns.success]) + "'");
      success = value == 1;
    }
    for (int i = 0; i < kTrackedLandmarks; ++i) {
      Vec2f p(coordinate(columns.x[i]), coordinate(columns.y[i]));
      // Half a point is no point; and a frame the tracker failed on has none.
      if (!success || !p.allFinite()) p.setConstant(kNaN);
      take.points.push_back(p);
    }
    if (columns.has_3d) {
      for (int i = 0; i < kTrackedLandmarks; ++i) {
        Vec3f p(coordinate(columns.x3[i]), coordinate(columns.y3[i]), coordinate(columns.z3[i]));
        if (!success || !p.allFinite()) p.setConstant(kNaN);
        take.points_3d.push_back(p);
      }
    }
    if (columns.gaze_x >= 0) {
      Vec2f g(coordinate(columns.gaze_x), coordinate(columns.gaze_y));
      if (!success || !g.allFinite()) g.setConstant(kNaN);
      take.gaze.push_back(g);
    }
  }
  if (fps) {
    take.rate = *fps;
  } else if (take.times.size() < 2) {
    Fail(source, "one frame and no '# fps: N' line: the rate is unknown");
  } else {
    take.rate = RateOfTimes(take.times);
  }
  take.Validate(source);
  return take;
}

LandmarkTake LandmarkTakeFromJson(std::string_view text, std::string_view source_view) {
  using internal::Field;
  using internal::Range;
  const std::string source(source_view);
  CheckJsonNesting(text, source);
  const nlohmann::json document = internal::ParseJson(text, source);
  const Field root(document, source);
  if (!root.Has("facies_landmarks_2d")) {
    Fail(source,
         "expected a facies 2D landmark take ({\"facies_landmarks_2d\": 1, \"frames\": [...]})");
  }
  root.Get("facies_landmarks_2d").AsVersion(kLandmarkTakeVersion);
  std::optional<double> fps;
  if (const auto value = root.Find("fps"); value && !value->IsNull()) {
    fps = value->AsNumber(Range::Closed(limits::kMinFps, limits::kMaxFps), "frames per second");
  }
  const Field frames = root.Get("frames", "an array of frames");
  if (!frames.IsArray()) frames.Expected("an array of frames");
  CheckFrameCount(static_cast<int64_t>(frames.Size()), source);
  if (frames.Size() == 0) frames.Fail("no frames (expected at least one)");

  LandmarkTake take;
  take.points.reserve(frames.Size() * kTrackedLandmarks);
  std::optional<double> first_time;  // the first frame's own time, when the frames have one
  const bool timed = frames.At(0).Has("time");
  if (!timed && !fps) {
    frames.At(0).FailAt("time", "missing (expected seconds, or \"fps\" at the top level)");
  }
  for (size_t f = 0; f < frames.Size(); ++f) {
    const Field frame = frames.At(f);
    frame.Object("an object with \"points\"");
    // Either every frame has its "time" (as frames[0] has or not) or the rate gives them.
    double time = static_cast<double>(f) / fps.value_or(1.0);
    if (timed) {
      const Field value = frame.Get("time", "seconds");
      time = value.AsNumber(
          Range::Closed(-limits::kMaxDurationSeconds, limits::kMaxDurationSeconds), "seconds");
      if (!first_time) first_time = time;
      if (!take.times.empty() && !(time - *first_time > take.times.back())) {
        value.Fail("time " + FormatNumber(time) + " is not after the previous frame's " +
                   FormatNumber(take.times.back() + *first_time));
      }
      time -= *first_time;
      if (!(time <= limits::kMaxDurationSeconds)) {
        value.Fail(FormatNumber(time) + " s after the first frame, more than the " +
                   FormatNumber(limits::kMaxDurationSeconds) + " s facies reads in one take");
      }
    } else if (frame.Has("time")) {
      frame.FailAt("time", "frames[0] has no time, so none may have one (times are index / fps)");
    } else if (time > limits::kMaxDurationSeconds) {
      frame.Fail(FormatNumber(time) + " s after the first frame, more than the " +
                 FormatNumber(limits::kMaxDurationSeconds) + " s facies reads in one take");
    }
    take.times.push_back(time);
    take.confidence.push_back(frame.Float("confidence", Range::Closed(0.0, 1.0), 1.0f));
    const Field points = frame.Get("points", "an array of 68 [x, y] or null");
    if (!points.IsArray() || points.Size() != kTrackedLandmarks)
      points.Expected("an array of 68 [x, y] or null");
    for (size_t i = 0; i < kTrackedLandmarks; ++i) {
      const Field point = points.At(i);
      if (point.IsNull()) {
        take.points.emplace_back(kNaN, kNaN);
        continue;
      }
      take.points.push_back(
          point.AsVector<2>("[x, y]", Range::Within(limits::kMaxCoordinate), "pixels")
              .cast<float>());
    }
  }
  if (fps) {
    take.rate = *fps;
  } else if (take.times.size() < 2) {
    root.FailAt("fps", "missing (one frame: the rate is unknown)");
  } else {
    take.rate = RateOfTimes(take.times);
  }
  take.Validate(source);
  return take;
}

LandmarkTake ReadLandmarkTake(const std::filesystem::path& path) {
  std::string extension = path.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (extension != ".csv" && extension != ".json") {
    Fail(path.string(),
         "expected a .csv (OpenFace 2.0 or frame,time,x_0,...) or .json landmark take");
  }
  const std::string text = ReadFileToString(path);
  return extension == ".csv" ? LandmarkTakeFromCsv(text, path.string())
                             : LandmarkTakeFromJson(text, path.string());
}

}  // namespace facies
