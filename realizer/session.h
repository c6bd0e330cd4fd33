#pragma once
// A realizer session: documents submitted at times on the realizer clock are read, planned and
// composed; the session answers with the plan and the BML feedback it implies. This is the
// library API that the CLI (`schedule`, `perform`) and embedding applications use.

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "markup/diagnostics.h"
#include "markup/reader.h"
#include "realizer/feedback.h"
#include "scheduler/composer.h"
#include "scheduler/scene.h"
#include "scheduler/speech_timing.h"

namespace anima::realizer {

inline constexpr std::string_view kDefaultCharacterId = "anima";

struct SessionOptions {
  scheduler::Scene scene = scheduler::defaultScene();
  std::vector<markup::ExternalEvent> events;
  std::shared_ptr<const scheduler::SpeechTiming> speech;  // null: the deterministic text model
};

class Session {
 public:
  explicit Session(SessionOptions options = {});

  // Reads one document and plans its blocks as submitted at submitted_s. Submissions must come
  // in non-decreasing time order. Problems become diagnostics; nothing throws.
  void submit(std::string_view bytes, const std::string& file, const std::string& base_dir, double submitted_s);

  // A document that could not be read: an error (and a PARSING_FAILURE warning for clients).
  void submitUnreadable(const std::string& file, double submitted_s);

  struct Issue {
    int sequence = 0;          // the submission it came from
    double time_s = 0.0;       // when a BML client hears of it
    markup::Diagnostic diagnostic;
  };
  const std::vector<Issue>& issues() const { return issues_; }
  bool hasErrors() const;
  const std::vector<scheduler::BlockPlan>& plans() const { return composer_.plans(); }

  // Every feedback line the plan implies, in delivery order (virtual clock).
  std::vector<FeedbackEvent> feedback() const;

 private:
  SessionOptions options_;
  std::shared_ptr<const scheduler::SpeechTiming> speech_;
  scheduler::Composer composer_;
  std::vector<Issue> issues_;
  int submissions_ = 0;
  std::vector<int> block_submission_;  // per plan: the submission index
};

}  // namespace anima::realizer
