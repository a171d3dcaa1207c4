# Fig. 4a: BT-SAC against flat SAC (0.5 m action bound, observed time limit), per training-set size.
# From the data files of two `btrl report`s: ../table1 (BT-SAC, SPEC's task) and ../table1_sac_wide
# (flat SAC with the two departures recorded in docs/results.md). Restyle freely, then run in this
# directory:  gnuplot fig4a.gp   (writes fig4a.svg and fig4a.png)
# Data columns: episode mean std mean-std mean+std seeds. Dashed lines: convergence of the mean curve.
do for [fmt in "svg png"] {
  if (fmt eq "svg") {
    set terminal svg size 1320,730 font "DejaVu Sans,12" noenhanced background rgb "white"
  } else {
    set terminal pngcairo size 1320,730 font "DejaVu Sans,10" noenhanced background rgb "white"
  }
  set output "fig4a." . fmt
  set multiplot layout 2,3 title "Fig. 4a: BT-SAC and flat SAC (wide bound), mean +- std over seeds"
  set grid back lc rgb "#dddddd"
  set key bottom right font ",9" samplen 2
  set xlabel "training episodes"
  set ylabel "mean return (training contexts)"
  # ---- n = 1
  unset arrow
  set autoscale
  set title "n = 1"
  set arrow from 940, graph 0 to 940, graph 1 nohead dt 2 lw 1.5 lc rgb "#1f77b4"
  set arrow from 1240, graph 0 to 1240, graph 1 nohead dt 2 lw 1.5 lc rgb "#d62728"
  plot "../table1/data/fig4a_n1_bt-sac.dat" using 1:4:5 with filledcurves fc rgb "#1f77b4" fs transparent solid 0.2 noborder notitle, \
       "../table1/data/fig4a_n1_bt-sac.dat" using 1:2 with lines lw 2 lc rgb "#1f77b4" title "BT-SAC (10 seeds)", \
       "../table1_sac_wide/data/fig4a_n1_sac.dat" using 1:4:5 with filledcurves fc rgb "#d62728" fs transparent solid 0.2 noborder notitle, \
       "../table1_sac_wide/data/fig4a_n1_sac.dat" using 1:2 with lines lw 2 lc rgb "#d62728" title "SAC, wide bound (10 seeds)"
  # ---- n = 5
  unset arrow
  set autoscale
  set title "n = 5"
  set arrow from 920, graph 0 to 920, graph 1 nohead dt 2 lw 1.5 lc rgb "#1f77b4"
  set arrow from 1160, graph 0 to 1160, graph 1 nohead dt 2 lw 1.5 lc rgb "#d62728"
  plot "../table1/data/fig4a_n5_bt-sac.dat" using 1:4:5 with filledcurves fc rgb "#1f77b4" fs transparent solid 0.2 noborder notitle, \
       "../table1/data/fig4a_n5_bt-sac.dat" using 1:2 with lines lw 2 lc rgb "#1f77b4" title "BT-SAC (10 seeds)", \
       "../table1_sac_wide/data/fig4a_n5_sac.dat" using 1:4:5 with filledcurves fc rgb "#d62728" fs transparent solid 0.2 noborder notitle, \
       "../table1_sac_wide/data/fig4a_n5_sac.dat" using 1:2 with lines lw 2 lc rgb "#d62728" title "SAC, wide bound (10 seeds)"
  # ---- n = 10
  unset arrow
  set autoscale
  set title "n = 10"
  set arrow from 960, graph 0 to 960, graph 1 nohead dt 2 lw 1.5 lc rgb "#1f77b4"
  set arrow from 1540, graph 0 to 1540, graph 1 nohead dt 2 lw 1.5 lc rgb "#d62728"
  plot "../table1/data/fig4a_n10_bt-sac.dat" using 1:4:5 with filledcurves fc rgb "#1f77b4" fs transparent solid 0.2 noborder notitle, \
       "../table1/data/fig4a_n10_bt-sac.dat" using 1:2 with lines lw 2 lc rgb "#1f77b4" title "BT-SAC (10 seeds)", \
       "../table1_sac_wide/data/fig4a_n10_sac.dat" using 1:4:5 with filledcurves fc rgb "#d62728" fs transparent solid 0.2 noborder notitle, \
       "../table1_sac_wide/data/fig4a_n10_sac.dat" using 1:2 with lines lw 2 lc rgb "#d62728" title "SAC, wide bound (10 seeds)"
  # ---- n = 20
  unset arrow
  set autoscale
  set title "n = 20"
  set arrow from 940, graph 0 to 940, graph 1 nohead dt 2 lw 1.5 lc rgb "#1f77b4"
  set arrow from 1780, graph 0 to 1780, graph 1 nohead dt 2 lw 1.5 lc rgb "#d62728"
  plot "../table1/data/fig4a_n20_bt-sac.dat" using 1:4:5 with filledcurves fc rgb "#1f77b4" fs transparent solid 0.2 noborder notitle, \
       "../table1/data/fig4a_n20_bt-sac.dat" using 1:2 with lines lw 2 lc rgb "#1f77b4" title "BT-SAC (10 seeds)", \
       "../table1_sac_wide/data/fig4a_n20_sac.dat" using 1:4:5 with filledcurves fc rgb "#d62728" fs transparent solid 0.2 noborder notitle, \
       "../table1_sac_wide/data/fig4a_n20_sac.dat" using 1:2 with lines lw 2 lc rgb "#d62728" title "SAC, wide bound (10 seeds)"
  # ---- n = 30
  unset arrow
  set autoscale
  set title "n = 30"
  set arrow from 900, graph 0 to 900, graph 1 nohead dt 2 lw 1.5 lc rgb "#1f77b4"
  set arrow from 200, graph 0 to 200, graph 1 nohead dt 2 lw 1.5 lc rgb "#d62728"
  plot "../table1/data/fig4a_n30_bt-sac.dat" using 1:4:5 with filledcurves fc rgb "#1f77b4" fs transparent solid 0.2 noborder notitle, \
       "../table1/data/fig4a_n30_bt-sac.dat" using 1:2 with lines lw 2 lc rgb "#1f77b4" title "BT-SAC (10 seeds)", \
       "../table1_sac_wide/data/fig4a_n30_sac.dat" using 1:4:5 with filledcurves fc rgb "#d62728" fs transparent solid 0.2 noborder notitle, \
       "../table1_sac_wide/data/fig4a_n30_sac.dat" using 1:2 with lines lw 2 lc rgb "#d62728" title "SAC, wide bound (10 seeds)"
  unset multiplot
  unset output
}
