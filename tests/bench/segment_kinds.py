#!/usr/bin/env python3
"""What the extra labels on a facade are: for each truth facade a segmentation detects (labels on >= 5 % of its
pixels with a disparity), every label on >= 1 % of them but its largest is counted as

  bleed     the label lies mostly on another truth facade (a neighbour's label over this facade's edge),
  fragment  the label lies mostly on this facade (a second label inside it),
  stray     the label lies mostly on no facade.

The shares and thresholds are facade_eval's (evaluation.h: min_coverage, min_segment_share). Inputs: a dataset folder
written by facade_synth (NAME_facades.png, NAME_disparity.png) and a facade_detect --frames output folder over it
(OUT/NAME/facades.png). Plain Python (zlib), no imaging library:

    for n in $(python3 -c "import json;print(' '.join(json.load(open('D/dataset.json'))['frames']))"); do
      echo "$n image=D/${n}_image.png disparity=D/${n}_disparity.png probability=D/${n}_building.png"; done > list.txt
    build/facade_detect --frames list.txt --calib 412.6,0.14,255.9,155.8 --out OUT
    python3 tests/bench/segment_kinds.py D OUT
"""
import collections
import json
import struct
import sys
import zlib


def read_png(path):
    """A gray 8- or 16-bit PNG as a list of rows of ints."""
    data = open(path, 'rb').read()
    if data[:8] != b'\x89PNG\r\n\x1a\n':
        sys.exit(f'{path}: not a PNG file')
    pos, idat = 8, b''
    while pos < len(data):
        n, = struct.unpack('>I', data[pos:pos + 4])
        kind, body = data[pos + 4:pos + 8], data[pos + 8:pos + 8 + n]
        pos += 12 + n
        if kind == b'IHDR':
            width, height, depth, colour = struct.unpack('>IIBB', body[:10])
        elif kind == b'IDAT':
            idat += body
    if colour != 0 or depth not in (8, 16):
        sys.exit(f'{path}: expected a gray 8- or 16-bit PNG')
    bpp = depth // 8
    stride = width * bpp
    raw = zlib.decompress(idat)
    rows, prev, i = [], bytearray(stride), 0
    for _ in range(height):
        kind = raw[i]
        line = bytearray(raw[i + 1:i + 1 + stride])
        i += 1 + stride
        for x in range(stride):
            a = line[x - bpp] if x >= bpp else 0
            b = prev[x]
            c = prev[x - bpp] if x >= bpp else 0
            if kind == 1:
                line[x] = (line[x] + a) & 255
            elif kind == 2:
                line[x] = (line[x] + b) & 255
            elif kind == 3:
                line[x] = (line[x] + (a + b) // 2) & 255
            elif kind == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[x] = (line[x] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        prev = line
        rows.append([line[k] << 8 | line[k + 1] for k in range(0, stride, 2)] if depth == 16 else list(line))
    return rows


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    dataset, out = sys.argv[1], sys.argv[2]
    kinds, shares = collections.Counter(), collections.Counter()
    detected = labels = 0
    for name in json.load(open(f'{dataset}/dataset.json'))['frames']:
        name = name if isinstance(name, str) else name['name']
        truth = read_png(f'{dataset}/{name}_facades.png')
        disparity = read_png(f'{dataset}/{name}_disparity.png')
        label = read_png(f'{out}/{name}/facades.png')
        overlap = collections.defaultdict(collections.Counter)  # truth facade -> label -> pixels with a disparity
        home = collections.defaultdict(collections.Counter)     # label -> truth facade (0: none) -> pixels
        for t_row, d_row, l_row in zip(truth, disparity, label):
            for t, d, l in zip(t_row, d_row, l_row):
                if l:
                    home[l][t] += 1
                if t and d:
                    overlap[t][l] += 1
        for t, counts in overlap.items():
            pixels = sum(counts.values())
            on = sorted(((c, l) for l, c in counts.items() if l), reverse=True)
            if sum(c for c, _ in on) < 0.05 * pixels:
                continue
            segments = [(c, l) for c, l in on if c >= 0.01 * pixels]
            detected += 1
            labels += len(segments)
            for c, l in segments[1:]:
                where = home[l].most_common(1)[0][0]
                kind = 'stray' if where == 0 else 'fragment' if where == t else 'bleed'
                kinds[kind] += 1
                shares[kind] += c / pixels
    print(f'{detected} facades detected, {labels / max(detected, 1):.3f} labels per detected facade')
    for kind in ('bleed', 'fragment', 'stray'):
        if kinds[kind]:
            print(f'  {kind}: {kinds[kind]} labels, {100 * shares[kind] / kinds[kind]:.1f} % of the facade on average')


if __name__ == '__main__':
    main()
