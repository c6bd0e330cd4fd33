#pragma once
// The viewer page `anima serve` answers `GET /` with: its HTML and its script bundle (three.js and
// @pixiv/three-vrm from npm, bundled at build time by viewer/build.mjs and compiled in).

#include <string_view>

namespace anima::viewer {

std::string_view indexHtml();
std::string_view viewerScript();  // JavaScript (an ES module)
// false when the build had no bundle (npm packages not installed): the page then says so.
bool bundled();

}  // namespace anima::viewer
