# A report's figures as a meson target: `meson setup build && ninja -C build`
# renders figures.ini into build/figures/, and ninja runs apogee again only
# when figures.ini or a font it uses changes (apogee's --depfile says
# which files those are). apogee itself skips the items that are up to
# date, so editing one figure's keys re-renders that figure alone.
project('report-figures', meson_version : '>=0.56')

apogee = find_program('apogee')

custom_target('figures',
  input : files('figures.ini'),
  output : 'figures',
  depfile : 'figures.d',
  command : [apogee, '-q', '-o', '@OUTPUT@', '--depfile', '@DEPFILE@', '@INPUT@'],
  build_by_default : true)
