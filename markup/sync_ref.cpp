// BML 1.0 sync-reference grammar (bml-1.0.md §6; OpenBMLParser SyncRef.java). Tokenised from the
// right: offset first, then the ':'-separated parts.
#include "markup/sync_ref.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include "markup/detail/text.h"

namespace anima::markup {
namespace {

bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

std::string_view trim(std::string_view s) {
  while (!s.empty() && isSpace(s.front())) s.remove_prefix(1);
  while (!s.empty() && isSpace(s.back())) s.remove_suffix(1);
  return s;
}

// An unsigned decimal number (the sign is the reference's own).
bool parseUnsigned(std::string_view s, double& out) {
  s = trim(s);
  if (s.empty() || !((s.front() >= '0' && s.front() <= '9') || s.front() == '.')) return false;
  std::optional<double> v = detail::parseNumber(s);
  if (!v) return false;
  out = *v;
  return true;
}

bool looksNumeric(std::string_view s) {
  s = trim(s);
  return !s.empty() && ((s.front() >= '0' && s.front() <= '9') || s.front() == '-' || s.front() == '+');
}

bool fail(std::string& out_error, std::string message) {
  out_error = std::move(message);
  return false;
}

std::string formatNumber(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

constexpr std::array<bool, 256> kIdChars = [] {
  std::array<bool, 256> table{};
  for (int c = 0; c < 256; ++c)
    table[static_cast<size_t>(c)] = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
  return table;
}();

bool isIdChar(char c) { return kIdChars[static_cast<unsigned char>(c)]; }

// A '-' at s[p] inside an id: after an id character and before a letter or '_', which cannot
// start an offset (ids are XML names, which may hold '-').
bool isIdDash(std::string_view s, size_t p) {
  if (s[p] != '-' || p == 0 || p + 1 >= s.size() || !isIdChar(s[p - 1])) return false;
  const char next = s[p + 1];
  return isIdChar(next) && !(next >= '0' && next <= '9');
}

// The common form `beh:sync[+|-number]` (ids of letters, digits and '_', nothing else), read in
// one pass. Returns false, leaving out alone, for anything else, and for an offset out of range
// (the general parser then says why); when it returns true the general parser would have given
// the same result.
bool parseSimple(std::string_view s, SyncRef& out) {
  size_t n = s.size(), i = 0;
  while (i < n && isIdChar(s[i])) ++i;
  if (i == 0 || i >= n || s[i] != ':') return false;
  size_t colon = i++;
  while (i < n && isIdChar(s[i])) ++i;
  if (i == colon + 1) return false;
  size_t sync_end = i;
  double offset = 0.0;
  if (i < n) {
    if (s[i] != '+' && s[i] != '-') return false;
    bool negative = s[i] == '-';
    size_t digits = 0, dots = 0;
    for (size_t k = i + 1; k < n; ++k) {
      if (s[k] >= '0' && s[k] <= '9') ++digits;
      else if (s[k] == '.') ++dots;
      else return false;
    }
    if (digits == 0 || dots > 1) return false;
    std::optional<double> magnitude = detail::parseNumber(s.substr(i + 1));
    if (!magnitude || *magnitude > kMaxSyncOffset_s) return false;
    offset = negative ? -*magnitude : *magnitude;
  }
  std::string_view behavior = s.substr(0, colon), sync = s.substr(colon + 1, sync_end - colon - 1);
  out.block.clear();
  out.iteration = 0;
  out.offset_s = offset;
  if (behavior == "bml" && sync == "start") {
    out.behavior.clear();
    out.sync.clear();
  } else {
    detail::setText(out.behavior, behavior);
    detail::setText(out.sync, sync);
  }
  return true;
}

}  // namespace

bool parseSyncRef(std::string_view text, SyncRef& out, std::string& out_error) {
  if (!text.empty() && isIdChar(text.front())) {
    if (!(text.front() >= '0' && text.front() <= '9')) {
      if (parseSimple(text, out)) return true;
    } else if (std::optional<double> bare = detail::parseNumber(text); bare && std::fabs(*bare) <= kMaxSyncOffset_s) {
      // A bare offset from the block start, as the general path below reads it (parseNumber
      // trims as trim does), without resetting out through a temporary.
      out.block.clear();
      out.behavior.clear();
      out.sync.clear();
      out.iteration = 0;
      out.offset_s = *bare;
      return true;
    }
  }
  SourcePos pos = out.pos;
  out = SyncRef{};
  out.pos = pos;
  std::string_view s = trim(text);
  if (s.empty()) return fail(out_error, "empty sync reference");

  // A bare offset from the block start.
  if (std::optional<double> bare = detail::parseNumber(s)) {
    if (std::fabs(*bare) > kMaxSyncOffset_s) return fail(out_error, "time out of range");
    out.offset_s = *bare;
    return true;
  }
  if (s.find(':') == std::string_view::npos) {
    std::string lower = detail::toUpper(s);
    if (looksNumeric(s) || s.front() == '.' || lower.find("NAN") != std::string::npos ||
        lower.find("INF") != std::string::npos)
      return fail(out_error, "not a finite number of seconds");
    return fail(out_error, "sync reference has no sync id (expected beh:sync)");
  }

  // Trailing `sign number`, only to the right of the last ':'. A '-' directly followed by a
  // letter or '_' cannot start a number: it belongs to the sync id ("mark-x").
  size_t last_colon = s.rfind(':');
  std::string_view body = s;
  bool has_sign = false;
  for (size_t p = last_colon + 1; p < s.size(); ++p) {
    if (s[p] != '+' && s[p] != '-') continue;
    if (isIdDash(s, p)) continue;
    has_sign = true;
    double magnitude = 0;
    if (parseUnsigned(s.substr(p + 1), magnitude)) {
      if (magnitude > kMaxSyncOffset_s) return fail(out_error, "offset out of range");
      out.offset_s = s[p] == '-' ? -magnitude : magnitude;
      body = s.substr(0, p);
      has_sign = false;
      break;
    }
  }
  if (has_sign) return fail(out_error, "'+' or '-' in a sync reference must be followed by a finite number");

  // At most four parts are kept; more is an error, reported after an empty part.
  std::string_view parts[4];
  size_t part_count = 0;
  bool empty_part = false;
  for (size_t b = 0;;) {
    size_t c = body.find(':', b);
    std::string_view part = trim(body.substr(b, c == std::string_view::npos ? std::string_view::npos : c - b));
    empty_part = empty_part || part.empty();
    if (part_count < 4) parts[part_count] = part;
    ++part_count;
    if (c == std::string_view::npos) break;
    b = c + 1;
  }
  if (empty_part) return fail(out_error, "empty part in sync reference (leading, trailing or double ':')");
  if (part_count < 2) return fail(out_error, "sync reference has no sync id (expected beh:sync)");
  if (part_count > 4) return fail(out_error, "too many ':' parts in sync reference (at most block:beh:stroke:n)");

  auto iteration = [&](std::string_view t) -> bool {
    std::optional<long> n = detail::parseInteger(t);
    if (!n || *n < 1 || *n > 1000000) return fail(out_error, "iteration must be a positive integer");
    out.iteration = static_cast<int>(*n);
    return true;
  };
  if (part_count == 2) {
    out.behavior = parts[0];
    out.sync = parts[1];
  } else if (part_count == 3) {
    if (looksNumeric(parts[2])) {
      if (parts[1] != "stroke") return fail(out_error, "only 'stroke' takes an iteration index");
      if (!iteration(parts[2])) return false;
      out.behavior = parts[0];
      out.sync = parts[1];
    } else {
      out.block = parts[0];
      out.behavior = parts[1];
      out.sync = parts[2];
    }
  } else {
    if (parts[2] != "stroke") return fail(out_error, "only 'stroke' takes an iteration index");
    if (!iteration(parts[3])) return false;
    out.block = parts[0];
    out.behavior = parts[1];
    out.sync = parts[2];
  }
  for (size_t p = 0; p < out.sync.size(); ++p)
    if ((out.sync[p] == '+' || out.sync[p] == '-') && !isIdDash(out.sync, p))
      return fail(out_error, "'+' or '-' in a sync reference must be followed by a finite number");
  if (out.block.empty() && out.behavior == "bml" && out.sync == "start" && out.iteration == 0) {
    out.behavior.clear();
    out.sync.clear();
  }
  return true;
}

bool sameReference(const SyncRef& a, const SyncRef& b) {
  return a.block == b.block && a.behavior == b.behavior && a.sync == b.sync &&
         a.iteration == b.iteration && a.offset_s == b.offset_s;
}

std::string formatSyncRef(const SyncRef& ref) {
  if (ref.isBlockStart()) return formatNumber(ref.offset_s);
  std::string out;
  if (!ref.block.empty()) out += ref.block + ":";
  out += ref.behavior + ":" + ref.syncKey();
  if (ref.offset_s > 0) out += "+" + formatNumber(ref.offset_s);
  if (ref.offset_s < 0) out += "-" + formatNumber(-ref.offset_s);
  return out;
}

int strokeCycles(const Behavior& b) {
  if (b.type != BehaviorType::Head) return 1;
  const double r = b.number("repetition", 1.0);
  if (!std::isfinite(r) || r < 1.0) return 1;
  return static_cast<int>(std::min(std::ceil(r), static_cast<double>(kMaxStrokeCycles)));
}

}  // namespace anima::markup
