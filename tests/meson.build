# Tests: one program a stage, plus command-line and image tests that run the
# real binary on real scenes. `meson test` runs them all.

# Every allocation is filled with a byte (MALLOC_PERTURB_), to shake out
# reads of memory never written. meson picks a random one a test; this is
# one fixed byte instead, so that a failure it causes comes back on the
# next run, and because ffmpeg's x264 output depends on it: with the bytes
# 2 to 7 (new memory 0xfd to 0xf8) its MP4 of the same frames differs, so
# a test that compared a video with tests/shipped's failed 1 run in 40.
test_vars = {
  'APOGEE' : apogee.full_path(),
  'SOURCE_ROOT' : meson.project_source_root(),
  'BUILD_ROOT' : meson.project_build_root(),
  'MALLOC_PERTURB_' : '165',
}
test_env = environment(test_vars)
# The Python tests' own environment: in NumPy and PIL the byte doubled the
# time (test vectors 46 -> 22 s) and tests nothing of apogee's. Python runs
# without it, and every apogee it starts gets it again (tests/testlib.py,
# APOGEE_MALLOC_PERTURB), as apogee does in the C and shell tests.
py_vars = test_vars
py_vars += {'MALLOC_PERTURB_' : '0', 'APOGEE_MALLOC_PERTURB' : '165'}
py_env = environment(py_vars)

# Under -Db_sanitize every test, and each apogee a test runs, reports leaks
# (less tests/fuzz/lsan.supp's) and stops at the first UB report; options
# already in the environment are kept and win.
if get_option('b_sanitize') != 'none'
  san_env = environment()
  # intercept_tls_get_addr=0: GCC 12's runtime (and LLVM's before 17)
  # mistakes a dynamic TLS block that lands at one offset in its page for
  # a pre-2.25 glibc one and reads past it, and LSan's tracer dies at exit
  # ("Tracer caught signal 11", about one run in a few hundred, seen in
  # CI): libOSMesa and libLLVM are dlopen'd, so their TLS is dynamic.
  asan_opts = 'detect_leaks=1:intercept_tls_get_addr=0'
  san_env.prepend('ASAN_OPTIONS', asan_opts, separator : ':')
  # print_suppressions=0: tests read apogee's stderr, and LSan's table of
  # suppressed leaks would be on it.
  lsan_opts = 'suppressions=' + meson.project_source_root() / 'tests' / 'fuzz' / 'lsan.supp' + ':print_suppressions=0'
  san_env.prepend('LSAN_OPTIONS', lsan_opts, separator : ':')
  ubsan_opts = 'print_stacktrace=1:halt_on_error=1'
  san_env.prepend('UBSAN_OPTIONS', ubsan_opts, separator : ':')
  add_test_setup('sanitize', env : san_env, is_default : true)
endif

# The shipped scenes rendered once (apogee -q -j 2 -o tests/shipped
# scenes/*.ini, files made read-only) for the tests that read them as a
# user's run would leave them: cli (its 2-thread run), shard (the unsharded
# run), gallery and numerics. `meson test` builds it
# before the tests that depend on it, with both cores; it is rendered again
# when apogee, a scene, the scenes folder or a font changes.
shipped_env = environment()
if get_option('b_sanitize') != 'none'
  # The test setup's options (san_env), prepended by render_shipped.sh.
  shipped_env.set('SHIPPED_ASAN_OPTIONS', asan_opts)
  shipped_env.set('SHIPPED_LSAN_OPTIONS', lsan_opts)
  shipped_env.set('SHIPPED_UBSAN_OPTIONS', ubsan_opts)
endif
shipped = custom_target('shipped',
  output : 'shipped.stamp',
  depfile : 'shipped.d',
  command : [find_program('bash'), files('render_shipped.sh'), apogee,
             meson.current_build_dir() / 'shipped', '@OUTPUT@', '@DEPFILE@',
             meson.project_source_root() / 'scenes'],
  env : shipped_env,
  build_by_default : false)
test_env.set('SHIPPED_OUT', meson.current_build_dir() / 'shipped')
py_env.set('SHIPPED_OUT', meson.current_build_dir() / 'shipped')

test_model = executable('test_model', 'test_model.c', dependencies : core_dep)
test('model', test_model, timeout : 120, suite : 'unit', priority : 4)

test_atmosphere = executable('test_atmosphere', 'test_atmosphere.c', dependencies : core_dep)
test('atmosphere', test_atmosphere, timeout : 120, suite : 'unit', priority : 10)

test_planet = executable('test_planet', 'test_planet.c', dependencies : core_dep)
test('planet', test_planet, timeout : 120, suite : 'unit', priority : 10)

test_table = executable('test_table', 'test_table.c', dependencies : core_dep)
test('table', test_table, timeout : 60, suite : 'unit')

test_task_quantities = executable('test_task_quantities', 'test_task_quantities.c',
                                  dependencies : core_dep)
test('task-quantities', test_task_quantities, timeout : 300, suite : 'unit')

test_globe = executable('test_globe', 'test_globe.c', dependencies : core_dep)
test('globe', test_globe, timeout : 60, suite : 'unit')

test_sha256 = executable('test_sha256', 'test_sha256.c', dependencies : core_dep)
test('sha256', test_sha256, suite : 'unit')
portable_env = environment()
portable_env.set('APOGEE_SHA256_PORTABLE', '1')
test('sha256-portable', test_sha256, env : portable_env, suite : 'unit')

test_rdp = executable('test_rdp', 'test_rdp.c', dependencies : core_dep)
test('rdp', test_rdp, timeout : 120, suite : 'unit', priority : 5)

image_lib = static_library('test_image', 'image.c', dependencies : [png_dep, cjson_dep, m_dep])

bash = find_program('bash')
test('cli', bash, args : [files('test_cli.sh')], env : test_env, timeout : 600, depends : shipped, suite : ['cli', 'slow'], priority : 80)

test_render = executable('test_render', 'test_render.c', dependencies : core_dep)
test('render', test_render, timeout : 120, suite : 'unit')

test_frame = executable('test_frame', 'test_frame.c', dependencies : core_dep)
test('frame', test_frame, timeout : 120, suite : 'unit')

test_frame_damage = executable('test_frame_damage', 'test_frame_damage.c', dependencies : core_dep)
test('frame_damage', test_frame_damage, timeout : 120, suite : 'unit')

test_tasks = executable('test_tasks', 'test_tasks.c', dependencies : core_dep)
test('tasks', test_tasks, timeout : 120, suite : 'unit')

test_scene = executable('test_scene', 'test_scene.c', dependencies : core_dep)
test('scene', test_scene, suite : 'unit')
test_ticks = executable('test_ticks', 'test_ticks.c', dependencies : core_dep)
test('ticks', test_ticks, suite : 'unit')
# Issue 26: the readout's numbers against the closed form, their decimals.
test_readout = executable('test_readout', 'test_readout.c', dependencies : core_dep)
test('readout', test_readout, suite : 'unit')

placement_lib = static_library('test_placement', 'placement.c', link_with : image_lib,
  dependencies : [png_dep, cjson_dep, m_dep])
test_figure_task2 = executable('test_figure_task2', 'test_figure_task2.c',
  link_with : [placement_lib, image_lib], dependencies : [core_dep])
test('figure-task2', test_figure_task2, env : test_env, timeout : 120, suite : 'figure')
test_figures = executable('test_figures', 'test_figures.c',
  link_with : [placement_lib, image_lib], dependencies : [core_dep])
test('figures', test_figures, env : test_env, timeout : 300, suite : 'figure', priority : 12)
test('tasks-cli', bash, args : [files('test_tasks_cli.sh')], env : test_env, timeout : 300, depends : shipped, suite : ['cli', 'slow'], priority : 45)

test_anim = executable('test_anim', 'test_anim.c', link_with : [placement_lib, image_lib],
  dependencies : [core_dep])
test('animation', test_anim, env : test_env, timeout : 300, suite : 'output', priority : 6)
test('video', bash, args : [files('test_video.sh')], env : test_env, timeout : 300, suite : ['output', 'slow'], priority : 20)
test('safety', bash, args : [files('test_safety.sh')], env : test_env, timeout : 600, suite : ['cli', 'slow'], priority : 50)
# Scene names apogee reserves are refused; a user's deep folders are carried
# over or refused by name, never lost (issue 24, points 1 and 2).
test('reserved', bash, args : [files('test_reserved.sh')], env : test_env, timeout : 120, suite : 'cli')
# Input and messages hardened (issue 24, points 14, 16, 18, 19, 20).
test('hardening', bash, args : [files('test_hardening.sh')], env : test_env, timeout : 300, suite : ['cli', 'slow'], priority : 48)

test_layout = executable('test_layout', 'test_layout.c',
  link_with : [placement_lib, image_lib], dependencies : [core_dep])
test('layout', test_layout, env : test_env, timeout : 600, suite : ['figure', 'slow'], priority : 30)

# docs/tasks.md's key and quantity tables are `apogee --keys N` (tools/readme-keys.sh),
# and every task has its section, scene and quantities.
test('readme-keys', bash, args : [files('test_readme_keys.sh')], env : test_env, suite : 'unit')

# Task 11's globe panel decoded: markers, the hidden far side, the
# silhouette and the coastlines where the camera matrix puts them.
test_globe_image = executable('test_globe_image', 'test_globe_image.c', link_with : image_lib,
  dependencies : [core_dep])
test('globe-image', test_globe_image, env : test_env, timeout : 60, suite : 'figure')

# Sweeps: overlay curves in their colours, the colour bar, separate figures'
# shared axes, frames, and each value's quantities as if rendered alone.
test_sweep = executable('test_sweep', 'test_sweep.c', link_with : [placement_lib, image_lib],
  dependencies : [core_dep])
test('sweep', test_sweep, env : test_env, timeout : 300, suite : 'figure')

# The LaTeX example of docs/latex built with pdflatex (skips without it).
test('latex', bash, args : [files('test_latex.sh')], env : test_env, timeout : 300, suite : 'output')

# Vector figures: every shipped figure's PDF, SVG and EPS rasterised by
# pdftoppm, rsvg-convert and Ghostscript against apogee's own PNG (curve
# centres, mean difference); fonts, text, page sizes, the SVG's structure,
# reproducible bytes and the format key's errors from the command line.
test_vector = executable('test_vector', 'test_vector.c', link_with : image_lib,
  dependencies : [core_dep, png_dep, cjson_dep, m_dep])
test('vector', test_vector, env : test_env, timeout : 240, suite : ['output', 'slow'], priority : 35)
test('vector-cli', bash, args : [files('test_vector.sh')], env : test_env, timeout : 240, suite : ['output', 'slow'], priority : 22)

# The vector backends' geometry: polygons and paths cut to the guard box,
# marker outlines and culling.
test_vector_geom = executable('test_vector_geom', 'test_vector_geom.c', dependencies : core_dep)
test('vector-geom', test_vector_geom, timeout : 60, suite : 'unit')

# One scene, every spelling of its path: the same bytes (issue 13).
test('stable-bytes', bash, args : [files('test_stable.sh')], env : test_env, timeout : 120, suite : 'cli', priority : 8)

# The manual page against --help (every option, key and task), rendered by
# man(1) without warnings; `meson install --destdir` puts the binary and
# the page where `man` finds them.
test('man', bash, args : [files('test_man.sh')], env : test_env, timeout : 120, suite : 'cli')
test('incremental', bash, args : [files('test_incremental.sh')], env : test_env, timeout : 300, suite : 'cli', priority : 15)
test('shard', bash, args : [files('test_shard.sh')], env : test_env, timeout : 900, depends : shipped, suite : ['cli', 'slow'], priority : 130)

# --compare against a baseline run: statuses, rtol and --image-tol, diff
# images whose highlight is exactly where the PNGs differ, frame diffs,
# new and missing items, broken baselines (test_compare.sh).
test('compare', bash, args : [files('test_compare.sh')], env : test_env, timeout : 300, suite : ['cli', 'slow'], priority : 25)

# --gallery: OUT/index.html checked as HTML (self-contained, escaped, every
# file linked, every thumbnail the image shrunk by area) and in headless
# Chromium, whose screenshot must show every thumbnail pixel for pixel;
# with --compare the changed items first with their diff images.
test('gallery', bash, args : [files('test_gallery.sh')], env : test_env, timeout : 300, depends : shipped, suite : ['output', 'slow'], priority : 90)

# Animation frames' band encoder (src/png/pngframes.c) against libpng: the
# same pixels for every size, orientation and change, the same bytes from a
# fresh or a warm cache and from 2 threads, pngcheck, the band hash.
test_png_frames = executable('test_png_frames', 'test_pngframes.c',
  dependencies : [core_dep, png_dep, zlib_dep, thread_dep])
test('png-frames', test_png_frames, timeout : 120, suite : 'unit')

# The frames' deflate (src/png/deflate_rle.c) against zlib's inflate: noise,
# filtered rows, runs, joined streams, codes cut to 15 bits; the size
# against zlib's RLE strategy.
test_deflate_rle = executable('test_deflate_rle', 'test_deflate_rle.c',
  dependencies : [core_dep, zlib_dep])
test('deflate-rle', test_deflate_rle, timeout : 120, suite : 'unit')

# The bands' Adler-32 (src/png/adler32.c, AVX2) against zlib's: every
# length to 20000 at every alignment, all 0xff, megabytes, continued sums.
test_adler32 = executable('test_adler32', 'test_adler32.c',
  dependencies : [core_dep, zlib_dep])
test('adler32', test_adler32, timeout : 60, suite : 'unit')

# The animation clock (issue 14): every frame's box drawn here through the
# renderer with the reading the keys give (frames, duration, speed; the
# decimals the step needs), pixel for pixel; clock = off changes the box
# alone; a 64x64 animation.
test_clock = executable('test_clock', 'test_clock.c', link_with : image_lib,
  dependencies : [core_dep, cjson_dep])
test('clock', test_clock, env : test_env, timeout : 120, suite : 'output', priority : 6)

# Animation frames (issue 14) decoded with PIL (tests/frames_check.py):
# every task's 120 frames from the band encoder and from libpng alike, the
# same bytes for -j 1, 2, 4 and a rerun, a steady trail, reveal, hostile keys.
test('frames', bash, args : [files('test_frames.sh')], env : test_env, timeout : 300, suite : ['output', 'slow'], priority : 70)

# Random figures (issue 23): 300 seeded figures over every task, size,
# font size, legend value, sweeps and titles, each checked from its PNG
# and summary.json: text inside, apart, inked and at its role's size
# against FreeType's own setting (never shrunk), no legend on a curve or
# marker, ticks by 1, 2, 2.5 or 5 x 10^n with three labels.
sys_python = find_program('/usr/bin/python3', required : false)
if sys_python.found()
  # The code's shape (CONTRIBUTING.md): files of at most 1000 lines,
  # functions of at most 120, one prefix per module, the folders' layers,
  # every cited document in the repository.
  test('shape', sys_python, args : [files('test_shape.py')], env : py_env, suite : 'unit')
  # The documents: every link and anchor resolves, the README's option
  # table is --help's, docs/scene.md describes every key of every item.
  test('docs', sys_python, args : [files('test_docs.py')], env : py_env, suite : 'unit')
  # A Japanese title in DejaVu Sans: its glyphs from fontconfig's CJK
  # fallback in PNG, PDF, EPS and SVG, measured against FreeType's own.
  test('font-fallback', sys_python, args : [files('test_fallback.py')], env : py_env,
       timeout : 120, suite : 'figure', priority : 5)
  # Small figures keep their plot: shares at 85x60 mm, the short title,
  # axes that end past the data, a grid that settles, the legend given up
  # alone.
  test('column-fit', sys_python, args : [files('test_column_fit.py')], env : py_env,
       timeout : 120, suite : 'figure', priority : 5)
  test('property', sys_python, args : [files('test_property.py')], env : py_env,
       timeout : 600, suite : ['figure', 'slow'], priority : 39)
  # Issue 25: every number against a reference written from the equations
  # (mpmath, SciPy's DOP853): task 6's longest path, tasks 9 and 10 at
  # rk45's defaults to 1e-6 with honest error estimates, fixed steps'
  # estimates within 3x, task 7's heights, the defaults as printed, task 8's
  # contacts over 10000 rebounds, and no digit a text shows that its error
  # does not support.
  test('numerics', sys_python, args : [files('test_numerics.py')], env : py_env,
       timeout : 600, depends : shipped, suite : ['figure', 'slow'], priority : 38)
  # Issue 26: dots every 0.1 s on every path, where the equations put the
  # ball (task 2's closed form, task 9 by SciPy), at 85 mm and 1600 px;
  # counts, auto steps, the cap with its warning, errors.
  # Issue 27: every series, marker and arrow colour of the shipped scenes
  # and of sweeps, arrows and energy panels drawn here at 3:1 or more
  # against white; sweeps ordered by value in greyscale, two keys as colour
  # and line style; the alternative text in the SVG, PDF, PNG, summary.json
  # and gallery, with the results it must name, and alt = ... replacing it.
  test('access', sys_python, args : [files('test_access.py')], env : py_env,
       timeout : 300, depends : shipped, suite : 'figure', priority : 26)
  test('time-marks', sys_python, args : [files('test_time_marks.py')], env : py_env,
       timeout : 300, suite : 'figure', priority : 10)
  # vectors: every arrow of tasks 2, 9 and 11 (figures at five times and at
  # time marks, animation frames) where the equations put it, at 85 mm and
  # 1600 px: base, direction within 1 degree and length within 1 px of
  # px_per_unit x |v|, |a|, m g, m k |v| v, in summary.json and measured in
  # the PNG's pixels; the scales against sqrt(w h)/6 at extremes, the
  # legend's scale bar, labels, errors and the no-mass warning.
  test('vectors', sys_python, args : [files('test_vectors.py')], env : py_env,
       timeout : 300, suite : ['figure', 'slow'], priority : 64)
  # energy = on: the Energy panel's kinetic, potential, total, drag_work and
  # bounce_loss from the CSV against the closed form (tasks 1, 2, 4, 6),
  # SciPy's DOP853 with the drag's work integrated (tasks 9, 10), the
  # bounces' (1 - e^2) m v_y^2 / 2 (task 8), v^2/2 - G M / r (task 11);
  # verlet's second order; the launch, apogee and landing records.
  test('energy', sys_python, args : [files('test_energy.py')], env : py_env,
       timeout : 300, suite : 'figure', priority : 10)
  # Issue 26: object = baseball ... against the rule books' ranges and the
  # papers' drag coefficients, overrides, sweeps, titles and a typo.
  test('objects', sys_python, args : [files('test_objects.py')], env : py_env,
       timeout : 120, suite : 'figure', priority : 8)
  # Every shipped animation frame by frame, reveal on against off (both at
  # half the pixels): results appear when the motion reaches them, on every
  # panel.
  test('reveal', sys_python, args : [files('test_reveal.py')], env : py_env,
       timeout : 600, suite : ['output', 'slow'], priority : 160)
endif
