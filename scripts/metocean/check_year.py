#!/usr/bin/env python3
"""Independent recomputation of a series campaign's headline answers (docs/campaigns.md
§Answers) from the hourly series and the results table alone, compared with answers.json.

    python3 scripts/metocean/check_year.py scenarios/campaigns/pacwave_1995.toml \
        out/campaigns/pacwave_1995/results

Reads the campaign file's [sea] (file, bins, hs_max) and [answers] (hs_threshold,
window_hours); bins every record itself (Hs, Tp classes; centre of the class), looks its
cell's verdicts up in results.csv by (hs_m, tp_s) (a cell missing there is not operable),
and recomputes: operability per seed replicate, its mean and 95 % Student-t interval, per
month, the Hs-threshold share, the limiting-criterion shares of the non-operable time, the
windows (count, mean length, P(window >= N h)). Prints each number beside the tool's and
exits 1 on a difference above 1e-12. Standard library only (the t quantiles for 1-9 degrees
of freedom are the printed values of any table).
"""

import csv
import json
import math
import statistics
import sys
import tomllib
from collections import defaultdict
from pathlib import Path

# t(0.975; df): closed forms for 1 and 2 degrees of freedom (t = tan(pi (p - 1/2)) and
# t = (2p - 1) / sqrt(2 p (1 - p))), printed values for 3..9 (NIST/SEMATECH e-Handbook,
# table 1.3.6.7.2; 9 digits, so intervals from 4 or more seeds agree to about 1e-9)
P = 0.975
T975 = [math.tan(math.pi * (P - 0.5)), (2 * P - 1) / math.sqrt(2 * P * (1 - P)),
        3.182446305, 2.776445105, 2.570581836, 2.446911851, 2.364624252, 2.306004135,
        2.262157163]


def value(v):
    return v["value"] if isinstance(v, dict) else v


def main(campaign_file, results_dir):
    cf = Path(campaign_file)
    c = tomllib.loads(cf.read_text())
    sea = c["sea"]
    wh, wt = value(sea["bins"]["hs"]), value(sea["bins"]["tp"])
    thr = value(c["answers"]["hs_threshold"])
    hours = value(c["answers"].get("window_hours", {"value": []}))
    interval_h = value(sea.get("interval", {"value": 1}))
    rows = [r for r in (cf.parent / sea["file"]).read_text().splitlines() if not r.startswith("#")]
    recs = list(csv.DictReader(rows))
    res = Path(results_dir)
    table = list(csv.DictReader(open(res / "results.csv", newline="")))
    ans = json.loads((res / "answers.json").read_text())["answers"]
    ca = ans["configurations"][0]
    seeds = ans["seeds"]

    # verdicts per cell centre and seed; utilisations per cell
    verdict = {}
    util = defaultdict(lambda: defaultdict(list))
    for r in table:
        k = (float(r["hs_m"]), float(r["tp_s"]))
        verdict[(k, int(r["seed_id"]))] = r["operable"] == "1"
        if r["status"] != "ok":
            util[k]["simulation_failed"].append(math.inf)
        for h, v in r.items():
            if h.startswith("u.") and v != "":
                util[k][h[2:]].append(float(v))

    def cell(rec):
        hs, tp = float(rec["hs [m]"]), float(rec["tp [s]"])
        return ((math.floor(hs / wh) + 0.5) * wh, (math.floor(tp / wt) + 0.5) * wt)

    cells = [cell(r) for r in recs]
    months = [int(r["time"][5:7]) for r in recs]
    n = len(recs)
    passes = [[verdict.get((k, s), False) for k in cells] for s in range(seeds)]
    hs_ok = [float(r["hs [m]"]) <= thr for r in recs]

    bad = []

    def check(name, mine, tool, tol=1e-12):
        ok = abs(mine - tool) <= tol
        print(f"{name:44} {mine:.12g}  tool {tool:.12g}  {'ok' if ok else 'DIFFERS'}")
        if not ok:
            bad.append(name)

    def est(reps):
        m = statistics.fmean(reps)
        h = T975[len(reps) - 2] * statistics.stdev(reps) / math.sqrt(len(reps))
        return m, max(0.0, m - h), min(1.0, m + h)

    reps = [sum(p) / n for p in passes]
    m, lo, hi = est(reps)
    tol_t = 1e-12 if seeds <= 3 else 1e-8
    print("replicates", [round(x, 6) for x in reps], "tool", ca["overall"]["replicates"])
    check("operability mean", m, ca["overall"]["mean"])
    check("operability 95 % lower", lo, ca["overall"]["lo"], tol_t)
    check("operability 95 % upper", hi, ca["overall"]["hi"], tol_t)
    check("Hs threshold share", sum(hs_ok) / n, ca["overall_hs"])
    for g in ca["per_month"]:
        idx = [i for i in range(n) if months[i] == g["index"]]
        r = [sum(p[i] for i in idx) / len(idx) for p in passes]
        mm, ml, mh = est(r)
        check(f"month {g['index']:2} operability", mm, g["operability"]["mean"])
        check(f"month {g['index']:2} 95 % lower", ml, g["operability"]["lo"], tol_t)
        check(f"month {g['index']:2} 95 % upper", mh, g["operability"]["hi"], tol_t)
        check(f"month {g['index']:2} Hs threshold", sum(hs_ok[i] for i in idx) / len(idx),
              g["hs_threshold"])

    # limiting criterion of a cell: the largest mean utilisation (failed runs first); share of
    # the non-operable probability (1 - p of the cell, per record)
    lim = defaultdict(float)
    for k in set(cells):
        p = statistics.fmean(verdict.get((k, s), False) for s in range(seeds))
        cnt = cells.count(k)
        if p == 1:
            continue
        u = util.get(k)
        name = max(u.items(), key=lambda kv: statistics.fmean(kv[1]))[0] if u else None
        lim[name] += (1 - p) * cnt / n
    tot = sum(lim.values())
    tool = dict(ca["limiting_share"])
    for name, w in sorted(lim.items(), key=lambda kv: -kv[1]):
        label = name if name is not None else "hs_above_simulated_range"
        check(f"limiting share {label}", w / tot, tool.get(label, math.nan))

    # windows: maximal runs of operable records
    def windows(ok):
        out, run = [], 0
        for x in ok + [False]:
            if x:
                run += 1
            elif run:
                out.append(run * interval_h)
                run = 0
        return out

    w = ca["windows"]
    ws = [windows(p) for p in passes]
    check("windows: count (mean over seeds)", statistics.fmean(len(x) for x in ws), w["count"]["mean"])
    check("windows: mean length [h]", statistics.fmean(statistics.fmean(x) for x in ws),
          w["mean_length_h"]["mean"])
    wh_ = windows(hs_ok)
    check("windows Hs threshold: count", len(wh_), w["count_hs"])
    check("windows Hs threshold: mean length [h]", statistics.fmean(wh_), w["mean_length_hs_h"])
    for j, N in enumerate(hours):
        k = math.ceil(N / interval_h)
        starts = range(n - k + 1)

        def persist(ok):
            return sum(all(ok[i:i + k]) for i in starts) / len(starts)

        check(f"P(window >= {N} h)", statistics.fmean(persist(p) for p in passes),
              w["overall"][j]["mean"])
        check(f"P(window >= {N} h), Hs threshold", persist(hs_ok), w["overall_hs"][j])
    print("ALL AGREE" if not bad else f"{len(bad)} DIFFER: {bad}")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(*sys.argv[1:3]))
