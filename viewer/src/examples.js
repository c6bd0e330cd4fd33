// Blocks the markup box offers; the first is its initial text. Each is checked by
// `anima check` in the viewer's browser test, so that none of them stops reading as Anima evolves.

const ns = 'xmlns="http://www.bml-initiative.org/bml/bml-1.0"';

export const examples = [
  ['greeting: speech, wave, nod, smile', `<bml ${ns} id="bml1" characterId="anima">
  <speech id="s1"><text>Hello! <sync id="tm1"/>Welcome to Anima. Send me some markup
    and <sync id="tm2"/>watch what I do with it.</text></speech>
  <gesture id="g1" lexeme="WAVE" mode="RIGHT_HAND" stroke="s1:tm1"/>
  <faceLexeme id="f1" lexeme="RAISE_MOUTH_CORNERS" amount="0.6" start="s1:start" end="s1:tm2"/>
  <head id="h1" lexeme="NOD" stroke="s1:tm2"/>
  <gaze id="z1" target="camera" start="s1:start" end="s1:end"/>
</bml>`],
  ['beats on the stressed words', `<bml ${ns} id="bml1" characterId="anima">
  <speech id="s1"><text>This is <sync id="b1"/>important, and this <sync id="b2"/>matters
    even <sync id="b3"/>more.</text></speech>
  <gesture id="g1" lexeme="BEAT" mode="RIGHT_HAND" stroke="s1:b1"/>
  <gesture id="g2" lexeme="BEAT" mode="RIGHT_HAND" stroke="s1:b2"/>
  <gesture id="g3" lexeme="CONTRAST" mode="BOTH_HANDS" stroke="s1:b3"/>
  <head id="h1" lexeme="NOD" stroke="s1:b3"/>
</bml>`],
  ['a long held stroke', `<bml ${ns} id="bml1" characterId="anima">
  <gesture id="g1" lexeme="BEAT" mode="RIGHT_HAND" start="0.5" strokeStart="1" strokeEnd="5" end="6"/>
</bml>`],
  ['replace whatever runs: a shrug', `<bml ${ns} id="bml1" characterId="anima" composition="REPLACE">
  <gesture id="g1" lexeme="SHRUG" mode="BOTH_HANDS"/>
  <head id="h1" lexeme="TILT"/>
  <speech id="s1"><text>Never mind.</text></speech>
</bml>`],
  ['append after the running block', `<bml ${ns} id="bml1" characterId="anima" composition="APPEND">
  <gesture id="g1" lexeme="OPEN" mode="BOTH_HANDS" stroke="s1:start+0.4"/>
  <speech id="s1"><text>And one more thing.</text></speech>
</bml>`],
];
