// TRC marker takes (Motion Analysis' "track row column" text, as OpenSim reads and writes it):
// a "PathFileType" line, a line of header names and one of their values (DataRate,
// CameraRate, NumFrames, NumMarkers, Units, OrigDataRate, OrigDataStartFrame,
// OrigNumFrames), the "Frame#  Time  M1  ...  M2" line with each name over its three columns,
// the "X1 Y1 Z1 X2 ..." line, then one tab-separated row per frame; a missing sample's cells
// are empty.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <optional>

#include "facies/core/error.h"
#include "facies/core/limits.h"
#include "facies/mocap/marker_io.h"
#include "text_cells.h"

namespace facies {

namespace {

using namespace mocap_text;

int64_t Whole(std::string_view cell, const std::string& where, const std::string& what) {
  const double value = Number(cell, where, what);
  if (value != std::floor(value) || std::abs(value) > std::numeric_limits<int32_t>::max() / 2) {
    Fail(where, what + ": expected a whole number, got '" + Excerpt(cell) + "'");
  }
  return static_cast<int64_t>(value);
}

double MetersPerUnit(std::string_view unit) {
  std::string u(unit);
  for (char& c : u) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return u == "mm" ? 0.001 : u == "cm" ? 0.01 : u == "m" ? 1.0 : 0.0;
}

}  // namespace

MarkerTake MarkerTakeFromTrc(std::string_view text, std::string_view source_view) {
  const std::string source(source_view);
  Lines lines(text);
  std::string_view line;
  const auto where = [&] { return source + ":" + std::to_string(lines.number()); };
  if (!lines.Next(&line) || !line.starts_with("PathFileType")) {
    Fail(source + ":1", "expected 'PathFileType\t4\t(X/Y/Z)\t<file>' (a TRC file's first line)");
  }
  if (!lines.Next(&line)) Fail(where(), "expected the header names line (DataRate ...)");
  const std::vector<std::string_view> names = SplitCells(line, '\t', 0);
  if (!lines.Next(&line)) Fail(where(), "expected the header values line");
  const std::vector<std::string_view> values = SplitCells(line, '\t', 0);
  const auto value_of = [&](std::string_view name) -> std::string_view {
    const auto it = std::find(names.begin(), names.end(), name);
    if (it == names.end()) {
      Fail(source + ":2", "expected the header name " + std::string(name) +
                              " (DataRate CameraRate NumFrames NumMarkers Units ...)");
    }
    const size_t i = static_cast<size_t>(it - names.begin());
    if (i >= values.size() || values[i].empty()) {
      Fail(where(),
           "no value for " + std::string(name) + " (column " + std::to_string(i + 1) + ")");
    }
    return values[i];
  };
  MarkerTake take;
  take.rate = Number(value_of("DataRate"), where(), "DataRate");
  const int64_t frames = Whole(value_of("NumFrames"), where(), "NumFrames");
  const int64_t markers = Whole(value_of("NumMarkers"), where(), "NumMarkers");
  take.meters_per_unit = MetersPerUnit(value_of("Units"));
  CheckMarkerTakeSize(markers, frames, take.rate, where());

  if (!lines.Next(&line)) Fail(where(), "expected the marker names line (Frame#\tTime\t...)");
  const size_t columns = 2 + 3 * static_cast<size_t>(markers);
  {
    const std::vector<std::string_view> cells = SplitCells(line, '\t', 0);
    if (cells.empty() || cells[0] != "Frame#") {
      Fail(where(), "expected the marker names line (Frame#\tTime\tname\t\t\tname ...)");
    }
    for (size_t c = 2; c < std::max(columns, cells.size()); ++c) {
      const std::string_view cell = c < cells.size() ? cells[c] : std::string_view();
      const bool name_column = c < columns && (c - 2) % 3 == 0;
      if (name_column && cell.empty()) {
        Fail(where(), "marker " + std::to_string((c - 2) / 3 + 1) + " (column " +
                          std::to_string(c + 1) + ") has no name; expected " +
                          std::to_string(markers) + " names (NumMarkers)");
      }
      if (!name_column && !cell.empty()) {
        Fail(where(), "column " + std::to_string(c + 1) + " is '" + Excerpt(cell) +
                          "', expected each of the " + std::to_string(markers) +
                          " names (NumMarkers) followed by two empty columns");
      }
      if (name_column) take.labels.emplace_back(cell);
    }
    for (size_t m = 0; m < take.labels.size(); ++m) {
      const int first = take.FindMarker(take.labels[m]);
      if (first != static_cast<int>(m)) {
        Fail(where(), "marker name '" + Excerpt(take.labels[m]) + "' is repeated (markers " +
                          std::to_string(first + 1) + " and " + std::to_string(m + 1) + ")");
      }
    }
  }
  if (!lines.Next(&line)) Fail(where(), "expected the coordinates line (\t\tX1\tY1\tZ1 ...)");

  // No more than the text can hold (a sample takes at least three tabs), whatever the header says.
  const auto reserve = static_cast<size_t>(
      std::min<int64_t>(frames * markers, static_cast<int64_t>(text.size() / 3)));
  take.positions.reserve(reserve);
  take.residuals.reserve(reserve);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  int64_t rows = 0;
  while (lines.Next(&line)) {
    if (Trim(line).empty()) continue;
    const std::string at = where();
    if (rows == frames) {
      Fail(at, "a row beyond the " + std::to_string(frames) + " frames of NumFrames");
    }
    const std::vector<std::string_view> cells = SplitCells(line, '\t', columns);
    if (cells.size() != columns) {
      Fail(at,
           "expected " + std::to_string(columns) + " columns, got " + std::to_string(cells.size()));
    }
    const int64_t frame = Whole(cells[0], at, "Frame#");
    if (rows == 0) {
      take.first_frame = static_cast<int>(frame);
    } else if (frame != take.first_frame + rows) {
      Fail(at, "frame " + std::to_string(frame) + ", expected " +
                   std::to_string(take.first_frame + rows) + " (one row per frame, in order)");
    }
    Number(cells[1], at, "Time");
    for (size_t m = 0; m < take.labels.size(); ++m) {
      const std::string_view* xyz = &cells[2 + 3 * m];
      const int missing = IsMissing(xyz[0]) + IsMissing(xyz[1]) + IsMissing(xyz[2]);
      if (missing == 3) {
        take.positions.emplace_back(nan, nan, nan);
        take.residuals.push_back(-1.0f);
        continue;
      }
      if (missing != 0) {
        Fail(at, "marker '" + Excerpt(take.labels[m]) +
                     "': some coordinates are empty, expected all three or none");
      }
      Vec3f p;
      for (int c = 0; c < 3; ++c) {
        const double v = Number(xyz[c], at,
                                "marker '" + Excerpt(take.labels[m]) + "' " +
                                    std::string(1, static_cast<char>('X' + c)));
        if (std::abs(v) > limits::kMaxCoordinate) {
          Fail(at, "marker '" + Excerpt(take.labels[m]) + "': " + FormatNumber(v) +
                       " is beyond +-" + FormatNumber(limits::kMaxCoordinate));
        }
        p[c] = static_cast<float>(v);
      }
      take.positions.push_back(p);
      take.residuals.push_back(0.0f);
    }
    ++rows;
  }
  if (rows != frames) {
    Fail(source, "NumFrames is " + std::to_string(frames) + " but " + std::to_string(rows) +
                     " rows follow");
  }
  take.Validate(source);
  return take;
}

std::string MarkerTakeToTrc(const MarkerTake& take) {
  take.Validate("TRC");
  for (const std::string& label : take.labels) {
    if (label.find_first_of("\t\r\n") != std::string::npos || Trim(label) != label) {
      throw Error("TRC: marker label '" + Excerpt(label) +
                  "' has tabs, line breaks or surrounding spaces, which TRC cannot hold");
    }
  }
  const int64_t frames = take.NumFrames();
  const std::string units = take.meters_per_unit == 0.001  ? "mm"
                            : take.meters_per_unit == 0.01 ? "cm"
                            : take.meters_per_unit == 1.0  ? "m"
                            : take.meters_per_unit == 0.0  ? "unknown"
                                                           : "";
  if (units.empty()) {
    throw Error("TRC: meters_per_unit " + FormatNumber(take.meters_per_unit) +
                " has no unit name; expected 0.001 (mm), 0.01 (cm), 1 (m) or 0 (unknown)");
  }
  std::string out = "PathFileType\t4\t(X/Y/Z)\ttake.trc\n";
  out +=
      "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame"
      "\tOrigNumFrames\n";
  const auto tab = [&] { out.push_back('\t'); };
  AppendNumber(&out, take.rate), tab();
  AppendNumber(&out, take.rate), tab();
  out += std::to_string(frames) + "\t" + std::to_string(take.NumMarkers()) + "\t" + units + "\t";
  AppendNumber(&out, take.rate), tab();
  out += std::to_string(take.first_frame) + "\t" + std::to_string(frames) + "\n";
  out += "Frame#\tTime";
  for (const std::string& label : take.labels) out += "\t" + label + "\t\t";
  out += "\n\t";
  for (int m = 1; m <= take.NumMarkers(); ++m) {
    const std::string n = std::to_string(m);
    out += "\tX" + n + "\tY" + n + "\tZ" + n;
  }
  out += "\n\n";
  for (int64_t f = 0; f < frames; ++f) {
    out += std::to_string(take.first_frame + f);
    tab();
    AppendNumber(&out, static_cast<double>(f) / take.rate);
    for (int m = 0; m < take.NumMarkers(); ++m) {
      const Vec3f& p = take.At(static_cast<int>(f), m);
      for (int c = 0; c < 3; ++c) {
        tab();
        if (take.Valid(static_cast<int>(f), m)) AppendNumber(&out, p[c]);
      }
    }
    out.push_back('\n');
  }
  return out;
}

}  // namespace facies
