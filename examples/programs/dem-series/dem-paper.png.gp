# gapstiff-dem-series: examples/data/dem-paper.csv against the paper (Fig. 3, Table 1)
# Run: gnuplot THIS_FILE (gnuplot >= 5). Datablock $D: case, series, sigma3_target_kPa, phi_a, G_MPa, e, paper_e, paper_phi_a (as in the CSV), G of Table 2's model and of our fit (MPa); $M<series>_<kPa>: phi_a, the two models' G along a series; $T: per case e, Table 1's e, phi_a, Table 1's phi_a
set terminal pngcairo size 2100,1680 enhanced font 'Helvetica,21' background rgb 'white'
set output 'examples/programs/dem-series/dem-paper.png'
set encoding utf8
set border lw 1.2
set tics out nomirror
set grid lc rgb '#dddddd'
$D << EOD
"S1-psi0.0" 1 50 0 68.646867 0.61490646 0.618 0 72.1758 67.8141
"S1-psi0.0" 1 100 0 88.143261 0.61315506 0.617 0 94.32 88.0952
"S1-psi0.0" 1 200 0 114.9615 0.61114796 0.614 0 123.463 114.562
"S1-psi8.1" 1 50 0.051198396 72.496366 0.5768008 0.588 0.051 81.0582 73.5261
"S1-psi8.1" 1 100 0.051238682 93.826134 0.57556105 0.587 0.051 105.644 95.351
"S1-psi8.1" 1 200 0.051303219 120.97019 0.57357909 0.584 0.051 138.412 124.069
"S1-psi15.4" 1 50 0.099290316 76.760586 0.54982303 0.564 0.098 85.9953 76.8889
"S1-psi15.4" 1 100 0.099362002 98.93914 0.5487049 0.563 0.098 112.003 99.6574
"S1-psi15.4" 1 200 0.099477722 127.48848 0.54690332 0.561 0.098 146.661 129.619
"S1-psi28.9" 1 50 0.19305543 84.769672 0.50031868 0.518 0.19 96.7661 84.3171
"S1-psi28.9" 1 100 0.19319423 108.83046 0.49924078 0.517 0.19 126.123 109.331
"S1-psi28.9" 1 200 0.1934055 140.14061 0.49760306 0.515 0.19 165.207 142.225
"S1-psi52.3" 1 50 0.37636563 99.622443 0.41595189 0.443 0.363 116.797 98.9867
"S1-psi52.3" 1 100 0.37664457 128.38917 0.41490322 0.442 0.363 152.765 128.675
"S1-psi52.3" 1 200 0.37701277 165.94797 0.41352139 0.44 0.363 200.415 167.543
"S2-psi0.0" 2 50 0 60.138546 0.65781943 0.653 0 55.4793 57.4577
"S2-psi0.0" 2 100 0 78.33794 0.65648218 0.652 0 72.2701 74.4917
"S2-psi0.0" 2 200 0 102.03367 0.65440477 0.65 0 94.5601 96.8452
"S2-psi8.1" 2 50 0.049972194 62.762207 0.61189455 0.633 0.049 63.9532 63.2573
"S2-psi8.1" 2 100 0.050011486 81.818164 0.61062815 0.631 0.049 83.3126 82.0061
"S2-psi8.1" 2 200 0.050075038 106.10881 0.60858406 0.63 0.049 109.119 106.686
"S2-psi15.6" 2 50 0.09881501 66.295589 0.58296174 0.608 0.097 67.2927 65.8001
"S2-psi15.6" 2 100 0.098897203 85.947405 0.58164615 0.607 0.097 87.7539 85.3624
"S2-psi15.6" 2 200 0.099012168 112.37833 0.57980966 0.605 0.097 114.766 110.91
"S2-psi29.5" 2 50 0.19350655 71.973653 0.52799822 0.564 0.189 75.4123 71.8523
"S2-psi29.5" 2 100 0.19365185 93.598103 0.52685173 0.562 0.189 98.2881 93.1629
"S2-psi29.5" 2 200 0.19387347 121.47213 0.5251064 0.561 0.189 128.745 121.184
"S2-psi53.1" 2 50 0.37571591 81.910839 0.43780314 0.479 0.359 87.9475 82.2384
"S2-psi53.1" 2 100 0.37594951 107.27071 0.43690976 0.478 0.359 114.598 106.589
"S2-psi53.1" 2 200 0.37631212 140.49328 0.43552516 0.477 0.359 150.336 138.812
"S3-psi8.1" 3 100 0.051122229 93.27302 0.57914709 0.589 0.051 103.587 93.1905
"S3-psi15.4" 3 100 0.099084031 98.073384 0.55247291 0.566 0.098 110.799 97.0438
"S3-psi28.8" 3 100 0.19193765 103.6458 0.50989894 0.527 0.189 121.155 102.261
"S3-psi41.2" 3 100 0.28452926 112.87769 0.46748844 0.493 0.276 138.181 110.482
"S3-psi51.9" 3 100 0.37625999 117.60141 0.43087236 0.46 0.355 159.845 120.171
"A-psi0.0" 4 50 0 45.846015 0.7053941 0.705 0 42.2535 48.4006
"A-psi0.0" 4 100 0 60.77991 0.70398108 0.704 0 55.0351 62.745
"A-psi0.0" 4 200 0 80.515772 0.70176796 0.702 0 72.0036 81.5695
EOD
$M1_50 << EOD
0 72.1758 67.8141
0.0511984 81.0582 73.5261
0.0992903 85.9953 76.8889
0.193055 96.7661 84.3171
0.376366 116.797 98.9867
EOD
$M1_100 << EOD
0 94.32 88.0952
0.0512387 105.644 95.351
0.099362 112.003 99.6574
0.193194 126.123 109.331
0.376645 152.765 128.675
EOD
$M1_200 << EOD
0 123.463 114.562
0.0513032 138.412 124.069
0.0994777 146.661 129.619
0.193406 165.207 142.225
0.377013 200.415 167.543
EOD
$M2_50 << EOD
0 55.4793 57.4577
0.0499722 63.9532 63.2573
0.098815 67.2927 65.8001
0.193507 75.4123 71.8523
0.375716 87.9475 82.2384
EOD
$M2_100 << EOD
0 72.2701 74.4917
0.0500115 83.3126 82.0061
0.0988972 87.7539 85.3624
0.193652 98.2881 93.1629
0.37595 114.598 106.589
EOD
$M2_200 << EOD
0 94.5601 96.8452
0.050075 109.119 106.686
0.0990122 114.766 110.91
0.193873 128.745 121.184
0.376312 150.336 138.812
EOD
$M3_100 << EOD
0.0511222 103.587 93.1905
0.099084 110.799 97.0438
0.191938 121.155 102.261
0.284529 138.181 110.482
0.37626 159.845 120.171
EOD
$T << EOD
"S1-psi0.0" 0.61490646 0.618 0 0
"S1-psi8.1" 0.5768008 0.588 0.051198396 0.051
"S1-psi15.4" 0.54982303 0.564 0.099290316 0.098
"S1-psi28.9" 0.50031868 0.518 0.19305543 0.19
"S1-psi52.3" 0.41595189 0.443 0.37636563 0.363
"S2-psi0.0" 0.65781943 0.653 0 0
"S2-psi8.1" 0.61189455 0.633 0.049972194 0.049
"S2-psi15.6" 0.58296174 0.608 0.09881501 0.097
"S2-psi29.5" 0.52799822 0.564 0.19350655 0.189
"S2-psi53.1" 0.43780314 0.479 0.37571591 0.359
"S3-psi8.1" 0.57914709 0.589 0.051122229 0.051
"S3-psi15.4" 0.55247291 0.566 0.099084031 0.098
"S3-psi28.8" 0.50989894 0.527 0.19193765 0.189
"S3-psi41.2" 0.46748844 0.493 0.28452926 0.276
"S3-psi51.9" 0.43087236 0.46 0.37625999 0.355
"A-psi0.0" 0.7053941 0.705 0 0
EOD
set multiplot layout 2,2 title 'dem-paper.csv: our DEM against the paper; our fit, spherical: A = 0.265, α = 2.46, n = 0.367, η = 1.9, φ̃_a = 0.74; natural: η = 1.54' noenhanced font ',13'
set key top left Left reverse samplen 2 spacing 1.1 box lc rgb '#bbbbbb' opaque font ',11'
set xlabel 'coarse volume fraction φ_a (–)'
set ylabel 'G (MPa)'
set xrange [0:0.43]
set yrange [0:230]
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
