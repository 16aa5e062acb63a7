# gapstiff-speed-vs-error: the DEM REV size (static probe, fines at 100 kPa)
# Run: gnuplot THIS_FILE (gnuplot >= 5). Datablock $R: fines, std(G)/mean(G), seconds per state (as in the CSV)
set terminal pngcairo size 2100,840 enhanced font 'Helvetica,21' background rgb 'white'
set output 'examples/bench/speed-vs-error/rev-size.png'
set encoding utf8
set border lw 1.2
set tics out nomirror
set grid lc rgb '#dddddd'
set key top right Left reverse box lc rgb '#bbbbbb' opaque font ',12'
$R << EOD
300 0.0128106 10.7204
1000 0.0259618 62.9853
2000 0.0200387 122.524
4000 0.00615724 330.888
EOD
set multiplot layout 1,2 title 'DEM REV size: static probe of fines at 100 kPa, 3 seeds per size, one core'
set logscale xy
set xlabel 'fines in the specimen (count)'
set xtics ( 300, 1000, 2000, 4000) format '%g'
set mxtics 10
set xrange [200:6e+03]
set title '(a) Spread of G across seeds'
set ylabel 'std(G) / mean(G) (relative)'
set format y '%g'
plot $R u 1:2 w p pt 7 ps 1.6 lc rgb '#0072B2' title 'DEM, static probe', \
     0.50213/sqrt(x) w l lw 2 lc rgb '#0072B2' dt 2 title 'fit 0.502 / √N: 2 % at N ≈ 630', \
     0.02 w l lw 1.5 lc rgb '#B22222' dt 3 title '2 % spread'
set title '(b) Cost of one state (prepare, equilibrate, static probe)'
set ylabel 'median time per state (s)'
plot $R u 1:3 w p pt 5 ps 1.6 lc rgb '#D55E00' title 'DEM, one core', \
     0.00667427*x**1.30367 w l lw 2 lc rgb '#D55E00' dt 2 title 'fit 0.00667 s × N^{1.3}'
unset multiplot
unset output
