# Task 5: the bounding parabola, the reachable region and the paths of task 3.
load dir.'/common.gp'
Yp = Y - h
umin = sqrt(g * (Yp + sqrt(X * X + Yp * Yp)))
tmin = atan(umin * umin / (g * X))
disc = u**4 - g * (g * X * X + 2.0 * Yp * u * u)
reach = disc >= 0
lo = reach ? atan((u * u - sqrt(disc)) / (g * X)) : 0
hi = reach ? atan((u * u + sqrt(disc)) / (g * X)) : 0
tmax = asin(1.0 / sqrt(2.0 + 2.0 * g * h / (u * u)))
Rmax = u / g * sqrt(u * u + 2.0 * g * h)
yb(x) = h + u * u / (2.0 * g) - g * x * x / (2.0 * u * u)
set title sprintf("Task 5: the bounding parabola  —  X = %g m, Y = %g m, u = %g m/s, h = %g m, g = %g m/s²", X, Y, u, h, g) font ",15"
set xrange [0:*]
set yrange [0:*]
set style fill transparent solid 0.17 noborder
plot sample [x=0:Rmax] '+' using (x):(0):(yb(x)) with filledcurves lc rgb "#56B4E9" title sprintf("Reachable at u = %g m/s", u), \
     [x=0:Rmax] '+' using (x):(yb(x)) with lines ls 17 title "Bounding parabola", \
     [x=0:Rmax] '+' using (x):(yof(x, u, tmax, h, g)) with lines ls 3 title sprintf("Maximum range: θ = %.4g°, R = %.0f m", tmax / deg, Rmax), \
     [x=0:(reach ? Rof(u, hi, h, g) : 0)] '+' using (x):((reach ? yof(x, u, hi, h, g) : NaN)) with lines ls 2 title sprintf("High ball: θ = %.2f°", hi / deg), \
     [x=0:(reach ? Rof(u, lo, h, g) : 0)] '+' using (x):((reach ? yof(x, u, lo, h, g) : NaN)) with lines ls 1 title sprintf("Low ball: θ = %.2f°", lo / deg), \
     [x=0:Rof(umin, tmin, h, g)] '+' using (x):(yof(x, umin, tmin, h, g)) with lines ls 4 lw 1.8 title sprintf("Minimum speed: θ = %.2f°, u = %.1f m/s", tmin / deg, umin), \
     '+' using (0):(h) every ::0::0 with points lc rgb "#000000" pt 7 ps 1.5 title sprintf("Launch (0, %g) m", h), \
     '+' using (X):(Y) every ::0::0 with points lc rgb "#000000" pt 3 ps 2.5 lw 2 title sprintf("Target (%g, %g) m", X, Y)
set output
