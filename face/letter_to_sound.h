// English text to ARPAbet phones: a small exceptions lexicon of common words, then the NRL
// letter-to-sound rules (Elovitz, Johnson, McHugh & Shore 1976, "Letter-to-sound rules for
// automatic translation of English text to phonetics", IEEE Trans. ASSP 24(6), NRL Report 7948).
// Phone names are the lower-case ARPAbet set Flite uses (aa ae ah ao aw ax axr ay b ch d dh dx eh
// el em en er ey f g hh ih iy jh k l m n ng ow oy p r s sh t th uh uw v w y z zh, pau).
#pragma once

#include <string_view>
#include <vector>

namespace anima::face {

// Appends the phones of one word to `out` (static strings; nothing to free). Letters and
// apostrophes count, anything else separates; case is ignored. Digits are read one by one
// ("42" -> four two). Words in the lexicon (the ~150 most frequent English words whose spelling
// the rules get wrong or that are too short for them: the, of, one, two, said, ...) come from it;
// the rest from the rules. An empty or letterless word adds nothing.
void wordToPhones(std::string_view word, std::vector<std::string_view>& out);

// Number of entries in the exceptions lexicon (for `anima lexicon` and tests).
std::size_t lexiconSize();

}  // namespace anima::face
