# Task 6: path lengths; s(theta) and R(theta) over 0..90 degrees, max of s.
load dir.'/common.gp'
th = theta * deg
tmax = asin(1.0 / sqrt(2.0 + 2.0 * g * h / (u * u)))
F(z) = (asinh(z) + z * sqrt(1.0 + z * z)) / 2.0
sof(a) = (a >= pi / 2 - 1e-12) ? u * u / g + h : \
         u * u * cos(a)**2 / g * (F(tan(a)) - F(tan(a) - g * Rof(u, a, h, g) / (u * u * cos(a)**2)))
# the longest path, by sampling 0..90 degrees in 0.1 degree steps
smax = -1; dmax = 0
do for [i = 0:900] { d = i / 10.0; sv = sof(d * deg); if (sv > smax) { smax = sv; dmax = d } }
set multiplot layout 1, 2 title sprintf("Task 6: distance travelled along the path  —  u = %g m/s, θ = %g°, h = %g m, g = %g m/s²", u, theta, h, g) font ",15"
unset title
set title "Trajectories and their path lengths s"
set xrange [0:*]
set yrange [0:*]
set key bottom left
plot sample [x=0:Rof(u, th, h, g)] '+' using (x):(yof(x, u, th, h, g)) with lines ls 1 title sprintf("θ = %g°: s = %.2f m", theta, sof(th)), \
     [x=0:Rof(u, tmax, h, g)] '+' using (x):(yof(x, u, tmax, h, g)) with lines ls 12 title sprintf("Maximum range, θ = %.2f°: s = %.2f m", tmax / deg, sof(tmax))
set title "Path length and range against launch angle"
set xlabel "Launch angle θ (°)"
set ylabel "Distance (m)"
set xrange [0:100]
set samples 901
set label 1 sprintf("s_{max} = %.2f m", smax) at dmax, smax center offset 0, 1.2
plot sample [x=0:90] '+' using (x):(sof(x * deg)) with lines ls 1 title "Path length s(θ)", \
     [x=0:90] '+' using (x):(Rof(u, x * deg, h, g)) with lines ls 4 title "Range R(θ)", \
     '+' using (dmax):(smax) every ::0::0 with points lc rgb "#D55E00" pt 7 ps 1.5 title sprintf("Longest path: θ = %.2f°, s = %.2f m", dmax, smax)
unset multiplot
set output
