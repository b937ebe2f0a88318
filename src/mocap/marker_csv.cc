// Marker takes as plain CSV: optional "# key: value" comment lines ("# units: cm", "# rate:
// 120"), the header "frame,time,NAME_x,NAME_y,NAME_z,...", then one row per frame; a missing
// sample's three cells are empty or "nan". Without "# units" the positions are millimetres;
// without "# rate" the rate comes from the times, which must then be evenly spaced.
#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>

#include "facies/core/error.h"
#include "facies/core/limits.h"
#include "facies/mocap/marker_io.h"
#include "text_cells.h"

namespace facies {

namespace {

using namespace mocap_text;

double MetersPerUnit(std::string_view unit, const std::string& where) {
  const std::string u = Lower(unit);
  if (u == "mm") return 0.001;
  if (u == "cm") return 0.01;
  if (u == "m") return 1.0;
  if (u == "unknown") return 0.0;
  Fail(where, "units '" + Excerpt(unit) + "', expected mm, cm, m or unknown");
}

// How finely a number is written: 0.001 for "0.033", 1 for "2" (and fine for exponents).
double Resolution(std::string_view cell) {
  if (cell.find_first_of("eE") != std::string_view::npos) return 0;
  const size_t dot = cell.find('.');
  if (dot == std::string_view::npos) return 1;
  return std::pow(10.0, -static_cast<double>(cell.size() - dot - 1));
}

// A number for a message, to 6 significant digits.
std::string Short(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.6g", value);
  return buffer;
}

}  // namespace

MarkerTake MarkerTakeFromCsv(std::string_view text, std::string_view source_view) {
  const std::string source(source_view);
  Lines lines(text);
  std::string_view line;
  const auto where = [&] { return source + ":" + std::to_string(lines.number()); };
  MarkerTake take;
  take.meters_per_unit = 0.001;
  std::optional<double> stated_rate;
  for (;;) {
    if (!lines.Next(&line)) Fail(source, "expected the header frame,time,NAME_x,NAME_y,NAME_z,...");
    line = Trim(line);
    if (line.empty()) continue;
    if (line.front() != '#') break;
    // "# key: value"; other comments are ignored.
    const std::string_view body = Trim(line.substr(1));
    const size_t colon = body.find(':');
    if (colon == std::string_view::npos) continue;
    const std::string key = Lower(Trim(body.substr(0, colon)));
    const std::string_view value = Trim(body.substr(colon + 1));
    if (key == "units") take.meters_per_unit = MetersPerUnit(value, where());
    if (key == "rate") {
      stated_rate = Number(value, where(), "rate");
      CheckMarkerTakeSize(0, 0, *stated_rate, where());
    }
  }
  const std::vector<std::string_view> header = SplitCells(line, ',', 0);
  if (header.size() < 2 || Lower(header[0]) != "frame" || Lower(header[1]) != "time") {
    Fail(where(), "expected the header frame,time,NAME_x,NAME_y,NAME_z,...");
  }
  if ((header.size() - 2) % 3 != 0) {
    Fail(where(), std::to_string(header.size()) +
                      " columns, expected frame, time and three (NAME_x,NAME_y,NAME_z) per marker");
  }
  const size_t markers = (header.size() - 2) / 3;
  if (markers > static_cast<size_t>(limits::kMaxMarkers)) {
    Fail(where(), std::to_string(markers) + " markers, more than the " +
                      std::to_string(limits::kMaxMarkers) + " facies reads in one take");
  }
  for (size_t m = 0; m < markers; ++m) {
    const std::string_view x = header[2 + 3 * m];
    const std::string name(x.substr(0, x.size() >= 2 ? x.size() - 2 : 0));
    for (int c = 0; c < 3; ++c) {
      const std::string_view cell = header[2 + 3 * m + c];
      const std::string expected = name + "_" + static_cast<char>('x' + c);
      if (name.empty() || Lower(cell) != Lower(expected) || cell.substr(0, name.size()) != name) {
        Fail(where(), "column " + std::to_string(3 + 3 * m + c) + " is '" + Excerpt(cell) +
                          "', expected " + (name.empty() ? std::string("NAME") : name) + "_" +
                          static_cast<char>('x' + c) +
                          " (three columns NAME_x,NAME_y,NAME_z per marker)");
      }
    }
    const int first = take.FindMarker(name);
    if (first >= 0) {
      Fail(where(), "marker '" + Excerpt(name) + "' is repeated (markers " +
                        std::to_string(first + 1) + " and " + std::to_string(m + 1) + ")");
    }
    take.labels.push_back(name);
  }
  const size_t columns = header.size();
  // No more rows than lines; the real count is checked against the limits as rows come.
  const int64_t max_rows = static_cast<int64_t>(limits::kMaxDurationSeconds * limits::kMaxFps);
  const int64_t max_samples = limits::kMaxMarkerSamples;
  const int64_t line_bound = std::count(text.begin(), text.end(), '\n') + 1;
  const int64_t rows_bound =
      std::min({line_bound, max_rows, markers == 0 ? max_rows : max_samples / int64_t(markers)});
  // And no more samples than the text can hold (each takes at least three commas).
  const auto reserve = static_cast<size_t>(std::min<int64_t>(
      rows_bound * static_cast<int64_t>(markers), static_cast<int64_t>(text.size() / 3)));
  take.positions.reserve(reserve);
  take.residuals.reserve(reserve);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  int64_t rows = 0;
  std::vector<double> times;  // each row's, checked for even spacing once the rate is known
  std::vector<int> time_lines;
  double resolution = 1;  // of the times as written: the most decimals any row has
  while (lines.Next(&line)) {
    if (Trim(line).empty()) continue;
    const std::string at = where();
    if (rows >= max_rows || (rows + 1) * static_cast<int64_t>(markers) > max_samples) {
      Fail(at, "more rows than facies reads in one take (" + std::to_string(max_rows) +
                   " frames, " + std::to_string(max_samples) + " samples); split the take");
    }
    const std::vector<std::string_view> cells = SplitCells(line, ',', columns);
    if (cells.size() != columns) {
      Fail(at,
           "expected " + std::to_string(columns) + " columns, got " + std::to_string(cells.size()));
    }
    const double frame = Number(cells[0], at, "frame");
    if (frame != std::floor(frame) || std::abs(frame) > std::numeric_limits<int32_t>::max() / 2) {
      Fail(at, "frame: expected a whole number, got '" + Excerpt(cells[0]) + "'");
    }
    if (rows == 0) {
      take.first_frame = static_cast<int>(frame);
    } else if (frame != static_cast<double>(take.first_frame + rows)) {
      Fail(at, "frame " + Excerpt(cells[0]) + ", expected " +
                   std::to_string(take.first_frame + rows) + " (one row per frame, in order)");
    }
    times.push_back(Number(cells[1], at, "time"));
    time_lines.push_back(lines.number());
    resolution = std::min(resolution, Resolution(cells[1]));
    for (size_t m = 0; m < markers; ++m) {
      const std::string_view* xyz = &cells[2 + 3 * m];
      const int missing = IsMissing(xyz[0]) + IsMissing(xyz[1]) + IsMissing(xyz[2]);
      if (missing == 3) {
        take.positions.emplace_back(nan, nan, nan);
        take.residuals.push_back(-1.0f);
        continue;
      }
      if (missing != 0) {
        Fail(at, "marker '" + Excerpt(take.labels[m]) +
                     "': some coordinates are missing, expected all three or none");
      }
      Vec3f p;
      for (int c = 0; c < 3; ++c) {
        const double v = Number(xyz[c], at, std::string(header[2 + 3 * m + c]));
        if (std::abs(v) > limits::kMaxCoordinate) {
          Fail(at, std::string(header[2 + 3 * m + c]) + ": " + FormatNumber(v) + " is beyond +-" +
                       FormatNumber(limits::kMaxCoordinate));
        }
        p[c] = static_cast<float>(v);
      }
      take.positions.push_back(p);
      take.residuals.push_back(0.0f);
    }
    ++rows;
  }
  if (!stated_rate && rows < 2) {
    Fail(source,
         std::to_string(rows) + " rows: the rate needs two rows' times or a '# rate: FPS' line");
  }
  // Evenly spaced: each step within a quarter of the typical one (the median, or the stated
  // rate's), give or take how finely the times are written.
  double typical = 0;
  if (stated_rate) {
    typical = 1.0 / *stated_rate;
  } else if (rows >= 2) {
    std::vector<double> steps(times.size() - 1);
    for (size_t r = 1; r < times.size(); ++r) steps[r - 1] = times[r] - times[r - 1];
    std::nth_element(steps.begin(), steps.begin() + steps.size() / 2, steps.end());
    typical = steps[steps.size() / 2];
  }
  for (size_t r = 1; r < times.size(); ++r) {
    const double step = times[r] - times[r - 1];
    if (!(typical > 0) || std::abs(step - typical) > 0.25 * typical + resolution) {
      Fail(source + ":" + std::to_string(time_lines[r]),
           "time " + Short(times[r]) + " is " + Short(step) +
               " s after the previous row's, expected " +
               (typical > 0 ? "about " + Short(typical) : std::string("a positive step")) +
               " (evenly spaced rows, one per frame)");
    }
  }
  if (stated_rate) {
    take.rate = *stated_rate;
  } else {
    const double duration = times.back() - times.front();
    take.rate = static_cast<double>(rows - 1) / duration;
    // Times written to a few decimals tell the rate only so far: a whole number within that
    // is the rate.
    const double uncertainty = take.rate * resolution / duration + 1e-9 * take.rate;
    if (std::abs(take.rate - std::round(take.rate)) <= uncertainty) {
      take.rate = std::round(take.rate);
    }
  }
  CheckMarkerTakeSize(static_cast<int64_t>(markers), rows, take.rate, source);
  take.Validate(source);
  return take;
}

std::string MarkerTakeToCsv(const MarkerTake& take) {
  take.Validate("CSV");
  for (const std::string& label : take.labels) {
    if (label.find_first_of(",\"\r\n#") != std::string::npos || Trim(label) != label) {
      throw Error("CSV: marker label '" + Excerpt(label) +
                  "' has commas, quotes, '#', line breaks or surrounding spaces, which this CSV "
                  "cannot hold");
    }
  }
  std::string out;
  const double u = take.meters_per_unit;
  const char* units = u == 0.001  ? "mm"
                      : u == 0.01 ? "cm"
                      : u == 1.0  ? "m"
                      : u == 0    ? "unknown"
                                  : nullptr;
  if (units == nullptr) {
    throw Error("CSV: meters_per_unit " + FormatNumber(u) +
                " has no unit name; expected 0.001 (mm), 0.01 (cm), 1 (m) or 0 (unknown)");
  }
  out += std::string("# units: ") + units + "\n# rate: ";
  AppendNumber(&out, take.rate);
  out += "\nframe,time";
  for (const std::string& label : take.labels) {
    out += "," + label + "_x," + label + "_y," + label + "_z";
  }
  out.push_back('\n');
  for (int f = 0; f < take.NumFrames(); ++f) {
    out += std::to_string(static_cast<int64_t>(take.first_frame) + f);
    out.push_back(',');
    AppendNumber(&out, f / take.rate);
    for (int m = 0; m < take.NumMarkers(); ++m) {
      for (int c = 0; c < 3; ++c) {
        out.push_back(',');
        if (take.Valid(f, m)) AppendNumber(&out, take.At(f, m)[c]);
      }
    }
    out.push_back('\n');
  }
  return out;
}

}  // namespace facies
