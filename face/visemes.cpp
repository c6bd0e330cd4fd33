// Phones to Oculus visemes (vocabularies.md §4.1: the suggested ARPAbet assignment, diphthongs
// split in two, /hh/ as a weak copy of the following vowel) and text timing by relative phone
// durations (TalkingHead lipsync-en, realization.md §1d: a comma counts 3 units).
#include "face/visemes.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "face/letter_to_sound.h"

namespace anima::face {

namespace {

using V = Viseme;

struct PhoneRow {
  std::string_view name;
  V first;
  V second;  // == first unless a diphthong
};

constexpr PhoneRow kPhones[] = {
    {"aa", V::aa, V::aa}, {"ae", V::aa, V::aa}, {"ah", V::aa, V::aa}, {"ao", V::oh, V::oh},
    {"aw", V::aa, V::ou}, {"ax", V::E, V::E},   {"axr", V::RR, V::RR}, {"ay", V::aa, V::ih},
    {"b", V::PP, V::PP},  {"ch", V::CH, V::CH}, {"d", V::DD, V::DD},   {"dh", V::TH, V::TH},
    {"dx", V::DD, V::DD}, {"eh", V::E, V::E},   {"el", V::nn, V::nn},  {"em", V::PP, V::PP},
    {"en", V::nn, V::nn}, {"er", V::RR, V::RR}, {"ey", V::E, V::ih},   {"f", V::FF, V::FF},
    {"g", V::kk, V::kk},  {"ih", V::ih, V::ih}, {"ix", V::ih, V::ih},  {"iy", V::ih, V::ih},
    {"jh", V::CH, V::CH}, {"k", V::kk, V::kk},  {"l", V::nn, V::nn},   {"m", V::PP, V::PP},
    {"n", V::nn, V::nn},  {"ng", V::kk, V::kk}, {"ow", V::oh, V::ou},  {"oy", V::oh, V::ih},
    {"p", V::PP, V::PP},  {"r", V::RR, V::RR},  {"s", V::SS, V::SS},   {"sh", V::CH, V::CH},
    {"t", V::DD, V::DD},  {"th", V::TH, V::TH}, {"uh", V::ou, V::ou},  {"uw", V::ou, V::ou},
    {"v", V::FF, V::FF},  {"w", V::ou, V::ou},  {"y", V::ih, V::ih},   {"z", V::SS, V::SS},
    {"zh", V::CH, V::CH}, {"pau", V::sil, V::sil}, {"sil", V::sil, V::sil}, {"h#", V::sil, V::sil},
    {"brth", V::sil, V::sil},
};

// Relative durations per viseme (TalkingHead; FF, TH, CH and sil are not in its table: 1.0).
constexpr std::array<float, kVisemeCount> kUnits = {1.0f, 1.08f, 1.0f, 1.0f, 1.05f, 1.21f, 1.0f, 1.23f,
                                                    0.88f, 0.88f, 0.95f, 0.90f, 0.92f, 0.96f, 0.95f};
constexpr float kHhUnits = 0.6f;
constexpr float kHhWeight = 0.5f;
constexpr float kPunctuationUnits = 3.0f;
// A diphthong's halves: 60 % of a vowel unit each, 1.2 units in all.
constexpr float kDiphthongHalf = 0.6f;

char lower(char c) { return c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c; }

const PhoneRow* findPhone(std::string_view phone) {
  while (!phone.empty() && phone.back() >= '0' && phone.back() <= '9') phone.remove_suffix(1);
  if (phone.empty() || phone.size() > 4) return nullptr;
  char buf[4];
  for (std::size_t i = 0; i < phone.size(); ++i) buf[i] = lower(phone[i]);
  const std::string_view key(buf, phone.size());
  for (const PhoneRow& r : kPhones)
    if (r.name == key) return &r;
  return nullptr;
}

bool isHh(std::string_view phone) { return phone.size() == 2 && lower(phone[0]) == 'h' && lower(phone[1]) == 'h'; }

// One timed segment before scaling: viseme, strength, length in duration units.
struct Segment {
  V viseme;
  float weight01;
  float units;
};

// The segments of one word's phones; hh takes the next segment's viseme.
void segmentsOf(std::span<const std::string_view> phones, std::vector<Segment>& out) {
  for (std::size_t i = 0; i < phones.size(); ++i) {
    if (isHh(phones[i])) {
      V next = V::sil;
      for (std::size_t j = i + 1; j < phones.size(); ++j) {
        if (isHh(phones[j])) continue;
        if (const PhoneRow* r = findPhone(phones[j])) next = r->first;
        break;
      }
      out.push_back({next, next == V::sil ? 1.0f : kHhWeight, kHhUnits});
      continue;
    }
    const PhoneRow* r = findPhone(phones[i]);
    if (!r) {
      out.push_back({V::sil, 1.0f, 1.0f});
    } else if (r->first != r->second) {
      out.push_back({r->first, 1.0f, kUnits[index(r->first)] * kDiphthongHalf});
      out.push_back({r->second, 1.0f, kUnits[index(r->second)] * kDiphthongHalf});
    } else {
      out.push_back({r->first, 1.0f, kUnits[index(r->first)]});
    }
  }
}

void emit(std::span<const Segment> segs, double start_s, double end_s, std::vector<VisemeKey>& out) {
  float total = 0.0f;
  for (const Segment& s : segs) total += s.units;
  if (segs.empty() || total <= 0.0f || !(end_s > start_s)) {
    out.push_back({start_s, std::max(start_s, end_s), V::sil, 1.0f});
    return;
  }
  const double scale = (end_s - start_s) / total;
  double t = start_s;
  float acc = 0.0f;
  for (std::size_t i = 0; i < segs.size(); ++i) {
    acc += segs[i].units;
    const double next = i + 1 == segs.size() ? end_s : start_s + acc * scale;
    out.push_back({t, next, segs[i].viseme, segs[i].weight01});
    t = next;
  }
}

bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v'; }
bool isPausePunctuation(char c) { return c == ',' || c == ';' || c == ':' || c == '.' || c == '!' || c == '?'; }

}  // namespace

std::optional<Viseme> visemeOfPhone(std::string_view phone) {
  if (isHh(phone)) return std::nullopt;
  if (const PhoneRow* r = findPhone(phone)) return r->first;
  return std::nullopt;
}

void visemesFromText(std::string_view text, std::span<const double> word_starts_s, double end_s,
                     std::vector<VisemeKey>& out) {
  std::vector<std::string_view> words;
  for (std::size_t i = 0; i < text.size();) {
    while (i < text.size() && isSpace(text[i])) ++i;
    const std::size_t b = i;
    while (i < text.size() && !isSpace(text[i])) ++i;
    if (i > b) words.push_back(text.substr(b, i - b));
  }
  const std::size_t n = words.size();
  if (n == 0) return;
  const std::size_t known = std::min(n, word_starts_s.size());
  const std::size_t first_spread = known ? known - 1 : 0;
  const double base = known ? word_starts_s[known - 1] : 0.0;
  const double stop = std::max(end_s, base);
  std::vector<double> starts(n);
  double prev = known ? word_starts_s[0] : 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    double s = i < first_spread ? word_starts_s[i]
                                : base + (stop - base) * static_cast<double>(i - first_spread) /
                                             static_cast<double>(n - first_spread);
    s = std::max(s, prev);
    starts[i] = prev = s;
  }

  std::vector<std::string_view> phones;
  std::vector<Segment> segs;
  for (std::size_t i = 0; i < n; ++i) {
    phones.clear();
    segs.clear();
    wordToPhones(words[i], phones);
    segmentsOf(phones, segs);
    if (isPausePunctuation(words[i].back())) segs.push_back({V::sil, 1.0f, kPunctuationUnits});
    const double w_end = i + 1 < n ? starts[i + 1] : std::max(stop, starts[i]);
    emit(segs, starts[i], w_end, out);
  }
}

void visemesFromPhones(std::span<const TimedPhone> phones, std::vector<VisemeKey>& out) {
  for (std::size_t i = 0; i < phones.size(); ++i) {
    const TimedPhone& p = phones[i];
    const double end = std::max(p.end_s, p.start_s);
    if (isHh(p.phone)) {
      V next = V::sil;
      for (std::size_t j = i + 1; j < phones.size(); ++j) {
        if (isHh(phones[j].phone)) continue;
        if (const PhoneRow* r = findPhone(phones[j].phone)) next = r->first;
        break;
      }
      out.push_back({p.start_s, end, next, next == V::sil ? 1.0f : kHhWeight});
      continue;
    }
    const PhoneRow* r = findPhone(p.phone);
    if (r && r->first != r->second) {
      const double mid = 0.5 * (p.start_s + end);
      out.push_back({p.start_s, mid, r->first, 1.0f});
      out.push_back({mid, end, r->second, 1.0f});
    } else {
      out.push_back({p.start_s, end, r ? r->first : V::sil, 1.0f});
    }
  }
}

bool validVisemeKeys(std::span<const VisemeKey> keys) {
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const VisemeKey& k = keys[i];
    if (!std::isfinite(k.start_s) || !std::isfinite(k.end_s) || k.start_s > k.end_s) return false;
    if (!(k.weight01 >= 0.0f && k.weight01 <= 1.0f)) return false;
    if (i > 0 && (keys[i - 1].start_s > k.start_s || keys[i - 1].end_s > k.end_s)) return false;
  }
  return true;
}

}  // namespace anima::face
