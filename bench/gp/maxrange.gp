# Task 4: a trajectory against the maximum-range one.
load dir.'/common.gp'
th = theta * deg
R = Rof(u, th, h, g)
tmax = asin(1.0 / sqrt(2.0 + 2.0 * g * h / (u * u)))
Rmax = u / g * sqrt(u * u + 2.0 * g * h)
set title sprintf("Task 4: a trajectory against the maximum-range one  —  u = %g m/s, θ = %g°, h = %g m, g = %g m/s²", u, theta, h, g) font ",15"
set xrange [0:*]
set yrange [0:*]
set label 1 sprintf("R_{max} = %.2f m", Rmax) at Rmax, 0 right offset -1, 1
set label 2 sprintf("R = %.2f m", R) at R, 0 right offset -1, 1
plot sample [x=0:R] '+' using (x):(yof(x, u, th, h, g)) with lines ls 1 title sprintf("θ = %g°: R = %.2f m", theta, R), \
     [x=0:Rmax] '+' using (x):(yof(x, u, tmax, h, g)) with lines ls 12 title sprintf("Maximum range: θ = %.2f°, R_{max} = %.2f m", tmax / deg, Rmax), \
     '+' using (Rmax):(0) every ::0::0 with points lc rgb "#D55E00" pt 13 ps 1.8 notitle, \
     '+' using (R):(0) every ::0::0 with points lc rgb "#0072B2" pt 7 ps 1.5 notitle
set output
