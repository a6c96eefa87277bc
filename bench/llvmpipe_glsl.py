"""The GLSL a GL programmer writes for one scene, for llvmpipe (the MAIN column of
bench/vs_llvmpipe.py).

What is fixed at compile time: the number of lights, each light's type and attenuation model,
the specular lobe (Phong or Blinn-Phong), the shading mode (per-pixel Phong or Gouraud), the
output encoding, and for each shadow-casting light its map kind (orthographic, perspective or
six cube faces), the map size and the filter. The lights are written out one after another
(no loop, no branch on a uniform); uniforms carry only values: positions, directions, radiance,
attenuation parameters, cone cosines, the material's products (Ia·ka·Ca, kd·Cd, ks·Cs and the
shininess), the shadow maps' matrices and texel sizes.

The model is SPEC §1-2 as viewer/phong.frag evaluates it, the sum over lights taken before the
material's colours multiply it (the same algebra phong's kernel uses):

    I = Ia·ka·Ca + kd·Cd · Σ Ip·f_att·vis·max(L·n, 0) + ks·Cs · Σ Ip·f_att·vis·spec   (L·n > 0)

Shadow lookups are crates/phong/src/shadow/lookup.rs (normal offset w·sinθ, slope-scaled bias
w·(3·tanθ + 0.5), 3×3 bilinear PCF as one 4×4 weighted sum, or one hard comparison), with the
face's geometric normal taken from the screen derivatives of the interpolated position (the
plane of the triangle), as a GL program without per-corner face normals does.
"""

MIN_COS = 0.034899496  # cos θ ≥ sin 2°, as lookup.rs
CUBE_AXES = ["vec3(1.0, 0.0, 0.0)", "vec3(-1.0, 0.0, 0.0)", "vec3(0.0, 1.0, 0.0)",
             "vec3(0.0, -1.0, 0.0)", "vec3(0.0, 0.0, 1.0)", "vec3(0.0, 0.0, -1.0)"]


def float_lit(x):
    """A GLSL float literal that reads back as the same float32 value."""
    return repr(float(x)) if "e" not in repr(float(x)) else f"{float(x):.9e}"


def incident_code(i, light):
    """Statements that define `l` (unit, to the light) and `att` (f_att × cone) for light i of
    its compile-time type and attenuation model, from the point `p`."""
    kind = light["type"]
    if kind == "directional":
        return [f"vec3 l = -u_light_direction[{i}];", "float att = 1.0;"]
    lines = [f"vec3 o = u_light_position[{i}] - p;", "float d2 = dot(o, o);",
             "float inv_d = inversesqrt(d2);", "vec3 l = o * inv_d;"]
    model = light.get("attenuation", {"model": "none"})["model"]
    if model == "window":  # max(1 − (d/r)², 0), u_light_att.x = 1/r²
        lines.append(f"float att = max(1.0 - d2 * u_light_att[{i}].x, 0.0);")
    elif model == "inverse_square":
        lines.append("float att = 1.0 / d2;")
    elif model == "quadratic":  # 1 / (kc + kl·d + kq·d²), u_light_att.xyz = (kc, kl, kq)
        lines.append(f"float att = 1.0 / (u_light_att[{i}].x + u_light_att[{i}].y * (d2 * inv_d)"
                     f" + u_light_att[{i}].z * d2);")
    elif model == "none":
        lines.append("float att = 1.0;")
    else:
        raise ValueError(f"light {i}: unknown attenuation model {model!r}")
    if kind == "spot":  # smoothstep(cos_outer, cos_inner, cos_t), u_light_cone = (inner, outer)
        lines.append(f"att *= smoothstep(u_light_cone[{i}].y, u_light_cone[{i}].x,"
                     f" dot(-l, u_light_direction[{i}]));")
    elif kind != "point":
        raise ValueError(f"light {i}: unknown type {kind!r}")
    return lines


def lobe_code(specular, zero_shininess):
    """The statement that defines `spec` for the scene's lobe; with `zero_shininess` (some
    material has shininess 0) it keeps 0^0 = 1 as SPEC §1 says."""
    if specular == "blinn":
        base = "max(dot(n, normalize(l + v)), 0.0)"
    elif specular == "phong":
        base = "max(dot(2.0 * ndl * n - l, v), 0.0)"
    else:
        raise ValueError(f"unknown specular model {specular!r}")
    if zero_shininess:
        return f"float spec = u_shininess == 0.0 ? 1.0 : pow({base}, u_shininess);"
    return f"float spec = pow({base}, u_shininess);"


def light_block(i, light, specular, zero_shininess, casts):
    """One light's contribution added to `diffuse` and `specular`, as a GLSL block."""
    body = incident_code(i, light)
    body.append("float ndl = dot(n, l);")
    body.append("float w = ndl > 0.0 ? att : 0.0;")
    if casts:
        body.append(f"if (w > 0.0) w *= visibility_{i}(p, face, l);")
    body.append(lobe_code(specular, zero_shininess))
    body.append(f"diffuse += (w * ndl) * u_light_radiance[{i}];")
    body.append(f"specular += (w * spec) * u_light_radiance[{i}];")
    kind = light["type"] + ("" if light["type"] == "directional" else ", " + light["attenuation"]["model"])
    return "  { // light " + str(i) + ": " + kind + "\n" + "".join(f"    {s}\n" for s in body) + "  }\n"


def shade_function(lights, specular, zero_shininess, shadows):
    """`vec3 shade(p, n, face)`: the model's final colour (unclamped, linear) at p with unit
    normal n; `face` is the triangle's unit geometric normal (read only by shadow lookups)."""
    blocks = "".join(light_block(i, l, specular, zero_shininess, shadows is not None and shadows["lights"][i] is not None)
                     for i, l in enumerate(lights))
    return ("vec3 shade(vec3 p, vec3 n, vec3 face) {\n"
            "  vec3 v = normalize(u_eye - p);\n"
            "  vec3 diffuse = vec3(0.0);\n"
            "  vec3 specular = vec3(0.0);\n"
            f"{blocks}"
            "  return u_ambient + diffuse * u_diffuse + specular * u_specular;\n"
            "}\n")


def uniform_decls(count):
    """The value uniforms: camera, material products and the lights' parameters."""
    decls = ["uniform vec3 u_eye;", "uniform vec3 u_ambient;   // Ia·ka·Ca",
             "uniform vec3 u_diffuse;   // kd·Cd", "uniform vec3 u_specular;  // ks·Cs",
             "uniform float u_shininess;"]
    if count:
        decls += [f"uniform vec3 u_light_position[{count}];", f"uniform vec3 u_light_direction[{count}];",
                  f"uniform vec3 u_light_radiance[{count}];", f"uniform vec4 u_light_att[{count}];",
                  f"uniform vec2 u_light_cone[{count}];"]
    return "\n".join(decls) + "\n"


def shadow_code(shadows, lights):
    """The map sampler, matrices and each casting light's `visibility_i(p, face, l)`, or ""."""
    if shadows is None:
        return ""
    size, layers = shadows["size"], shadows["layers"]
    out = [f"const float MAP_SIZE = {float_lit(size)};",
           f"const int MAP_LAST = {size - 1};",
           "uniform sampler2DArray u_shadow_maps;  // window depth, one layer per map, row 0 at the top",
           f"uniform mat4 u_map_clip_from_world[{layers}];",
           f"uniform float u_shadow_texel[{len(lights)}];",
           "float map_depth(int layer, ivec2 t) {",
           "  return texelFetch(u_shadow_maps, ivec3(clamp(t, ivec2(0), ivec2(MAP_LAST)), layer), 0).r;",
           "}",
           "vec3 map_window(int layer, vec3 q) {",
           "  vec4 clip = u_map_clip_from_world[layer] * vec4(q, 1.0);",
           "  vec3 ndc = clip.xyz / clip.w;",
           "  return vec3((ndc.x + 1.0) * 0.5 * MAP_SIZE, (1.0 - ndc.y) * 0.5 * MAP_SIZE, 0.5 * ndc.z + 0.5);",
           "}"]
    if shadows["filter"] == "pcf":
        out += ["float lookup(int layer, vec3 at) {  // lookup.rs's pcf: 3×3 bilinear = 4×4 weighted",
                "  vec2 f = at.xy - 0.5;",
                "  vec2 b = floor(clamp(f, -2.0, MAP_SIZE + 2.0));",
                "  vec2 t = f - b;",
                "  vec4 wx = vec4(1.0 - t.x, 1.0, 1.0, t.x);",
                "  vec4 wy = vec4(1.0 - t.y, 1.0, 1.0, t.y);",
                "  ivec2 o = ivec2(b) - 1;",
                "  float sum = 0.0;",
                "  for (int j = 0; j < 4; j++) {",
                "    vec4 lit = vec4(greaterThanEqual(vec4(map_depth(layer, o + ivec2(0, j)),",
                "      map_depth(layer, o + ivec2(1, j)), map_depth(layer, o + ivec2(2, j)),",
                "      map_depth(layer, o + ivec2(3, j))), vec4(at.z)));",
                "    sum += wy[j] * dot(wx, lit);",
                "  }",
                "  return sum / 9.0;",
                "}"]
    elif shadows["filter"] == "hard":
        out += ["float lookup(int layer, vec3 at) {",
                "  return map_depth(layer, ivec2(floor(clamp(at.xy, -2.0, MAP_SIZE + 2.0)))) >= at.z ? 1.0 : 0.0;",
                "}"]
    else:
        raise ValueError(f"unknown shadow filter {shadows['filter']!r}")
    for i, plan in enumerate(shadows["lights"]):
        if plan is not None:
            out.append(visibility_function(i, plan))
    return "\n".join(out) + "\n"


def visibility_function(i, plan):
    """`float visibility_i(p, face, l)` for light i's map kind (LightMaps::visibility)."""
    first = plan["layer"]
    head = [f"float visibility_{i}(vec3 p, vec3 face, vec3 l) {{",
            "  float c = dot(face, l);",
            "  vec3 nf = c >= 0.0 ? face : -face;",
            f"  c = clamp(abs(c), {MIN_COS}, 1.0);",
            "  float s = sqrt(max(1.0 - c * c, 0.0));"]
    if plan["kind"] == "ortho":
        where = [f"  int layer = {first};", f"  float w = u_shadow_texel[{i}];"]
    elif plan["kind"] == "perspective":
        where = [f"  int layer = {first};", f"  vec3 to_p = p - u_light_position[{i}];",
                 f"  float w = u_shadow_texel[{i}] * dot(to_p, to_p) / max(dot(to_p, u_light_direction[{i}]), 1e-6);"]
    elif plan["kind"] == "cube":
        axes = ", ".join(CUBE_AXES)
        where = [f"  vec3 to_p = p - u_light_position[{i}];",
                 "  vec3 a = abs(to_p);",
                 "  int f = (a.x >= a.y && a.x >= a.z) ? (to_p.x >= 0.0 ? 0 : 1)"
                 " : (a.y >= a.z ? (to_p.y >= 0.0 ? 2 : 3) : (to_p.z >= 0.0 ? 4 : 5));",
                 f"  const vec3 axes[6] = vec3[6]({axes});",
                 f"  int layer = {first} + f;",
                 f"  float w = u_shadow_texel[{i}] * dot(to_p, to_p) / max(dot(to_p, axes[f]), 1e-6);"]
    else:
        raise ValueError(f"unknown map kind {plan['kind']!r}")
    tail = ["  vec3 q = p + nf * (w * s) + l * (w * (3.0 * (s / c) + 0.5));",
            "  return lookup(layer, map_window(layer, q));", "}"]
    return "\n".join(head + where + tail)


VERT_PHONG = """#version 330 core
layout(location = 0) in vec3 a_position;  // world space
layout(location = 1) in vec3 a_normal;
uniform mat4 u_clip_from_world;
out vec3 v_p;
out vec3 v_n;
void main() {
  v_p = a_position;
  v_n = a_normal;
  gl_Position = u_clip_from_world * vec4(a_position, 1.0);
}
"""


def encode_code(encoding):
    """The statement that turns the linear colour `c` into what is written."""
    if encoding == "linear":
        return "  frag_color = vec4(c, 1.0);  // the UNORM8 target clamps and rounds\n"
    if encoding == "srgb":
        return ("  c = clamp(c, 0.0, 1.0);\n"
                "  c = mix(12.92 * c, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, greaterThan(c, vec3(0.0031308)));\n"
                "  frag_color = vec4(c, 1.0);\n")
    raise ValueError(f"unknown encoding {encoding!r}")


def sources(head, shadows=None):
    """(vertex, fragment) GLSL for the dumped world `head` (phong dump-world's header) and the
    shadow plan `shadows` (None, or {"size", "layers", "filter", "lights": [per light None or
    {"kind", "layer"}]}). Flat shading is not drawn (it needs per-face data)."""
    lights = head["lights"]
    zero = any(o["material"]["shininess"] == 0.0 for o in head["objects"])
    common = uniform_decls(len(lights)) + shadow_code(shadows, lights) + shade_function(
        lights, head["specular"], zero, shadows)
    shading = head["shading"]
    if shading == "phong":
        frag = ("#version 330 core\nin vec3 v_p;\nin vec3 v_n;\nout vec4 frag_color;\n" + common +
                "void main() {\n"
                "  vec3 n = normalize(v_n) * (gl_FrontFacing ? 1.0 : -1.0);\n" +
                ("  vec3 face = normalize(cross(dFdx(v_p), dFdy(v_p)));\n" if shadows else
                 "  vec3 face = n;\n") +
                "  vec3 c = shade(v_p, n, face);\n" + encode_code(head["encoding"]) + "}\n")
        return VERT_PHONG, frag
    if shading == "gouraud":
        if shadows is not None:
            raise ValueError("the specialised shader draws Gouraud scenes without shadows")
        vert = ("#version 330 core\nlayout(location = 0) in vec3 a_position;\n"
                "layout(location = 1) in vec3 a_normal;\nuniform mat4 u_clip_from_world;\n"
                "out vec3 v_front;\nout vec3 v_back;\n" + common +
                "void main() {\n"
                "  vec3 n = normalize(a_normal);\n"
                "  v_front = shade(a_position, n, n);\n"
                "  v_back = shade(a_position, -n, n);\n"
                "  gl_Position = u_clip_from_world * vec4(a_position, 1.0);\n}\n")
        frag = ("#version 330 core\nin vec3 v_front;\nin vec3 v_back;\nout vec4 frag_color;\n"
                "void main() {\n  vec3 c = gl_FrontFacing ? v_front : v_back;\n" +
                encode_code(head["encoding"]) + "}\n")
        return vert, frag
    raise ValueError(f"the specialised shader draws phong or gouraud scenes, not {shading!r}")


def light_uniforms(lights):
    """{uniform name: value} for the lights' parameters (arrays padded by nothing: one entry a
    light)."""
    def att(l):
        a = l.get("attenuation", {"model": "none"})
        if a["model"] == "window":
            return (1.0 / (a["radius"] * a["radius"]), 0.0, 0.0, 0.0)
        if a["model"] == "quadratic":
            return (a["constant"], a["linear"], a["quadratic"], 0.0)
        return (0.0, 0.0, 0.0, 0.0)
    if not lights:
        return {}
    return {
        "u_light_position": [tuple(l.get("position", (0.0, 0.0, 0.0))) for l in lights],
        "u_light_direction": [tuple(l.get("direction", (0.0, -1.0, 0.0))) for l in lights],
        "u_light_radiance": [tuple(l["radiance"]) for l in lights],
        "u_light_att": [att(l) for l in lights],
        "u_light_cone": [(l.get("cos_inner", 1.0), l.get("cos_outer", 0.0)) for l in lights],
    }


def material_uniforms(material, ambient):
    """{uniform name: value} for one object's material under the scene's ambient Ia."""
    m = material
    return {
        "u_ambient": tuple(ia * m["ka"] * ca for ia, ca in zip(ambient, m["ambient_color"])),
        "u_diffuse": tuple(m["kd"] * c for c in m["color"]),
        "u_specular": tuple(m["ks"] * c for c in m["specular_color"]),
        "u_shininess": float(m["shininess"]),
    }
