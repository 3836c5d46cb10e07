# Task 8: the bouncing path (closed form per leg: constant acceleration, so
# exactly what Verlet gives), sampled every dt plus each contact.
load dir.'/common.gp'
ncont = (e > 0) ? bounces + 1 : 1
th = theta * deg
vx = u * cos(th); vy = u * sin(th); y0 = h * 1.0; t0 = 0.0
set print $cont
unset print
set print $path
do for [k = 1:ncont] {
    tau = (vy + sqrt(vy * vy + 2.0 * g * y0)) / g
    nn = floor(tau / dt)
    if (nn * dt >= tau) { nn = nn - 1 }
    do for [j = (k == 1 ? 0 : 1):nn] {
        s = j * dt
        print sprintf("%.9g %.9g", vx * (t0 + s), y0 + vy * s - 0.5 * g * s * s)
    }
    t0 = t0 + tau
    print sprintf("%.9g 0", vx * t0)
    set print $cont append
    print sprintf("%.9g 0", vx * t0)
    set print $path append
    vy = e * (g * tau - vy); y0 = 0.0
}
unset print
set title sprintf("Task 8: bouncing ball  —  u = %g m/s, θ = %g°, h = %g m, e = %g, Δt = %g s", u, theta, h, e, dt) font ",15"
set xrange [0:*]
set yrange [0:*]
plot $path using 1:2 with lines ls 1 title sprintf("Path: e = %g, %d rebound%s", e, ncont - 1, ncont == 2 ? "" : "s"), \
     $cont using 1:2 with points lc rgb "#D55E00" pt 7 ps 1.5 title sprintf("Contacts: %d, the last at t = %.2f s, x = %.2f m", ncont, t0, vx * t0)
set output
