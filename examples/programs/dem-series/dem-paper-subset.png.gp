# gapstiff-dem-series: examples/data/dem-paper-subset.csv against the paper (Fig. 3, Table 1)
# Run: gnuplot THIS_FILE (gnuplot >= 5). Datablock $D: case, series, sigma3_target_kPa, phi_a, G_MPa, e, paper_e, paper_phi_a (as in the CSV), G of Table 2's model and of our fit (MPa); $M<series>_<kPa>: phi_a, the two models' G along a series; $T: per case e, Table 1's e, phi_a, Table 1's phi_a
set terminal pngcairo size 2100,1680 enhanced font 'Helvetica,21' background rgb 'white'
set output 'examples/programs/dem-series/dem-paper-subset.png'
set encoding utf8
set border lw 1.2
set tics out nomirror
set grid lc rgb '#dddddd'
$D << EOD
"S1-psi0.0" 1 50 0 69.395647 0.61598297 0.618 0 71.6851 69.0531
"S1-psi0.0" 1 100 0 88.591284 0.61410061 0.617 0 93.7549 88.9233
"S1-psi0.0" 1 200 0 114.59572 0.61191975 0.614 0 122.857 114.734
"S1-psi28.9" 1 50 0.1929507 82.72981 0.5006623 0.518 0.19 96.6414 83.1306
"S1-psi28.9" 1 100 0.19309037 107.06651 0.49957679 0.517 0.19 125.978 106.692
"S1-psi28.9" 1 200 0.19333121 138.17072 0.49770878 0.515 0.19 165.51 137.988
EOD
$M1_50 << EOD
0 71.6851 69.0531
0.192951 96.6414 83.1306
EOD
$M1_100 << EOD
0 93.7549 88.9233
0.19309 125.978 106.692
EOD
$M1_200 << EOD
0 122.857 114.734
0.193331 165.51 137.988
EOD
$T << EOD
"S1-psi0.0" 0.61598297 0.618 0 0
"S1-psi28.9" 0.5006623 0.518 0.1929507 0.19
EOD
set multiplot layout 2,2 title 'dem-paper-subset.csv: our DEM against the paper; our fit, spherical: A = 0.133, α = 3.9, n = 0.348, η = 2.42, φ̃_a = 0.74 (α held at Table 2''s)' noenhanced font ',13'
set key top left Left reverse samplen 2 spacing 1.1 box lc rgb '#bbbbbb' opaque font ',11'
set xlabel 'coarse volume fraction φ_a (–)'
set ylabel 'G (MPa)'
set xrange [0:0.23]
set yrange [0:190]
set title '(a1) Series 1: spherical aggregates, dense matrix'
plot NaN w l lw 2 lc rgb '#444444' dt 2 title 'Table 2 (dem-spherical)', NaN w l lw 2 lc rgb '#444444' title 'fitted to our states', \
     $M1_50 u 1:2 w l lw 2 dt 2 lc rgb '#0072B2' notitle, \
     $M1_50 u 1:3 w l lw 2 lc rgb '#0072B2' notitle, \
     $D u 4:($2 == 1 && $3 == 50 ? $5 : NaN) w p pt 7 ps 1.5 lc rgb '#0072B2' title 'DEM, σ_3 = 50 kPa', \
     $M1_100 u 1:2 w l lw 2 dt 2 lc rgb '#D55E00' notitle, \
     $M1_100 u 1:3 w l lw 2 lc rgb '#D55E00' notitle, \
     $D u 4:($2 == 1 && $3 == 100 ? $5 : NaN) w p pt 7 ps 1.5 lc rgb '#D55E00' title 'DEM, σ_3 = 100 kPa', \
     $M1_200 u 1:2 w l lw 2 dt 2 lc rgb '#009E73' notitle, \
     $M1_200 u 1:3 w l lw 2 lc rgb '#009E73' notitle, \
     $D u 4:($2 == 1 && $3 == 200 ? $5 : NaN) w p pt 7 ps 1.5 lc rgb '#009E73' title 'DEM, σ_3 = 200 kPa'
set title '(a2) Series 2: spherical aggregates, medium matrix'
plot NaN w l lw 2 lc rgb '#444444' dt 2 title 'Table 2 (dem-spherical)', NaN w l lw 2 lc rgb '#444444' title 'fitted to our states', NaN w p pt 7 lc rgb '#999999' title 'no states of this series'
set title '(a3) Series 3: natural aggregates, dense matrix'
plot NaN w l lw 2 lc rgb '#444444' dt 2 title 'Table 2 (dem-natural)', NaN w l lw 2 lc rgb '#444444' title 'fitted to our states', NaN w p pt 7 lc rgb '#999999' title 'no states of this series'
set title '(b) Void ratio e and coarse fraction φ_a per case, against Table 1'
set xlabel 'case (first stress level)'
set ylabel 'e, φ_a (–)'
set xrange [-0.7:1.7]
set yrange [0:1]
set xtics rotate by 45 right font ',10' noenhanced
set key top center horizontal maxrows 2 width 1
plot $T u 0:2:xticlabels(1) w p pt 7 ps 1.4 lc rgb '#0072B2' title 'e, our DEM', \
     $T u 0:3 w p pt 6 ps 2.0 lw 1.5 lc rgb '#0072B2' title 'e, Table 1', \
     $T u 0:4 w p pt 9 ps 1.4 lc rgb '#D55E00' title 'φ_a, our DEM', \
     $T u 0:5 w p pt 8 ps 2.0 lw 1.5 lc rgb '#D55E00' title 'φ_a, Table 1'
unset multiplot
unset output
