"""The keys of each table of a scene (SPEC §5), for the editable views of ``phong.Scene``.

The Rust library is the judge of what a scene may hold (every edit is checked by it, and an
unknown key is its error); this table only lets a view answer ``None`` for a key that is
valid but not set, and ``AttributeError`` for a name that is no key at all. A test checks it
against the library: every key here is accepted, and every key the library writes is here.
"""

from __future__ import annotations

# table kind -> (keys, {key: kind of the sub-table it holds})
TABLES: dict[str, tuple[tuple[str, ...], dict[str, str]]] = {
    "render": (
        (
            "width",
            "height",
            "shading",
            "specular",
            "background",
            "encoding",
            "samples",
            "shadows",
            "shadow_map_size",
            "shadow_filter",
        ),
        {},
    ),
    "camera": (("position", "target", "up", "fov_y", "near", "far"), {}),
    "ambient": (("color", "intensity"), {}),
    "light": (
        (
            "type",
            "position",
            "direction",
            "color",
            "intensity",
            "attenuation",
            "inner_angle",
            "outer_angle",
            "shadows",
        ),
        {"attenuation": "attenuation"},
    ),
    "attenuation": (("model", "radius", "constant", "linear", "quadratic"), {}),
    "object": (
        (
            "mesh",
            "primitive",
            "resolution",
            "translate",
            "rotate",
            "scale",
            "simplify",
            "normals",
            "crease_angle",
            "material",
        ),
        {"material": "material"},
    ),
    "material": (
        (
            "color",
            "ka",
            "kd",
            "ks",
            "shininess",
            "ambient_color",
            "specular_color",
            "texture",
        ),
        {},
    ),
}

# top-level key -> table kind of its value (a table, or a list of tables)
TOP_LEVEL: dict[str, str] = {
    "render": "render",
    "camera": "camera",
    "ambient": "ambient",
    "lights": "light",
    "objects": "object",
}
