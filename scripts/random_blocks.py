#!/usr/bin/env python3
"""Writes random BML blocks (r0.bml ... into a folder) for comparing two builds' schedules.

Each block has a speech with up to five markers and one to six behaviours (gesture, head, gaze,
face lexeme, posture) whose sync points are tied at random to markers, to other behaviours'
start or end (with offsets) or to bare times: feasible blocks and conflicting ones alike.

  python3 scripts/random_blocks.py /tmp/rnd [count] [seed]
  for f in /tmp/rnd/*.bml; do cmp -s <(old/anima schedule $f 2>&1) <(build/anima schedule $f 2>&1) || echo $f; done
"""
import os
import random
import sys

NS = 'http://www.bml-initiative.org/bml/bml-1.0'
TYPES = [('gesture', 'BEAT', ['start', 'ready', 'strokeStart', 'stroke', 'strokeEnd', 'relax', 'end']),
         ('head', 'NOD', ['start', 'ready', 'strokeStart', 'stroke', 'strokeEnd', 'relax', 'end']),
         ('gaze', None, ['start', 'ready', 'relax', 'end']),
         ('faceLexeme', 'RAISE_BROWS', ['start', 'attackPeak', 'relax', 'end']),
         ('posture', None, ['start', 'ready', 'relax', 'end'])]
WORDS = ['hello', 'world,', 'this', 'is', 'a', 'sentence.', 'with', 'many', 'syllables', 'ok']


def block(rng):
    words = [rng.choice(WORDS) for _ in range(rng.randint(3, 25))]
    at = set(rng.sample(range(len(words)), min(rng.randint(1, 5), len(words))))
    text, markers = '', []
    for i, w in enumerate(words):
        if i in at:
            text += f'<sync id="tm{len(markers)}"/>'
            markers.append(f'tm{len(markers)}')
        text += w + ' '
    parts, ids = [f'<speech id="s1"><text>{text}</text></speech>'], []
    for b in range(rng.randint(1, 6)):
        kind, lexeme, syncs = rng.choice(TYPES)
        bid = f'b{b}'
        if kind == 'posture':
            parts.append(f'<posture id="{bid}"><stance type="STANDING"/></posture>')
            ids.append(bid)
            continue
        attrs = f' id="{bid}"' + (f' lexeme="{lexeme}"' if lexeme else '') + (' target="camera"' if kind == 'gaze' else '')
        used = sorted(rng.sample(syncs, rng.randint(0, 2)), key=syncs.index)
        for s in used:
            r = rng.random()
            if r < 0.6:
                v = f's1:{rng.choice(markers)}'
            elif r < 0.8 and ids:
                v = f'{rng.choice(ids)}:{rng.choice(["start", "end"])}'
            else:
                v = f'{round(rng.uniform(0, 3), 2)}'
            if rng.random() < 0.3 and not v[0].isdigit():
                v += f' + {round(rng.uniform(0, 0.5), 2)}'
            attrs += f' {s}="{v}"'
        parts.append(f'<{kind}{attrs}/>')
        ids.append(bid)
    return f'<bml xmlns="{NS}" id="bml1" characterId="c">' + '\n'.join(parts) + '</bml>\n'


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else '/tmp/rnd'
    count = int(sys.argv[2]) if len(sys.argv) > 2 else 300
    rng = random.Random(int(sys.argv[3]) if len(sys.argv) > 3 else 7)
    os.makedirs(out, exist_ok=True)
    for n in range(count):
        with open(os.path.join(out, f'r{n}.bml'), 'w') as f:
            f.write(block(rng))


if __name__ == '__main__':
    main()
