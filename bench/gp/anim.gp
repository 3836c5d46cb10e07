# Task 8's bouncing-ball animation in gnuplot (pngcairo), one PNG a frame,
# written as a gnuplot user would: the path is computed here in closed form
# (constant acceleration, so it is what Verlet stepping gives) into a
# datablock, then one `plot` per frame with `set output` to the frame's file.
#
# gnuplot -e "out='DIR'; frames=300; W=1600; H=1000; u=5; theta=45; h=10; g=9.81; e=0.7; bounces=6; dt=0.01" anim.gp
# writes DIR/frame_00000.png ...

set terminal pngcairo size W,H font "DejaVu Sans,12" linewidth 1
set encoding utf8

# --- the path: every dt from each leg's start, plus each exact contact ---
ncont = (e > 0) ? bounces + 1 : 1
array tc[ncont]          # contact times
array xc[ncont]          # contact positions
array vyl[ncont]         # v_y at the start of each leg
array y0l[ncont]         # height at the start of each leg
th = theta * pi / 180.0
vx = u * cos(th)
vy = u * sin(th)
y0 = h * 1.0
t0 = 0.0
set print $path
do for [k = 1:ncont] {
    vyl[k] = vy
    y0l[k] = y0
    tau = (vy + sqrt(vy * vy + 2.0 * g * y0)) / g
    n = floor(tau / dt)
    if (n * dt >= tau) { n = n - 1 }
    do for [j = (k == 1 ? 0 : 1):n] {
        s = j * dt
        print sprintf("%.9g %.9g %.9g", t0 + s, vx * (t0 + s), y0 + vy * s - 0.5 * g * s * s)
    }
    t0 = t0 + tau
    tc[k] = t0
    xc[k] = vx * t0
    print sprintf("%.9g %.9g 0", t0, xc[k])
    vy = e * (g * tau - vy)
    y0 = 0.0
}
unset print
set print $contacts
do for [k = 1:ncont] { print sprintf("%.9g 0", xc[k]) }
unset print
t_end = tc[ncont]
path_key = sprintf("Path: e = %g, %d rebound%s", e, ncont - 1, ncont == 2 ? "" : "s")
cont_key = sprintf("Contacts: %d, the last at t = %.2f s, x = %.2f m", ncont, t_end, xc[ncont])

# --- the static parts ---
set title sprintf("Task 8: bouncing ball — u = %g m/s, θ = %g°, h = %g m, e = %g, Δt = %g s", \
                  u, theta, h, e, dt) font ",14"
set xlabel "Horizontal distance x (m)"
set ylabel "Height y (m)"
set xrange [0:30]
set yrange [0:11]
set grid back linecolor rgb "#d8d8d8" linewidth 1 dashtype solid
set border 15 lw 1
set tics out nomirror
set key top right box opaque reverse Left spacing 1.2 samplen 3
set lmargin at screen 0.05
set rmargin at screen 0.98
set tmargin at screen 0.94
set bmargin at screen 0.07
set style line 1 lc rgb "#0072B2" lw 2.6                     # trail
set style line 2 lc rgb "#B3D4E8" lw 2.6                     # faint full path
set style line 3 lc rgb "#D55E00" pt 7 ps 1.6                # contacts
set style line 4 lc rgb "#0072B2" pt 7 ps 2.6                # ball
set style line 5 lc rgb "#FFFFFF" pt 7 ps 3.2                # its white rim

# --- the frames ---
do for [i = 0:frames - 1] {
    tn = (frames > 1) ? t_end * i / (frames - 1.0) : t_end
    k = 1
    while (k < ncont && tn > tc[k]) { k = k + 1 }
    ts = (k == 1) ? 0.0 : tc[k - 1]
    s = tn - ts
    bx = vx * tn
    by = y0l[k] + vyl[k] * s - 0.5 * g * s * s
    by = (by < 0) ? 0 : by
    # the trail's last sampled point, then the ball
    sl = floor(s / dt) * dt
    lx = vx * (ts + sl)
    ly = y0l[k] + vyl[k] * sl - 0.5 * g * sl * sl
    set arrow 1 from lx, ly to bx, by nohead ls 1 front
    set output sprintf("%s/frame_%05d.png", out, i)
    plot $path using 2:3 with lines ls 2 notitle, \
         $path using 2:($1 <= tn ? $3 : NaN) with lines ls 1 title path_key, \
         $contacts using 1:2 with points ls 3 title cont_key, \
         '+' using (bx):(by) every ::0::0 with points ls 5 notitle, \
         '+' using (bx):(by) every ::0::0 with points ls 4 notitle
}
set output
