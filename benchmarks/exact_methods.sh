#!/usr/bin/env bash
# exact-colour vs exact-mis on near-complete graphs: the measurement behind `exact`'s switch
# (complement average degree <= 8 -> exact-mis). Seeded random graphs G(n, 1 - d/(n-1)) with
# complement average degree d, plus the densest DIMACS instances; one row per graph.
#   benchmarks/exact_methods.sh [LIMIT_SECONDS]   (default 10)
set -euo pipefail
concord=${CONCORD:-build/bin/concord}
limit=${1:-10}
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
for n in 200 1000 3000; do
  for d in 2 4 8 12 16 24; do
    python3 - "$n" "$d" "$dir/n${n}_d${d}.clq" <<'PY'
import random, sys
n, d, path = int(sys.argv[1]), float(sys.argv[2]), sys.argv[3]
rng = random.Random(1000 * n + int(10 * d))
p_missing = d / (n - 1)
edges = [(u, v) for u in range(1, n + 1) for v in range(u + 1, n + 1) if rng.random() >= p_missing]
with open(path, "w") as f:
    f.write("p edge %d %d\n" % (n, len(edges)))
    f.writelines("e %d %d\n" % e for e in edges)
PY
  done
done
for f in MANN_a9 hamming6-2 hamming8-2 san200_0.9_2 sanr200_0.9 san400_0.9_1; do
  cp "../shared/data/dimacs/$f.clq" "$dir/"
done
echo "| graph | vertices | complement avg degree | solver | omega | proven | nodes | seconds |"
echo "|---|---|---|---|---|---|---|---|"
for f in "$dir"/*.clq; do
  for s in exact-colour exact-mis; do
    "$concord" clique --dimacs "$f" --solver "$s" --time-limit "$limit" --json 2>/dev/null |
      python3 -c "
import json, sys
j = json.load(sys.stdin)
n = j['vertices_in_graph']
d = 2 * (n * (n - 1) / 2 - j['edges_in_graph']) / n
print('| %s | %d | %.1f | %s | %d | %s | %d | %.3f |' % ('$(basename "$f" .clq)', n, d, '$s',
      j['omega'], 'yes' if j['proven_optimal'] else 'no', j['nodes'], j['seconds']))"
  done
done
