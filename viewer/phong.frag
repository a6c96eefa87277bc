#version 300 es
// viewer/phong.frag: THE reflection model of SPEC §1 for WebGL2, a term-for-term port of
// crates/phong/src/shading/phong.rs (same names, same order); the two change in the same commit.
// The block between "#region model" and "#endregion model" is also pasted into phong.vert
// (Gouraud lights the vertices with it), so the model exists once in GLSL too.
//
//   I = Ia·ka·Ca + Σ_i Ip_i·f_att_i·( kd·Cd·max(L_i·n, 0) + ks·Cs·spec_i )
//   spec_i = max(V·R_i, 0)^shininess  if L_i·n > 0, else 0      R_i = 2(L_i·n)n − L_i
//
// Blinn-Phong replaces max(V·R, 0) by max(n·H, 0), H = normalize(L + V). The ambient term is
// never attenuated. 0^0 is 1. Output: round(255·clamp(I)) (linear unless the scene says srgb).
// Shadows (SPEC §7): each light's diffuse and specular times its visibility from the shadow maps
// (shadow_visibility: the bias rule and the filter of crates/phong/src/shadow/lookup.rs), taken
// at the fragment's own point in every shading: flat and Gouraud light where they always do (the
// centroid, the corners) and weigh each light's share there by the fragment's visibility.
precision highp float;
precision highp int;

// #region model
const int MAX_LIGHTS = 8;
// LightKind
const int POINT = 0;
const int DIRECTIONAL = 1;
const int SPOT = 2;
// Attenuation
const int WINDOW = 0;
const int INVERSE_SQUARE = 1;
const int QUADRATIC = 2;
const int NONE = 3;
// SpecularModel
const int PHONG_LOBE = 0;
const int BLINN_LOBE = 1;
// The image shown (the CPU renderer's Aov)
const int VIEW_FINAL = 0;
const int VIEW_AMBIENT = 1;
const int VIEW_DIFFUSE = 2;
const int VIEW_SPECULAR = 3;
const int VIEW_UNLIT = 4;
const int VIEW_NORMAL = 5;
const int VIEW_DEPTH = 6;
const int VIEW_SHADOW = 7;
const int VIEW_DEPTH_LINEAR = 8;
// Shading
const int FLAT = 0;
const int GOURAUD = 1;
const int PHONG = 2;

/// A surface's reflection coefficients and colours (linear RGB).
struct Material {
  vec3 color;          // Cd
  vec3 ambient_color;  // Ca
  vec3 specular_color; // Cs
  float ka;
  float kd;
  float ks;
  float shininess;
};

/// A light source: its geometry (LightKind), attenuation, and Ip = colour × intensity.
struct Light {
  int kind;
  vec3 position;
  vec3 direction;      // unit length, the way the light travels
  float cos_inner;
  float cos_outer;
  int attenuation;
  float radius;        // Window
  float constant;      // Quadratic
  float linear;
  float quadratic;
  vec3 radiance;       // Ip
};

/// The three terms of the model at one point, each an RGB colour before clamping.
struct Terms {
  vec3 ambient;
  vec3 diffuse;
  vec3 specular;
};

uniform Material u_material;
uniform Light u_lights[MAX_LIGHTS];
uniform int u_light_count;
uniform vec3 u_ambient;   // Ia
uniform int u_specular;   // SpecularModel
uniform vec3 u_eye;       // world-space eye (a local viewer)
uniform int u_view;
uniform int u_shading;
uniform bool u_ambient_textured;  // Ca follows Cd, so the texture multiplies it too

/// glam's normalize_or_zero: v·(1/|v|), or 0 when that is not finite.
vec3 normalize_or_zero(vec3 v) {
  float rcp = 1.0 / length(v);
  return (isinf(rcp) || isnan(rcp) || rcp <= 0.0) ? vec3(0.0) : v * rcp;
}

/// The final colour I: the sum of the three terms.
vec3 total(Terms t) {
  return t.ambient + t.diffuse + t.specular;
}

/// f_att(d).
float factor(Light light, float d) {
  if (light.attenuation == WINDOW) {
    float x = d / light.radius;
    return max(1.0 - x * x, 0.0);
  }
  if (light.attenuation == INVERSE_SQUARE) return 1.0 / (d * d);
  if (light.attenuation == QUADRATIC) {
    return 1.0 / (light.constant + light.linear * d + light.quadratic * d * d);
  }
  return 1.0;
}

/// R = 2(L·n)n − L: the light direction mirrored about the normal.
vec3 reflect_about(vec3 to_light, vec3 normal) {
  return 2.0 * dot(to_light, normal) * normal - to_light;
}

/// A spot light's cone factor: 1 inside the inner cone, 0 outside the outer one,
/// smoothstep(cos_outer, cos_inner, cos_t) between.
float spot_factor(float cos_t, float cos_inner, float cos_outer) {
  if (cos_t >= cos_inner) return 1.0;
  if (cos_t <= cos_outer) return 0.0;
  float t = clamp((cos_t - cos_outer) / (cos_inner - cos_outer), 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}

/// x^n with 0^0 = 1 and no NaN for x = 0.
float pow_spec(float x, float n) {
  return n == 0.0 ? 1.0 : pow(x, n);
}

/// The unit vector to the light and the light's f_att × cone factor at p.
void incident(Light light, vec3 p, out vec3 to_light, out float f_att) {
  if (light.kind == DIRECTIONAL) {
    to_light = -light.direction;
    f_att = 1.0;
    return;
  }
  vec3 offset = light.position - p;
  float d = length(offset);
  to_light = normalize_or_zero(offset);
  f_att = factor(light, d);
  if (light.kind == SPOT) {
    float cone = spot_factor(dot(-to_light, light.direction), light.cos_inner, light.cos_outer);
    f_att = f_att * cone;
  }
}

// Shadow maps (SPEC §7, "map"): a port of crates/phong/src/shadow/lookup.rs, reading the maps
// viewer/shadow.js draws where projection.rs places them. For a point p on a face of unit
// normal n (turned to the light), L the unit direction to the light, cos θ = n·L (held at least
// sin 2°) and w the world size of one texel at p:
//   p' = p + n·w·sin θ  (normal offset),   q = p' + L·w·(SLOPE_BIAS·tan θ + CONSTANT_BIAS),
// then q's texel and window depth in the map; a texel whose depth is less than q's shadows it.
// "hard" compares the texel containing q; "pcf" is the mean of nine bilinear comparisons
// around q, one weighted sum over 4×4 texels with separable weights [1 − f, 1, 1, f] / 3.
const int MAX_SHADOW_MAPS = 48;     // MAX_LIGHTS lights, each at most a cube's six faces
// ShadowFilter
const int HARD = 0;
const int PCF = 1;
const float SLOPE_BIAS = 3.0;       // depth bias per unit of tan θ, in texels
const float CONSTANT_BIAS = 0.5;    // depth bias of a surface facing the light, in texels
const float MIN_COS = 0.034899496;  // cos θ ≥ sin 2°: the bias stays finite at grazing light
// Each cube face's axis, in projection.rs's order (+x, −x, +y, −y, +z, −z).
const vec3 CUBE_AXES[6] = vec3[6](vec3(1.0, 0.0, 0.0), vec3(-1.0, 0.0, 0.0), vec3(0.0, 1.0, 0.0),
  vec3(0.0, -1.0, 0.0), vec3(0.0, 0.0, 1.0), vec3(0.0, 0.0, -1.0));

uniform bool u_shadows;                     // this frame has shadow maps
uniform highp sampler2DArray u_shadow_maps; // window depths, one layer per map, row 0 at the top
uniform int u_shadow_size;                  // texels per side of every map
uniform int u_shadow_filter;                // ShadowFilter
uniform int u_shadow_layer[MAX_LIGHTS];     // light i's first map; −1: it casts no shadow
uniform bool u_shadow_cube[MAX_LIGHTS];     // its maps are six cube faces about its position
uniform float u_shadow_texel[MAX_LIGHTS];   // directional: a texel's world size; perspective:
                                            // 2·tan(half field of view) / size
layout(std140) uniform ShadowMaps {
  mat4 u_map_clip_from_world[MAX_SHADOW_MAPS];  // each map's world → clip (OpenGL conventions)
};

/// The cube face (index into CUBE_AXES) that sees the direction d: its largest component, ties
/// to x before y before z.
int cube_face(vec3 d) {
  vec3 a = abs(d);
  if (a.x >= a.y && a.x >= a.z) return d.x >= 0.0 ? 0 : 1;
  if (a.y >= a.z) return d.y >= 0.0 ? 2 : 3;
  return d.z >= 0.0 ? 4 : 5;
}

/// The depth at texel (x, y) of map `layer`, each clamped to the map (DepthMap::at).
float map_depth(int layer, int x, int y) {
  int last = u_shadow_size - 1;
  return texelFetch(u_shadow_maps, ivec3(clamp(x, 0, last), clamp(y, 0, last), layer), 0).r;
}

/// ⌊x⌋ of a texel coordinate, held within two texels of the map (map_depth clamps it further;
/// int() of a value far outside is undefined).
float texel_floor(float x) {
  return floor(clamp(x, -2.0, float(u_shadow_size) + 2.0));
}

/// The 3×3 bilinear comparisons around window position `at` (x, y in texels, z the depth),
/// as one 4×4 weighted sum (lookup.rs's pcf).
float pcf(int layer, vec3 at) {
  vec2 f = vec2(at.x - 0.5, at.y - 0.5);
  vec2 b = vec2(texel_floor(f.x), texel_floor(f.y));
  vec2 t = f - b;
  float wx[4] = float[4](1.0 - t.x, 1.0, 1.0, t.x);
  float wy[4] = float[4](1.0 - t.y, 1.0, 1.0, t.y);
  int x0 = int(b.x) - 1;
  int y0 = int(b.y) - 1;
  float sum = 0.0;
  for (int j = 0; j < 4; j++) {
    float row = 0.0;
    for (int i = 0; i < 4; i++) row += map_depth(layer, x0 + i, y0 + j) >= at.z ? wx[i] : 0.0;
    sum += wy[j] * row;
  }
  return sum / 9.0;
}

/// The visibility in [0, 1] of light i, arriving from the unit direction to_light, at p on a
/// face of unit geometric normal `face` (LightMaps::visibility).
float shadow_visibility(int i, vec3 p, vec3 face, vec3 to_light) {
  float cos_theta = dot(face, to_light);
  vec3 n = cos_theta >= 0.0 ? face : -face;
  cos_theta = clamp(abs(cos_theta), MIN_COS, 1.0);
  float sin_theta = sqrt(max(1.0 - cos_theta * cos_theta, 0.0));
  float tan_theta = sin_theta / cos_theta;
  int layer = u_shadow_layer[i];
  // The footprint: constant for an orthographic map; per_distance · r² / d at distance r from
  // the light and depth d along the map's axis for a perspective one.
  float w = u_shadow_texel[i];
  if (u_lights[i].kind != DIRECTIONAL) {
    vec3 to_p = p - u_lights[i].position;
    vec3 forward = u_lights[i].direction;
    if (u_shadow_cube[i]) {
      int f = cube_face(to_p);
      layer += f;
      forward = CUBE_AXES[f];
    }
    w = u_shadow_texel[i] * dot(to_p, to_p) / max(dot(to_p, forward), 1e-6);
  }
  vec3 offset = p + n * (w * sin_theta);
  vec3 q = offset + to_light * (w * (SLOPE_BIAS * tan_theta + CONSTANT_BIAS));
  vec4 clip = u_map_clip_from_world[layer] * vec4(q, 1.0);
  vec3 ndc = clip.xyz / clip.w;
  float s = float(u_shadow_size);
  vec3 at = vec3((ndc.x + 1.0) * 0.5 * s, (1.0 - ndc.y) * 0.5 * s, 0.5 * ndc.z + 0.5);
  if (u_shadow_filter == HARD) {
    return map_depth(layer, int(texel_floor(at.x)), int(texel_floor(at.y))) >= at.z ? 1.0 : 0.0;
  }
  return pcf(layer, at);
}

/// Whether a light arriving from `to_light` with `f_att` (× cone) reaches a surface of unit
/// normal n (phong.rs's can_light): f_att finite and positive, L·n > 0. A light exactly at the
/// point has no direction (and 1/d² is infinite): it adds nothing.
bool can_light(float f_att, vec3 to_light, vec3 n) {
  return !(isnan(f_att) || f_att <= 0.0 || isinf(f_att) || to_light == vec3(0.0))
    && dot(n, to_light) > 0.0;
}

/// `Ia·ka·Ca`: the ambient term, which no light and no shadow changes (u_ambient is Ia, colour ×
/// intensity).
vec3 ambient_term() {
  return u_ambient * u_material.ka * u_material.ambient_color;
}

/// One light's diffuse and specular at a point.
struct LightShare {
  vec3 diffuse;   // Ip·f_att·kd·Cd·(L·n), times the visibility it was computed with
  vec3 specular;  // Ip·f_att·ks·Cs·spec, times the visibility it was computed with
};

/// Light i's share at p_world (unit normal n; to_eye the unit direction to the eye) seen with
/// visibility `seen`; zero where it cannot light the point or is not seen (phong.rs's
/// shade_each, for one light).
LightShare light_share(int i, vec3 p_world, vec3 n, vec3 to_eye, float seen) {
  LightShare share = LightShare(vec3(0.0), vec3(0.0));
  vec3 to_light;
  float f_att;
  incident(u_lights[i], p_world, to_light, f_att);
  if (!can_light(f_att, to_light, n) || seen <= 0.0) return share;
  float n_dot_l = dot(n, to_light);
  float lobe = u_specular == BLINN_LOBE
    ? dot(n, normalize_or_zero(to_light + to_eye))
    : dot(reflect_about(to_light, n), to_eye);
  float spec = pow_spec(max(lobe, 0.0), u_material.shininess);
  vec3 energy = u_lights[i].radiance * (f_att * seen);
  share.diffuse = energy * (u_material.kd * n_dot_l) * u_material.color;
  share.specular = energy * (u_material.ks * spec) * u_material.specular_color;
  return share;
}

/// A running mean of visibilities (the `shadow` value), 1 when empty.
struct MeanVisibility {
  float sum;
  int count;
};

float mean_value(MeanVisibility mean) {
  return mean.count == 0 ? 1.0 : mean.sum / float(mean.count);
}

/// Light i's visibility at p (unit shading normal n, on a face of unit geometric normal
/// `face`), as shadow/mod.rs's visibility_of takes it: for a light that casts shadows and can
/// light p, its shadow-map lookup, which also enters `mean`; 1 for any other light.
float visibility_at(int i, vec3 p, vec3 n, vec3 face, inout MeanVisibility mean) {
  if (!u_shadows || u_shadow_layer[i] < 0) return 1.0;
  vec3 to_light;
  float f_att;
  incident(u_lights[i], p, to_light, f_att);
  if (!can_light(f_att, to_light, n)) return 1.0;
  float seen = shadow_visibility(i, p, face, to_light);
  mean.sum += seen;
  mean.count++;
  return seen;
}

/// Where the model is evaluated for a fragment (SPEC §2): `count` points, point k at p[k] with
/// unit normal n[k] and its result weighted by weight[k]. Phong: the fragment's own point;
/// flat: the triangle's centroid; Gouraud under shadows: the triangle's three corners, weighted
/// by the fragment's barycentrics.
struct LitPoints {
  int count;
  vec3 p[3];
  vec3 n[3];
  float weight[3];
};

/// The one point p with unit normal n, weight 1 (the other entries are not read).
LitPoints lit_at(vec3 p, vec3 n) {
  return LitPoints(1, vec3[3](p, p, p), vec3[3](n, n, n), float[3](1.0, 0.0, 0.0));
}

/// The model's terms for a fragment at p (unit shading normal `normal`, on a face of unit
/// geometric normal `face`), evaluated at `lit`: ambient once, then each light's share at each
/// lit point, weighted, times the light's visibility at p itself, since visibility is per pixel
/// in every shading (SPEC §7) though flat and Gouraud light elsewhere. `shadow` is p's shadow
/// value. With `lit` at p this is shadow/mod.rs's shade_point; at the centroid flat.rs's
/// pixel_sample; at the corners gouraud.rs's sample_with_bary (the interpolated shares weighed by
/// the visibilities; the ambient term is the same at every corner).
Terms shade_lit(LitPoints lit, vec3 p, vec3 normal, vec3 face, out float shadow) {
  vec3 to_eye[3];
  for (int k = 0; k < 3; k++) to_eye[k] = normalize_or_zero(u_eye - lit.p[k]);
  Terms terms = Terms(ambient_term(), vec3(0.0), vec3(0.0));
  MeanVisibility mean = MeanVisibility(0.0, 0);
  for (int i = 0; i < MAX_LIGHTS; i++) {
    if (i >= u_light_count) break;
    float seen = visibility_at(i, p, normal, face, mean);
    for (int k = 0; k < 3; k++) {
      if (k >= lit.count) break;
      LightShare share = light_share(i, lit.p[k], lit.n[k], to_eye[k], seen);
      terms.diffuse += lit.weight[k] * share.diffuse;
      terms.specular += lit.weight[k] * share.specular;
    }
  }
  shadow = mean_value(mean);
  return terms;
}

/// The model at one point of a surface of unit geometric normal `face`, each light seen with
/// its visibility there (shadow/mod.rs's shade_point); `shadow` is the point's shadow value.
Terms shade(vec3 p_world, vec3 normal, vec3 face, out float shadow) {
  return shade_lit(lit_at(p_world, normal), p_world, normal, face, shadow);
}

/// The term the view shows (the final colour for the views that are not a term).
vec3 select_term(Terms t) {
  if (u_view == VIEW_AMBIENT) return t.ambient;
  if (u_view == VIEW_DIFFUSE) return t.diffuse;
  if (u_view == VIEW_SPECULAR) return t.specular;
  return total(t);
}

/// The terms with the texture's filtered value `texel` applied: it multiplies Cd, and Ca where
/// Ca follows Cd (SPEC §6), so the diffuse term and maybe the ambient one.
Terms textured_terms(Terms t, vec3 texel) {
  return Terms(u_ambient_textured ? t.ambient * texel : t.ambient, t.diffuse * texel, t.specular);
}

/// The term the view shows split into the part a texture multiplies (diffuse, and ambient
/// where Ca follows Cd: SPEC §6) and the rest; `textured · texel + rest` is the term of the
/// textured material, the model being linear in Cd and Ca.
void split_term(Terms t, out vec3 textured, out vec3 rest) {
  vec3 a_tex = u_ambient_textured ? t.ambient : vec3(0.0);
  vec3 a_rest = u_ambient_textured ? vec3(0.0) : t.ambient;
  if (u_view == VIEW_AMBIENT) { textured = a_tex; rest = a_rest; return; }
  if (u_view == VIEW_DIFFUSE) { textured = t.diffuse; rest = vec3(0.0); return; }
  if (u_view == VIEW_SPECULAR) { textured = vec3(0.0); rest = t.specular; return; }
  textured = total(Terms(a_tex, t.diffuse, vec3(0.0)));
  rest = total(Terms(a_rest, vec3(0.0), t.specular));
}
// #endregion model

uniform bool u_srgb;
uniform bool u_textured;
uniform sampler2D u_texture;  // the diffuse texture, mipmapped, trilinear (SPEC §6)

in vec3 v_p_world;
in vec3 v_normal;
in vec2 v_uv;
in vec3 v_front;              // Gouraud: the vertex colours lit with n (textured part, rest) ...
in vec3 v_front_rest;
in vec3 v_back;               // ... and with −n
in vec3 v_back_rest;
flat in vec3 v_centroid;      // flat: the triangle's centroid ...
flat in vec3 v_face_normal;   // ... and geometric face normal (world space; Phong and Gouraud
                              // with shadows too: the shadow lookup's face)
flat in int v_triangle;       // Gouraud with shadows: the triangle drawn (an index into
                              // u_corners) ...
in vec3 v_bary;               // ... and the fragment's perspective-correct barycentrics in it
out vec4 frag_color;

// Gouraud with shadows: each triangle's three corners, object space, as RGB32F texels
// CORNER_TEXELS_PER_ROW a row: triangle t's positions are texels 6t, 6t + 1, 6t + 2 and its
// vertex normals the next three (gl.js's cornerTexture).
const int CORNER_TEXELS_PER_ROW = 2048;
uniform highp sampler2D u_corners;
uniform mat4 u_world_from_object;   // as phong.vert places the vertices
uniform mat3 u_normal_from_object;

/// Texel `i` of u_corners.
vec3 corner_texel(int i) {
  return texelFetch(u_corners, ivec2(i % CORNER_TEXELS_PER_ROW, i / CORNER_TEXELS_PER_ROW), 0).rgb;
}

/// Gouraud's lit points under shadows: the corners of `triangle` with their vertex normals ×
/// `side`, weighted by the fragment's barycentrics b.
LitPoints triangle_corners(int triangle, vec3 b, float side) {
  LitPoints lit;
  lit.count = 3;
  for (int k = 0; k < 3; k++) {
    lit.p[k] = (u_world_from_object * vec4(corner_texel(6 * triangle + k), 1.0)).xyz;
    lit.n[k] = normalize_or_zero(u_normal_from_object * corner_texel(6 * triangle + 3 + k)) * side;
    lit.weight[k] = b[k];
  }
  return lit;
}

/// The sRGB transfer function (IEC 61966-2-1), as target.rs's srgb_encode.
float srgb_encode(float c) {
  return c <= 0.0031308 ? 12.92 * c : 1.055 * pow(c, 1.0 / 2.4) - 0.055;
}

uniform vec2 u_depth_range;  // the camera's near and far planes
uniform float u_exposure;    // the factor a term image is shown at (1: as the CPU writes it)

/// The distance along the view axis of window depth `z`, from the near plane (0) to the far
/// plane (1), as target.rs's linear_depth: z_ndc = 2z − 1, d = 2nf / (f + n − z_ndc·(f − n)).
float linear_depth(float z) {
  float n = u_depth_range.x;
  float f = u_depth_range.y;
  float d = 2.0 * n * f / (f + n - (2.0 * z - 1.0) * (f - n));
  return clamp((d - n) / (f - n), 0.0, 1.0);
}

void main() {
  if (u_view == VIEW_DEPTH || u_view == VIEW_DEPTH_LINEAR) {
    float z = u_view == VIEW_DEPTH ? gl_FragCoord.z : linear_depth(gl_FragCoord.z);
    frag_color = vec4(vec3(z), 1.0);
    return;
  }
  // Two-sided lighting: a back-facing fragment uses −n.
  float side = gl_FrontFacing ? 1.0 : -1.0;
  vec3 normal = u_shading == FLAT ? v_face_normal * side : normalize_or_zero(v_normal) * side;
  // Sampled here, outside any branch, so its derivatives (the mip level) are defined.
  vec3 texel = u_textured ? texture(u_texture, v_uv).rgb : vec3(1.0);
  vec3 c;
  float shadow = 1.0;
  if (u_view == VIEW_NORMAL) {
    c = normal * 0.5 + 0.5;
  } else if (u_view == VIEW_UNLIT) {
    c = u_material.color * texel;
  } else if (u_shading == GOURAUD && !u_shadows) {
    // The vertex colours, interpolated; every visibility is 1.
    c = gl_FrontFacing ? v_front * texel + v_front_rest : v_back * texel + v_back_rest;
  } else {
    // One call for every shading, lit where the shading says and each light weighed by its
    // visibility at this fragment: SwiftShader's frame time grows with every branch the shader
    // has, taken or not (measured), so the shadow lookups are written once.
    LitPoints lit = lit_at(v_p_world, normal);
    if (u_shading == FLAT) lit = lit_at(v_centroid, normal);
    if (u_shading == GOURAUD) lit = triangle_corners(v_triangle, v_bary, side);
    c = select_term(textured_terms(shade_lit(lit, v_p_world, normal, v_face_normal, shadow), texel));
  }
  if (u_view == VIEW_SHADOW) {
    // A visibility, not a colour: never sRGB-encoded (target.rs).
    frag_color = vec4(vec3(shadow), 1.0);
    return;
  }
  // Term images may be brightened (u_exposure is 1 for every other image).
  c = clamp(c * u_exposure, 0.0, 1.0);
  if (u_srgb) c = vec3(srgb_encode(c.r), srgb_encode(c.g), srgb_encode(c.b));
  frag_color = vec4(c, 1.0);
}
