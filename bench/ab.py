#!/usr/bin/env python3
"""A/B timing of two `phong` builds: runs `phong bench --json` of each on the same scenes,
alternating A B A B ..., and prints the median of each build's run medians and their ratio.

    python3 bench/ab.py OLD/phong target/release/phong [--scenes S.toml ...] [--threads 1 2]
                        [--runs 5] [--frames 20] [-- extra phong bench flags]

Default scenes: bench/scenes/*.toml and the built-in default scene ("default").
"""
import argparse, glob, json, os, statistics, subprocess, sys

def bench(binary, scene, threads, frames, extra):
    cmd = [binary, "bench"] + ([] if scene == "default" else [scene])
    cmd += ["--frames", str(frames), "--threads", str(threads), "--json"] + extra
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    return json.loads(out)

def main():
    here = os.path.dirname(os.path.abspath(__file__))
    p = argparse.ArgumentParser()
    p.add_argument("a"); p.add_argument("b")
    p.add_argument("--scenes", nargs="*")
    p.add_argument("--threads", nargs="*", type=int, default=[1, 2])
    p.add_argument("--runs", type=int, default=5)
    p.add_argument("--frames", type=int, default=20)
    args, extra = p.parse_known_args()
    extra = [e for e in extra if e != "--"]
    scenes = args.scenes or sorted(glob.glob(os.path.join(here, "scenes", "*.toml"))) + ["default"]
    print(f"| scene | threads | A ms | B ms | B/A |")
    print(f"|---|---:|---:|---:|---:|")
    for scene in scenes:
        for t in args.threads:
            a, b = [], []
            for _ in range(args.runs):
                a.append(bench(args.a, scene, t, args.frames, extra)["ms_median"])
                b.append(bench(args.b, scene, t, args.frames, extra)["ms_median"])
            ma, mb = statistics.median(a), statistics.median(b)
            name = os.path.basename(scene)
            print(f"| {name} | {t} | {ma:.2f} | {mb:.2f} | {mb / ma:.3f} |", flush=True)

if __name__ == "__main__":
    sys.exit(main())
