// The document scan under every reader (markup/detail/line_index.cpp, xml_source.cpp): NUL and
// UTF-8 checks, the depth limit, line:column positions and the '&' / '\r' that decide pugixml's
// options, checked against their plain definitions wherever a bad byte or a marker falls relative
// to the scan's chunks.
#include <doctest/doctest.h>

#include <string>
#include <vector>

#include "markup/detail/xml_source.h"
#include "markup/reader.h"

namespace {

using anima::markup::Diagnostics;
using anima::markup::ReadOptions;
using anima::markup::SourcePos;

// Line and column of a byte offset as DESIGN.md defines them: 1-based, columns in code points.
SourcePos expectedPos(const std::string& text, size_t offset) {
  SourcePos pos{1, 1};
  for (size_t i = 0; i < offset; ++i) {
    if (text[i] == '\n') {
      pos.line++;
      pos.column = 1;
    } else if ((static_cast<unsigned char>(text[i]) & 0xC0) != 0x80) {
      pos.column++;
    }
  }
  return pos;
}

Diagnostics read(const std::string& text) {
  Diagnostics diags;
  ReadOptions options;
  options.file = "scan.bml";
  anima::markup::readDocument(text, options, diags);
  return diags;
}

const std::string kHead = "<bml xmlns=\"http://www.bml-initiative.org/bml/bml-1.0\" id=\"b\">\n";

}  // namespace

TEST_SUITE("markup") {

TEST_CASE("aBadByteIsReportedAtItsOwnLineAndColumnWhereverItFallsInTheScan") {
  // Prefixes of every length mod 16, with and without a non-ASCII character before the bad byte.
  for (const std::string& bad : {std::string(1, '\0'), std::string("\xC3"), std::string("\xC0\xAF"),
                                std::string("\xED\xA0\x80"), std::string("\xF4\x90\x80\x80"), std::string("\x80")}) {
    for (const bool utf8_before : {false, true}) {
      for (size_t pad = 0; pad < 40; ++pad) {
        std::string text = kHead + "  <!-- " + (utf8_before ? "caf\xC3\xA9 " : "") + std::string(pad, 'x') +
                           "\n" + std::string(pad % 7, ' ');
        const size_t offset = text.size();
        text += bad + " -->\n</bml>\n";
        Diagnostics diags = read(text);
        REQUIRE(diags.size() == 1);
        CHECK(diags.items()[0].code == "PARSING_FAILURE");
        CHECK(diags.items()[0].message == (bad[0] == '\0' ? "NUL byte in document" : "invalid UTF-8 sequence"));
        CHECK(diags.items()[0].pos == expectedPos(text, offset));
      }
    }
  }
}

TEST_CASE("aUtf8SequenceThatCrossesTheScansChunksIsAccepted") {
  for (size_t pad = 0; pad < 20; ++pad) {
    std::string text = kHead + std::string(pad, ' ') + "<!-- \xE2\x82\xAC\xF0\x9F\x98\x80 -->\n</bml>\n";
    CHECK(read(text).size() == 0);
  }
}

TEST_CASE("positionsOnLinesWithNonAsciiTextCountCodePoints") {
  // The error points at the second behaviour's `<`, after UTF-8 on the same line; columns count
  // code points, so the multi-byte characters count once each.
  for (size_t pad = 0; pad < 20; ++pad) {
    std::string text = kHead + std::string(pad, ' ') + "<!-- \xC3\xA9\xE2\x82\xAC --><head id=\"h\" lexeme=\"NOD\"/>";
    const size_t offset = text.size();
    text += "<head lexeme=\"NOD\"/>\n</bml>\n";
    Diagnostics diags = read(text);
    REQUIRE(diags.size() == 1);
    CHECK(diags.items()[0].pos == expectedPos(text, offset));
  }
}

TEST_CASE("manyPositionsOnOneLongNonAsciiLineCountOnFromTheLastOne") {
  // Every behaviour on one line after UTF-8 text, each with an unknown attribute (one warning
  // each): the columns, counted on from the previous position, match the plain definition; so
  // does the block's own unknown attribute, before them on the line.
  std::string text = "<bml xmlns=\"http://www.bml-initiative.org/bml/bml-1.0\" id=\"b\" \xE2\x82\xAC=\"1\">";
  std::vector<size_t> offsets;
  for (int i = 0; i < 200; ++i) {
    text += "\xC3\xA9\xE2\x82\xAC <head id=\"h" + std::to_string(i) + "\" lexeme=\"NOD\" ";
    offsets.push_back(text.size());
    text += "wobble=\"1\"/>";
  }
  text += "</bml>\n";
  Diagnostics diags = read(text);
  size_t checked = 0;
  const size_t block_attribute = text.find("\xE2\x82\xAC=");
  for (const auto& d : diags.items()) {
    if (d.code != "UNKNOWN_ATTRIBUTE") continue;
    if (d.message.find("wobble") == std::string::npos) {
      CHECK(d.pos == expectedPos(text, block_attribute));
      continue;
    }
    REQUIRE(checked < offsets.size());
    CHECK(d.pos == expectedPos(text, offsets[checked]));
    ++checked;
  }
  CHECK(checked == offsets.size());
}

TEST_CASE("theDepthLimitCountsNestingNotElements") {
  // More than kMaxDepth (256) elements side by side: fine.
  std::string flat = kHead;
  for (int i = 0; i < 300; ++i) flat += "<head id=\"h" + std::to_string(i) + "\" lexeme=\"NOD\"/>\n";
  flat += "</bml>\n";
  CHECK(read(flat).size() == 0);

  // 256 nested below the root: fine; one more is reported at the element that holds it.
  auto nested = [](int depth) {
    std::string text = "<bml xmlns=\"http://www.bml-initiative.org/bml/bml-1.0\" id=\"b\">";
    for (int i = 0; i < depth; ++i) text += "\n<x:e xmlns:x=\"urn:x\">";
    for (int i = 0; i < depth; ++i) text += "</x:e>";
    return text + "</bml>\n";
  };
  Diagnostics ok = read(nested(255));
  for (const auto& d : ok.items()) CHECK(d.message.find("nested deeper") == std::string::npos);
  Diagnostics deep = read(nested(257));
  REQUIRE(deep.size() == 1);
  CHECK(deep.items()[0].message == "document nested deeper than 256 elements");
  CHECK(deep.items()[0].pos.line == 257);
  CHECK(deep.items()[0].pos.column == 1);
}

TEST_CASE("whiteSpaceTextNestedTooDeepIsRejectedWhicheverWayTheDocumentIsParsed") {
  // Text is a level of nesting, white space alone too: below 256 nested elements it is one too
  // many, behind a comment (parsed with white-space-only text) or not (the fast path, which
  // keeps it in a document that the depth check walks).
  std::string text = kHead;
  for (int i = 0; i < 256; ++i) text += "<x:e xmlns:x=\"urn:x\">";
  text += " \n\t ";
  for (int i = 0; i < 256; ++i) text += "</x:e>";
  text += "</bml>\n";
  for (const std::string& prefix : {std::string(), std::string("<!---->")}) {
    Diagnostics deep = read(prefix + text);
    REQUIRE(deep.size() == 1);
    CHECK(deep.items()[0].message == "document nested deeper than 256 elements");
  }
}

TEST_CASE("theShortestDocumentNestedTooDeepIsStillRejected") {
  // Shorter documents skip the depth check (kMinTooDeepBytes): this one, the root and 256
  // elements with content around one character, is exactly that long and must fail it.
  std::string text;
  for (int i = 0; i <= 256; ++i) text += "<a>";
  text += "x";
  for (int i = 0; i <= 256; ++i) text += "</a>";
  REQUIRE(text.size() == anima::markup::detail::kMinTooDeepBytes);
  Diagnostics deep = read(text);
  REQUIRE(deep.size() == 1);
  CHECK(deep.items()[0].message == "document nested deeper than 256 elements");
  // One level less nests 256 deep, which is allowed, whatever the length.
  std::string shallow;
  for (int i = 0; i < 256; ++i) shallow += "<a>";
  shallow += "x";
  for (int i = 0; i < 256; ++i) shallow += "</a>";
  Diagnostics ok = read(shallow);
  for (const auto& d : ok.items()) CHECK(d.message.find("nested deeper") == std::string::npos);
}

TEST_CASE("anEntityOrCarriageReturnIsDecodedWhereverItFallsInTheScan") {
  // The scan picks parse_escapes and parse_eol only for a text with a '&' or a '\r': one of
  // them anywhere (the 64- and 16-byte steps, the masked tail, after a non-ASCII chunk) is
  // still decoded. characterId is kept as written, so it shows both; the unknown attribute on
  // the next line shows that the lines there are still counted.
  for (const bool utf8_before : {false, true}) {
    for (size_t pad = 0; pad < 140; ++pad) {
      for (const bool cr : {false, true}) {
        const std::string fill = std::string(utf8_before ? "caf\xC3\xA9" : "") + std::string(pad, 'x');
        std::string text = "<bml xmlns=\"http://www.bml-initiative.org/bml/bml-1.0\" id=\"b\" characterId=\"" + fill +
                           (cr ? "a\r\nb" : "a&amp;b") + "\"\n ";
        const size_t unknown = text.size();
        text += "u=\"1\"/>";
        Diagnostics diags;
        ReadOptions options;
        options.file = "scan.bml";
        const anima::markup::Document doc = anima::markup::readDocument(text, options, diags);
        CAPTURE(text);
        REQUIRE(doc.blocks.size() == 1);
        CHECK(doc.blocks[0].character == fill + (cr ? "a b" : "a&b"));
        REQUIRE(diags.size() == 1);
        CHECK(diags.items()[0].code == "UNKNOWN_ATTRIBUTE");
        CHECK(diags.items()[0].pos == expectedPos(text, unknown));
      }
    }
  }
}

TEST_CASE("tabsAndNewlinesInAttributeValuesReadAsSpacesWhicheverWayTheDocumentIsParsed") {
  // A <bml> root with neither '&' nor '\r' has its tabs and newlines made spaces before
  // parsing; a comment before the root, a '&' or a '\r' takes pugixml's own conversion. Every
  // way, characterId (kept as written) shows the value pugixml's parse_wconv_attribute gives.
  struct Case {
    std::string value, expected;
  };
  for (const Case& c : {Case{"a\tb\nc", "a b c"}, Case{"\t\ta \n", "  a  "}, Case{"a\r\nb\rc", "a b c"},
                        Case{"a&#9;b\tc", "a\tb c"}, Case{"a&amp;\nb", "a& b"}}) {
    for (const std::string prefix : {"", "<?xml version=\"1.0\"?>\n", "<!-- x -->", "\t\n"}) {
      const std::string text = prefix + "<bml\txmlns=\"http://www.bml-initiative.org/bml/bml-1.0\"\nid=\"b\" characterId=\"" +
                               c.value + "\">\n\t<gaze\tid=\"z1\"\ttarget=\"cam\tera\"/>\n</bml>\n";
      Diagnostics diags;
      ReadOptions options;
      options.file = "scan.bml";
      const anima::markup::Document doc = anima::markup::readDocument(text, options, diags);
      CAPTURE(text);
      CHECK(diags.size() == 0);
      REQUIRE(doc.blocks.size() == 1);
      CHECK(doc.blocks[0].character == c.expected);
      REQUIRE(doc.blocks[0].behaviors.size() == 1);
      const anima::markup::Param* target = doc.blocks[0].behaviors[0].param("target");
      REQUIRE(target != nullptr);
      CHECK(target->text == "cam era");
    }
  }
}

TEST_CASE("aMalformedDocumentIsReportedAlikeWhicheverWayItIsParsed") {
  // The same malformed second line after a <bml> root (parsed with its tabs and newlines made
  // spaces, then again as any document) and after a comment (parsed as any document).
  for (const std::string line : {"<gaze id=\"z1\ttarget=\"x\"/>", "<gaze id=\"z1\"\n/>\t</bml>", "<a\tb></a\n>",
                                 "<gaze id=\"\n", "</bml\t>extra<"}) {
    const std::string body = "<bml xmlns=\"http://www.bml-initiative.org/bml/bml-1.0\" id=\"b\">\n" + line + "\n";
    const Diagnostics fast = read(body), general = read("<!---->\n" + body);
    CAPTURE(line);
    REQUIRE(fast.size() == 1);
    REQUIRE(general.size() == 1);
    CHECK(fast.items()[0].message == general.items()[0].message);
    CHECK(fast.items()[0].pos.line + 1 == general.items()[0].pos.line);
    CHECK(fast.items()[0].pos.column == general.items()[0].pos.column);
  }
}

TEST_CASE("everyOffsetOfAnAsciiTextHasItsLineAndColumnInAnyOrderOfAsking") {
  // The index answers a position on the line last found or the next without a search, reading
  // two sentinels past the last line start: texts of around the index's inline room of line
  // starts (64) and empty last lines exercise the ends; offsets go forwards, backwards and by
  // jumps, the text's end included.
  for (const size_t lines : {size_t{1}, size_t{2}, size_t{62}, size_t{63}, size_t{64}, size_t{65}, size_t{130}}) {
    for (const bool newline_at_end : {false, true}) {
      std::string text;
      for (size_t l = 0; l < lines; ++l) {
        if (l > 0) text += '\n';
        text += std::string(l % 5, 'x');
      }
      if (newline_at_end) text += '\n';
      anima::markup::detail::LineIndex index;
      index.build(text);
      std::vector<size_t> order;
      for (size_t o = 0; o <= text.size(); ++o) order.push_back(o);
      for (size_t o = text.size() + 1; o-- > 0;) order.push_back(o);
      for (size_t o = 0; o <= text.size(); o += 7) order.push_back((o * 31) % (text.size() + 1));
      for (const size_t o : order) {
        CAPTURE(lines);
        CAPTURE(o);
        CHECK(index.at(o) == expectedPos(text, o));
      }
      CHECK(index.at(text.size() + 3) == expectedPos(text, text.size()));  // past the end: the end
    }
  }
}

}  // TEST_SUITE
