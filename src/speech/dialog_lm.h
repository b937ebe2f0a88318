// A language model made of a dialog's own words: an approximate transcript turned into an
// n-gram model (ARPA text), to be mixed with the general one so that the recogniser prefers
// the dialog's words in its order without being held to them (as Rhubarb's dialog file does).
#pragma once

#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace facies {

// The dialog's words (UTF-8), lower case, with apostrophes kept ("don't", "don’t"); sentence
// ends (. ! ? ; … and line breaks) as "</s>"; quotes, dashes and other punctuation separate
// words. Words `known` refuses (not in the dictionary) and words with digits are left out and
// listed in *unknown.
std::vector<std::string> DialogWords(std::string_view dialog,
                                     const std::function<bool(const std::string&)>& known,
                                     std::vector<std::string>* unknown = nullptr);

// A trigram model of the words in ARPA text form, with absolute discounting (Ney, Essen and
// Kneser 1994, D = 0.5) and back-off weights that keep each history's mass; sentences are
// bounded by <s> and </s>. Throws facies::Error when there is no word.
std::string DialogArpa(const std::vector<std::string>& words);

}  // namespace facies
