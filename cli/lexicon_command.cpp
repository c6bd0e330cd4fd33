// `anima lexicon`: every behaviour type with its sync points, every lexeme with its phase
// durations, every scene target, and every element, attribute and method the readers know.
#include <CLI/CLI.hpp>
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "face/expressions.h"
#include "markup/behavior_types.h"
#include "realizer/behaviors/gesture_lexicon.h"
#include "markup/vocabulary.h"
#include "scheduler/lexicon.h"
#include "scheduler/scene.h"

namespace anima::cli {
namespace {

const char* kPhaseNames6[] = {"preparation", "preStrokeHold", "strokeIn", "strokeOut", "postStrokeHold", "retraction"};
const char* kPhaseNames3Gaze[] = {"preparation", "hold", "retraction"};
const char* kPhaseNames3Face[] = {"attack", "sustain", "decay"};

const char* phaseName(const scheduler::LexiconEntry& e, int i) {
  using markup::BehaviorType;
  if (e.phase_count == 6) return kPhaseNames6[i];
  if (e.phase_count == 3)
    return (e.type == BehaviorType::FaceLexeme || e.type == BehaviorType::FaceFacs || e.type == BehaviorType::Face)
               ? kPhaseNames3Face[i]
               : kPhaseNames3Gaze[i];
  return "duration";
}

int lexicon(bool json) {
  nlohmann::ordered_json root;
  root["anima"] = "lexicon/1";
  auto& types = root["types"] = nlohmann::ordered_json::array();
  for (int t = 0; t < markup::kBehaviorTypeCount; ++t) {
    auto type = static_cast<markup::BehaviorType>(t);
    nlohmann::ordered_json j;
    j["type"] = std::string(markup::behaviorTypeName(type));
    auto& sync = j["sync"] = nlohmann::ordered_json::array();
    for (auto s : markup::defaultSyncPoints(type)) sync.push_back(std::string(s));
    j["persistent"] = markup::isPersistent(type);
    types.push_back(std::move(j));
  }
  auto& lexemes = root["lexemes"] = nlohmann::ordered_json::array();
  for (const auto& e : scheduler::lexiconEntries()) {
    nlohmann::ordered_json j;
    j["type"] = std::string(markup::behaviorTypeName(e.type));
    j["lexeme"] = std::string(e.lexeme);
    auto& phases = j["phases"] = nlohmann::ordered_json::object();
    for (int i = 0; i < e.phase_count; ++i)
      phases[phaseName(e, i)] = {{"min", e.phases[i].min_s}, {"default", e.phases[i].default_s},
                                 {"kind", e.phases[i].kind == scheduler::PhaseKind::Hold ? "hold" : "motion"}};
    if (e.cycle_s > 0) j["repetition"] = e.cycle_s;
    j["description"] = std::string(e.description);
    lexemes.push_back(std::move(j));
  }
  auto& targets = root["targets"] = nlohmann::ordered_json::object();
  for (const auto& [name, p] : scheduler::defaultScene().targets) targets[name] = {p[0], p[1], p[2]};
  auto& vocab = root["markup"] = nlohmann::ordered_json::array();
  for (const auto& v : markup::readerVocabulary())
    vocab.push_back({{"language", v.language}, {"kind", v.kind}, {"name", v.name}, {"mapsTo", v.maps_to}, {"notes", v.notes}});

  // What the realizer draws from: its gestures (realizer/data/gestures.json) and face expressions.
  const auto& gestures = realizer::GestureLexicon::builtIn();
  auto& forms = root["gestures"] = nlohmann::ordered_json::array();
  for (const auto& [name, form] : gestures.forms())
    forms.push_back({{"lexeme", name}, {"hands", form.hands == realizer::Hands::Both ? "BOTH" : "ONE"},
                     {"strokePoses", form.right.stroke.size()}, {"description", form.description}});
  auto& aliases = root["gestureAliases"] = nlohmann::ordered_json::object();
  for (const auto& [name, to] : gestures.aliases()) aliases[name] = to;
  auto& expressions = root["expressions"] = nlohmann::ordered_json::array();
  for (const auto& e : face::expressions()) {
    nlohmann::ordered_json aus = nlohmann::ordered_json::array();
    for (const auto& a : e.aus)
      aus.push_back({{"au", a.au}, {"side", a.side == face::Side::Left ? "LEFT" : a.side == face::Side::Right ? "RIGHT" : "BOTH"},
                     {"intensity", a.intensity01}});
    expressions.push_back({{"lexeme", std::string(e.name)}, {"category", std::string(e.category)}, {"aus", aus},
                           {"description", std::string(e.description)}});
  }

  if (json) {
    std::cout << root.dump(2) << '\n';
    return 0;
  }
  std::cout << "Behaviour types (sync points in order):\n";
  for (const auto& t : root["types"])
    std::cout << "  " << std::left << std::setw(20) << t["type"].get<std::string>() << t["sync"].dump() << '\n';
  std::cout << "\nLexemes and phase durations (seconds, default; min):\n";
  for (const auto& e : scheduler::lexiconEntries()) {
    std::cout << "  " << std::setw(20) << markup::behaviorTypeName(e.type) << std::setw(12)
              << (e.lexeme.empty() ? std::string_view("*") : e.lexeme);
    for (int i = 0; i < e.phase_count; ++i)
      std::cout << ' ' << phaseName(e, i) << '=' << e.phases[i].default_s << ';' << e.phases[i].min_s;
    if (e.cycle_s > 0) std::cout << " repetition=" << e.cycle_s;
    std::cout << "  " << e.description << '\n';
  }
  std::cout << "\nDefault scene targets:";
  for (const auto& [name, p] : scheduler::defaultScene().targets) std::cout << ' ' << name;
  std::cout << "\n\nMarkup understood by the readers:\n";
  for (const auto& v : markup::readerVocabulary())
    std::cout << "  " << std::setw(7) << v.language << std::setw(10) << v.kind << std::setw(24) << v.name << " -> "
              << v.maps_to << (v.notes.empty() ? "" : "  (") << v.notes << (v.notes.empty() ? "" : ")") << '\n';
  std::cout << "\nGestures the realizer draws (gesture lexemes; mode LEFT_HAND/RIGHT_HAND/BOTH_HANDS):\n";
  for (const auto& [name, form] : gestures.forms())
    std::cout << "  " << std::setw(14) << name << std::setw(6) << (form.hands == realizer::Hands::Both ? "both" : "one")
              << form.description << '\n';
  std::cout << "\nOther gesture names read as one of these (and names made of their parts, e.g. GREET_GES_R):\n ";
  for (const auto& [name, to] : gestures.aliases()) std::cout << ' ' << name << "->" << to;
  std::cout << "\n\nFace expressions (faceLexeme lexemes; FACS action units at intensity 0..1):\n";
  for (const auto& e : face::expressions()) {
    std::cout << "  " << std::setw(26) << e.name << std::setw(16) << e.category;
    for (const auto& a : e.aus)
      std::cout << "AU" << static_cast<int>(a.au) << (a.side == face::Side::Left ? "L" : a.side == face::Side::Right ? "R" : "")
                << '@' << std::setprecision(2) << a.intensity01 << ' ';
    std::cout << " " << e.description << '\n';
  }
  return 0;
}

}  // namespace

void addLexiconCommand(CLI::App& app, int& exit_status) {
  auto json = std::make_shared<bool>(false);
  CLI::App* command = app.add_subcommand("lexicon", "every behaviour, lexeme and default the realizer knows");
  command->add_flag("--json", *json, "the same as one JSON document");
  command->callback([json, &exit_status] { exit_status = lexicon(*json); });
}

}  // namespace anima::cli
