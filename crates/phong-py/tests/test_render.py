"""phong.render: arrays, per-term images, overrides and their messages, thread counts, the GIL
released while drawing, Image."""

from __future__ import annotations

import pickle
import threading
import time

import numpy as np
import pytest

import phong
from conftest import run_cli


@pytest.fixture
def small_scene() -> phong.Scene:
    scene = phong.Scene.default()
    scene.render.width, scene.render.height = 96, 64
    return scene


def test_final_image_is_an_h_w_3_uint8_image(small_scene):
    image = phong.render(small_scene)
    assert isinstance(image, phong.Image) and isinstance(image, np.ndarray)
    assert image.shape == (64, 96, 3) and image.dtype == np.uint8
    assert image.std() > 0  # something is drawn


def test_overrides_change_the_size_and_samples(small_scene):
    assert phong.render(small_scene, width=40, height=30).shape == (30, 40, 3)
    one = phong.render(small_scene, samples=1)
    four = phong.render(small_scene, samples=4)
    assert not np.array_equal(one, four)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"width": 0}, r"^width must be in \[1, 16384\], got 0$"),
        ({"height": -100}, r"^height must be in \[1, 16384\], got -100$"),
        ({"samples": 3}, r"^samples must be 1, 4, 8 or 16, got 3$"),
        ({"threads": 0}, r"^threads must be at least 1$"),
        ({"aovs": ["difuse"]}, r"^unknown image 'difuse'"),
    ],
)
def test_bad_arguments_are_value_errors(small_scene, kwargs, message):
    with pytest.raises(ValueError, match=message):
        phong.render(small_scene, **kwargs)


def test_per_term_images(small_scene):
    images = phong.render(small_scene, aovs=("diffuse", "depth", "shadow", "normal"))
    assert set(images) == {"final", "diffuse", "depth", "shadow", "normal"}
    assert images["diffuse"].shape == (64, 96, 3) and images["diffuse"].dtype == np.uint8
    depth = images["depth"]
    assert depth.shape == (64, 96) and depth.dtype == np.float32
    assert 0.0 < depth.min() < depth.max() <= 1.0  # window depth, nearer objects lower
    assert images["shadow"].dtype == np.float32 and images["shadow"].shape == (64, 96)
    assert np.array_equal(images["final"], phong.render(small_scene))
    every = phong.render(small_scene, aovs=["all"])
    assert set(every) == {"final", *phong.AOV_NAMES}


def test_ambient_only_is_ka_ca_ia_everywhere_on_a_plane():
    scene = phong.Scene.from_dict(
        {
            "render": {"width": 32, "height": 32},
            "camera": {"position": [0, 3, 0.001], "target": [0, 0, 0]},
            "ambient": {"color": [1, 1, 1], "intensity": 0.5},
            "objects": [{"primitive": "plane", "scale": 10, "material": {"color": [0.8, 0.4, 0.0], "ka": 1}}],
        }
    )
    with pytest.warns(UserWarning, match="no lights"):
        image = phong.render(scene)
    assert np.all(image == np.array([round(255 * 0.4), round(255 * 0.2), 0], np.uint8))


@pytest.mark.parametrize("threads", [1, 2, 3])
def test_same_image_for_any_thread_count(small_scene, threads):
    assert np.array_equal(phong.render(small_scene, threads=threads), phong.render(small_scene, threads=1))


def test_a_mesh_renders_framed(assets):
    image = phong.render(phong.Mesh.load(assets / "teapot.obj"), width=64, height=48)
    assert image.shape == (48, 64, 3) and image.std() > 0


def test_gil_is_released_while_drawing():
    scene = phong.Scene.default()
    ticks = 0
    done = threading.Event()

    def count() -> None:
        nonlocal ticks
        while not done.is_set():
            ticks += 1
            time.sleep(0.001)

    counter = threading.Thread(target=count)
    counter.start()
    start = time.perf_counter()
    phong.render(scene, width=1600, height=1200, samples=4, threads=1)
    took = time.perf_counter() - start
    done.set()
    counter.join()
    # Holding the GIL for the whole frame would leave the counter at a tick or two.
    assert took > 0.05, "the frame must be long enough to tell"
    assert ticks > 0.3 * took / 0.0011, (ticks, took)


def test_image_png_and_repr_png(small_scene):
    image = phong.render(small_scene)
    png = image._repr_png_()
    assert png is not None and png[:8] == b"\x89PNG\r\n\x1a\n" and png == image.png()
    assert image[:, :, 0]._repr_png_() is None  # not an (H, W, 3) image any more
    assert np.asarray(image).__class__ is np.ndarray


def test_srgb_scene_images_are_marked_srgb(small_scene):
    small_scene.render.encoding = "srgb"
    image = phong.render(small_scene)
    assert image.srgb and b"sRGB" in image.png()
    assert not phong.render(phong.Scene.default(), width=8, height=8).srgb


def test_a_changed_view_draws_what_a_fresh_scene_draws(assets):
    # Scenes made from one another share their last world, reused with another camera, image
    # size or sample count; a fresh family (through pickle) builds its world from scratch.
    scene = phong.Scene.default()
    scene.render.width, scene.render.height = 64, 48
    scene.add_object(phong.Mesh.load(assets / "teapot.obj"), scale=0.4, translate=(0, 1.5, 0))
    phong.render(scene)
    changes = [
        {"camera.position": (3.0, 2.0, 5.0)},
        {"camera.fov_y": 25, "render.samples": 4},
        {"render.width": 50, "render.height": 70},
        {"lights[0].intensity": 0.3},
        {"objects[4].translate": (0.5, 1.0, 0.0)},
    ]
    for change in changes:
        changed = scene.with_overrides(change)
        fresh = pickle.loads(pickle.dumps(changed))
        assert np.array_equal(phong.render(changed), phong.render(fresh)), change
        assert not np.array_equal(phong.render(changed), phong.render(scene)), change
    moved = scene.with_overrides({"camera.position": (3.0, 2.0, 5.0)})
    assert np.array_equal(phong.render(moved, width=40, samples=8), phong.render(pickle.loads(pickle.dumps(moved)), width=40, samples=8))


def test_render_stats_counts_what_the_cli_counts(small_scene, cli, tmp_path):
    stats = phong.render_stats(small_scene, threads=1)
    (tmp_path / "s.toml").write_text(small_scene.to_toml())
    printed = run_cli(cli, "render", tmp_path / "s.toml", "--stats", "-o", tmp_path / "s.png").stdout
    said = {k.strip(): v.split()[0] for k, v in (line.split(":", 1) for line in printed.splitlines()[1:8])}
    assert int(said["triangles in"]) == stats["triangles_in"]
    assert int(said["triangles after clip"]) == stats["triangles_after_clip"]
    assert int(said["fragments shaded"]) == stats["fragments_shaded"]
    assert int(said["samples covered"]) == stats["samples_covered"]
    assert stats["ms"]["total"] >= stats["ms"]["raster"] > 0
