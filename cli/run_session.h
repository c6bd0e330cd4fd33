#pragma once
// The session every markup subcommand runs: read each file, submit it, report the diagnostics.

#include <memory>
#include <optional>

#include "cli/options.h"
#include "realizer/session.h"
#include "speech/flite_speech_timing.h"
#include "speech/prerecorded_timing.h"

namespace anima::cli {

// Submits every file in time order (stable: command-line order for equal times). nullopt when
// the scene cannot be loaded (already reported on stderr).
// `lexemes` maps generators' lexemes before scheduling (null: over the built-in gesture lexicon).
// With --tts flite (the default) speech is timed by Flite, each character with its own voice
// (--voice, else distinct voices in order of appearance); *out_tts, when given, receives that
// voice so the realizer can play and lip-sync what it said (null with --tts text).
// A speech whose ref= names an existing WAV is timed (and, by realize, played) from that file;
// *out_recorded, when given, receives that timing.
std::optional<realizer::Session> runSession(const RunOptions& options,
                                            std::shared_ptr<const realizer::LexemeResolver> lexemes = nullptr,
                                            std::shared_ptr<const speech::SynthesizedSpeechTiming>* out_tts = nullptr,
                                            std::shared_ptr<const speech::PrerecordedSpeechTiming>* out_recorded = nullptr);

// Every issue of the run on stderr, one `FILE:LINE:COL: severity: message [CODE]` a line.
void printDiagnostics(const realizer::SessionResult& result);

}  // namespace anima::cli
