#!/usr/bin/env bash
# Before/after check of grft's --json output over a fixed list of commands
# (tools/scripts/json-commands.txt), for refactors that must not change
# results.
#
#   json-regression.sh capture GRFT OUTDIR   run every command with GRFT, write
#                                            OUTDIR/NN.json (normalised)
#   json-regression.sh compare OLD NEW       capture both, report differences
#
# Normalisation drops what legitimately differs between two runs or two
# builds: wall-clock figures (keys ending in wall_s, *_per_s, *_per_second,
# elapsed_s), the "version" string, and the "options" record of options used
# (added by the schema work). Every other value must match to the last digit.
# Both builds run in the same scratch folder, so paths printed in the output
# agree.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
list="$here/json-commands.txt"

capture() {
  local exe out scratch n line cmd
  exe="$(realpath "$1")"; out="$2"
  mkdir -p "$out"
  scratch="${GRFT_JSON_SCRATCH:-/tmp/grft-json-regression}"
  rm -rf "$scratch"; mkdir -p "$scratch"
  n=0
  while IFS= read -r line; do
    [[ -z "$line" || "$line" == \#* ]] && continue
    n=$((n + 1))
    cmd="${line//@TMP@/$scratch}"
    cmd="${cmd//@DATA@/$root}"
    local file; file="$(printf '%s/%02d.json' "$out" "$n")"
    # shellcheck disable=SC2086
    local rc=0
    (cd "$root" && GRFT_PROGRESS_INTERVAL_S=1000 "$exe" $cmd >"$file.raw" 2>"$file.err") || rc=$?
    if [[ $rc -eq 0 ]]; then
      python3 - "$file.raw" "$file" "$line" <<'PY'
import json, sys
raw, out, line = sys.argv[1], sys.argv[2], sys.argv[3]
VOLATILE_SUFFIX = ("wall_s", "_per_s", "_per_second", "elapsed_s", "wall_seconds")
VOLATILE = {"version", "options", "wall_seconds", "steps_per_s", "seconds_per_step"}
def clean(v):
    if isinstance(v, dict):
        return {k: clean(x) for k, x in v.items()
                if k not in VOLATILE and not k.endswith(VOLATILE_SUFFIX)}
    if isinstance(v, list):
        return [clean(x) for x in v]
    return v
with open(raw) as f:
    data = json.load(f, parse_float=str, parse_int=str)
with open(out, "w") as f:
    f.write("# " + line + "\n")
    json.dump(clean(data), f, indent=1, sort_keys=True)
    f.write("\n")
PY
      rm -f "$file.raw" "$file.err"
    else
      echo "# $line" >"$file"; echo "FAILED (exit $rc): $(head -c 300 "$file.err")" >>"$file"
      rm -f "$file.raw" "$file.err"
    fi
    printf '%02d %s\n' "$n" "$(head -c 80 <<<"$line")" >&2
  done <"$list"
  rm -rf "$scratch"
}

# One capture at a time on a machine: the scratch folder's path appears in
# the outputs, so concurrent captures cannot each have their own.
exec 9>/tmp/grft-json-regression.lock
flock 9

case "${1:-}" in
  capture) capture "$2" "$3" ;;
  compare)
    work="$(mktemp -d)"
    capture "$2" "$work/old"; capture "$3" "$work/new"
    if diff -r "$work/old" "$work/new"; then
      echo "json-regression: $(ls "$work/old" | wc -l) commands, outputs identical"
      rm -rf "$work"
    else
      echo "json-regression: outputs differ (kept in $work)"; exit 1
    fi ;;
  *) sed -n '2,16p' "$0"; exit 2 ;;
esac
