#!/usr/bin/env python3
"""The documents hold together and say what the binary does:

- every relative link in README.md, CONTRIBUTING.md and docs/*.md names a
  file of the repository, and every #anchor a heading of that file (as
  GitHub makes them: lower case, punctuation dropped, spaces to '-');
- every long option of `apogee --help` is in the README's option table;
- every key of `apogee --help`'s "keys of every item" is in docs/scene.md.

The task keys and quantities are checked by the readme-keys test, the man
page by the man test. Needs APOGEE and SOURCE_ROOT.
"""
import glob
import os
import re
import subprocess
import sys

ROOT = os.environ['SOURCE_ROOT']
APOGEE = os.environ['APOGEE']
bad = []


def slug(heading):
    s = re.sub(r'[`*_]', '', heading.strip().lower())
    s = re.sub(r'[^\w\- ]', '', s)
    return s.replace(' ', '-')


def anchors(path):
    out, fence = set(), False
    for line in open(path, encoding='utf-8'):
        if line.startswith('```'):
            fence = not fence
        m = re.match(r'^#{1,6} (.*)$', line)
        if m and not fence:
            out.add(slug(m.group(1)))
    return out


docs = [os.path.join(ROOT, 'README.md'), os.path.join(ROOT, 'CONTRIBUTING.md')] + \
    sorted(glob.glob(os.path.join(ROOT, 'docs', '*.md')))
nlinks = 0
for d in docs:
    if not os.path.isfile(d):
        bad.append(f'{os.path.relpath(d, ROOT)} is missing')
        continue
    text = open(d, encoding='utf-8').read()
    for m in re.finditer(r'\]\(([^)\s]+)\)', text):
        target = m.group(1)
        if re.match(r'^[a-z]+:', target):
            continue
        nlinks += 1
        path, _, anchor = target.partition('#')
        full = os.path.normpath(os.path.join(os.path.dirname(d), path)) if path else d
        where = f'{os.path.relpath(d, ROOT)}: link ({target})'
        if not os.path.exists(full):
            bad.append(f'{where}: no such file')
        elif anchor and full.endswith('.md') and anchor not in anchors(full):
            bad.append(f'{where}: no heading #{anchor} in {os.path.relpath(full, ROOT)}')
print(f'ok: {nlinks} links in {len(docs)} documents checked')

help_text = subprocess.run([APOGEE, '--help'], capture_output=True, text=True, check=True).stdout
readme = open(os.path.join(ROOT, 'README.md'), encoding='utf-8').read()
table = '\n'.join(l for l in readme.splitlines() if l.startswith('| `-'))
opts = sorted(set(re.findall(r'--[a-z][a-z-]+', help_text.split('\nexit status:')[0])))
for o in opts:
    if not re.search(r'`(-[a-zA-Z], )?' + re.escape(o) + r'[ `]', table):
        bad.append(f'README.md: option {o} of --help is not in the option table')
print(f'ok: {len(opts)} options of --help looked up in the README')

scene_md = open(os.path.join(ROOT, 'docs', 'scene.md'), encoding='utf-8').read()
section = help_text.split('\nkeys of every item:\n', 1)[1].split('\n\n', 1)[0]
keys = re.findall(r'^  ([a-z_]+) = ', section, re.M)
if not keys:
    bad.append('no keys found in --help')
for k in keys:
    if f'`{k}`' not in scene_md:
        bad.append(f'docs/scene.md: key {k} of --help is not described')
print(f'ok: {len(keys)} keys of every item looked up in docs/scene.md')

for b in bad:
    print('FAIL:', b)
sys.exit(1 if bad else 0)
