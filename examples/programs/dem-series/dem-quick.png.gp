# gapstiff-dem-series: examples/data/dem-quick.csv against the paper (Fig. 3, Table 1)
# Run: gnuplot THIS_FILE (gnuplot >= 5). Datablock $D: case, series, sigma3_target_kPa, phi_a, G_MPa, e, paper_e, paper_phi_a (as in the CSV), G of Table 2's model and of our fit (MPa); $M<series>_<kPa>: phi_a, the two models' G along a series; $T: per case e, Table 1's e, phi_a, Table 1's phi_a
set terminal pngcairo size 2100,1680 enhanced font 'Helvetica,21' background rgb 'white'
set output 'examples/programs/dem-series/dem-quick.png'
set encoding utf8
set border lw 1.2
set tics out nomirror
set grid lc rgb '#dddddd'
$D << EOD
"S1-psi0.0" 1 50 0 70.418717 0.62362861 0.618 0 68.318 67.5179
"S1-psi0.0" 1 100 0 90.72 0.62238145 0.617 0 88.983 86.9292
"S1-psi0.0" 1 200 0 117.28725 0.62044574 0.614 0 116.403 112.26
"S1-psi8.1" 1 50 0.058964174 73.500436 0.57153211 0.588 0.051 82.4391 77.0307
"S1-psi8.1" 1 100 0.05900562 95.828823 0.57042824 0.587 0.051 107.268 99.0837
"S1-psi8.1" 1 200 0.059080135 123.12937 0.56844754 0.584 0.051 140.552 128.1
"S1-psi15.4" 1 50 0.097201308 76.079657 0.55143108 0.564 0.098 86.0157 79.4594
"S1-psi15.4" 1 100 0.097269318 99.484097 0.55034635 0.563 0.098 111.941 102.218
"S1-psi15.4" 1 200 0.097399821 126.94555 0.54826908 0.561 0.098 146.923 132.316
"S1-psi28.9" 1 50 0.18992702 86.150529 0.50837754 0.518 0.19 90.5236 82.1905
"S1-psi28.9" 1 100 0.19007914 109.36727 0.50717037 0.517 0.19 118.2 106.012
"S1-psi28.9" 1 200 0.19059188 136.54229 0.50311567 0.515 0.19 158.367 139.29
"S1-psi52.3" 1 50 0.37202694 98.290088 0.41647221 0.443 0.363 118.861 99.7555
"S1-psi52.3" 1 100 0.37223476 129.54206 0.41568141 0.442 0.363 154.659 128.272
"S1-psi52.3" 1 200 0.37308192 163.74245 0.4124668 0.44 0.363 208.193 169.183
"S2-psi0.0" 2 50 0 61.421762 0.65449811 0.653 0 56.5854 59.208
"S2-psi0.0" 2 100 0 80.299207 0.65319452 0.652 0 73.6991 76.2285
"S2-psi0.0" 2 200 0 104.70902 0.65114756 0.65 0 96.4183 98.4478
"S2-psi8.1" 2 50 0.057597501 64.15229 0.60959824 0.633 0.049 63.4888 64.1381
"S2-psi8.1" 2 100 0.057642876 83.717711 0.60833121 0.631 0.049 82.7271 82.5998
"S2-psi8.1" 2 200 0.057725147 106.85976 0.60603898 0.63 0.049 108.609 106.957
"S2-psi15.6" 2 50 0.095228113 66.110257 0.58357786 0.608 0.097 67.533 66.9027
"S2-psi15.6" 2 100 0.095303731 86.448852 0.58232138 0.607 0.097 88.0317 86.1833
"S2-psi15.6" 2 200 0.095421507 112.91948 0.58036836 0.605 0.097 115.304 111.389
"S2-psi29.5" 2 50 0.18583505 73.42277 0.53062864 0.564 0.189 75.6032 72.4123
"S2-psi29.5" 2 100 0.18596574 94.007936 0.52955298 0.562 0.189 98.5389 93.2735
"S2-psi29.5" 2 200 0.18617291 121.1582 0.52785087 0.561 0.189 129.083 120.569
"S2-psi53.1" 2 50 0.38031758 82.099215 0.43537317 0.479 0.359 88.1453 80.3875
"S2-psi53.1" 2 100 0.3805569 106.1678 0.43447048 0.478 0.359 115.019 103.625
"S2-psi53.1" 2 200 0.38118605 133.82728 0.43210288 0.477 0.359 152.623 135.171
"S3-psi8.1" 3 100 0.058608674 93.438567 0.57778842 0.589 0.051 103.071 95.286
"S3-psi15.4" 3 100 0.096906323 99.458738 0.55888028 0.566 0.098 106.398 96.5563
"S3-psi28.8" 3 100 0.19078462 99.372148 0.50614492 0.527 0.189 126.024 106.323
"S3-psi41.2" 3 100 0.27958629 111.5417 0.47037279 0.493 0.276 136.642 109.582
"S3-psi51.9" 3 100 0.36799466 118.02331 0.43483829 0.46 0.355 156.689 116.558
"A-psi0.0" 4 50 0 44.41799 0.70404851 0.705 0 42.5693 48.5536
"A-psi0.0" 4 100 0 59.89339 0.702642 0.704 0 55.4453 62.5124
"A-psi0.0" 4 200 0 79.498312 0.70046482 0.702 0 72.5274 80.726
EOD
$M1_50 << EOD
0 68.318 67.5179
0.0589642 82.4391 77.0307
0.0972013 86.0157 79.4594
0.189927 90.5236 82.1905
0.372027 118.861 99.7555
EOD
$M1_100 << EOD
0 88.983 86.9292
0.0590056 107.268 99.0837
0.0972693 111.941 102.218
0.190079 118.2 106.012
0.372235 154.659 128.272
EOD
$M1_200 << EOD
0 116.403 112.26
0.0590801 140.552 128.1
0.0973998 146.923 132.316
0.190592 158.367 139.29
0.373082 208.193 169.183
EOD
$M2_50 << EOD
0 56.5854 59.208
0.0575975 63.4888 64.1381
0.0952281 67.533 66.9027
0.185835 75.6032 72.4123
0.380318 88.1453 80.3875
EOD
$M2_100 << EOD
0 73.6991 76.2285
0.0576429 82.7271 82.5998
0.0953037 88.0317 86.1833
0.185966 98.5389 93.2735
0.380557 115.019 103.625
EOD
$M2_200 << EOD
0 96.4183 98.4478
0.0577251 108.609 106.957
0.0954215 115.304 111.389
0.186173 129.083 120.569
0.381186 152.623 135.171
EOD
$M3_100 << EOD
0.0586087 103.071 95.286
0.0969063 106.398 96.5563
0.190785 126.024 106.323
0.279586 136.642 109.582
0.367995 156.689 116.558
EOD
$T << EOD
"S1-psi0.0" 0.62362861 0.618 0 0
"S1-psi8.1" 0.57153211 0.588 0.058964174 0.051
"S1-psi15.4" 0.55143108 0.564 0.097201308 0.098
"S1-psi28.9" 0.50837754 0.518 0.18992702 0.19
"S1-psi52.3" 0.41647221 0.443 0.37202694 0.363
"S2-psi0.0" 0.65449811 0.653 0 0
"S2-psi8.1" 0.60959824 0.633 0.057597501 0.049
"S2-psi15.6" 0.58357786 0.608 0.095228113 0.097
"S2-psi29.5" 0.53062864 0.564 0.18583505 0.189
"S2-psi53.1" 0.43537317 0.479 0.38031758 0.359
"S3-psi8.1" 0.57778842 0.589 0.058608674 0.051
"S3-psi15.4" 0.55888028 0.566 0.096906323 0.098
"S3-psi28.8" 0.50614492 0.527 0.19078462 0.189
"S3-psi41.2" 0.47037279 0.493 0.27958629 0.276
"S3-psi51.9" 0.43483829 0.46 0.36799466 0.355
"A-psi0.0" 0.70404851 0.705 0 0
EOD
set multiplot layout 2,2 title 'dem-quick.csv: our DEM against the paper; our fit, spherical: A = 0.24, α = 2.72, n = 0.357, η = 1.98, φ̃_a = 0.74; natural: η = 1.61' noenhanced font ',13'
set key top left Left reverse samplen 2 spacing 1.1 box lc rgb '#bbbbbb' opaque font ',11'
set xlabel 'coarse volume fraction φ_a (–)'
set ylabel 'G (MPa)'
set xrange [0:0.44]
set yrange [0:239]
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
plot NaN w l lw 2 lc rgb '#444444' dt 2 title 'Table 2 (dem-spherical)', NaN w l lw 2 lc rgb '#444444' title 'fitted to our states', \
     $M2_50 u 1:2 w l lw 2 dt 2 lc rgb '#0072B2' notitle, \
     $M2_50 u 1:3 w l lw 2 lc rgb '#0072B2' notitle, \
     $D u 4:($2 == 2 && $3 == 50 ? $5 : NaN) w p pt 7 ps 1.5 lc rgb '#0072B2' title 'DEM, σ_3 = 50 kPa', \
     $M2_100 u 1:2 w l lw 2 dt 2 lc rgb '#D55E00' notitle, \
     $M2_100 u 1:3 w l lw 2 lc rgb '#D55E00' notitle, \
     $D u 4:($2 == 2 && $3 == 100 ? $5 : NaN) w p pt 7 ps 1.5 lc rgb '#D55E00' title 'DEM, σ_3 = 100 kPa', \
     $M2_200 u 1:2 w l lw 2 dt 2 lc rgb '#009E73' notitle, \
     $M2_200 u 1:3 w l lw 2 lc rgb '#009E73' notitle, \
     $D u 4:($2 == 2 && $3 == 200 ? $5 : NaN) w p pt 7 ps 1.5 lc rgb '#009E73' title 'DEM, σ_3 = 200 kPa'
set title '(a3) Series 3: natural aggregates, dense matrix'
plot NaN w l lw 2 lc rgb '#444444' dt 2 title 'Table 2 (dem-natural)', NaN w l lw 2 lc rgb '#444444' title 'fitted to our states', \
     $M3_100 u 1:2 w l lw 2 dt 2 lc rgb '#D55E00' notitle, \
     $M3_100 u 1:3 w l lw 2 lc rgb '#D55E00' notitle, \
     $D u 4:($2 == 3 && $3 == 100 ? $5 : NaN) w p pt 7 ps 1.5 lc rgb '#D55E00' title 'DEM, σ_3 = 100 kPa'
set title '(b) Void ratio e and coarse fraction φ_a per case, against Table 1'
set xlabel 'case (first stress level)'
set ylabel 'e, φ_a (–)'
set xrange [-0.7:15.7]
set yrange [0:1]
set xtics rotate by 45 right font ',10' noenhanced
set key top center horizontal maxrows 2 width 1
plot $T u 0:2:xticlabels(1) w p pt 7 ps 1.4 lc rgb '#0072B2' title 'e, our DEM', \
     $T u 0:3 w p pt 6 ps 2.0 lw 1.5 lc rgb '#0072B2' title 'e, Table 1', \
     $T u 0:4 w p pt 9 ps 1.4 lc rgb '#D55E00' title 'φ_a, our DEM', \
     $T u 0:5 w p pt 8 ps 2.0 lw 1.5 lc rgb '#D55E00' title 'φ_a, Table 1'
unset multiplot
unset output
