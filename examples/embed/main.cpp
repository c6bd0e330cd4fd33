// A dialogue system's side of Anima: a realizer for one character, a block sent while another
// runs, the feedback heard through the callback, the pose read every frame.
//
//   embed            prints the feedback and, every half second, the head's rotation and the
//                    jaw's opening; exits 0 when both blocks reported their start and end.
#include <anima/anima.h>

#include <cmath>
#include <cstdio>
#include <string>

int main() {
  anima::RealizerConfig config;
  config.tts = "text";  // no voice needed here; "flite" speaks
  std::string error;
  auto realizer = anima::Realizer::create(config, &error);
  if (!realizer) {
    std::fprintf(stderr, "embed: %s\n", error.c_str());
    return 1;
  }
  int starts = 0, ends = 0;
  realizer->onFeedback([&](const anima::Feedback& f) {
    std::printf("%7.3f  %s\n", f.time_s, f.xml.c_str());
    if (f.xml.rfind("<blockProgress", 0) != 0) return;  // block start and end only
    if (f.xml.find(":start\"") != std::string::npos) ++starts;
    if (f.xml.find(":end\"") != std::string::npos) ++ends;
  });

  const anima::CharacterInfo who = realizer->character(0);
  int head = -1;
  for (size_t i = 0; i < who.bones.size(); ++i)
    if (who.bones[i] == "head") head = static_cast<int>(i);
  int jaw = -1, slot = 0;
  for (const auto& mesh : who.meshes)
    for (const auto& target : mesh.targets) {
      if (target == "jawOpen" && jaw < 0) jaw = slot;
      ++slot;
    }

  realizer->submit(R"(<bml xmlns="http://www.bml-initiative.org/bml/bml-1.0" id="greet">
      <speech id="s1"><text>Hello there, <sync id="w"/>nice to see you.</text></speech>
      <gesture id="g1" lexeme="WAVE" stroke="s1:w"/>
    </bml>)");

  anima::Pose pose;
  const double fps = 30.0;
  for (int frame = 1; frame <= static_cast<int>(6 * fps); ++frame) {
    const double t = frame / fps;
    if (frame == static_cast<int>(1.5 * fps)) {
      // While the greeting runs: a nod merged in, on the speech's clock.
      const auto r = realizer->submit(R"(<bml xmlns="http://www.bml-initiative.org/bml/bml-1.0" id="nod"
          composition="MERGE"><head id="h1" lexeme="NOD"/></bml>)");
      for (const auto& d : r.diagnostics) std::fprintf(stderr, "%s\n", d.c_str());
    }
    realizer->advanceTo(t);
    if (frame % 15 == 0 && realizer->pose(0, pose)) {
      const float* q = head >= 0 ? &pose.rotations[static_cast<size_t>(head) * 4] : nullptr;
      const double angle = q ? 2.0 * std::acos(std::fmin(1.0, std::fabs(q[3]))) * 180.0 / 3.14159265 : 0.0;
      std::printf("%7.3f  head rotation %.1f deg, jawOpen %.2f\n", pose.time_s, angle,
                  jaw >= 0 ? pose.morphs[static_cast<size_t>(jaw)] : 0.0f);
    }
  }
  std::printf("blocks started %d, ended %d, still busy: %s\n", starts, ends, realizer->busy() ? "yes" : "no");
  return starts == 2 && ends == 2 ? 0 : 1;
}
