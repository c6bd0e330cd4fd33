#include "realizer/schedule_json.h"

#include <cmath>
#include <nlohmann/json.hpp>

namespace anima::realizer {
namespace {

using Json = nlohmann::ordered_json;

// Times are solved exactly; print them without binary noise (microsecond resolution).
double tidy(double t) {
  double r = std::round(t * 1e6) / 1e6;
  return r == 0.0 ? 0.0 : r;
}

Json behaviorJson(const scheduler::BlockPlan& plan, const scheduler::PlannedBehavior& pb) {
  const markup::Behavior& b = plan.ir(pb);
  Json j;
  j["id"] = b.id;
  j["type"] = std::string(markup::behaviorTypeName(b.type));
  if (!b.lexeme.empty()) j["lexeme"] = b.lexeme;
  if (!b.character.empty() && b.character != plan.block->character) j["character"] = b.character;
  j["line"] = b.pos.line;
  if (b.type == markup::BehaviorType::Speech) j["text"] = b.text;
  for (const auto& p : b.params) {
    if (p.name == "id" || p.name == "type" || p.name == "sync" || p.name == "line" || p.name == "lexeme" ||
        p.name == "text" || p.name == "character")
      continue;
    if (p.numeric) j[p.name] = p.number;
    else j[p.name] = p.text;
  }
  Json sync = Json::object();
  for (uint32_t k = 0; k < pb.sync_count; ++k) {
    const auto& s = plan.syncs[pb.first_sync + k];
    sync[s.key] = tidy(plan.start_s + s.time_s);
  }
  j["sync"] = std::move(sync);
  return j;
}

Json blockJson(const scheduler::BlockPlan& plan) {
  const markup::Block& b = *plan.block;
  Json jb;
  jb["id"] = b.id;
  jb["character"] = b.character;
  jb["composition"] = std::string(markup::compositionName(plan.composition));
  jb["submitted"] = tidy(plan.submitted_s);
  jb["start"] = tidy(plan.start_s);
  jb["end"] = tidy(plan.end_s);
  jb["status"] = std::string(scheduler::blockStatusName(plan.status));
  Json behs = Json::array();
  for (const auto& pb : plan.behaviors) behs.push_back(behaviorJson(plan, pb));
  jb["behaviors"] = std::move(behs);
  return jb;
}

}  // namespace

std::string scheduleJson(const Session& session) {
  Json root;
  root["anima"] = "schedule/1";
  Json blocks = Json::array();
  for (const auto& plan : session.plans()) {
    if (plan.revoked) continue;
    blocks.push_back(blockJson(plan));
  }
  root["blocks"] = std::move(blocks);
  Json diags = Json::array();
  for (const auto& issue : session.issues()) {
    const auto& d = issue.diagnostic;
    Json jd;
    jd["severity"] = d.severity == markup::Severity::Error ? "error" : "warning";
    jd["code"] = d.code;
    jd["file"] = d.file;
    jd["line"] = d.pos.line == 0 ? 1 : d.pos.line;
    jd["column"] = d.pos.column == 0 ? 1 : d.pos.column;
    jd["message"] = d.message;
    if (d.bml_type != markup::BmlWarning::None) jd["type"] = std::string(markup::bmlWarningName(d.bml_type));
    if (!d.feedback_id.empty()) jd["id"] = d.feedback_id;
    diags.push_back(std::move(jd));
  }
  root["diagnostics"] = std::move(diags);
  return root.dump(2) + "\n";
}

std::string blockPlanJson(const scheduler::BlockPlan& plan) { return blockJson(plan).dump(); }

}  // namespace anima::realizer
