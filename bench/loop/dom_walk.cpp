#include "bench/loop/dom_walk.h"

#include <charconv>
#include <cstring>

namespace anima::bench {
namespace {

FlatBlock::Ref parseRef(std::string_view v) {
  FlatBlock::Ref r;
  const size_t colon = v.find(':');
  if (colon == std::string_view::npos) {
    std::from_chars(v.data(), v.data() + v.size(), r.offset_s);
    return r;
  }
  r.behavior = v.substr(0, colon);
  std::string_view rest = v.substr(colon + 1);
  const size_t sign = rest.find_first_of("+-");
  if (sign != std::string_view::npos) {
    std::from_chars(rest.data() + sign + 1, rest.data() + rest.size(), r.offset_s);
    if (rest[sign] == '-') r.offset_s = -r.offset_s;
    rest = rest.substr(0, sign);
  }
  r.sync = rest;
  return r;
}

bool isSyncName(std::string_view n) {
  return n == "start" || n == "ready" || n == "strokeStart" || n == "stroke" || n == "strokeEnd" || n == "relax" ||
         n == "end" || n == "attackPeak";
}

}  // namespace

size_t walkBlock(const pugi::xml_document& doc, FlatBlock& out) {
  out.behaviors.clear();
  out.bindings.clear();
  out.params.clear();
  out.markers.clear();
  out.text.clear();
  for (pugi::xml_node el = doc.first_child().first_child(); el; el = el.next_sibling()) {
    if (el.type() != pugi::node_element) continue;
    FlatBlock::Behavior b;
    b.type = el.name();
    b.first_binding = static_cast<uint32_t>(out.bindings.size());
    b.first_param = static_cast<uint32_t>(out.params.size());
    for (pugi::xml_attribute a = el.first_attribute(); a; a = a.next_attribute()) {
      const std::string_view name = a.name(), value = a.value();
      if (name == "id") b.id = value;
      else if (isSyncName(name)) out.bindings.push_back({name, parseRef(value)});
      else out.params.push_back({name, value});
    }
    if (b.type == "speech") {
      uint32_t words = 0;
      for (pugi::xml_node text = el.first_child(); text; text = text.next_sibling()) {
        if (std::strcmp(text.name(), "text") != 0) continue;
        for (pugi::xml_node c = text.first_child(); c; c = c.next_sibling()) {
          if (c.type() != pugi::node_pcdata) {
            out.markers.push_back({c.attribute("id").value(), words});
            continue;
          }
          const std::string_view s = c.value();
          bool in_word = false;
          for (char ch : s) {
            const bool space = ch == ' ' || ch == '\n' || ch == '\t' || ch == '\r';
            words += !space && !in_word;
            in_word = !space;
          }
          out.text += s;
        }
      }
    }
    b.bindings = static_cast<uint32_t>(out.bindings.size()) - b.first_binding;
    b.params = static_cast<uint32_t>(out.params.size()) - b.first_param;
    out.behaviors.push_back(b);
  }
  return out.behaviors.size();
}

}  // namespace anima::bench
