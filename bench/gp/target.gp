# Task 3: low ball, high ball and minimum-speed paths through (X, Y).
load dir.'/common.gp'
Yp = Y - h
umin = sqrt(g * (Yp + sqrt(X * X + Yp * Yp)))
tmin = atan(umin * umin / (g * X))
disc = u**4 - g * (g * X * X + 2.0 * Yp * u * u)
reach = disc >= 0
lo = reach ? atan((u * u - sqrt(disc)) / (g * X)) : 0
hi = reach ? atan((u * u + sqrt(disc)) / (g * X)) : 0
set title sprintf("Task 3: through a fixed point (X, Y)  —  X = %g m, Y = %g m, u = %g m/s, h = %g m, g = %g m/s²", X, Y, u, h, g) font ",15"
set xrange [0:*]
set yrange [0:*]
if (!reach) { set label 1 sprintf("out of reach at u = %g m/s", u) at graph 0.5, 0.5 center }
plot sample [x=0:(reach ? Rof(u, lo, h, g) : 0)] '+' using (x):((reach ? yof(x, u, lo, h, g) : NaN)) with lines ls 1 title sprintf("Low ball: θ = %.2f°, T = %.2f s", lo / deg, X / (u * cos(lo))), \
     [x=0:(reach ? Rof(u, hi, h, g) : 0)] '+' using (x):((reach ? yof(x, u, hi, h, g) : NaN)) with lines ls 2 title sprintf("High ball: θ = %.2f°, T = %.2f s", hi / deg, X / (u * cos(hi))), \
     [x=0:Rof(umin, tmin, h, g)] '+' using (x):(yof(x, umin, tmin, h, g)) with lines ls 13 title sprintf("Minimum speed: θ = %.2f°, u = %.1f m/s, T = %.2f s", tmin / deg, umin, X / (umin * cos(tmin))), \
     '+' using (X):(Y) every ::0::0 with points lc rgb "#000000" pt 3 ps 2.5 lw 2 title sprintf("Target (%g, %g) m", X, Y)
set output
