#include "facies/speech/ssml.h"

#include <algorithm>
#include <cctype>

#include "facies/core/error.h"
#include "facies/core/limits.h"

namespace facies {
namespace {

constexpr int kMaxDepth = 16;

struct ElementRule {
  const char* name;
  std::vector<std::string> attributes;
};

// What each element may carry. espeak-ng reads xml:base and <audio src> as file names; they
// are not here.
const std::vector<ElementRule>& Rules() {
  static const std::vector<ElementRule> rules = {
      {"speak", {"version", "xml:lang", "xmlns", "xmlns:xsi", "xsi:schemaLocation"}},
      {"voice", {"name", "gender", "age", "variant", "xml:lang", "languages"}},
      {"prosody", {"rate", "pitch", "volume", "range"}},
      {"say-as", {"interpret-as", "format", "detail"}},
      {"emphasis", {"level"}},
      {"break", {"time", "strength"}},
      {"s", {"xml:lang"}},
      {"p", {"xml:lang"}},
      {"sub", {"alias"}},
      {"mark", {"name"}},
  };
  return rules;
}

bool IsNameChar(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == ':' || c == '-' || c == '_' ||
         c == '.';
}

class Checker {
 public:
  Checker(std::string_view text, std::string_view source) : text_(text), source_(source) {}

  void Run() {
    std::vector<std::string> open;
    while (i_ < text_.size()) {
      const char c = text_[i_];
      if (c == '&') {
        Entity();
      } else if (c == '<') {
        Tag(&open);
      } else {
        ++i_;
      }
    }
    if (!open.empty()) Fail(text_.size(), "<" + open.back() + "> is not closed");
  }

 private:
  [[noreturn]] void Fail(size_t at, const std::string& what) const {
    throw Error(std::string(source_) + ": SSML at character " + std::to_string(at + 1) + ": " +
                what);
  }

  void Entity() {
    const size_t start = i_;
    const size_t end = text_.find(';', i_);
    if (end == std::string_view::npos || end - i_ > 10) Fail(start, "'&' starts no entity");
    const std::string_view name = text_.substr(i_ + 1, end - i_ - 1);
    bool ok = name == "lt" || name == "gt" || name == "amp" || name == "quot" || name == "apos";
    if (!ok && name.size() >= 2 && name[0] == '#') {
      const bool hex = name[1] == 'x' || name[1] == 'X';
      const std::string_view digits = name.substr(hex ? 2 : 1);
      ok = !digits.empty() && std::all_of(digits.begin(), digits.end(), [&](char d) {
        return hex ? std::isxdigit(static_cast<unsigned char>(d))
                   : std::isdigit(static_cast<unsigned char>(d));
      });
    }
    if (!ok) {
      Fail(start, "entity '&" + Excerpt(name, 12) +
                      ";' is not accepted (only &lt; &gt; &amp; &quot; &apos; and &#N;)");
    }
    i_ = end + 1;
  }

  std::string Name() {
    const size_t start = i_;
    while (i_ < text_.size() && IsNameChar(text_[i_])) ++i_;
    return std::string(text_.substr(start, i_ - start));
  }

  void SkipSpace() {
    while (i_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[i_]))) ++i_;
  }

  void Tag(std::vector<std::string>* open) {
    const size_t start = i_++;
    if (i_ >= text_.size()) Fail(start, "'<' at the end of the text");
    if (text_[i_] == '?') {
      // Only the XML declaration, and only first.
      const size_t end = text_.find("?>", i_);
      const bool first = text_.substr(0, start).find_first_not_of(" \t\r\n") == std::string::npos;
      if (!first || !text_.substr(i_).starts_with("?xml ") || end == std::string_view::npos)
        Fail(start, "processing instructions are not accepted (only <?xml ...?> first)");
      i_ = end + 2;
      return;
    }
    if (text_[i_] == '!') Fail(start, "comments, DOCTYPE and CDATA are not accepted in SSML");
    const bool closing = text_[i_] == '/';
    if (closing) ++i_;
    const std::string name = Name();
    if (name.empty()) Fail(start, "'<' starts no element (write &lt; for a literal '<')");
    const auto rule = std::find_if(Rules().begin(), Rules().end(),
                                   [&](const ElementRule& r) { return name == r.name; });
    if (rule == Rules().end()) {
      std::string allowed;
      for (const ElementRule& r : Rules())
        allowed += std::string(allowed.empty() ? "" : ", ") + r.name;
      Fail(start, "element <" + Excerpt(name, 20) + "> is not accepted" +
                      (name == "audio" ? " (it reads a file)" : "") + "; facies passes " + allowed);
    }
    if (closing) {
      SkipSpace();
      if (i_ >= text_.size() || text_[i_] != '>')
        Fail(start, "</" + name + " is not closed by '>'");
      ++i_;
      if (open->empty() || open->back() != name)
        Fail(start,
             "</" + name + "> closes " + (open->empty() ? "nothing" : "<" + open->back() + ">"));
      open->pop_back();
      return;
    }
    for (;;) {
      SkipSpace();
      if (i_ >= text_.size()) Fail(start, "<" + name + " is not closed by '>'");
      if (text_[i_] == '>') {
        ++i_;
        if (static_cast<int>(open->size()) >= kMaxDepth)
          Fail(start, "elements are nested more than " + std::to_string(kMaxDepth) + " deep");
        open->push_back(name);
        return;
      }
      if (text_.substr(i_).starts_with("/>")) {
        i_ += 2;
        return;
      }
      const size_t at = i_;
      const std::string attribute = Name();
      if (attribute.empty()) Fail(at, "expected an attribute or '>' in <" + name + ">");
      if (std::find(rule->attributes.begin(), rule->attributes.end(), attribute) ==
          rule->attributes.end()) {
        Fail(at, "attribute '" + Excerpt(attribute, 20) + "' is not accepted on <" + name + ">");
      }
      SkipSpace();
      if (i_ >= text_.size() || text_[i_] != '=') Fail(at, "expected '=' after " + attribute);
      ++i_;
      SkipSpace();
      if (i_ >= text_.size() || (text_[i_] != '"' && text_[i_] != '\''))
        Fail(at, "expected a quoted value for " + attribute);
      const char quote = text_[i_++];
      const size_t end = text_.find(quote, i_);
      if (end == std::string_view::npos) Fail(at, "the value of " + attribute + " is not closed");
      const std::string_view value = text_.substr(i_, end - i_);
      if (value.find('<') != std::string_view::npos) Fail(at, "'<' in the value of " + attribute);
      // A voice is looked up by name among espeak-ng's voices; a path could name any file.
      if (name == "voice" && value.find_first_of("/\\") != std::string_view::npos)
        Fail(at, "a voice " + attribute + " may not hold '/' or '\\'");
      i_ = end + 1;
    }
  }

  std::string_view text_;
  std::string_view source_;
  size_t i_ = 0;
};

}  // namespace

const std::vector<std::string>& AllowedSsmlElements() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const ElementRule& rule : Rules()) out.emplace_back(rule.name);
    return out;
  }();
  return names;
}

void CheckSsml(std::string_view text, std::string_view source) { Checker(text, source).Run(); }

}  // namespace facies
