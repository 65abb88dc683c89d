#!/usr/bin/env python3
"""Helper of bench/embree_compare.sh: Mrays/s against triangle count (2 threads), Kousen and
Embree per ray kind, as a log-log SVG written by hand (no plotting library needed).
    plot_trace.py ROWS.jsonl OUT.svg"""
import json, math, sys

rows = [json.loads(l) for l in open(sys.argv[1])]
rows = [r for r in rows if r["threads"] == 2]
W, H, L, R, T, B = 760, 470, 70, 170, 30, 50
colours = {"primary": "#1f77b4", "diffuse": "#d62728", "random": "#2ca02c", "shadow": "#9467bd"}
xs = [r["triangles"] for r in rows]
ys = [v for r in rows for v in (r["k_mrays"], r["e_mrays"])]
x0, x1 = math.floor(math.log10(min(xs))), math.ceil(math.log10(max(xs)))
y0, y1 = math.floor(math.log10(min(ys))), math.ceil(math.log10(max(ys)))
px = lambda x: L + (math.log10(x) - x0) / (x1 - x0) * (W - L - R)
py = lambda y: H - B - (math.log10(y) - y0) / (y1 - y0) * (H - T - B)
out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" font-family="sans-serif" font-size="12">',
       f'<rect width="{W}" height="{H}" fill="white"/>']
for e in range(x0, x1 + 1):  # grid and labels, decades
    out.append(f'<line x1="{px(10**e):.1f}" y1="{T}" x2="{px(10**e):.1f}" y2="{H-B}" stroke="#ddd"/>')
    out.append(f'<text x="{px(10**e):.1f}" y="{H-B+16}" text-anchor="middle">10^{e}</text>')
for e in range(y0, y1 + 1):
    for m in (1, 2, 5):
        v = m * 10**e
        if v > 10**y1: break
        out.append(f'<line x1="{L}" y1="{py(v):.1f}" x2="{W-R}" y2="{py(v):.1f}" stroke="#eee"/>')
        out.append(f'<text x="{L-6}" y="{py(v)+4:.1f}" text-anchor="end">{v:g}</text>')
out.append(f'<text x="{(L+W-R)/2}" y="{H-12}" text-anchor="middle">triangles</text>')
out.append(f'<text x="16" y="{(T+H-B)/2}" text-anchor="middle" transform="rotate(-90 16 {(T+H-B)/2})">Mrays/s (2 threads)</text>')
for kind, colour in colours.items():
    pts = sorted((r["triangles"], r["k_mrays"], r["e_mrays"], r["mesh"]) for r in rows if r["kind"] == kind)
    for idx, dash in ((1, ""), (2, ' stroke-dasharray="5,4"')):
        path = " ".join(f"{px(p[0]):.1f},{py(p[idx]):.1f}" for p in pts)
        out.append(f'<polyline points="{path}" fill="none" stroke="{colour}"{dash}/>')
        for p in pts:
            fill = colour if idx == 1 else "white"
            out.append(f'<circle cx="{px(p[0]):.1f}" cy="{py(p[idx]):.1f}" r="3.5" fill="{fill}" stroke="{colour}"/>')
for i, (kind, colour) in enumerate(colours.items()):  # legend
    y = T + 10 + 20 * i
    out.append(f'<line x1="{W-R+15}" y1="{y}" x2="{W-R+40}" y2="{y}" stroke="{colour}"/><text x="{W-R+46}" y="{y+4}">{kind}</text>')
y = T + 10 + 20 * len(colours) + 10
out.append(f'<circle cx="{W-R+27}" cy="{y}" r="3.5" fill="black"/><text x="{W-R+46}" y="{y+4}">Kousen (solid)</text>')
out.append(f'<circle cx="{W-R+27}" cy="{y+20}" r="3.5" fill="white" stroke="black"/><text x="{W-R+46}" y="{y+24}">Embree (dashed)</text>')
out.append("</svg>")
open(sys.argv[2], "w").write("\n".join(out) + "\n")
