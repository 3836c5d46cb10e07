project('apogee', 'c',
  version : '0.1.0',
  license : 'MIT',
  meson_version : '>= 0.63',
  default_options : ['c_std=c11', 'warning_level=3', 'buildtype=release',
                     'b_ndebug=if-release'])

cc = meson.get_compiler('c')
if get_option('fuzz')
  if cc.get_id() != 'clang'
    error('-Dfuzz=true needs clang: CC=clang meson setup build-fuzz -Dfuzz=true')
  endif
  # Everything the harnesses reach is instrumented for coverage and checked.
  # The macro is libFuzzer's convention: smaller work budgets (integrate.h).
  add_project_arguments('-fsanitize=fuzzer-no-link,address,undefined',
                        '-DFUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION', language : 'c')
  add_project_link_arguments('-fsanitize=address,undefined', language : 'c')
endif
add_project_arguments('-D_XOPEN_SOURCE=700', '-Wshadow', '-Wstrict-prototypes',
                      '-Wmissing-prototypes',
                      language : 'c')

m_dep       = cc.find_library('m')
thread_dep  = dependency('threads')
# The GL context: OSMesa where it exists (Mesa before 25.1), else EGL with
# no surface (src/render/glctx_egl.c); -Dgl picks one.
gl_choice = get_option('gl')
osmesa_dep = dependency('osmesa', required : gl_choice == 'osmesa')
if gl_choice == 'egl' or (gl_choice == 'auto' and not osmesa_dep.found())
  gl_deps = [dependency('egl')]
  glctx_src = files('src/render/glctx_egl.c')
  gl_backend = 'egl'
else
  # Headers only: libOSMesa is opened at run time (src/render/glctx_osmesa.c).
  gl_deps = [osmesa_dep.partial_dependency(compile_args : true), cc.find_library('dl')]
  glctx_src = files('src/render/glctx_osmesa.c')
  gl_backend = 'osmesa'
endif
message('OpenGL context: ' + gl_backend)
png_dep     = dependency('libpng')
ft_dep      = dependency('freetype2')
fc_dep      = dependency('fontconfig')
inih_dep    = dependency('inih')
cjson_dep   = dependency('libcjson')
cairo_dep   = dependency('cairo', version : '>= 1.16')   # PDF and EPS (src/vector)
zlib_dep    = dependency('zlib')

python = find_program('python3')

# Every shader in shaders/ is a real GLSL file, embedded into the binary here.
shader_files = files(
  'shaders/common.vert',
  'shaders/line.frag',
  'shaders/marker.frag',
  'shaders/solid.frag',
  'shaders/composite.frag',
  'shaders/text.frag',
  'shaders/sphere.frag',
)
shaders_c = custom_target('shaders.c',
  input : shader_files,
  output : 'shaders.c',
  command : [python, files('tools/embed_shaders.py'), '@OUTPUT@', '@INPUT@'])

# The coastlines (data/land-110m.txt, from Natural Earth by
# tools/coastlines.py), embedded the same way.
data_c = custom_target('data.c',
  input : files('data/land-110m.txt'),
  output : 'data.c',
  command : [python, files('tools/embed_shaders.py'), '--prefix', 'apogee_data_', '@OUTPUT@',
             '@INPUT@'])

conf = configuration_data()
conf.set_quoted('APOGEE_VERSION', meson.project_version())
configure_file(output : 'apogee_config.h', configuration : conf)

core_src = files(
  'src/core/err.c',
  'src/core/mem.c',
  'src/core/strbuf.c',
  'src/core/fs.c',
  'src/core/vec.c',
  'src/core/utf8.c',
  'src/core/shortest.c',
  'src/scene/read.c',
  'src/scene/values.c',
  'src/scene/keys.c',
  'src/scene/validate.c',
  'src/scene/suggest.c',
  'src/figure/dlist.c',
  'src/figure/plot.c',
  'src/figure/ticks.c',
  'src/figure/layout/text.c',
  'src/figure/layout/axes.c',
  'src/figure/layout/grid.c',
  'src/figure/layout/legend.c',
  'src/figure/layout/annotate.c',
  'src/figure/layout/plan.c',
  'src/figure/layout/draw.c',
  'src/figure/layout/frame.c',
  'src/figure/layout/readout.c',
  'src/figure/layout/arrows.c',
  'src/figure/occupancy.c',
  'src/figure/colormap.c',
  'src/figure/overlay.c',
  'src/figure/alt.c',
  'src/geo/coast.c',
  'src/geo/globe.c',
  'src/task/task.c',
  'src/task/common.c',
  'src/task/energy.c',
  'src/simplify/rdp.c',
  'src/text/font.c',
  'src/render/render.c',
  'src/render/render_draw.c',
  'src/render/render_text.c',
  'src/render/render_damage.c',
  'src/vector/vector.c',
  'src/vector/cairo.c',
  'src/vector/svg.c',
  'src/png/pngwrite.c',
  'src/png/pngframes.c',
  'src/png/deflate_rle.c',
  'src/png/adler32.c',
  'src/render/gl_api.c',
  'src/png/pngread.c',
  'src/output/writer.c',
  'src/output/schema.c',
  'src/output/summary.c',
  'src/core/sha256.c',
  'src/output/video.c',
  'src/output/stage.c',
  'src/output/merge.c',
  'src/output/compare.c',
  'src/output/compare_files.c',
  'src/output/compare_values.c',
  'src/output/gallery.c',
  'src/output/page.c',
  'src/output/csv.c',
  'src/output/depfile.c',
  'src/output/shares.c',
  'src/options.c',
  'src/pipeline.c',
  'src/pipeline_item.c',
  'src/pipeline_frames.c',
  'src/pipeline_check.c',
  'src/pipeline_fonts.c',
  'src/sweep/sweep.c',
)

# The models and the tasks are every file of their folders: a new task is a
# model (src/model/NAME.c and .h) and a task file (src/task/NN_NAME.c, task
# number NN), and the table of tasks is written from the task files' names.
# Run `meson setup --reconfigure build` after adding one.
glob = 'import glob, sys; print(*sorted(glob.glob(sys.argv[1])), sep=chr(10))'
model_src = files(run_command(python, '-c', glob,
  meson.project_source_root() / 'src/model/*.c', check : true).stdout().strip().split('\n'))
# Every other file of src/task/ is a task: tools/task_table.py refuses one
# not named NN_NAME.c rather than leave it out.
task_glob = 'import glob, os, sys; print(*sorted(f for f in glob.glob(sys.argv[1]) if os.path.basename(f) not in ("task.c", "common.c", "energy.c")), sep=chr(10))'
task_files = files(run_command(python, '-c', task_glob,
  meson.project_source_root() / 'src/task/*.c', check : true).stdout().strip().split('\n'))
task_table_c = custom_target('task_table.c',
  input : task_files,
  output : 'task_table.c',
  command : [python, files('tools/task_table.py'), '@OUTPUT@', '@INPUT@'])

inc = include_directories('src', '.')
core_deps = [m_dep, thread_dep, png_dep, zlib_dep, ft_dep, fc_dep, inih_dep,
             cjson_dep, cairo_dep] + gl_deps

core_lib = static_library('apogee_core', core_src, glctx_src, model_src, task_files, task_table_c,
  shaders_c, data_c,
  include_directories : inc,
  dependencies : core_deps)
core_dep = declare_dependency(link_with : core_lib, include_directories : inc,
  dependencies : core_deps)

apogee = executable('apogee', 'src/main.c',
  dependencies : core_dep,
  install : true)
# The manual page, checked against --help by tests/test_man.sh.
install_man('docs/apogee.1')

subdir('tests')
subdir('tests/fuzz')
