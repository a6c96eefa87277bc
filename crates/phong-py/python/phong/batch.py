"""Many frames at once: ``render_many(jobs, out_dir, engine="local" | "ray")``.

A :class:`Job` is a scene (a :class:`phong.Scene` or a scene file) with key overrides (a
camera orbit, a parameter sweep: :func:`orbit`, :func:`sweep`) and the PNG file to write.
Both engines render a job exactly as ``phong render`` renders its scene (the same bytes,
whatever the engine, the number of workers or their threads), write each PNG atomically (a
temporary file in the same folder, then a rename), skip jobs whose PNG exists (so a killed
run resumes where it stopped), and show a progress bar.

- ``engine="local"`` (the default): a pool of ``workers`` processes on this machine.
- ``engine="ray"``: Ray Data: ``ray.data.from_items(jobs)`` → ``map_batches`` with an actor
  class (each actor reads each scene's meshes once and renders its jobs with ``threads``
  renderer threads, and asks Ray for ``num_cpus=threads``, so Ray and the renderer's thread
  pool do not oversubscribe the cores) → the PNGs. It uses the cluster ``ray.init`` was
  connected to (``ray.init(address="auto")`` or ``"ray://head:10001"`` before calling), or
  starts a local one. On a cluster of several machines, ``out_dir`` and the mesh and scene
  files must be at the same paths on every node (a shared file system).
"""

from __future__ import annotations

import json
import math
import os
import tempfile
import time
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, Optional, Union

import numpy as np

from ._progress import Progress
from ._render import render_png
from ._scene import PathLike, Scene, _plain

SceneSource = Union[Scene, str, "os.PathLike[str]"]


@dataclass(frozen=True)
class Job:
    """One frame: ``scene`` (a :class:`phong.Scene`, or a scene file's path) with
    ``overrides`` (key path → value, as :meth:`phong.Scene.with_overrides` takes) and the
    CLI's ``width`` / ``height`` / ``samples`` overrides, written as ``output`` (a ``.png``
    path, relative to ``out_dir``)."""

    scene: SceneSource
    output: str
    overrides: Mapping[str, Any] = field(default_factory=dict)
    width: Optional[int] = None
    height: Optional[int] = None
    samples: Optional[int] = None


@dataclass(frozen=True)
class BatchResult:
    """What :func:`render_many` did."""

    rendered: int
    skipped: int
    seconds: float
    outputs: list[str]


def orbit(
    scene: SceneSource,
    frames: int,
    output: str = "frame_{:04d}.png",
    degrees: float = 360.0,
) -> list[Job]:
    """A turntable: ``frames`` jobs whose camera turns ``degrees`` about the vertical axis
    through its target (frame ``i`` at ``i * degrees / frames``), named ``output.format(i)``.
    A scene file is read here for its camera; the jobs name the file."""
    if frames < 1:
        raise ValueError(f"frames must be at least 1, got {frames}")
    base = scene if isinstance(scene, Scene) else Scene.load(scene)
    position = np.array(base.camera.position, dtype=np.float64)
    target = np.array(base.camera.target, dtype=np.float64)
    offset = position - target
    jobs = []
    for i in range(frames):
        angle = math.radians(i * degrees / frames)
        c, s = math.cos(angle), math.sin(angle)
        x = c * offset[0] + s * offset[2]
        z = -s * offset[0] + c * offset[2]
        eye = [float(target[0] + x), float(position[1]), float(target[2] + z)]
        jobs.append(Job(scene, output.format(i), {"camera.position": eye}))
    return jobs


def sweep(
    scene: SceneSource,
    key: str,
    values: Iterable[Any],
    output: str = "{index:03d}.png",
) -> list[Job]:
    """One job per value of the key path ``key`` (``"objects[0].material.shininess"``),
    named ``output.format(index=i, value=v)``."""
    return [
        Job(scene, output.format(index=i, value=v), {key: v}) for i, v in enumerate(values)
    ]


# ---- what a worker does (the same code for both engines)


def _write_atomic(path: str, data: bytes) -> None:
    """Writes ``data`` to ``path`` through a temporary file in the same folder and a rename,
    so that a reader (or a resumed run) never sees half a PNG."""
    folder = os.path.dirname(path) or "."
    os.makedirs(folder, exist_ok=True)
    handle, temporary = tempfile.mkstemp(prefix=f".{os.path.basename(path)}.", suffix=".tmp", dir=folder)
    try:
        with os.fdopen(handle, "wb") as file:
            file.write(data)
            file.flush()
            os.fsync(file.fileno())
        os.replace(temporary, path)
    except BaseException:
        if os.path.exists(temporary):
            os.remove(temporary)
        raise


class FrameWriter:
    """Renders job records to PNG files. Keeps each base scene once, so that the scenes its
    jobs derive share its meshes (each mesh file is read once per worker). Ray Data calls it
    with batches (a dict of columns); the local pool calls :meth:`write`."""

    def __init__(self, scenes: Mapping[str, SceneSource], threads: int) -> None:
        self.sources = dict(scenes)
        self.loaded: dict[str, Scene] = {}
        self.threads = threads

    def _scene(self, key: str) -> Scene:
        if key not in self.loaded:
            source = self.sources[key]
            self.loaded[key] = source if isinstance(source, Scene) else Scene.load(source)
        return self.loaded[key]

    def write(self, record_text: str) -> bool:
        """Renders one job (JSON text of its record) unless its output exists; returns whether
        it rendered."""
        record = json.loads(record_text)
        if os.path.exists(record["output"]):
            return False
        scene = self._scene(record["scene"])
        if record["overrides"]:
            scene = scene.with_overrides(record["overrides"])
        png = render_png(
            scene, record["width"], record["height"], record["samples"], threads=self.threads
        )
        _write_atomic(record["output"], png)
        return True

    def __call__(self, batch: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
        rendered = [self.write(str(text)) for text in batch["job"]]
        return {"rendered": np.array(rendered, dtype=bool)}


_worker: Optional[FrameWriter] = None


def _start_worker(scenes: Mapping[str, SceneSource], threads: int) -> None:
    global _worker
    _worker = FrameWriter(scenes, threads)


def _write_in_worker(record_text: str) -> bool:
    assert _worker is not None, "the pool's initializer makes the worker"
    return _worker.write(record_text)


# ---- the driver


def _records(jobs: Sequence[Job], out_dir: str) -> tuple[dict[str, SceneSource], list[str]]:
    """The base scenes by key and each job's record (JSON text), outputs made absolute."""
    scenes: dict[str, SceneSource] = {}
    keys: dict[int, str] = {}
    records = []
    seen = set()
    for job in jobs:
        if not job.output.lower().endswith(".png"):
            raise ValueError(f"{job.output}: phong writes PNG images; give the output a .png name")
        output = os.path.abspath(os.path.join(out_dir, job.output))
        if output in seen:
            raise ValueError(f"{job.output}: two jobs write the same file")
        seen.add(output)
        if isinstance(job.scene, Scene):
            key = keys.setdefault(id(job.scene), f"scene {len(keys)}")
            scenes[key] = job.scene
        else:
            key = "file " + os.path.abspath(os.fspath(job.scene))
            scenes[key] = os.path.abspath(os.fspath(job.scene))
        record = {
            "scene": key,
            "output": output,
            "overrides": {k: _plain(v) for k, v in job.overrides.items()},
            "width": job.width,
            "height": job.height,
            "samples": job.samples,
        }
        records.append(json.dumps(record))
    return scenes, records


def render_many(
    jobs: Iterable[Job],
    out_dir: PathLike,
    engine: str = "local",
    workers: Optional[int] = None,
    threads: int = 1,
    progress: bool = True,
    batch_size: int = 4,
) -> BatchResult:
    """Renders every job to its PNG under ``out_dir`` (see the module docs). A job's scene is
    taken as it is when this is called.

    ``workers``: processes (local) or Ray actors (ray); default: the cores (of the cluster,
    for ray) divided by ``threads``, the renderer threads of each worker (each Ray actor asks
    for ``num_cpus=threads``). ``batch_size``: jobs per Ray Data batch. Jobs whose output
    exists are skipped. Returns the counts and the time taken.
    """
    if engine not in ("local", "ray"):
        raise ValueError(f"engine must be 'local' or 'ray', got {engine!r}")
    if threads < 1:
        raise ValueError(f"threads must be at least 1, got {threads}")
    if workers is not None and workers < 1:
        raise ValueError(f"workers must be at least 1, got {workers}")
    out_dir = os.path.abspath(os.fspath(out_dir))
    os.makedirs(out_dir, exist_ok=True)
    scenes, records = _records(list(jobs), out_dir)
    outputs = [json.loads(r)["output"] for r in records]
    todo = [r for r, out in zip(records, outputs) if not os.path.exists(out)]
    skipped = len(records) - len(todo)
    start = time.monotonic()
    bar = Progress(len(todo), skipped, progress)
    try:
        if todo:
            run = _run_local if engine == "local" else _run_ray
            skipped += run(todo, scenes, workers, threads, batch_size, bar)
    finally:
        bar.close()
    rendered = len(records) - skipped
    return BatchResult(rendered, skipped, time.monotonic() - start, outputs)


def _run_local(
    records: list[str],
    scenes: dict[str, SceneSource],
    workers: Optional[int],
    threads: int,
    batch_size: int,
    bar: Progress,
) -> int:
    """The process pool; returns the jobs a worker found done already."""
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor, as_completed

    count = workers or max(1, (os.cpu_count() or 1) // threads)
    count = min(count, len(records))
    # spawn, not fork: a forked child of a process whose renderer threads are running would
    # inherit a thread pool without its threads.
    context = multiprocessing.get_context("spawn")
    late_skips = 0
    with ProcessPoolExecutor(count, context, _start_worker, (scenes, threads)) as pool:
        futures = [pool.submit(_write_in_worker, r) for r in records]
        for future in as_completed(futures):
            late_skips += not future.result()
            bar.advance()
    return late_skips


def _run_ray(
    records: list[str],
    scenes: dict[str, SceneSource],
    workers: Optional[int],
    threads: int,
    batch_size: int,
    bar: Progress,
) -> int:
    """Ray Data: from_items → map_batches(FrameWriter actors) → streamed back for the
    progress bar; returns the jobs an actor found done already."""
    import ray

    if not ray.is_initialized():
        ray.init()
    context = ray.data.DataContext.get_current()
    context.enable_progress_bars = False  # ours counts frames
    cpus = int(ray.cluster_resources().get("CPU", 1))
    count = workers or max(1, cpus // threads)
    count = min(count, len(records))
    dataset = ray.data.from_items([{"job": r} for r in records])
    written = dataset.map_batches(
        FrameWriter,
        fn_constructor_kwargs={"scenes": scenes, "threads": threads},
        batch_size=batch_size,
        batch_format="numpy",
        compute=ray.data.ActorPoolStrategy(size=count),
        num_cpus=threads,
    )
    late_skips = 0
    for batch in written.iter_batches(batch_size=None, batch_format="numpy"):
        done = batch["rendered"]
        late_skips += int((~done).sum())
        bar.advance(len(done))
    return late_skips
