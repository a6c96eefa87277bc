// gizmos.js: the light gizmos (gizmoshapes.js), drawn over the canvas after each frame is shown
// (gl.js's present), never into the frame's image: what is read back, compared with the CPU and
// saved stays the image alone. Lines in each light's gizmo colour with a dark rim (the lines
// drawn first a pixel off each way in near-black), so they show on light and dark images alike.
// No depth test: a gizmo is drawn whole over whatever is in front of it, because its handles
// are grabbed wherever they are on screen (gizmodrag.js picks by projected position alone); a
// light inside or behind an object stays visible and reachable.

import { clipFromWorld } from './camera.js';
import { gizmoColour, lightSegments } from './gizmoshapes.js';

const VERT = `#version 300 es
in vec3 a_position;   // world space
in vec2 a_offset;     // image pixels, x right, y down
in vec3 a_color;
uniform mat4 u_clip_from_world;
uniform vec2 u_ndc_per_pixel;
uniform vec2 u_shift;  // image pixels, the dark rim's offset
out vec3 v_color;
void main() {
  vec4 clip = u_clip_from_world * vec4(a_position, 1.0);
  vec2 offset = (a_offset + u_shift) * vec2(1.0, -1.0);
  clip.xy += offset * u_ndc_per_pixel * clip.w;
  gl_Position = clip;
  v_color = a_color;
}`;
const FRAG = `#version 300 es
precision mediump float;
in vec3 v_color;
uniform bool u_rim;
out vec4 frag_color;
void main() { frag_color = vec4(u_rim ? vec3(0.04) : v_color, 1.0); }`;

/** Floats a vertex: position 3, offset 2, colour 3. */
const STRIDE = 8;
const RIM = [[1, 0], [-1, 0], [0, 1], [0, -1]];

export class GizmoLayer {
  constructor(gl, compile) {
    this.gl = gl;
    const program = gl.createProgram();
    gl.attachShader(program, compile(gl.VERTEX_SHADER, VERT));
    gl.attachShader(program, compile(gl.FRAGMENT_SHADER, FRAG));
    gl.bindAttribLocation(program, 0, 'a_position');
    gl.bindAttribLocation(program, 1, 'a_offset');
    gl.bindAttribLocation(program, 2, 'a_color');
    gl.linkProgram(program);
    this.program = program;
    this.buffer = gl.createBuffer();
    this.loc = (name) => gl.getUniformLocation(program, name);
  }

  /** Draws the gizmos of every light of `scene` over the canvas (the default framebuffer),
   * marks sized for a canvas shown `cssWidth` CSS pixels wide. */
  draw(scene, canvas, cssWidth) {
    const gl = this.gl;
    const pixelsPerCss = cssWidth > 0 ? canvas.width / cssWidth : 1;
    const vertices = [];
    for (const l of scene.lights) {
      const colour = gizmoColour(l);
      for (const pair of lightSegments(l, scene.camera)) {
        for (const { p, o } of pair) vertices.push(...p, o[0] * pixelsPerCss, o[1] * pixelsPerCss, ...colour);
      }
    }
    if (vertices.length === 0) return;
    gl.bindFramebuffer(gl.FRAMEBUFFER, null);
    gl.viewport(0, 0, canvas.width, canvas.height);
    gl.disable(gl.SCISSOR_TEST);
    gl.disable(gl.DEPTH_TEST);
    gl.useProgram(this.program);
    gl.uniformMatrix4fv(this.loc('u_clip_from_world'), false, Float32Array.from(clipFromWorld(scene.camera, canvas.width / canvas.height)));
    gl.uniform2f(this.loc('u_ndc_per_pixel'), 2 / canvas.width, 2 / canvas.height);
    gl.bindBuffer(gl.ARRAY_BUFFER, this.buffer);
    gl.bufferData(gl.ARRAY_BUFFER, new Float32Array(vertices), gl.STREAM_DRAW);
    const attribs = [[0, 3, 0], [1, 2, 3], [2, 3, 5]];
    for (const [index, size, first] of attribs) {
      gl.enableVertexAttribArray(index);
      gl.vertexAttribPointer(index, size, gl.FLOAT, false, STRIDE * 4, first * 4);
    }
    const count = vertices.length / STRIDE;
    gl.uniform1i(this.loc('u_rim'), 1);
    for (const [x, y] of RIM) {
      gl.uniform2f(this.loc('u_shift'), x, y);
      gl.drawArrays(gl.LINES, 0, count);
    }
    gl.uniform1i(this.loc('u_rim'), 0);
    gl.uniform2f(this.loc('u_shift'), 0, 0);
    gl.drawArrays(gl.LINES, 0, count);
    // The other programs enable the arrays they read; these must not stay enabled for them.
    for (const [index] of attribs.slice(1)) gl.disableVertexAttribArray(index);
    gl.enable(gl.DEPTH_TEST);
  }
}
