# Task 7: r(t) for every angle and y(x) continued below the launch height,
# with the local maximum and minimum of r marked on both panels.
load dir.'/common.gp'
n = words(angles)
array ANG[n]
do for [i = 1:n] { ANG[i] = word(angles, i) + 0.0 }
rr(t, s) = sqrt(abs(u * u * t * t - g * u * s * t**3 + g * g * t**4 / 4.0))
set print $ext
do for [i = 1:n] {
    s = sin(ANG[i] * deg); c = cos(ANG[i] * deg)
    if (s * s > 8.0 / 9) {
        do for [j = -1:1:2] {
            tt = 3.0 * u / (2.0 * g) * (s + j * sqrt(s * s - 8.0 / 9))
            print sprintf("%d %.9g %.9g %.9g %.9g", j, tt, rr(tt, s), u * c * tt, h + u * s * tt - g * tt * tt / 2.0)
        }
    }
}
unset print
set samples 1000
set multiplot layout 1, 2 title sprintf("Task 7: range against time  —  u = %g m/s, g = %g m/s², h = %g m, t_{end} = %g s", u, g, h, t_end) font ",15"
set title "Distance from the launch point against time"
set xlabel "Time t (s)"
set ylabel "Distance from launch r (m)"
set xrange [0:*]
set yrange [0:*]
set key top left
plot for [i=1:n] [x=0:t_end] '+' using (x):(rr(x, sin(ANG[i] * deg))) with lines ls i lw 2 title sprintf("θ = %g°", ANG[i]), \
     $ext using 2:($1 < 0 ? $3 : NaN) with points lc rgb "#000000" pt 9 ps 1.5 title "Local maximum of r", \
     $ext using 2:($1 > 0 ? $3 : NaN) with points lc rgb "#000000" pt 5 ps 1.3 title "Local minimum of r"
set title "Trajectories, continued below the launch height"
set xlabel "Horizontal distance x (m)"
set ylabel "Height y (m)"
set yrange [*:*]
unset key
plot for [i=1:n] [x=0:t_end] '+' using (u * cos(ANG[i] * deg) * x):(h + u * sin(ANG[i] * deg) * x - g * x * x / 2.0) with lines ls i lw 2, \
     $ext using 4:($1 < 0 ? $5 : NaN) with points lc rgb "#000000" pt 9 ps 1.5, \
     $ext using 4:($1 > 0 ? $5 : NaN) with points lc rgb "#000000" pt 5 ps 1.3
unset multiplot
set output
