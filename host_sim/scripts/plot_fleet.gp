# Plots one fleet_sim run: gnuplot -e "csv='fleet.csv'; png='fleet.png'; n=5; r=1.0" plot_fleet.gp
# Left: the trajectories (start o, end x), the centroid and its reference, the final circle.
# Right: formation errors and the minimum distance against time.
if (!exists("csv")) csv = "fleet.csv"
if (!exists("png")) png = "fleet.png"
if (!exists("n")) n = 2
if (!exists("r")) r = 1.0
if (!exists("dmin")) dmin = 0.3
if (!exists("title")) title = "fleet_sim"
set datafile separator ","
# Robot columns by number (fleet_sim's fixed order: t, cx_ref, cy_ref, cx, cy, centroid_err,
# radius_err, min_dist, solve_ms, qp_iterations, then x, y, th, v, w per unicycle): gnuplot
# cannot resolve header names in plots restricted by 'every' to rows without the header. The
# header counts as line 0 of 'every' (its text is no valid point): data rows are 1 .. last.
xc(i) = 11 + 5 * (i - 1)
yc(i) = 12 + 5 * (i - 1)
set terminal pngcairo size 1500,700 font ",10" noenhanced
set output png
set multiplot layout 1,2 title title
set title "trajectories"
set size ratio -1
set xlabel "x [m]"
set ylabel "y [m]"
set grid
set key outside bottom center horizontal
stats csv using 4 nooutput
last = STATS_records
stats csv using 4 every ::last::last nooutput
cxl = STATS_max
stats csv using 5 every ::last::last nooutput
cyl = STATS_max
set object 1 circle at cxl, cyl size r fc rgb "gray" lw 1 dt 2
plot for [i=1:n] csv using (column(xc(i))):(column(yc(i))) with lines lw 1.5 title "unicycle ".i, \
     for [i=1:n] csv every ::1::1 using (column(xc(i))):(column(yc(i))) with points pt 6 ps 1.5 lc rgb "black" notitle, \
     for [i=1:n] csv every ::last::last using (column(xc(i))):(column(yc(i))) with points pt 2 ps 1.5 lc rgb "black" notitle, \
     csv using "cx":"cy" with lines lw 2 lc rgb "black" title "centroid", \
     csv using "cx_ref":"cy_ref" with lines lw 1 dt 3 lc rgb "red" title "centroid reference"
unset object 1
set size noratio
set title "formation errors"
set xlabel "t [s]"
set ylabel "[m]"
set logscale y
set key inside top right
plot csv using "t":(column("radius_err")+1e-6) with lines lw 2 title "max | |p_i - p_c| - r |", \
     csv using "t":(column("centroid_err")+1e-6) with lines lw 2 title "|p_c - p_c,ref|", \
     csv using "t":"min_dist" with lines lw 1 title "min distance", \
     dmin with lines dt 2 lc rgb "black" title "d_min"
unset multiplot
