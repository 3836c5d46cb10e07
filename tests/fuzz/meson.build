# The fuzz harnesses. In the normal build each is linked with replay.c and
# replays its corpus as a test; with -Dfuzz=true (CC=clang) they are also
# built as libFuzzer binaries.
fuzz_scene_replay = executable('fuzz_scene_replay', 'fuzz_scene.c', 'replay.c',
  dependencies : core_dep)
test('fuzz-corpus', fuzz_scene_replay,
  args : [meson.current_source_dir() / 'corpus' / 'scene',
          meson.project_source_root() / 'scenes'],
  timeout : 300)

if get_option('fuzz')
  fuzz_flags = ['-fsanitize=fuzzer,address,undefined']
  executable('fuzz_scene', 'fuzz_scene.c', dependencies : core_dep,
    c_args : fuzz_flags, link_args : fuzz_flags)
endif
