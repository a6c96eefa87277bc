#!/usr/bin/env python3
"""Speed of the Python package (issue 20), from Python.

1. Per call: the bunny simplified to 14,000 triangles at 512x512 on one thread, timed around
   `phong.render(scene, threads=1)` (the frame and the hand-over of the (512, 512, 3) array),
   `phong.render_png` (the PNG bytes instead), and the library's own stage times of the same
   frame (`phong.render_stats`); in two scenes: bench/scenes/bunny_framed.toml's camera, 4 point
   lights and material (1 sample, per-pixel Phong), and the rig of `phong render --mesh`
   (3 lights, 4 samples). Target: <= 4 ms a call.
2. Throughput: 200 turntable frames of the bunny (75,408 triangles) at 512x512 in the
   bunny_framed scene, by `phong.batch.render_many` to PNG files: local with 1 and 2 worker
   processes, Ray with 2 actors (a local cluster, ray.init(num_cpus=2)); 1 renderer thread
   each. Wall time of the whole call (pool or actor start-up included).

Runs alternate between the variants; each figure is the median. Prints a Markdown table and
adds it to bench/results/python-<date>.md.

Needs: the package built in release into the venv (`cd crates/phong-py && maturin develop
--release` with target/python-venv active: scripts/python_test.sh makes the venv), ray, and
the shared meshes ($PHONG_MESHES, or what `cargo run -q -p phong-testdata` prints).

Usage: target/python-venv/bin/python bench/python_speed.py [--calls 300] [--runs 3] [--frames 200]
"""

from __future__ import annotations

import argparse
import datetime
import os
import platform
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import phong
from phong import batch

ROOT = Path(__file__).resolve().parent.parent
FRAMED = ROOT / "bench" / "scenes" / "bunny_framed.toml"


def meshes_dir() -> Path:
    env = os.environ.get("PHONG_MESHES")
    if env:
        return Path(env)
    found = subprocess.run(
        ["cargo", "run", "-q", "-p", "phong-testdata"], cwd=ROOT, capture_output=True, text=True
    )
    if found.returncode != 0 or not found.stdout.strip():
        sys.exit("the shared meshes were not found: set PHONG_MESHES")
    return Path(found.stdout.strip())


def framed_scene(mesh: phong.Mesh | Path) -> phong.Scene:
    """bunny_framed.toml's render settings, camera, lights and material, drawing `mesh`."""
    data = phong.Scene.load(FRAMED).to_dict()
    material = data["objects"][0]["material"]
    data["objects"] = []
    data["render"].update(width=512, height=512)
    scene = phong.Scene.from_dict(data)
    scene.add_object(mesh if isinstance(mesh, phong.Mesh) else str(mesh), material=material)
    return scene


def per_call(scenes: dict[str, phong.Scene], calls: int, runs: int) -> list[tuple[str, str, float, float, float]]:
    """Rows (scene, what, median ms, p10, p90), the variants alternating in `runs` rounds."""
    variants = {
        "phong.render (array)": lambda s: phong.render(s, threads=1),
        "phong.render_png (PNG bytes)": lambda s: phong.render_png(s, threads=1),
    }
    samples: dict[tuple[str, str], list[float]] = {}
    for scene in scenes.values():  # warm: worlds built, renderers made, caches filled
        for run in variants.values():
            for _ in range(10):
                run(scene)
    for _ in range(runs):
        for scene_name, scene in scenes.items():
            for name, run in variants.items():
                times = samples.setdefault((scene_name, name), [])
                for _ in range(calls // runs):
                    start = time.perf_counter()
                    run(scene)
                    times.append((time.perf_counter() - start) * 1e3)
            stage = samples.setdefault((scene_name, "library's frame time (stages)"), [])
            for _ in range(calls // runs):
                stage.append(phong.render_stats(scene, threads=1)["ms"]["total"])
    rows = []
    for (scene_name, name), times in samples.items():
        deciles = statistics.quantiles(times, n=10)
        rows.append((scene_name, name, statistics.median(times), deciles[0], deciles[-1]))
    return rows


def throughput(scene: phong.Scene, frames: int, runs: int) -> list[tuple[str, float, list[float]]]:
    """Rows (engine, median frames/s, every run's frames/s)."""
    import ray

    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    jobs = batch.orbit(scene, frames)
    engines = {
        "local, 1 worker": dict(engine="local", workers=1),
        "local, 2 workers": dict(engine="local", workers=2),
        "ray, 2 actors": dict(engine="ray", workers=2),
    }
    rates: dict[str, list[float]] = {name: [] for name in engines}
    try:
        for _ in range(runs):
            for name, options in engines.items():
                out = Path(tempfile.mkdtemp(prefix="phong-bench-"))
                try:
                    result = batch.render_many(jobs, out, threads=1, progress=False, **options)
                    assert result.rendered == frames, result
                    rates[name].append(frames / result.seconds)
                finally:
                    shutil.rmtree(out)
    finally:
        ray.shutdown()
    return [(name, statistics.median(r), r) for name, r in rates.items()]


def commit() -> str:
    done = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, capture_output=True, text=True)
    return done.stdout.strip() or "unknown"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--calls", type=int, default=300, help="timed calls per variant")
    parser.add_argument("--runs", type=int, default=3, help="alternating rounds")
    parser.add_argument("--frames", type=int, default=200, help="turntable frames per batch (0: no batch runs)")
    args = parser.parse_args()
    if phong._phong.BUILD_PROFILE != "release":
        sys.exit("phong is a debug build: cd crates/phong-py && maturin develop --release")
    meshes = meshes_dir()
    bunny = phong.Mesh.load(meshes / "bunny.ply")
    start = time.perf_counter()
    small = phong.simplify(bunny, triangles=14_000)
    simplify_ms = (time.perf_counter() - start) * 1e3
    rig = phong.Scene.for_mesh(small)
    rig.render.width, rig.render.height = 512, 512
    scenes = {"bunny 14K, bunny_framed (1 sample)": framed_scene(small), "bunny 14K, --mesh rig (4 samples)": rig}
    calls = per_call(scenes, args.calls, args.runs)
    rates = throughput(framed_scene(meshes / "bunny.ply"), args.frames, args.runs) if args.frames else []

    load = os.getloadavg()
    now = datetime.datetime.now()
    lines = [
        "# Python: time per call and batch throughput",
        "",
        f"Produced by `target/python-venv/bin/python bench/python_speed.py --calls {args.calls} --runs {args.runs} --frames {args.frames}`; "
        f"this run: {now:%Y-%m-%d %H:%M}, {commit()}, {platform.machine()}, {os.cpu_count()} cores, "
        f"Python {platform.python_version()}, phong {phong.__version__} ({phong._phong.BUILD_PROFILE}); "
        f"load average at the end {load[0]:.2f} / {load[1]:.2f} / {load[2]:.2f} (1 / 5 / 15 min: the machine is shared).",
        "",
        f"The bunny simplified from {bunny.triangle_count:,} to {small.triangle_count:,} triangles "
        f"(phong.simplify, {simplify_ms:.0f} ms). 512x512, 1 thread; {args.calls} calls per variant, "
        f"in {args.runs} alternating rounds.",
        "",
        "| scene | what is timed | median ms | p10 ms | p90 ms |",
        "|---|---|---:|---:|---:|",
    ]
    lines += [f"| {s} | {w} | {m:.2f} | {lo:.2f} | {hi:.2f} |" for s, w, m, lo, hi in calls]
    lines += [] if not rates else [
        "",
        f"{args.frames} turntable frames of the bunny ({bunny.triangle_count:,} triangles) at 512x512, bunny_framed's "
        f"lights and material, to PNG files; 1 renderer thread per worker; wall time of each render_many call "
        f"(start-up of the pool or the actors included); median of {args.runs} alternating runs.",
        "",
        "| engine | frames/s (median) | ms/frame | every run, frames/s |",
        "|---|---:|---:|---|",
    ]
    lines += [f"| {n} | {r:.1f} | {1e3 / r:.1f} | {', '.join(f'{x:.1f}' for x in runs)} |" for n, r, runs in rates]
    text = "\n".join(lines) + "\n"
    print(text)
    # One file a day, each run added below the last (the machine is shared: the load beside
    # each run says how far its figures can be trusted).
    out = ROOT / "bench" / "results" / f"python-{now:%Y-%m-%d}.md"
    earlier = out.read_text() + "\n" if out.exists() else ""
    out.write_text(earlier + text)
    print(f"added the run to {out.relative_to(ROOT)}")


if __name__ == "__main__":
    main()
