# gapstiff-speed-vs-error: time against error, one panel per section
# Run: gnuplot THIS_FILE (gnuplot >= 5). Datablocks $P<k>: seconds, error (as in the CSV), colour, shape, label; $F<k>: the Pareto front
set terminal pngcairo size 2100,2520 enhanced font 'Helvetica,19' background rgb 'white'
set output 'examples/bench/speed-vs-error/speed-vs-error.png'
set encoding utf8
set border lw 1.2
set tics out nomirror
set grid lc rgb '#dddddd'
set key at screen 0.63, graph 1 left top Left reverse samplen 1.5 spacing 1.1 box lc rgb '#bbbbbb' font ',11' noenhanced
set lmargin 12
set rmargin at screen 0.61
set multiplot layout 4,1
$P0 << EOD
5.84874e-10 0 0 0 ""
1.55305e-07 1.0595 1 1 ""
9.38054e-08 1.0595 2 2 ""
1.68065e-07 0.816809 3 3 ""
6.03792e-08 1.02258 4 4 ""
6.89143e-07 1.14603 5 5 ""
1.42082e-08 1.21679 6 6 ""
2.05831e-08 1.21679 7 7 ""
1.02682e-08 1.25337 8 8 ""
1.02291e-07 1.45731 9 9 ""
1.10413e-07 1.39153 10 10 ""
5.43459e-08 1.15812 11 11 ""
EOD
$F0 << EOD
10.2682 1.25337
14.2082 1.21679
54.3459 1.15812
60.3792 1.02258
168.065 0.816809
EOD
set title 'Model evaluation (Eqs. 10-17), one core'
set xlabel 'median time per state (ns)'
set ylabel 'max error vs quad (ulps × (1+κ); ∇: × (2+κ))'
set logscale x
set xtics auto
set format x '10^{%L}'
unset logscale y
set ytics auto
set format y '%g'
set xrange [0.329:1.23e+03]
set yrange [0:1.82]
unset arrow
unset label
set arrow 1 from 25, graph 0 to 25, graph 1 nohead dt 2 lw 1.5 lc rgb '#B22222'
set label 1 'target: scalar double < 25 ns' at 25, graph 0.95 right offset -0.5,0 tc rgb '#B22222' font ',11'
set arrow 2 from 5, graph 0 to 5, graph 1 nohead dt 2 lw 1.5 lc rgb '#B22222'
set label 2 'target: vectorised double < 5 ns' at 5, graph 0.85 right offset -0.5,0 tc rgb '#B22222' font ',11'
plot $F0 u 1:2 w steps lw 2 lc rgb '#444444' dt 1 title 'Pareto front', \
     $P0 u ($1*1e+09):($3 == 0 && $4 < 100 ? (abs($2)) : NaN) w p pt 7 ps 1.5 lc rgb '#0072B2' title 'baseline: e * sigma3 + 1 — Eigen array', \
     $P0 u ($1*1e+09):($3 == 1 && $4 < 100 ? (abs($2)) : NaN) w p pt 5 ps 1.5 lc rgb '#D55E00' title 'shear_modulus (checked) — scalar double', \
     $P0 u ($1*1e+09):($3 == 2 && $4 < 100 ? (abs($2)) : NaN) w p pt 9 ps 1.5 lc rgb '#009E73' title 'shear_modulus_unchecked (exp/log kernel) — scalar double', \
     $P0 u ($1*1e+09):($3 == 3 && $4 < 100 ? (abs($2)) : NaN) w p pt 13 ps 1.5 lc rgb '#CC79A7' title 'shear_modulus_from_powers_unchecked (three pow) — scalar double', \
     $P0 u ($1*1e+09):($3 == 4 && $4 < 100 ? (abs($2)) : NaN) w p pt 15 ps 1.5 lc rgb '#E69F00' title 'shear_modulus_unchecked — scalar float', \
     $P0 u ($1*1e+09):($3 == 5 && $4 < 100 ? (abs($2)) : NaN) w p pt 11 ps 1.5 lc rgb '#56B4E9' title 'shear_modulus_unchecked — scalar long double', \
     $P0 u ($1*1e+09):($3 == 6 && $4 < 100 ? (abs($2)) : NaN) w p pt 7 ps 1.5 lc rgb '#000000' title 'shear_modulus_unchecked — Eigen array double (vectorised)', \
     $P0 u ($1*1e+09):($3 == 7 && $4 < 100 ? (abs($2)) : NaN) w p pt 5 ps 1.5 lc rgb '#999999' title 'shear_modulus (checked) — Eigen array double (vectorised)', \
     $P0 u ($1*1e+09):($3 == 8 && $4 < 100 ? (abs($2)) : NaN) w p pt 9 ps 1.5 lc rgb '#8C564B' title 'shear_modulus_unchecked — Eigen array float (vectorised)', \
     $P0 u ($1*1e+09):($3 == 9 && $4 < 100 ? (abs($2)) : NaN) w p pt 13 ps 1.5 lc rgb '#1F3A93' title 'ceres::Jet<double,2> (value + gradient) — scalar', \
     $P0 u ($1*1e+09):($3 == 10 && $4 < 100 ? (abs($2)) : NaN) w p pt 15 ps 1.5 lc rgb '#B8860B' title 'shear_modulus_gradient_unchecked (analytic) — scalar double', \
     $P0 u ($1*1e+09):($3 == 11 && $4 < 100 ? (abs($2)) : NaN) w p pt 11 ps 1.5 lc rgb '#7B2D8E' title 'shear_modulus_gradient_unchecked (analytic) — Eigen array double', \
     $P0 u ($1*1e+09):(abs($2)):5 w labels left offset 0.8,0.35 font ',10' tc rgb '#333333' notitle
$P1 << EOD
2.365e-06 0.00287051 0 0 ""
7.2016e-05 0.0123958 1 0 ""
9.7073e-05 0.0123958 2 0 ""
9.4249e-05 0.00287051 3 0 ""
9.6643e-05 0.00287051 4 0 ""
3.416e-06 0.0648653 0 100 ""
0.000126078 0.0258389 1 100 ""
0.000210918 0.0123958 2 100 ""
9.1553e-05 0.0648653 3 100 ""
0.000330424 0.0151651 4 100 ""
7.8949e-05 0.00112025 0 1 ""
0.0103629 0.00411165 1 1 ""
0.00971808 0.00411165 2 1 ""
0.0105797 0.00112025 3 1 ""
0.010675 0.00112025 4 1 ""
7.5803e-05 0.0461929 0 101 ""
0.0105197 0.0392747 1 101 ""
0.0239621 0.00583805 2 101 ""
0.0105015 0.0461929 3 101 ""
0.0159578 0.0104259 4 101 ""
0.0361302 0.000239445 0 2 ""
1.02464 0.000359738 1 2 ""
1.1189 0.000359738 2 2 ""
0.825077 0.000239445 3 2 ""
0.819624 0.000239445 4 2 ""
0.0192508 0.0243778 0 102 ""
0.735324 0.0244719 1 102 ""
1.53188 0.00502412 2 102 ""
0.758459 0.0243778 3 102 ""
3.07728 0.00505251 4 102 ""
EOD
$F1 << EOD
2.365e-06 0.00287051
7.8949e-05 0.00112025
0.0361302 0.000239445
EOD
set title 'Calibration against the dem-spherical truth (1 % noise)'
set xlabel 'median time per fit (s)'
set ylabel 'max |p/p_{true} - 1|, p = A, α, n, η'
set logscale x
set xtics auto
set format x '10^{%L}'
set logscale y
set ytics auto
set format y '10^{%L}'
set xrange [1.33e-06:5.47]
set yrange [5.99e-05:0.259]
unset arrow
unset label
set arrow 1 from 0.0001, graph 0 to 0.0001, graph 1 nohead dt 2 lw 1.5 lc rgb '#B22222'
set label 1 'target: 30-row fit < 100 µs' at 0.0001, graph 0.95 right offset -0.5,0 tc rgb '#B22222' font ',11'
plot $F1 u 1:2 w steps lw 2 lc rgb '#444444' dt 1 title 'Pareto front', \
     $P1 u ($1*1):($4 == 0 ? ($3 == 0 && $4 < 100 ? ($2 < 1e-17 ? 1e-17 : abs($2)) : NaN) : NaN) w p pt 7 ps 1.4 lc rgb '#0072B2' title 'closed-form start only (linear LS in ln G, QR)', \
     $P1 u ($1*1):($4 == 100 ? ($3 == 0 && $4 >= 100 ? ($2 < 1e-17 ? 1e-17 : abs($2)) : NaN) : NaN) w p pt 6 ps 1.4 lw 1.5 lc rgb '#0072B2' notitle, \
     $P1 u ($1*1):($4 == 1 ? ($3 == 0 && $4 < 100 ? ($2 < 1e-17 ? 1e-17 : abs($2)) : NaN) : NaN) w p pt 5 ps 1.4 lc rgb '#0072B2' notitle, \
     $P1 u ($1*1):($4 == 101 ? ($3 == 0 && $4 >= 100 ? ($2 < 1e-17 ? 1e-17 : abs($2)) : NaN) : NaN) w p pt 4 ps 1.4 lw 1.5 lc rgb '#0072B2' notitle, \
     $P1 u ($1*1):($4 == 2 ? ($3 == 0 && $4 < 100 ? ($2 < 1e-17 ? 1e-17 : abs($2)) : NaN) : NaN) w p pt 9 ps 1.4 lc rgb '#0072B2' notitle, \
     $P1 u ($1*1):($4 == 102 ? ($3 == 0 && $4 >= 100 ? ($2 < 1e-17 ? 1e-17 : abs($2)) : NaN) : NaN) w p pt 8 ps 1.4 lw 1.5 lc rgb '#0072B2' notitle, \
     $P1 u ($1*1):($4 == 3 ? ($3 == 0 && $4 < 100 ? ($2 < 1e-17 ? 1e-17 : abs($2)) : NaN) : NaN) w p pt 13 ps 1.4 lc rgb '#0072B2' notitle, \
     $P1 u ($1*1):($4 == 103 ? ($3 == 0 && $4 >= 100 ? ($2 < 1e-17 ? 1e-17 : abs($2)) : NaN) : NaN) w p pt 12 ps 1.4 lw 1.5 lc rgb '#0072B2' notitle, \
     $P1 u ($1*1):($4 == 4 ? ($3 == 0 && $4 < 100 ? ($2 < 1e-17 ? 1e-17 : abs($2)) : NaN) : NaN) w p pt 15 ps 1.4 lc rgb '#0072B2' notitle, \
     $P1 u ($1*1):($4 == 104 ? ($3 == 0 && $4 >= 100 ? ($2 < 1e-17 ? 1e-17 : abs($2)) : NaN) : NaN) w p pt 14 ps 1.4 lw 1.5 lc rgb '#0072B2' notitle, \
     $P1 u ($1*1):($4 == 5 ? ($3 == 0 && $4 < 100 ? ($2 < 1e-17 ? 1e-17 : abs($2)) : NaN) : NaN) w p pt 11 ps 1.4 lc rgb '#0072B2' notitle, \
     $P1 u ($1*1):($4 == 105 ? ($3 == 0 && $4 >= 100 ? ($2 < 1e-17 ? 1e-17 : abs($2)) : NaN) : NaN) w p pt 10 ps 1.4 lw 1.5 lc rgb '#0072B2' notitle, \
     $P1 u ($1*1):($4 == 0 ? ($3 == 1 && $4 < 100 ? ($2 < 1e-17 ? 1e-17 : abs($2)) : NaN) : NaN) w p pt 7 ps 1.4 lc rgb '#D55E00' title 'two-stage Ceres (matrix, structure), least squares', \
     $P1 u ($1*1):($4 == 100 ? ($3 == 1 && $4 >= 100 ? ($2 < 1e-17 ? 1e-17 : abs($2)) : NaN) : NaN) w p pt 6 ps 1.4 lw 1.5 lc rgb '#D55E00' notitle, \
     $P1 u ($1*1):($4 == 1 ? ($3 == 1 && $4 < 100 ? ($2 < 1e-17 ? 1e-17 : abs($2)) : NaN) : NaN) w p pt 5 ps 1.4 lc rgb '#D55E00' notitle, \
     $P1 u ($1*1):($4 == 101 ? ($3 == 1 && $4 >= 100 ? ($2 < 1e-17 ? 1e-17 : abs($2)) : NaN) : NaN) w p pt 4 ps 1.4 lw 1.5 lc rgb '#D55E00' notitle, \
     $P1 u ($1*1):($4 == 2 ? ($3 == 1 && $4 < 100 ? ($2 < 1e-17 ? 1e-17 : abs($2)) : NaN) : NaN) w p pt 9 ps 1.4 lc rgb '#D55E00' notitle, \
     $P1 u ($1*1):($4 == 102 ? ($3 == 1 && $4 >= 100 ? ($2 < 1e-17 ? 1e-17 : abs($2)) : NaN) : NaN) w p pt 8 ps 1.4 lw 1.5 lc rgb '#D55E00' notitle, \
     $P1 u ($1*1):($4 == 3 ? ($3 == 1 && $4 < 100 ? ($2 < 1e-17 ? 1e-17 : abs($2)) : NaN) : NaN) w p pt 13 ps 1.4 lc rgb '#D55E00' notitle, \
     $P1 u ($1*1):($4 == 103 ? ($3 == 1 && $4 >= 100 ? ($2 < 1e-17 ? 1e-17 : abs($2)) : NaN) : NaN) w p pt 12 ps 1.4 lw 1.5 lc rgb '#D55E00' notitle, \
     $P1 u ($1*1):($4 == 4 ? ($3 == 1 && $4 < 100 ? ($2 < 1e-17 ? 1e-17 : abs($2)) : NaN) : NaN) w p pt 15 ps 1.4 lc rgb '#D55E00' notitle, \
     $P1 u ($1*1):($4 == 104 ? ($3 == 1 && $4 >= 100 ? ($2 < 1e-17 ? 1e-17 : abs($2)) : NaN) : NaN) w p pt 14 ps 1.4 lw 1.5 lc rgb '#D55E00' notitle, \
     $P1 u ($1*1):($4 == 5 ? ($3 == 1 && $4 < 100 ? ($2 < 1e-17 ? 1e-17 : abs($2)) : NaN) : NaN) w p pt 11 ps 1.4 lc rgb '#D55E00' notitle, \
     $P1 u ($1*1):($4 == 105 ? ($3 == 1 && $4 >= 100 ? ($2 < 1e-17 ? 1e-17 : abs($2)) : NaN) : NaN) w p pt 10 ps 1.4 lw 1.5 lc rgb '#D55E00' notitle, \
     $P1 u ($1*1):($4 == 0 ? ($3 == 2 && $4 < 100 ? ($2 < 1e-17 ? 1e-17 : abs($2)) : NaN) : NaN) w p pt 7 ps 1.4 lc rgb '#009E73' title 'two-stage Ceres (matrix, structure), huber loss (scale 0.1 in ln G)', \
     $P1 u ($1*1):($4 == 100 ? ($3 == 2 && $4 >= 100 ? ($2 < 1e-17 ? 1e-17 : abs($2)) : NaN) : NaN) w p pt 6 ps 1.4 lw 1.5 lc rgb '#009E73' notitle, \
     $P1 u ($1*1):($4 == 1 ? ($3 == 2 && $4 < 100 ? ($2 < 1e-17 ? 1e-17 : abs($2)) : NaN) : NaN) w p pt 5 ps 1.4 lc rgb '#009E73' notitle, \
     $P1 u ($1*1):($4 == 101 ? ($3 == 2 && $4 >= 100 ? ($2 < 1e-17 ? 1e-17 : abs($2)) : NaN) : NaN) w p pt 4 ps 1.4 lw 1.5 lc rgb '#009E73' notitle, \
     $P1 u ($1*1):($4 == 2 ? ($3 == 2 && $4 < 100 ? ($2 < 1e-17 ? 1e-17 : abs($2)) : NaN) : NaN) w p pt 9 ps 1.4 lc rgb '#009E73' notitle, \
     $P1 u ($1*1):($4 == 102 ? ($3 == 2 && $4 >= 100 ? ($2 < 1e-17 ? 1e-17 : abs($2)) : NaN) : NaN) w p pt 8 ps 1.4 lw 1.5 lc rgb '#009E73' notitle, \
     $P1 u ($1*1):($4 == 3 ? ($3 == 2 && $4 < 100 ? ($2 < 1e-17 ? 1e-17 : abs($2)) : NaN) : NaN) w p pt 13 ps 1.4 lc rgb '#009E73' notitle, \
     $P1 u ($1*1):($4 == 103 ? ($3 == 2 && $4 >= 100 ? ($2 < 1e-17 ? 1e-17 : abs($2)) : NaN) : NaN) w p pt 12 ps 1.4 lw 1.5 lc rgb '#009E73' notitle, \
     $P1 u ($1*1):($4 == 4 ? ($3 == 2 && $4 < 100 ? ($2 < 1e-17 ? 1e-17 : abs($2)) : NaN) : NaN) w p pt 15 ps 1.4 lc rgb '#009E73' notitle, \
     $P1 u ($1*1):($4 == 104 ? ($3 == 2 && $4 >= 100 ? ($2 < 1e-17 ? 1e-17 : abs($2)) : NaN) : NaN) w p pt 14 ps 1.4 lw 1.5 lc rgb '#009E73' notitle, \
     $P1 u ($1*1):($4 == 5 ? ($3 == 2 && $4 < 100 ? ($2 < 1e-17 ? 1e-17 : abs($2)) : NaN) : NaN) w p pt 11 ps 1.4 lc rgb '#009E73' notitle, \
     $P1 u ($1*1):($4 == 105 ? ($3 == 2 && $4 >= 100 ? ($2 < 1e-17 ? 1e-17 : abs($2)) : NaN) : NaN) w p pt 10 ps 1.4 lw 1.5 lc rgb '#009E73' notitle, \
     $P1 u ($1*1):($4 == 0 ? ($3 == 3 && $4 < 100 ? ($2 < 1e-17 ? 1e-17 : abs($2)) : NaN) : NaN) w p pt 7 ps 1.4 lc rgb '#CC79A7' title 'joint Ceres, least squares', \
     $P1 u ($1*1):($4 == 100 ? ($3 == 3 && $4 >= 100 ? ($2 < 1e-17 ? 1e-17 : abs($2)) : NaN) : NaN) w p pt 6 ps 1.4 lw 1.5 lc rgb '#CC79A7' notitle, \
     $P1 u ($1*1):($4 == 1 ? ($3 == 3 && $4 < 100 ? ($2 < 1e-17 ? 1e-17 : abs($2)) : NaN) : NaN) w p pt 5 ps 1.4 lc rgb '#CC79A7' notitle, \
     $P1 u ($1*1):($4 == 101 ? ($3 == 3 && $4 >= 100 ? ($2 < 1e-17 ? 1e-17 : abs($2)) : NaN) : NaN) w p pt 4 ps 1.4 lw 1.5 lc rgb '#CC79A7' notitle, \
     $P1 u ($1*1):($4 == 2 ? ($3 == 3 && $4 < 100 ? ($2 < 1e-17 ? 1e-17 : abs($2)) : NaN) : NaN) w p pt 9 ps 1.4 lc rgb '#CC79A7' notitle, \
     $P1 u ($1*1):($4 == 102 ? ($3 == 3 && $4 >= 100 ? ($2 < 1e-17 ? 1e-17 : abs($2)) : NaN) : NaN) w p pt 8 ps 1.4 lw 1.5 lc rgb '#CC79A7' notitle, \
     $P1 u ($1*1):($4 == 3 ? ($3 == 3 && $4 < 100 ? ($2 < 1e-17 ? 1e-17 : abs($2)) : NaN) : NaN) w p pt 13 ps 1.4 lc rgb '#CC79A7' notitle, \
     $P1 u ($1*1):($4 == 103 ? ($3 == 3 && $4 >= 100 ? ($2 < 1e-17 ? 1e-17 : abs($2)) : NaN) : NaN) w p pt 12 ps 1.4 lw 1.5 lc rgb '#CC79A7' notitle, \
     $P1 u ($1*1):($4 == 4 ? ($3 == 3 && $4 < 100 ? ($2 < 1e-17 ? 1e-17 : abs($2)) : NaN) : NaN) w p pt 15 ps 1.4 lc rgb '#CC79A7' notitle, \
     $P1 u ($1*1):($4 == 104 ? ($3 == 3 && $4 >= 100 ? ($2 < 1e-17 ? 1e-17 : abs($2)) : NaN) : NaN) w p pt 14 ps 1.4 lw 1.5 lc rgb '#CC79A7' notitle, \
     $P1 u ($1*1):($4 == 5 ? ($3 == 3 && $4 < 100 ? ($2 < 1e-17 ? 1e-17 : abs($2)) : NaN) : NaN) w p pt 11 ps 1.4 lc rgb '#CC79A7' notitle, \
     $P1 u ($1*1):($4 == 105 ? ($3 == 3 && $4 >= 100 ? ($2 < 1e-17 ? 1e-17 : abs($2)) : NaN) : NaN) w p pt 10 ps 1.4 lw 1.5 lc rgb '#CC79A7' notitle, \
     $P1 u ($1*1):($4 == 0 ? ($3 == 4 && $4 < 100 ? ($2 < 1e-17 ? 1e-17 : abs($2)) : NaN) : NaN) w p pt 7 ps 1.4 lc rgb '#E69F00' title 'joint Ceres, huber loss (scale 0.1 in ln G)', \
     $P1 u ($1*1):($4 == 100 ? ($3 == 4 && $4 >= 100 ? ($2 < 1e-17 ? 1e-17 : abs($2)) : NaN) : NaN) w p pt 6 ps 1.4 lw 1.5 lc rgb '#E69F00' notitle, \
     $P1 u ($1*1):($4 == 1 ? ($3 == 4 && $4 < 100 ? ($2 < 1e-17 ? 1e-17 : abs($2)) : NaN) : NaN) w p pt 5 ps 1.4 lc rgb '#E69F00' notitle, \
     $P1 u ($1*1):($4 == 101 ? ($3 == 4 && $4 >= 100 ? ($2 < 1e-17 ? 1e-17 : abs($2)) : NaN) : NaN) w p pt 4 ps 1.4 lw 1.5 lc rgb '#E69F00' notitle, \
     $P1 u ($1*1):($4 == 2 ? ($3 == 4 && $4 < 100 ? ($2 < 1e-17 ? 1e-17 : abs($2)) : NaN) : NaN) w p pt 9 ps 1.4 lc rgb '#E69F00' notitle, \
     $P1 u ($1*1):($4 == 102 ? ($3 == 4 && $4 >= 100 ? ($2 < 1e-17 ? 1e-17 : abs($2)) : NaN) : NaN) w p pt 8 ps 1.4 lw 1.5 lc rgb '#E69F00' notitle, \
     $P1 u ($1*1):($4 == 3 ? ($3 == 4 && $4 < 100 ? ($2 < 1e-17 ? 1e-17 : abs($2)) : NaN) : NaN) w p pt 13 ps 1.4 lc rgb '#E69F00' notitle, \
     $P1 u ($1*1):($4 == 103 ? ($3 == 4 && $4 >= 100 ? ($2 < 1e-17 ? 1e-17 : abs($2)) : NaN) : NaN) w p pt 12 ps 1.4 lw 1.5 lc rgb '#E69F00' notitle, \
     $P1 u ($1*1):($4 == 4 ? ($3 == 4 && $4 < 100 ? ($2 < 1e-17 ? 1e-17 : abs($2)) : NaN) : NaN) w p pt 15 ps 1.4 lc rgb '#E69F00' notitle, \
     $P1 u ($1*1):($4 == 104 ? ($3 == 4 && $4 >= 100 ? ($2 < 1e-17 ? 1e-17 : abs($2)) : NaN) : NaN) w p pt 14 ps 1.4 lw 1.5 lc rgb '#E69F00' notitle, \
     $P1 u ($1*1):($4 == 5 ? ($3 == 4 && $4 < 100 ? ($2 < 1e-17 ? 1e-17 : abs($2)) : NaN) : NaN) w p pt 11 ps 1.4 lc rgb '#E69F00' notitle, \
     $P1 u ($1*1):($4 == 105 ? ($3 == 4 && $4 >= 100 ? ($2 < 1e-17 ? 1e-17 : abs($2)) : NaN) : NaN) w p pt 10 ps 1.4 lw 1.5 lc rgb '#E69F00' notitle, \
     NaN w p pt 7 ps 1.4 lc rgb '#666666' title '30 rows', \
     NaN w p pt 5 ps 1.4 lc rgb '#666666' title '1000 rows', \
     NaN w p pt 9 ps 1.4 lc rgb '#666666' title '100000 rows', \
     NaN w p pt 6 ps 1.4 lc rgb '#666666' title 'open: with outliers (G × 0.6)', \
     $P1 u ($1*1):($2 < 1e-17 ? 1e-17 : abs($2)):5 w labels left offset 0.8,0.35 font ',10' tc rgb '#333333' notitle
$P2 << EOD
0.429368 3.61398e-10 0 0 ""
0.18488 3.61398e-10 1 1 ""
0.0049189 6.99553e-06 2 2 "tol 1e-03, 11 it."
0.0103161 8.87305e-07 3 3 ""
0.0115065 5.77854e-09 2 2 "tol 1e-06, 17 it."
0.0147535 1.0115e-06 4 4 ""
0.248526 0.00165531 5 5 "1000 steps"
0.963578 0.00129803 5 5 "4000 steps"
EOD
$F2 << EOD
0.0049189 6.99553e-06
0.0103161 8.87305e-07
0.0115065 5.77854e-09
0.18488 3.61398e-10
EOD
set title 'DEM stiffness probes, fines at 100 kPa, one core'
set xlabel 'median time per probe (s)'
set ylabel '|G / G_{static, reg 1e-13} - 1|'
set logscale x
set xtics (0.005, 0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1)
set format x '%g'
set logscale y
set ytics auto
set format y '10^{%L}'
set xrange [0.00277:1.71]
set yrange [9.03e-11:0.04]
unset arrow
unset label
set arrow 1 from graph 0, first 0.01 to graph 1, first 0.01 nohead dt 2 lw 1.5 lc rgb '#B22222'
set label 1 'target: 1 % of G' at graph 0.02, first 0.01 offset 0,0.6 tc rgb '#B22222' font ',11'
plot $F2 u 1:2 w steps lw 2 lc rgb '#444444' dt 1 title 'Pareto front', \
     $P2 u ($1*1):($3 == 0 && $4 < 100 ? ($2 < 1e-17 ? 1e-17 : abs($2)) : NaN) w p pt 7 ps 1.5 lc rgb '#0072B2' title 'static probe (SimplicialLDLT)', \
     $P2 u ($1*1):($3 == 1 && $4 < 100 ? ($2 < 1e-17 ? 1e-17 : abs($2)) : NaN) w p pt 5 ps 1.5 lc rgb '#D55E00' title 'static probe (CHOLMOD supernodal)', \
     $P2 u ($1*1):($3 == 2 && $4 < 100 ? ($2 < 1e-17 ? 1e-17 : abs($2)) : NaN) w p pt 9 ps 1.5 lc rgb '#009E73' title 'static probe (SSOR PCG)', \
     $P2 u ($1*1):($3 == 3 && $4 < 100 ? ($2 < 1e-17 ? 1e-17 : abs($2)) : NaN) w p pt 13 ps 1.5 lc rgb '#CC79A7' title 'static probe (SSOR PCG, the default)', \
     $P2 u ($1*1):($3 == 4 && $4 < 100 ? ($2 < 1e-17 ? 1e-17 : abs($2)) : NaN) w p pt 15 ps 1.5 lc rgb '#E69F00' title 'static probe (block-Jacobi PCG)', \
     $P2 u ($1*1):($3 == 5 && $4 < 100 ? ($2 < 1e-17 ? 1e-17 : abs($2)) : NaN) w p pt 11 ps 1.5 lc rgb '#56B4E9' title 'dynamic probe (Eq. 7)', \
     $P2 u ($1*1):($2 < 1e-17 ? 1e-17 : abs($2)):5 w labels left offset 0.8,0.35 font ',10' tc rgb '#333333' notitle
$P3 << EOD
21.1063 0.0198173 0 0 "500 fines"
EOD
$F3 << EOD
21.1063 0.0198173
EOD
set title 'DEM REV size: spread across seeds'
set xlabel 'median time per state (s)'
set ylabel 'std(G) / mean(G) across seeds'
set logscale x
set xtics (20)
set format x '%g'
set logscale y
set ytics (0.005, 0.01, 0.02, 0.05)
set format y '%g'
set xrange [11.9:37.5]
set yrange [0.00495:0.08]
unset arrow
unset label
set arrow 1 from graph 0, first 0.02 to graph 1, first 0.02 nohead dt 2 lw 1.5 lc rgb '#B22222'
set label 1 '2 % spread' at graph 0.02, first 0.02 offset 0,0.6 tc rgb '#B22222' font ',11'
plot $F3 u 1:2 w steps lw 2 lc rgb '#444444' dt 1 title 'Pareto front', \
     $P3 u ($1*1):($3 == 0 && $4 < 100 ? ($2 < 1e-17 ? 1e-17 : abs($2)) : NaN) w p pt 7 ps 1.5 lc rgb '#0072B2' title 'REV: prepare + equilibrate + static probe', \
     $P3 u ($1*1):($2 < 1e-17 ? 1e-17 : abs($2)):5 w labels left offset 0.8,0.35 font ',10' tc rgb '#333333' notitle
unset multiplot
unset output
