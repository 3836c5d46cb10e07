# Task 9: quadratic drag against drag-free flight, velocity Verlet, the
# landing interpolated in the final step; five panels and a results box.
load dir.'/common.gp'
k = cd * rho * A / (2.0 * m)
th = theta * deg
# pass 0 fills $drag, pass 1 $free, with rows t x y vx vy
array RES[4]
do for [pass = 0:1] {
    kk = (pass == 0) ? k : 0.0
    if (pass == 0) { set print $drag } else { set print $free }
    xx = 0.0; yy = h * 1.0; vx = u * cos(th); vy = u * sin(th); t = 0.0
    v = sqrt(vx * vx + vy * vy); ax = -kk * v * vx; ay = -g - kk * v * vy
    xap = 0; yap = yy
    print sprintf("%.9g %.9g %.9g %.9g %.9g", t, xx, yy, vx, vy)
    done = 0
    while (!done) {
        xn = xx + vx * dt + 0.5 * ax * dt * dt
        yn = yy + vy * dt + 0.5 * ay * dt * dt
        px = vx + ax * dt; py = vy + ay * dt; v = sqrt(px * px + py * py)
        bx = -kk * v * px; by = -g - kk * v * py
        vxn = vx + 0.5 * (ax + bx) * dt; vyn = vy + 0.5 * (ay + by) * dt
        if (yn <= 0) {
            f = yy / (yy - yn)
            t = t + f * dt; xx = xx + f * (xn - xx)
            print sprintf("%.9g %.9g 0 %.9g %.9g", t, xx, vx + f * (vxn - vx), vy + f * (vyn - vy))
            done = 1
        } else {
            xx = xn; yy = yn; vx = vxn; vy = vyn; t = t + dt; ax = bx; ay = by
            if (yy > yap) { yap = yy; xap = xx }
            print sprintf("%.9g %.9g %.9g %.9g %.9g", t, xx, yy, vx, vy)
        }
    }
    unset print
    RES[2 * pass + 1] = xx; RES[2 * pass + 2] = t
    if (pass == 0) { xad = xap; yad = yap }
}
set multiplot layout 2, 3 title sprintf("Task 9: quadratic air resistance  —  u = %g m/s, θ = %g°, h = %g m, cd = %g, ρ = %g kg/m³, A = %g m², m = %g kg", u, theta, h, cd, rho, A, m) font ",15"
set key bottom left
set xrange [0:*]
set title "Trajectory"; set yrange [0:*]
plot $free using 2:3 with lines ls 14 lw 2 title "Without drag", $drag using 2:3 with lines ls 1 lw 2 title "With drag"
set title "Height against time"; set xlabel "Time t (s)"
plot $free using 1:3 with lines ls 14 lw 2 title "Without drag", $drag using 1:3 with lines ls 1 lw 2 title "With drag"
set title "Horizontal velocity"; set ylabel "vx (m/s)"
plot $free using 1:4 with lines ls 14 lw 2 title "Without drag", $drag using 1:4 with lines ls 1 lw 2 title "With drag"
set title "Vertical velocity"; set ylabel "vy (m/s)"; set yrange [*:*]; set key top right
plot $free using 1:5 with lines ls 14 lw 2 title "Without drag", $drag using 1:5 with lines ls 1 lw 2 title "With drag"
set label 1 sprintf("Results\n\nk = cd ρ A / 2m = %.4g m^{-1}\nWith drag: R = %.2f m, T = %.2f s\n    apogee (%.2f, %.2f) m\nWithout drag: R = %.2f m, T = %.2f s\nDrag shortens the range by %.2f%%\nIntegrator: verlet, Δt = %g s", \
    k, RES[1], RES[2], xad, yad, RES[3], RES[4], 100 * (1 - RES[1] / RES[3]), dt) at screen 0.70, 0.44 left font ",13"
set title "Speed"; set ylabel "|v| (m/s)"; set yrange [0:*]; set key top left
plot $free using 1:(sqrt($4**2 + $5**2)) with lines ls 14 lw 2 title "Without drag", $drag using 1:(sqrt($4**2 + $5**2)) with lines ls 1 lw 2 title "With drag"
unset multiplot
set output
