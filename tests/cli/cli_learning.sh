#!/usr/bin/env bash
# Heavy: BT-SAC must actually learn obstacle2d through the command a user runs. 800 episodes on 5
# training contexts (about 30 s): the final learning-curve point must be a collision-free return
# well above what the untrained policy scores (negative: it collides). With the per-episode
# streams, seed 0 passes 1500 near episode 480 and holds about 2400 from 780 on (400 episodes, the
# old budget, was on the edge: 787). The full figures (2000 episodes, 20 contexts, 5 seeds) are in
# docs/service-measurements.md.
set -euo pipefail
BTRL="$1"
final=$("$BTRL" train --method bt-sac --contexts 5 --episodes 800 --seed 0 --progress-every 0 2>/dev/null |
        grep '^curve ' | tail -1)
echo "$final"
echo "$final" | awk '{
  for (i = 2; i <= NF; ++i) { split($i, kv, "="); v[kv[1]] = kv[2] }
  if (v["episode"] != 800) { print "FAIL: last curve point is not episode 800"; exit 1 }
  if (v["mean_return"] + 0 <= 1500) { print "FAIL: BT-SAC did not learn (mean_return " v["mean_return"] ")"; exit 1 }
  if (v["collisions"] + 0 != 0) { print "FAIL: still colliding on " v["collisions"] " contexts"; exit 1 }
  print "ok: learned, mean_return " v["mean_return"]
}'
