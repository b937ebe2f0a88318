#include "dialog_lm.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>

#include "facies/core/error.h"

namespace facies {
namespace {

constexpr double kDiscount = 0.5;

using Gram = std::vector<std::string>;

std::string Join(const Gram& g) {
  std::string out;
  for (const std::string& w : g) out += (out.empty() ? "" : " ") + w;
  return out;
}

}  // namespace

std::vector<std::string> DialogWords(std::string_view dialog,
                                     const std::function<bool(const std::string&)>& known,
                                     std::vector<std::string>* unknown) {
  std::vector<std::string> out;
  std::string word;
  auto flush = [&] {
    while (!word.empty() && word.back() == '\'') word.pop_back();
    while (!word.empty() && word.front() == '\'') word.erase(word.begin());
    if (word.empty()) return;
    if (word.find_first_of("0123456789") == std::string::npos && known(word)) {
      out.push_back(word);
    } else if (unknown != nullptr) {
      unknown->push_back(word);
    }
    word.clear();
  };
  auto sentence_end = [&] {
    if (!out.empty() && out.back() != "</s>") out.push_back("</s>");
  };
  for (size_t i = 0; i < dialog.size();) {
    const unsigned char u = static_cast<unsigned char>(dialog[i]);
    if (u < 0x80) {
      ++i;
      if (std::isalnum(u) || u == '\'') {  // a word with digits is named as unknown
        word += static_cast<char>(std::tolower(u));
        continue;
      }
      flush();
      word.clear();
      if (u == '.' || u == '!' || u == '?' || u == ';' || u == '\n') sentence_end();
      continue;
    }
    // A UTF-8 sequence: typographic apostrophes are apostrophes; quotes, dashes, ellipses,
    // spaces and other punctuation separate words; anything else is a letter of a word.
    const size_t length = u >= 0xF0 ? 4 : u >= 0xE0 ? 3 : u >= 0xC0 ? 2 : 1;
    char32_t code = length == 4 ? u & 0x07 : length == 3 ? u & 0x0F : length == 2 ? u & 0x1F : u;
    for (size_t k = 1; k < length && i + k < dialog.size(); ++k)
      code = (code << 6) | (static_cast<unsigned char>(dialog[i + k]) & 0x3F);
    const std::string_view bytes = dialog.substr(i, length);
    i += length;
    if (code == 0x2018 || code == 0x2019 || code == 0x02BC) {
      word += '\'';
    } else if ((code >= 0x00A0 && code <= 0x00BF) || (code >= 0x2000 && code <= 0x206F) ||
               (code >= 0x3000 && code <= 0x303F)) {
      flush();
      word.clear();
      if (code == 0x2026 || code == 0x3002) sentence_end();
    } else {
      word += bytes;
    }
  }
  flush();
  if (!out.empty() && out.back() != "</s>") out.push_back("</s>");
  return out;
}

std::string DialogArpa(const std::vector<std::string>& words) {
  // The sentences, each as <s> w1 .. wn </s>.
  std::vector<Gram> sentences(1, Gram{"<s>"});
  for (const std::string& w : words) {
    sentences.back().push_back(w);
    if (w == "</s>") sentences.push_back({"<s>"});
  }
  if (sentences.back().size() == 1) sentences.pop_back();
  if (sentences.empty()) throw Error("the dialog has no word the recogniser's dictionary knows");

  std::map<Gram, double> counts[3];
  std::map<Gram, std::set<std::string>> followers[2];  // history -> the words seen after it
  double tokens = 0;
  for (const Gram& s : sentences) {
    for (size_t i = 0; i < s.size(); ++i) {
      for (size_t n = 1; n <= 3 && n <= i + 1; ++n) {
        const Gram gram(s.begin() + (i + 1 - n), s.begin() + i + 1);
        counts[n - 1][gram] += 1;
        if (n >= 2) followers[n - 2][Gram(gram.begin(), gram.end() - 1)].insert(gram.back());
      }
      if (s[i] != "<s>") tokens += 1;
    }
  }
  // p1: the unigram distribution (<s> is never predicted).
  std::map<std::string, double> p1;
  for (const auto& [g, c] : counts[0]) p1[g[0]] = g[0] == "<s>" ? 0.0 : c / tokens;
  // Each order's discounted probability, and each history's back-off weight: the mass taken
  // from its seen words, over the lower order's mass of the words it did not see.
  std::map<Gram, double> p[3];
  for (const auto& [g, _] : counts[0]) p[0][g] = p1[g[0]];
  std::map<Gram, double> backoff[2];
  for (size_t n = 2; n <= 3; ++n) {
    for (const auto& [g, c] : counts[n - 1]) {
      const Gram history(g.begin(), g.end() - 1);
      const double history_count = counts[n - 2].at(history);
      p[n - 1][g] = (c - kDiscount) / history_count;
    }
    for (const auto& [history, seen] : followers[n - 2]) {
      if (history.size() != n - 1) continue;
      const double left = kDiscount * seen.size() / counts[n - 2].at(history);
      double lower_seen = 0.0;
      for (const std::string& w : seen) {
        Gram lower(history.begin() + 1, history.end());
        lower.push_back(w);
        const auto it = p[n - 2].find(lower);
        lower_seen += it != p[n - 2].end() ? it->second : 0.0;
      }
      backoff[n - 2][history] = left / std::max(1e-6, 1.0 - lower_seen);
    }
  }
  auto log10p = [](double x) { return x > 0.0 ? std::log10(x) : -99.0; };
  std::ostringstream out;
  out << "\\data\\\n";
  for (int n = 1; n <= 3; ++n) out << "ngram " << n << "=" << counts[n - 1].size() << "\n";
  for (int n = 1; n <= 3; ++n) {
    out << "\n\\" << n << "-grams:\n";
    for (const auto& [g, prob] : p[n - 1]) {
      char line[64];
      std::snprintf(line, sizeof line, "%.4f", log10p(prob));
      out << line << " " << Join(g);
      if (n < 3) {
        const auto it = backoff[n - 1].find(g);
        std::snprintf(line, sizeof line, " %.4f",
                      it != backoff[n - 1].end() ? log10p(it->second) : 0.0);
        if (g.back() != "</s>") out << line;
      }
      out << "\n";
    }
  }
  out << "\n\\end\\\n";
  return out.str();
}

}  // namespace facies
