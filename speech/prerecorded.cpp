// Prerecorded speech and its timing files. Rhubarb Lip Sync (D. Wolf) writes mouth shapes A-H
// and X (its README documents their meaning and the TSV/JSON formats); Amazon Polly's speech marks
// are JSON lines with a time in milliseconds. Both map onto the Oculus visemes face/ animates.
#include "speech/prerecorded.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <sstream>

#include <nlohmann/json.hpp>

#include "audio/wav.h"

namespace anima::speech {
namespace {

using face::Viseme;

std::optional<std::string> readText(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) return std::nullopt;
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// (start, viseme) pairs sorted by start into keys ending at the next start / duration_s.
void toKeys(std::vector<std::pair<double, Viseme>> cues, double duration_s, std::vector<face::VisemeKey>& out) {
  std::stable_sort(cues.begin(), cues.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  for (size_t i = 0; i < cues.size(); ++i) {
    const double start = std::clamp(cues[i].first, 0.0, std::max(0.0, duration_s));
    const double end = i + 1 < cues.size() ? std::clamp(cues[i + 1].first, start, std::max(start, duration_s))
                                           : std::max(start, duration_s);
    out.push_back({start, end, cues[i].second, 1.0f});
  }
}

std::string trim(std::string_view s) {
  size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  return std::string(s.substr(b, e - b));
}

std::optional<double> number(const std::string& s) {
  if (s.empty()) return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size() || !std::isfinite(v) || v < 0.0) return std::nullopt;
  return v;
}

}  // namespace

std::string_view timingSourceName(TimingSource source) {
  switch (source) {
    case TimingSource::RhubarbTsv: return "rhubarb-tsv";
    case TimingSource::RhubarbJson: return "rhubarb-json";
    case TimingSource::PollyMarks: return "polly";
    case TimingSource::FliteStretched: return "flite-stretched";
  }
  return "";
}

std::optional<Viseme> visemeOfRhubarbShape(std::string_view shape) {
  if (shape.size() != 1) return std::nullopt;
  switch (shape[0]) {
    case 'A': return Viseme::PP;  // closed lips: P B M
    case 'B': return Viseme::kk;  // slightly open, clenched teeth: most consonants
    case 'C': return Viseme::E;   // open: EH AE, some vowels
    case 'D': return Viseme::aa;  // wide open: AA
    case 'E': return Viseme::oh;  // slightly rounded: AO ER
    case 'F': return Viseme::ou;  // puckered: UW OW W
    case 'G': return Viseme::FF;  // upper teeth on lower lip: F V
    case 'H': return Viseme::nn;  // tongue raised: long L
    case 'X': return Viseme::sil; // idle
    default: return std::nullopt;
  }
}

std::optional<Viseme> visemeOfPollyViseme(std::string_view v) {
  static const std::pair<std::string_view, Viseme> kTable[] = {
      {"p", Viseme::PP}, {"t", Viseme::DD}, {"S", Viseme::CH}, {"T", Viseme::TH}, {"f", Viseme::FF},
      {"k", Viseme::kk}, {"i", Viseme::ih}, {"r", Viseme::RR}, {"s", Viseme::SS}, {"u", Viseme::ou},
      {"@", Viseme::aa}, {"a", Viseme::aa}, {"e", Viseme::E},  {"E", Viseme::E},  {"o", Viseme::oh},
      {"O", Viseme::oh}, {"sil", Viseme::sil}};
  for (const auto& [name, viseme] : kTable)
    if (name == v) return viseme;
  return std::nullopt;
}

bool parseRhubarbTsv(std::string_view text, double duration_s, std::vector<face::VisemeKey>& out,
                     std::vector<std::string>& notes) {
  std::vector<std::pair<double, Viseme>> cues;
  size_t line_no = 0, pos = 0;
  while (pos <= text.size()) {
    const size_t nl = text.find('\n', pos);
    const std::string_view line = text.substr(pos, nl == std::string_view::npos ? std::string_view::npos : nl - pos);
    pos = nl == std::string_view::npos ? text.size() + 1 : nl + 1;
    ++line_no;
    const std::string t = trim(line);
    if (t.empty()) continue;
    const size_t tab = t.find_first_of("\t ");
    const std::optional<double> time = tab == std::string::npos ? std::nullopt : number(t.substr(0, tab));
    const std::optional<Viseme> v = tab == std::string::npos ? std::nullopt : visemeOfRhubarbShape(trim(t.substr(tab)));
    if (!time || !v) {
      notes.push_back("line " + std::to_string(line_no) + ": not \"seconds<TAB>shape\" with a shape A-H or X; skipped");
      continue;
    }
    cues.emplace_back(*time, *v);
  }
  if (cues.empty()) return false;
  toKeys(std::move(cues), duration_s, out);
  return true;
}

bool parseRhubarbJson(std::string_view text, double duration_s, std::vector<face::VisemeKey>& out,
                      std::vector<std::string>& notes) {
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object() || !j.contains("mouthCues") || !j["mouthCues"].is_array()) return false;
  std::vector<std::pair<double, Viseme>> cues;
  size_t i = 0;
  for (const auto& cue : j["mouthCues"]) {
    ++i;
    const bool ok = cue.is_object() && cue.contains("start") && cue["start"].is_number() && cue.contains("value") &&
                    cue["value"].is_string();
    const std::optional<Viseme> v = ok ? visemeOfRhubarbShape(cue["value"].get<std::string>()) : std::nullopt;
    const double start = ok ? cue["start"].get<double>() : -1.0;
    if (!v || !std::isfinite(start) || start < 0.0) {
      notes.push_back("mouth cue " + std::to_string(i) + ": no start or no shape A-H/X; skipped");
      continue;
    }
    cues.emplace_back(start, *v);
  }
  if (cues.empty()) return false;
  toKeys(std::move(cues), duration_s, out);
  return true;
}

bool parsePollyMarks(std::string_view text, double duration_s, PollyMarks& out, std::vector<std::string>& notes) {
  std::vector<std::pair<double, Viseme>> cues;
  size_t line_no = 0, pos = 0, read = 0;
  while (pos <= text.size()) {
    const size_t nl = text.find('\n', pos);
    const std::string_view line = text.substr(pos, nl == std::string_view::npos ? std::string_view::npos : nl - pos);
    pos = nl == std::string_view::npos ? text.size() + 1 : nl + 1;
    ++line_no;
    if (trim(line).empty()) continue;
    const nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
    const bool ok = !j.is_discarded() && j.is_object() && j.contains("time") && j["time"].is_number() &&
                    j.contains("type") && j["type"].is_string();
    const double ms = ok ? j["time"].get<double>() : -1.0;
    if (!ok || !std::isfinite(ms) || ms < 0.0) {
      notes.push_back("line " + std::to_string(line_no) + ": not a speech mark with \"time\" and \"type\"; skipped");
      continue;
    }
    ++read;
    const std::string type = j["type"].get<std::string>();
    const std::string value = j.contains("value") && j["value"].is_string() ? j["value"].get<std::string>() : "";
    const double t = ms / 1000.0;
    if (type == "viseme") {
      if (const std::optional<Viseme> v = visemeOfPollyViseme(value)) cues.emplace_back(t, *v);
      else notes.push_back("line " + std::to_string(line_no) + ": unknown Polly viseme \"" + value + "\"; skipped");
    } else if (type == "word") {
      out.word_s.push_back(t);
    } else if (type == "ssml") {
      out.ssml_marks.emplace_back(value, t);
    }
  }
  if (read == 0) return false;
  toKeys(std::move(cues), duration_s, out.visemes);
  return true;
}

std::optional<std::filesystem::path> findTimingFile(const std::filesystem::path& wav) {
  const std::filesystem::path stem = wav.parent_path() / wav.stem();
  for (const char* ext : {".marks", ".polly.json", ".json", ".tsv", ".txt"}) {
    std::filesystem::path p = stem;
    p += ext;
    std::error_code ec;
    if (std::filesystem::is_regular_file(p, ec)) return p;
  }
  return std::nullopt;
}

PrerecordedResult loadPrerecorded(const std::filesystem::path& wav, const markup::Behavior& speech,
                                  const FliteVoice& voice) {
  PrerecordedResult result;
  audio::WavReadResult read = audio::readWav(wav);
  if (!read.ok()) {
    result.error = read.error;
    return result;
  }
  PrerecordedSpeech s;
  const audio::AudioBuffer& file = read.audio;
  if (read.truncated) s.notes.push_back("the data chunk is shorter than its header says; the audio read is kept");
  s.file_channels = file.channels;
  s.audio.sample_rate_hz = file.sample_rate_hz;
  s.audio.samples.resize(file.frames());
  for (size_t f = 0; f < file.frames(); ++f) {
    float sum = 0.0f;
    for (int c = 0; c < file.channels; ++c) sum += file.samples[f * static_cast<size_t>(file.channels) + static_cast<size_t>(c)];
    s.audio.samples[f] = sum / static_cast<float>(file.channels);
  }
  s.audio.duration_s = file.duration_s();
  const double duration = s.audio.duration_s;

  PollyMarks polly;
  if (std::optional<std::filesystem::path> tf = findTimingFile(wav)) {
    const std::optional<std::string> text = readText(*tf);
    const std::string ext = tf->extension().string();
    bool ok = false;
    if (text) {
      const std::string head = trim(std::string_view(*text).substr(0, 4096));
      if (ext == ".tsv" || ext == ".txt") {
        ok = parseRhubarbTsv(*text, duration, s.visemes, s.notes);
        s.timing = TimingSource::RhubarbTsv;
      } else if (head.find("\"mouthCues\"") != std::string::npos) {
        ok = parseRhubarbJson(*text, duration, s.visemes, s.notes);
        s.timing = TimingSource::RhubarbJson;
      } else {
        ok = parsePollyMarks(*text, duration, polly, s.notes);
        s.visemes = polly.visemes;
        s.timing = TimingSource::PollyMarks;
      }
    }
    if (ok) {
      s.timing_file = *tf;
    } else {
      s.notes.push_back(tf->filename().string() + ": not a timing file Anima reads; Flite's timing is used");
      s.visemes.clear();
      polly = PollyMarks{};
    }
  }
  if (s.timing_file.empty()) {
    s.timing = TimingSource::FliteStretched;
    s.timing_warning = true;
  }

  // Words (and, without a timing file, phones) from Flite, stretched to the file's length.
  const size_t words = [&] {
    size_t n = 0;
    bool in = false;
    for (char c : speech.text) {
      const bool space = std::isspace(static_cast<unsigned char>(c)) != 0;
      if (!space && !in) ++n;
      in = !space;
    }
    return n;
  }();
  if (polly.word_s.size() == words && words > 0) {
    s.audio.word_starts_s = polly.word_s;
    for (double& t : s.audio.word_starts_s) t = std::clamp(t, 0.0, duration);
  } else {
    markup::Behavior plain = speech;
    plain.markers.clear();
    const SpeechAudio flite = voice.render(plain);
    const double k = flite.duration_s > 0.0 ? duration / flite.duration_s : 0.0;
    for (double t : flite.word_starts_s) s.audio.word_starts_s.push_back(std::min(duration, t * k));
    if (s.timing == TimingSource::FliteStretched) {
      for (const SpeechPhone& p : flite.phones) s.audio.phones.push_back({p.start_s * k, p.end_s * k, p.name});
      if (!s.audio.phones.empty()) s.audio.phones.back().end_s = duration;
      std::vector<face::TimedPhone> timed;
      appendTimedPhones(s.audio, 0.0, timed);
      face::visemesFromPhones(timed, s.visemes);
    }
  }
  for (size_t w = 1; w < s.audio.word_starts_s.size(); ++w)
    s.audio.word_starts_s[w] = std::max(s.audio.word_starts_s[w], s.audio.word_starts_s[w - 1]);

  for (const markup::SpeechMarker& m : speech.markers) {
    double t = m.word_index < s.audio.word_starts_s.size() ? s.audio.word_starts_s[m.word_index] : duration;
    for (const auto& [name, at] : polly.ssml_marks)
      if (name == m.id) t = at;
    if (std::isfinite(m.time_s)) t = m.time_s;
    s.audio.marker_s.push_back(t);
  }
  result.speech = std::move(s);
  return result;
}

}  // namespace anima::speech
