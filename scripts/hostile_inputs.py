#!/usr/bin/env python3
"""Writes the large hostile BML inputs of docs/BENCHMARKS.md into a folder (default: /tmp).

  big_chain.bml  one block, ~50 MB: 800,000 gestures, each starting 0.1 s after the previous ends
  big_flat.bml   one block, ~54 MB: 1,200,000 independent head nods
  big_text.bml   one block, ~52 MB: a single speech of 8 million words
  long_line.bml  one block on a single 2 MB line of non-ASCII text: 40,000 nods, each with an
                 unknown attribute (a warning, with its column, for each)
  conflicts.bml  one block: a speech of 3,000 markers and 9,000 behaviours in 3,000 timing
                 conflicts of three kinds (stroke and relax on one marker; start and end on
                 another behaviour's end and start; a before-constraint against a reference)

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
    n = 1000
    words = ' '.join(f'w{i} <sync id="t{i}"/>' for i in range(3 * n))
    conflicts = [f'<bml xmlns="{NS}" id="c"><speech id="s1"><text>{words}</text></speech>']
    for i in range(n):
        conflicts.append(f'<gesture id="a{i}" lexeme="BEAT" stroke="s1:t{i}" relax="s1:t{i}"/>')
        conflicts.append(f'<gesture id="b{i}" lexeme="BEAT" stroke="s1:t{n + i}"/>'
                         f'<head id="h{i}" lexeme="NOD" start="b{i}:end" end="b{i}:start"/>')
        conflicts.append(f'<gesture id="c{i}" lexeme="BEAT" stroke="s1:t{2 * n + i}"/>'
                         f'<head id="k{i}" lexeme="NOD" start="c{i}:end"/>'
                         f'<constraint id="x{i}"><before ref="c{i}:start"><sync ref="k{i}:end"/></before>'
                         '</constraint>')
    write(os.path.join(out, 'conflicts.bml'), conflicts + ['</bml>'])
    with open(os.path.join(out, 'long_line.bml'), 'w', encoding='utf-8') as f:
        f.write(f'<bml xmlns="{NS}" id="line">' +
                ''.join(f'\u00e9\u20ac <head id="h{i}" lexeme="NOD" wobble="1"/>' for i in range(40_000)) +
                '</bml>\n')
    with open(os.path.join(out, 'big_text.bml'), 'w') as f:
        f.write(f'<bml xmlns="{NS}" id="t"><speech id="s1"><text>' + 'hello world, ' * 4_000_000 +
                '</text></speech></bml>')


if __name__ == '__main__':
    main()
