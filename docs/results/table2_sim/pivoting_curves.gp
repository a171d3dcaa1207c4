# Learning curves per training set (pivoting-sim)
# Written by `btrl report` from sweeps 1 (table2-sim-pi_i), 2 (table2-sim-pi_es), 3 (table2-sim-pi_el) of /work/runs/table2_2000.db. Restyle freely, then re-run in this
# directory:  gnuplot pivoting_curves.gp   (writes pivoting_curves.svg and pivoting_curves.png)
# Data columns (data/pivoting_curves_*.dat): episode mean std mean-std mean+std seeds.
do for [fmt in "svg png"] {
  if (fmt eq "svg") {
    set terminal svg size 1320,390 font "DejaVu Sans,12" noenhanced background rgb "white"
  } else {
    set terminal pngcairo size 1320,390 font "DejaVu Sans,10" noenhanced background rgb "white"
  }
  set output "pivoting_curves." . fmt
  set multiplot layout 1,3 title "Learning curves per training set (pivoting-sim)"
  set grid back lc rgb "#dddddd"
  set key bottom right font ",9" samplen 2
  set xlabel "training episodes"
  set ylabel "mean return (training contexts)"
  # ---- training set pi_i
  unset arrow
  unset label
  set autoscale
  set key
  set title "training set pi_i"
  set arrow from 480, graph 0 to 480, graph 1 nohead dt 2 lw 1.5 lc rgb "#1f77b4"
  plot "data/pivoting_curves_pi_i_bt-sac.dat" using 1:4:5 with filledcurves fc rgb "#1f77b4" fs transparent solid 0.2 noborder notitle, \
       "data/pivoting_curves_pi_i_bt-sac.dat" using 1:2 with lines lw 2 lc rgb "#1f77b4" title "BT-SAC (5 seeds)", \
       keyentry with lines dt 2 lw 1.5 lc rgb "#555555" title "convergence (mean curve)"
  # ---- training set pi_es
  unset arrow
  unset label
  set autoscale
  set key
  set title "training set pi_es"
  set arrow from 160, graph 0 to 160, graph 1 nohead dt 2 lw 1.5 lc rgb "#1f77b4"
  plot "data/pivoting_curves_pi_es_bt-sac.dat" using 1:4:5 with filledcurves fc rgb "#1f77b4" fs transparent solid 0.2 noborder notitle, \
       "data/pivoting_curves_pi_es_bt-sac.dat" using 1:2 with lines lw 2 lc rgb "#1f77b4" title "BT-SAC (5 seeds)", \
       keyentry with lines dt 2 lw 1.5 lc rgb "#555555" title "convergence (mean curve)"
  # ---- training set pi_el
  unset arrow
  unset label
  set autoscale
  set key
  set title "training set pi_el"
  set arrow from 160, graph 0 to 160, graph 1 nohead dt 2 lw 1.5 lc rgb "#1f77b4"
  plot "data/pivoting_curves_pi_el_bt-sac.dat" using 1:4:5 with filledcurves fc rgb "#1f77b4" fs transparent solid 0.2 noborder notitle, \
       "data/pivoting_curves_pi_el_bt-sac.dat" using 1:2 with lines lw 2 lc rgb "#1f77b4" title "BT-SAC (5 seeds)", \
       keyentry with lines dt 2 lw 1.5 lc rgb "#555555" title "convergence (mean curve)"
  unset multiplot
  unset output
}
