// The deterministic speech timing model used until a TTS engine is plugged in: syllables (vowel
// groups) at a fixed rate, pauses at punctuation, and SML/SSML-style rate prosody (a rate of r
// makes its words last 1/r as long, as SSML 1.1 §3.2.4 `prosody rate` describes a relative rate).
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "scheduler/speech_timing.h"

namespace anima::scheduler {
namespace {

// Character classes as the "C" locale has them, from one table lookup per character (this
// runs for every character of every speech).
enum CharClass : uint8_t { kSpace = 1, kDigit = 2, kLetter = 4, kVowel = 8 };
constexpr std::array<uint8_t, 256> kClasses = [] {
  std::array<uint8_t, 256> t{};
  for (unsigned char c : {' ', '\t', '\n', '\v', '\f', '\r'}) t[c] = kSpace;
  for (int c = '0'; c <= '9'; ++c) t[static_cast<size_t>(c)] = kDigit;
  for (int c = 'a'; c <= 'z'; ++c) t[static_cast<size_t>(c)] = t[static_cast<size_t>(c - 32)] = kLetter;
  for (unsigned char c : {'a', 'e', 'i', 'o', 'u', 'y'}) t[c] = t[c - 32] = kLetter | kVowel;
  return t;
}();
// The pause after a word, by its last character.
enum Pause : uint8_t { kNoPause = 0, kComma = 1, kSentence = 2 };
constexpr std::array<uint8_t, 256> kPauses = [] {
  std::array<uint8_t, 256> t{};
  for (unsigned char c : {',', ';', ':'}) t[c] = kComma;
  for (unsigned char c : {'.', '!', '?'}) t[c] = kSentence;
  return t;
}();
// Only for the letters kept by SyllableCounter (0 = none yet).
bool isVowel(char c) { return (kClasses[static_cast<unsigned char>(c)] & kVowel) != 0; }

// A word's syllables from its counts and last three letters (lower case, most recent first).
int syllableCount(int letters, int digits, int groups, char last, char second, char third) {
  if (letters == 0) return digits > 0 ? std::max(1, (digits * 3 + 1) / 2) : 0;
  // Silent final e ("come", "abode"), but not "-le" after a consonant ("humble").
  if (letters > 2 && last == 'e' && !isVowel(second) && !(second == 'l' && !isVowel(third))) --groups;
  return std::max(1, groups) + (digits * 3 + 1) / 2;
}

// Syllables of one word fed a character at a time: letters only, lower-cased on the fly, no
// allocation. wordStarts() feeds it while it splits the text, so a speech is read once.
class SyllableCounter {
 public:
  void feed(unsigned char u) { feed(u, kClasses[u]); }
  void feed(unsigned char u, uint8_t cls) {
    if (cls & kDigit) {
      ++digits_;
      return;
    }
    if (!(cls & kLetter)) return;
    char c = static_cast<char>(u | 0x20);
    bool v = (cls & kVowel) != 0;
    if (v && !in_vowel_) ++groups_;
    in_vowel_ = v;
    third_ = second_;
    second_ = last_;
    last_ = c;
    ++letters_;
  }
  int count() const { return syllableCount(letters_, digits_, groups_, last_, second_, third_); }

 private:
  char last_ = 0, second_ = 0, third_ = 0;  // the last three letters, most recent first
  int letters_ = 0, digits_ = 0, groups_ = 0;
  bool in_vowel_ = false;
};

// 64 characters of a text as one bit each per class. Past the end of the text, spaces.
struct Window {
  uint64_t space = 0, letter = 0, vowel = 0, digit = 0;
  uint64_t group = 0;  // vowels after a non-vowel: where vowel groups start
};

Window classify(const unsigned char* p, size_t avail) {
  unsigned char padded[64];
  if (avail < 64) {
    std::memset(padded, ' ', sizeof padded);
    std::memcpy(padded, p, avail);
    p = padded;
  }
  Window w;
#if defined(__SSE2__)
  const __m128i x20 = _mm_set1_epi8(0x20), a1 = _mm_set1_epi8('a' - 1), z1 = _mm_set1_epi8('z' + 1);
  const __m128i d0 = _mm_set1_epi8('0' - 1), d9 = _mm_set1_epi8('9' + 1), sp = _mm_set1_epi8(' ');
  const __m128i c8 = _mm_set1_epi8(8), c14 = _mm_set1_epi8(14);
  for (int k = 0; k < 4; ++k) {
    const __m128i c = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p + 16 * k));
    // Signed compares: bytes from 0x80 up are negative and in no class, as in kClasses; only
    // 'A'-'Z' and 'a'-'z' land in 'a'-'z' once 0x20 is set.
    const __m128i lower = _mm_or_si128(c, x20);
    const __m128i letter = _mm_and_si128(_mm_cmpgt_epi8(lower, a1), _mm_cmpgt_epi8(z1, lower));
    __m128i vowel = _mm_cmpeq_epi8(lower, _mm_set1_epi8('a'));
    for (char v : {'e', 'i', 'o', 'u', 'y'}) vowel = _mm_or_si128(vowel, _mm_cmpeq_epi8(lower, _mm_set1_epi8(v)));
    const __m128i digit = _mm_and_si128(_mm_cmpgt_epi8(c, d0), _mm_cmpgt_epi8(d9, c));
    const __m128i space =
        _mm_or_si128(_mm_cmpeq_epi8(c, sp), _mm_and_si128(_mm_cmpgt_epi8(c, c8), _mm_cmpgt_epi8(c14, c)));
    const int at = 16 * k;
    w.letter |= uint64_t{static_cast<uint16_t>(_mm_movemask_epi8(letter))} << at;
    w.vowel |= uint64_t{static_cast<uint16_t>(_mm_movemask_epi8(vowel))} << at;
    w.digit |= uint64_t{static_cast<uint16_t>(_mm_movemask_epi8(digit))} << at;
    w.space |= uint64_t{static_cast<uint16_t>(_mm_movemask_epi8(space))} << at;
  }
#else
  for (int i = 0; i < 64; ++i) {
    const uint8_t cls = kClasses[p[i]];
    w.space |= uint64_t{(cls & kSpace) != 0} << i;
    w.letter |= uint64_t{(cls & kLetter) != 0} << i;
    w.vowel |= uint64_t{(cls & kVowel) != 0} << i;
    w.digit |= uint64_t{(cls & kDigit) != 0} << i;
  }
#endif
  w.group = w.vowel & ~(w.vowel << 1);
  return w;
}

// std::popcount is a call into libgcc unless the target has POPCNT (Debian's x86-64 baseline
// does not); the bit trick inline costs less than the call.
int bitCount(uint64_t x) {
#if defined(__POPCNT__) || !defined(__x86_64__)
  return std::popcount(x);
#else
  x -= (x >> 1) & 0x5555555555555555u;
  x = (x & 0x3333333333333333u) + ((x >> 2) & 0x3333333333333333u);
  x = (x + (x >> 4)) & 0x0F0F0F0F0F0F0F0Fu;
  return static_cast<int>((x * 0x0101010101010101u) >> 56);
#endif
}

// Syllables of the word at bits [s, e) of a window over p. When its letters are one run
// (what is not a letter only before or after them: "(hello", "world,"), from the window's
// bits: vowel groups start at a vowel after a non-vowel, and no non-letter splits a group.
// Otherwise ("don't", "e.g.": non-letters leave the vowel state alone) a character at a time.
int wordSyllables(const unsigned char* p, const Window& w, int s, int e) {
  const uint64_t word = (e == 64 ? ~uint64_t{0} : (uint64_t{1} << e) - 1) & (~uint64_t{0} << s);
  const uint64_t letters = w.letter & word;
  const uint64_t digit_bits = w.digit & word;
  const int digits = digit_bits == 0 ? 0 : bitCount(digit_bits);
  if (letters == 0) return syllableCount(0, digits, 0, 0, 0, 0);
  const int first = std::countr_zero(letters), last = 63 - std::countl_zero(letters);
  const uint64_t run = letters >> first;
  if ((run & (run + 1)) != 0) {
    SyllableCounter counter;
    for (int i = s; i < e; ++i) counter.feed(p[i]);
    return counter.count();
  }
  // Bit s - 1 is a space (or before the text): no vowel shifts in at the word's start.
  // A word has a few vowel groups: a bit at a time costs less than bitCount() here.
  int groups = 0;
  for (uint64_t g = w.group & word; g != 0; g &= g - 1) ++groups;
  const int count = last - first + 1;
  auto lowerAt = [&](int i) { return static_cast<char>(p[i] | 0x20); };
  return syllableCount(count, digits, groups, lowerAt(last), count > 1 ? lowerAt(last - 1) : 0,
                       count > 2 ? lowerAt(last - 2) : 0);
}

}  // namespace

int TextSpeechModel::syllables(std::string_view word) {
  SyllableCounter counter;
  for (char c : word) counter.feed(static_cast<unsigned char>(c));
  return counter.count();
}

double TextSpeechModel::rateOf(uint32_t word, std::span<const markup::ProsodySpan> prosody) {
  double rate = 1.0;
  for (const auto& span : prosody) {
    if (span.kind != "rate" || word < span.first_word || word >= span.end_word) continue;
    if (std::isfinite(span.scale) && span.scale > 0.0) rate *= span.scale;
  }
  return rate;
}

std::vector<double> TextSpeechModel::wordStarts(std::string_view text) { return wordStarts(text, {}); }

std::vector<double> TextSpeechModel::wordStarts(std::string_view text, std::span<const markup::ProsodySpan> prosody) {
  std::vector<double> slots, starts;
  wordStarts(text, prosody, slots, starts);
  return starts;
}

void TextSpeechModel::wordStarts(std::string_view text, std::span<const markup::ProsodySpan> prosody,
                                 std::vector<double>& slots, std::vector<double>& starts) {
  auto isRate = [](const markup::ProsodySpan& span) {
    return span.kind == "rate" && std::isfinite(span.scale) && span.scale > 0.0;
  };
  const bool rated = std::any_of(prosody.begin(), prosody.end(), isRate);
  // Per word, seconds from its start to the next word's at the normal rate: summed straight
  // into starts, and kept (slots) only when rate spans will rescale them.
  slots.clear();
  starts.clear();
  double t = 0.0;
  const auto* p = reinterpret_cast<const unsigned char*>(text.data());
  const size_t n = text.size();
  auto addWord = [&](int syl, unsigned char last) {
    double slot = syl * kSyllable_s + (syl > 0 ? kWordGap_s : 0.0);
    if (const uint8_t pause = kPauses[last]; pause != 0) slot += pause == kComma ? kCommaPause_s : kSentencePause_s;
    starts.push_back(t);
    t += slot;
    if (rated) slots.push_back(slot);
  };
  // 64 characters at a time; a word that runs past a window is read a character at a time,
  // and the next window starts after it.
  for (size_t base = 0; base < n;) {
    const Window w = classify(p + base, n - base);
    uint64_t words = ~w.space;
    size_t next = base + 64;
    while (words != 0) {
      const int s = std::countr_zero(words);
      const uint64_t spaces_after = w.space & (~uint64_t{0} << s);
      if (spaces_after == 0) {  // the word goes on past the window
        size_t i = base + static_cast<size_t>(s);
        SyllableCounter counter;
        for (; i < n && !(kClasses[p[i]] & kSpace); ++i) counter.feed(p[i]);
        addWord(counter.count(), p[i - 1]);
        next = i;
        break;
      }
      const int e = std::countr_zero(spaces_after);
      addWord(wordSyllables(p + base, w, s, e), p[base + static_cast<size_t>(e) - 1]);
      words &= ~uint64_t{0} << e;
    }
    base = next;
  }
  starts.push_back(t);
  if (!rated) return;
  const size_t words = slots.size();
  // Rate spans as steps of a running sum of log scales, so that nested spans multiply and the
  // cost stays linear in words + spans however many spans there are (rateOf() per word is not).
  std::vector<double> log_rate_step;
  for (const auto& span : prosody) {
    if (!isRate(span)) continue;
    const size_t first = std::min<size_t>(span.first_word, words), end = std::min<size_t>(span.end_word, words);
    if (first >= end) continue;
    if (log_rate_step.empty()) log_rate_step.assign(words + 1, 0.0);
    log_rate_step[first] += std::log(span.scale);
    log_rate_step[end] -= std::log(span.scale);
  }
  if (log_rate_step.empty()) return;  // no rate span covers a word: the starts stand
  t = 0.0;
  double log_rate = 0.0;
  for (size_t k = 0; k < words; ++k) {
    starts[k] = t;
    log_rate += log_rate_step[k];
    t += slots[k] / std::exp(log_rate);
  }
  starts[words] = t;
}

void TextSpeechModel::time(const markup::Behavior& speech, SpeechTimes& out) const {
  // Scratch per thread: the model is shared, and timing a speech must not allocate.
  thread_local std::vector<double> slots, starts;
  wordStarts(speech.text, speech.prosody, slots, starts);
  const size_t words = starts.size() - 1;
  const double natural = starts.back();
  // Explicit marker times are absolute anchors; text after the last one keeps its own length.
  double end = natural;
  out.marker_s.clear();
  out.marker_s.reserve(speech.markers.size());
  for (const auto& m : speech.markers) {
    size_t k = std::min<size_t>(m.word_index, words);
    if (std::isfinite(m.time_s)) {
      out.marker_s.push_back(m.time_s);
      end = std::max(end, m.time_s + (natural - starts[k]));
    } else {
      out.marker_s.push_back(starts[k]);
    }
  }
  out.duration_s = end;
}

}  // namespace anima::scheduler
