#version 300 es
// viewer/phong.vert: places the vertices and, for Gouraud shading, evaluates the reflection
// model of crates/phong/src/shading/phong.rs at each vertex, front (n) and back (−n) as
// render.rs's light_vertices does. The model itself is phong.frag's "model" region, pasted in
// where the line below says so (by gl.js), so the GLSL port exists once.
precision highp float;
precision highp int;

#include "phong.frag" model

uniform mat4 u_world_from_object;
uniform mat3 u_normal_from_object;  // inverse transpose of the upper 3×3
uniform mat4 u_clip_from_world;

in vec3 a_position;      // object space
in vec3 a_normal;        // object space
in vec3 a_centroid;      // flat: world-space centroid of the triangle
in vec3 a_face_normal;   // flat, and Phong with shadows: world-space unit face normal
in vec2 a_uv;            // texture coordinates

out vec3 v_p_world;
out vec3 v_normal;
out vec2 v_uv;
out vec3 v_front;        // Gouraud: the part of the lit colour the texture multiplies ...
out vec3 v_front_rest;   // ... and the rest (SPEC §6), lit with n
out vec3 v_back;
out vec3 v_back_rest;    // the same lit with −n
out float v_shadow_front; // the vertex's shadow value lit with n ...
out float v_shadow_back;  // ... and with −n
flat out vec3 v_centroid;
flat out vec3 v_face_normal;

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
  v_shadow_front = 1.0;
  v_shadow_back = 1.0;
  if (u_shading == GOURAUD) {
    // Each light's visibility is taken at the vertex, the lookup leaving along the vertex
    // normal (gouraud.rs's light_vertices: a vertex has no one face).
    split_term(shade(p_world, normal, normal, u_eye, v_shadow_front), v_front, v_front_rest);
    split_term(shade(p_world, -normal, normal, u_eye, v_shadow_back), v_back, v_back_rest);
  }
  gl_Position = u_clip_from_world * vec4(p_world, 1.0);
}
