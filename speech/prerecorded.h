// Prerecorded speech (`<speech ref="line.wav">`): the WAV read into samples, with its timing from
// a file next to it: Rhubarb Lip Sync output (TSV "time\tshape" or its JSON "mouthCues"), or
// Amazon Polly speech marks (JSON lines: {"time":ms,"type":"word"|"viseme"|"ssml","value":...}).
// Without one, Flite's phones for the text are stretched to the file's length, and a warning is
// due (timing_warning).
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "audio/audio_buffer.h"
#include "face/visemes.h"
#include "markup/ir.h"
#include "speech/flite_voice.h"
#include "speech/speech_audio.h"

namespace anima::speech {

enum class TimingSource : unsigned char {
  RhubarbTsv,      // line.tsv or line.txt: "0.00\tX" lines
  RhubarbJson,     // line.json with "mouthCues": [{"start","end","value"}]
  PollyMarks,      // line.marks, line.polly.json or a JSON-lines line.json
  FliteStretched,  // no timing file: Flite's timing of the text, stretched to the audio's length
};
std::string_view timingSourceName(TimingSource source);  // "rhubarb-tsv", "polly", ...

struct PrerecordedSpeech {
  SpeechAudio audio;                    // mono mixdown at the file's rate; word_starts_s, marker_s,
                                        // phones (FliteStretched only) as for synthesized speech
  int file_channels = 1;
  // Timed visemes, seconds after the speech start, sorted, not overlapping: from the timing file,
  // or (FliteStretched) face::visemesFromPhones of the stretched phones.
  std::vector<face::VisemeKey> visemes;
  TimingSource timing = TimingSource::FliteStretched;
  std::filesystem::path timing_file;    // empty for FliteStretched
  bool timing_warning = false;          // no timing file was found: say so once per speech
  std::vector<std::string> notes;       // lines of the timing file that were skipped, and why
};

struct PrerecordedResult {
  std::optional<PrerecordedSpeech> speech;
  std::optional<audio::AudioError> error;  // the WAV could not be read (speech is then empty)
};

// The timing file next to wav, in this order: STEM.marks, STEM.polly.json, STEM.json,
// STEM.tsv, STEM.txt (the first that exists); nullopt when none does.
std::optional<std::filesystem::path> findTimingFile(const std::filesystem::path& wav);

// Reads wav and its timing. Marker times: an explicit SpeechMarker::time_s first, else a Polly
// "ssml" mark of the marker's id, else the start of its word. Word starts: Polly's word marks when
// they are as many as the text's words, else Flite's, stretched.
PrerecordedResult loadPrerecorded(const std::filesystem::path& wav, const markup::Behavior& speech,
                                  const FliteVoice& voice = FliteVoice());

// Parsers, exposed for tests and for timing data that does not live in a file. Each appends keys
// (end = the next key's start, the last to duration_s), returns false on text it cannot read at
// all, and explains skipped lines in notes.
bool parseRhubarbTsv(std::string_view text, double duration_s, std::vector<face::VisemeKey>& out,
                     std::vector<std::string>& notes);
bool parseRhubarbJson(std::string_view text, double duration_s, std::vector<face::VisemeKey>& out,
                      std::vector<std::string>& notes);
struct PollyMarks {
  std::vector<face::VisemeKey> visemes;
  std::vector<double> word_s;                               // "word" marks, in file order
  std::vector<std::pair<std::string, double>> ssml_marks;   // "ssml" marks: name, seconds
};
bool parsePollyMarks(std::string_view text, double duration_s, PollyMarks& out, std::vector<std::string>& notes);

// Rhubarb's mouth shapes A-H and X, and Polly's viseme names (p t S T f k i r s u @ a e E o O
// sil), as Oculus visemes; nullopt for other names.
std::optional<face::Viseme> visemeOfRhubarbShape(std::string_view shape);
std::optional<face::Viseme> visemeOfPollyViseme(std::string_view viseme);

}  // namespace anima::speech
