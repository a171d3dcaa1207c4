# Fig. 4b: step-based vs episode-based upper-level policy (n = 20)
# Written by `btrl report` from sweep 3 (fig4b) of /work/runs/paper.db. Restyle freely, then re-run in this
# directory:  gnuplot fig4b.gp   (writes fig4b.svg and fig4b.png)
# Data columns (data/fig4b_*.dat): episode mean std mean-std mean+std seeds.
do for [fmt in "svg png"] {
  if (fmt eq "svg") {
    set terminal svg size 880,730 font "DejaVu Sans,12" noenhanced background rgb "white"
  } else {
    set terminal pngcairo size 880,730 font "DejaVu Sans,10" noenhanced background rgb "white"
  }
  set output "fig4b." . fmt
  set multiplot layout 2,2 title "Fig. 4b: step-based vs episode-based upper-level policy (n = 20)"
  set grid back lc rgb "#dddddd"
  set key bottom right font ",9" samplen 2
  set xlabel "training episodes"
  set ylabel "mean return (training contexts)"
  # ---- K = 3
  unset arrow
  unset label
  set autoscale
  set key
  set title "K = 3"
  set arrow from 980, graph 0 to 980, graph 1 nohead dt 2 lw 1.5 lc rgb "#1f77b4"
  set arrow from 360, graph 0 to 360, graph 1 nohead dt 2 lw 1.5 lc rgb "#ff7f0e"
  plot "data/fig4b_K3_bt-sac.dat" using 1:4:5 with filledcurves fc rgb "#1f77b4" fs transparent solid 0.2 noborder notitle, \
       "data/fig4b_K3_bt-sac.dat" using 1:2 with lines lw 2 lc rgb "#1f77b4" title "BT-SAC (10 seeds)", \
       "data/fig4b_K3_bt-sac-episode.dat" using 1:4:5 with filledcurves fc rgb "#ff7f0e" fs transparent solid 0.2 noborder notitle, \
       "data/fig4b_K3_bt-sac-episode.dat" using 1:2 with lines lw 2 lc rgb "#ff7f0e" title "BT-SAC (episode-based) (10 seeds)", \
       keyentry with lines dt 2 lw 1.5 lc rgb "#555555" title "convergence (mean curve)"
  # ---- K = 4
  unset arrow
  unset label
  set autoscale
  set key
  set title "K = 4"
  set arrow from 1220, graph 0 to 1220, graph 1 nohead dt 2 lw 1.5 lc rgb "#1f77b4"
  set arrow from 2000, graph 0 to 2000, graph 1 nohead dt 2 lw 1.5 lc rgb "#ff7f0e"
  plot "data/fig4b_K4_bt-sac.dat" using 1:4:5 with filledcurves fc rgb "#1f77b4" fs transparent solid 0.2 noborder notitle, \
       "data/fig4b_K4_bt-sac.dat" using 1:2 with lines lw 2 lc rgb "#1f77b4" title "BT-SAC (10 seeds)", \
       "data/fig4b_K4_bt-sac-episode.dat" using 1:4:5 with filledcurves fc rgb "#ff7f0e" fs transparent solid 0.2 noborder notitle, \
       "data/fig4b_K4_bt-sac-episode.dat" using 1:2 with lines lw 2 lc rgb "#ff7f0e" title "BT-SAC (episode-based) (10 seeds)", \
       keyentry with lines dt 2 lw 1.5 lc rgb "#555555" title "convergence (mean curve)"
  # ---- K = 5
  unset arrow
  unset label
  set autoscale
  set key
  set title "K = 5"
  set arrow from 1980, graph 0 to 1980, graph 1 nohead dt 2 lw 1.5 lc rgb "#1f77b4"
  set arrow from 1780, graph 0 to 1780, graph 1 nohead dt 2 lw 1.5 lc rgb "#ff7f0e"
  plot "data/fig4b_K5_bt-sac.dat" using 1:4:5 with filledcurves fc rgb "#1f77b4" fs transparent solid 0.2 noborder notitle, \
       "data/fig4b_K5_bt-sac.dat" using 1:2 with lines lw 2 lc rgb "#1f77b4" title "BT-SAC (10 seeds)", \
       "data/fig4b_K5_bt-sac-episode.dat" using 1:4:5 with filledcurves fc rgb "#ff7f0e" fs transparent solid 0.2 noborder notitle, \
       "data/fig4b_K5_bt-sac-episode.dat" using 1:2 with lines lw 2 lc rgb "#ff7f0e" title "BT-SAC (episode-based) (10 seeds)", \
       keyentry with lines dt 2 lw 1.5 lc rgb "#555555" title "convergence (mean curve)"
  # ---- K = 6
  unset arrow
  unset label
  set autoscale
  set key
  set title "K = 6"
  set arrow from 440, graph 0 to 440, graph 1 nohead dt 2 lw 1.5 lc rgb "#ff7f0e"
  plot "data/fig4b_K6_bt-sac.dat" using 1:4:5 with filledcurves fc rgb "#1f77b4" fs transparent solid 0.2 noborder notitle, \
       "data/fig4b_K6_bt-sac.dat" using 1:2 with lines lw 2 lc rgb "#1f77b4" title "BT-SAC (10 seeds)", \
       "data/fig4b_K6_bt-sac-episode.dat" using 1:4:5 with filledcurves fc rgb "#ff7f0e" fs transparent solid 0.2 noborder notitle, \
       "data/fig4b_K6_bt-sac-episode.dat" using 1:2 with lines lw 2 lc rgb "#ff7f0e" title "BT-SAC (episode-based) (10 seeds)", \
       keyentry with lines dt 2 lw 1.5 lc rgb "#555555" title "convergence (mean curve)"
  unset multiplot
  unset output
}
