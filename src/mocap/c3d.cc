// C3D marker takes, after "The C3D File Format User Guide" (Motion Lab Systems, c3d.org): a file
// of 512-byte blocks holding a header block, a parameter section (groups and parameters, each
// record linked to the next by an offset) and a data section of frames, each the points' X, Y,
// Z and residual word followed by the frame's analog samples. Every number is in the byte
// order and float format of the processor type named in the parameter section: Intel (little-
// endian IEEE), DEC (little-endian 16-bit words, VAX F-floats) or MIPS (big-endian IEEE).
#include <algorithm>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <optional>
#include <unordered_map>

#include "facies/core/error.h"
#include "facies/core/limits.h"
#include "facies/mocap/marker_io.h"

namespace facies {

namespace {

constexpr int64_t kBlock = 512;
constexpr int kKey = 0x50;              // header byte 2: "3D points with analog samples"
constexpr int kProcessorBase = 83;      // + 1 Intel, + 2 DEC, + 3 MIPS
constexpr int kHeaderEventKey = 12345;  // header word 150: four-character event labels
constexpr int kMaxHeaderEvents = 18;
constexpr int kMaxDim = 255;               // a dimension is one byte
constexpr int kMaxParameterBytes = 32000;  // a record's data, so that its int16 link fits

std::string Upper(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return out;
}

// C3D pads strings with spaces (some writers with NULs).
std::string_view TrimRight(std::string_view s) {
  while (!s.empty() && (s.back() == ' ' || s.back() == '\0')) s.remove_suffix(1);
  return s;
}

std::string_view TrimLabel(std::string_view s) {  // of spaces and NULs
  s = TrimRight(s);
  while (!s.empty() && s.front() == ' ') s.remove_prefix(1);
  return s;
}

// The processor's 16-bit integers and 32-bit floats.
class Codec {
 public:
  explicit Codec(C3dProcessor processor) : processor_(processor) {}

  uint16_t U16(const char* p) const {
    const auto b0 = static_cast<uint8_t>(p[0]), b1 = static_cast<uint8_t>(p[1]);
    return processor_ == C3dProcessor::kMips ? static_cast<uint16_t>(b0 << 8 | b1)
                                             : static_cast<uint16_t>(b1 << 8 | b0);
  }
  int16_t I16(const char* p) const { return static_cast<int16_t>(U16(p)); }

  float F32(const char* p) const {
    uint32_t u = 0;
    for (int i = 0; i < 4; ++i) {
      const uint32_t b = static_cast<uint8_t>(p[i]);
      u |= processor_ == C3dProcessor::kMips ? b << (8 * (3 - i)) : b << (8 * i);
    }
    return processor_ == C3dProcessor::kDec ? FromVax(u) : std::bit_cast<float>(u);
  }

  void PutU16(std::string* out, uint16_t v) const {
    const char lo = static_cast<char>(v & 0xff), hi = static_cast<char>(v >> 8);
    if (processor_ == C3dProcessor::kMips) {
      out->push_back(hi), out->push_back(lo);
    } else {
      out->push_back(lo), out->push_back(hi);
    }
  }
  void PutI16(std::string* out, int v) const { PutU16(out, static_cast<uint16_t>(v)); }

  void PutF32(std::string* out, float v) const {
    const uint32_t u = processor_ == C3dProcessor::kDec ? ToVax(v) : std::bit_cast<uint32_t>(v);
    for (int i = 0; i < 4; ++i) {
      const int shift = processor_ == C3dProcessor::kMips ? 8 * (3 - i) : 8 * i;
      out->push_back(static_cast<char>((u >> shift) & 0xff));
    }
  }

  // A VAX F-float read as a little-endian 32-bit word `u`: its first 16-bit word (sign, 8-bit
  // exponent excess 128, high fraction bits) is u's low half. With the halves swapped the bits
  // are IEEE's layout, but the VAX value is 0.1f x 2^(e-128), a quarter of IEEE's 1.f x
  // 2^(e-127). Exponent 0 is zero (or, with the sign, VAX's reserved operand, read as 0).
  static float FromVax(uint32_t u) {
    const uint32_t bits = (u << 16) | (u >> 16);
    const int exponent = static_cast<int>((bits >> 23) & 0xff);
    if (exponent == 0) return 0.0f;
    const double mantissa = static_cast<double>((bits & 0x7fffff) | 0x800000);
    const double value = std::ldexp(mantissa, exponent - 152);  // 0.1f x 2^(e-128)
    return static_cast<float>(bits >> 31 ? -value : value);
  }

  // The inverse; values too small for VAX become 0 (callers never pass NaN or infinity).
  static uint32_t ToVax(float v) {
    if (v == 0.0f || !std::isfinite(v)) return 0;
    int e = 0;
    const float m = std::frexp(std::abs(v), &e);  // v = m x 2^e, m in [0.5, 1)
    const int exponent = e + 128;
    if (exponent <= 0) return 0;
    if (exponent > 255) return ToVax(v > 0 ? 1.7e38f : -1.7e38f);
    const auto fraction = static_cast<uint32_t>(std::ldexp(m, 24)) & 0x7fffff;
    const uint32_t bits =
        (v < 0 ? 1u << 31 : 0u) | static_cast<uint32_t>(exponent) << 23 | fraction;
    return (bits << 16) | (bits >> 16);
  }

 private:
  C3dProcessor processor_;
};

struct Parameter {
  std::string group, name;  // upper case
  int type = 0;             // -1 char, 1 byte, 2 int16, 4 float; others are rejected on use
  std::vector<int> dims;
  std::string_view data;
  std::string Where() const { return "parameter " + group + ":" + name; }
};

class C3dReader {
 public:
  C3dReader(std::string_view bytes, std::string_view source) : bytes_(bytes), source_(source) {}

  MarkerTake Read() {
    ReadParameters();
    MarkerTake take;
    ReadLayout(&take);
    ReadLabels(&take);
    ReadEvents(&take);
    ReadData(&take);
    take.Validate(source_);
    return take;
  }

 private:
  [[noreturn]] void Fail(const std::string& section, const std::string& what) const {
    throw Error(source_ + ": " + section + ": " + what);
  }

  // Header word `word` (numbered from 1 as the user guide does).
  const char* HeaderWord(int word) const { return bytes_.data() + 2 * (word - 1); }
  int HeaderU16(int word) const { return codec_->U16(HeaderWord(word)); }
  float HeaderF32(int word) const { return codec_->F32(HeaderWord(word)); }

  void ReadParameters() {
    if (bytes_.size() < static_cast<size_t>(kBlock)) {
      Fail("header", "the file has " + std::to_string(bytes_.size()) +
                         " bytes, fewer than C3D's 512-byte header block");
    }
    const int parameter_block = static_cast<uint8_t>(bytes_[0]);
    const int key = static_cast<uint8_t>(bytes_[1]);
    if (key != kKey) {
      Fail("header", "byte 2 is " + std::to_string(key) +
                         ", expected 80 (0x50, C3D's key; is this a C3D file?)");
    }
    if (parameter_block < 2) {
      Fail("header", "the parameter section is said to start at block " +
                         std::to_string(parameter_block) + ", expected 2 or later");
    }
    const int64_t start = (parameter_block - 1) * kBlock;
    const auto size = static_cast<int64_t>(bytes_.size());
    if (start + 4 > size) {
      Fail("header", "the parameter section starts at block " + std::to_string(parameter_block) +
                         " (byte " + std::to_string(start) + "), beyond the end of the file (" +
                         std::to_string(size) + " bytes)");
    }
    const int blocks = static_cast<uint8_t>(bytes_[start + 2]);
    const int processor = static_cast<uint8_t>(bytes_[start + 3]);
    if (processor < kProcessorBase + 1 || processor > kProcessorBase + 3) {
      Fail("parameter section", "processor type " + std::to_string(processor) +
                                    " is unknown, expected 84 (Intel), 85 (DEC) or 86 (MIPS)");
    }
    codec_.emplace(static_cast<C3dProcessor>(processor - kProcessorBase - 1));
    const int64_t end = start + blocks * kBlock;
    if (blocks == 0 || end > size) {
      Fail(
          "parameter section",
          std::to_string(blocks) + " blocks from byte " + std::to_string(start) +
              (blocks == 0 ? ", expected at least 1"
                           : " run past the end of the file (" + std::to_string(size) + " bytes)"));
    }
    std::map<int, std::string> groups;
    struct Raw {
      int group_id;
      Parameter parameter;
    };
    std::vector<Raw> raws;
    for (int64_t pos = start + 4; pos + 2 <= end;) {
      const int name_length = std::abs(static_cast<int8_t>(bytes_[pos]));  // < 0: locked
      const int id = static_cast<int8_t>(bytes_[pos + 1]);
      if (name_length == 0 || id == 0) break;  // the section's end
      const std::string at = "the record at byte " + std::to_string(pos);
      const int64_t link = pos + 2 + name_length;
      if (link + 2 > end) Fail("parameter section", at + " runs past the section's end");
      const std::string name = Upper(bytes_.substr(pos + 2, name_length));
      const int offset = codec_->I16(bytes_.data() + link);
      const int64_t next = offset == 0 ? end : link + offset;
      if (offset < 0 || next > end || (offset != 0 && offset < 2)) {
        Fail("parameter section", at + " ('" + Excerpt(name) + "') links to byte " +
                                      std::to_string(link + offset) + ", outside the section (" +
                                      std::to_string(link + 2) + " to " + std::to_string(end) +
                                      ")");
      }
      if (id < 0) {
        groups.emplace(-id, name);
      } else {
        // Type, dimension count, dimensions and data must lie before the next record.
        int64_t p = link + 2;
        const std::string what = at + " ('" + Excerpt(name) + "')";
        if (p + 2 > next) Fail("parameter section", what + " ends before its type and dimensions");
        Parameter parameter;
        parameter.name = name;
        parameter.type = static_cast<int8_t>(bytes_[p]);
        const int num_dims = static_cast<uint8_t>(bytes_[p + 1]);
        p += 2;
        if (p + num_dims > next) Fail("parameter section", what + " ends inside its dimensions");
        int64_t count = 1;
        for (int d = 0; d < num_dims; ++d) {
          const int dim = static_cast<uint8_t>(bytes_[p + d]);
          parameter.dims.push_back(dim);
          count = std::min<int64_t>(count * dim, size);  // stays small: compared to the file
        }
        p += num_dims;
        const int64_t data_bytes = count * std::abs(parameter.type);
        if (parameter.type == -1 || parameter.type == 1 || parameter.type == 2 ||
            parameter.type == 4) {
          if (p + data_bytes > next) {
            Fail("parameter section",
                 what + " has " + std::to_string(data_bytes) + " bytes of data from byte " +
                     std::to_string(p) + ", past its record's end at byte " + std::to_string(next));
          }
          parameter.data = bytes_.substr(p, data_bytes);
        }
        raws.push_back({id, std::move(parameter)});
      }
      if (offset == 0) break;
      pos = next;
    }
    for (Raw& raw : raws) {
      const auto group = groups.find(raw.group_id);
      if (group == groups.end()) continue;  // a parameter of no group: nothing to look up
      raw.parameter.group = group->second;
      const std::string key_name = group->second + ":" + raw.parameter.name;
      parameters_.emplace(key_name, std::move(raw.parameter));  // the first one counts
    }
  }

  const Parameter* Find(const std::string& group, const std::string& name) const {
    const auto it = parameters_.find(group + ":" + name);
    return it == parameters_.end() ? nullptr : &it->second;
  }

  // Saturates: the dimensions of a record with an unknown type were never checked.
  int64_t Count(const Parameter& p) const {
    int64_t count = 1;
    for (int dim : p.dims) count = std::min<int64_t>(count * dim, int64_t{1} << 40);
    return count;
  }

  // Element `index` of a numeric parameter; int16 values as unsigned where `unsigned16` (C3D
  // stores counts up to 65535 in them).
  double Number(const Parameter& p, int64_t index = 0, bool unsigned16 = false) const {
    if (p.type == -1) Fail(p.Where(), "expected a number, found characters");
    if (p.type != 1 && p.type != 2 && p.type != 4) {
      Fail(p.Where(), "type " + std::to_string(p.type) + ", expected 1, 2 or 4 (a number)");
    }
    if (index >= Count(p)) {
      Fail(p.Where(), "has " + std::to_string(Count(p)) + " values, expected at least " +
                          std::to_string(index + 1));
    }
    const char* at = p.data.data() + index * p.type;
    if (p.type == 1) return static_cast<int8_t>(*at);
    if (p.type == 2) return unsigned16 ? codec_->U16(at) : codec_->I16(at);
    return codec_->F32(at);
  }

  // A count or frame number: a whole number in [0, max].
  int64_t Whole(const Parameter& p, int64_t index, int64_t max) const {
    const double value = Number(p, index, /*unsigned16=*/true);
    if (!(value >= 0 && value <= static_cast<double>(max)) || value != std::floor(value)) {
      Fail(p.Where(),
           FormatNumber(value) + " is not a whole number in [0, " + std::to_string(max) + "]");
    }
    return static_cast<int64_t>(value);
  }

  // A character parameter as strings: the first dimension is each string's length.
  std::vector<std::string> Strings(const Parameter& p) const {
    if (p.type != -1) Fail(p.Where(), "expected characters, found numbers");
    if (p.dims.size() <= 1) return {std::string(TrimRight(p.data))};
    const int64_t length = p.dims[0];
    const int64_t count = length == 0 ? 0 : Count(p) / length;
    std::vector<std::string> out;
    out.reserve(count);  // no more than the record's bytes
    for (int64_t i = 0; i < count; ++i) {
      out.emplace_back(TrimRight(p.data.substr(i * length, length)));
    }
    return out;
  }

  // The 32-bit TRIAL frame number of two unsigned 16-bit words, least significant first.
  std::optional<int64_t> TrialField(const std::string& name) const {
    const Parameter* p = Find("TRIAL", name);
    if (p == nullptr) return std::nullopt;
    return Whole(*p, 0, 65535) + 65536 * Whole(*p, 1, 65535);
  }

  void ReadLayout(MarkerTake* take) {
    const Parameter* used = Find("POINT", "USED");
    points_ = used != nullptr ? Whole(*used, 0, 65535) : HeaderU16(2);
    const Parameter* scale = Find("POINT", "SCALE");
    scale_ = scale != nullptr ? Number(*scale) : HeaderF32(7);
    const std::string scale_where = scale != nullptr ? scale->Where() : "header";
    if (!std::isfinite(scale_) || scale_ == 0) {
      Fail(scale_where, "scale " + FormatNumber(scale_) +
                            " is not a finite non-zero number (negative: float data)");
    }
    float_data_ = scale_ < 0;
    scale_ = std::abs(scale_);
    const Parameter* rate = Find("POINT", "RATE");
    take->rate = rate != nullptr ? Number(*rate) : HeaderF32(11);
    const std::string rate_where = rate != nullptr ? rate->Where() : "header";
    if (!(take->rate >= limits::kMinFps && take->rate <= limits::kMaxFps)) {
      Fail(rate_where, "rate " + FormatNumber(take->rate) + " is not within [" +
                           FormatNumber(limits::kMinFps) + ", " + FormatNumber(limits::kMaxFps) +
                           "] frames per second");
    }
    const Parameter* data_start = Find("POINT", "DATA_START");
    data_block_ = data_start != nullptr ? Whole(*data_start, 0, 65535) : HeaderU16(9);
    data_where_ = data_start != nullptr ? data_start->Where() : "header";

    // Frames: POINT:FRAMES unless it is 65535 or missing, then the TRIAL group's 32-bit range.
    const std::optional<int64_t> trial_start = TrialField("ACTUAL_START_FIELD");
    const std::optional<int64_t> trial_end = TrialField("ACTUAL_END_FIELD");
    const Parameter* frames = Find("POINT", "FRAMES");
    const int64_t header_first = HeaderU16(4), header_last = HeaderU16(5);
    const int64_t point_frames =
        frames != nullptr ? Whole(*frames, 0, std::numeric_limits<int32_t>::max()) : -1;
    if (point_frames >= 0 && point_frames != 65535) {
      frames_ = point_frames;
    } else if (trial_start && trial_end) {
      if (*trial_end < *trial_start - 1) {
        Fail("parameter TRIAL:ACTUAL_END_FIELD", std::to_string(*trial_end) +
                                                     " is before ACTUAL_START_FIELD " +
                                                     std::to_string(*trial_start));
      }
      frames_ = *trial_end - *trial_start + 1;
    } else if (point_frames >= 0) {
      frames_ = point_frames;
    } else {
      frames_ = header_last >= header_first ? header_last - header_first + 1 : 0;
    }
    const int64_t first = trial_start ? *trial_start : header_first;
    if (first + frames_ > std::numeric_limits<int32_t>::max()) {
      Fail("parameter TRIAL:ACTUAL_START_FIELD",
           "first frame " + std::to_string(first) + " is too large");
    }
    take->first_frame = static_cast<int>(first);
    CheckMarkerTakeSize(points_, frames_, take->rate, source_);

    // The analog samples stored after each frame's points, to be skipped.
    const Parameter* analog_used = Find("ANALOG", "USED");
    if (analog_used != nullptr) {
      const int64_t channels = Whole(*analog_used, 0, 65535);
      int64_t per_frame = HeaderU16(10);
      const Parameter* analog_rate = Find("ANALOG", "RATE");
      if (channels > 0 && analog_rate != nullptr) {
        const double ratio = Number(*analog_rate) / take->rate;
        if (!(ratio >= 0.5 && ratio <= 65535.5) || std::abs(ratio - std::round(ratio)) > 1e-3) {
          Fail(analog_rate->Where(), FormatNumber(Number(*analog_rate)) +
                                         " is not a whole multiple of the point rate " +
                                         FormatNumber(take->rate));
        }
        per_frame = std::llround(ratio);
      }
      analog_values_ = channels * per_frame;
    } else {
      analog_values_ = HeaderU16(3);
    }
    const Parameter* units = Find("POINT", "UNITS");
    if (units != nullptr) {
      const std::vector<std::string> strings = Strings(*units);
      const std::string unit = strings.empty() ? std::string() : Upper(TrimLabel(strings[0]));
      take->meters_per_unit = unit == "MM" ? 0.001 : unit == "CM" ? 0.01 : unit == "M" ? 1.0 : 0.0;
    }
  }

  void ReadLabels(MarkerTake* take) {
    if (points_ == 0) return;
    std::vector<std::string> labels;
    std::string where = "parameter POINT:LABELS";
    // Beyond 255 points (a dimension is a byte) the labels go on in LABELS2, LABELS3, ...
    for (int n = 1; static_cast<int64_t>(labels.size()) < points_; ++n) {
      const std::string name = n == 1 ? "LABELS" : "LABELS" + std::to_string(n);
      const Parameter* p = Find("POINT", name);
      if (p == nullptr) {
        Fail(where, std::to_string(labels.size()) + " labels, expected " + std::to_string(points_) +
                        " (POINT:USED)" + (n > 1 ? "; POINT:" + name + " is missing" : ""));
      }
      std::vector<std::string> more = Strings(*p);
      if (more.empty()) Fail(p->Where(), "holds no labels");
      for (std::string& label : more) labels.push_back(std::move(label));
    }
    labels.resize(points_);
    std::unordered_map<std::string, int64_t> seen;
    for (int64_t i = 0; i < points_; ++i) {
      if (labels[i].empty()) Fail(where, "point " + std::to_string(i + 1) + " has no label");
      const auto [it, inserted] = seen.emplace(labels[i], i);
      if (!inserted) {
        Fail(where, "label '" + Excerpt(labels[i]) + "' is repeated (points " +
                        std::to_string(it->second + 1) + " and " + std::to_string(i + 1) + ")");
      }
    }
    take->labels = std::move(labels);
  }

  void ReadEvents(MarkerTake* take) {
    const Parameter* used = Find("EVENT", "USED");
    if (used != nullptr) {
      const int64_t count = Whole(*used, 0, 65535);
      if (count == 0) return;
      const Parameter* labels_p = Find("EVENT", "LABELS");
      const Parameter* times_p = Find("EVENT", "TIMES");
      const Parameter* contexts_p = Find("EVENT", "CONTEXTS");
      if (labels_p == nullptr || times_p == nullptr) {
        Fail("parameter EVENT:USED",
             std::to_string(count) + " events, but EVENT:LABELS or EVENT:TIMES is missing");
      }
      const std::vector<std::string> labels = Strings(*labels_p);
      if (static_cast<int64_t>(labels.size()) < count) {
        Fail(labels_p->Where(), std::to_string(labels.size()) + " labels, expected " +
                                    std::to_string(count) + " (EVENT:USED)");
      }
      std::vector<std::string> contexts;
      if (contexts_p != nullptr) contexts = Strings(*contexts_p);
      // TIMES is (2, USED): whole minutes and seconds of each event, from frame 1 at 0 s.
      const bool pairs = times_p->dims.size() >= 2 && times_p->dims[0] == 2;
      if (Count(*times_p) < (pairs ? 2 : 1) * count) {
        Fail(times_p->Where(), std::to_string(Count(*times_p)) + " values, expected " +
                                   std::to_string((pairs ? 2 : 1) * count) + " (EVENT:USED)");
      }
      const double offset = (take->first_frame - 1) / take->rate;
      for (int64_t e = 0; e < count; ++e) {
        MarkerEvent event;
        event.label = labels[e];
        if (e < static_cast<int64_t>(contexts.size())) event.context = contexts[e];
        const double t = pairs ? 60.0 * Number(*times_p, 2 * e) + Number(*times_p, 2 * e + 1)
                               : Number(*times_p, e);
        if (!std::isfinite(t)) {
          Fail(times_p->Where(), "event " + std::to_string(e + 1) + ": time is not finite");
        }
        event.time = t - offset;
        take->events.push_back(std::move(event));
      }
      return;
    }
    // No EVENT group: up to 18 header events, in seconds from the file's first frame.
    const int count = static_cast<int16_t>(HeaderU16(151));
    if (HeaderU16(150) != kHeaderEventKey || count == 0) return;
    if (count < 0 || count > kMaxHeaderEvents) {
      Fail("header", "word 151: " + std::to_string(count) + " events, expected 0 to 18");
    }
    for (int e = 0; e < count; ++e) {
      MarkerEvent event;
      event.label = std::string(TrimLabel(bytes_.substr(2 * (199 - 1) + 4 * e, 4)));
      event.time = HeaderF32(153 + 2 * e);
      if (!std::isfinite(event.time)) {
        Fail("header", "event " + std::to_string(e + 1) + ": time is not finite");
      }
      take->events.push_back(std::move(event));
    }
  }

  void ReadData(MarkerTake* take) {
    const int64_t word = float_data_ ? 4 : 2;
    const int64_t stride = (4 * points_ + analog_values_) * word;
    const auto size = static_cast<int64_t>(bytes_.size());
    if (data_block_ < 1) Fail(data_where_, "data start block 0, expected 2 or later");
    const int64_t start = (data_block_ - 1) * kBlock;
    if (frames_ > 0 && stride > 0 && start + frames_ * stride > size) {
      const int64_t complete = start >= size ? 0 : (size - start) / stride;
      Fail("frame " + std::to_string(take->first_frame + complete),
           "the file ends at byte " + std::to_string(size) + ", inside frame " +
               std::to_string(complete + 1) + " of " + std::to_string(frames_) + " (" +
               std::to_string(points_) + " points, " + std::to_string(analog_values_) +
               " analog values, " + std::to_string(stride) + " bytes a frame from block " +
               std::to_string(data_block_) + ")");
    }
    if (points_ == 0) return;
    const size_t samples = static_cast<size_t>(points_ * frames_);
    take->positions.resize(samples);
    take->residuals.resize(samples);
    const float nan = std::numeric_limits<float>::quiet_NaN();
    for (int64_t f = 0; f < frames_; ++f) {
      const char* frame = bytes_.data() + start + f * stride;
      for (int64_t m = 0; m < points_; ++m) {
        const char* p = frame + 4 * m * word;
        double xyz[3];
        bool missing = false;
        int residual_word = 0;
        if (float_data_) {
          for (int c = 0; c < 3; ++c) xyz[c] = codec_->F32(p + 4 * c);
          // The fourth float holds the residual word's value (camera mask x 256 + residual).
          const float r = codec_->F32(p + 12);
          missing = !(r >= 0);
          residual_word = missing ? 0 : static_cast<int>(std::min(r, 65535.0f));
        } else {
          for (int c = 0; c < 3; ++c) xyz[c] = codec_->I16(p + 2 * c) * scale_;
          residual_word = codec_->I16(p + 6);
          missing = residual_word < 0;
        }
        const size_t i = static_cast<size_t>(f * points_ + m);
        if (missing) {
          take->positions[i] = Vec3f(nan, nan, nan);
          take->residuals[i] = -1.0f;
          continue;
        }
        for (double v : xyz) {
          if (!(std::abs(v) <= limits::kMaxCoordinate)) {
            Fail("frame " + std::to_string(take->first_frame + f),
                 "point '" + Excerpt(take->labels[m]) + "': coordinate " + FormatNumber(v) +
                     " is not a number within +-" + FormatNumber(limits::kMaxCoordinate));
          }
        }
        take->positions[i] = Vec3d(xyz[0], xyz[1], xyz[2]).cast<float>();
        take->residuals[i] = static_cast<float>((residual_word & 0xff) * scale_);
      }
    }
  }

  std::string_view bytes_;
  std::string source_;
  std::optional<Codec> codec_;
  std::unordered_map<std::string, Parameter> parameters_;  // by "GROUP:NAME"
  int64_t points_ = 0, frames_ = 0, analog_values_ = 0, data_block_ = 0;
  double scale_ = 1.0;
  bool float_data_ = false;
  std::string data_where_;
};

// The parameter section as it is written: records linked by their offsets.
class ParameterWriter {
 public:
  explicit ParameterWriter(const Codec& codec) : codec_(codec) {}

  void Group(const std::string& name, int id) {
    std::string body;
    body.push_back(0);  // no description
    Record(name, -id, body);
  }
  void Int(const std::string& name, int group, const std::vector<int>& values) {
    std::string data;
    for (int v : values) codec_.PutI16(&data, v);
    Param(
        name, group, 2,
        values.size() == 1 ? std::vector<int>{} : std::vector<int>{static_cast<int>(values.size())},
        data);
  }
  void Float(const std::string& name, int group, const std::vector<float>& values,
             const std::vector<int>& dims) {
    std::string data;
    for (float v : values) codec_.PutF32(&data, v);
    Param(name, group, 4, dims, data);
  }
  void Strings(const std::string& name, int group, const std::vector<std::string>& strings) {
    size_t length = 1;
    for (const std::string& s : strings) length = std::max(length, s.size());
    std::string data;
    for (const std::string& s : strings) data += s + std::string(length - s.size(), ' ');
    Param(name, group, -1, {static_cast<int>(length), static_cast<int>(strings.size())}, data);
  }
  void String(const std::string& name, int group, const std::string& s) {
    Param(name, group, -1, {static_cast<int>(s.size())}, s);
  }

  // The section with its 4-byte header, padded to whole blocks.
  std::string Finish(C3dProcessor processor) {
    if (last_link_ != std::string::npos) records_[last_link_] = records_[last_link_ + 1] = 0;
    std::string out;
    out.push_back(1);
    out.push_back(static_cast<char>(kKey));
    const int64_t bytes = 4 + static_cast<int64_t>(records_.size()) + 2;
    const int64_t blocks = (bytes + kBlock - 1) / kBlock;
    if (blocks > 255) {
      throw Error("C3D: the parameters take " + std::to_string(blocks) +
                  " blocks, more than C3D's 255; use fewer or shorter labels");
    }
    out.push_back(static_cast<char>(blocks));
    out.push_back(static_cast<char>(kProcessorBase + 1 + static_cast<int>(processor)));
    out += records_;
    out.resize(blocks * kBlock, '\0');
    return out;
  }

 private:
  void Param(const std::string& name, int group, int type, const std::vector<int>& dims,
             const std::string& data) {
    std::string body;
    body.push_back(static_cast<char>(type));
    body.push_back(static_cast<char>(dims.size()));
    for (int d : dims) body.push_back(static_cast<char>(d));
    body += data;
    body.push_back(0);  // no description
    Record(name, group, body);
  }

  // name length, id, name, link to the next record (from the link itself), body.
  void Record(const std::string& name, int id, const std::string& body) {
    records_.push_back(static_cast<char>(name.size()));
    records_.push_back(static_cast<char>(id));
    records_ += name;
    last_link_ = records_.size();
    codec_.PutU16(&records_, static_cast<uint16_t>(2 + body.size()));
    records_ += body;
  }

  Codec codec_;
  std::string records_;
  size_t last_link_ = std::string::npos;
};

std::string UnitName(double meters_per_unit) {
  if (meters_per_unit == 0.001) return "mm";
  if (meters_per_unit == 0.01) return "cm";
  if (meters_per_unit == 1.0) return "m";
  if (meters_per_unit == 0.0) return "";
  throw Error("C3D: meters_per_unit " + FormatNumber(meters_per_unit) +
              " has no unit name; expected 0.001 (mm), 0.01 (cm), 1 (m) or 0 (unknown)");
}

}  // namespace

MarkerTake MarkerTakeFromC3d(std::string_view bytes, std::string_view source) {
  return C3dReader(bytes, source).Read();
}

std::string MarkerTakeToC3d(const MarkerTake& take, const C3dWriteOptions& options) {
  take.Validate("C3D");
  const Codec codec(options.processor);
  const int points = take.NumMarkers();
  const int64_t frames = take.NumFrames();
  if (take.first_frame < 0) {
    throw Error("C3D: first frame " + std::to_string(take.first_frame) +
                " is negative; C3D numbers frames from 0 up");
  }
  const int64_t last = take.first_frame + frames - 1;
  if (take.events.size() > static_cast<size_t>(kMaxDim)) {
    throw Error("C3D: " + std::to_string(take.events.size()) + " events, more than the " +
                std::to_string(kMaxDim) + " of C3D's EVENT group");
  }
  for (const std::string& s : take.labels) {
    if (s.size() > static_cast<size_t>(kMaxDim)) {
      throw Error("C3D: label '" + Excerpt(s) + "' is longer than C3D's 255 characters");
    }
  }
  for (const MarkerEvent& e : take.events) {
    if (e.label.size() > static_cast<size_t>(kMaxDim) ||
        e.context.size() > static_cast<size_t>(kMaxDim)) {
      throw Error("C3D: event '" + Excerpt(e.label) + "': label or context is longer than 255");
    }
  }

  // One scale serves both the integer coordinates (within +-32000) and the residuals (a byte).
  double max_coordinate = 0, max_residual = 0;
  for (size_t i = 0; i < take.positions.size(); ++i) {
    if (!take.positions[i].allFinite()) continue;
    max_coordinate = std::max<double>(max_coordinate, take.positions[i].cwiseAbs().maxCoeff());
    max_residual = std::max<double>(max_residual, take.residuals[i]);
  }
  float scale = static_cast<float>(std::max(max_coordinate / 32000.0, max_residual / 255.0));
  if (!(scale > 0)) scale = 1.0f;

  const auto build_parameters = [&](int data_block) {
    ParameterWriter w(codec);
    w.Group("POINT", 1);
    w.Int("USED", 1, {points});
    w.Int("FRAMES", 1, {static_cast<int>(std::min<int64_t>(frames, 65535))});
    w.Float("SCALE", 1, {options.float_data ? -scale : scale}, {});
    w.Float("RATE", 1, {static_cast<float>(take.rate)}, {});
    w.Int("DATA_START", 1, {data_block});
    const std::string unit = UnitName(take.meters_per_unit);
    if (!unit.empty()) w.String("UNITS", 1, unit);
    // Labels in arrays of at most 255 (a dimension is a byte) and 32000 bytes (a link is int16).
    size_t length = 1;
    for (const std::string& s : take.labels) length = std::max(length, s.size());
    const size_t per_array = std::min<size_t>(kMaxDim, kMaxParameterBytes / length);
    for (size_t begin = 0, n = 1; begin < take.labels.size(); begin += per_array, ++n) {
      const size_t end = std::min(take.labels.size(), begin + per_array);
      w.Strings(n == 1 ? "LABELS" : "LABELS" + std::to_string(n), 1,
                std::vector<std::string>(take.labels.begin() + begin, take.labels.begin() + end));
    }
    w.Group("ANALOG", 2);
    w.Int("USED", 2, {0});
    w.Float("RATE", 2, {static_cast<float>(take.rate)}, {});
    w.Group("TRIAL", 3);
    const auto words = [](int64_t v) {
      return std::vector<int>{static_cast<int>(v & 0xffff), static_cast<int>((v >> 16) & 0xffff)};
    };
    w.Int("ACTUAL_START_FIELD", 3, words(take.first_frame));
    w.Int("ACTUAL_END_FIELD", 3, words(std::max<int64_t>(last, 0)));
    if (!take.events.empty()) {
      w.Group("EVENT", 4);
      w.Int("USED", 4, {static_cast<int>(take.events.size())});
      std::vector<std::string> labels, contexts;
      std::vector<float> times;
      // EVENT:TIMES count from frame 1 at 0 s.
      const double offset = (take.first_frame - 1) / take.rate;
      for (const MarkerEvent& e : take.events) {
        labels.push_back(e.label);
        contexts.push_back(e.context);
        const double t = e.time + offset;
        const double minutes = std::floor(t / 60.0);
        times.push_back(static_cast<float>(minutes));
        times.push_back(static_cast<float>(t - 60.0 * minutes));
      }
      w.Strings("CONTEXTS", 4, contexts);
      w.Strings("LABELS", 4, labels);
      w.Float("TIMES", 4, times, {2, static_cast<int>(take.events.size())});
    }
    return w.Finish(options.processor);
  };
  const int parameter_blocks = static_cast<int>(build_parameters(0).size() / kBlock);
  const int data_block = 2 + parameter_blocks;
  const std::string parameters = build_parameters(data_block);

  std::string header;
  header.push_back(2);  // the parameters start at block 2
  header.push_back(static_cast<char>(kKey));
  codec.PutU16(&header, static_cast<uint16_t>(points));                                      // 2
  codec.PutU16(&header, 0);                                                                  // 3
  codec.PutU16(&header, static_cast<uint16_t>(std::min<int64_t>(take.first_frame, 65535)));  // 4
  codec.PutU16(&header, static_cast<uint16_t>(std::clamp<int64_t>(last, 0, 65535)));         // 5
  codec.PutU16(&header, 0);                                                                  // 6
  codec.PutF32(&header, options.float_data ? -scale : scale);                                // 7-8
  codec.PutU16(&header, static_cast<uint16_t>(data_block));                                  // 9
  codec.PutU16(&header, 0);                                                                  // 10
  codec.PutF32(&header, static_cast<float>(take.rate));  // 11-12
  header.resize(2 * (150 - 1), '\0');
  // The first 18 events also in the header (4-character labels), for older readers.
  const int header_events =
      static_cast<int>(std::min<size_t>(take.events.size(), kMaxHeaderEvents));
  codec.PutU16(&header, kHeaderEventKey);                       // 150
  codec.PutU16(&header, static_cast<uint16_t>(header_events));  // 151
  codec.PutU16(&header, 0);                                     // 152
  for (int e = 0; e < kMaxHeaderEvents; ++e) {                  // 153-188
    codec.PutF32(&header, e < header_events ? static_cast<float>(take.events[e].time) : 0.0f);
  }
  header.append(kMaxHeaderEvents, '\0');  // 189-197: display flags, 0 = on
  header.resize(2 * (199 - 1), '\0');
  for (int e = 0; e < kMaxHeaderEvents; ++e) {  // 199-234
    std::string label = e < header_events ? take.events[e].label.substr(0, 4) : std::string();
    label.resize(4, ' ');
    header += label;
  }
  header.resize(kBlock, '\0');

  std::string out = header + parameters;
  const int64_t word = options.float_data ? 4 : 2;
  out.reserve(out.size() + frames * points * 4 * word + kBlock);
  for (size_t i = 0; i < take.positions.size(); ++i) {
    const Vec3f& p = take.positions[i];
    const bool valid = p.allFinite();
    // The residual word: camera mask (unknown: 0) x 256 + residual / scale; -1 when invalid.
    const int residual =
        valid ? static_cast<int>(std::clamp<double>(std::round(take.residuals[i] / scale), 0, 255))
              : -1;
    for (int c = 0; c < 3; ++c) {
      const float v = valid ? p[c] : 0.0f;
      if (options.float_data) {
        codec.PutF32(&out, v);
      } else {
        codec.PutI16(&out, static_cast<int>(std::lround(v / scale)));
      }
    }
    if (options.float_data) {
      codec.PutF32(&out, static_cast<float>(residual));
    } else {
      codec.PutI16(&out, residual);
    }
  }
  out.resize((out.size() + kBlock - 1) / kBlock * kBlock, '\0');
  return out;
}

}  // namespace facies
