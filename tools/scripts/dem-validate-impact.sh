#!/usr/bin/env bash
# Sphere impact (thesis Sec. 3.2.3, Fig. 21): a 6.35 cm aluminium sphere of
# 385 g dropped into the 6 mm medium (FREE motion) at 0.5-3 m/s, in grft's
# DEM and in LAMMPS (the sphere is a LAMMPS atom of its own type). Writes
# OUTDIR/impact-v<v>.csv (+ -lammps.csv, .json), OUTDIR/impact-peaks.csv and
# docs/figures/dem-impact-peak.png (peak deceleration vs speed) and
# docs/figures/dem-impact-accel.png (deceleration over time at 1.4 m/s).
#
#   tools/scripts/dem-validate-impact.sh [--outdir out/dem-validate] [--no-lammps]
#       [--speeds "0.5 1 1.4 2 3"] [--grft build/tools/grft/grft]
set -euo pipefail
outdir=out/dem-validate
grft=${GRFT:-build/tools/grft/grft}
lammps=--lammps
speeds="0.5 1 1.4 2 3"
figdir=docs/figures
while [[ $# -gt 0 ]]; do
  case "$1" in
    --outdir) outdir=$2; shift 2;;
    --grft) grft=$2; shift 2;;
    --no-lammps) lammps=""; shift;;
    --speeds) speeds=$2; shift 2;;
    --figdir) figdir=$2; shift 2;;
    -h|--help) sed -n '2,11p' "$0"; exit 0;;
    *) echo "dem-validate-impact.sh: unknown argument '$1' (see --help)" >&2; exit 2;;
  esac
done
[[ -x "$grft" ]] || { echo "dem-validate-impact.sh: '$grft' not found (build grft or pass --grft)" >&2; exit 2; }
mkdir -p "$outdir"
peaks="$outdir/impact-peaks.csv"
echo "speed_m_s,peak_grft_g,peak_lammps_g,penetration_grft_m,penetration_lammps_m" > "$peaks.tmp"
for v in $speeds; do
  name=impact-v$v
  nice -n 10 "$grft" dem validate impact --bed-cache "$outdir/beds" \
    --speed-m-s "$v" $lammps --out "$outdir/$name.csv" --json --quiet > "$outdir/$name.json"
  python3 - "$outdir/$name.json" "$v" >> "$peaks.tmp" <<'PY'
import json, sys
j = json.load(open(sys.argv[1])); l = j.get("lammps", {})
print(f'{sys.argv[2]},{j["grft"]["peak_deceleration_g"]},{l.get("peak_deceleration_g","nan")},'
      f'{j["grft"]["penetration_m"]},{l.get("penetration_m","nan")}')
PY
  echo "$name: $(tail -1 "$peaks.tmp")"
done
mv "$peaks.tmp" "$peaks"
gnuplot <<GP
set terminal pngcairo size 700,480 font ',10'
set datafile separator ','
set grid
set output '$figdir/dem-impact-peak.png.tmp'
set xlabel 'impact speed v_c [m/s]'
set ylabel 'peak deceleration [g]'
set title '6.35 cm, 385 g sphere into 6 mm grains (cf. thesis Fig. 21B)'
set key top left
plot '$peaks' skip 1 using 1:2 with linespoints pt 7 lw 1.5 title 'grft DEM', \
     '$peaks' skip 1 using 1:3 with linespoints pt 6 dt 2 lw 1.5 title 'LAMMPS'
set output '$figdir/dem-impact-accel.png.tmp'
set xlabel 'time after release [ms]'
set ylabel 'deceleration F_z / (M g)'
set title 'Impact at 1.4 m/s (cf. thesis Fig. 21A)'
t0 = system("awk -F': ' '/^# start_time_s/{print \$2}' $outdir/impact-v1.4.csv") + 0
plot '$outdir/impact-v1.4.csv' skip 1 using ((\$1-t0)*1e3):(\$9/(0.385*9.81)) with lines lw 1.5 title 'grft DEM', \
     '$outdir/impact-v1.4-lammps.csv' skip 1 using ((\$1-t0)*1e3):(\$9/(0.385*9.81)) with lines dt 2 lw 1.2 title 'LAMMPS'
GP
mv "$figdir/dem-impact-peak.png.tmp" "$figdir/dem-impact-peak.png"
mv "$figdir/dem-impact-accel.png.tmp" "$figdir/dem-impact-accel.png"
echo "wrote $peaks, $figdir/dem-impact-peak.png, $figdir/dem-impact-accel.png"
