# Task 2: the exact trajectory from an equally spaced x array, apogee and R.
load dir.'/common.gp'
th = theta * deg
R = Rof(u, th, h, g); T = Tof(u, th, h, g)
xa = u * u * sin(th) * cos(th) / g; ya = h + (u * sin(th))**2 / (2.0 * g)
set samples points
set title sprintf("Task 2: exact trajectory and apogee  —  u = %g m/s, θ = %g°, h = %g m, g = %g m/s²", u, theta, h, g) font ",15"
set xrange [0:*]
set yrange [0:*]
set label 1 sprintf("(%.2f, %.2f) m", xa, ya) at xa, ya center offset 0, 1.2
plot sample [x=0:R] '+' using (x):(yof(x, u, th, h, g)) with lines ls 1 title "Trajectory", \
     '+' using (xa):(ya) every ::0::0 with points lc rgb "#D55E00" pt 7 ps 1.5 title sprintf("Apogee (%.2f, %.2f) m", xa, ya), \
     '+' using (R):(0) every ::0::0 with points lc rgb "#009E73" pt 13 ps 1.8 title sprintf("Range R = %.2f m (T = %.2f s)", R, T)
set output
