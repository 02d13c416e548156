#!/usr/bin/env bash
# Loop-closure rejection table (docs/results.md): every strategy on a pose graph with a seeded
# fraction of random wrong loop closures; prints one markdown row per (fraction, strategy).
#   benchmarks/posegraph_table.sh GRAPH "FRACTIONS" [extra concord posegraph options]
# FRACTIONS are shares of wrong closures among all closures (0.1 = 10%), e.g. "0.1 0.3 0.5".
set -euo pipefail
graph=$1
fractions=$2
shift 2
concord=${CONCORD:-build/bin/concord}
strategies=${STRATEGIES:-"none mest:huber mest:cauchy gnc:tls pcm:loop:exact pcm:loop:exact+gnc:tls pcm:loop:exact+mest:cauchy"}
closures=$("$concord" posegraph --g2o "$graph" --strategy none "$@" --json 2>/dev/null |
  python3 -c 'import json,sys; print(json.load(sys.stdin)["loop_closures"])')
# Precision prints with 4 decimals and the wrong closures kept are counted: at 3 decimals a run
# keeping a few wrong closures among thousands shows as 1.000.
echo "| wrong closures | strategy | kept | wrong kept | precision | recall | RMSE to outlier-free optimum | seconds |"
echo "|---|---|---|---|---|---|---|---|"
for f in $fractions; do
  k=$(python3 -c "print(round($f / (1 - $f) * $closures))")
  for s in $strategies; do
    "$concord" posegraph --g2o "$graph" --strategy "$s" --inject-outliers "$k" --seed 1 "$@" --json 2>/dev/null |
      python3 -c "
import json, sys
j = json.load(sys.stdin)
kept = len(j['kept'])
print('| %d%% (%d) | \`%s\` | %d | %d | %.4f | %.4f | %.3f | %.1f |' % (round(100 * $f), j['injected'], j['strategy'],
      kept, round(kept * (1 - j['precision'])), j['precision'], j['recall'], j['ate_to_outlier_free_m'], j['seconds']))"
  done
done
