# Plots one hqp_sim run: gnuplot -e "csv='run.csv'; png='run.png'; title='stand'" plot_run.gp
# Columns are found by name from the CSV header, so the script survives added columns.
if (!exists("csv")) csv = "run.csv"
if (!exists("png")) png = "run.png"
if (!exists("title")) title = "hqp_sim"
set datafile separator ","
set terminal pngcairo size 1400,1350 font ",10" noenhanced
set output png
set key autotitle columnhead
set key outside right top box opaque
set grid
set multiplot layout 3,2 title title
col(name) = column(name)

set title "base height and tilt"
set xlabel "t [s]"
set ylabel "z [m]"
set y2label "tilt [deg]"
set y2tics
set ytics nomirror
plot csv using "t":"base_z" with lines lw 2 title "base z", \
     csv using "t":"tilt_deg" axes x1y2 with lines lw 1 title "tilt"
unset y2label
unset y2tics
set ytics mirror

set title "front-left leg: measured q and q_des"
set ylabel "rad"
plot csv using "t":"q0" with lines title "FL abd q", csv using "t":"q_des0" with lines dt 2 title "FL abd q_des", \
     csv using "t":"q1" with lines title "FL hip q", csv using "t":"q_des1" with lines dt 2 title "FL hip q_des", \
     csv using "t":"q2" with lines title "FL knee q", csv using "t":"q_des2" with lines dt 2 title "FL knee q_des"

set title "vertical contact force per foot (simulator)"
set ylabel "N"
plot csv using "t":"f0_z" with lines title "FL", csv using "t":"f1_z" with lines title "FR", \
     csv using "t":"f2_z" with lines title "RL", csv using "t":"f3_z" with lines title "RR"

set title "joint torques applied by the drives (knees)"
set ylabel "N m"
plot csv using "t":"tau2" with lines title "FL knee", csv using "t":"tau5" with lines title "FR knee", \
     csv using "t":"tau8" with lines title "RL knee", csv using "t":"tau11" with lines title "RR knee"
set title "base horizontal position and external push"
set ylabel "m"
set y2label "N"
set y2tics
set ytics nomirror
plot csv using "t":"base_x" with lines title "base x", csv using "t":"base_y" with lines title "base y", \
     csv using "t":"push_y" axes x1y2 with lines dt 2 title "push y [N]"
unset y2label
unset y2tics
set ytics mirror

set title "controller step (thread CPU time; 0 = not logged) and supervision phase"
set ylabel "us"
set y2label "phase (0 enabling, 1 running, 2 damping, 3 disabled)"
set y2range [-0.5:3.5]
set y2tics 1
set ytics nomirror
plot csv using "t":"solve_us" with lines title "controller step", \
     csv using "t":"phase" axes x1y2 with steps lw 2 title "phase"
unset multiplot
