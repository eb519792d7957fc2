#!/usr/bin/env bash
# Oscillating rod (thesis Sec. 3.5.2, Fig. 39) in grft's DEM and in LAMMPS:
# a 10 cm x 1.6 cm square rod in the 6 mm medium, x = A sin(2 pi f t), for
# (f, A) = (4 Hz, 1.59 cm), (1 Hz, 1.59 cm), (4 Hz, 0.20 cm) as in Fig. 39C.
# Writes OUTDIR/osc-f<f>-A<A>.csv (grft) and -lammps.csv, a summary JSON per
# case, and docs/figures/dem-osc-force.png (lateral force over the phase).
#
#   tools/scripts/dem-validate-osc.sh [--outdir out/dem-validate] [--no-lammps]
#       [--grft build/tools/grft/grft] [--figure docs/figures/dem-osc-force.png]
#       [--plot-only]   (analyse and plot the series already in OUTDIR)
set -euo pipefail
outdir=out/dem-validate
grft=${GRFT:-build/tools/grft/grft}
lammps=--lammps
figure=docs/figures/dem-osc-force.png
run=1
while [[ $# -gt 0 ]]; do
  case "$1" in
    --outdir) outdir=$2; shift 2;;
    --grft) grft=$2; shift 2;;
    --no-lammps) lammps=""; shift;;
    --figure) figure=$2; shift 2;;
    --plot-only) run=0; shift;;
    -h|--help) sed -n '2,10p' "$0"; exit 0;;
    *) echo "dem-validate-osc.sh: unknown argument '$1' (see --help)" >&2; exit 2;;
  esac
done
[[ -x "$grft" ]] || { echo "dem-validate-osc.sh: '$grft' not found (build grft or pass --grft)" >&2; exit 2; }
mkdir -p "$outdir"
for c in "4 0.0159" "1 0.0159" "4 0.0020"; do
  set -- $c
  name=osc-f$1-A$2
  [[ $run == 1 ]] && nice -n 10 "$grft" dem validate osc-rod --bed-cache "$outdir/beds" \
    --frequency-hz "$1" --amplitude-m "$2" --cycles 2 $lammps \
    --out "$outdir/$name.csv" --json --quiet > "$outdir/$name.json"
  for e in "" "-lammps"; do
    [[ -f "$outdir/$name$e.csv" ]] || continue
    "$grft" dem validate osc-rod --analyze "$outdir/$name$e.csv" --frequency-hz "$1" \
      --amplitude-m "$2" > "$outdir/$name$e-metrics.json"
    echo "$name$e: $(tr -d '\n ' < "$outdir/$name$e-metrics.json")"
  done
done
# Figure: F_x against the phase t f (from the start of the motion), grft
# solid, LAMMPS dashed (f = 4 Hz, A = 1.59 cm).
plots=""
col=(1 2 3)
i=0
for c in "4 0.0159" "1 0.0159" "4 0.0020"; do
  set -- $c
  f=$(awk -F': ' '/^# start_time_s/{print $2}' "$outdir/osc-f$1-A$2.csv")
  plots+="'$outdir/osc-f$1-A$2.csv' skip 1 using ((\$1-$f)*$1):7 every 2 with lines lw 1.5 lc ${col[$i]} title 'grft f=$1 Hz, A=$2 m',"
  if [[ -n "$lammps" && -f "$outdir/osc-f$1-A$2-lammps.csv" ]]; then
    plots+="'$outdir/osc-f$1-A$2-lammps.csv' skip 1 using ((\$1-$f)*$1):7 every 2 with lines dt 2 lw 1 lc ${col[$i]} title 'LAMMPS f=$1 Hz, A=$2 m',"
  fi
  i=$((i+1))
done
gnuplot <<GP
set terminal pngcairo size 900,520 font ',10'
set output '$figure.tmp.png'
set datafile separator ','
set xlabel 'phase t f (cycles from the start of the motion)'
set ylabel 'lateral force F_x on the rod [N]'
set title 'Oscillating 10 cm x 1.6 cm rod in 6 mm grains (cf. thesis Fig. 39C); x = A sin(2 pi f t)'
set key outside right
set grid
plot ${plots%,}
GP
mv "$figure.tmp.png" "$figure"
echo "wrote $figure"
