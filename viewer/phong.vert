#version 300 es
// viewer/phong.vert: places the vertices and, for Gouraud shading without shadows, evaluates the
// reflection model of crates/phong/src/shading/phong.rs at each vertex, front (n) and back (−n)
// as gouraud.rs's light_vertices does. (With shadows each light's share is weighed by the
// fragment's own visibility, so phong.frag lights the triangle's corners per fragment.) The
// model itself is phong.frag's "model" region, pasted in where the line below says so (by
// gl.js), so the GLSL port exists once.
precision highp float;
precision highp int;

#include "phong.frag" model

uniform mat4 u_world_from_object;
uniform mat3 u_normal_from_object;  // inverse transpose of the upper 3×3
uniform mat4 u_clip_from_world;

in vec3 a_position;      // object space
in vec3 a_normal;        // object space
in vec3 a_centroid;      // flat: world-space centroid of the triangle
in vec3 a_face_normal;   // flat, and Phong and Gouraud with shadows: world-space unit face normal
in vec2 a_uv;            // texture coordinates

out vec3 v_p_world;
out vec3 v_normal;
out vec2 v_uv;
out vec3 v_front;        // Gouraud: the part of the lit colour the texture multiplies ...
out vec3 v_front_rest;   // ... and the rest (SPEC §6), lit with n
out vec3 v_back;
out vec3 v_back_rest;    // the same lit with −n
flat out vec3 v_centroid;
flat out vec3 v_face_normal;
// Gouraud with shadows, drawn one vertex per triangle corner: the triangle (its corners are
// texels of phong.frag's u_corners) and the fragment's barycentrics in it, perspective-correct.
flat out int v_triangle;
out vec3 v_bary;

void main() {
  vec3 p_world = (u_world_from_object * vec4(a_position, 1.0)).xyz;
  vec3 normal = normalize_or_zero(u_normal_from_object * a_normal);
  v_p_world = p_world;
  v_normal = normal;
  v_centroid = a_centroid;
  v_face_normal = a_face_normal;
  v_uv = a_uv;
  v_front = vec3(0.0);
  v_front_rest = vec3(0.0);
  v_back = vec3(0.0);
  v_back_rest = vec3(0.0);
  // Corner k of triangle t is vertex 3t + k (drawArrays counts from `first`, a whole triangle).
  v_triangle = gl_VertexID / 3;
  v_bary = vec3(equal(ivec3(gl_VertexID % 3), ivec3(0, 1, 2)));
  if (u_shading == GOURAUD && !u_shadows) {
    // Without shadows every visibility is 1 and the shadow value 1: the lit colours can be
    // interpolated whole.
    float shadow;
    split_term(shade(p_world, normal, normal, shadow), v_front, v_front_rest);
    split_term(shade(p_world, -normal, normal, shadow), v_back, v_back_rest);
  }
  gl_Position = u_clip_from_world * vec4(p_world, 1.0);
}
