// The viewer's compiled-in page and bundle (viewer/embed_assets.cmake): the texts survive the trip
// through raw string chunks byte for byte, and a build without the bundle says how to get one.
#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "viewer/viewer_assets.h"

namespace {

std::string readFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

TEST_SUITE("viewer") {
  TEST_CASE("pageLoadsTheBundleFromTheSameServer") {
    const std::string_view html = anima::viewer::indexHtml();
    CHECK(html.substr(0, 15) == "<!doctype html>");
    CHECK(html.find(R"(<script type="module" src="/viewer.js"></script>)") != std::string_view::npos);
    CHECK(html.find("https://") == std::string_view::npos);  // nothing from elsewhere
  }

  TEST_CASE("embeddedBundleEqualsTheBuiltFileByteForByte") {
    const std::filesystem::path bundle = std::filesystem::path(ANIMA_BINARY_DIR) / "viewer/viewer.js";
    if (!anima::viewer::bundled()) {
      MESSAGE("no bundle in this build (viewer/node_modules missing): checking the page says so");
      CHECK(anima::viewer::viewerScript().empty());
      CHECK(anima::viewer::indexHtml().find("./scripts/setup.sh") != std::string_view::npos);
      return;
    }
    const std::string expected = readFile(bundle);
    REQUIRE(expected.size() > 100000);  // three.js is in it, more than one chunk
    CHECK(anima::viewer::viewerScript().size() == expected.size());
    CHECK(anima::viewer::viewerScript() == expected);
    CHECK(anima::viewer::indexHtml().find("ANIMA_NOT_BUNDLED") != std::string_view::npos);
  }
}
