#!/usr/bin/env python3
"""What shadows cost: each bench scene at its size (1080p) with shadows none, map and ray, with
all its lights and with its first light alone, timed by `phong bench --json`, the modes
alternating run after run; prints the medians and each mode's ratio to "none".

    python3 bench/shadows.py [--phong target/release/phong] [--scenes S.toml ...]
                             [--threads 1 2] [--runs 3] [--frames 5] [--map-size 2048]

Default scenes: bench/scenes/*.toml and the built-in default scene ("default").
"""
import argparse, glob, json, os, statistics, subprocess, sys, tempfile

MODES = ["none", "map", "ray"]


def scene_text(phong, scene):
    if scene == "default":
        return subprocess.run([phong, "scene", "--default"], check=True,
                              capture_output=True, text=True).stdout
    with open(scene) as f:
        return f.read()


def first_light_only(text):
    """The scene's text with every [[lights]] table but the first removed (each table runs to
    the next top-level table header that is not one of its own sub-tables)."""
    out, light, kept = [], 0, True
    for line in text.splitlines(keepends=True):
        head = line.strip()
        if head == "[[lights]]":
            light += 1
            kept = light == 1
        elif head.startswith("[") and not head.startswith("[lights."):
            kept = True
        if kept:
            out.append(line)
    return "".join(out)


def bench(phong, path, mode, threads, frames, map_size):
    cmd = [phong, "bench", path, "--shadows", mode, "--shadow-map-size", str(map_size),
           "--threads", str(threads), "--frames", str(frames), "--json"]
    return json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    p = argparse.ArgumentParser()
    p.add_argument("--phong", default=os.path.join(here, "..", "target", "release", "phong"))
    p.add_argument("--scenes", nargs="*")
    p.add_argument("--threads", nargs="*", type=int, default=[1])
    p.add_argument("--runs", type=int, default=3)
    p.add_argument("--frames", type=int, default=5)
    p.add_argument("--map-size", type=int, default=2048)
    args = p.parse_args()
    scenes = args.scenes or sorted(glob.glob(os.path.join(here, "scenes", "*.toml"))) + ["default"]
    print(f"load average at start: {os.getloadavg()[0]:.2f}; map size {args.map_size}")
    print("| scene | lights | threads | none ms | map ms | ray ms | map/none | ray/none | map stage ms |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|")
    with tempfile.TemporaryDirectory() as tmp:
        for scene in scenes:
            name = os.path.basename(scene)
            text = scene_text(args.phong, scene)
            variants = [("all", text), ("first", first_light_only(text))]
            for label, body in variants:
                path = os.path.join(tmp, f"{label}-{name}")
                if not path.endswith(".toml"):
                    path += ".toml"
                with open(path, "w") as f:
                    f.write(body)
                # Relative mesh paths resolve against the scene's own folder.
                if scene != "default":
                    path = os.path.join(os.path.dirname(os.path.abspath(scene)),
                                        f".shadows-bench-{label}-{name}")
                    with open(path, "w") as f:
                        f.write(body)
                try:
                    for t in args.threads:
                        times = {m: [] for m in MODES}
                        stage = []
                        lights = None
                        for _ in range(args.runs):
                            for m in MODES:
                                r = bench(args.phong, path, m, t, args.frames, args.map_size)
                                times[m].append(r["ms_median"])
                                lights = r["lights"]
                                if m == "map":
                                    stage.append(r["stages_ms_median"]["shadows"])
                        med = {m: statistics.median(v) for m, v in times.items()}
                        print(f"| {name} | {lights} | {t} | {med['none']:.1f} | {med['map']:.1f} | "
                              f"{med['ray']:.1f} | {med['map'] / med['none']:.2f} | "
                              f"{med['ray'] / med['none']:.2f} | {statistics.median(stage):.1f} |",
                              flush=True)
                finally:
                    if scene != "default":
                        os.remove(path)


if __name__ == "__main__":
    sys.exit(main())
