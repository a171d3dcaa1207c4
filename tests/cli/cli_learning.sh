#!/usr/bin/env bash
# Heavy: BT-SAC must actually learn obstacle2d through the command a user runs. 400 episodes on 5
# training contexts (about 10 s): the final learning-curve point must be a collision-free return
# well above what the untrained policy scores (negative: it collides). The full figures
# (2000 episodes, 20 contexts, 3 seeds >= 2250) are measured with the same command and reported.
set -euo pipefail
BTRL="$1"
final=$("$BTRL" train --method bt-sac --contexts 5 --episodes 400 --seed 0 --progress-every 0 2>/dev/null |
        grep '^curve ' | tail -1)
echo "$final"
echo "$final" | awk '{
  for (i = 2; i <= NF; ++i) { split($i, kv, "="); v[kv[1]] = kv[2] }
  if (v["episode"] != 400) { print "FAIL: last curve point is not episode 400"; exit 1 }
  if (v["mean_return"] + 0 <= 1500) { print "FAIL: BT-SAC did not learn (mean_return " v["mean_return"] ")"; exit 1 }
  if (v["collisions"] + 0 != 0) { print "FAIL: still colliding on " v["collisions"] " contexts"; exit 1 }
  print "ok: learned, mean_return " v["mean_return"]
}'
