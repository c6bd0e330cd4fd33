// Size limits that keep memory and time bounded on hostile input (DESIGN.md, Hostile input).
#include <doctest/doctest.h>

#include <string>

#include "markup/reader.h"

TEST_SUITE("markup") {

TEST_CASE("blockWithTooManyElementsKeepsTheFirst50000AndReportsOnce") {
  std::string doc = "<bml xmlns=\"http://www.bml-initiative.org/bml/bml-1.0\" id=\"b\">\n";
  for (int i = 0; i < 50010; ++i) doc += "<head id=\"h" + std::to_string(i) + "\" lexeme=\"NOD\"/>\n";
  doc += "</bml>\n";
  anima::markup::Diagnostics diags;
  anima::markup::ReadOptions options;
  options.file = "big.bml";
  auto result = anima::markup::readDocument(doc, options, diags);
  REQUIRE(result.blocks.size() == 1);
  CHECK(result.blocks[0].behaviors.size() == 50000);
  REQUIRE(diags.size() == 1);
  CHECK(diags.items()[0].code == "PARSING_FAILURE");
  CHECK(diags.items()[0].pos.line == 50002);  // the 50001st element
}

}  // TEST_SUITE
