// NRL letter-to-sound rules (Elovitz, Johnson, McHugh & Shore 1976, NRL Report 7948), in ARPAbet,
// after the public-domain transcriptions of that report (rsynth's english.c). A rule is
// left[match]right = phones; the rules for a letter are tried in order and the first whose match
// and both contexts fit is applied. Context symbols:
//   ' '  a word boundary          '#'  one or more vowels     ':'  zero or more consonants
//   '^'  one consonant            '.'  a voiced consonant     '+'  a front vowel (E I Y)
//   '*'  one or more consonants   '&'  a sibilant (S C G Z X J CH SH)
//   '@'  a consonant that makes a following U long (T S R D L Z N J TH CH SH)
//   '%'  a suffix (ER E ES ED ING ELY)
// Before the rules, a lexicon of frequent words that the rules mispronounce.
#include "face/letter_to_sound.h"

#include <array>
#include <span>
#include <string>

namespace anima::face {

namespace {

struct Rule {
  std::string_view left, match, right, phones;
};

// clang-format off
constexpr Rule kA[] = {
    {"", "A", " ", "ax"}, {" ", "ARE", " ", "aa r"}, {" ", "AR", "O", "ax r"}, {"", "AR", "#", "eh r"},
    {"^", "AS", "#", "ey s"}, {"", "A", "WA", "ax"}, {"", "AW", "", "ao"}, {" :", "ANY", "", "eh n iy"},
    {"", "A", "^+#", "ey"}, {"#:", "ALLY", "", "ax l iy"}, {" ", "AL", "#", "ax l"}, {"", "AGAIN", "", "ax g eh n"},
    {"#:", "AG", "E", "ih jh"}, {"", "A", "^+:#", "ae"}, {" :", "A", "^+ ", "ey"}, {"", "A", "^%", "ey"},
    {" ", "ARR", "", "ax r"}, {"", "ARR", "", "ae r"}, {" :", "AR", " ", "aa r"}, {"", "AR", " ", "er"},
    {"", "AR", "", "aa r"}, {"", "AIR", "", "eh r"}, {"", "AI", "", "ey"}, {"", "AY", "", "ey"},
    {"", "AU", "", "ao"}, {"#:", "AL", " ", "ax l"}, {"#:", "ALS", " ", "ax l z"}, {"", "ALK", "", "ao k"},
    {"", "AL", "^", "ao l"}, {" :", "ABLE", "", "ey b ax l"}, {"", "ABLE", "", "ax b ax l"},
    {"", "ANG", "+", "ey n jh"}, {"", "A", "", "ae"},
};
constexpr Rule kB[] = {
    {" ", "BE", "^#", "b ih"}, {"", "BEING", "", "b iy ih ng"}, {" ", "BOTH", " ", "b ow th"},
    {" ", "BUS", "#", "b ih z"}, {"", "BUIL", "", "b ih l"}, {"", "BB", "", "b"}, {"", "B", "", "b"},
};
constexpr Rule kC[] = {
    {" ", "CH", "^", "k"}, {"^E", "CH", "", "k"}, {"", "CH", "", "ch"}, {" S", "CI", "#", "s ay"},
    {"", "CI", "A", "sh"}, {"", "CI", "O", "sh"}, {"", "CI", "EN", "sh"}, {"", "C", "+", "s"},
    {"", "CK", "", "k"}, {"", "COM", "%", "k ah m"}, {"", "CC", "+", "k s"}, {"", "CC", "", "k"}, {"", "C", "", "k"},
};
constexpr Rule kD[] = {
    {"#:", "DED", " ", "d ih d"}, {".E", "D", " ", "d"}, {"#:^E", "D", " ", "t"}, {" ", "DE", "^#", "d ih"},
    {" ", "DO", " ", "d uw"}, {" ", "DOES", "", "d ah z"}, {" ", "DOING", "", "d uw ih ng"},
    {" ", "DOW", "", "d aw"}, {"", "DU", "A", "jh uw"}, {"", "DD", "", "d"}, {"", "D", "", "d"},
};
constexpr Rule kE[] = {
    {"#:", "E", " ", ""}, {"'^:", "E", " ", ""}, {" :", "E", " ", "iy"}, {"#", "ED", " ", "d"},
    {"#:", "E", "D ", ""}, {"", "EV", "ER", "eh v"}, {"", "E", "^%", "iy"}, {"", "ERI", "#", "iy r iy"},
    {"", "ERI", "", "eh r ih"}, {"#:", "ER", "#", "er"}, {"", "ER", "#", "eh r"}, {"", "ER", "", "er"},
    {" ", "EVEN", "", "iy v eh n"}, {"#:", "E", "W", ""}, {"@", "EW", "", "uw"}, {"", "EW", "", "y uw"},
    {"", "E", "O", "iy"}, {"#:&", "ES", " ", "ih z"}, {"#:", "E", "S ", ""}, {"#:", "ELY", " ", "l iy"},
    {"#:", "EMENT", "", "m eh n t"}, {"", "EFUL", "", "f uh l"}, {"", "EE", "", "iy"}, {"", "EARN", "", "er n"},
    {" ", "EAR", "^", "er"}, {"", "EAD", "", "eh d"}, {"#:", "EA", " ", "iy ax"}, {"", "EA", "SU", "eh"},
    {"", "EA", "", "iy"}, {"", "EIGH", "", "ey"}, {"", "EI", "", "iy"}, {" ", "EYE", "", "ay"},
    {"", "EY", "", "iy"}, {"", "EU", "", "y uw"}, {"", "E", "", "eh"},
};
constexpr Rule kF[] = {{"", "FUL", "", "f uh l"}, {"", "FF", "", "f"}, {"", "F", "", "f"}};
constexpr Rule kG[] = {
    {"", "GIV", "", "g ih v"}, {" ", "G", "I^", "g"}, {"", "GE", "T", "g eh"}, {"SU", "GGES", "", "g jh eh s"},
    {"", "GG", "", "g"}, {" B#", "G", "", "g"}, {"", "G", "+", "jh"}, {"", "GREAT", "", "g r ey t"},
    {"#", "GH", "", ""}, {"", "G", "", "g"},
};
constexpr Rule kH[] = {
    {" ", "HAV", "", "hh ae v"}, {" ", "HERE", "", "hh iy r"}, {" ", "HOUR", "", "aw er"},
    {"", "HOW", "", "hh aw"}, {"", "H", "#", "hh"}, {"", "H", "", ""},
};
constexpr Rule kI[] = {
    {" ", "IN", "", "ih n"}, {" ", "I", " ", "ay"}, {"", "IN", "D", "ay n"}, {"", "IER", "", "iy er"},
    {"#:R", "IED", "", "iy d"}, {"", "IED", " ", "ay d"}, {"", "IEN", "", "iy eh n"}, {"", "IE", "T", "ay eh"},
    {" :", "I", "%", "ay"}, {"", "I", "%", "iy"}, {"", "IE", "", "iy"}, {"", "I", "^+:#", "ih"},
    {"", "IR", "#", "ay r"}, {"", "IZ", "%", "ay z"}, {"", "IS", "%", "ay z"}, {"", "I", "D%", "ay"},
    {"+^", "I", "^+", "ih"}, {"", "I", "T%", "ay"}, {"#:^", "I", "^+", "ih"}, {"", "I", "^+", "ay"},
    {"", "IR", "", "er"}, {"", "IGH", "", "ay"}, {"", "ILD", "", "ay l d"}, {"", "IGN", " ", "ay n"},
    {"", "IGN", "^", "ay n"}, {"", "IGN", "%", "ay n"}, {"", "IQUE", "", "iy k"}, {"", "I", "", "ih"},
};
constexpr Rule kJ[] = {{"", "J", "", "jh"}};
constexpr Rule kK[] = {{" ", "K", "N", ""}, {"", "K", "", "k"}};
constexpr Rule kL[] = {
    {"", "LO", "C#", "l ow"}, {"L", "L", "", ""}, {"#:^", "L", "%", "ax l"}, {"", "LEAD", "", "l iy d"},
    {"", "L", "", "l"},
};
constexpr Rule kM[] = {{"", "MOV", "", "m uw v"}, {"", "MM", "", "m"}, {"", "M", "", "m"}};
constexpr Rule kN[] = {
    {"E", "NG", "+", "n jh"}, {"", "NG", "R", "ng g"}, {"", "NG", "#", "ng g"}, {"", "NGL", "%", "ng g ax l"},
    {"", "NG", "", "ng"}, {"", "NK", "", "ng k"}, {" ", "NOW", " ", "n aw"}, {"", "NN", "", "n"}, {"", "N", "", "n"},
};
constexpr Rule kO[] = {
    {"", "OF", " ", "ax v"}, {"", "OROUGH", "", "er ow"}, {"#:", "OR", " ", "er"}, {"#:", "ORS", " ", "er z"},
    {"", "OR", "", "ao r"}, {" ", "ONE", "", "w ah n"}, {"", "OW", "", "ow"}, {" ", "OVER", "", "ow v er"},
    {"", "OV", "", "ah v"}, {"", "O", "^%", "ow"}, {"", "O", "^EN", "ow"}, {"", "O", "^I#", "ow"},
    {"", "OL", "D", "ow l"}, {"", "OUGHT", "", "ao t"}, {"", "OUGH", "", "ah f"}, {" ", "OU", "", "aw"},
    {"H", "OU", "S#", "aw"}, {"", "OUS", "", "ax s"}, {"", "OUR", "", "ao r"}, {"", "OULD", "", "uh d"},
    {"^", "OU", "^L", "ah"}, {"", "OUP", "", "uw p"}, {"", "OU", "", "aw"}, {"", "OY", "", "oy"},
    {"", "OING", "", "ow ih ng"}, {"", "OI", "", "oy"}, {"", "OOR", "", "ao r"}, {"", "OOK", "", "uh k"},
    {"", "OOD", "", "uh d"}, {"", "OO", "", "uw"}, {"", "O", "E", "ow"}, {"", "O", " ", "ow"},
    {"", "OA", "", "ow"}, {" ", "ONLY", "", "ow n l iy"}, {" ", "ONCE", "", "w ah n s"},
    {"", "ON'T", "", "ow n t"}, {"C", "O", "N", "aa"}, {"", "O", "NG", "ao"}, {" :^", "O", "N", "ah"},
    {"I", "ON", "", "ax n"}, {"#:", "ON", " ", "ax n"}, {"#^", "ON", "", "ax n"}, {"", "O", "ST ", "ow"},
    {"", "OFF", "", "ao f"}, {"", "OF", "^", "ao f"}, {"", "OTHER", "", "ah dh er"}, {"", "OSS", " ", "ao s"}, {"#:^", "OM", "", "ah m"},
    {"", "O", "", "aa"},
};
constexpr Rule kP[] = {
    {"", "PH", "", "f"}, {"", "PEOP", "", "p iy p"}, {"", "POW", "", "p aw"}, {"", "PUT", " ", "p uh t"},
    {"", "PP", "", "p"}, {"", "P", "", "p"},
};
constexpr Rule kQ[] = {{"", "QUAR", "", "k w ao r"}, {"", "QU", "", "k w"}, {"", "Q", "", "k"}};
constexpr Rule kR[] = {{" ", "RE", "^#", "r iy"}, {"", "R", "", "r"}};
constexpr Rule kS[] = {
    {"", "SH", "", "sh"}, {"#", "SION", "", "zh ax n"}, {"", "SOME", "", "s ah m"}, {"#", "SUR", "#", "zh er"},
    {"", "SUR", "#", "sh er"}, {"#", "SU", "#", "zh uw"}, {"#", "SSU", "#", "sh uw"}, {"#", "SED", " ", "z d"},
    {"#", "S", "#", "z"}, {"", "SAID", "", "s eh d"}, {"^", "SION", "", "sh ax n"}, {"", "S", "S", ""},
    {".", "S", " ", "z"}, {"#:.E", "S", " ", "z"}, {"#:^##", "S", " ", "z"}, {"#:^#", "S", " ", "s"},
    {"U", "S", " ", "s"}, {" :#", "S", " ", "z"}, {" ", "SCH", "", "s k"}, {"", "S", "C+", ""},
    {"#", "SM", "", "z m"}, {"#", "SN", "'", "z ax n"}, {"", "S", "", "s"},
};
constexpr Rule kT[] = {
    {" ", "THE", " ", "dh ax"}, {"", "TO", " ", "t uw"}, {"", "THAT", " ", "dh ae t"}, {" ", "THIS", " ", "dh ih s"},
    {" ", "THEY", "", "dh ey"}, {" ", "THERE", "", "dh eh r"}, {"", "THER", "", "dh er"},
    {"", "THEIR", "", "dh eh r"}, {" ", "THAN", " ", "dh ae n"}, {" ", "THEM", " ", "dh eh m"},
    {"", "THESE", " ", "dh iy z"}, {" ", "THEN", "", "dh eh n"}, {"", "THROUGH", "", "th r uw"},
    {"", "THOSE", "", "dh ow z"}, {"", "THOUGH", " ", "dh ow"}, {" ", "THUS", "", "dh ah s"},
    {"", "TH", "", "th"}, {"#:", "TED", " ", "t ih d"}, {"S", "TI", "#N", "ch"}, {"", "TI", "O", "sh"},
    {"", "TI", "A", "sh"}, {"", "TIEN", "", "sh ax n"}, {"", "TUR", "#", "ch er"}, {"", "TU", "A", "ch uw"},
    {" ", "TWO", "", "t uw"}, {"", "TT", "", "t"}, {"", "T", "", "t"},
};
constexpr Rule kU[] = {
    {" ", "UN", "I", "y uw n"}, {" ", "UN", "", "ah n"}, {" ", "UPON", "", "ax p ao n"}, {"@", "UR", "#", "uh r"},
    {"", "UR", "#", "y uh r"}, {"", "UR", "*", "er"}, {"", "U", "^ ", "ah"}, {"", "U", "^^", "ah"},
    {"", "UY", "", "ay"}, {" G", "U", "#", ""}, {"G", "U", "%", ""}, {"G", "U", "#", "w"},
    {"#N", "U", "", "y uw"}, {"@", "U", "", "uw"}, {"", "U", "", "y uw"},
};
constexpr Rule kV[] = {{"", "VIEW", "", "v y uw"}, {"", "V", "", "v"}};
constexpr Rule kW[] = {
    {" ", "WERE", "", "w er"}, {"", "WA", "S", "w aa"}, {"", "WA", "T", "w aa"}, {"", "WHERE", "", "w eh r"},
    {"", "WHAT", "", "w aa t"}, {"", "WHOL", "", "hh ow l"}, {"", "WHO", "", "hh uw"}, {"", "WH", "", "w"},
    {"", "WAR", "", "w ao r"}, {"", "WOR", "^", "w er"}, {"", "WR", "", "r"}, {"", "W", "", "w"},
};
constexpr Rule kX[] = {{"", "X", "", "k s"}};
constexpr Rule kY[] = {
    {"", "YOUNG", "", "y ah ng"}, {" ", "YOU", "", "y uw"}, {" ", "YES", "", "y eh s"}, {" ", "Y", "", "y"},
    {"#:^", "Y", " ", "iy"}, {"#:^", "Y", "I", "iy"}, {" :", "Y", " ", "ay"}, {" :", "Y", "#", "ay"},
    {" :", "Y", "^+:#", "ih"}, {" :", "Y", "^#", "ay"}, {"", "Y", "", "ih"},
};
constexpr Rule kZ[] = {{"", "ZZ", "", "z"}, {"", "Z", "", "z"}};
constexpr Rule kApostrophe[] = {{"", "'S", " ", "z"}, {"", "'", "", ""}};

constexpr std::array<std::span<const Rule>, 26> kRules = {
    kA, kB, kC, kD, kE, kF, kG, kH, kI, kJ, kK, kL, kM, kN, kO, kP, kQ, kR, kS, kT, kU, kV, kW, kX, kY, kZ};

struct LexEntry {
  std::string_view word, phones;
};

// Frequent words the rules get wrong, or too short for the rules' contexts. Sorted (a test checks).
constexpr LexEntry kLexicon[] = {
    {"A", "ax"}, {"ABOUT", "ax b aw t"}, {"AFTER", "ae f t er"}, {"AGAIN", "ax g eh n"}, {"ALL", "ao l"},
    {"ALSO", "ao l s ow"}, {"ALWAYS", "ao l w ey z"}, {"AM", "ae m"}, {"AN", "ae n"}, {"AND", "ae n d"},
    {"ANY", "eh n iy"}, {"ARE", "aa r"}, {"AS", "ae z"}, {"AT", "ae t"}, {"BE", "b iy"},
    {"BECAUSE", "b ih k ao z"}, {"BEEN", "b ih n"}, {"BOTH", "b ow th"}, {"BUT", "b ah t"}, {"BY", "b ay"},
    {"CAN", "k ae n"}, {"COME", "k ah m"}, {"COULD", "k uh d"}, {"DAY", "d ey"}, {"DID", "d ih d"},
    {"DO", "d uw"}, {"DOES", "d ah z"}, {"DONE", "d ah n"}, {"DOWN", "d aw n"}, {"EACH", "iy ch"},
    {"EIGHT", "ey t"}, {"EVEN", "iy v ax n"}, {"EVERY", "eh v r iy"}, {"EYE", "ay"}, {"FIND", "f ay n d"},
    {"FIRST", "f er s t"}, {"FIVE", "f ay v"}, {"FOR", "f ao r"}, {"FOUR", "f ao r"}, {"FRIEND", "f r eh n d"},
    {"FROM", "f r ah m"}, {"GET", "g eh t"}, {"GIVE", "g ih v"}, {"GO", "g ow"}, {"GONE", "g ao n"},
    {"GOOD", "g uh d"}, {"GREAT", "g r ey t"}, {"HAD", "hh ae d"}, {"HAS", "hh ae z"}, {"HAVE", "hh ae v"},
    {"HE", "hh iy"}, {"HELLO", "hh ax l ow"}, {"HER", "hh er"}, {"HERE", "hh iy r"}, {"HIM", "hh ih m"},
    {"HIS", "hh ih z"}, {"HOW", "hh aw"}, {"I", "ay"}, {"I'M", "ay m"}, {"IF", "ih f"}, {"IN", "ih n"},
    {"INTO", "ih n t uw"}, {"IS", "ih z"}, {"IT", "ih t"}, {"IT'S", "ih t s"}, {"ITS", "ih t s"},
    {"JUST", "jh ah s t"}, {"KNOW", "n ow"}, {"LIKE", "l ay k"}, {"LIVE", "l ih v"}, {"LONG", "l ao ng"},
    {"LOOK", "l uh k"}, {"LOVE", "l ah v"}, {"MADE", "m ey d"}, {"MAKE", "m ey k"}, {"MANY", "m eh n iy"},
    {"MAY", "m ey"}, {"ME", "m iy"}, {"MORE", "m ao r"}, {"MOST", "m ow s t"}, {"MOVE", "m uw v"},
    {"MY", "m ay"}, {"NINE", "n ay n"}, {"NO", "n ow"}, {"NOT", "n aa t"}, {"NOW", "n aw"},
    {"NUMBER", "n ah m b er"}, {"OF", "ah v"}, {"OFF", "ao f"}, {"OK", "ow k ey"}, {"OKAY", "ow k ey"},
    {"ON", "aa n"}, {"ONCE", "w ah n s"}, {"ONE", "w ah n"}, {"ONLY", "ow n l iy"}, {"OR", "ao r"},
    {"OTHER", "ah dh er"}, {"OUR", "aw er"}, {"OUT", "aw t"}, {"OVER", "ow v er"}, {"PEOPLE", "p iy p ax l"},
    {"PLEASE", "p l iy z"}, {"PUT", "p uh t"}, {"SAID", "s eh d"}, {"SAY", "s ey"}, {"SAYS", "s eh z"},
    {"SEE", "s iy"}, {"SEVEN", "s eh v ax n"}, {"SHE", "sh iy"}, {"SHOULD", "sh uh d"}, {"SIX", "s ih k s"},
    {"SO", "s ow"}, {"SOME", "s ah m"}, {"SURE", "sh uh r"}, {"TAKE", "t ey k"}, {"THAN", "dh ae n"},
    {"THANK", "th ae ng k"}, {"THANKS", "th ae ng k s"}, {"THAT", "dh ae t"}, {"THE", "dh ax"},
    {"THEIR", "dh eh r"}, {"THEM", "dh eh m"}, {"THEN", "dh eh n"}, {"THERE", "dh eh r"}, {"THESE", "dh iy z"},
    {"THEY", "dh ey"}, {"THINK", "th ih ng k"}, {"THIS", "dh ih s"}, {"THOUGH", "dh ow"},
    {"THOUGHT", "th ao t"}, {"THREE", "th r iy"}, {"THROUGH", "th r uw"}, {"TIME", "t ay m"}, {"TO", "t uw"},
    {"TODAY", "t ax d ey"}, {"TWO", "t uw"}, {"UP", "ah p"}, {"US", "ah s"}, {"USE", "y uw z"},
    {"VERY", "v eh r iy"}, {"WANT", "w aa n t"}, {"WAS", "w aa z"}, {"WATER", "w ao t er"}, {"WAY", "w ey"},
    {"WE", "w iy"}, {"WERE", "w er"}, {"WHAT", "w ah t"}, {"WHEN", "w eh n"}, {"WHERE", "w eh r"},
    {"WHICH", "w ih ch"}, {"WHO", "hh uw"}, {"WHY", "w ay"}, {"WILL", "w ih l"}, {"WITH", "w ih dh"},
    {"WORD", "w er d"}, {"WORLD", "w er l d"}, {"WOULD", "w uh d"}, {"WRITE", "r ay t"}, {"YES", "y eh s"},
    {"YOU", "y uw"}, {"YOUR", "y ao r"}, {"ZERO", "z iy r ow"},
};
// clang-format on

constexpr bool lexiconSorted() {
  for (std::size_t i = 1; i < std::size(kLexicon); ++i)
    if (!(kLexicon[i - 1].word < kLexicon[i].word)) return false;
  return true;
}
static_assert(lexiconSorted(), "kLexicon must be sorted and free of duplicates");

constexpr std::string_view kDigits[] = {"ZERO", "ONE", "TWO", "THREE", "FOUR", "FIVE", "SIX", "SEVEN", "EIGHT", "NINE"};

bool isLetter(char c) { return c >= 'A' && c <= 'Z'; }
bool isVowel(char c) { return c == 'A' || c == 'E' || c == 'I' || c == 'O' || c == 'U'; }
bool isConsonant(char c) { return isLetter(c) && !isVowel(c); }
bool isVoiced(char c) {
  return c == 'B' || c == 'D' || c == 'V' || c == 'G' || c == 'J' || c == 'L' || c == 'M' || c == 'N' ||
         c == 'R' || c == 'W' || c == 'Z';
}
bool isFront(char c) { return c == 'E' || c == 'I' || c == 'Y'; }

// The padded word: text[0] and text[n-1] are spaces; at() reads spaces beyond both ends.
struct Padded {
  std::string_view text;
  char at(long i) const {
    return i >= 0 && i < static_cast<long>(text.size()) ? text[static_cast<std::size_t>(i)] : ' ';
  }
};

bool matchLeft(const Padded& w, std::string_view pattern, long p) {
  for (long k = static_cast<long>(pattern.size()) - 1; k >= 0; --k) {
    const char sym = pattern[static_cast<std::size_t>(k)];
    const char c = w.at(p);
    switch (sym) {
      case '#':
        if (!isVowel(c)) return false;
        while (isVowel(w.at(p))) --p;
        break;
      case ':':
        while (isConsonant(w.at(p))) --p;
        break;
      case '^':
        if (!isConsonant(c)) return false;
        --p;
        break;
      case '.':
        if (!isVoiced(c)) return false;
        --p;
        break;
      case '+':
        if (!isFront(c)) return false;
        --p;
        break;
      case '*':
        if (!isConsonant(c)) return false;
        while (isConsonant(w.at(p))) --p;
        break;
      case '&':
        if (c == 'S' || c == 'C' || c == 'G' || c == 'Z' || c == 'X' || c == 'J') --p;
        else if (c == 'H' && (w.at(p - 1) == 'C' || w.at(p - 1) == 'S')) p -= 2;
        else return false;
        break;
      case '@':
        if (c == 'T' || c == 'S' || c == 'R' || c == 'D' || c == 'L' || c == 'Z' || c == 'N' || c == 'J') --p;
        else if (c == 'H' && (w.at(p - 1) == 'T' || w.at(p - 1) == 'C' || w.at(p - 1) == 'S')) p -= 2;
        else return false;
        break;
      case ' ':
        if (isLetter(c)) return false;
        --p;
        break;
      default:
        if (c != sym) return false;
        --p;
    }
  }
  return true;
}

bool matchRight(const Padded& w, std::string_view pattern, long p) {
  for (const char sym : pattern) {
    const char c = w.at(p);
    switch (sym) {
      case '#':
        if (!isVowel(c)) return false;
        while (isVowel(w.at(p))) ++p;
        break;
      case ':':
        while (isConsonant(w.at(p))) ++p;
        break;
      case '^':
        if (!isConsonant(c)) return false;
        ++p;
        break;
      case '.':
        if (!isVoiced(c)) return false;
        ++p;
        break;
      case '+':
        if (!isFront(c)) return false;
        ++p;
        break;
      case '*':
        if (!isConsonant(c)) return false;
        while (isConsonant(w.at(p))) ++p;
        break;
      case '%':
        if (c == 'E') {
          ++p;
          const char d = w.at(p);
          if (d == 'R' || d == 'S' || d == 'D') ++p;
          else if (d == 'L' && w.at(p + 1) == 'Y') p += 2;
        } else if (c == 'I' && w.at(p + 1) == 'N' && w.at(p + 2) == 'G') {
          p += 3;
        } else {
          return false;
        }
        break;
      case ' ':
        if (isLetter(c)) return false;
        ++p;
        break;
      default:
        if (c != sym) return false;
        ++p;
    }
  }
  return true;
}

void appendPhones(std::string_view phones, std::vector<std::string_view>& out) {
  while (!phones.empty()) {
    const std::size_t space = phones.find(' ');
    out.push_back(phones.substr(0, space));
    if (space == std::string_view::npos) break;
    phones.remove_prefix(space + 1);
  }
}

const LexEntry* findLexicon(std::string_view upper_word) {
  std::size_t lo = 0, hi = std::size(kLexicon);
  while (lo < hi) {
    const std::size_t mid = (lo + hi) / 2;
    if (kLexicon[mid].word < upper_word) lo = mid + 1;
    else hi = mid;
  }
  return lo < std::size(kLexicon) && kLexicon[lo].word == upper_word ? &kLexicon[lo] : nullptr;
}

// One run of letters and apostrophes, upper case, no digits.
void lettersToPhones(std::string_view upper_word, std::vector<std::string_view>& out) {
  if (const LexEntry* e = findLexicon(upper_word)) {
    appendPhones(e->phones, out);
    return;
  }
  std::string padded;
  padded.reserve(upper_word.size() + 2);
  padded += ' ';
  padded += upper_word;
  padded += ' ';
  const Padded w{padded};
  long pos = 1;
  const long last = static_cast<long>(padded.size()) - 1;
  while (pos < last) {
    const char c = padded[static_cast<std::size_t>(pos)];
    std::span<const Rule> rules = isLetter(c) ? kRules[static_cast<std::size_t>(c - 'A')]
                                              : std::span<const Rule>(kApostrophe);
    bool matched = false;
    for (const Rule& r : rules) {
      if (std::string_view(padded).substr(static_cast<std::size_t>(pos), r.match.size()) != r.match) continue;
      if (!matchLeft(w, r.left, pos - 1)) continue;
      if (!matchRight(w, r.right, pos + static_cast<long>(r.match.size()))) continue;
      appendPhones(r.phones, out);
      pos += static_cast<long>(r.match.size());
      matched = true;
      break;
    }
    if (!matched) ++pos;
  }
}

}  // namespace

void wordToPhones(std::string_view word, std::vector<std::string_view>& out) {
  std::string run;
  auto flush = [&] {
    if (!run.empty()) lettersToPhones(run, out);
    run.clear();
  };
  for (const char ch : word) {
    if (ch >= 'a' && ch <= 'z') run += static_cast<char>(ch - 'a' + 'A');
    else if ((ch >= 'A' && ch <= 'Z') || (ch == '\'' && !run.empty())) run += ch;
    else if (ch >= '0' && ch <= '9') {
      flush();
      lettersToPhones(kDigits[ch - '0'], out);
    } else {
      flush();
    }
  }
  flush();
}

std::size_t lexiconSize() { return std::size(kLexicon); }

}  // namespace anima::face
