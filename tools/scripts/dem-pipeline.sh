#!/usr/bin/env bash
# DEM -> force table -> grft fit -> fits/ parameter set -> grft predict, and a
# figure of the DEM points, the fitted Eq. 13 law and the thesis's Table 2 law
# (docs/dem-experiments.md, "Pipeline").
#
#   tools/scripts/dem-pipeline.sh [--scene data/scenes/rod-drag-6mm-full.toml]
#       [--sweep psi_deg=0:90:10] [--table data/dem/plastic-6mm-rod-drag.csv]
#       [--base fits/plastic-6mm.toml] [--name plastic-6mm-dem] [--outdir out/dem-pipeline]
#       [--threads 2] [--grft build/release/tools/grft/grft]
#
# With --table an existing table is used (its end-cap part is TABLE-endcap.csv);
# otherwise `grft dem table` computes it (resumable: rerun after an
# interruption). Writes OUTDIR/NAME.csv (+ -endcap.csv), OUTDIR/NAME.toml (the
# fitted set: sidewall and end cap), OUTDIR/NAME-predict.json and
# OUTDIR/NAME.png.
#
#   tools/scripts/dem-pipeline.sh --plate data/dem/plastic-6mm-plate.csv [--out F.png]
#
# plots a plate table instead: sigma(alpha), tau(alpha) and mu_peff(alpha)
# with their standard errors (Fig. 44), and the lab tractions f_x, f_z (Fig. 45).
set -euo pipefail

if [[ "${1:-}" == "--plate" ]]; then
  plate=${2:?"--plate needs a table"}
  out=${plate%.csv}.png
  [[ "${3:-}" == "--out" ]] && out=${4:?"--out needs a file"}
  [[ -f "$plate" ]] || { echo "dem-pipeline.sh: plate table '$plate' not found" >&2; exit 2; }
  mu=$(awk -F': ' '/^# mu_body:/{print $2}' "$plate")
  gnuplot <<GP
set terminal pngcairo size 1100,420 font "sans,10" noenhanced
set output "$out"
set datafile separator ","
set multiplot layout 1,2 title "$(basename "$plate"): DEM plate drag (leading face)"
set xlabel "alpha (deg)"; set xrange [0:180]; set xtics 30; set key top right
set ylabel "stress (Pa)"; set grid
set title "normal and shear stress; lab tractions"
plot "$plate" u 1:2:4 w yerrorlines pt 7 lc rgb "#c0392b" t "sigma", \
     "" u 1:3:5 w yerrorlines pt 5 lc rgb "#2e86c1" t "tau", \
     "" u 1:8 w lp dt 2 pt 4 lc rgb "#7f8c8d" t "f_x", \
     "" u 1:9 w lp dt 2 pt 6 lc rgb "#27ae60" t "f_z", 0 lc rgb "black" notitle
set title "mu_peff = tau / sigma (dashed: +- mu_body = ${mu:-?})"
set ylabel "mu_peff"; set key bottom right
plot "$plate" u 1:6:7 w yerrorlines pt 7 lc rgb "#8e44ad" t "mu_peff", \
     ${mu:-0} dt 2 lc rgb "black" notitle, -${mu:-0} dt 2 lc rgb "black" notitle
unset multiplot
GP
  echo "dem-pipeline: figure $out"
  exit 0
fi

scene=data/scenes/rod-drag-6mm-full.toml
sweep=psi_deg=0:90:10
table=""
base=fits/plastic-6mm.toml
name=plastic-6mm-dem
outdir=out/dem-pipeline
threads=2
grft=${GRFT:-build/release/tools/grft/grft}
while [[ $# -gt 0 ]]; do
  case "$1" in
    --scene) scene=$2; shift 2;;
    --sweep) sweep=$2; shift 2;;
    --table) table=$2; shift 2;;
    --base) base=$2; shift 2;;
    --name) name=$2; shift 2;;
    --outdir) outdir=$2; shift 2;;
    --threads) threads=$2; shift 2;;
    --grft) grft=$2; shift 2;;
    -h|--help) sed -n '2,16p' "$0"; exit 0;;
    *) echo "dem-pipeline.sh: unknown argument '$1' (see --help)" >&2; exit 2;;
  esac
done
[[ -x "$grft" ]] || { echo "dem-pipeline.sh: grft executable '$grft' not found (build it or pass --grft)" >&2; exit 2; }
[[ -f "$base" ]] || { echo "dem-pipeline.sh: base parameter set '$base' not found" >&2; exit 2; }
mkdir -p "$outdir"

# 1. The DEM table (sidewall part + end-cap part).
if [[ -z "$table" ]]; then
  table="$outdir/$name.csv"
  "$grft" dem table --scene "$scene" --sweep "$sweep" --out "$table" --threads "$threads"
fi
endcap="${table%.csv}-endcap.csv"
[[ -f "$table" && -f "$endcap" ]] || { echo "dem-pipeline.sh: need $table and $endcap" >&2; exit 2; }

# 2. Fit Eq. 13: the sidewall (other part from the base), then the end cap
#    (sidewall from the first fit).
"$grft" fit --model eq13 --part sidewall --data "$table" --base "$base" \
  --out "$outdir/$name-sidewall.toml" --name "$name-sidewall" --json > "$outdir/$name-fit-sidewall.json"
"$grft" fit --model eq13 --part endcap --data "$endcap" --base "$outdir/$name-sidewall.toml" \
  --out "$outdir/$name.toml" --name "$name" \
  --description "Eq. 13 fitted to grft DEM rod drag ($(basename "$table"))" --json > "$outdir/$name-fit-endcap.json"

# 3. Prediction with the fitted law next to the thesis's.
"$grft" predict --law "$outdir/$name.toml" --json > "$outdir/$name-predict.json"
"$grft" predict --law "$base" --json > "$outdir/$name-predict-base.json"

# 4. Figure: DEM points, fitted law, Table 2 law.
param() {  # param FILE SECTION KEY
  awk -v s="[$2]" -v k="$3" '$0==s{f=1;next} /^\[/{f=0} f && $1==k {print $3; exit}' "$1"
}
declare -A P
for set in fit base; do
  file=$outdir/$name.toml; [[ $set == base ]] && file=$base
  for part in sidewall endcap; do
    for k in C_S_N C_F_N C_L_N gamma; do
      P[$set,$part,$k]=$(param "$file" "$part" "$k")
    done
  done
done
gp="$outdir/$name.gp"
cat > "$gp" <<GP
set terminal pngcairo size 1100,460 font "sans,10" noenhanced
set output "$outdir/$name.png"
set multiplot layout 1,2 title "$(basename "$table"): DEM (points), fitted Eq. 13 (solid), thesis Table 2 (dashed)"
d2r = pi/180
set datafile separator ","
set key top left
set xlabel "psi (deg)"; set ylabel "force (N)"; set xrange [0:90]
sp(CS,g,x)  = CS*sin(atan(g*sin(x*d2r)))
sa(CF,CL,x) = CF*cos(x*d2r) + CL*(1-sin(x*d2r))
cp(CF,CL,x) = CF*sin(x*d2r) + CL*(1-cos(x*d2r))
ca(CS,g,x)  = CS*sin(atan(g*cos(x*d2r)))
set title "sidewalls"
plot "$table" u 1:2:4 w yerrorbars pt 7 lc rgb "#c0392b" t "F_perp DEM", \
     "" u 1:3:5 w yerrorbars pt 5 lc rgb "#2e86c1" t "F_par DEM", \
     sp(${P[fit,sidewall,C_S_N]},${P[fit,sidewall,gamma]},x) lw 2 lc rgb "#c0392b" t "F_perp fit", \
     sa(${P[fit,sidewall,C_F_N]},${P[fit,sidewall,C_L_N]},x) lw 2 lc rgb "#2e86c1" t "F_par fit", \
     sp(${P[base,sidewall,C_S_N]},${P[base,sidewall,gamma]},x) dt 2 lw 2 lc rgb "#c0392b" t "F_perp Table 2", \
     sa(${P[base,sidewall,C_F_N]},${P[base,sidewall,C_L_N]},x) dt 2 lw 2 lc rgb "#2e86c1" t "F_par Table 2"
set title "leading end cap (rod frame: F_par along the axis)"
plot "$endcap" u 1:2:4 w yerrorbars pt 7 lc rgb "#8e44ad" t "F_perp DEM", \
     "" u 1:3:5 w yerrorbars pt 5 lc rgb "#27ae60" t "F_par DEM", \
     cp(${P[fit,endcap,C_F_N]},${P[fit,endcap,C_L_N]},x) lw 2 lc rgb "#8e44ad" t "F_perp fit", \
     ca(${P[fit,endcap,C_S_N]},${P[fit,endcap,gamma]},x) lw 2 lc rgb "#27ae60" t "F_par fit", \
     cp(${P[base,endcap,C_F_N]},${P[base,endcap,C_L_N]},x) dt 2 lw 2 lc rgb "#8e44ad" t "F_perp Table 2", \
     ca(${P[base,endcap,C_S_N]},${P[base,endcap,gamma]},x) dt 2 lw 2 lc rgb "#27ae60" t "F_par Table 2"
unset multiplot
GP
gnuplot "$gp"
echo "dem-pipeline: table $table, fit $outdir/$name.toml, prediction $outdir/$name-predict.json, figure $outdir/$name.png"
