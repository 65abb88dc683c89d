#!/usr/bin/env python3
"""Helper of bench/embree_compare.sh: one JSON row per (mesh, kind, threads), then the table.

  summarize_trace.py MESH KIND K.json E.json K.hits E.hits K-build.json E-build.json K.rss E.rss
  summarize_trace.py --table ROWS.jsonl
"""
import array, json, math, statistics, sys

def hits(path):
    data = open(path, "rb").read()
    assert data[:8] == b"HITS0001"
    floats, ints = array.array("f"), array.array("I")
    floats.frombytes(data[16:]); ints.frombytes(data[16:])
    return floats, ints

def agree(kf, ki, ef, ei, i):
    kt, kp, et, ep = kf[4 * i], ki[4 * i + 1], ef[4 * i], ei[4 * i + 1]
    khit, ehit = kp != 0xFFFFFFFF, ep != 0xFFFFFFFF
    if khit != ehit: return False
    if not khit or kp == 0xFFFFFFFE: return True
    return abs(kt - et) <= 1e-4 * max(abs(kt), abs(et))

if sys.argv[1] == "--table":
    rows = [json.loads(l) for l in open(sys.argv[2])]
    print("| mesh | triangles | rays | threads | Kousen Mrays/s | Embree Mrays/s | ratio | build ms, median (first) K / E | BVH bytes/tri (K / E) | peak RSS MB (K / E) | disagree |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['mesh']} | {r['triangles']} | {r['kind']} | {r['threads']} | {r['k_mrays']:.2f} | {r['e_mrays']:.2f} | "
              f"**{r['k_mrays'] / r['e_mrays']:.2f}** | {r['k_build']:.0f} ({r['k_build_first']:.0f}) / "
              f"{r['e_build']:.0f} ({r['e_build_first']:.0f}) | "
              f"{r['k_bytes'] / r['triangles']:.0f} / {r['e_bytes'] / r['triangles']:.0f} | "
              f"{r['k_rss']:.0f} / {r['e_rss']:.0f} | {r['disagree']} of {r['rays']} |")
    two = [r for r in rows if r["threads"] == 2]
    closest = [r["k_mrays"] / r["e_mrays"] for r in two if r["kind"] != "shadow"]
    shadow = [r["k_mrays"] / r["e_mrays"] for r in two if r["kind"] == "shadow"]
    print()
    print(f"2 threads: closest-hit ratio min {min(closest):.2f}, median {statistics.median(closest):.2f}; "
          f"shadow ratio min {min(shadow):.2f}, median {statistics.median(shadow):.2f}; "
          f"build ratio max {max(r['k_build'] / r['e_build'] for r in two):.2f} "
          f"(median {statistics.median(r['k_build'] / r['e_build'] for r in two):.2f}; first builds: "
          f"max {max(r['k_build_first'] / r['e_build_first'] for r in two):.2f}); "
          f"BVH bytes ratio max {max(r['k_bytes'] / r['e_bytes'] for r in two):.2f}; "
          f"worst disagreement {max(r['disagree'] / r['rays'] for r in two):.2e}")
    sys.exit(0)

mesh, kind, kj, ej, kh, eh, kb, eb, kr, er = sys.argv[1:]
k, e = json.load(open(kj)), json.load(open(ej))
kb, eb = json.load(open(kb)), json.load(open(eb))
kf, ki = hits(kh); ef, ei = hits(eh)
n = len(kf) // 4
disagree = sum(1 for i in range(n) if not agree(kf, ki, ef, ei, i))
rss = lambda p: int(open(p).read().split()[-1]) / 1024
print(json.dumps({"mesh": mesh, "kind": kind, "threads": k["threads"], "triangles": k["triangles"],
                  "rays": n, "k_mrays": k["mrays_per_s"], "e_mrays": e["mrays_per_s"],
                  "k_build": kb["build_ms"], "e_build": eb["build_ms"],
                  "k_build_first": kb["build_first_ms"], "e_build_first": eb["build_first_ms"],
                  "k_bytes": k["bvh_bytes"],
                  "e_bytes": e["bvh_bytes"], "k_rss": rss(kr), "e_rss": rss(er), "disagree": disagree}))
