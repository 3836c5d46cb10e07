# Task 1: the fixed-step model, stepped here; the final step cut at y = 0.
load dir.'/common.gp'
th = theta * deg
vx = u * cos(th); vy = u * sin(th); xx = 0.0; yy = h * 1.0
steps = 0
set print $pts
print sprintf("%.9g %.9g", xx, yy)
done = 0
while (!done) {
    yn = yy + vy * dt - 0.5 * g * dt * dt
    steps = steps + 1
    if (yn <= 0) {
        tau = (vy + sqrt(vy * vy + 2.0 * g * yy)) / g
        xx = xx + vx * tau
        print sprintf("%.9g 0", xx)
        done = 1
    } else {
        xx = xx + vx * dt; yy = yn; vy = vy - g * dt
        print sprintf("%.9g %.9g", xx, yy)
    }
}
unset print
T = (steps - 1) * dt + tau
R = xx
set title sprintf("Task 1: fixed-step model  —  u = %g m/s, θ = %g°, h = %g m, g = %g m/s², Δt = %g s", u, theta, h, g, dt) font ",15"
set xrange [0:*]
set yrange [0:*]
set label 1 sprintf("R = %.2f m", R) at R, 0 right offset -1, 1
plot $pts using 1:2 with linespoints ls 1 lw 1.5 pt 7 ps 0.6 title sprintf("Fixed-step model: Δt = %g s, %d steps", dt, steps), \
     '+' using (0):(h) every ::0::0 with points lc rgb "#009E73" pt 5 ps 1.5 title sprintf("Launch (0, %g) m", h), \
     '+' using (R):(0) every ::0::0 with points lc rgb "#D55E00" pt 13 ps 1.8 title sprintf("Landing: R = %.2f m, T = %.2f s", R, T)
set output
