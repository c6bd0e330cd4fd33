// The BML reader's fast paths give what its general paths give: reference resolution when every
// reference resolves, whitespace-normalised speech text and word counts, element-name lookup,
// and positions (markup/bml_constraints.cpp, bml_speech.cpp, behavior_types.cpp).
#include <doctest/doctest.h>

#include <cctype>
#include <cstdint>
#include <string>
#include <vector>

#include "markup/behavior_types.h"
#include "markup/detail/xml_source.h"
#include "markup/reader.h"

namespace {

using namespace anima::markup;

struct Read {
  Document doc;
  Diagnostics diags;
};

Read read(const std::string& text) {
  Read r;
  ReadOptions options;
  options.file = "fast.bml";
  r.doc = readDocument(text, options, r.diags);
  return r;
}

std::string pos(SourcePos p) { return std::to_string(p.line) + ":" + std::to_string(p.column); }

// Everything in a block the scheduler reads, as text.
std::string dumpBlock(const Block& b) {
  std::string out = b.id + "@" + pos(b.pos) + "\n";
  auto ref = [](const SyncRef& r) {
    return r.block + "|" + r.behavior + "|" + r.sync + "|" + std::to_string(r.iteration) + "|" +
           std::to_string(r.offset_s) + "@" + pos(r.pos);
  };
  for (const Behavior& x : b.behaviors) {
    out += " " + x.id + " " + std::string(behaviorTypeName(x.type)) + " " + x.lexeme + "@" + pos(x.pos) + " <" + x.text + ">\n";
    for (const SyncBinding& s : x.syncs) out += "  " + s.sync + "=" + ref(s.ref) + "@" + pos(s.pos) + "\n";
    for (const Param& p : x.params) out += "  " + p.name + "=" + p.text + "\n";
    for (const SpeechMarker& m : x.markers) out += "  marker " + m.id + " " + std::to_string(m.word_index) + "@" + pos(m.pos) + "\n";
  }
  for (const Constraint& c : b.constraints) {
    out += " constraint " + c.id + " " + std::to_string(static_cast<int>(c.kind)) + " " + ref(c.ref) + "\n";
    for (const SyncRef& t : c.terms) out += "  term " + ref(t) + "\n";
  }
  return out;
}

const std::string kOpen = "<bml xmlns=\"http://www.bml-initiative.org/bml/bml-1.0\" id=\"b1\">\n";

// count behaviours that all resolve: a speech with markers, gestures tied to it and to each
// other, and a constraint over them.
std::string resolvingBody(int count) {
  std::string body =
      "<speech id=\"s1\"><text>one <sync id=\"tm1\"/>two <sync id=\"tm2\"/>three</text></speech>\n";
  for (int i = 0; i < count; ++i) {
    const std::string id = "g" + std::to_string(i);
    const std::string stroke = i == 0 ? "s1:tm1" : "g" + std::to_string(i - 1) + ":stroke+0.5";
    body += "<gesture id=\"" + id + "\" lexeme=\"BEAT\" stroke=\"" + stroke + "\"/>\n";
  }
  body += "<constraint id=\"c1\"><before ref=\"s1:end\"><sync ref=\"g0:end\"/><sync ref=\"s1:tm2\"/></before></constraint>\n";
  return body;
}

// A reproducible xorshift sequence: next(n) is in [0, n).
struct XorShift {
  uint64_t state;
  size_t next(uint64_t n) {
    state ^= state << 13;
    state ^= state >> 7;
    state ^= state << 17;
    return static_cast<size_t>(state % n);
  }
};

// Words begun in plain, by the definition: maximal runs of non-white characters.
uint32_t wordsBegun(const std::string& plain) {
  uint32_t count = 0;
  bool inside = false;
  for (char c : plain) {
    const bool space = c == ' ' || c == '\t' || c == '\n' || c == '\r';
    if (!space && !inside) ++count;
    inside = !space;
  }
  return count;
}

// The speech read from xml (the text of one <text>) has plain's normalised text and a marker
// at each of expected's word indices.
void checkSpeech(const std::string& xml, const std::string& plain, const std::vector<uint32_t>& expected) {
  CAPTURE(xml);
  Read r = read(kOpen + "<speech id=\"s1\"><text>" + xml + "</text></speech>\n</bml>\n");
  REQUIRE(r.doc.blocks.size() == 1);
  REQUIRE(r.doc.blocks[0].behaviors.size() == 1);
  const Behavior& s = r.doc.blocks[0].behaviors[0];
  // pugixml turns \r\n into \n (parse_eol) before the text is normalised; white space either way.
  std::string eol;
  for (size_t i = 0; i < plain.size(); ++i)
    if (!(plain[i] == '\r' && i + 1 < plain.size() && plain[i + 1] == '\n')) eol += plain[i];
  CHECK(s.text == detail::normaliseSpace(eol));
  REQUIRE(s.markers.size() == expected.size());
  for (size_t m = 0; m < expected.size(); ++m) CHECK(s.markers[m].word_index == expected[m]);
}

// A block read as XmlSource::load's fast path parses it (a <bml> root first: no
// white-space-only text nodes in the tree) reads as the same block behind a comment (parsed
// with them): the same block, diagnostics and positions, but for columns on the first line.
void checkReadAlikeWithAndWithoutWhiteSpaceText(const std::string& body) {
  CAPTURE(body);
  const Read fast = read(body), general = read("<!---->" + body);
  const auto afterFirstLine = [](const Read& r) {
    std::string out;
    for (const Block& b : r.doc.blocks) {
      const std::string dump = dumpBlock(b);
      out += dump.substr(dump.find('\n') + 1);
    }
    for (const Diagnostic& d : r.diags.items())
      out += d.code + " " + d.message + " " + d.feedback_id + " " + std::to_string(d.pos.line) + ":" +
             (d.pos.line == 1 ? std::string("?") : std::to_string(d.pos.column)) + "\n";
    return out;
  };
  CHECK(fast.doc.blocks.size() == general.doc.blocks.size());
  CHECK(afterFirstLine(fast) == afterFirstLine(general));
}

// A <speech> block with this content in its <text>.
std::string speechBlock(const std::string& text) {
  return kOpen + "<speech id=\"s1\">\n  <text>" + text + "</text>\n</speech>\n  <gesture id=\"g1\" lexeme=\"BEAT\"/>\n</bml>\n";
}

}  // namespace

TEST_SUITE("markup") {

TEST_CASE("speechTextReadsAlikeWhetherWhiteSpaceOnlyTextNodesAreParsedOrNot") {
  // White space between two tags is a node of its own only when pugixml keeps such nodes; the
  // fast path does not, and it separates two words wherever it lies between them.
  for (const std::string text :
       {"a<sync id=\"m1\"/> <sync id=\"m2\"/>b", "a<sync id=\"m1\"/>\n\t<sync id=\"m2\"/>b",
        "a<sync id=\"m1\"/><sync id=\"m2\"/>b", "a <sync id=\"m1\"/> <sync id=\"m2\"/> b",
        "a<!-- c --> <sync id=\"m1\"/>b", "a<!-- c --> b", "a <!-- c --><sync id=\"m1\"/>b",
        "a<sync id=\"m1\"/> <!-- c -->b", "a<![CDATA[]]> <![CDATA[b]]>", "a<![CDATA[ ]]>b", "a<![CDATA[b]]>c",
        "a<sync id=\"m1\">  </sync>b", "a<sync id=\"m1\"/> <sync id=\"m1\"/>b", "a<sync/> <sync/>b",
        "<sync id=\"m0\"/>a<sync id=\"m1\" time=\"x\"/> b", "a<sync id=\"m0\"/> <sync id=\"m1\" time=\"x\"/>b",
        "a<tm id=\"t1\"/> <tm id=\"t2\"/>b", "a<emphasis>b</emphasis> <emphasis>c</emphasis>d",
        "a<emphasis> </emphasis>b", "a<emphasis><sync id=\"m1\"/> </emphasis>b", "a<emphasis>b </emphasis>c",
        "a<description> x </description> <sync id=\"m1\"/>b", "a<description> x </description>b",
        "a<e><f/> </e><g/>b", "a<?pi x?> b", "a<?pi x?> <sync id=\"m1\"/>b", "a > <sync id=\"m1\"/>b",
        "a>  <sync id=\"m1\"/>b", "\n  a<sync id=\"m1\"/>\n  ", "<sync id=\"m1\"/> a <sync id=\"m2\"/>", ""})
    checkReadAlikeWithAndWithoutWhiteSpaceText(speechBlock(text));
  // The SSML description level, and speech text directly inside <speech> (Vienna draft).
  checkReadAlikeWithAndWithoutWhiteSpaceText(
      kOpen + "<speech id=\"s1\"><text>x</text>\n<description priority=\"1\" type=\"application/ssml+xml\">\n"
              "<speak>a<mark name=\"s1:m1\"/> <mark name=\"m2\"/>b<mark name=\"m2\"/></speak></description></speech>\n</bml>\n");
  checkReadAlikeWithAndWithoutWhiteSpaceText(
      "<bml id=\"b1\">\n<speech id=\"s1\">a<tm id=\"t1\"/> <tm id=\"t2\"/>b</speech>\n"
      "<speech id=\"s2\">c<tm id=\"t1\"/><tm id=\"t2\"/>d</speech>\n</bml>\n");
}

TEST_CASE("randomSpeechTextsReadAlikeWhetherWhiteSpaceOnlyTextNodesAreParsedOrNot") {
  // Words, white space, markers (some with content, some repeated), comments, CDATA and nested
  // elements in any order.
  const std::string tokens[] = {"a", "word", " ", "  ", "\n\t", "<sync id=\"m1\"/>", "<sync id=\"m2\"/>",
                                "<sync id=\"m3\"> </sync>", "<!-- c -->", "<![CDATA[ ]]>", "<![CDATA[w]]>", "<e>",
                                "<e> </e>", "<description> d </description>", "<mark name=\"k\"/>", ">"};
  XorShift rng{0x51ED270B27D3A6B9ull};
  for (int k = 0; k < 600; ++k) {
    std::string text;
    int open = 0;
    for (size_t t = 1 + rng.next(24); t > 0; --t) {
      const size_t pick = rng.next(17);
      if (pick == 16) {
        if (open > 0) text += "</e>", --open;
        continue;
      }
      text += tokens[pick];
      open += pick == 11;
    }
    for (; open > 0; --open) text += "</e>";
    checkReadAlikeWithAndWithoutWhiteSpaceText(speechBlock(text));
  }
}

TEST_CASE("aBlockWhoseReferencesAllResolveReadsAsItDoesBesideOneThatDoesNot") {
  // With an unresolvable behaviour added (last, so that nothing refers to it), the general
  // resolution runs and drops just that one: the rest must be what the fast path gave.
  for (int count : {3, 20}) {  // 20: more behaviours than the resolver searches in order
    CAPTURE(count);
    Read fast = read(kOpen + resolvingBody(count) + "</bml>\n");
    REQUIRE(fast.doc.blocks.size() == 1);
    CHECK(fast.diags.size() == 0);
    CHECK(fast.doc.blocks[0].behaviors.size() == static_cast<size_t>(count) + 1);
    CHECK(fast.doc.blocks[0].constraints.size() == 1);

    Read slow = read(kOpen + resolvingBody(count) + "<head id=\"h9\" lexeme=\"NOD\" stroke=\"nobody:stroke\"/>\n</bml>\n");
    REQUIRE(slow.doc.blocks.size() == 1);
    REQUIRE(slow.diags.size() == 1);
    CHECK(slow.diags.items()[0].code == "PARSING_FAILURE");
    CHECK(slow.diags.items()[0].message.find("unknown behaviour \"nobody\"") != std::string::npos);
    CHECK(dumpBlock(slow.doc.blocks[0]) == dumpBlock(fast.doc.blocks[0]));
  }
}

TEST_CASE("aDroppedBehaviourStillTakesItsDependentsAndConstraintTermsWithIt") {
  // g0 refers to an unknown behaviour: the general path drops it, then g1 and g2 (tied to it in
  // a chain), and removes the constraint term on g0.
  const std::string text = kOpen +
                           "<speech id=\"s1\"><text>one <sync id=\"tm1\"/>two</text></speech>\n"
                           "<gesture id=\"g0\" lexeme=\"BEAT\" stroke=\"nobody:stroke\"/>\n"
                           "<gesture id=\"g1\" lexeme=\"BEAT\" stroke=\"g0:stroke\"/>\n"
                           "<gesture id=\"g2\" lexeme=\"BEAT\" stroke=\"g1:stroke\"/>\n"
                           "<gesture id=\"g3\" lexeme=\"BEAT\" stroke=\"s1:tm1\"/>\n"
                           "<constraint><synchronize><sync ref=\"g0:end\"/><sync ref=\"g3:end\"/></synchronize></constraint>\n"
                           "</bml>\n";
  Read r = read(text);
  REQUIRE(r.doc.blocks.size() == 1);
  const Block& b = r.doc.blocks[0];
  REQUIRE(b.behaviors.size() == 2);
  CHECK(b.behaviors[0].id == "s1");
  CHECK(b.behaviors[1].id == "g3");
  REQUIRE(b.constraints.size() == 1);
  REQUIRE(b.constraints[0].terms.size() == 1);
  CHECK(b.constraints[0].terms[0].behavior == "g3");
  REQUIRE(r.diags.size() == 4);
  CHECK(r.diags.items()[0].pos == SourcePos{3, 32});  // g0's stroke=
  CHECK(r.diags.items()[1].pos == SourcePos{4, 32});  // g1, dropped with g0
  CHECK(r.diags.items()[2].pos == SourcePos{5, 32});  // g2, dropped with g1
  CHECK(r.diags.items()[3].message.find("term removed") != std::string::npos);
}

TEST_CASE("speechTextIsNormalisedAndItsWordsCountedAsTheDefinitionsSay") {
  // Random texts of words, every kind of XML white space in runs, and markers anywhere
  // (between words and inside them): the text is normaliseSpace of the concatenated pieces,
  // and a marker's word_index the number of words begun before it.
  const std::string white[] = {" ", "  ", "\t", "\n", "\r\n", " \n\t ", ""};
  const std::string words[] = {"a", "word", "long-words-here", "x.", "caf\xC3\xA9", "1234567890123456789"};
  XorShift rng{0x9E3779B97F4A7C15ull};
  auto next = [&](uint64_t n) { return rng.next(n); };
  for (int k = 0; k < 300; ++k) {
    std::string xml, plain;
    std::vector<uint32_t> expected;
    int markers = 0;
    const size_t pieces = 1 + next(30);
    for (size_t p = 0; p < pieces; ++p) {
      std::string piece = next(3) == 0 ? white[next(7)] : words[next(6)];
      plain += piece;
      xml += piece;
      if (next(4) == 0) {
        expected.push_back(wordsBegun(plain));
        xml += "<sync id=\"m" + std::to_string(markers++) + "\"/>";
      }
    }
    checkSpeech(xml, plain, expected);
  }
}

TEST_CASE("longSpeechTextsOfSingleSpacedWordsAreNormalisedAndCountedAsShortOnesAre") {
  // Sixteen bytes of single-spaced words are copied whole (bml_speech.cpp): long texts of
  // them, with a run of other white space, a leading or trailing space or a marker now and
  // then, so that chunks start and end on every kind of byte.
  const std::string words[] = {"a", "to", "the", "word", "doctor,", "gentlemen", "yourselves", "caf\xC3\xA9"};
  const std::string rare[] = {"  ", "\t", "\n      ", " \n", "\r\n"};
  XorShift rng{0x2545F4914F6CDD1Dull};
  auto next = [&](uint64_t n) { return rng.next(n); };
  for (int k = 0; k < 200; ++k) {
    std::string xml, plain;
    std::vector<uint32_t> expected;
    int markers = 0;
    if (next(4) == 0) plain += " ", xml += " ";
    const size_t count = 1 + next(120);
    for (size_t w = 0; w < count; ++w) {
      const std::string piece = words[next(8)] + (next(10) == 0 ? rare[next(5)] : std::string(" "));
      size_t cut = next(6) == 0 ? next(piece.size() + 1) : piece.size();  // a marker inside, maybe
      while (cut < piece.size() && (static_cast<unsigned char>(piece[cut]) & 0xC0) == 0x80) ++cut;  // not inside é
      for (size_t part = 0; part < 2; ++part) {
        const std::string text = part == 0 ? piece.substr(0, cut) : piece.substr(cut);
        plain += text;
        xml += text;
        if (part == 0 && cut < piece.size()) {
          expected.push_back(wordsBegun(plain));
          xml += "<sync id=\"m" + std::to_string(markers++) + "\"/>";
        }
      }
    }
    checkSpeech(xml, plain, expected);
  }
}

TEST_CASE("everyBehaviourElementNameMapsToItsTypeAndNoOtherNameDoes") {
  for (int i = 0; i < kBehaviorTypeCount; ++i) {
    const auto type = static_cast<BehaviorType>(i);
    CHECK(behaviorTypeFromName(behaviorTypeName(type)) == type);
  }
  for (const char* name : {"", "h", "hea", "heads", "Head", "speec", "gazeshift", "faceLexemes", "waitt", "posturE",
                           "headDirectionShif", "headDirectionShiftX"})
    CHECK_FALSE(behaviorTypeFromName(name).has_value());
}

TEST_CASE("positionsOfBehavioursBindingsAndMarkersAreTheirOffsetsLineAndColumn") {
  // Elements on one line and spread over several, with CRLF line ends and UTF-8 before them on
  // the line: the positions found without a search must be those of the plain definition.
  const std::string text = "<bml xmlns=\"http://www.bml-initiative.org/bml/bml-1.0\" id=\"b1\">\r\n"
                           "<!-- \xC3\xA9t\xC3\xA9 --><speech id=\"s1\"><text>a <sync id=\"tm1\"/>b</text></speech>"
                           "<gesture id=\"g1\" lexeme=\"BEAT\"\r\n   stroke=\"s1:tm1\"/>\r\n"
                           "<head id=\"h1\" lexeme=\"NOD\" stroke=\"g1:stroke\"/></bml>\r\n";
  auto expected = [&](std::string_view needle) {
    const size_t offset = text.find(needle);
    REQUIRE(offset != std::string::npos);
    SourcePos p{1, 1};
    for (size_t i = 0; i < offset; ++i) {
      if (text[i] == '\n') p = {p.line + 1, 1};
      else if ((static_cast<unsigned char>(text[i]) & 0xC0) != 0x80) p.column++;
    }
    return p;
  };
  Read r = read(text);
  REQUIRE(r.diags.size() == 0);
  REQUIRE(r.doc.blocks.size() == 1);
  const Block& b = r.doc.blocks[0];
  REQUIRE(b.behaviors.size() == 3);
  CHECK(b.pos == expected("<bml"));
  CHECK(b.behaviors[0].pos == expected("<speech"));
  REQUIRE(b.behaviors[0].markers.size() == 1);
  CHECK(b.behaviors[0].markers[0].pos == expected("<sync"));
  CHECK(b.behaviors[1].pos == expected("<gesture"));
  REQUIRE(b.behaviors[1].syncs.size() == 1);
  CHECK(b.behaviors[1].syncs[0].pos == expected("stroke=\"s1"));
  CHECK(b.behaviors[2].pos == expected("<head"));
  REQUIRE(b.behaviors[2].syncs.size() == 1);
  CHECK(b.behaviors[2].syncs[0].pos == expected("stroke=\"g1"));
}

TEST_CASE("attributesWrittenWithSpacesAroundTheirEqualsSignReadAsTightlyWrittenOnes") {
  // The attribute scan takes a name's length from where its value starts when nothing lies
  // between them but "=\""; with white space there it measures the name. Same block either way,
  // positions aside (the spaces move the attributes), and no diagnostic.
  const std::string tight =
      kOpen + "<speech id=\"s1\"><text>a <sync id=\"tm1\"/>b</text></speech>\n"
              "<gesture id=\"g1\" lexeme=\"BEAT\" mode=\"LEFT_HAND\" stroke=\"s1:tm1\" relax=\"s1:end\"/>\n"
              "<gaze id=\"z1\" target=\"cam\" influence=\"HEAD\" start=\"0\"/>\n</bml>\n";
  for (const std::string& eq : {std::string(" ="), std::string("= "), std::string(" = "), std::string("\n=\t")}) {
    std::string spaced;
    for (const char c : tight) {
      if (c == '=') spaced += eq;
      else spaced += c;
    }
    CAPTURE(spaced);
    const Read a = read(tight), b = read(spaced);
    CHECK(a.diags.size() == 0);
    CHECK(b.diags.size() == 0);
    REQUIRE(a.doc.blocks.size() == 1);
    REQUIRE(b.doc.blocks.size() == 1);
    const auto withoutPositions = [](std::string dump) {
      for (size_t at = dump.find('@'); at != std::string::npos; at = dump.find('@', at + 1)) {
        size_t end = at + 1;
        while (end < dump.size() && (std::isdigit(static_cast<unsigned char>(dump[end])) || dump[end] == ':')) ++end;
        dump.erase(at + 1, end - at - 1);
      }
      return dump;
    };
    CHECK(withoutPositions(dumpBlock(a.doc.blocks[0])) == withoutPositions(dumpBlock(b.doc.blocks[0])));
    CHECK(b.doc.blocks[0].behaviors.size() == 3);
  }
}

}  // TEST_SUITE
