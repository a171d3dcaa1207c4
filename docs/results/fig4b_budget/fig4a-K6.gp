# Fig. 4a: learning curves per training-set size (K = 6)
# Written by `btrl report` from sweep 2 (fig4b-budget) of /work/runs/fig4b_long.db. Restyle freely, then re-run in this
# directory:  gnuplot fig4a-K6.gp   (writes fig4a-K6.svg and fig4a-K6.png)
# Data columns (data/fig4a-K6_*.dat): episode mean std mean-std mean+std seeds.
do for [fmt in "svg png"] {
  if (fmt eq "svg") {
    set terminal svg size 440,390 font "DejaVu Sans,12" noenhanced background rgb "white"
  } else {
    set terminal pngcairo size 440,390 font "DejaVu Sans,10" noenhanced background rgb "white"
  }
  set output "fig4a-K6." . fmt
  set multiplot layout 1,1 title "Fig. 4a: learning curves per training-set size (K = 6)"
  set grid back lc rgb "#dddddd"
  set key bottom right font ",9" samplen 2
  set xlabel "training episodes"
  set ylabel "mean return (training contexts)"
  # ---- n = 20
  unset arrow
  unset label
  set autoscale
  set key
  set title "n = 20"
  plot "data/fig4a-K6_n20_bt-sac.dat" using 1:4:5 with filledcurves fc rgb "#1f77b4" fs transparent solid 0.2 noborder notitle, \
       "data/fig4a-K6_n20_bt-sac.dat" using 1:2 with lines lw 2 lc rgb "#1f77b4" title "BT-SAC (10 seeds)"
  unset multiplot
  unset output
}
