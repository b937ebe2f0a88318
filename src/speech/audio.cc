#include "facies/speech/audio.h"

#include <samplerate.h>
#include <sndfile.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <utility>

#include "facies/core/check.h"
#include "facies/core/error.h"
#include "facies/core/file.h"

namespace facies {
namespace {

// libsndfile virtual IO over a growing byte buffer, so that WriteWav can hand the finished
// file to WriteFileAtomically.
struct MemoryFile {
  std::string bytes;
  sf_count_t position = 0;
};

sf_count_t MemoryLength(void* user) { return static_cast<MemoryFile*>(user)->bytes.size(); }
sf_count_t MemorySeek(sf_count_t offset, int whence, void* user) {
  auto* file = static_cast<MemoryFile*>(user);
  const sf_count_t base = whence == SEEK_SET   ? 0
                          : whence == SEEK_CUR ? file->position
                                               : file->bytes.size();
  file->position = std::max<sf_count_t>(0, base + offset);
  return file->position;
}
sf_count_t MemoryRead(void* data, sf_count_t count, void* user) {
  auto* file = static_cast<MemoryFile*>(user);
  const sf_count_t available =
      std::max<sf_count_t>(0, static_cast<sf_count_t>(file->bytes.size()) - file->position);
  const sf_count_t n = std::min(count, available);
  std::memcpy(data, file->bytes.data() + file->position, n);
  file->position += n;
  return n;
}
sf_count_t MemoryWrite(const void* data, sf_count_t count, void* user) {
  auto* file = static_cast<MemoryFile*>(user);
  const size_t end = file->position + count;
  if (end > file->bytes.size()) file->bytes.resize(end);
  std::memcpy(file->bytes.data() + file->position, data, count);
  file->position = end;
  return count;
}
sf_count_t MemoryTell(void* user) { return static_cast<MemoryFile*>(user)->position; }

// Decodes the file's bytes, taken by value: ReadAudio moves the file in instead of copying it.
Audio Decode(std::string bytes, const std::string& source) {
  MemoryFile memory{std::move(bytes), 0};
  SF_VIRTUAL_IO io{MemoryLength, MemorySeek, MemoryRead, MemoryWrite, MemoryTell};
  SF_INFO info{};
  SNDFILE* file = sf_open_virtual(&io, SFM_READ, &info, &memory);
  if (file == nullptr) {
    throw Error(source + ": not an audio file libsndfile reads (WAV, FLAC, OGG, AIFF): " +
                sf_strerror(nullptr));
  }
  // libsndfile takes frame counts from headers, which may lie: the samples are read in chunks
  // until the file ends, never into a buffer sized by the header.
  const double max_samples = static_cast<double>(limits::kMaxAudioSamples);
  if (info.samplerate < 1000 || info.samplerate > 384000 || info.channels < 1 ||
      info.channels > 64 || info.frames < 0 || static_cast<double>(info.frames) > max_samples) {
    sf_close(file);
    throw Error(source + ": " + std::to_string(info.frames) + " frames of " +
                std::to_string(info.channels) + " channels at " + std::to_string(info.samplerate) +
                " Hz: expected 1-64 channels at 1000-384000 Hz and at most " +
                std::to_string(limits::kMaxAudioSamples) + " frames (an hour at 48 kHz)");
  }
  Audio audio;
  audio.sample_rate = info.samplerate;
  // 64 Ki samples a chunk, fewer for a short file: the header may lie, but only about speed.
  const sf_count_t chunk_frames = std::clamp<sf_count_t>(info.frames, 1, 65536 / info.channels);
  std::vector<float> chunk(static_cast<size_t>(chunk_frames) * info.channels);
  for (;;) {
    const sf_count_t read = sf_readf_float(file, chunk.data(), chunk_frames);
    if (read <= 0) break;
    if (static_cast<double>(audio.samples.size() + read) > max_samples) {
      sf_close(file);
      throw Error(source + ": more than " + std::to_string(limits::kMaxAudioSamples) +
                  " frames (an hour at 48 kHz)");
    }
    for (sf_count_t i = 0; i < read; ++i) {
      float sum = 0.0f;
      for (int c = 0; c < info.channels; ++c) sum += chunk[i * info.channels + c];
      // A float file may hold NaN or infinities; they would poison every filter downstream.
      const float mean = sum / info.channels;
      audio.samples.push_back(std::isfinite(mean) ? mean : 0.0f);
    }
  }
  sf_close(file);
  if (audio.samples.empty()) throw Error(source + ": the audio file is empty");
  return audio;
}

}  // namespace

Audio AudioFromBytes(std::string_view bytes, std::string_view source) {
  return Decode(std::string(bytes), std::string(source));
}

Audio ReadAudio(const std::filesystem::path& path) {
  return Decode(ReadFileToString(path), path.string());
}

void WriteWav(const Audio& audio, const std::filesystem::path& path) {
  FACIES_CHECK(audio.sample_rate > 0);
  MemoryFile memory;
  SF_VIRTUAL_IO io{MemoryLength, MemorySeek, MemoryRead, MemoryWrite, MemoryTell};
  SF_INFO info{};
  info.samplerate = audio.sample_rate;
  info.channels = 1;
  info.format = SF_FORMAT_WAV | SF_FORMAT_PCM_16;
  SNDFILE* file = sf_open_virtual(&io, SFM_WRITE, &info, &memory);
  if (file == nullptr) throw Error(path.string() + ": cannot encode WAV: " + sf_strerror(nullptr));
  // Clip rather than wrap: libsndfile scales floats to 16 bits and clips with this on.
  sf_command(file, SFC_SET_CLIPPING, nullptr, SF_TRUE);
  sf_writef_float(file, audio.samples.data(), static_cast<sf_count_t>(audio.samples.size()));
  sf_close(file);
  WriteFileAtomically(path, memory.bytes);
}

Audio Resample(const Audio& audio, int sample_rate) {
  FACIES_CHECK(audio.sample_rate > 0 && sample_rate > 0);
  if (sample_rate == audio.sample_rate || audio.samples.empty()) {
    Audio out = audio;
    out.sample_rate = sample_rate;
    return out;
  }
  const double ratio = static_cast<double>(sample_rate) / audio.sample_rate;
  Audio out;
  out.sample_rate = sample_rate;
  out.samples.resize(static_cast<size_t>(std::ceil(audio.samples.size() * ratio)) + 16);
  SRC_DATA data{};
  data.data_in = audio.samples.data();
  data.input_frames = static_cast<long>(audio.samples.size());
  data.data_out = out.samples.data();
  data.output_frames = static_cast<long>(out.samples.size());
  data.src_ratio = ratio;
  const int status = src_simple(&data, SRC_SINC_FASTEST, 1);
  FACIES_CHECK(status == 0);
  out.samples.resize(data.output_frames_gen);
  return out;
}

}  // namespace facies
