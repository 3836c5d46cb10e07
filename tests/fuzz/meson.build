# The fuzz harnesses. In the normal build each is linked with replay.c and
# replays its corpus as a test; with -Dfuzz=true (CC=clang) they are also
# built as libFuzzer binaries.
fuzz_scene_replay = executable('fuzz_scene_replay', 'fuzz_scene.c', 'replay.c',
  dependencies : core_dep)
test('fuzz-corpus', fuzz_scene_replay,
  args : [meson.current_source_dir() / 'corpus' / 'scene',
          meson.project_source_root() / 'scenes'],
  timeout : 300)
fuzz_png_replay = executable('fuzz_png_replay', 'fuzz_png.c', 'replay.c',
  dependencies : core_dep)
test('fuzz-png-corpus', fuzz_png_replay,
  args : [meson.current_source_dir() / 'corpus' / 'png'],
  timeout : 120)
fuzz_summary_replay = executable('fuzz_summary_replay', 'fuzz_summary.c', 'replay.c',
  dependencies : core_dep)
test('fuzz-summary-corpus', fuzz_summary_replay,
  args : [meson.current_source_dir() / 'corpus' / 'summary'],
  timeout : 120)

if get_option('fuzz')
  fuzz_flags = ['-fsanitize=fuzzer,address,undefined']
  executable('fuzz_scene', 'fuzz_scene.c', dependencies : core_dep,
    c_args : fuzz_flags, link_args : fuzz_flags)
  executable('fuzz_png', 'fuzz_png.c', dependencies : core_dep,
    c_args : fuzz_flags, link_args : fuzz_flags)
  executable('fuzz_summary', 'fuzz_summary.c', dependencies : core_dep,
    c_args : fuzz_flags, link_args : fuzz_flags)
endif
