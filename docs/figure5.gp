# Figure 5 of Jameson (1990): delta_5 (our delta_1, the response induction on the plan input) and
# steps per trial against trials in phase II of the RI experiment, in bins of 50 trials, for
# three seeds. Make the data and the plot from the checkout with:
#   for s in 1 2 3; do build/app/hbac-cli train --preset presets/ri-indirect.json --seed $s \
#       --binned docs/figure5-seed$s.csv > /dev/null; done
#   gnuplot docs/figure5.gp
set terminal pngcairo size 1000,700 font "sans,11"
set output "docs/figure5.png"
set datafile separator ","
set multiplot layout 2,1 title "Response induction, phase II (ri-indirect.json), 50-trial bins"
set key top right
set grid
set ylabel "mean |delta_5| = |dp/dY|"
unset xlabel
plot for [s=1:3] sprintf("< grep ^II, docs/figure5-seed%d.csv", s) using 3:5 with linespoints title sprintf("seed %d", s)
set ylabel "steps per trial"
set xlabel "trials (end of bin)"
set logscale y
plot for [s=1:3] sprintf("< grep ^II, docs/figure5-seed%d.csv", s) using 3:4 with linespoints title sprintf("seed %d", s)
unset multiplot
