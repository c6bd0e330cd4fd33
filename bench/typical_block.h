#pragma once
// The typical BML block of the front-end benchmarks (824 bytes with a one-digit n): speech
// with four markers, two beats on markers, a nod with two repetitions, a gaze, a face lexeme
// and a before-constraint. Block id "bml<n>".

#include <string>

namespace anima::bench {

inline std::string typicalBlock(int n) {
  std::string id = "bml" + std::to_string(n);
  std::string s =
      "<bml xmlns=\"http://www.bml-initiative.org/bml/bml-1.0\" id=\"" + id + "\" characterId=\"doctor\">\n"
      "  <speech id=\"s1\">\n"
      "    <text>Welcome <sync id=\"tm1\"/>ladies and <sync id=\"tm2\"/>gentlemen, to the humble abode\n"
      "      of the <sync id=\"tm3\"/>doctor. Please sit down and <sync id=\"tm4\"/>make yourselves at home.</text>\n"
      "  </speech>\n"
      "  <gesture id=\"g1\" lexeme=\"BEAT\" mode=\"RIGHT_HAND\" stroke=\"s1:tm1\"/>\n"
      "  <gesture id=\"g2\" lexeme=\"BEAT\" mode=\"LEFT_HAND\" stroke=\"s1:tm3\" relax=\"s1:tm4\"/>\n"
      "  <head id=\"h1\" lexeme=\"NOD\" repetition=\"2\" amount=\"0.4\" stroke=\"s1:tm2\"/>\n"
      "  <gaze id=\"z1\" target=\"camera\" influence=\"HEAD\" start=\"0\" ready=\"s1:tm1\" relax=\"s1:tm4\"/>\n"
      "  <faceLexeme id=\"f1\" lexeme=\"RAISE_BROWS\" amount=\"0.6\" start=\"s1:tm2\" end=\"s1:tm3+0.2\"/>\n"
      "  <constraint id=\"c1\">\n"
      "    <before ref=\"s1:end\"><sync ref=\"g2:end\"/></before>\n"
      "  </constraint>\n"
      "</bml>\n";
  return s;
}

}  // namespace anima::bench
