#!/usr/bin/env python3
"""phong's mesh simplification against MeshLab's quadric edge collapse and meshoptimizer.

For each mesh and ratio meshoptimizer and phong run alternately (--runs times each) and the
median time of each is reported: the time of the simplification call alone (phong's is measured
by its own tool, without I/O). MeshLab, which is there for its accuracy (its result does not
change from run to run) and takes seconds, runs --meshlab-runs times (default once) before them. meshoptimizer and phong are timed
two ways, the same for both:
- cold: the first call in a fresh process (meshoptimizer in a child Python, phong in its tool),
  so its memory is new to the process and every page of it faults in;
- warm: the median of --warm more calls on the same input in that process (as in a long-running
  process such as phong's viewer; freed memory is reused).
MeshLab is timed in this process. Every output is then
measured by phong's surface_error (two-sided, area-sampled, relative to the input's bounding-box
diagonal) through `simplify_tool --measure`, which also says whether it is a closed manifold.

    pip install pymeshlab meshoptimizer numpy
    cargo build --release -p phong --example simplify_tool
    python3 bench/simplify_vs.py [--meshes DIR] [--runs 5] [--meshlab-runs 1] [--warm 5]
                                 [--samples 300000] [--threads N]

Prints one table and writes it as markdown to bench/results/simplify.md.
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
TOOL = ROOT / "target" / "release" / "examples" / "simplify_tool"


def read_ply(path):
    data = Path(path).read_bytes()
    end = data.index(b"end_header\n") + len(b"end_header\n")
    header = data[:end].decode().split("\n")
    count = lambda name: int(next(l for l in header if l.startswith(f"element {name} ")).split()[2])
    nv, nf = count("vertex"), count("face")
    v = np.frombuffer(data, dtype="<f4", count=nv * 3, offset=end).reshape(-1, 3)
    rec = np.dtype([("n", "u1"), ("i", "<i4", (3,))])
    f = np.frombuffer(data, dtype=rec, count=nf, offset=end + 12 * nv)
    assert (f["n"] == 3).all()
    return v.astype(np.float64), f["i"].astype(np.int64)


def write_ply(path, v, f):
    used = np.unique(f)
    remap = np.full(len(v), -1, dtype=np.int64)
    remap[used] = np.arange(len(used))
    v, f = v[used].astype("<f4"), remap[f].astype("<i4")
    head = (
        "ply\nformat binary_little_endian 1.0\n"
        f"element vertex {len(v)}\nproperty float x\nproperty float y\nproperty float z\n"
        f"element face {len(f)}\nproperty list uchar int vertex_indices\nend_header\n"
    )
    rec = np.zeros(len(f), dtype=np.dtype([("n", "u1"), ("i", "<i4", (3,))]))
    rec["n"], rec["i"] = 3, f
    Path(path).write_bytes(head.encode() + v.tobytes() + rec.tobytes())


def run_meshlab(v, f, target, out):
    import pymeshlab

    ms = pymeshlab.MeshSet()
    ms.add_mesh(pymeshlab.Mesh(vertex_matrix=v, face_matrix=f))
    start = time.perf_counter()
    ms.meshing_decimation_quadric_edge_collapse(
        targetfacenum=target,
        qualitythr=0.3,
        preservenormal=True,
        preservetopology=True,
        optimalplacement=True,
        planarquadric=False,
        autoclean=True,
    )
    ms_time = (time.perf_counter() - start) * 1e3
    m = ms.current_mesh()
    write_ply(out, m.vertex_matrix(), m.face_matrix())
    return ms_time


def meshopt_calls(v, f, target, out, warm):
    """Times one meshoptimizer call, then `warm` more on the same input: (first, [warm...])."""
    import meshoptimizer as mo

    pos = np.ascontiguousarray(v, dtype=np.float32)
    idx = np.ascontiguousarray(f.reshape(-1), dtype=np.uint32)
    times = []
    for _ in range(1 + warm):
        dst = np.zeros(idx.size, dtype=np.uint32)
        start = time.perf_counter()
        n = mo.simplify(dst, idx, pos, target_index_count=3 * target, target_error=1.0)
        times.append((time.perf_counter() - start) * 1e3)
    write_ply(out, v, dst[:n].reshape(-1, 3).astype(np.int64))
    return times[0], times[1:]


def run_meshopt_cold(path, target, out):
    """One meshoptimizer call in a fresh Python process (imports and reading outside the clock)."""
    res = subprocess.run(
        [sys.executable, __file__, "--meshopt-once", str(path), str(target), str(out)],
        check=True, capture_output=True, text=True,
    )
    return float(res.stdout)


def run_meshopt_warm(v, f, target, out, warm):
    return statistics.median(meshopt_calls(v, f, target, out, warm)[1])


def run_ours(path, target, out, warm, threads=None):
    """phong's tool: (first call in the fresh process, median of `warm` more)."""
    env = dict(os.environ)
    if threads:
        env["RAYON_NUM_THREADS"] = str(threads)
    res = subprocess.run(
        [str(TOOL), str(path), str(out), "--target", str(target), "--warm", str(warm)],
        check=True, capture_output=True, text=True, env=env,
    )
    r = json.loads(res.stdout)
    return r["ms"], r["warm_ms"]


def measure(original, simplified, samples):
    res = subprocess.run(
        [str(TOOL), "--measure", str(original), str(simplified), "--samples", str(samples)],
        check=True, capture_output=True, text=True,
    )
    return json.loads(res.stdout)


def main():
    if len(sys.argv) == 5 and sys.argv[1] == "--meshopt-once":
        v, f = read_ply(sys.argv[2])
        print(meshopt_calls(v, f, int(sys.argv[3]), sys.argv[4], 0)[0])
        return
    ap = argparse.ArgumentParser()
    ap.add_argument("--meshes", default=os.environ.get("PHONG_MESHES", "/work/shared/meshes"))
    ap.add_argument("--runs", type=int, default=5, help="alternating meshoptimizer/phong runs")
    ap.add_argument("--meshlab-runs", type=int, default=1)
    ap.add_argument("--warm", type=int, default=5, help="warm calls per run (median)")
    ap.add_argument("--samples", type=int, default=300_000)
    ap.add_argument("--files", default="bunny.ply,bunny_1m.ply")
    ap.add_argument("--ratios", default="0.5,0.1,0.01")
    ap.add_argument("--out", default=str(ROOT / "bench" / "results" / "simplify.md"))
    ap.add_argument("--threads", type=int, default=None,
                    help="threads for phong (RAYON_NUM_THREADS); default: all cores. "
                         "MeshLab and meshoptimizer run on one thread either way")
    args = ap.parse_args()
    if not TOOL.exists():
        sys.exit(f"build it first: cargo build --release -p phong --example simplify_tool ({TOOL})")
    tmp = Path(tempfile.mkdtemp(prefix="simplify_vs_"))
    rows = []
    for name in args.files.split(","):
        path = Path(args.meshes) / name
        v, f = read_ply(path)
        for ratio in map(float, args.ratios.split(",")):
            target = int(round(len(f) * ratio))
            outs = {m: tmp / f"{path.stem}_{ratio}_{m}.ply" for m in ("meshlab", "meshopt", "ours")}
            times = {m: [] for m in outs}
            warm = {m: [] for m in ("meshopt", "ours")}
            for _ in range(args.meshlab_runs):
                times["meshlab"].append(run_meshlab(v, f, target, outs["meshlab"]))
            for _ in range(args.runs):  # alternate A B, A B, ...
                times["meshopt"].append(run_meshopt_cold(path, target, outs["meshopt"]))
                warm["meshopt"].append(run_meshopt_warm(v, f, target, outs["meshopt"], args.warm))
                cold, hot = run_ours(path, target, outs["ours"], args.warm, args.threads)
                times["ours"].append(cold)
                warm["ours"].append(hot)
            row = {"mesh": name, "ratio": ratio, "target": target}
            for m, out in outs.items():
                r = measure(path, out, args.samples)
                row[m] = {
                    "triangles": r["triangles"],
                    "ms": statistics.median(times[m]),
                    "times": times[m],
                    "warm_ms": statistics.median(warm[m]) if m in warm else None,
                    "warm_times": warm.get(m),
                    "mean": r["error"]["mean"],
                    "hausdorff": r["error"]["hausdorff"],
                    "closed": r["closed_manifold"],
                }
            rows.append(row)
            print(json.dumps(row), file=sys.stderr, flush=True)
    table = format_table(rows)
    print(table)
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(
        "# Simplification: phong vs MeshLab quadric edge collapse vs meshoptimizer\n\n"
        "Produced by `python3 bench/simplify_vs.py` (median of alternating runs; errors by "
        "phong's `surface_error`, relative to the bbox diagonal; `closed` = ours is a closed "
        "manifold). meshoptimizer and phong times: cold = first call in a fresh process, "
        "warm = median of later calls on the same input in that process (see the script's "
        "docstring). phong ran on "
        + (f"{args.threads} thread(s)" if args.threads else f"all {os.cpu_count()} cores")
        + "; MeshLab and meshoptimizer on one.\n\n" + table + "\n"
    )


def format_table(rows):
    head = ["mesh", "ratio", "target"]
    for m in ("MeshLab", "meshopt", "ours"):
        head += [f"{m} tris", f"{m} ms" if m == "MeshLab" else f"{m} ms cold/warm"]
        head += [f"{m} mean", f"{m} haus"]
    head += ["ours closed", "mean ours/ML", "haus ours/ML", "time ours/mo cold", "warm"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in rows:
        cells = [r["mesh"], f"{r['ratio']:g}", str(r["target"])]
        for m in ("meshlab", "meshopt", "ours"):
            x = r[m]
            ms = f"{x['ms']:.0f}" if m == "meshlab" else f"{x['ms']:.0f} / {x['warm_ms']:.0f}"
            cells += [str(x["triangles"]), ms, f"{x['mean']:.2e}", f"{x['hausdorff']:.2e}"]
        o, ml, mo = r["ours"], r["meshlab"], r["meshopt"]
        cells += [
            "yes" if o["closed"] else "NO",
            f"{o['mean'] / ml['mean']:.2f}",
            f"{o['hausdorff'] / ml['hausdorff']:.2f}",
            f"{o['ms'] / mo['ms']:.2f}",
            f"{o['warm_ms'] / mo['warm_ms']:.2f}",
        ]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


if __name__ == "__main__":
    main()
