// Checking SSML before espeak-ng reads it. espeak-ng acts on some elements by reading files
// or running commands (<audio src> converts its file with `sox` through the shell), so user
// SSML is parsed here first and only an allow-list of elements that shape speech passes.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace facies {

// The SSML elements facies passes to espeak-ng: speak, voice, prosody, say-as, emphasis,
// break, s, p, sub and mark (W3C SSML 1.1 as espeak-ng implements it).
const std::vector<std::string>& AllowedSsmlElements();

// Throws facies::Error saying where (the character offset) and what is refused unless `text`
// is well-formed SSML that uses only AllowedSsmlElements(), without processing instructions,
// DOCTYPE, CDATA, xml:base or entities other than XML's five and numeric references, nested at
// most 16 deep. `source` names the text in the message ("--ssml", "dialogue.tsv:3").
void CheckSsml(std::string_view text, std::string_view source);

}  // namespace facies
