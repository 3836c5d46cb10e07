# Shared by the static task scripts: terminal, look, styles. Loaded after
# `reset` with `out`, `W`, `H` (and `fmt`, `DPI`) set; each script then
# draws one figure: pngcairo, or pdfcairo on a page of W x H px at DPI.
if (exists("fmt") && fmt eq "pdf") {
    set terminal pdfcairo size W / DPI, H / DPI font "DejaVu Sans,12" linewidth 1 enhanced
} else {
    set terminal pngcairo size W,H font "DejaVu Sans,12" linewidth 1 enhanced
}
set encoding utf8
set output out
set grid back linecolor rgb "#d8d8d8" linewidth 1 dashtype solid
set border 15 lw 1
set tics out nomirror
set key top right box opaque reverse Left spacing 1.2 samplen 3
set samples 1200
set xlabel "Horizontal distance x (m)"
set ylabel "Height y (m)"
set style line 1 lc rgb "#0072B2" lw 2.6                # blue
set style line 2 lc rgb "#D55E00" lw 2.6                # vermillion
set style line 3 lc rgb "#009E73" lw 2.6                # green
set style line 4 lc rgb "#E69F00" lw 2.6                # orange
set style line 5 lc rgb "#56B4E9" lw 2.6                # sky
set style line 6 lc rgb "#CC79A7" lw 2.6                # purple
set style line 7 lc rgb "#000000" lw 2.0                # black
set style line 11 lc rgb "#0072B2" lw 2.6 dt 2
set style line 12 lc rgb "#D55E00" lw 2.6 dt 2
set style line 13 lc rgb "#009E73" lw 2.6 dt 2
set style line 17 lc rgb "#000000" lw 2.0 dt 2
set style line 14 lc rgb "#E69F00" lw 2.6 dt 2
deg = pi / 180.0
# closed forms (docs/tasks.md): flight time, range, height along x
Tof(u, th, h, g) = (u * sin(th) + sqrt((u * sin(th))**2 + 2.0 * g * h)) / g
Rof(u, th, h, g) = u * cos(th) * Tof(u, th, h, g)
yof(x, u, th, h, g) = h + x * tan(th) - g * x * x / (2.0 * u * u * cos(th)**2)
