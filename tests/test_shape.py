#!/usr/bin/env python3
"""The shape of the code, as CONTRIBUTING.md asks it:

- no file in src/ over 1000 lines, no function over 120 (universal-ctags
  gives each function's first and last line);
- one prefix per module: a function a header of src/ exports starts with
  the header's name (`font.h`: font_*), or with its folder's (`task/`:
  task_*); `internal.h` and `NAME_internal.h` are their folder's or NAME's;
- the layers: a folder of src/ includes only folders of the layers below
  it (core; model, geo, text, png; figure; simplify, render, vector; task;
  scene; sweep; output);
- every document cited in src/ and tests/ (a path ending in .md) is in the
  repository.

Needs SOURCE_ROOT; exits 1 naming each breach.
"""
import os
import re
import subprocess
import sys

ROOT = os.environ.get('SOURCE_ROOT') or os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SRC = os.path.join(ROOT, 'src')
FILE_MAX, FUNC_MAX = 1000, 120
bad = []


def rel(p):
    return os.path.relpath(p, ROOT)


def sources(top, exts):
    for d, _, files in os.walk(top):
        for f in sorted(files):
            if f.endswith(exts):
                yield os.path.join(d, f)


def ctags(paths, kinds):
    try:
        out = subprocess.run(['ctags', '--fields=+ne', '--c-kinds=' + kinds, '--language-force=C',
                              '-o', '-'] + paths, capture_output=True, text=True, check=True).stdout
    except FileNotFoundError:
        sys.exit('FAIL: ctags is not installed (apt-get install universal-ctags)')
    for line in out.splitlines():
        f = line.split('\t')
        fields = dict(x.split(':', 1) for x in f[3:] if ':' in x)
        yield f[0], f[1], int(fields.get('line', 0)), int(fields.get('end', 0) or 0), fields


cfiles = list(sources(SRC, ('.c', '.h')))
for p in cfiles:
    with open(p, encoding='utf-8') as fh:
        n = sum(1 for _ in fh)
    if n > FILE_MAX:
        bad.append(f'{rel(p)}: {n} lines, more than {FILE_MAX}: split it by concern')
nfunc = 0
for name, path, start, end, _ in ctags([p for p in cfiles if p.endswith('.c')], 'f'):
    nfunc += 1
    if end and end - start + 1 > FUNC_MAX:
        bad.append(f'{rel(path)}:{start}: {name} is {end - start + 1} lines, more than {FUNC_MAX}')
print(f'ok: {len(cfiles)} files at most {FILE_MAX} lines, {nfunc} functions checked')


def prefixes(header):
    d, f = os.path.split(header)
    base = f[:-2]
    folder = os.path.basename(d)
    own = folder if base == 'internal' else base[:-len('_internal')] if base.endswith('_internal') else base
    allowed = {own}
    if d != SRC:
        allowed.add(folder)
    return allowed


headers = [p for p in cfiles if p.endswith('.h')]
nexp = 0
for h in headers:
    allowed = prefixes(h)
    for name, path, start, _, fields in ctags([h], 'p'):
        if 'static' in open(h, encoding='utf-8').read().split('\n')[start - 1]:
            continue
        nexp += 1
        if not any(name == a or name.startswith(a + '_') for a in allowed):
            bad.append(f'{rel(h)}:{start}: {name} does not start with '
                       + ' or '.join(sorted(a + '_' for a in allowed)))
print(f'ok: {nexp} exported functions of {len(headers)} headers checked for their prefix')

LAYERS = [['core'], ['model', 'geo', 'text', 'png'], ['figure'], ['simplify', 'render', 'vector'],
          ['task'], ['scene'], ['sweep'], ['output']]
layer = {f: i for i, fs in enumerate(LAYERS) for f in fs}
for p in cfiles:
    d = os.path.relpath(p, SRC).split(os.sep)[0]
    if d not in layer:
        continue
    for n, line in enumerate(open(p, encoding='utf-8'), 1):
        m = re.match(r'#include "([a-z_]+)/', line)
        if m and m.group(1) != d and layer.get(m.group(1), 99) >= layer[d]:
            bad.append(f'{rel(p)}:{n}: {d}/ includes {m.group(1)}/, a layer at or above its own')
print(f'ok: includes of {len(LAYERS)} layers checked')

cited = set()
for top in ('src', 'tests'):
    for p in sources(os.path.join(ROOT, top), ('.c', '.h', '.py', '.sh', '.build')):
        text = open(p, encoding='utf-8', errors='replace').read()
        for m in re.finditer(r'([A-Za-z0-9_./${}-]+\.md)\b', text):
            if '$' not in m.group(1):  # a path the test makes ($T/x.md) is not a citation
                cited.add((m.group(1), rel(p)))
for doc, where in sorted(cited):
    cand = [os.path.join(ROOT, doc), os.path.join(ROOT, os.path.basename(doc)),
            os.path.join(ROOT, 'docs', os.path.basename(doc))]
    if not any(os.path.isfile(c) for c in cand):
        bad.append(f'{where}: cites {doc}, which is not in the repository')
print(f'ok: {len(cited)} citations of documents checked')

for b in bad:
    print('FAIL:', b)
sys.exit(1 if bad else 0)
