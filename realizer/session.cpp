#include "realizer/session.h"

#include <algorithm>
#include <cmath>

namespace anima::realizer {
namespace {
std::shared_ptr<const scheduler::SpeechTiming> speechOrDefault(const SessionOptions& o) {
  return o.speech ? o.speech : std::make_shared<scheduler::TextSpeechModel>();
}
}  // namespace

Session::Session(SessionOptions options)
    : options_(std::move(options)), speech_(speechOrDefault(options_)), composer_(*speech_, options_.scene) {}

bool Session::hasErrors() const {
  for (const auto& i : issues_)
    if (i.diagnostic.severity == markup::Severity::Error) return true;
  return false;
}

void Session::submit(std::string_view bytes, const std::string& file, const std::string& base_dir,
                     double submitted_s) {
  const int sequence = submissions_++;
  markup::ReadOptions ro;
  ro.file = file;
  ro.base_dir = base_dir;
  ro.submitted_s = submitted_s;
  ro.events = options_.events;
  ro.document_index = sequence;
  markup::Diagnostics diags;
  markup::Document doc = markup::readDocument(bytes, ro, diags);
  for (auto& block : doc.blocks) {
    block.submitted_s = submitted_s;
    auto shared = std::make_shared<const markup::Block>(std::move(block));
    const size_t before = composer_.plans().size();
    composer_.submit(shared, file, submitted_s, diags);
    if (composer_.plans().size() > before) block_submission_.push_back(sequence);
  }
  for (auto& d : diags.items()) {
    if (d.file.empty()) d.file = file;
    issues_.push_back({sequence, submitted_s, std::move(d)});
  }
}

void Session::submitUnreadable(const std::string& file, double submitted_s) {
  markup::Diagnostics diags;
  diags.report(markup::Severity::Error, markup::BmlWarning::PARSING_FAILURE, "IO_ERROR", file, {1, 1},
               "cannot read file");
  issues_.push_back({submissions_++, submitted_s, diags.items().front()});
}

std::vector<FeedbackEvent> Session::feedback() const {
  std::vector<FeedbackEvent> events;
  int order = 0;
  auto push = [&](double t, int seq, FeedbackKind kind, std::string line) {
    events.push_back({t, seq, kind, order++, std::move(line)});
  };
  const auto& plans = composer_.plans();
  for (size_t i = 0; i < plans.size(); ++i) {
    const scheduler::BlockPlan& p = plans[i];
    const markup::Block& b = *p.block;
    const int seq = block_submission_[i];
    const std::string character = b.character.empty() ? std::string(kDefaultCharacterId) : b.character;
    push(p.submitted_s, seq, FeedbackKind::Prediction,
         predictionLine(b.id, p.start_s, p.start_s + p.planned_end_s, character));
    if (!scheduler::started(p)) continue;
    push(p.start_s, seq, FeedbackKind::BlockStart, blockProgressLine(b.id + ":start", p.start_s, character));
    const bool interrupted = p.status == scheduler::BlockStatus::Interrupted;
    for (const auto& pb : p.behaviors) {
      const markup::Behavior& beh = p.ir(pb);
      const std::string& who = beh.character.empty() ? character : beh.character;
      // An interrupted behaviour that had started winds down: its remaining points are
      // reported at the interruption. One that had not started reports nothing.
      const double beh_start = p.start_s + p.syncs[pb.first_sync].time_s;
      if (interrupted && beh_start > p.end_s + 1e-9) continue;
      for (uint32_t k = 0; k < pb.sync_count; ++k) {
        const scheduler::SyncTime& s = p.syncs[pb.first_sync + k];
        double global = std::min(p.start_s + s.time_s, p.end_s);
        push(global, seq, FeedbackKind::SyncPoint,
             syncPointLine(b.id + ":" + beh.id + ":" + s.key, global - p.start_s, global, who));
      }
    }
    push(p.end_s, seq, FeedbackKind::BlockEnd, blockProgressLine(b.id + ":end", p.end_s, character));
  }
  for (const Issue& issue : issues_) {
    const markup::Diagnostic& d = issue.diagnostic;
    if (d.bml_type == markup::BmlWarning::None) continue;
    std::string id = d.feedback_id.empty() ? d.file : d.feedback_id;
    std::string character = d.character.empty() ? std::string(kDefaultCharacterId) : d.character;
    push(issue.time_s, issue.sequence, FeedbackKind::Warning,
         warningLine(id, markup::bmlWarningName(d.bml_type), d.message, character));
  }
  sortFeedback(events);
  return events;
}

}  // namespace anima::realizer
