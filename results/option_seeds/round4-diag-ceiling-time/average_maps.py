import json, math
D = 'results/option_seeds/round4-diag-ceiling-time'
def load(s, u):
    f = f'results/option_seeds/confirm-round2-529cc97/seed-{s}/heatmap.json' if u == 'final' else f'{D}/seed-{s}-update-{u}.json'
    return json.load(open(f))
def stats(m):
    h, w = len(m), len(m[0])
    door = lambda x, y: x == w // 2 or y == w // 2
    val = lambda x, y: 0 <= x < w and 0 <= y < h and m[y][x] is not None
    vals = [m[y][x] for y in range(h) for x in range(w) if val(x, y)]
    doors = [m[y][x] for y in range(h) for x in range(w) if val(x, y) and door(x, y)]
    inside = [m[y][x] for y in range(h) for x in range(w) if val(x, y) and not door(x, y)
              and not any(val(x+dx, y+dy) and door(x+dx, y+dy) for dx, dy in ((1,0),(-1,0),(0,1),(0,-1)))]
    ratio = (sum(doors)/len(doors)) / (sum(vals)/len(vals))
    sv = sorted(vals)
    import bisect
    pct = sum((bisect.bisect_left(sv, d) + 0.5*(bisect.bisect_right(sv, d)-bisect.bisect_left(sv, d)-1))/(len(sv)-1) for d in doors)/len(doors)
    si = sorted(inside)
    auc = sum(bisect.bisect_left(si, d) + 0.5*(bisect.bisect_right(si, d)-bisect.bisect_left(si, d)) for d in doors)/(len(doors)*len(si))
    return ratio, pct, auc
def avg(maps):
    h, w = len(maps[0]), len(maps[0][0])
    out = [[None]*w for _ in range(h)]
    for y in range(h):
        for x in range(w):
            v = [m[y][x] for m in maps if m[y][x] is not None]
            if len(v) == len(maps): out[y][x] = sum(v)/len(v)
    fl = [v for r in out for v in r if v is not None]
    lo, hi = min(fl), max(fl)
    return [[None if v is None else (v-lo)/(hi-lo) for v in r] for r in out]
# The tool's doorway statistics (tools/heatmap/cell_map.cpp) on the mean of several
# checkpoints' normalized on-policy maps (renormalized to [0, 1]); point AUC, no
# interval. Run from the repository root.
# sanity: reimplementation equals the tool on one map
j = load('123', 4000)
print('check', [round(x, 4) for x in stats(j['value'])], round(j['doorway_ratio'], 4), round(j['doorway_percentile'], 4), round(j['doorway_auc'], 4))
for s in ['123', '127', '131', '135', '136']:
    for us in (['final'], [5500, 'final'], [4750, 5500, 'final'], [4000, 4750, 5500, 'final']):
        try:
            maps = [load(s, u)['value'] for u in us]
        except FileNotFoundError:
            continue
        r, p, a = stats(avg(maps) if len(maps) > 1 else maps[0])
        ok = r >= 2 and p >= 0.9 and a >= 0.8
        print(f'seed {s} maps {us}: ratio {r:.2f} percentile {p:.2f} auc {a:.3f} {"in" if ok else "out"} (AUC point, no interval)')
