// The text speech model's plans must not drift (issue 16: `--tts text` gives the plans it gave
// before Flite became the default, byte for byte). For every document of
// tests/golden/schedule/DOCUMENTS, `anima schedule --tts text` and `anima perform --tts text`
// (run in tests/data, standard output then "exit N") must equal NAME.schedule.json and
// NAME.feedback.txt, which scripts/refresh_goldens.sh writes. The goldens were first written by
// the binary of ee9f5ab, when the text model was the only one.
#include <doctest/doctest.h>

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "harness.h"

namespace fs = std::filesystem;
using anima::test::readAll;
using anima::test::runAnima;

namespace {

const fs::path kGoldenDir = fs::path(ANIMA_SOURCE_DIR) / "tests" / "golden" / "schedule";

std::vector<std::string> goldenDocuments() {
  std::vector<std::string> docs;
  std::istringstream in(readAll((kGoldenDir / "DOCUMENTS").string()));
  std::string line;
  while (std::getline(in, line))
    if (!line.empty() && line[0] != '#') docs.push_back(line);
  return docs;
}

// "line N: want ... / got ..." for the first line where the texts differ.
std::string firstDifference(const std::string& want, const std::string& got) {
  std::istringstream a(want), b(got);
  std::string la, lb;
  for (int line = 1;; ++line) {
    const bool more_a = static_cast<bool>(std::getline(a, la)), more_b = static_cast<bool>(std::getline(b, lb));
    if (!more_a && !more_b) return "the same lines, different bytes";
    if (la != lb || more_a != more_b)
      return "line " + std::to_string(line) + ":\n  golden: " + (more_a ? la : "(end)") + "\n  now:    " + (more_b ? lb : "(end)");
  }
}

}  // namespace

TEST_SUITE("cli") {
  TEST_CASE("textSpeechModelPlansAndFeedbackEqualTheirGoldensByteForByte") {
    const std::vector<std::string> docs = goldenDocuments();
    REQUIRE(docs.size() >= 100);
    size_t differing = 0;
    for (const std::string& doc : docs) {
      std::string name = doc;
      for (size_t p = name.find('/'); p != std::string::npos; p = name.find('/', p + 2)) name.replace(p, 1, "__");
      for (const auto& [command, suffix] : {std::pair{"schedule", ".schedule.json"}, std::pair{"perform", ".feedback.txt"}}) {
        const fs::path golden = kGoldenDir / (name + suffix);
        REQUIRE_MESSAGE(fs::exists(golden), golden.string() << " is missing: run scripts/refresh_goldens.sh");
        const anima::test::RunResult r = runAnima(std::string(command) + " --tts text '" + doc + "'");
        const std::string got = r.out + "exit " + std::to_string(r.status) + "\n";
        const std::string want = readAll(golden.string());
        if (got == want) continue;
        ++differing;
        FAIL_CHECK("anima " << std::string(command) << " --tts text " << doc << " differs from " << golden.filename().string() << ", "
                            << firstDifference(want, got));
      }
    }
    CHECK_MESSAGE(differing == 0, differing << " outputs moved; if intended, scripts/refresh_goldens.sh and say why");
  }
}
