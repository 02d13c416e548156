#!/usr/bin/env python3
"""Cuts a single-robot g2o/TORO pose graph into two robots (docs/results.md, session 25).

    benchmarks/split_into_robots.py GRAPH OUT

Poses 0 .. N/2-1 become robot a's, N/2 .. N-1 robot b's, keyed as GTSAM symbols ('a' << 56 + k,
'b' << 56 + k); the one odometry edge between the halves is dropped, so the closures fall within
either robot and between them. Every other field is copied as written.
"""
import sys

ROBOT_A, ROBOT_B = 97 << 56, 98 << 56


def main(source, target):
    lines = open(source).read().split("\n")
    ids = set()
    for line in lines:
        t = line.split()
        if t and t[0].startswith("VERTEX"):
            ids.add(int(t[1]))
        elif t and t[0].startswith("EDGE"):
            ids.update((int(t[1]), int(t[2])))
    n = max(ids) + 1
    half = n // 2

    def key(k):
        return ROBOT_A + k if k < half else ROBOT_B + (k - half)

    out = []
    for line in lines:
        t = line.split()
        if not t:
            continue
        if t[0].startswith("VERTEX"):
            t[1] = str(key(int(t[1])))
        elif t[0].startswith("EDGE"):
            i, j = int(t[1]), int(t[2])
            if {i, j} == {half - 1, half}:
                continue  # the odometry edge between the two robots
            t[1], t[2] = str(key(i)), str(key(j))
        out.append(" ".join(t))
    open(target, "w").write("\n".join(out) + "\n")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
