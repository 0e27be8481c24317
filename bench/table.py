#!/usr/bin/env python3
"""Joins Google Benchmark JSON (geometry_bench) and peers.py JSON into the Markdown table of
bench/RESULTS.md, with the ratio peer / roadloop (above 1: roadloop is faster)."""
import json
import sys


def main():
    ours = json.load(open(sys.argv[1]))
    peers = json.load(open(sys.argv[2]))
    rows = {}
    for b in ours["benchmarks"]:
        name = b["name"]  # BM_Validate/1000/0
        parts = name.split("/")
        if len(parts) < 3:
            continue
        op, n, jitter = parts[0][3:], int(parts[1]), int(parts[2])
        unit = {"ms": 1.0, "us": 1e-3, "ns": 1e-6}[b["time_unit"]]
        rows.setdefault((jitter, n), {})[op] = b["real_time"] * unit
    print("| shape | n | validate ms | GEOS is_valid ms | ratio | triangulate ms | earcut ms | ratio |"
          " preview L3 ms | re-evaluate ms | move 1 vertex µs |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    for (jitter, n) in sorted(rows):
        r = rows[(jitter, n)]
        shape = "jittered" if jitter else "smooth"
        p = peers.get(f"{shape}_{n}", {})

        def fmt(v):
            return "–" if v is None else (f"{v:.3g}" if v < 100 else f"{v:.0f}")

        def ratio(a, b):
            return "–" if a is None or b is None or b == 0 else f"{a / b:.1f}×"

        v, g = r.get("Validate"), p.get("geos_is_valid_ms")
        t, e = r.get("Triangulate"), p.get("earcut_ms")
        g_low, e_low = p.get("geos_is_valid_ms_at_least"), p.get("earcut_ms_at_least")
        mv = r.get("PreviewMoveOneVertex")
        gs = fmt(g) if g_low is None else f"> {fmt(g_low)} (skipped)"
        es = fmt(e) if e_low is None else f"> {fmt(e_low)} (skipped)"
        gr = ratio(g, v) if g_low is None else "> " + ratio(g_low, v)
        er = ratio(e, t) if e_low is None else "> " + ratio(e_low, t)
        print(f"| {shape} | {n:,} | {fmt(v)} | {gs} | {gr} | {fmt(t)} | {es} | {er} |"
              f" {fmt(r.get('PreviewLevel3'))} | {fmt(r.get('PreviewReevaluate'))} |"
              f" {fmt(None if mv is None else mv * 1000)} |")


if __name__ == "__main__":
    main()
