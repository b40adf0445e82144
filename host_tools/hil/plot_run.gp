# gnuplot -e "csv='run.csv'; out='run.png'; title='...'" host_tools/hil/plot_run.gp
# Optional: length = L0 in m, speed = sqrt(g L0) in m/s: the apex states are then drawn in SI
# (the CSV holds the bus's model units).
# Apex y and xd vs step with the goals, falls (red x) and fallbacks (orange triangles) marked;
# planner latency over the bus per step (ms).
if (!exists("csv")) csv = 'run.csv'
if (!exists("out")) out = 'run.png'
if (!exists("title")) title = 'HIL run'
si = exists("length") && exists("speed")
if (!si) { length = 1.0; speed = 1.0 }
set terminal pngcairo size 1400,1000 noenhanced
set output out
set datafile separator ','
set key outside right top
set multiplot layout 3,1 title title
set grid
# columns: 1 step 4 y 5 xd 8 goal_y 9 goal_xd 15 fallback 20 latency_us 23 fall
set ylabel (si ? 'apex y (m)' : 'apex y (l0)')
plot csv using 1:($4 * length) every ::1 with lines lw 1.2 lc rgb '#1f77b4' title 'y', \
     csv using 1:($8 * length) every ::1 with steps lw 1.5 lc rgb '#2ca02c' dt 2 title 'goal y', \
     csv using 1:($15 == 1 ? $4 * length : 1/0) every ::1 with points pt 9 ps 0.8 lc rgb '#ff7f0e' title 'fallback', \
     csv using 1:($23 == 1 ? $4 * length : 1/0) every ::1 with points pt 2 ps 1.2 lc rgb '#d62728' title 'fall'
set ylabel (si ? 'apex xd (m/s)' : 'apex xd (sqrt(g l0))')
plot csv using 1:($5 * speed) every ::1 with lines lw 1.2 lc rgb '#1f77b4' title 'xd', \
     csv using 1:($9 * speed) every ::1 with steps lw 1.5 lc rgb '#2ca02c' dt 2 title 'goal xd', \
     csv using 1:($15 == 1 ? $5 * speed : 1/0) every ::1 with points pt 9 ps 0.8 lc rgb '#ff7f0e' title 'fallback', \
     csv using 1:($23 == 1 ? $5 * speed : 1/0) every ::1 with points pt 2 ps 1.2 lc rgb '#d62728' title 'fall'
set ylabel 'latency over the bus (ms)'
set xlabel 'step'
set logscale y
plot csv using 1:($20 > 0 ? $20/1000.0 : 1/0) every ::1 with points pt 7 ps 0.3 lc rgb '#9467bd' title 'apex -> action'
unset multiplot
