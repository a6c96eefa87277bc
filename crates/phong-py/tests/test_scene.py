"""phong.Scene: loading, dictionaries, editing through views and key paths, the library's
checks and messages."""

from __future__ import annotations

import pickle

import numpy as np
import pytest

import phong
from phong._keys import TABLES
from conftest import run_cli


def test_default_scene_toml_is_what_the_cli_prints(cli):
    printed = run_cli(cli, "scene", "--default")
    assert printed.returncode == 0, printed.stderr
    assert phong.Scene.default().to_toml() == printed.stdout


def test_to_dict_and_from_dict_round_trip():
    scene = phong.Scene.default()
    data = scene.to_dict()
    assert set(data) == {"render", "camera", "ambient", "lights", "objects"}
    again = phong.Scene.from_dict(data)
    assert again == scene
    assert again.to_dict() == data


def test_from_dict_fills_defaults():
    scene = phong.Scene.from_dict({"objects": [{"primitive": "sphere"}]})
    assert scene.render.width == 800 and scene.render.samples == 1
    assert scene.camera.position == (0.0, 1.0, 5.0)
    assert len(scene.lights) == 0 and len(scene.objects) == 1


def test_key_table_matches_the_library():
    # Every key the views know is accepted by the library ...
    full = {
        "render": {k: v for k, v in phong.Scene.default().to_dict()["render"].items()},
        "lights": [
            {"type": "spot", "position": [0, 3, 0], "direction": [0, -1, 0], "color": [1, 1, 1],
             "intensity": 1, "inner_angle": 10, "outer_angle": 20, "shadows": False,
             "attenuation": {"model": "quadratic", "constant": 1, "linear": 0.1, "quadratic": 0.01}},
            {"position": [0, 3, 0], "attenuation": {"model": "window", "radius": 5}},
        ],
        "objects": [
            {"primitive": "sphere", "resolution": 16, "translate": [0, 0, 0], "rotate": [0, 0, 0],
             "scale": 1.0, "simplify": 0.5, "normals": "smooth", "crease_angle": 30,
             "material": {"color": [1, 0, 0], "ka": 1, "kd": 1, "ks": 0.5, "shininess": 8,
                          "ambient_color": [1, 0, 0], "specular_color": [1, 1, 1], "texture": "none"}},
        ],
    }
    written = phong.Scene.from_dict(full).to_dict()
    # ... and every key the library writes is one the views know.
    assert set(written["render"]) == set(TABLES["render"][0])
    assert set(written["camera"]) == set(TABLES["camera"][0])
    assert set(written["ambient"]) == set(TABLES["ambient"][0])
    assert set(written["lights"][0]) == set(TABLES["light"][0])
    attenuation_keys = set(written["lights"][0]["attenuation"]) | set(written["lights"][1]["attenuation"])
    assert attenuation_keys == set(TABLES["attenuation"][0])
    # (an object has a mesh or a primitive, not both)
    assert set(written["objects"][0]) | {"mesh"} == set(TABLES["object"][0])
    assert set(written["objects"][0]["material"]) == set(TABLES["material"][0])


def test_views_edit_the_scene():
    scene = phong.Scene.default()
    scene.camera.fov_y = 30
    scene.camera.position = np.array([1.0, 2.0, 3.0])
    scene.lights[0].color = (1, 0, 0)
    scene.lights[0].attenuation.radius = 9
    scene.objects[1].material.shininess = 77
    scene.render.width = 64
    assert scene.camera.fov_y == 30
    assert scene.camera.position == (1.0, 2.0, 3.0)
    assert scene.get("lights[0].color") == (1.0, 0.0, 0.0)
    assert scene.get("lights[0].attenuation.radius") == 9
    assert scene.to_dict()["objects"][1]["material"]["shininess"] == 77
    assert scene.render.width == 64


def test_lists_of_lights_and_objects_are_editable():
    scene = phong.Scene.default()
    lights = len(scene.lights)
    light = scene.add_light(type="directional", direction=(0, -1, 0), intensity=0.5)
    assert len(scene.lights) == lights + 1 and light.type == "directional"
    del scene.lights[0]
    assert len(scene.lights) == lights and scene.lights[-1].type == "directional"
    cube = scene.add_object(primitive="cube", translate=(0, 2, 0), material={"ks": 0.1})
    assert cube.primitive == "cube" and cube.material.ks == 0.1
    scene.objects = [{"primitive": "torus"}]
    assert [o.primitive for o in scene.objects] == ["torus"]
    scene.lights.clear()
    assert len(scene.lights) == 0


def test_unset_key_reads_none_and_unknown_key_is_attribute_error():
    scene = phong.Scene.from_dict({"lights": [{"type": "directional"}]})
    assert scene.lights[0].position is None
    with pytest.raises(AttributeError, match="lights\\[0\\] has no key 'colour'"):
        scene.lights[0].colour  # noqa: B018
    with pytest.raises(AttributeError, match="has no key"):
        scene.camera.fov = 3


def test_a_rejected_edit_raises_the_library_message_and_changes_nothing():
    scene = phong.Scene.default()
    before = scene.to_dict()
    with pytest.raises(ValueError, match=r"^camera\.fov_y must be in \(0, 180\), got 200$"):
        scene.camera.fov_y = 200
    with pytest.raises(ValueError, match=r"lights\[1\]\.intensity must be >= 0, got -1"):
        scene.lights[1].intensity = -1
    with pytest.raises(ValueError, match="unknown field `colr`"):
        scene.set("objects[0].material.colr", 1)
    assert scene.to_dict() == before


def test_values_read_from_views_cannot_be_changed_in_place():
    scene = phong.Scene.default()
    position = scene.camera.position
    assert isinstance(position, tuple)
    with pytest.raises(TypeError):
        position[0] = 1  # type: ignore[index]


def test_with_overrides_makes_a_checked_copy():
    scene = phong.Scene.default()
    other = scene.with_overrides({"camera.position": (0, 2, 9), "objects[0].material.ks": 0.25})
    assert other.camera.position == (0.0, 2.0, 9.0)
    assert other.objects[0].material.ks == 0.25
    assert scene.camera.position != other.camera.position
    with pytest.raises(ValueError, match="ks must be in"):
        scene.with_overrides({"objects[0].material.ks": 5})


def test_load_errors_carry_the_cli_message(tmp_path, cli):
    bad = tmp_path / "bad.toml"
    bad.write_text('[[lights]]\nattenuation = { model = "window", radius = -2 }\n')
    cli_message = run_cli(cli, "render", bad, "-o", tmp_path / "x.png").stderr.strip()
    with pytest.raises(ValueError) as raised:
        phong.Scene.load(bad)
    assert cli_message == f"error: {raised.value}"
    assert ":2:" in str(raised.value) and "radius must be > 0, got -2" in str(raised.value)
    with pytest.raises(FileNotFoundError, match="cannot read the scene"):
        phong.Scene.load(tmp_path / "missing.toml")


def test_missing_mesh_is_file_not_found_at_render(tmp_path, cli):
    scene_file = tmp_path / "scene.toml"
    scene_file.write_text('[[objects]]\nmesh = "nowhere.obj"\n')
    scene = phong.Scene.load(scene_file)
    with pytest.raises(FileNotFoundError) as raised:
        phong.render(scene, width=8, height=8)
    cli_said = run_cli(cli, "render", scene_file, "-o", tmp_path / "x.png").stderr.strip()
    assert cli_said.splitlines()[-1] == f"error: {raised.value}"
    assert "objects[0].mesh" in str(raised.value)


def test_key_paths():
    scene = phong.Scene.default()
    with pytest.raises(ValueError, match="not a key path"):
        scene.get("objects..x")
    with pytest.raises(KeyError, match="no objects\\[99\\]"):
        scene.set("objects[99].material.ks", 0.1)


def test_scene_pickles_with_its_in_memory_meshes(assets):
    scene = phong.Scene.default()
    scene.add_object(phong.Mesh.load(assets / "teapot.obj"), scale=0.3, translate=(0, 1.5, 0))
    copy = pickle.loads(pickle.dumps(scene))
    assert copy == scene
    assert np.array_equal(phong.render(copy, width=48, height=32), phong.render(scene, width=48, height=32))


def test_scene_shows_in_jupyter():
    png = phong.Scene.default()._repr_png_()
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
