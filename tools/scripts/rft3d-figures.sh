#!/usr/bin/env bash
# Figures of docs/rft3d.md: the angle conventions (drawn here by gnuplot),
# Li's generic alpha maps, and the DEM-fitted maps (when the fitted set and
# its table are present).
# Usage: bash tools/scripts/rft3d-figures.sh [GRFT_BINARY]
set -euo pipefail
cd "$(dirname "$0")/../.."
grft=${1:-build/release/tools/grft/grft}
out=docs/figures
gnuplot <<'GP'
set terminal pngcairo size 1100,520 font 'Sans,11'
set output 'docs/figures/rft3d-angles.png'
set multiplot layout 1,2
# (a) Li's plane: the plate at beta, its leading normal, the velocity at gamma.
set title "Li's plane (e_r horizontal along the motion, e_z up)" font 'Sans,11'
unset border; unset xtics; unset ytics; unset key
set size ratio -1
set xrange [-1.6:1.9]; set yrange [-1.5:1.3]
b = 30*pi/180; g = 40*pi/180
set arrow 1 from -1.4,0 to 1.7,0 nohead dt 3 lc rgb '#999999'
set label 1 'horizontal' at 1.2,0.08 tc rgb '#777777' font 'Sans,9'
set arrow 2 from -cos(b),-sin(b) to cos(b),sin(b) nohead lw 6 lc rgb '#444444'
set label 2 'plate (line at {/Symbol b})' at 0.55,0.62 font 'Sans,10'
set arrow 3 from 0,0 to 0.75*sin(b),-0.75*cos(b) head filled lw 2 lc rgb '#2ca02c'
set label 3 'leading normal n = (sin {/Symbol b}, -cos {/Symbol b})' at -1.25,-0.9 tc rgb '#2ca02c' font 'Sans,9'
set arrow 4 from 0,0 to 1.1*cos(g),-1.1*sin(g) head filled lw 2 lc rgb '#d62728'
set label 4 'v = |v| (cos {/Symbol g}, -sin {/Symbol g})' at 0.9,-0.6 tc rgb '#d62728' font 'Sans,9'
set object 1 circle at 0,0 size 0.45 arc [0:30] fs empty border lc rgb '#444444'
set label 5 '{/Symbol b}' at 0.5,0.12 font 'Sans,12'
set object 2 circle at 0,0 size 0.6 arc [-40:0] fs empty border lc rgb '#d62728'
set label 6 '{/Symbol g}' at 0.65,-0.22 tc rgb '#d62728' font 'Sans,12'
set arrow 5 from -1.3,-1.3 to -0.8,-1.3 head filled lc rgb '#000000'
set arrow 6 from -1.3,-1.3 to -1.3,-0.8 head filled lc rgb '#000000'
set label 7 'e_r' at -0.78,-1.35 font 'Sans,10'
set label 8 'e_z' at -1.36,-0.7 font 'Sans,10'
set label 9 "{/Symbol b} in [-90, 90] deg: > 0 leading face looking down\n{/Symbol g} in [-90, 90] deg: 90 straight down, -90 straight up\n{/Symbol s}_z = {/Symbol a}_z|z| up,  {/Symbol s}_r = -{/Symbol a}_x|z| along e_r" at -1.55,1.15 font 'Sans,9'
plot NaN
unset arrow; unset label; unset object
# (b) From above: an element's characteristic plane and the out-of-plane velocity.
set title "From above: the element's characteristic plane P" font 'Sans,11'
set xrange [-1.4:1.7]; set yrange [-1.3:1.4]
p = 25*pi/180; v = 65*pi/180
set arrow 1 from -1.2*cos(p),-1.2*sin(p) to 1.5*cos(p),1.5*sin(p) nohead dt 2 lw 2 lc rgb '#1f77b4'
set label 1 'P = span(e_h, e_z)' at 1.0,0.85 tc rgb '#1f77b4' font 'Sans,10'
set arrow 2 from 0,0 to 0.8*cos(p),0.8*sin(p) head filled lw 2 lc rgb '#2ca02c'
set label 2 'e_h: horizontal part of n' at 0.45,0.05 tc rgb '#2ca02c' font 'Sans,9'
set arrow 3 from 0,0 to 1.2*cos(v),1.2*sin(v) head filled lw 2 lc rgb '#d62728'
set label 3 'v (horizontal part)' at 0.3,1.2 tc rgb '#d62728' font 'Sans,9'
c = 1.2*cos(v-p)
set arrow 4 from 0,0 to c*cos(p),c*sin(p) head filled lw 3 lc rgb '#ff7f0e'
set label 4 'v_P: drives the element' at 0.85,0.2 tc rgb '#ff7f0e' font 'Sans,9'
set arrow 5 from c*cos(p),c*sin(p) to 1.2*cos(v),1.2*sin(v) nohead dt 3 lc rgb '#999999'
set label 5 'v across P: slices edgewise' at -0.35,0.75 tc rgb '#777777' font 'Sans,9'
set label 9 "force = A s ({/Symbol s}_r e_r + {/Symbol s}_z e_z),  s = |v_P| / |v|  (--out-of-plane scale)\n                                                    s = 1  (--out-of-plane ignore)" at -1.35,-1.05 font 'Sans,9'
plot NaN
unset multiplot
GP
"$grft" rft3d alpha --zeta-N-m3 1e6 --plot "$out/rft3d-alpha-generic.png"
map=data/dem/plastic-6mm-plate-intrusion.csv
"$grft" rft3d fit --table "$map" --covariance-scaling residual --plot "$out/rft3d-alpha-plastic-6mm-dem.png" >/dev/null
"$grft" rft3d fit --table "$map" --order-gamma 2 --covariance-scaling residual \
  --plot "$out/rft3d-alpha-plastic-6mm-dem-order12.png" >/dev/null
echo "wrote $out/rft3d-angles.png and the alpha maps"
