# Fig. 4a: learning curves per training-set size (K = 3)
# Written by `btrl report` from sweeps 1 (table1-sac-wide), 2 (table1-validation-sac-wide) of /work/runs/sac_wide.db. Restyle freely, then re-run in this
# directory:  gnuplot fig4a.gp   (writes fig4a.svg and fig4a.png)
# Data columns (data/fig4a_*.dat): episode mean std mean-std mean+std seeds.
do for [fmt in "svg png"] {
  if (fmt eq "svg") {
    set terminal svg size 1320,730 font "DejaVu Sans,12" noenhanced background rgb "white"
  } else {
    set terminal pngcairo size 1320,730 font "DejaVu Sans,10" noenhanced background rgb "white"
  }
  set output "fig4a." . fmt
  set multiplot layout 2,3 title "Fig. 4a: learning curves per training-set size (K = 3)"
  set grid back lc rgb "#dddddd"
  set key bottom right font ",9" samplen 2
  set xlabel "training episodes"
  set ylabel "mean return (training contexts)"
  # ---- n = 1
  unset arrow
  unset label
  set autoscale
  set key
  set title "n = 1"
  set arrow from 1240, graph 0 to 1240, graph 1 nohead dt 2 lw 1.5 lc rgb "#d62728"
  plot "data/fig4a_n1_sac.dat" using 1:4:5 with filledcurves fc rgb "#d62728" fs transparent solid 0.2 noborder notitle, \
       "data/fig4a_n1_sac.dat" using 1:2 with lines lw 2 lc rgb "#d62728" title "SAC (10 seeds)", \
       keyentry with lines dt 2 lw 1.5 lc rgb "#555555" title "convergence (mean curve)"
  # ---- n = 5
  unset arrow
  unset label
  set autoscale
  set key
  set title "n = 5"
  set arrow from 1160, graph 0 to 1160, graph 1 nohead dt 2 lw 1.5 lc rgb "#d62728"
  plot "data/fig4a_n5_sac.dat" using 1:4:5 with filledcurves fc rgb "#d62728" fs transparent solid 0.2 noborder notitle, \
       "data/fig4a_n5_sac.dat" using 1:2 with lines lw 2 lc rgb "#d62728" title "SAC (10 seeds)", \
       keyentry with lines dt 2 lw 1.5 lc rgb "#555555" title "convergence (mean curve)"
  # ---- n = 10
  unset arrow
  unset label
  set autoscale
  set key
  set title "n = 10"
  set arrow from 1540, graph 0 to 1540, graph 1 nohead dt 2 lw 1.5 lc rgb "#d62728"
  plot "data/fig4a_n10_sac.dat" using 1:4:5 with filledcurves fc rgb "#d62728" fs transparent solid 0.2 noborder notitle, \
       "data/fig4a_n10_sac.dat" using 1:2 with lines lw 2 lc rgb "#d62728" title "SAC (10 seeds)", \
       keyentry with lines dt 2 lw 1.5 lc rgb "#555555" title "convergence (mean curve)"
  # ---- n = 20
  unset arrow
  unset label
  set autoscale
  set key
  set title "n = 20"
  set arrow from 1780, graph 0 to 1780, graph 1 nohead dt 2 lw 1.5 lc rgb "#d62728"
  plot "data/fig4a_n20_sac.dat" using 1:4:5 with filledcurves fc rgb "#d62728" fs transparent solid 0.2 noborder notitle, \
       "data/fig4a_n20_sac.dat" using 1:2 with lines lw 2 lc rgb "#d62728" title "SAC (10 seeds)", \
       keyentry with lines dt 2 lw 1.5 lc rgb "#555555" title "convergence (mean curve)"
  # ---- n = 30
  unset arrow
  unset label
  set autoscale
  set key
  set title "n = 30"
  set arrow from 200, graph 0 to 200, graph 1 nohead dt 2 lw 1.5 lc rgb "#d62728"
  plot "data/fig4a_n30_sac.dat" using 1:4:5 with filledcurves fc rgb "#d62728" fs transparent solid 0.2 noborder notitle, \
       "data/fig4a_n30_sac.dat" using 1:2 with lines lw 2 lc rgb "#d62728" title "SAC (10 seeds)", \
       keyentry with lines dt 2 lw 1.5 lc rgb "#555555" title "convergence (mean curve)"
  unset multiplot
  unset output
}
