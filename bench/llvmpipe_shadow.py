"""Where each shadow map looks from, for the llvmpipe harnesses: a port of
crates/phong/src/shadow/projection.rs (and of viewer/shadow.js, its WebGL port), in float64.

Every map is square, `size` texels a side, widened by MARGIN texels on each side; a directional
light gets an orthographic box fitted to the world's bounds, a spot light of outer half-angle up
to 60 degrees a perspective frustum over its outer cone, a point light (or a wider spot) six cube
faces in the order +x, -x, +y, -y, +z, -z. Matrices are numpy 4x4 arrays (row-major, acting on
column vectors), world -> the map's clip space in OpenGL conventions.
"""
import math

import numpy as np

MARGIN = 3.0
WIDEST_SPOT_MAP_DEG = 60.0
CUBE_FACES = [
    ((1, 0, 0), (0, -1, 0)), ((-1, 0, 0), (0, -1, 0)),
    ((0, 1, 0), (0, 0, 1)), ((0, -1, 0), (0, 0, -1)),
    ((0, 0, 1), (0, -1, 0)), ((0, 0, -1), (0, -1, 0)),
]


def look_to_rh(eye, forward, up):
    """glam's Mat4::look_to_rh: view space looks down -z along `forward`, y towards `up`."""
    f = np.asarray(forward, np.float64)
    f = f / np.linalg.norm(f)
    s = np.cross(f, up)
    s = s / np.linalg.norm(s)
    u = np.cross(s, f)
    m = np.identity(4)
    m[0, :3], m[1, :3], m[2, :3] = s, u, -f
    m[0, 3], m[1, 3], m[2, 3] = -s.dot(eye), -u.dot(eye), f.dot(eye)
    return m


def orthographic_rh_gl(left, right, bottom, top, near, far):
    """glam's Mat4::orthographic_rh_gl: the box maps to the NDC cube [-1, 1]^3."""
    m = np.identity(4)
    m[0, 0], m[1, 1], m[2, 2] = 2 / (right - left), 2 / (top - bottom), -2 / (far - near)
    m[0, 3] = -(right + left) / (right - left)
    m[1, 3] = -(top + bottom) / (top - bottom)
    m[2, 3] = -(far + near) / (far - near)
    return m


def perspective_tan_rh_gl(tan_half, near, far):
    """glam's Mat4::perspective_rh_gl(2·atan(tan_half), 1, near, far): a square frustum."""
    m = np.zeros((4, 4))
    m[0, 0] = m[1, 1] = 1.0 / tan_half
    m[2, 2], m[2, 3] = (far + near) / (near - far), 2 * far * near / (near - far)
    m[3, 2] = -1.0
    return m


def corners(lo, hi):
    """The 8 corners of the box [lo, hi]."""
    return [np.array([hi[0] if i & 1 else lo[0], hi[1] if i & 2 else lo[1], hi[2] if i & 4 else lo[2]])
            for i in range(8)]


def up_for(forward):
    """An up vector not parallel to `forward`."""
    return np.array([0.0, 1.0, 0.0]) if abs(forward[1]) < 0.9 else np.array([0.0, 0.0, 1.0])


def widening(size):
    """The factor that leaves MARGIN texels outside what a map of `size` texels must cover."""
    return size / (size - 2 * MARGIN)


def transform_point(m, p):
    """m applied to the point p (w = 1), divided by w."""
    v = m @ np.append(p, 1.0)
    return v[:3] / v[3]


def directional(direction, lo, hi, size):
    """(clip_from_world, texel world size) of a directional light travelling along the unit
    `direction`: the orthographic box around the bounds [lo, hi], square in texels."""
    centre = 0.5 * (lo + hi)
    reach = max(np.linalg.norm(hi - lo), 1e-6)
    view = look_to_rh(centre - direction * reach, direction, up_for(direction))
    pts = np.array([transform_point(view, c) for c in corners(lo, hi)])
    vlo, vhi = pts.min(0), pts.max(0)
    half = 0.5 * max(vhi[0] - vlo[0], vhi[1] - vlo[1], 1e-6) * widening(size)
    mid = 0.5 * (vlo + vhi)
    slack = 0.01 * reach
    proj = orthographic_rh_gl(mid[0] - half, mid[0] + half, mid[1] - half, mid[1] + half,
                              -vhi[2] - slack, -vlo[2] + slack)
    return proj @ view, 2 * half / size


def depth_range(eye, lo, hi):
    """(near, far) of a perspective map from `eye`: far past the farthest corner, near at half the
    distance to the box but no nearer than far / 1000."""
    far = max(1.01 * max(np.linalg.norm(c - eye) for c in corners(lo, hi)), 1e-4)
    outside = np.maximum(np.maximum(lo - eye, eye - hi), 0.0)
    near = max(0.5 * np.linalg.norm(outside), 1e-3 * far)
    return near, far


def perspective(eye, forward, up, tan_half, lo, hi, size):
    """(clip_from_world, per_distance = 2·tan(half)/size) of a perspective map from `eye`."""
    t = tan_half * widening(size)
    near, far = depth_range(eye, lo, hi)
    return perspective_tan_rh_gl(t, near, far) @ look_to_rh(eye, forward, up), 2 * t / size


def spot_needs_cube(cos_outer):
    """Whether a spot light of outer cosine `cos_outer` is drawn into six cube faces."""
    return cos_outer < math.cos(math.radians(WIDEST_SPOT_MAP_DEG))


def light_maps(light, lo, hi, size):
    """A dumped light's maps: {"kind": "ortho" | "perspective" | "cube", "texel": a directional
    map's texel size or a perspective map's per_distance, "maps": [clip_from_world, ...] (six
    for a cube), "position", "forward" (the perspective map's axis)}."""
    kind = light["type"]
    if kind == "directional":
        d = np.array(light["direction"], np.float64)
        m, texel = directional(d, lo, hi, size)
        return {"kind": "ortho", "texel": texel, "maps": [m]}
    eye = np.array(light["position"], np.float64)
    if kind == "spot" and not spot_needs_cube(light["cos_outer"]):
        d = np.array(light["direction"], np.float64)
        half = math.acos(min(max(light["cos_outer"], -1.0), 1.0))
        m, texel = perspective(eye, d, up_for(d), math.tan(half), lo, hi, size)
        return {"kind": "perspective", "texel": texel, "maps": [m], "position": eye, "forward": d}
    faces = [perspective(eye, np.array(f, np.float64), np.array(u, np.float64), 1.0, lo, hi, size)
             for f, u in CUBE_FACES]
    return {"kind": "cube", "texel": faces[0][1], "maps": [m for m, _ in faces], "position": eye}
