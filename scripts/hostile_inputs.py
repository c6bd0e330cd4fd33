#!/usr/bin/env python3
"""Writes the large hostile BML inputs of docs/BENCHMARKS.md into a folder (default: /tmp).

  big_chain.bml  one block, ~50 MB: 800,000 gestures, each starting 0.1 s after the previous ends
  big_flat.bml   one block, ~54 MB: 1,200,000 independent head nods
  big_text.bml   one block, ~52 MB: a single speech of 8 million words

Check them with:  /usr/bin/time -f "%e s %M KB" ./build/anima check /tmp/big_chain.bml
"""
import os
import sys

NS = 'http://www.bml-initiative.org/bml/bml-1.0'


def write(path, parts):
    with open(path, 'w') as f:
        f.write('\n'.join(parts))


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else '/tmp'
    parts, size, n = [f'<bml xmlns="{NS}" id="big">'], 0, 0
    while size < 50_000_000:
        s = ('<gesture id="g0" lexeme="BEAT"/>' if n == 0 else
             f'<gesture id="g{n}" lexeme="BEAT" start="g{n - 1}:end+0.1"/>')
        parts.append(s)
        size += len(s)
        n += 1
    parts.append('</bml>')
    write(os.path.join(out, 'big_chain.bml'), parts)
    write(os.path.join(out, 'big_flat.bml'),
          [f'<bml xmlns="{NS}" id="flat">'] +
          [f'<head id="h{i}" lexeme="NOD" start="{i % 100}"/>' for i in range(1_200_000)] + ['</bml>'])
    with open(os.path.join(out, 'big_text.bml'), 'w') as f:
        f.write(f'<bml xmlns="{NS}" id="t"><speech id="s1"><text>' + 'hello world, ' * 4_000_000 +
                '</text></speech></bml>')


if __name__ == '__main__':
    main()
