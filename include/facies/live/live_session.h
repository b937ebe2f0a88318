// A face speaking in real time: lines said through Speak (speech/speak.h) a clause at a time,
// laid on a session clock, with a life layer under them that runs the whole session. A new line
// interrupts the one being said (barge-in) by blending from it over a short time, in motion and
// in sound. The session only answers "the pose and the sound at time t": the clock, the threads
// and the network are LiveStreamer's (live_stream.h), so tests drive it with simulated time.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "facies/anim/life.h"
#include "facies/anim/timeline_sampler.h"
#include "facies/core/audio.h"
#include "facies/rig/rig.h"
#include "facies/speech/speak.h"

namespace facies {

struct LiveSessionOptions {
  // How the lines are said. Its `life` is not used: the session's own runs under every line.
  SpeakOptions speak;
  LifeOptions life;            // blinks, saccades and head sway over the whole session
  double life_seconds = 600;   // the life layer's length; it repeats after it (s)
  double blend_seconds = 0.1;  // barge-in: how long the old line fades into the new one (s)
  int sample_rate = 22050;     // the session's sound (espeak-ng's rate), Hz
  // Throws facies::Error naming the field.
  void Check() const;
};

// One clause of a line, said: its motion (the spoken timeline, sampled) and its sound.
struct LiveClause {
  std::string text;
  TimelineSampler motion;
  Audio audio;
  double duration = 0.0;  // s
};

// A line cut where a listener hears a break: after , ; : . ! ? (followed by a space or the end)
// and at newlines, so that the first clause is synthesised and heard while the rest is
// synthesised. Empty clauses are dropped; a line with no break is one clause.
std::vector<std::string> SplitClauses(std::string_view line);

// The clause said by `rig` (Speak with options.speak, life still). Throws facies::Error as Speak
// does (an unknown voice, text too long).
std::shared_ptr<const LiveClause> SpeakClause(std::string_view text, const Rig& rig,
                                              const LiveSessionOptions& options);

class LiveSession {
 public:
  // Keeps a pointer to the rig, which must outlive the session.
  LiveSession(const Rig& rig, const LiveSessionOptions& options);

  // A new line of `clauses` clauses, starting at t with its first: the line being said (if any)
  // fades out over blend_seconds while this one fades in. Returns the line's number (1, 2, ...).
  int StartLine(std::shared_ptr<const LiveClause> first, int clauses, double t);
  // The current line's next clause: said when its queued clauses end, or at t if that is later.
  void ContinueLine(std::shared_ptr<const LiveClause> clause, double t);
  // When the current line's queued clauses end (s; 0 before any line).
  double QueuedUntil() const;
  // Whether the current line has clauses still to come (StartLine's count not reached).
  bool AwaitsClauses() const;
  // Whether a line is heard or fading at t.
  bool Speaking(double t) const;
  int current_line() const { return current_.number; }

  // The pose at t (s): life + the lines' motion, blended, clamped to the parameters' ranges.
  // Allocates nothing once `params` and the scratch have grown. Not thread-safe.
  void Pose(double t, RigParams* params);
  // The sound of samples [first_sample, first_sample + out.size()) at sample_rate.
  void Sound(int64_t first_sample, std::span<float> out) const;
  int sample_rate() const { return options_.sample_rate; }
  const Rig& rig() const { return *rig_; }

 private:
  struct Scheduled {
    std::shared_ptr<const LiveClause> clause;
    double start = 0.0;  // s
  };
  struct Line {
    int number = 0;
    int expected = 0;  // clauses in all
    double start = 0.0;
    double cut = -1.0;  // when a newer line interrupted it (s), -1 if none
    bool blend_in = false;
    std::vector<Scheduled> clauses;
    double End() const;
    // Its weight at t: the fade-in after a barge-in, the fade-out once cut or said.
    float Weight(double t, double blend) const;
  };
  // Adds `weight` times the line's motion at t to params.
  void AddLine(Line& line, double t, float weight, RigParams* params);
  static void AddSound(const Line& line, int64_t first_sample, int sample_rate, double blend,
                       std::span<float> out);

  const Rig* rig_;
  LiveSessionOptions options_;
  TimelineSampler life_;
  Line current_, previous_;
  int lines_ = 0;
  RigParams scratch_;
};

}  // namespace facies
