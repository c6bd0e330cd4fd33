// ESpeakSpeechTiming: the words of a speech behaviour written as SSML for eSpeak NG (a
// <mark name="wN"/> before word N, each word's prosody as SSML 1.1 §3.2 elements), synthesized
// synchronously; the callback gathers samples, mark events (word starts) and phoneme events.
// eSpeak's phoneme names (its English phoneme table) are mapped to lower-case ARPAbet, the
// phone set of face/visemes.h (vocabularies.md §4.1).
#include "speech/espeak/espeak_speech_timing.h"

#include <espeak-ng/speak_lib.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <mutex>
#include <span>

#include "speech/detail/word_prosody.h"

namespace anima::speech {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::mutex& eSpeakMutex() {
  static std::mutex m;
  return m;
}

// The sample rate, or 0 when eSpeak cannot start. Caller holds eSpeakMutex().
int eSpeakRate() {
  static const int rate = espeak_Initialize(AUDIO_OUTPUT_SYNCHRONOUS, 0, nullptr,
                                            espeakINITIALIZE_PHONEME_EVENTS | espeakINITIALIZE_DONT_EXIT);
  return rate > 0 ? rate : 0;
}

// eSpeak English phoneme mnemonics (stress marks and length already stripped) to ARPAbet.
struct PhoneName {
  std::string_view espeak, arpabet;
};
constexpr PhoneName kPhones[] = {
    {"p", "p"},    {"b", "b"},    {"t", "t"},    {"d", "d"},    {"k", "k"},    {"g", "g"},    {"f", "f"},
    {"v", "v"},    {"T", "th"},   {"D", "dh"},   {"s", "s"},    {"z", "z"},    {"S", "sh"},   {"Z", "zh"},
    {"h", "hh"},   {"tS", "ch"},  {"dZ", "jh"},  {"m", "m"},    {"n", "n"},    {"N", "ng"},   {"l", "l"},
    {"r", "r"},    {"w", "w"},    {"j", "y"},    {"a", "ae"},   {"aa", "aa"},  {"A", "aa"},   {"0", "aa"},
    {"O", "ao"},   {"e", "eh"},   {"E", "eh"},   {"@", "ax"},   {"3", "er"},   {"I", "ih"},   {"i", "iy"},
    {"U", "uh"},   {"u", "uw"},   {"V", "ah"},   {"aI", "ay"},  {"aU", "aw"},  {"eI", "ey"},  {"OI", "oy"},
    {"oU", "ow"},  {"e@", "eh"},  {"i@", "ih"},  {"U@", "uh"},  {"a@", "aa"},  {"O@", "ao"},  {"@L", "l"},
    {"aI@", "ay"}, {"aU@", "aw"}, {"o@", "ao"},  {"A@", "aa"},  {"n-", "n"},   {"l-", "l"},   {"r-", "r"},
    {"t#", "t"},   {"x", "k"},    {"?", "pau"},
};

// "'oU" -> "ow", "_:" -> "pau"; unknown names become "pau" (no mouth shape of their own).
std::string_view arpabetOf(std::string_view name) {
  std::string key;
  for (char c : name)
    if (c != '\'' && c != ',' && c != ':' && c != '%' && c != '=' && !(c >= '0' && c <= '9' && !key.empty())) key += c;
  if (key.empty() || key[0] == '_') return "pau";
  for (const PhoneName& p : kPhones)
    if (p.espeak == key) return p.arpabet;
  // A variant of a known phone: eSpeak writes allophones with a trailing mark ("I2" -> "I", "a#").
  while (key.size() > 1 && !std::isalpha(static_cast<unsigned char>(key.back()))) key.pop_back();
  for (const PhoneName& p : kPhones)
    if (p.espeak == key) return p.arpabet;
  return "pau";
}

void appendEscaped(std::string& out, std::string_view text) {
  for (char c : text) {
    if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else if (c == '&') out += "&amp;";
    else if (c == '"') out += "&quot;";
    else out += c;
  }
}

std::string percent(double factor) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.0f%%", std::clamp(factor, 0.0, 10.0) * 100.0);
  return buffer;
}

// The SSML document eSpeak speaks: a mark before each word, its prosody around it.
std::string ssmlOf(std::span<const std::string_view> words, std::span<const detail::WordProsody> prosody) {
  std::string out = "<speak>";
  for (size_t w = 0; w <= words.size(); ++w) {
    const detail::WordProsody& p = prosody[w];
    if (p.break_before_s > 0.0) out += "<break time=\"" + std::to_string(std::lround(p.break_before_s * 1000.0)) + "ms\"/>";
    if (w == words.size()) break;
    out += "<mark name=\"w" + std::to_string(w) + "\"/>";
    const double rate = p.rate / p.stretch;
    const bool shaped = rate != 1.0 || p.pitch != 1.0 || p.gain != 1.0;
    if (shaped) out += "<prosody rate=\"" + percent(rate) + "\" pitch=\"" + percent(p.pitch) + "\" volume=\"" + percent(p.gain) + "\">";
    appendEscaped(out, words[w]);
    if (shaped) out += "</prosody>";
    out += ' ';
  }
  out += "</speak>";
  return out;
}

struct Capture {
  int rate = 0;
  SpeechAudio* out = nullptr;
  std::vector<std::pair<double, std::string>> phone_starts;  // seconds, ARPAbet
};

int onSynth(short* wav, int count, espeak_EVENT* events) {
  auto* capture = events ? static_cast<Capture*>(events->user_data) : nullptr;
  if (!capture) return 0;
  if (wav && count > 0)
    for (int i = 0; i < count; ++i) capture->out->samples.push_back(static_cast<float>(wav[i]) / 32768.0f);
  for (espeak_EVENT* e = events; e->type != espeakEVENT_LIST_TERMINATED; ++e) {
    const double t = e->audio_position / 1000.0;
    if (e->type == espeakEVENT_MARK && e->id.name && e->id.name[0] == 'w') {
      const long w = std::strtol(e->id.name + 1, nullptr, 10);
      if (w >= 0 && static_cast<size_t>(w) < capture->out->word_starts_s.size())
        capture->out->word_starts_s[static_cast<size_t>(w)] = t;
    } else if (e->type == espeakEVENT_PHONEME) {
      char name[9] = {};
      std::copy(e->id.string, e->id.string + 8, name);
      capture->phone_starts.emplace_back(t, std::string(arpabetOf(name)));
    }
  }
  return 0;
}

}  // namespace

bool eSpeakHasVoice(std::string_view name) {
  if (name.empty()) return false;
  std::lock_guard<std::mutex> lock(eSpeakMutex());
  return eSpeakRate() > 0 && espeak_SetVoiceByName(std::string(name).c_str()) == EE_OK;
}

void renderESpeak(std::string_view voice, const markup::Behavior& speech, SpeechAudio& out) {
  out = SpeechAudio{};
  const std::vector<std::string_view> words = detail::splitWords(speech.text);
  out.word_starts_s.assign(words.size(), kNaN);
  {
    std::lock_guard<std::mutex> lock(eSpeakMutex());
    out.sample_rate_hz = eSpeakRate();
    if (out.sample_rate_hz > 0 && !words.empty() && espeak_SetVoiceByName(std::string(voice).c_str()) == EE_OK) {
      // eSpeak's own pitch is 0..100, not hertz: pitch in hertz changes nothing here.
      const std::vector<detail::WordProsody> prosody = detail::wordProsody(words.size(), speech.prosody, 0.0);
      const std::string ssml = ssmlOf(words, prosody);
      Capture capture{out.sample_rate_hz, &out, {}};
      espeak_SetSynthCallback(onSynth);
      espeak_Synth(ssml.c_str(), ssml.size() + 1, 0, POS_CHARACTER, 0, espeakCHARS_UTF8 | espeakSSML, nullptr, &capture);
      espeak_Synchronize();
      for (size_t i = 0; i < capture.phone_starts.size(); ++i) {
        const double end = i + 1 < capture.phone_starts.size() ? capture.phone_starts[i + 1].first : kNaN;
        out.phones.push_back({capture.phone_starts[i].first, end, capture.phone_starts[i].second});
      }
    }
    if (out.sample_rate_hz == 0) out.sample_rate_hz = 22050;
  }
  // Trim the silence before the first and after the last speech sound (as Flite's pauses are).
  size_t b = 0, e = out.samples.size();
  constexpr float kSilence = 1.0f / 1024.0f;
  while (b < e && std::abs(out.samples[b]) < kSilence) ++b;
  while (e > b && std::abs(out.samples[e - 1]) < kSilence) --e;
  const double t0 = static_cast<double>(b) / out.sample_rate_hz;
  out.samples.assign(out.samples.begin() + static_cast<std::ptrdiff_t>(b), out.samples.begin() + static_cast<std::ptrdiff_t>(e));
  out.duration_s = static_cast<double>(out.samples.size()) / out.sample_rate_hz;
  auto rebase = [&](double t) { return std::clamp(t - t0, 0.0, out.duration_s); };
  double next = out.duration_s;
  for (size_t w = words.size(); w-- > 0;) {
    out.word_starts_s[w] = std::isfinite(out.word_starts_s[w]) ? std::min(rebase(out.word_starts_s[w]), next) : next;
    next = out.word_starts_s[w];
  }
  double prev = 0.0;
  for (double& t : out.word_starts_s) prev = t = std::max(t, prev);
  // Phones contiguous from 0 to the end.
  std::vector<SpeechPhone> phones;
  double at = 0.0;
  for (SpeechPhone& p : out.phones) {
    const double end = std::isfinite(p.end_s) ? rebase(p.end_s) : out.duration_s;
    if (end <= at) continue;
    phones.push_back({at, end, std::move(p.name)});
    at = end;
  }
  if (!phones.empty()) phones.back().end_s = out.duration_s;
  else if (out.duration_s > 0.0) phones.push_back({0.0, out.duration_s, "pau"});
  out.phones = std::move(phones);
  std::vector<uint32_t> index;
  for (const markup::SpeechMarker& m : speech.markers) index.push_back(m.word_index);
  markerTimes(out.word_starts_s, out.duration_s, index, out.marker_s);
}

ESpeakSpeechTiming::ESpeakSpeechTiming(std::string default_voice) : default_voice_(std::move(default_voice)) {}

void ESpeakSpeechTiming::setVoice(std::string_view character, std::string voice) {
  voices_.insert_or_assign(std::string(character), std::move(voice));
}

std::string_view ESpeakSpeechTiming::voiceFor(const markup::Behavior& speech) const {
  if (auto it = voices_.find(speech.character); it != voices_.end()) return it->second;
  return default_voice_;
}

std::string ESpeakSpeechTiming::voiceKey(const markup::Behavior& speech) const {
  return "espeak:" + std::string(voiceFor(speech));
}

void ESpeakSpeechTiming::render(const markup::Behavior& speech, SpeechAudio& out) const {
  renderESpeak(voiceFor(speech), speech, out);
}

}  // namespace anima::speech
