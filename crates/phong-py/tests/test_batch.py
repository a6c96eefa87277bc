"""phong.batch.render_many: the local process pool and Ray Data on a real local Ray cluster
give the same bytes as each other and as `phong render`, resume, write atomically and show
progress."""

from __future__ import annotations

import os
from pathlib import Path

import pytest
import ray

import phong
from phong import batch
from conftest import run_cli


@pytest.fixture(scope="module")
def ray_cluster():
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    yield
    ray.shutdown()


@pytest.fixture(scope="module")
def jobs(repo) -> list[batch.Job]:
    scene = phong.Scene.default()
    scene.render.width, scene.render.height = 96, 64
    turntable = batch.orbit(scene, 6, output="orbit/{:02d}.png")
    shininess = batch.sweep(scene, "objects[1].material.shininess", [1, 8, 64], output="shine_{value}.png")
    from_file = batch.Job(
        repo / "docs" / "scenes" / "materials.toml", "materials.png", {"camera.fov_y": 50}, width=90, height=45
    )
    return turntable + shininess + [from_file]


def contents(folder: Path) -> dict[str, bytes]:
    return {
        str(path.relative_to(folder)): path.read_bytes() for path in sorted(folder.rglob("*")) if path.is_file()
    }


def test_engines_and_worker_counts_give_the_same_bytes(tmp_path, jobs, ray_cluster, cli):
    runs = {
        "local-1": dict(engine="local", workers=1),
        "local-2": dict(engine="local", workers=2),
        "ray-2": dict(engine="ray", workers=2),
        "ray-1x2threads": dict(engine="ray", workers=1, threads=2),
    }
    written = {}
    for name, options in runs.items():
        result = batch.render_many(jobs, tmp_path / name, progress=False, **options)
        assert (result.rendered, result.skipped) == (len(jobs), 0), name
        written[name] = contents(tmp_path / name)
    assert len(written["local-1"]) == len(jobs)
    for name in runs:
        assert written[name] == written["local-1"], name
    # And each is what `phong render` writes for the job's scene.
    for job in (jobs[4], jobs[7]):
        toml = tmp_path / "job.toml"
        toml.write_text(job.scene.with_overrides(job.overrides).to_toml())
        done = run_cli(cli, "render", toml, "-o", tmp_path / "cli.png")
        assert done.returncode == 0, done.stderr
        assert (tmp_path / "cli.png").read_bytes() == written["ray-2"][job.output]


@pytest.mark.parametrize("engine", ["local", "ray"])
def test_a_killed_run_resumes(tmp_path, jobs, engine, ray_cluster):
    out = tmp_path / "out"
    first = batch.render_many(jobs[:6], out, engine=engine, workers=2, progress=False)
    assert first.rendered == 6
    (out / "orbit" / "01.png").unlink()
    (out / "orbit" / "04.png").unlink()
    (out / "orbit" / "02.png").write_bytes(b"left by the first run")
    again = batch.render_many(jobs[:6], out, engine=engine, workers=2, progress=False)
    assert (again.rendered, again.skipped) == (2, 4)
    assert (out / "orbit" / "02.png").read_bytes() == b"left by the first run"
    assert (out / "orbit" / "01.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    # Nothing but the PNGs: the temporary files were renamed.
    assert sorted(os.listdir(out / "orbit")) == [f"{i:02d}.png" for i in range(6)]


def test_progress_bar_counts_frames(tmp_path, jobs, capsys):
    batch.render_many(jobs[:3], tmp_path, workers=1)
    said = capsys.readouterr().err
    assert "render_many: 3/3" in said and "frames/s" in said
    batch.render_many(jobs[:3], tmp_path, workers=1)
    assert "3 skipped" in capsys.readouterr().err


def test_orbit_turns_the_camera_about_the_target():
    scene = phong.Scene.default()
    jobs = batch.orbit(scene, 4)
    target = scene.camera.target
    distances = set()
    for job in jobs:
        eye = job.overrides["camera.position"]
        assert eye[1] == scene.camera.position[1]
        distances.add(round((eye[0] - target[0]) ** 2 + (eye[2] - target[2]) ** 2, 9))
    assert len(distances) == 1 and jobs[0].overrides["camera.position"] == list(scene.camera.position)
    assert [j.output for j in jobs] == [f"frame_{i:04d}.png" for i in range(4)]


def test_bad_jobs_and_arguments(tmp_path):
    scene = phong.Scene.default()
    with pytest.raises(ValueError, match="give the output a .png name"):
        batch.render_many([batch.Job(scene, "frame.jpg")], tmp_path)
    with pytest.raises(ValueError, match="two jobs write the same file"):
        batch.render_many([batch.Job(scene, "a.png"), batch.Job(scene, "a.png")], tmp_path)
    with pytest.raises(ValueError, match="engine must be 'local' or 'ray'"):
        batch.render_many([], tmp_path, engine="dask")
    with pytest.raises(ValueError, match="camera.fov_y must be in"):
        batch.render_many([batch.Job(scene, "bad.png", {"camera.fov_y": 500})], tmp_path, workers=1, progress=False)
