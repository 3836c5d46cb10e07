#!/usr/bin/python3
"""Checks of animation frames for test_frames.sh (issue 14), decoded with PIL.

    frames_check.py pixels OUT_A OUT_B SCENE   every frame of every item of
        OUT_B/SCENE decodes to the pixels of OUT_A/SCENE's; A's frames come
        from the band encoder (one IDAT, zlib header 78 01), B's from libpng
    frames_check.py steady OUT SCENE ITEM...    task 2 and task 8 frames: what
        changes from one frame to the next
    frames_check.py reveal OUT SCENE ITEM_ON ITEM_OFF   reveal = on against off

Exit status 0 when every check passes; each failure is printed.
"""
import json
import math
import multiprocessing
import os
import struct
import sys

import numpy as np
from PIL import Image

failures = 0


def fail(msg):
    global failures
    failures += 1
    if failures <= 40:
        print('FAIL: ' + msg)


def load(path, dtype=np.int16):
    with Image.open(path) as im:
        im.load()
        if im.mode != 'RGB':
            fail(f'{path}: mode {im.mode}, want RGB')
        return np.asarray(im.convert('RGB')).astype(dtype)


def frame(out, scene, item, k):
    return os.path.join(out, scene, item, f'frame_{k:05d}.png')


def idat_info(path):
    """(number of IDAT chunks, first two bytes of the zlib stream)."""
    data = open(path, 'rb').read()
    p, n, head = 8, 0, b''
    while p < len(data):
        length, = struct.unpack('>I', data[p:p + 4])
        typ = data[p + 4:p + 8]
        if typ == b'IDAT':
            if n == 0:
                head = data[p + 8:p + 10]
            n += 1
        p += 12 + length
    return n, head


def summary(out, scene):
    return json.load(open(os.path.join(out, scene, 'summary.json')))


def items(s):
    return {it['name']: it for it in s['items']}


# ---- every frame: band encoder against libpng ----

def raw(path):
    with Image.open(path) as im:
        return im.mode, im.size, im.tobytes()


def compare_pair(args):
    """Why the two files' pixels differ, or None."""
    fa, fb = args
    (ma, sa, ra), (mb, sb, rb) = raw(fa), raw(fb)
    if ma != 'RGB' or mb != 'RGB' or sa != sb:
        return f'{ma} {sa} against {mb} {sb}'
    if ra == rb:
        return None
    d = np.any(load(fa) != load(fb), axis=2)
    ys, xs = np.nonzero(d)
    return f'{d.sum()} px differ, e.g. ({xs[0]}, {ys[0]})'


def cmd_pixels(out_a, out_b, scene):
    a, b = items(summary(out_a, scene)), items(summary(out_b, scene))
    pairs = []
    for name, it in sorted(b.items()):  # libpng's run may leave items out
        if it['kind'] != 'animation':
            continue
        n = it['frames']
        if name not in a or a[name]['frames'] != n:
            fail(f'{name}: not in both runs with {n} frames')
            continue
        for k in range(n):
            fa, fb = frame(out_a, scene, name, k), frame(out_b, scene, name, k)
            pairs.append((fa, fb))
            if k in (0, n - 1):
                ia, ib = idat_info(fa), idat_info(fb)
                if ia != (1, b'\x78\x01'):
                    fail(f'{name} frame {k}: {ia}: not the band encoder\'s file '
                         f'(one IDAT, zlib header 78 01)')
                if ib[1] == b'\x78\x01':
                    fail(f'{name} frame {k}: png_level = 4 still wrote the band encoder\'s file')
    with multiprocessing.Pool(min(4, os.cpu_count() or 1)) as pool:
        for (fa, fb), why in zip(pairs, pool.map(compare_pair, pairs, chunksize=16)):
            if why:
                fail(f'{fa} against {fb} (libpng): {why}')
    print(f'pixels: {len(pairs)} frames decoded alike from both encoders')
    if not pairs:
        fail('no frames compared')


# ---- the models, for ball centres ----

def motion(it):
    """(t_end, position(t) in data units, contact times) of a task 2 or 8 item."""
    P, Q = it['params'], it['quantities']
    u, th, h, g = P['u'], math.radians(P['theta']), P['h'], P['g']
    if it['task'] == 2:
        def pos(t):
            return u * math.cos(th) * t, h + u * math.sin(th) * t - g * t * t / 2
        return Q['T'], pos, []
    e, cts = P['e'], Q['contacts']

    def pos(t):
        # A parabola from each contact: vy becomes -e vy there.
        t0, y, vy = 0.0, h, u * math.sin(th)
        for c in cts:
            if t <= c:
                break
            vy = -e * (vy - g * (c - t0))
            t0, y = c, 0.0
        dt = t - t0
        return u * math.cos(th) * t, y + vy * dt - g * dt * dt / 2
    # The contact times against the same parabolas solved here.
    t0, y, vy = 0.0, h, u * math.sin(th)
    for i, c in enumerate(cts):
        tc = t0 + (vy + math.sqrt(vy * vy + 2 * g * y)) / g
        if abs(tc - c) > 1e-6:
            fail(f'{it["name"]}: contact {i} at {c} s, the parabola lands at {tc} s')
        vy = -e * (vy - g * (tc - t0))
        t0, y = tc, 0.0
    return Q['t_end'], pos, cts


def mapper(it, panel=0):
    pan = it['panels'][panel]
    (x0, x1), (y0, y1) = pan['x'], pan['y']
    left, top, right, bottom = pan['plot_px']

    def m(x, y):
        return (left + (x - x0) / (x1 - x0) * (right - left),
                bottom - (y - y0) / (y1 - y0) * (bottom - top))
    return m


def clock_bound(it):
    """The clock's box as summary.json gives it (clock.box_px), 1 px more
    on each side; None when the animation has no clock."""
    c = it.get('clock')
    if not c:
        return None
    x0, y0, x1, y1 = c['box_px']
    return (int(x0) - 1, int(y0) - 1, int(x1) + 2, int(y1) + 2)


def reveals(it, pos, cts):
    """What appears at which time: (t, [(x0, y0, x1, y1) boxes in px])."""
    m = mapper(it)
    sp = it['dpi'] / 72
    out = []
    if it['task'] == 8:
        for c in cts:
            cx, cy = m(*pos(c))
            r = 8 * sp
            out.append((c, [(cx - r, cy - r, cx + r, cy + r)]))
        return out
    Q = it['quantities']
    ann = {t['text'][:1]: t['box'] for t in it['texts'] if t['role'] == 'annotation'}
    mk = it['markers']
    t_apo = Q['T'] * Q['x_apogee'] / Q['R']
    for t, marker, key in ((t_apo, mk[0], '('), (Q['T'], mk[1], 'R')):
        (cx, cy), r = marker['px'], marker['r'] + 2
        box = [cx - r, cy - r, cx + r, cy + r]
        if key in ann:  # the annotation with its leader: the union
            a = ann[key]
            box = [min(box[0], a[0]), min(box[1], a[1]), max(box[2], a[2]), max(box[3], a[3])]
        out.append((t, [tuple(box)]))
    return out


def frame_times(n, t_end):
    return [t_end * k / (n - 1) if n > 1 else t_end for k in range(n)]


# ---- a steady trail ----

def cmd_steady(out, scene, names):
    # One process an item; each returns its failures and its line.
    with multiprocessing.Pool(min(len(names), os.cpu_count() or 1)) as pool:
        for msgs, line in pool.starmap(steady_item, [(out, scene, n) for n in names]):
            for msg in msgs:
                fail(msg)
            print(line)


def steady_item(out, scene, name):
    msgs = []

    def fail(msg):  # collected for the parent process
        msgs.append(msg)
    its = items(summary(out, scene))
    if True:
        it = its[name]
        n = it['frames']
        t_end, pos, cts = motion(it)
        m = mapper(it)
        sp = it['dpi'] / 72
        r_ball = (5.5 + 1.2) * sp + 3     # ball radius and its white edge, and 3 px
        near_trail = it['series'][0]['width_px'] / 2 + 2
        ts = np.linspace(0, t_end, 12000)
        path = np.array([m(*pos(t)) for t in ts])
        times = frame_times(n, t_end)
        marks = reveals(it, pos, cts)
        cb = clock_bound(it)
        height = it['size_px'][1]
        prev = load(frame(out, scene, name, 0), np.uint8)
        rows, touched, worst_back = [], 0, 0.0
        for k in range(n - 1):
            cur = load(frame(out, scene, name, k + 1), np.uint8)
            d = np.any(cur != prev, axis=2)
            rows.append(np.any(d, axis=1).sum())
            if cb:
                d[cb[1]:cb[3], cb[0]:cb[2]] = False
            ys, xs = np.nonzero(d)
            fx, fy = xs + 0.5, ys + 0.5
            ok = np.zeros(len(xs), bool)
            for t in (times[k], times[k + 1]):
                cx, cy = m(*pos(t))
                ok |= np.hypot(fx - cx, fy - cy) <= r_ball
            for t, boxes in marks:
                if times[k] < t <= times[k + 1]:
                    for b in boxes:
                        ok |= (fx >= b[0] - 3) & (fx <= b[2] + 3) & (fy >= b[1] - 3) & (fy <= b[3] + 3)
            i0 = int(np.searchsorted(ts, times[k]))
            i1 = int(np.searchsorted(ts, times[k + 1])) + 1
            rest = np.nonzero(~ok)[0]
            if len(rest):
                # The path's samples up to the new ball near those pixels.
                rx, ry = fx[rest], fy[rest]
                near = np.nonzero((path[:i1, 0] >= rx.min() - near_trail - 1) &
                                  (path[:i1, 0] <= rx.max() + near_trail + 1) &
                                  (path[:i1, 1] >= ry.min() - near_trail - 1) &
                                  (path[:i1, 1] <= ry.max() + near_trail + 1))[0]
                if len(near) == 0:
                    near = np.array([0])
                D = np.hypot(rx[:, None] - path[None, near, 0], ry[:, None] - path[None, near, 1])
                j, dmin = near[D.argmin(axis=1)], D.min(axis=1)
                off = dmin > near_trail
                if off.any():
                    fail(f'{name} frames {k}, {k + 1}: {off.sum()} changed px away from the '
                         f'balls, the trail, the clock and new marks, e.g. '
                         f'({xs[rest][off][0]}, {ys[rest][off][0]})')
                old = ~off & (j < i0)
                if old.any():
                    # On the trail drawn before: the last straight piece to the
                    # old ball, redrawn through the next kept point. It must be
                    # one simplified segment: the path from the earliest changed
                    # point to the old ball within 1 px of their chord.
                    touched += 1
                    ja = int(j[old].min())
                    a, b = path[ja], path[i0]
                    seg = path[ja:i0 + 1]
                    ab = b - a
                    L = math.hypot(*ab)
                    if L > 0:
                        dev = np.abs(ab[0] * (seg[:, 1] - a[1]) - ab[1] * (seg[:, 0] - a[0])) / L
                        worst = dev.max()
                        if worst > 1.0:
                            fail(f'{name} frames {k}, {k + 1}: the trail changes {L:.0f} px back '
                                 f'from the old ball, where the path bends {worst:.1f} px from '
                                 f'a straight segment: more than its last segment is redrawn')
                        worst_back = max(worst_back, L)
            prev = cur
        mean = float(np.mean(rows)) if rows else 0
        line = (f'steady {name}: {n} frames, changed rows {mean:.1f} a frame on average '
                f'({100 * mean / height:.2f}% of {height}), the last straight piece redrawn in '
                f'{touched} steps (at most {worst_back:.0f} px long)')
        if mean >= 0.06 * height:
            fail(f'{name}: {mean:.1f} changed rows a frame, not under 6% of {height}')
    return msgs, line


# ---- reveal ----

def vermillion(img, cx, cy, r):
    """Pixels near (213, 94, 0) within r of (cx, cy)."""
    h, w = img.shape[:2]
    x0, x1 = max(0, int(cx - r)), min(w, int(cx + r) + 1)
    y0, y1 = max(0, int(cy - r)), min(h, int(cy + r) + 1)
    sub = img[y0:y1, x0:x1]
    yy, xx = np.mgrid[y0:y1, x0:x1]
    inside = np.hypot(xx + 0.5 - cx, yy + 0.5 - cy) <= r
    col = (np.abs(sub[..., 0] - 213) < 30) & (np.abs(sub[..., 1] - 94) < 30) & (sub[..., 2] < 40)
    return int((col & inside).sum())


def dark(img, box):
    x0, y0, x1, y1 = [int(v) for v in box]
    sub = img[y0:y1, x0:x1]
    return int(np.all(sub < 100, axis=2).sum())


def cmd_reveal(out, scene, name_on, name_off):
    its = items(summary(out, scene))
    on, off = its[name_on], its[name_off]
    n = on['frames']
    if on['task'] in (2, 8):
        t_end, pos, cts = motion(on)
    else:  # no model here: the Results box alone
        t_end, pos, cts = float('nan'), None, []
    m = mapper(on)
    times = frame_times(n, t_end)
    sp = on['dpi'] / 72
    r_ball = (5.5 + 1.2) * sp
    frames_on = [load(frame(out, scene, name_on, k)) for k in range(n)]
    first_off = load(frame(out, scene, name_off, 0))

    def ball_far(k, cx, cy, r):
        bx, by = m(*pos(times[k]))
        return math.hypot(bx - cx, by - cy) > r + r_ball + 2

    info = [t['box'] for t in on['texts'] if t['role'] == 'info']
    if info:
        # The Results box: at the end of the flight (the last frame) only.
        for k in range(n - 1):
            if any(dark(frames_on[k], b) for b in info):
                fail(f'{name_on}: the Results box in frame {k} (t = {times[k]:.3f} s), '
                     f'before the end ({t_end:.3f} s)')
                break
        if not all(dark(frames_on[-1], b) > 0 for b in info):
            fail(f'{name_on}: the Results box not in the last frame')
        if not all(dark(first_off, b) > 0 for b in info):
            fail(f'{name_off}: the Results box not in frame 0 with reveal = off')
        print(f'reveal {name_on}: the Results box ({len(info)} lines) in the last frame only '
              f'(from frame 0 with reveal = off)')
    if on['task'] not in (2, 8):
        return
    if on['task'] == 8:
        series = [s for s in on['series'] if s['label'] == 'contacts'][0]
        marked = series.get('markers_at') or range(series['marker_count'])
        r = series['marker_px'] + 1
        checked = 0
        for i in (i for i in marked if i < len(cts)):
            c = cts[i]
            cx, cy = m(*pos(c))
            before = [k for k in range(n) if times[k] < c]
            after = [k for k in range(n) if times[k] >= c and ball_far(k, cx, cy, r)]
            for k in before:
                if vermillion(frames_on[k], cx, cy, r) > 0:
                    fail(f'{name_on}: contact {i} (t = {c:.3f} s) marked in frame {k} '
                         f'(t = {times[k]:.3f} s), before it')
                    break
            if after and vermillion(frames_on[after[0]], cx, cy, r) < 5:
                fail(f'{name_on}: contact {i} (t = {c:.3f} s) not marked in frame {after[0]} '
                     f'(t = {times[after[0]]:.3f} s)')
            if vermillion(first_off, cx, cy, r) < 5:
                fail(f'{name_off}: contact {i} not marked in frame 0 with reveal = off')
            checked += 1
        print(f'reveal {name_on}: {checked} contact markers absent before their contact, '
              f'present after it (and from frame 0 with reveal = off)')
        return
    # Task 2: the apogee and the landing, each marker and annotation.
    Q = on['quantities']
    t_apo = Q['T'] * Q['x_apogee'] / Q['R']
    ann = {t['text'][:1]: t['box'] for t in on['texts'] if t['role'] == 'annotation'}
    for what, t, mk, key in (('apogee', t_apo, on['markers'][0], '('),
                             ('landing', Q['T'], on['markers'][1], 'R')):
        (cx, cy), r = mk['px'], mk['r']
        box = ann.get(key)
        if box is None:
            fail(f'{name_on}: no {what} annotation in summary.json')
            continue
        before = [k for k in range(n) if times[k] < t]
        later = [k for k in range(n) if times[k] >= t]
        for k in before:
            if dark(frames_on[k], box) > 0:
                fail(f'{name_on}: the {what} annotation in frame {k} (t = {times[k]:.3f} s), '
                     f'before t = {t:.3f} s')
                break
        if dark(frames_on[-1], box) < 10 or dark(first_off, box) < 10:
            fail(f'{name_on}: the {what} annotation missing from the last frame, or from '
                 f'frame 0 with reveal = off')
        if what == 'apogee':  # vermillion; the landing marker sits under the last ball
            for k in before:
                if vermillion(frames_on[k], cx, cy, r) > 0:
                    fail(f'{name_on}: the apogee marked in frame {k}, before its time')
                    break
            after = [k for k in later if ball_far(k, cx, cy, r)]
            if not after or vermillion(frames_on[after[0]], cx, cy, r) < 5:
                fail(f'{name_on}: the apogee not marked once the ball is past it')
            if vermillion(first_off, cx, cy, r) < 5:
                fail(f'{name_off}: the apogee not marked in frame 0 with reveal = off')
        else:
            # The landing marker: frame 0 with reveal = off against frame 0
            # with reveal = on, around the landing point (nothing else there).
            sub = lambda img: img[int(cy - r) - 1:int(cy + r) + 2, int(cx - r) - 1:int(cx + r) + 2]
            if not np.any(sub(frames_on[0]) != sub(first_off)):
                fail(f'{name_off}: no landing marker in frame 0 with reveal = off')
            prev_k = before[-1]
            if ball_far(prev_k, cx, cy, r) and np.any(sub(frames_on[prev_k]) != sub(frames_on[0])):
                fail(f'{name_on}: something at the landing point in frame {prev_k}, before T')
            if not np.any(sub(frames_on[-1]) != sub(frames_on[0])):
                fail(f'{name_on}: the landing point unchanged in the last frame')
    print(f'reveal {name_on}: the apogee and landing marks and annotations from their times on '
          f'(and from frame 0 with reveal = off)')


def main():
    cmd, args = sys.argv[1], sys.argv[2:]
    if cmd == 'pixels':
        cmd_pixels(*args)
    elif cmd == 'steady':
        cmd_steady(args[0], args[1], args[2:])
    elif cmd == 'reveal':
        cmd_reveal(*args)
    else:
        sys.exit(f'unknown command {cmd}')
    if failures:
        print(f'{failures} failures')
    sys.exit(1 if failures else 0)


if __name__ == '__main__':
    main()
