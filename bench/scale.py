#!/usr/bin/env python3
"""How phong's frame time scales with triangles, pixels and threads; peak memory.

Sweeps (each point: `phong bench --json`, the median of --frames frames, 1 and 2 threads):
  triangles: bunny_lowres (3.7K) -> bunny (75K) -> bunny_1m (1.2M), at 1920x1080, with the
             camera, lights and material of bench/scenes/bunny_framed.toml (bunny_lowres is
             scaled and moved onto the others' frame);
  pixels:    bench/scenes/bunny_framed.toml at 640x480 -> 3840x2160.
Then the peak resident memory of `phong bench` on bunny_1m at 1920x1080 (GNU time's %M).

Writes a Markdown table (stdout and bench/results/scale.md) and a plot (docs/images/scale.png).
Needs: a release build (cargo build --release -p phong-cli), the shared meshes
(../shared/meshes beside the repo, or $PHONG_MESHES), pip matplotlib.

Usage: python3 bench/scale.py [--frames 9] [--runs 3]
"""

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SCENE = ROOT / "bench/scenes/bunny_framed.toml"


def meshes_dir():
    env = os.environ.get("PHONG_MESHES")
    if env:
        return Path(env)
    for parent in ROOT.parents:
        candidate = parent / "shared/meshes"
        if candidate.is_dir():
            return candidate
    sys.exit("skipped: no shared meshes (set PHONG_MESHES or put shared/meshes beside the repo)")


def scene_with_mesh(mesh, transform=""):
    text = SCENE.read_text()
    old = 'mesh = "../../../shared/meshes/bunny.ply"'
    assert old in text, "bench/scenes/bunny_framed.toml no longer names its mesh as expected"
    return text.replace(old, f'mesh = "{mesh}"{transform}')


def bench(phong, scene, threads, frames, size=None):
    cmd = [phong, "bench", str(scene), "--threads", str(threads), "--frames", str(frames), "--json"]
    if size:
        cmd += ["--width", str(size[0]), "--height", str(size[1])]
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    return json.loads(out)


def peak_rss_mb(phong, scene):
    with tempfile.NamedTemporaryFile("r") as f:
        subprocess.run(
            ["/usr/bin/time", "-f", "%M", "-o", f.name, phong, "bench", str(scene),
             "--threads", "2", "--frames", "3"],
            check=True, capture_output=True)
        return int(f.read().strip().splitlines()[-1]) / 1024


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--frames", type=int, default=9)
    ap.add_argument("--runs", type=int, default=3, help="repeats per point (median of medians)")
    ap.add_argument("--phong", default=str(ROOT / "target/release/phong"))
    args = ap.parse_args()
    meshes = meshes_dir()
    tmp = Path(tempfile.mkdtemp(prefix="phong-scale-"))
    tri_scenes = []
    # bunny_lowres is the same scan at 10x, standing on y = 0: scale and centre it.
    lowres = (meshes / "bunny_lowres.ply").resolve()
    for name, mesh, transform in [
        ("bunny_lowres", lowres, "\nscale = 0.1\ntranslate = [0.0005, -0.4826, -0.0040]"),
        ("bunny", (meshes / "bunny.ply").resolve(), ""),
        ("bunny_1m", (meshes / "bunny_1m.ply").resolve(), ""),
    ]:
        path = tmp / f"{name}.toml"
        path.write_text(scene_with_mesh(mesh, transform))
        tri_scenes.append((name, path))
    pix_scene = tmp / "bunny.toml"
    sizes = [(640, 480), (1280, 720), (1920, 1080), (2560, 1440), (3840, 2160)]

    def point(scene, size=None):
        ms = {1: [], 2: []}
        info = None
        for _ in range(args.runs):
            for t in (1, 2):  # alternating, so slow phases of the machine hit both
                r = bench(args.phong, scene, t, args.frames, size)
                ms[t].append(r["ms_median"])
                info = r
        return {t: statistics.median(v) for t, v in ms.items()}, info

    rows = []
    tri_points = []
    for name, path in tri_scenes:
        ms, info = point(path)
        tri_points.append((info["triangles"], ms))
        rows.append((f"triangles: {name}", f"{info['triangles']:,}", "1920x1080", ms))
    pix_points = []
    for w, h in sizes:
        ms, info = point(pix_scene, (w, h))
        pix_points.append((w * h, ms))
        rows.append(("pixels: bunny", f"{info['triangles']:,}", f"{w}x{h}", ms))
    rss = peak_rss_mb(args.phong, tri_scenes[2][1])

    lines = [
        "| sweep | triangles | image | 1 thread ms | 2 threads ms | speed-up 1 -> 2 |",
        "|---|---:|---|---:|---:|---:|",
    ]
    for label, tris, image, ms in rows:
        lines.append(f"| {label} | {tris} | {image} | {ms[1]:.2f} | {ms[2]:.2f} | {ms[1] / ms[2]:.2f}x |")
    lines.append("")
    lines.append(f"Peak resident memory, `phong bench` of bunny_1m at 1920x1080 (2 threads): {rss:.0f} MB.")
    lines.append(f"Each time: median of {args.runs} runs of `phong bench --json` (median of {args.frames} frames), "
                 "1 and 2 threads alternating; bench/scenes/bunny_framed.toml's camera, 4 point lights, per-pixel Phong.")
    table = "\n".join(lines)
    print(table)
    out = ROOT / "bench/results/scale.md"
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text("# Scale: frame time against triangles, pixels and threads\n\n"
                   "Produced by `python3 bench/scale.py`.\n\n" + table + "\n")

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 2, figsize=(10, 4), dpi=100)
    for ax, pts, xlabel in [(axes[0], tri_points, "triangles"), (axes[1], pix_points, "pixels")]:
        xs = [p[0] for p in pts]
        for t, style in [(1, "o-"), (2, "s--")]:
            ax.plot(xs, [p[1][t] for p in pts], style, label=f"{t} thread{'s' if t > 1 else ''}")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel(xlabel)
        ax.set_ylabel("ms per frame")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend()
    axes[0].set_title("bunny_lowres -> bunny -> bunny_1m at 1920x1080")
    axes[1].set_title("bunny at 640x480 -> 3840x2160")
    from matplotlib.ticker import NullFormatter, NullLocator, ScalarFormatter
    axes[0].set_xticks([p[0] for p in tri_points], [f"{p[0]:,}" for p in tri_points])
    axes[1].set_xticks([p[0] for p in pix_points], [f"{w}x{h}" for w, h in sizes], rotation=20)
    for ax in axes:
        ax.xaxis.set_minor_locator(NullLocator())
        ax.xaxis.set_minor_formatter(NullFormatter())
        ax.yaxis.set_major_formatter(ScalarFormatter())
        ax.yaxis.set_minor_formatter(NullFormatter())
    fig.tight_layout()
    png = ROOT / "docs/images/scale.png"
    fig.savefig(png)
    print(f"\nwrote {out.relative_to(ROOT)} and {png.relative_to(ROOT)}", file=sys.stderr)


if __name__ == "__main__":
    main()
