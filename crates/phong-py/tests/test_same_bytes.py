"""phong.render gives what `phong render` writes: the same PNG bytes and pixels, for the
default scene, a scene file with meshes and materials, `--mesh`, overrides and per-term images."""

from __future__ import annotations

import shutil

import numpy as np
import pytest

import phong
from conftest import decode_png, run_cli


def cli_render(cli, tmp_path, *args):
    out = tmp_path / "cli.png"
    done = run_cli(cli, "render", *args, "-o", out)
    assert done.returncode == 0, done.stderr
    return out


def test_default_scene_same_bytes(cli, tmp_path):
    out = cli_render(cli, tmp_path, "--width", 160, "--height", 90)
    image = phong.render(phong.Scene.default(), width=160, height=90)
    assert image.png() == out.read_bytes()
    assert np.array_equal(decode_png(out.read_bytes()), image)
    assert phong.render_png(phong.Scene.default(), width=160, height=90) == out.read_bytes()


def test_scene_file_with_meshes_and_materials_same_bytes(cli, tmp_path, repo):
    # The README's materials scene: Spot's texture, a six-material cube, a textured sphere.
    scene_file = repo / "docs" / "scenes" / "materials.toml"
    out = cli_render(cli, tmp_path, scene_file, "--width", 144, "--height", 72, "--samples", 4)
    scene = phong.Scene.load(scene_file)
    assert phong.render_png(scene, width=144, height=72, samples=4) == out.read_bytes()
    assert np.array_equal(decode_png(out.read_bytes()), phong.render(scene, width=144, height=72, samples=4))


def test_edited_scene_same_bytes_as_its_toml(cli, tmp_path):
    scene = phong.Scene.default()
    scene.camera.fov_y = 55
    scene.lights[0].color = (0.2, 0.9, 0.4)
    scene.objects[0].material.shininess = 3
    scene.render.width, scene.render.height = 120, 80
    (tmp_path / "edited.toml").write_text(scene.to_toml())
    out = cli_render(cli, tmp_path, tmp_path / "edited.toml")
    assert phong.render(scene).png() == out.read_bytes()


def test_mesh_same_bytes_as_render_mesh(cli, tmp_path, assets):
    shutil.copy(assets / "teapot.obj", tmp_path / "teapot.obj")
    done = run_cli(cli, "render", "--mesh", "teapot.obj", "--width", 96, "--height", 64, "-o", "cli.png", cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    mesh = phong.Mesh.load(tmp_path / "teapot.obj")
    assert phong.render(mesh, width=96, height=64).png() == (tmp_path / "cli.png").read_bytes()
    from_arrays = phong.Mesh(mesh.vertices, mesh.faces, mesh.normals, mesh.uvs)
    assert phong.render_png(from_arrays, width=96, height=64) == (tmp_path / "cli.png").read_bytes()


@pytest.mark.parametrize("encoding", ["linear", "srgb"])
def test_per_term_images_same_pixels(cli, tmp_path, encoding):
    scene = phong.Scene.default()
    scene.render.width, scene.render.height, scene.render.encoding = 64, 40, encoding
    scene.render.shadows = "ray"
    (tmp_path / "s.toml").write_text(scene.to_toml())
    out = cli_render(cli, tmp_path, tmp_path / "s.toml", "--aov", "all")
    images = phong.render(scene, aovs=["all"])
    for term in ("ambient", "diffuse", "specular", "unlit", "normal"):
        written = (tmp_path / f"cli.{term}.png").read_bytes()
        assert images[term].png() == written, term
    depth16 = decode_png((tmp_path / "cli.depth.png").read_bytes())
    assert np.array_equal(np.round(np.clip(images["depth"], 0, 1) * 65535).astype(np.uint16), depth16)
    shadow8 = decode_png((tmp_path / "cli.shadow.png").read_bytes())
    assert np.array_equal(np.round(np.clip(images["shadow"], 0, 1) * 255).astype(np.uint8), shadow8)
    assert images["final"].png() == out.read_bytes()
