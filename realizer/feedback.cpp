#include "realizer/feedback.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace anima::realizer {
namespace {

constexpr std::string_view kNs = "http://www.bml-initiative.org/bml/bml-1.0";

std::string fmt3(double t) {
  if (std::fabs(t) < 5e-4) t = 0.0;  // no "-0.000"
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3f", t);
  return buf;
}

std::string open(std::string_view element) {
  std::string s = "<";
  s += element;
  s += " xmlns=\"";
  s += kNs;
  s += '"';
  return s;
}

void attr(std::string& s, std::string_view name, std::string_view value) {
  s += ' ';
  s += name;
  s += "=\"";
  s += xmlEscape(value);
  s += '"';
}

}  // namespace

std::string xmlEscape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\n': out += "&#10;"; break;
      default: out += c;
    }
  }
  return out;
}

void sortFeedback(std::vector<FeedbackEvent>& events) {
  std::stable_sort(events.begin(), events.end(), [](const FeedbackEvent& a, const FeedbackEvent& b) {
    long long ta = std::llround(a.time_s * 1e6), tb = std::llround(b.time_s * 1e6);
    if (ta != tb) return ta < tb;
    if (a.sequence != b.sequence) return a.sequence < b.sequence;
    if (a.kind != b.kind) return a.kind < b.kind;
    return a.order < b.order;
  });
}

std::string blockProgressLine(std::string_view id, double global_s, std::string_view character) {
  std::string s = open("blockProgress");
  attr(s, "id", id);
  attr(s, "globalTime", fmt3(global_s));
  attr(s, "characterId", character);
  s += "/>";
  return s;
}

std::string syncPointLine(std::string_view id, double time_s, double global_s, std::string_view character) {
  std::string s = open("syncPointProgress");
  attr(s, "id", id);
  attr(s, "time", fmt3(time_s));
  attr(s, "globalTime", fmt3(global_s));
  attr(s, "characterId", character);
  s += "/>";
  return s;
}

std::string warningLine(std::string_view id, std::string_view type, std::string_view text, std::string_view character) {
  std::string s = open("warningFeedback");
  attr(s, "id", id);
  attr(s, "type", type);
  attr(s, "characterId", character);
  s += '>';
  s += xmlEscape(text);
  s += "</warningFeedback>";
  return s;
}

std::string predictionLine(std::string_view block_id, double start_s, double end_s, std::string_view character) {
  std::string s = open("predictionFeedback");
  attr(s, "characterId", character);
  s += "><bml";
  attr(s, "id", block_id);
  attr(s, "globalStart", fmt3(start_s));
  attr(s, "globalEnd", fmt3(end_s));
  s += "/></predictionFeedback>";
  return s;
}

}  // namespace anima::realizer
