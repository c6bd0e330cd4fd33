// The libflite side of FliteVoice: voices registered once, tokens synthesized into waves and
// segment times. Flite's own text front end (flite_ts_to_speech) splits text into tokens and
// tokens into utterances; here the tokens come from the IR's words, one Token item each, so
// that every word has its own item (and its own local_duration_stretch), and the whole speech
// (or a run of equal pitch) is one utterance. Word starts follow Token -> Word -> SylStructure
// -> first segment; a word starts where the segment before its first one ends.
#include <flite/flite.h>
extern "C" {
#include <flite/cst_cg.h>  // no extern "C" of its own
}

#include <cmath>
#include <cstdlib>
#include <limits>
#include <string_view>

#include "speech/detail/flite.h"
#include "speech/flite_voice.h"

extern "C" {
cst_voice* register_cmu_us_kal(const char* voxdir);
cst_voice* register_cmu_us_kal16(const char* voxdir);
cst_voice* register_cmu_us_awb(const char* voxdir);
cst_voice* register_cmu_us_rms(const char* voxdir);
cst_voice* register_cmu_us_slt(const char* voxdir);
}

namespace anima::speech::detail {
namespace {

using Register = cst_voice* (*)(const char*);
struct VoiceEntry {
  Register reg;
  bool clustergen;  // F0 from the clustergen model: shifted with f0_shift, not int_f0_target_mean
};
// In the order of fliteVoiceNames().
constexpr VoiceEntry kVoices[] = {
    {register_cmu_us_kal16, false}, {register_cmu_us_kal, false}, {register_cmu_us_awb, true},
    {register_cmu_us_rms, true},    {register_cmu_us_slt, true},
};

constexpr unsigned kNoiseSeed = 1;

cst_voice* voiceAt(int index) {
  static bool initialised = false;
  static cst_voice* voices[std::size(kVoices)] = {};
  if (!initialised) {
    flite_init();
    initialised = true;
  }
  auto i = static_cast<size_t>(index);
  if (!voices[i]) voices[i] = kVoices[i].reg(nullptr);
  return voices[i];
}

bool isIn(char c, const char* set) {
  for (const char* p = set; *p; ++p)
    if (*p == c) return true;
  return false;
}

double startOfWord(cst_item* word) {
  cst_item* in_syl = item_as(word, "SylStructure");
  cst_item* syl = in_syl ? item_daughter(in_syl) : nullptr;
  cst_item* seg = syl ? item_daughter(syl) : nullptr;
  cst_item* segment = seg ? item_as(seg, "Segment") : nullptr;
  if (!segment) return std::numeric_limits<double>::quiet_NaN();
  cst_item* prev = item_prev(segment);
  return prev ? item_feat_float(prev, "end") : 0.0;
}

}  // namespace

std::mutex& fliteMutex() {
  static std::mutex m;
  return m;
}

double baseF0Hz(int voice) {
  cst_voice* v = voiceAt(voice);
  if (kVoices[static_cast<size_t>(voice)].clustergen) {
    if (const cst_val* db = feat_val(v->features, "cg_db")) return val_cg_db(db)->f0_mean;
    return 0.0;
  }
  return get_param_float(v->features, "int_f0_target_mean", 100.0f);
}

FliteToken splitToken(int voice, std::string_view word) {
  cst_voice* v = voiceAt(voice);
  const char* pre = get_param_string(v->features, "text_prepunctuation", "\"'`({[");
  const char* post = get_param_string(v->features, "text_postpunctuation", "\"'`.,:;!?(){}[]");
  size_t b = 0, e = word.size();
  while (b < e && isIn(word[b], pre)) ++b;
  while (e > b && isIn(word[e - 1], post)) --e;
  FliteToken t;
  t.prepunctuation = std::string(word.substr(0, b));
  t.name = std::string(word.substr(b, e - b));
  t.punctuation = std::string(word.substr(e));
  return t;
}

bool synthesizeTokens(int voice, const std::vector<FliteToken>& tokens, double pitch_scale, FliteUtterance& out) {
  out = FliteUtterance{};
  cst_voice* v = voiceAt(voice);
  cst_utterance* u = new_utterance();
  cst_relation* rel = utt_relation_create(u, "Token");
  std::vector<cst_item*> items;
  items.reserve(tokens.size());
  for (const FliteToken& t : tokens) {
    cst_item* item = relation_append(rel, nullptr);
    item_set_string(item, "name", t.name.c_str());
    item_set_string(item, "whitespace", " ");
    item_set_string(item, "prepunctuation", t.prepunctuation.c_str());
    item_set_string(item, "punc", t.punctuation.c_str());
    if (t.duration_stretch != 1.0f) item_set_float(item, "local_duration_stretch", t.duration_stretch);
    items.push_back(item);
  }
  utt_init(u, v);
  // Clustergen voices draw their noise excitation from libc's rand(): a fixed seed per utterance
  // makes the samples a function of the input alone (the process's rand() sequence is reset).
  std::srand(kNoiseSeed);
  if (pitch_scale != 1.0 && std::isfinite(pitch_scale) && pitch_scale > 0.0) {
    if (kVoices[static_cast<size_t>(voice)].clustergen) {
      feat_set_float(u->features, "f0_shift", static_cast<float>(pitch_scale));
    } else {
      const float mean = get_param_float(v->features, "int_f0_target_mean", 100.0f);
      feat_set_float(u->features, "int_f0_target_mean", static_cast<float>(mean * pitch_scale));
    }
  }
  if (!utt_synth_tokens(u)) {
    delete_utterance(u);
    return false;
  }
  const cst_wave* w = utt_wave(u);
  if (!w || w->num_samples <= 0 || w->sample_rate <= 0) {
    delete_utterance(u);
    return false;
  }
  out.sample_rate_hz = w->sample_rate;
  const int channels = w->num_channels > 0 ? w->num_channels : 1;
  out.samples.resize(static_cast<size_t>(w->num_samples));
  for (size_t i = 0; i < out.samples.size(); ++i)
    out.samples[i] = static_cast<float>(w->samples[i * static_cast<size_t>(channels)]) / 32768.0f;
  for (cst_item* s = relation_head(utt_relation(u, "Segment")); s; s = item_next(s)) {
    out.phone_names.emplace_back(item_name(s));
    out.phone_ends_s.push_back(item_feat_float(s, "end"));
  }
  out.token_starts_s.reserve(items.size());
  for (cst_item* t : items) {
    cst_item* word = item_daughter(t);
    out.token_starts_s.push_back(word ? startOfWord(word) : std::numeric_limits<double>::quiet_NaN());
  }
  delete_utterance(u);
  return true;
}

}  // namespace anima::speech::detail
