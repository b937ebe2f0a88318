#include "facies/speech/mfcc.h"

#include <cmath>
#include <complex>
#include <string>
#include <unsupported/Eigen/FFT>
#include <vector>

#include "facies/core/error.h"

namespace facies {
namespace {

float HzToMel(float hz) { return 2595.0f * std::log10(1.0f + hz / 700.0f); }
float MelToHz(float mel) { return 700.0f * (std::pow(10.0f, mel / 2595.0f) - 1.0f); }

}  // namespace

void MfccOptions::Check() const {
  if (sample_rate < 4000) throw Error("mfcc.sample_rate: at least 4000 Hz");
  if (!(frame_length > 0) || !(hop > 0)) throw Error("mfcc.frame_length, hop: must be positive");
  if (num_filters < 4) throw Error("mfcc.num_filters: at least 4");
  if (num_coefficients < 2 || num_coefficients > num_filters)
    throw Error("mfcc.num_coefficients: 2 .. num_filters");
  if (!(low_hz >= 0 && high_hz > low_hz && high_hz <= sample_rate / 2.0f))
    throw Error("mfcc.low_hz, high_hz: expected 0 <= low < high <= sample_rate / 2");
}

Eigen::MatrixXf Mfcc(const Audio& input, const MfccOptions& options) {
  options.Check();
  const Audio audio = Resample(input, options.sample_rate);
  const int length = static_cast<int>(std::lround(options.frame_length * options.sample_rate));
  const int hop = std::max(1, static_cast<int>(std::lround(options.hop * options.sample_rate)));
  int fft_size = 1;
  while (fft_size < length) fft_size *= 2;
  const int bins = fft_size / 2 + 1;
  const int n = static_cast<int>(audio.samples.size());
  const int frames = n >= length ? 1 + (n - length) / hop : (n > 0 ? 1 : 0);
  const int k = options.num_coefficients;
  Eigen::MatrixXf out(frames, options.deltas ? 2 * k : k);
  if (frames == 0) return out;

  // Triangular filters equally spaced in mel.
  Eigen::MatrixXf filters = Eigen::MatrixXf::Zero(options.num_filters, bins);
  const float mel_low = HzToMel(options.low_hz), mel_high = HzToMel(options.high_hz);
  std::vector<float> edges(options.num_filters + 2);
  for (size_t i = 0; i < edges.size(); ++i) {
    edges[i] = MelToHz(mel_low + (mel_high - mel_low) * i / (edges.size() - 1)) * fft_size /
               options.sample_rate;
  }
  for (int f = 0; f < options.num_filters; ++f) {
    for (int b = 0; b < bins; ++b) {
      const float rise = (b - edges[f]) / (edges[f + 1] - edges[f]);
      const float fall = (edges[f + 2] - b) / (edges[f + 2] - edges[f + 1]);
      filters(f, b) = std::max(0.0f, std::min(rise, fall));
    }
  }
  // DCT-II, orthonormal.
  Eigen::MatrixXf dct(k, options.num_filters);
  for (int c = 0; c < k; ++c) {
    for (int f = 0; f < options.num_filters; ++f) {
      dct(c, f) = std::sqrt((c == 0 ? 1.0f : 2.0f) / options.num_filters) *
                  std::cos(static_cast<float>(M_PI) * c * (f + 0.5f) / options.num_filters);
    }
  }
  std::vector<float> window(length);
  for (int i = 0; i < length; ++i)
    window[i] = 0.54f - 0.46f * std::cos(2.0f * static_cast<float>(M_PI) * i / (length - 1));

  Eigen::FFT<float> fft;
  std::vector<float> frame(fft_size);
  std::vector<std::complex<float>> spectrum;
  Eigen::VectorXf power(bins);
  for (int t = 0; t < frames; ++t) {
    std::fill(frame.begin(), frame.end(), 0.0f);
    const int begin = t * hop;
    for (int i = 0; i < length && begin + i < n; ++i) {
      // Pre-emphasis (1 - 0.97 z^-1) flattens speech's spectral tilt.
      const float previous = begin + i > 0 ? audio.samples[begin + i - 1] : 0.0f;
      frame[i] = (audio.samples[begin + i] - 0.97f * previous) * window[i];
    }
    fft.fwd(spectrum, frame);
    for (int b = 0; b < bins; ++b) power[b] = std::norm(spectrum[b]);
    const Eigen::VectorXf energies = (filters * power).array().max(1e-10f).log();
    out.row(t).head(k) = (dct * energies).transpose();
  }
  if (options.normalize) {
    for (int c = 0; c < k; ++c) {
      const float mean = out.col(c).mean();
      const float variance = (out.col(c).array() - mean).square().mean();
      out.col(c) = (out.col(c).array() - mean) / std::sqrt(variance + 1e-8f);
    }
  }
  if (options.deltas) {
    for (int t = 0; t < frames; ++t) {
      Eigen::VectorXf delta = Eigen::VectorXf::Zero(k);
      for (int d = 1; d <= 2; ++d) {
        const int after = std::min(frames - 1, t + d), before = std::max(0, t - d);
        delta += d * (out.row(after).head(k) - out.row(before).head(k)).transpose();
      }
      out.row(t).tail(k) = delta.transpose() / 10.0f;
    }
  }
  return out;
}

}  // namespace facies
