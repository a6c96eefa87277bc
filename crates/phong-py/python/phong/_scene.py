"""``phong.Scene``: a scene file's content (SPEC §5), editable from Python.

A scene is held by the Rust library (``_phong.SceneCore``), which checks it as it checks a
scene file. Every edit, by a view (``scene.camera.fov_y = 30``, ``scene.lights[0].color =
(1, 0, 0)``), by key path (``scene.set("objects[0].material.ks", 0.2)``) or by a whole
dictionary, builds a new checked scene from the edited dictionary; a rejected edit raises
``ValueError`` with the library's message and leaves the scene as it was.
"""

from __future__ import annotations

import copy
import json
import os
from collections.abc import Iterator, Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any, Optional, Union

from . import _keypath, _phong
from ._keys import TABLES, TOP_LEVEL

if TYPE_CHECKING:
    from ._image import Image

PathLike = Union[str, "os.PathLike[str]"]


def _plain(value: Any) -> Any:
    """A value as JSON holds it: tuples and NumPy arrays as lists, NumPy scalars as numbers,
    views as their dictionaries."""
    if isinstance(value, Table):
        return value.to_dict()
    if isinstance(value, TableList):
        return value.to_list()
    if isinstance(value, Mapping):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if hasattr(value, "tolist"):  # NumPy arrays and scalars
        return value.tolist()
    return value


def _frozen(value: Any) -> Any:
    """A value read from the scene, with lists as tuples (so that changing a part of one read
    from a view is an error, not an edit that silently goes nowhere)."""
    if isinstance(value, list):
        return tuple(_frozen(v) for v in value)
    return value


class Table:
    """A view of one table of a scene (``[camera]``, a light, an object's material, ...).

    Its keys are attributes: reading one gives its value (``None`` where a valid key is not
    set, lists as tuples), setting one edits the scene (checked by the library; ``None``
    removes the key). A view names a place in the scene (``lights[1]``), as a key path does.
    """

    __slots__ = ("_scene", "_path", "_kind")

    def __init__(self, scene: Scene, path: _keypath.KeyPath, kind: str) -> None:
        object.__setattr__(self, "_scene", scene)
        object.__setattr__(self, "_path", path)
        object.__setattr__(self, "_kind", kind)

    def _keys(self) -> tuple[str, ...]:
        return TABLES[self._kind][0]

    def _check_key(self, name: str) -> None:
        if name not in self._keys():
            where = _keypath.text(self._path)
            raise AttributeError(
                f"{where} has no key {name!r}; its keys: {', '.join(self._keys())}"
            )

    def __getattr__(self, name: str) -> Any:
        if name.startswith("__"):
            raise AttributeError(name)
        self._check_key(name)
        table = _keypath.lookup(self._scene._data(), self._path)
        sub_kind = TABLES[self._kind][1].get(name)
        if sub_kind is not None and isinstance(table.get(name), dict):
            return Table(self._scene, self._path + (name,), sub_kind)
        return _frozen(copy.deepcopy(table.get(name)))

    def __setattr__(self, name: str, value: Any) -> None:
        self._check_key(name)
        self._scene.set(self._path + (name,), value)

    def __delattr__(self, name: str) -> None:
        self._check_key(name)
        self._scene.set(self._path + (name,), None)

    def __dir__(self) -> list[str]:
        return sorted(set(super().__dir__()) | set(self._keys()))

    def to_dict(self) -> dict[str, Any]:
        """The table's keys and values (a copy)."""
        return copy.deepcopy(_keypath.lookup(self._scene._data(), self._path))

    def __eq__(self, other: object) -> bool:
        if isinstance(other, Table):
            return self.to_dict() == other.to_dict()
        if isinstance(other, Mapping):
            return self.to_dict() == _plain(other)
        return NotImplemented

    __hash__ = None  # type: ignore[assignment]

    def __repr__(self) -> str:
        return f"<phong scene {_keypath.text(self._path)}: {self.to_dict()}>"


class TableList:
    """A view of the scene's ``lights`` or ``objects``: a list of :class:`Table` views that
    edits the scene (``append``, ``insert``, ``del``, item assignment, ``clear``)."""

    __slots__ = ("_scene", "_key", "_kind")

    def __init__(self, scene: Scene, key: str, kind: str) -> None:
        self._scene = scene
        self._key = key
        self._kind = kind

    def _items(self) -> list[Any]:
        return list(self._scene._data().get(self._key, []))

    def _index(self, index: int) -> int:
        count = len(self._items())
        if not -count <= index < count:
            raise IndexError(f"{self._key}[{index}]: the scene has {count} {self._key}")
        return index % count

    def __len__(self) -> int:
        return len(self._items())

    def __getitem__(self, index: int) -> Table:
        return Table(self._scene, (self._key, self._index(index)), self._kind)

    def __iter__(self) -> Iterator[Table]:
        return (self[i] for i in range(len(self)))

    def __setitem__(self, index: int, table: Mapping[str, Any]) -> None:
        items = self._items()
        items[self._index(index)] = _plain(table)
        self._scene.set((self._key,), items)

    def __delitem__(self, index: int) -> None:
        items = self._items()
        del items[self._index(index)]
        self._scene.set((self._key,), items)

    def insert(self, index: int, table: Mapping[str, Any]) -> None:
        """Inserts a table (a dictionary of its keys) before ``index``."""
        items = self._items()
        items.insert(index, _plain(table))
        self._scene.set((self._key,), items)

    def append(self, table: Mapping[str, Any]) -> Table:
        """Adds a table (a dictionary of its keys) at the end; returns its view."""
        self.insert(len(self), table)
        return self[len(self) - 1]

    def clear(self) -> None:
        """Removes every item."""
        self._scene.set((self._key,), [])

    def to_list(self) -> list[dict[str, Any]]:
        """The items' dictionaries (a copy)."""
        return copy.deepcopy(self._items())

    def __eq__(self, other: object) -> bool:
        if isinstance(other, TableList):
            return self.to_list() == other.to_list()
        if isinstance(other, (list, tuple)):
            return self.to_list() == _plain(other)
        return NotImplemented

    __hash__ = None  # type: ignore[assignment]

    def __repr__(self) -> str:
        return f"<phong scene {self._key}: {self.to_list()}>"


class Scene:
    """A scene: the ``[render]`` settings, ``camera``, ``ambient`` light, ``lights`` and
    ``objects`` of a scene file (SPEC §5; ``docs/scene-format.md`` lists every key).

    Make one with :meth:`load`, :meth:`default`, :meth:`from_dict` or :meth:`for_mesh`;
    edit it through ``scene.render``, ``scene.camera``, ``scene.ambient``, ``scene.lights``
    and ``scene.objects`` (views whose attributes are the keys), :meth:`set`,
    :meth:`add_object` and :meth:`add_light`; render it with :func:`phong.render`. Mesh
    files are read once per scene and the scenes made from it by edits.
    """

    __slots__ = ("_core", "_dict_cache")

    def __init__(self, core: _phong.SceneCore) -> None:
        self._core = core
        self._dict_cache: Optional[dict[str, Any]] = None

    # ---- making scenes

    @classmethod
    def load(cls, path: PathLike) -> Scene:
        """Reads a TOML (or ``.json``) scene file. Raises ``FileNotFoundError`` or
        ``ValueError`` with the CLI's message (``scene.toml:5:35: lights[1]... must be > 0``).
        Relative mesh and texture paths start at the file's folder."""
        return cls(_phong.SceneCore.load(os.fspath(path)))

    @classmethod
    def default(cls) -> Scene:
        """The built-in default scene: what ``phong render`` draws with no scene."""
        return cls(_phong.SceneCore.default_scene())

    @classmethod
    def from_dict(cls, data: Mapping[str, Any], base_dir: PathLike = ".") -> Scene:
        """A scene from a dictionary with a scene file's keys (as :meth:`to_dict` gives);
        keys not given take their defaults. Relative paths start at ``base_dir``."""
        text = json.dumps(_plain(data))
        return cls(_phong.SceneCore.from_json(text, os.fspath(base_dir)))

    @classmethod
    def for_mesh(cls, mesh: _phong.Mesh) -> Scene:
        """What ``phong render --mesh FILE`` draws: a camera framing the mesh's bounding
        sphere, a three-light rig, the file's materials or a grey one."""
        return cls(_phong.SceneCore.for_mesh(mesh))

    # ---- reading and editing

    def _data(self) -> dict[str, Any]:
        if self._dict_cache is None:
            self._dict_cache = json.loads(self._core.to_json())
        return self._dict_cache

    def to_dict(self) -> dict[str, Any]:
        """The scene as a dictionary with a scene file's keys (every default written out;
        an in-memory mesh's ``mesh`` key holds the name it is attached under)."""
        return copy.deepcopy(self._data())

    def to_toml(self) -> str:
        """The scene as TOML: a scene file ``phong render`` reads (the default scene's is
        what ``phong scene --default`` prints)."""
        return self._core.to_toml()

    def _replace(self, data: Mapping[str, Any]) -> None:
        self._core = self._core.replaced(json.dumps(_plain(data)))
        self._dict_cache = None

    def get(self, key: Union[str, _keypath.KeyPath]) -> Any:
        """The value at a key path (``"objects[0].material.ks"``); ``KeyError`` where the
        scene has no such value."""
        path = _keypath.parse(key) if isinstance(key, str) else tuple(key)
        return _frozen(copy.deepcopy(_keypath.lookup(self._data(), path)))

    def set(self, key: Union[str, _keypath.KeyPath], value: Any) -> None:
        """Sets the value at a key path (``None`` removes the key, so it takes its default).
        Raises ``ValueError`` with the library's message when the result is not a valid
        scene, which then stays as it was."""
        path = _keypath.parse(key) if isinstance(key, str) else tuple(key)
        data = self.to_dict()
        if value is None:
            parent = _keypath.lookup(data, path[:-1])
            if isinstance(parent, dict):
                parent.pop(path[-1], None)
            else:
                raise ValueError(f"{_keypath.text(path)} cannot be removed: it is a list item")
        else:
            _keypath.assign(data, path, _plain(value))
        self._replace(data)

    def with_overrides(self, overrides: Mapping[str, Any]) -> Scene:
        """A copy with the values at each key path replaced (``{"camera.position": (0, 1, 4),
        "objects[0].material.shininess": 50}``), checked once; it shares this scene's meshes."""
        data = self.to_dict()
        for key, value in overrides.items():
            _keypath.assign(data, _keypath.parse(key), _plain(value))
        out = Scene(self._core)
        out._replace(data)
        return out

    def copy(self) -> Scene:
        """An independent copy (it shares the meshes read so far)."""
        return Scene(self._core)

    @property
    def base_dir(self) -> Path:
        """The folder relative mesh and texture paths start from."""
        return self._core.base_dir

    def _table(self, key: str) -> Table:
        return Table(self, (key,), TOP_LEVEL[key])

    @property
    def render(self) -> Table:
        """``[render]``: width, height, shading, specular, background, encoding, samples,
        shadows, shadow_map_size, shadow_filter."""
        return self._table("render")

    @render.setter
    def render(self, table: Mapping[str, Any]) -> None:
        self.set(("render",), table)

    @property
    def camera(self) -> Table:
        """``[camera]``: position, target, up, fov_y, near, far."""
        return self._table("camera")

    @camera.setter
    def camera(self, table: Mapping[str, Any]) -> None:
        self.set(("camera",), table)

    @property
    def ambient(self) -> Table:
        """``[ambient]``: color, intensity."""
        return self._table("ambient")

    @ambient.setter
    def ambient(self, table: Mapping[str, Any]) -> None:
        self.set(("ambient",), table)

    @property
    def lights(self) -> TableList:
        """``[[lights]]``: type, position, direction, color, intensity, attenuation,
        inner_angle, outer_angle, shadows."""
        return TableList(self, "lights", "light")

    @lights.setter
    def lights(self, tables: list[Mapping[str, Any]]) -> None:
        self.set(("lights",), list(tables))

    @property
    def objects(self) -> TableList:
        """``[[objects]]``: mesh or primitive, resolution, translate, rotate, scale, simplify,
        normals, crease_angle, material."""
        return TableList(self, "objects", "object")

    @objects.setter
    def objects(self, tables: list[Mapping[str, Any]]) -> None:
        self.set(("objects",), list(tables))

    def add_object(
        self,
        mesh: Union[_phong.Mesh, PathLike, None] = None,
        *,
        primitive: Optional[str] = None,
        **keys: Any,
    ) -> Table:
        """Adds an object: a :class:`phong.Mesh` (drawn from memory), a mesh file (relative
        to :attr:`base_dir`) or a ``primitive`` (sphere, plane, cube, torus), with any other
        object keys (``translate``, ``rotate``, ``scale``, ``material={...}``, ...). Returns
        its view."""
        table: dict[str, Any] = dict(keys)
        if isinstance(mesh, _phong.Mesh):
            table["mesh"] = self._core.attach_mesh(mesh)
        elif mesh is not None:
            table["mesh"] = os.fspath(mesh)
        if primitive is not None:
            table["primitive"] = primitive
        return self.objects.append(table)

    def add_light(self, **keys: Any) -> Table:
        """Adds a light with the given keys (``type="point", position=(2, 4, 3), ...``);
        returns its view."""
        return self.lights.append(keys)

    # ---- display, comparison, pickling

    def preview(self, max_side: int = 400) -> Image:
        """The scene rendered with its longer side at most ``max_side`` pixels."""
        from ._render import render

        data = self._data()["render"]
        width, height = data["width"], data["height"]
        scale = min(1.0, max_side / max(width, height))
        return render(self, width=max(1, round(width * scale)), height=max(1, round(height * scale)))

    def _repr_png_(self) -> Optional[bytes]:
        """Jupyter shows a scene as its preview."""
        return self.preview()._repr_png_()

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Scene):
            return NotImplemented
        return self._data() == other._data() and self.base_dir == other.base_dir

    __hash__ = None  # type: ignore[assignment]

    def __repr__(self) -> str:
        data = self._data()
        r = data["render"]
        return (
            f"<phong.Scene {r['width']}x{r['height']}, {len(data.get('lights', []))} lights, "
            f"{len(data.get('objects', []))} objects>"
        )

    def __reduce__(self) -> tuple[Any, ...]:
        meshes = dict(self._core.attached_meshes())
        return (_unpickle_scene, (self._core.to_json(), self.base_dir, meshes))


def _unpickle_scene(text: str, base_dir: Path, meshes: dict[str, _phong.Mesh]) -> Scene:
    core = _phong.SceneCore.from_json(text, base_dir)
    for name, mesh in meshes.items():
        core.attach_mesh_as(name, mesh)
    return Scene(core)
