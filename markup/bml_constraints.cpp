// <constraint> (synchronize / before / after), <required>, and the resolution of every sync
// reference of a block against its behaviours (bml-1.0.md §6, §7; EXPECTATIONS.md §4, §6).
// This is the one place that decides whether a reference names a behaviour of its block and a
// sync point of it, and drops what does not: the reader has the positions and the document's
// words for the diagnostics, and the scheduler (scheduler/detail/bindings.cpp) only looks the
// kept references up. Resolution is linear: each reference is checked once, then drops cascade
// along a reverse dependency list (a worklist, no recursion) until nothing changes.
#include <algorithm>
#include <string>
#include <utility>
#include <vector>

#include "markup/behavior_types.h"
#include "markup/detail/bml_context.h"
#include "markup/sync_ref.h"

namespace anima::markup::detail {
namespace {

// An element's first ref=, as pointers to its name and value (both null when it has none): one
// walk over the attributes, cheaper than pugixml's attribute("ref") and the accessors after it.
struct RefAttribute {
  const char* name = nullptr;
  const char* value = nullptr;
};
RefAttribute refAttribute(pugi::xml_node el) {
  for (pugi::xml_attribute a = el.first_attribute();; a = a.next_attribute()) {
    const char* const name = a.name();
    if (*name == 0) return {};  // past the last attribute (a null handle's name is "")
    if (sameName(shortString(name), "ref")) return {name, a.value()};
  }
}

bool readPoint(BmlContext& ctx, pugi::xml_node el, const RefAttribute& attr, SyncRef& out) {
  std::string error;
  out.pos = ctx.src.posOfName(attr.name, el);
  const std::string_view value = shortString(attr.value);
  if (!parseSyncRef(value, out, error)) {
    ctx.error(BmlWarning::PARSING_FAILURE, out.pos,
              "invalid sync reference \"" + normaliseSpace(value) + "\": " + error + "; constraint dropped");
    return false;
  }
  if (out.isBlockStart() && out.offset_s < 0 && ctx.dialect != BmlDialect::Mindmakers) {
    ctx.error(BmlWarning::PARSING_FAILURE, out.pos,
              "time " + normaliseSpace(value) + " lies before the block start; constraint dropped");
    return false;
  }
  return true;
}

enum class Resolution : uint8_t { Ok, External, UnknownBehavior, UnknownSync, DroppedTarget };

struct Resolver {
  const Block& block;
  const BlockState& state;
  // Behaviour ids (views of block.behaviors, which do not move while the resolver lives) with
  // their index, sorted by id then index: the first behaviour of an id wins. Built only for a
  // block of more than kLinear behaviours; smaller ones are searched in order.
  std::vector<std::pair<std::string_view, size_t>> index;

  Resolver(const Block& b, const BlockState& s) : block(b), state(s) {
    if (b.behaviors.size() <= kLinear) return;
    index.reserve(b.behaviors.size());
    for (size_t i = 0; i < b.behaviors.size(); ++i) index.emplace_back(b.behaviors[i].id, i);
    std::sort(index.begin(), index.end());
  }
  static constexpr size_t kLinear = 16;

  // Index of the first behaviour with this id, or npos.
  size_t find(std::string_view behavior) const {
    if (index.empty()) {
      for (size_t i = 0; i < block.behaviors.size(); ++i)
        if (sameName(block.behaviors[i].id, behavior)) return i;
      return std::string_view::npos;
    }
    auto it = std::lower_bound(index.begin(), index.end(), behavior,
                               [](const std::pair<std::string_view, size_t>& e, std::string_view id) { return e.first < id; });
    return it != index.end() && it->first == behavior ? it->second : std::string_view::npos;
  }

  // Forced inline: asked once per reference, from loops the compiler would otherwise leave
  // calling it (a call and its spills cost as much as a resolution).
  [[gnu::always_inline]] Resolution resolve(const SyncRef& ref, size_t& out_target) const {
    if (ref.isBlockStart()) return Resolution::External;
    if (!ref.block.empty() && ref.block != block.id) return Resolution::External;
    const size_t found = find(ref.behavior);
    if (found == std::string_view::npos) {
      if (state.dropped.contains(ref.behavior) || state.skipped.contains(ref.behavior)) return Resolution::DroppedTarget;
      return Resolution::UnknownBehavior;
    }
    out_target = found;
    const Behavior& target = block.behaviors[found];
    if (ref.iteration > 0) return ref.iteration < strokeCycles(target) ? Resolution::Ok : Resolution::UnknownSync;
    if (hasDefaultSyncPoint(target.type, ref.sync)) return Resolution::Ok;
    for (const SpeechMarker& m : target.markers)
      if (sameName(m.id, ref.sync)) return Resolution::Ok;
    return Resolution::UnknownSync;
  }
};

std::string describe(const SyncRef& ref) { return "\"" + formatSyncRef(ref) + "\""; }

// Drops every behaviour with a binding that does not resolve, then, along the dependency edges,
// every behaviour tied to a dropped one, reporting each. drop[i] tells which.
void dropUnresolved(BmlContext& ctx, const Block& block, const Resolver& resolver, std::vector<bool>& drop) {
  const size_t n = block.behaviors.size();
  drop.assign(n, false);
  // Dependency edges in the order they are found, then grouped by target (counting sort, stable).
  struct Edge {
    size_t target;
    size_t dependent;
    size_t binding;
  };
  std::vector<Edge> edges;
  std::vector<size_t> work;  // FIFO: work[head..] is pending

  for (size_t i = 0; i < n; ++i) {
    const Behavior& beh = block.behaviors[i];
    for (size_t b = 0; b < beh.syncs.size() && !drop[i]; ++b) {
      const SyncRef& ref = beh.syncs[b].ref;
      size_t target = 0;
      switch (resolver.resolve(ref, target)) {
        case Resolution::Ok:
          if (target != i) edges.push_back({target, i, b});
          break;
        case Resolution::External: break;
        case Resolution::UnknownBehavior:
          ctx.error(BmlWarning::PARSING_FAILURE, beh.syncs[b].pos,
                    beh.syncs[b].sync + "=" + describe(ref) + " refers to unknown behaviour \"" + ref.behavior +
                        "\"; behaviour dropped", beh.id);
          drop[i] = true;
          break;
        case Resolution::UnknownSync:
          ctx.error(BmlWarning::PARSING_FAILURE, beh.syncs[b].pos,
                    beh.syncs[b].sync + "=" + describe(ref) + ": behaviour \"" + ref.behavior +
                        "\" has no sync point \"" + ref.syncKey() + "\"; behaviour dropped", beh.id);
          drop[i] = true;
          break;
        case Resolution::DroppedTarget:
          ctx.warning(BmlWarning::IMPOSSIBLE_TO_SCHEDULE, beh.syncs[b].pos,
                      beh.syncs[b].sync + "=" + describe(ref) + " refers to \"" + ref.behavior +
                          "\", which was dropped or skipped; behaviour dropped", beh.id);
          drop[i] = true;
          break;
      }
    }
    if (drop[i]) work.push_back(i);
  }
  std::vector<size_t> first;  // CSR over edges by target: edges of j are by_target[first[j]..first[j+1])
  std::vector<Edge> by_target;
  if (!work.empty()) {
    first.assign(n + 1, 0);
    for (const Edge& e : edges) ++first[e.target + 1];
    for (size_t j = 0; j < n; ++j) first[j + 1] += first[j];
    by_target.resize(edges.size());
    std::vector<size_t> fill(first.begin(), first.end() - 1);
    for (const Edge& e : edges) by_target[fill[e.target]++] = e;
  }
  for (size_t head = 0; head < work.size(); ++head) {
    size_t j = work[head];
    for (size_t k = first[j]; k < first[j + 1]; ++k) {
      const Edge& e = by_target[k];
      if (drop[e.dependent]) continue;
      drop[e.dependent] = true;
      const Behavior& beh = block.behaviors[e.dependent];
      const SyncBinding& binding = beh.syncs[e.binding];
      ctx.warning(BmlWarning::IMPOSSIBLE_TO_SCHEDULE, binding.pos,
                  binding.sync + "=" + describe(binding.ref) + " refers to \"" + binding.ref.behavior +
                      "\", which was dropped; behaviour dropped", beh.id);
      work.push_back(e.dependent);
    }
  }
}

}  // namespace

void readConstraintElement(BmlContext& ctx, BlockState& state, pugi::xml_node el, bool required,
                           const ElementAttributes& attrs) {
  std::string scratch;
  const std::string_view id = normalisedView(attrs.id, scratch);
  std::vector<Constraint>& list = state.block.constraints;
  for (pugi::xml_node c = el.first_child(); c; c = c.next_sibling()) {
    if (c.type() != pugi::node_element) continue;
    const char* const qname = c.name();
    std::string_view local = localName(qname);
    ConstraintKind kind;
    if (sameName(local, "synchronize")) kind = ConstraintKind::Synchronize;
    else if (sameName(local, "before")) kind = ConstraintKind::Before;
    else if (sameName(local, "after")) kind = ConstraintKind::After;
    else {
      ctx.warning(BmlWarning::CUSTOM_BEHAVIOUR_NOT_SUPPORTED, ctx.src.posOfElement(c, qname),
                  "<" + std::string(qname) + "> in <constraint> is not supported; ignored");
      continue;
    }
    // Built in place; popped again when it is dropped.
    Constraint& con = list.emplace_back();
    con.kind = kind;
    setText(con.id, id);
    con.required = required;
    con.pos = ctx.src.posOfElement(c, qname);
    bool ok = true;
    if (const RefAttribute ref = refAttribute(c); ref.name) {
      con.has_ref = true;
      ok = readPoint(ctx, c, ref, con.ref);
    } else if (con.kind != ConstraintKind::Synchronize) {
      ctx.error(BmlWarning::PARSING_FAILURE, con.pos, "<" + std::string(local) + "> needs ref; constraint dropped");
      ok = false;
    }
    if (ok) {
      size_t children = 0;
      for (pugi::xml_node s = c.first_child(); s; s = s.next_sibling()) children += s.type() == pugi::node_element;
      con.terms.reserve(children);
    }
    for (pugi::xml_node s = c.first_child(); s && ok; s = s.next_sibling()) {
      if (s.type() != pugi::node_element) continue;
      const char* const sname = s.name();
      if (!sameName(localName(sname), "sync")) {
        ctx.warning(BmlWarning::CUSTOM_BEHAVIOUR_NOT_SUPPORTED, ctx.src.posOfElement(s, sname),
                    "<" + std::string(sname) + "> in <" + std::string(local) + "> is not supported; ignored");
        continue;
      }
      const RefAttribute ref = refAttribute(s);
      if (!ref.name) {
        ctx.error(BmlWarning::PARSING_FAILURE, ctx.src.posOfElement(s, sname), "<sync> in a constraint needs ref; constraint dropped");
        ok = false;
        break;
      }
      ok = readPoint(ctx, s, ref, con.terms.emplace_back());
      if (!ok) con.terms.pop_back();
    }
    if (!ok) {
      list.pop_back();
      if (required) state.required_failed = true;
    }
  }
}

bool resolveBlockReferences(BmlContext& ctx, BlockState& state) {
  Block& block = state.block;
  const Resolver resolver(block, state);
  const size_t n = block.behaviors.size();
  // Nearly always every binding resolves: then nothing is dropped, no dependency edge is ever
  // followed, and only the constraints are left to check (with nothing dropped), which is
  // what the general pass below would find too, at the cost of its bookkeeping.
  bool all_resolve = true;
  for (size_t i = 0; i < n && all_resolve; ++i)
    for (const SyncBinding& binding : block.behaviors[i].syncs) {
      size_t target = 0;
      const Resolution r = resolver.resolve(binding.ref, target);
      if (r != Resolution::Ok && r != Resolution::External) {
        all_resolve = false;
        break;
      }
    }
  std::vector<bool> drop;  // empty: nothing dropped
  if (!all_resolve) dropUnresolved(ctx, block, resolver, drop);
  auto dropped = [&](size_t i) { return !drop.empty() && drop[i]; };

  // Constraints: an unresolvable point is an error; a point on a dropped behaviour is removed.
  auto pointUsable = [&](const SyncRef& ref, bool& out_error) {
    size_t target = 0;
    switch (resolver.resolve(ref, target)) {
      case Resolution::Ok:
        if (!dropped(target)) return true;
        break;
      case Resolution::External: return true;
      case Resolution::UnknownBehavior:
        ctx.error(BmlWarning::PARSING_FAILURE, ref.pos,
                  describe(ref) + " refers to unknown behaviour \"" + ref.behavior + "\"; constraint dropped");
        out_error = true;
        return false;
      case Resolution::UnknownSync:
        ctx.error(BmlWarning::PARSING_FAILURE, ref.pos,
                  describe(ref) + ": behaviour \"" + ref.behavior + "\" has no sync point \"" + ref.syncKey() +
                      "\"; constraint dropped");
        out_error = true;
        return false;
      case Resolution::DroppedTarget: break;
    }
    ctx.warning(BmlWarning::IMPOSSIBLE_TO_SCHEDULE, ref.pos,
                describe(ref) + " refers to \"" + ref.behavior + "\", which was dropped or skipped; term removed");
    return false;
  };
  // Kept constraints and terms are compacted in place, in order.
  size_t kept = 0;
  for (size_t c = 0; c < block.constraints.size(); ++c) {
    Constraint& con = block.constraints[c];
    bool error = false;
    bool keep = !con.has_ref || pointUsable(con.ref, error);
    size_t terms = 0;
    for (size_t t = 0; t < con.terms.size(); ++t) {
      if (error) break;
      if (pointUsable(con.terms[t], error)) {
        if (terms != t) con.terms[terms] = std::move(con.terms[t]);
        ++terms;
      }
    }
    con.terms.erase(con.terms.begin() + static_cast<ptrdiff_t>(terms), con.terms.end());
    keep = keep && !error && !con.terms.empty();
    if (keep) {
      if (kept != c) block.constraints[kept] = std::move(con);
      ++kept;
    } else if (con.required) {
      state.required_failed = true;
    }
  }
  block.constraints.erase(block.constraints.begin() + static_cast<ptrdiff_t>(kept), block.constraints.end());

  size_t live = 0;
  for (size_t i = 0; i < n; ++i) {
    if (!dropped(i)) {
      if (live != i) block.behaviors[live] = std::move(block.behaviors[i]);
      ++live;
    } else if (block.behaviors[i].required) {
      state.required_failed = true;
    }
  }
  block.behaviors.erase(block.behaviors.begin() + static_cast<ptrdiff_t>(live), block.behaviors.end());

  if (state.required_failed) {
    ctx.warning(BmlWarning::IMPOSSIBLE_TO_SCHEDULE, block.pos,
                "a behaviour or constraint inside <required> was dropped; block \"" + block.id + "\" fails");
    return false;
  }
  return true;
}

}  // namespace anima::markup::detail
