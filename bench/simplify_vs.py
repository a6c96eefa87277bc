#!/usr/bin/env python3
"""phong's mesh simplification against MeshLab's quadric edge collapse and meshoptimizer.

For each mesh and ratio the three methods run alternately (MeshLab, meshoptimizer, phong;
repeated --runs times) and the median time of each is reported: the time of the simplification
call alone (phong's is measured by its own tool, without I/O). Every output is then measured by
phong's surface_error (two-sided, area-sampled, relative to the input's bounding-box diagonal)
through `simplify_tool --measure`, which also says whether it is a closed manifold.

    pip install pymeshlab meshoptimizer numpy
    cargo build --release -p phong --example simplify_tool
    python3 bench/simplify_vs.py [--meshes DIR] [--runs 3] [--samples 300000] [--threads N]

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


def run_meshopt(v, f, target, out):
    import meshoptimizer as mo

    pos = np.ascontiguousarray(v, dtype=np.float32)
    idx = np.ascontiguousarray(f.reshape(-1), dtype=np.uint32)
    dst = np.zeros(idx.size, dtype=np.uint32)
    start = time.perf_counter()
    n = mo.simplify(dst, idx, pos, target_index_count=3 * target, target_error=1.0)
    ms_time = (time.perf_counter() - start) * 1e3
    write_ply(out, v, dst[:n].reshape(-1, 3).astype(np.int64))
    return ms_time


def run_ours(path, target, out, threads=None):
    env = dict(os.environ)
    if threads:
        env["RAYON_NUM_THREADS"] = str(threads)
    res = subprocess.run(
        [str(TOOL), str(path), str(out), "--target", str(target)],
        check=True, capture_output=True, text=True, env=env,
    )
    return json.loads(res.stdout)["ms"]


def measure(original, simplified, samples):
    res = subprocess.run(
        [str(TOOL), "--measure", str(original), str(simplified), "--samples", str(samples)],
        check=True, capture_output=True, text=True,
    )
    return json.loads(res.stdout)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--meshes", default=os.environ.get("PHONG_MESHES", "/work/shared/meshes"))
    ap.add_argument("--runs", type=int, default=3)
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
            for _ in range(args.runs):  # alternate A B C, A B C, ...
                times["meshlab"].append(run_meshlab(v, f, target, outs["meshlab"]))
                times["meshopt"].append(run_meshopt(v, f, target, outs["meshopt"]))
                times["ours"].append(run_ours(path, target, outs["ours"], args.threads))
            row = {"mesh": name, "ratio": ratio, "target": target}
            for m, out in outs.items():
                r = measure(path, out, args.samples)
                row[m] = {
                    "triangles": r["triangles"],
                    "ms": statistics.median(times[m]),
                    "times": times[m],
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
        "manifold). phong ran on "
        + (f"{args.threads} thread(s)" if args.threads else f"all {os.cpu_count()} cores")
        + "; MeshLab and meshoptimizer on one.\n\n" + table + "\n"
    )


def format_table(rows):
    head = ["mesh", "ratio", "target"]
    for m in ("MeshLab", "meshopt", "ours"):
        head += [f"{m} tris", f"{m} ms", f"{m} mean", f"{m} haus"]
    head += ["ours closed", "mean ours/ML", "haus ours/ML", "time ours/mo"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in rows:
        cells = [r["mesh"], f"{r['ratio']:g}", str(r["target"])]
        for m in ("meshlab", "meshopt", "ours"):
            x = r[m]
            cells += [str(x["triangles"]), f"{x['ms']:.0f}", f"{x['mean']:.2e}", f"{x['hausdorff']:.2e}"]
        o, ml, mo = r["ours"], r["meshlab"], r["meshopt"]
        cells += [
            "yes" if o["closed"] else "NO",
            f"{o['mean'] / ml['mean']:.2f}",
            f"{o['hausdorff'] / ml['hausdorff']:.2f}",
            f"{o['ms'] / mo['ms']:.2f}",
        ]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


if __name__ == "__main__":
    main()
