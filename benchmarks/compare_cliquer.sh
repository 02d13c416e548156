#!/usr/bin/env bash
# Same-script comparison of `concord clique --solver exact` against cliquer (Debian package,
# GPL: run as a separate process only, never linked) on the same DIMACS files: one core
# (taskset -c 0), wall time of the whole process (start, read file, solve), minimum of 3 runs
# for runs under 2 s, a time limit per run. The method of shared/data/dimacs/PEERS.md, so its
# PMC column can be calibrated by the cliquer ratio.
#
#   benchmarks/compare_cliquer.sh [--tier must|stretch|all] [--limit SECONDS] [--synthetic]
#
# --synthetic also exports concord's synthetic registration graphs (N x outlier ratio) and runs
# both solvers on them. Prints a Markdown table and the totals.
set -euo pipefail
cd "$(dirname "$0")/.."
tier=must
limit=60
synthetic=0
while [ $# -gt 0 ]; do
  case "$1" in
    --tier) tier=$2; shift 2 ;;
    --limit) limit=$2; shift 2 ;;
    --synthetic) synthetic=1; shift ;;
    *) echo "usage: $0 [--tier must|stretch|all] [--limit SECONDS] [--synthetic]" >&2; exit 2 ;;
  esac
done

if ! command -v cliquer >/dev/null 2>&1; then
  if [ "$(id -u)" -eq 0 ]; then sudo_cmd=""; else sudo_cmd="sudo"; fi
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -q cliquer >/dev/null \
    || { $sudo_cmd apt-get update -q >/dev/null && DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -q cliquer >/dev/null; }
fi
concord=${CONCORD:-build/bin/concord}
[ -x "$concord" ] || { echo "error: build concord first (scripts/test or cmake --build --preset release)" >&2; exit 1; }
data=../shared/data/dimacs

# Wall seconds of one run of "$@" (or ">LIMIT" when the time limit stopped it).
wall() {
  local start end
  start=$(date +%s.%N)
  if ! timeout "$limit" taskset -c 0 "$@" >/dev/null 2>&1; then
    echo ">$limit"
    return
  fi
  end=$(date +%s.%N)
  awk -v a="$start" -v b="$end" 'BEGIN { print b - a }'
}
lt() { awk -v a="$1" -v b="$2" 'BEGIN { exit !(a < b) }'; }
best_of() {
  local t best
  best=$(wall "$@")
  case "$best" in ">"*) echo "$best"; return ;; esac
  if lt "$best" 2; then
    for _ in 1 2; do
      t=$(wall "$@")
      if lt "$t" "$best"; then best=$t; fi
    done
  fi
  printf '%.3f' "$best"
}

instances=()
if [ "$tier" != none ]; then
  while IFS=$'\t' read -r name _ _ omega itier; do
    [ "$name" = instance ] && continue
    if [ "$tier" = all ] || [ "$tier" = "$itier" ]; then instances+=("$data/$name.clq|$omega"); fi
  done < "$data/OMEGA.tsv"
fi
if [ "$synthetic" = 1 ]; then
  export_dir=$(mktemp -d)
  "$concord" bench-clique --synthetic --solvers exact --export-dir "$export_dir" \
    --sizes 500,1000,2000,5000 --outliers 0.5,0.9,0.99 >/dev/null
  for f in "$export_dir"/*.clq; do instances+=("$f|-"); done
fi

echo "| instance | omega | concord exact s | cliquer s | cliquer / concord |"
echo "|---|---|---|---|---|"
total_concord=0
total_cliquer=0
for entry in "${instances[@]}"; do
  file=${entry%%|*}
  omega=${entry##*|}
  name=$(basename "$file" .clq)
  c=$(best_of "$concord" clique --dimacs "$file" --time-limit "$limit")
  q=$(best_of cliquer -su -q -q "$file")
  ratio="-"
  case "$c$q" in
    *">"*) ;;
    *) ratio=$(awk -v a="$q" -v b="$c" 'BEGIN { printf "%.1f", a / b }')
       total_concord=$(awk -v a="$total_concord" -v b="$c" 'BEGIN { print a + b }')
       total_cliquer=$(awk -v a="$total_cliquer" -v b="$q" 'BEGIN { print a + b }') ;;
  esac
  echo "| $name | $omega | $c | $q | $ratio |"
done
awk -v c="$total_concord" -v q="$total_cliquer" 'BEGIN {
  printf "\nboth finished: concord %.2f s, cliquer %.2f s, ratio %.1f\n", c, q, q / (c + 1e-9) }'
