#include "facies/live/live_session.h"

#include <algorithm>
#include <cmath>

#include "facies/core/error.h"

namespace facies {
namespace {

// 0 before x = 0, 1 after x = 1, smooth (zero slope) at both ends: a blend with no corner.
float SmoothRamp(double x) {
  const double c = std::clamp(x, 0.0, 1.0);
  return static_cast<float>(c * c * (3.0 - 2.0 * c));
}

bool EndsClause(std::string_view line, size_t i) {
  const char c = line[i];
  if (c == '\n') return true;
  if (c != ',' && c != ';' && c != ':' && c != '.' && c != '!' && c != '?') return false;
  return i + 1 == line.size() || line[i + 1] == ' ' || line[i + 1] == '\t' || line[i + 1] == '\n';
}

std::string Trimmed(std::string_view text) {
  const size_t begin = text.find_first_not_of(" \t\r\n");
  if (begin == std::string_view::npos) return {};
  const size_t end = text.find_last_not_of(" \t\r\n");
  return std::string(text.substr(begin, end + 1 - begin));
}

}  // namespace

void LiveSessionOptions::Check() const {
  speak.Check();
  if (!(life_seconds >= 1.0 && life_seconds <= 3600.0)) {
    throw Error("live session: life_seconds is " + std::to_string(life_seconds) +
                ", expected 1 to 3600");
  }
  if (!(blend_seconds >= 0.0 && blend_seconds <= 2.0)) {
    throw Error("live session: blend_seconds is " + std::to_string(blend_seconds) +
                ", expected 0 to 2");
  }
  if (sample_rate < 8000 || sample_rate > 192000) {
    throw Error("live session: sample_rate is " + std::to_string(sample_rate) +
                ", expected 8000 to 192000");
  }
}

std::vector<std::string> SplitClauses(std::string_view line) {
  std::vector<std::string> clauses;
  size_t begin = 0;
  for (size_t i = 0; i < line.size(); ++i) {
    if (!EndsClause(line, i)) continue;
    std::string clause = Trimmed(line.substr(begin, i + 1 - begin));
    if (!clause.empty()) clauses.push_back(std::move(clause));
    begin = i + 1;
  }
  std::string rest = Trimmed(line.substr(std::min(begin, line.size())));
  if (!rest.empty()) clauses.push_back(std::move(rest));
  return clauses;
}

std::shared_ptr<const LiveClause> SpeakClause(std::string_view text, const Rig& rig,
                                              const LiveSessionOptions& options) {
  SpeakOptions speak = options.speak;
  speak.life = LifeOptions::Still();  // the session's life runs under every line
  SpokenAnimation spoken = Speak(text, rig, speak);
  if (spoken.utterance.audio.sample_rate != options.sample_rate) {
    throw Error("live session: the voice speaks at " +
                std::to_string(spoken.utterance.audio.sample_rate) + " Hz, the session's " +
                "sample_rate is " + std::to_string(options.sample_rate));
  }
  const double duration = spoken.timeline.duration;
  return std::make_shared<const LiveClause>(
      LiveClause{std::string(text), TimelineSampler(spoken.timeline, rig),
                 std::move(spoken.utterance.audio), duration});
}

double LiveSession::Line::End() const {
  return clauses.empty() ? start : clauses.back().start + clauses.back().clause->duration;
}

float LiveSession::Line::Weight(double t, double blend) const {
  if (number == 0) return 0.0f;
  const double b = std::max(blend, 1e-9);
  float w = 1.0f;
  if (blend_in) w *= SmoothRamp((t - start) / b);
  if (cut >= 0.0) w *= 1.0f - SmoothRamp((t - cut) / b);
  if (static_cast<int>(clauses.size()) == expected) w *= 1.0f - SmoothRamp((t - End()) / b);
  return w;
}

LiveSession::LiveSession(const Rig& rig, const LiveSessionOptions& options)
    : rig_(&rig),
      options_((options.Check(), options)),
      life_(
          [&] {
            Timeline timeline;
            timeline.duration = options.life_seconds;
            timeline.fps = options.speak.fps;
            Layer life = MakeLifeLayer(options.life_seconds, options.life);
            if (!life.tracks.empty()) timeline.layers.push_back(std::move(life));
            return timeline;
          }(),
          rig) {}

int LiveSession::StartLine(std::shared_ptr<const LiveClause> first, int clauses, double t) {
  const bool heard = Speaking(t);
  // A line still fading from an earlier barge-in is dropped: two fades at once are rare (lines
  // 100 ms apart) and its weight is already low.
  previous_ = current_;
  if (previous_.number != 0 && previous_.cut < 0.0) previous_.cut = t;
  current_ = Line{++lines_, std::max(clauses, 1), t, -1.0, heard, {{std::move(first), t}}};
  return current_.number;
}

void LiveSession::ContinueLine(std::shared_ptr<const LiveClause> clause, double t) {
  if (current_.number == 0) throw Error("live session: a clause continues no line");
  current_.clauses.push_back({std::move(clause), std::max(t, current_.End())});
}

double LiveSession::QueuedUntil() const { return current_.number == 0 ? 0.0 : current_.End(); }

bool LiveSession::AwaitsClauses() const {
  return current_.number != 0 && static_cast<int>(current_.clauses.size()) < current_.expected;
}

bool LiveSession::Speaking(double t) const {
  const double blend = options_.blend_seconds;
  return current_.Weight(t, blend) > 0.0f || previous_.Weight(t, blend) > 0.0f ||
         (current_.number != 0 && t < current_.End());
}

void LiveSession::AddLine(Line& line, double t, float weight, RigParams* params) {
  if (weight <= 0.0f || line.clauses.empty()) return;
  // The clause said at t; between clauses (the next one late) and after the last, the last
  // one's end is held.
  const Scheduled* at = &line.clauses.front();
  for (const Scheduled& s : line.clauses) {
    if (s.start <= t) at = &s;
  }
  const double local = std::clamp(t - at->start, 0.0, at->clause->duration);
  at->clause->motion.Sample(local, &scratch_);
  for (size_t i = 0; i < params->values.size(); ++i)
    params->values[i] += weight * scratch_.values[i];
}

void LiveSession::Pose(double t, RigParams* params) {
  life_.Sample(std::fmod(std::max(t, 0.0), options_.life_seconds), params);
  const double blend = options_.blend_seconds;
  AddLine(previous_, t, previous_.Weight(t, blend), params);
  AddLine(current_, t, current_.Weight(t, blend), params);
  const std::vector<RigParam>& ranges = rig_->params();
  for (size_t i = 0; i < ranges.size(); ++i)
    params->values[i] = std::clamp(params->values[i], ranges[i].min, ranges[i].max);
}

void LiveSession::AddSound(const Line& line, int64_t first_sample, int sample_rate, double blend,
                           std::span<float> out) {
  if (line.number == 0) return;
  const double b = std::max(blend, 1e-9);
  const int64_t cut_sample = line.cut >= 0.0 ? std::llround(line.cut * sample_rate) : -1;
  for (const Scheduled& s : line.clauses) {
    const int64_t start = std::llround(s.start * sample_rate);
    const std::vector<float>& samples = s.clause->audio.samples;
    const int64_t n = static_cast<int64_t>(samples.size());
    const int64_t begin = std::max<int64_t>(first_sample, start);
    const int64_t end =
        std::min<int64_t>(first_sample + static_cast<int64_t>(out.size()), start + n);
    for (int64_t i = begin; i < end; ++i) {
      float gain = 1.0f;
      if (cut_sample >= 0 && i >= cut_sample)
        gain = 1.0f - SmoothRamp(static_cast<double>(i - cut_sample) / (b * sample_rate));
      if (gain <= 0.0f) break;
      out[i - first_sample] += gain * samples[i - start];
    }
  }
}

void LiveSession::Sound(int64_t first_sample, std::span<float> out) const {
  std::fill(out.begin(), out.end(), 0.0f);
  const int rate = options_.sample_rate;
  AddSound(previous_, first_sample, rate, options_.blend_seconds, out);
  AddSound(current_, first_sample, rate, options_.blend_seconds, out);
}

}  // namespace facies
