# Best-case episodes on obstacle2d (SPEC.md 2.1/2.2), for docs/results.md: for each validation
# context of a run in a results database, the return and way-point count of the three-segment path
# over the obstacle at clearance c (way-points 0.01 apart), maximised over c. With --forbidden the
# path also clears obstacle2d-forbidden's band (0.10 above the obstacle). A bound on what a policy
# of that shape can score, and how many way-points of the 200 it leaves.
# Usage: python3 deploy/analysis/best_paths.py DB RUN_ID [--forbidden]
import json, math, sqlite3, sys
S = (0.0, 0.05); G = (1.0, 0.05)
def dist_rect(p, ho, wo, xo):
    dx = max(xo - p[0], 0.0, p[0] - (xo + wo)); dz = max(0.0 - p[1], 0.0, p[1] - ho)
    return math.hypot(dx, dz)
def waypoints(a, b):
    L = math.hypot(b[0] - a[0], b[1] - a[1]); n = math.ceil(L / 0.01 - 1e-9)
    return [(a[0] + (b[0] - a[0]) * (i + 1) / n, a[1] + (b[1] - a[1]) * (i + 1) / n) for i in range(n)]
def episode(ho, wo, xo, c):
    top = ho + (0.10 if FORBIDDEN else 0.0) + c
    pts = [S, (xo - c, top), (xo + wo + c, top), G]
    wps = []
    for a, b in zip(pts, pts[1:]): wps += waypoints(a, b)
    ret = 0.0
    for i, p in enumerate(wps):
        if i >= 200: return None
        d = dist_rect(p, ho, wo, xo)
        if d < 0.01: return None
        ret += 50 * math.exp(-(0.5 / 0.16) * (((p[0] - G[0]) ** 2 + (p[1] - G[1]) ** 2) + 0.25)) - 1.5 / (7 * (d + 0.03) ** 2)
    return ret + 30 * (200 - len(wps)), len(wps)
FORBIDDEN = "--forbidden" in sys.argv[3:]
db = sqlite3.connect(f"file:{sys.argv[1]}?mode=ro", uri=True); run = int(sys.argv[2])
ctx = [json.loads(v) for (v,) in db.execute(
    "SELECT values_json FROM contexts WHERE run_id=? AND kind='validation' ORDER BY idx", (run,))]
best_all = []
for ho, wo, xo in ctx:
    best = max((r for c in [0.011 + 0.002 * i for i in range(195)] if (r := episode(ho, wo, xo, c))), default=None)
    best_all.append(best)
    print(f"h_o {ho:.3f} w_o {wo:.3f} x_o {xo:.3f}: best return {best[0]:8.1f} with {best[1]:3d} way-points" if best else "infeasible")
print("mean best return", sum(b[0] for b in best_all) / len(best_all), " way-points mean", sum(b[1] for b in best_all) / len(best_all),
      "max", max(b[1] for b in best_all))
