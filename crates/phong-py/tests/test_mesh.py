"""phong.Mesh: from files and arrays, the checks on arrays, trimesh, simplify, pickling."""

from __future__ import annotations

import pickle

import numpy as np
import pytest
import trimesh

import phong
from conftest import run_cli

QUAD_VERTICES = np.array([[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]], dtype=np.float32)
QUAD_FACES = np.array([[0, 1, 2], [0, 2, 3]], dtype=np.int32)


def test_mesh_from_arrays_keeps_them():
    normals = np.tile(np.array([0, 0, 1], np.float32), (4, 1))
    uvs = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], np.float32)
    mesh = phong.Mesh(QUAD_VERTICES, QUAD_FACES, normals=normals, uvs=uvs)
    assert mesh.vertex_count == 4 and mesh.triangle_count == 2
    assert mesh.vertices.dtype == np.float32 and np.array_equal(mesh.vertices, QUAD_VERTICES)
    assert mesh.faces.dtype == np.int32 and np.array_equal(mesh.faces, QUAD_FACES)
    assert np.array_equal(mesh.normals, normals) and np.array_equal(mesh.uvs, uvs)
    bare = phong.Mesh(QUAD_VERTICES, QUAD_FACES)
    assert bare.normals is None and bare.uvs is None and bare.source is None


def test_other_float_and_integer_dtypes_are_converted():
    mesh = phong.Mesh(QUAD_VERTICES.astype(np.float64), QUAD_FACES.astype(np.uint64))
    assert np.array_equal(mesh.vertices, QUAD_VERTICES) and np.array_equal(mesh.faces, QUAD_FACES)


@pytest.mark.parametrize(
    ("vertices", "faces", "kwargs", "message"),
    [
        (np.zeros((4, 2), np.float32), QUAD_FACES, {}, r"vertices must have shape \(N, 3\), got \(4, 2\)"),
        (np.zeros(12, np.float32), QUAD_FACES, {}, r"vertices must have shape \(N, 3\), got \(12,\)"),
        (QUAD_VERTICES, QUAD_FACES[:, :2], {}, r"faces must have shape \(N, 3\), got \(2, 2\)"),
        (QUAD_VERTICES.astype(np.int32), QUAD_FACES, {}, "vertices must be a floating-point array.*got dtype int32"),
        (QUAD_VERTICES, QUAD_FACES.astype(np.float32), {}, "faces must be an integer array.*got dtype float32"),
        (np.where(np.arange(12).reshape(4, 3) == 7, np.nan, QUAD_VERTICES), QUAD_FACES, {}, r"vertices\[2\] must be finite, got NaN"),
        (QUAD_VERTICES, np.array([[0, 1, 4]]), {}, r"faces\[0\] has index 4, outside \[0, 4\)"),
        (QUAD_VERTICES, np.array([[0, -1, 2]]), {}, r"faces\[0\] has index -1"),
        (QUAD_VERTICES, QUAD_FACES, {"normals": np.zeros((3, 3), np.float32)}, r"normals must have one row per vertex \(4\), got 3"),
        (QUAD_VERTICES, QUAD_FACES, {"uvs": np.zeros((4, 3), np.float32)}, r"uvs must have shape \(N, 2\)"),
        (QUAD_VERTICES, QUAD_FACES, {"normals": np.full((4, 3), np.inf, np.float32)}, r"normals\[0\] must be finite, got inf"),
    ],
)
def test_bad_arrays_are_value_errors_naming_the_argument(vertices, faces, kwargs, message):
    with pytest.raises(ValueError, match=message):
        phong.Mesh(vertices, faces, **kwargs)


def test_load_reads_files_with_their_materials(assets):
    teapot = phong.Mesh.load(assets / "teapot.obj")
    assert (teapot.vertex_count, teapot.triangle_count) == (792, 992)
    assert str(teapot.source).endswith("teapot.obj")
    cube = phong.Mesh.load(assets / "six_materials.obj")
    assert [m["name"] for m in cube.materials][:2] == ["red_matte", "green_glossy"] and len(cube.materials) == 6


def test_info_is_what_phong_info_says(assets, cli):
    info = phong.Mesh.load(assets / "bunny_lowres.ply").info()
    printed = run_cli(cli, "info", assets / "bunny_lowres.ply").stdout
    said = dict(line.split(":", 1) for line in printed.splitlines())
    assert int(said["vertices"]) == info["vertices"] == 1839
    assert int(said["triangles"]) == info["triangles"] == 3674
    assert int(said["degenerate"]) == info["degenerate_triangles"]
    assert said["closed"].split()[0] == ("yes" if info["closed"] else "no")
    assert said["manifold"].split()[0] == ("yes" if info["manifold"] else "no")


def test_load_errors_are_the_cli_messages(tmp_path, cli):
    broken = tmp_path / "broken.obj"
    broken.write_text("v 0 0 0\nv 1 0 0\nf 1 2 9\n")
    with pytest.raises(ValueError) as raised:
        phong.Mesh.load(broken)
    assert run_cli(cli, "info", broken).stderr.strip() == f"error: {raised.value}"
    with pytest.raises(FileNotFoundError, match="missing.ply"):
        phong.Mesh.load(tmp_path / "missing.ply")


def test_from_trimesh_takes_vertices_faces_and_uvs():
    box = trimesh.creation.box()
    mesh = phong.Mesh.from_trimesh(box)
    assert np.array_equal(mesh.vertices, box.vertices.astype(np.float32))
    assert np.array_equal(mesh.faces, box.faces.astype(np.int32))
    with pytest.raises(TypeError, match="takes a trimesh.Trimesh"):
        phong.Mesh.from_trimesh(trimesh.Scene())


def test_simplify_reaches_the_target_and_checks_arguments(assets):
    bunny = phong.Mesh.load(assets / "bunny_lowres.ply")
    half = phong.simplify(bunny, 0.5)
    assert abs(half.triangle_count - bunny.triangle_count // 2) <= 2
    assert phong.simplify(bunny, triangles=500).triangle_count <= 500
    assert np.array_equal(phong.simplify(bunny, 0.5).vertices, half.vertices)  # deterministic
    with pytest.raises(ValueError, match=r"ratio must be in \(0, 1\], got 1.5"):
        phong.simplify(bunny, 1.5)
    with pytest.raises(ValueError, match="give ratio or triangles"):
        phong.simplify(bunny)


def test_mesh_save_writes_what_load_reads(tmp_path, assets):
    teapot = phong.Mesh.load(assets / "teapot.obj")
    teapot.save(tmp_path / "teapot.ply")
    again = phong.Mesh.load(tmp_path / "teapot.ply")
    assert np.array_equal(again.vertices, teapot.vertices) and np.array_equal(again.faces, teapot.faces)
    with pytest.raises(FileNotFoundError):
        teapot.save(tmp_path / "no" / "such" / "folder.ply")


def test_pickled_mesh_is_equal(assets):
    mesh = phong.Mesh(QUAD_VERTICES, QUAD_FACES)
    copy = pickle.loads(pickle.dumps(mesh))
    assert np.array_equal(copy.vertices, mesh.vertices) and np.array_equal(copy.faces, mesh.faces)
    loaded = phong.Mesh.load(assets / "six_materials.obj")
    cube = pickle.loads(pickle.dumps(loaded))
    assert cube.materials == loaded.materials and cube.source == loaded.source
    assert np.array_equal(cube.face_materials, loaded.face_materials)


def _drawn(mesh: phong.Mesh) -> np.ndarray:
    scene = phong.Scene.default()
    scene.add_object(mesh, scale=0.6, translate=(0, 1.2, 0))
    return np.asarray(phong.render(scene, width=96, height=64, samples=1))


def test_a_mesh_with_materials_made_in_memory_pickles_by_value(assets, tmp_path):
    # Simplified, it has the file's materials but no file: pickled by its arrays and dicts,
    # texture included, and drawn the same after.
    texels = (np.arange(4 * 5 * 3, dtype=np.uint8) * 4).reshape(4, 5, 3)
    (tmp_path / "t.png").write_bytes(phong.Image(texels).png())
    (tmp_path / "m.mtl").write_text("newmtl textured\nmap_Kd t.png\nnewmtl red\nKd 1 0 0\nKs 0.5 0.5 0.5\n")
    (tmp_path / "m.obj").write_text(
        "mtllib m.mtl\nv -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
        "usemtl textured\nf 1/1 2/2 3/3\nusemtl red\nf 1/1 3/3 4/4\n"
    )
    for mesh in [phong.Mesh.load(tmp_path / "m.obj"), phong.simplify(phong.Mesh.load(assets / "six_materials.obj"), 0.9)]:
        copy = pickle.loads(pickle.dumps(mesh))
        assert copy.materials[0]["name"] == mesh.materials[0]["name"]
        for mine, theirs in zip(copy.materials, mesh.materials):
            texture = mine.pop("texture")
            original = theirs.pop("texture")
            assert mine == theirs
            assert (texture is None) == (original is None)
            if texture is not None:
                assert np.array_equal(texture["texels"], original["texels"]) and texture["wrap"] == ["repeat", "repeat"]
        assert np.array_equal(_drawn(copy), _drawn(mesh))
        scene = phong.Scene.default()
        scene.add_object(mesh, scale=0.6, translate=(0, 1.2, 0))
        # A scene holding it pickles too (what phong.batch hands to its workers).
        assert np.array_equal(np.asarray(phong.render(pickle.loads(pickle.dumps(scene)), width=96, height=64, samples=1)), _drawn(mesh))


def test_materials_given_as_dicts_are_drawn_per_face():
    red = {"name": "red", "color": [1, 0, 0], "ks": 0.0}
    blue = {"name": "blue", "color": [0, 0, 1], "ks": 0.0}
    two = phong.Mesh(QUAD_VERTICES, QUAD_FACES, materials=[red, blue], face_materials=[0, 1])
    assert [m["name"] for m in two.materials] == ["red", "blue"] and two.face_materials.tolist() == [0, 1]
    image = _drawn(two).astype(int)
    lit = image.sum(axis=2) > 60
    reddish = lit & (image[..., 0] > image[..., 2])
    bluish = lit & (image[..., 2] > image[..., 0])
    assert reddish.sum() > 50 and bluish.sum() > 50  # both faces drawn, each in its colour
    one = phong.Mesh(QUAD_VERTICES, QUAD_FACES, materials=[red])
    assert one.face_materials.tolist() == [0, 0]
    texels = np.zeros((2, 2, 3), np.uint8)
    textured = phong.Mesh(QUAD_VERTICES, QUAD_FACES, materials=[{"texture": {"texels": texels, "wrap": ["clamp_to_edge", "repeat"]}}])
    assert textured.materials[0]["texture"]["wrap"] == ["clamp_to_edge", "repeat"]
    assert textured.materials[0]["name"] == "material0" and textured.materials[0]["ka"] == 1.0


@pytest.mark.parametrize(
    "materials, face_materials, message",
    [
        ([{"colour": [1, 0, 0]}], None, r"materials\[0\]: unknown key 'colour'"),
        ([{"ka": 1.5}], None, r"materials\[0\]\.ka must be in \[0, 1\], got 1.5"),
        ([{"color": [1, float("nan"), 0]}], None, r"materials\[0\]\.color must be finite and >= 0"),
        ([{"shininess": -1}], None, r"materials\[0\]\.shininess must be finite and >= 0"),
        ([{}, {}], None, "face_materials is needed with more than one material"),
        ([{}], [0, 1], r"face_materials\[1\] is 1: must be -1 \(none\) or in \[0, 1\)"),
        ([{}], [0], r"face_materials must have one entry per face \(2\), got 1"),
        ([{"texture": {"texels": np.zeros((2, 2), np.uint8)}}], None, r"materials\[0\]\.texture\.texels must have shape \(H, W, 3\)"),
        ([{"texture": {"texels": np.zeros((2, 2, 3), np.float32)}}], None, r"texels must be a uint8 array"),
        ([{"texture": {"texels": np.zeros((2, 2, 3), np.uint8), "wrap": ["clamp", "repeat"]}}], None, "unknown mode 'clamp'"),
        ([{"texture": {"texels": np.zeros((2, 2, 3), np.uint8), "width": 3}}], None, r"texture\.width is 3 but the texels' is 2"),
    ],
)
def test_bad_materials_are_value_errors(materials, face_materials, message):
    with pytest.raises(ValueError, match=message):
        phong.Mesh(QUAD_VERTICES, QUAD_FACES, materials=materials, face_materials=face_materials)


def test_loader_warnings_are_python_warnings(tmp_path, cli):
    obj = tmp_path / "quad.obj"
    obj.write_text("mtllib gone.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 3\n")
    with pytest.warns(UserWarning) as said:
        phong.Mesh.load(obj)
    cli_said = run_cli(cli, "info", obj).stderr.strip().splitlines()
    assert [f"warning: {w.message}" for w in said] == [line for line in cli_said if line.startswith("warning:")]
    assert "gone.mtl" in str(said[0].message)


def test_materials_and_textures_of_a_file(tmp_path):
    texels = (np.arange(2 * 3 * 3, dtype=np.uint8) * 10).reshape(2, 3, 3)  # row 0 at the top
    (tmp_path / "t.png").write_bytes(phong.Image(texels).png())
    (tmp_path / "m.mtl").write_text(
        "newmtl shiny\nKd 0.5 0.25 1\nKs 0.2 0.2 0.2\nNs 40\nmap_Kd t.png\nnewmtl plain\nKd 1 0 0\n"
    )
    (tmp_path / "m.obj").write_text(
        "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
        "usemtl shiny\nf 1/1 2/2 3/3\nusemtl plain\nf 1/1 3/3 4/4\n"
    )
    mesh = phong.Mesh.load(tmp_path / "m.obj")
    shiny, plain = mesh.materials
    assert shiny["name"] == "shiny" and shiny["color"] == [0.5, 0.25, 1.0]
    assert shiny["specular_color"] == pytest.approx([0.2, 0.2, 0.2]) and shiny["ks"] == 1.0
    assert shiny["shininess"] == 40.0 and shiny["ambient_color"] is None
    texture = shiny["texture"]
    assert (texture["width"], texture["height"]) == (3, 2) and texture["source"].endswith("t.png")
    assert np.array_equal(texture["texels"], texels)
    assert plain["color"] == [1.0, 0.0, 0.0] and plain["ks"] == 0.0 and plain["texture"] is None
    assert mesh.face_materials.tolist() == [0, 1]
    assert phong.Mesh(QUAD_VERTICES, QUAD_FACES).face_materials is None
