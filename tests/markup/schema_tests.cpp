// The XSDs in schemas/ against every example and conformance file, with xmllint (libxml2-utils):
// valid files must validate, the deliberately invalid ones must fail. Only BML 1.0 files
// (realizertester/bml-1/, openbmlparser/) are checked against bml-1.0.xsd; the draft and Vienna
// dialects have no namespace and no schema (conformance/README.md section 4).
#include <doctest/doctest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "lang_timing.h"

namespace fs = std::filesystem;
using namespace anima::markup;

namespace {

const std::string kSource = ANIMA_SOURCE_DIR;
const std::string kConformance = std::string(ANIMA_TEST_DATA) + "/conformance";

bool haveXmllint() { return std::system("xmllint --version > /dev/null 2>&1") == 0; }

bool validates(const std::string& schema, const std::string& file) {
  std::string cmd = "xmllint --noout --nonet --schema '" + kSource + "/schemas/" + schema + "' '" + file +
                    "' > /dev/null 2>&1";
  return std::system(cmd.c_str()) == 0;
}

// The schema for a document, from its root element (and, for BML, its namespace).
std::string schemaFor(const std::string& path) {
  std::string bytes = testing::readFile(path);
  switch (detectLanguage(bytes)) {
    case Language::Bml:
      return bytes.find("http://www.bml-initiative.org/bml/bml-1.0") != std::string::npos ? "bml-1.0.xsd" : "";
    case Language::Fml: return "fml.xsd";
    case Language::Vhml: return "vhml.xsd";
    case Language::Mpml: return "mpml.xsd";
    case Language::Mpml3d: return "mpml3d.xsd";
    case Language::Unknown: break;
  }
  // Not well-formed: still try the schema its folder implies, so the failure is checked.
  if (path.find("/bml/") != std::string::npos) return "bml-1.0.xsd";
  return "";
}

std::vector<std::string> filesUnder(const std::string& dir) {
  std::vector<std::string> out;
  if (!fs::exists(dir)) return out;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    std::string ext = e.path().extension().string();
    if (ext == ".md" || ext == ".txt") continue;
    out.push_back(e.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

bool isInvalidByDesign(const std::string& path) {
  static const char* kInvalid[] = {
      "/openbmlparser/testinvalidxml.xml",           // not well-formed
      "/openbmlparser/testinvalidxml2.xml",          // nod1:relax:2: only stroke takes an iteration
      "/openbmlparser/testnod_unknownattributes.xml",  // undeclared prefix: not namespace-well-formed
      "/bml-1/core/bmlnoid.xml",                     // <bml> without the required id
      "/fml/11_invalid_cases.fml",                   // value 150 outside -100..100, hdmv type spin
      "/mpml/05_bad_calls.mpml",                     // an unbalanced call, an empty Action
  };
  for (const char* s : kInvalid)
    if (path.size() >= std::strlen(s) && path.compare(path.size() - std::strlen(s), std::strlen(s), s) == 0) return true;
  return false;
}

void checkFolder(const std::string& dir, size_t min_files) {
  if (!haveXmllint()) {
    MESSAGE("xmllint not found; schema checks skipped");
    return;
  }
  std::vector<std::string> files = filesUnder(dir);
  CHECK(files.size() >= min_files);
  for (const auto& f : files) {
    std::string schema = schemaFor(f);
    if (schema.empty()) continue;
    bool ok = validates(schema, f);
    if (isInvalidByDesign(f)) CHECK_MESSAGE(!ok, f << " should fail " << schema);
    else CHECK_MESSAGE(ok, f << " should validate against " << schema);
  }
}

}  // namespace

TEST_SUITE("markup") {

TEST_CASE("schema bml-1.0.xsd: BML 1.0 tester files validate, the broken ones fail") {
  checkFolder(kConformance + "/bml/realizertester/bml-1", 50);
}

TEST_CASE("schema bml-1.0.xsd: OpenBMLParser files validate, the broken ones fail") {
  checkFolder(kConformance + "/bml/openbmlparser", 50);
}

TEST_CASE("schema fml.xsd: FML conformance files") { checkFolder(kConformance + "/fml", 6); }

TEST_CASE("schema vhml.xsd: VHML conformance files") { checkFolder(kConformance + "/vhml", 5); }

TEST_CASE("schema mpml.xsd and mpml3d.xsd: MPML conformance files") { checkFolder(kConformance + "/mpml", 4); }

TEST_CASE("schema: every example validates against its language's schema") {
  checkFolder(kSource + "/examples", 3);
}

TEST_CASE("schema: the core extensions schema checks ext:faceFacs inside a BML block") {
  if (!haveXmllint()) return;
  // Under the build tree, not the shared temporary directory: two builds test side by side.
  fs::path dir = fs::path(ANIMA_BINARY_DIR) / "anima_schema_tests";
  fs::create_directories(dir);
  auto write = [&](const char* name, const char* text) {
    std::string p = (dir / name).string();
    FILE* f = std::fopen(p.c_str(), "wb");
    REQUIRE(f);
    std::fputs(text, f);
    std::fclose(f);
    return p;
  };
  std::string good = write("ext_good.xml",
                           "<bml xmlns=\"http://www.bml-initiative.org/bml/bml-1.0\" "
                           "xmlns:ext=\"http://www.bml-initiative.org/bml/coreextensions-1.0\" id=\"b\">"
                           "<ext:faceFacs id=\"f\" au=\"12\" side=\"LEFT\"/></bml>");
  std::string bad = write("ext_bad.xml",
                          "<bml xmlns=\"http://www.bml-initiative.org/bml/bml-1.0\" "
                          "xmlns:ext=\"http://www.bml-initiative.org/bml/coreextensions-1.0\" id=\"b\">"
                          "<ext:faceFacs id=\"f\" au=\"twelve\"/></bml>");
  CHECK(validates("bml-1.0.xsd", good));
  CHECK_FALSE(validates("bml-1.0.xsd", bad));
}

}  // TEST_SUITE
