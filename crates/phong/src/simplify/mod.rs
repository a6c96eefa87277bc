//! Mesh simplification by iterative edge collapse with quadric error metrics: Michael Garland and
//! Paul S. Heckbert, "Surface Simplification Using Quadric Error Metrics", SIGGRAPH 1997.
//!
//! 1. Vertices with bit-identical positions are welded (so UV seams do not read as holes) and
//!    degenerate triangles dropped.
//! 2. Each vertex gets the quadric of its faces' planes, weighted by face area, plus penalty
//!    planes perpendicular to its boundary edges (weighted by edge length squared).
//! 3. Each edge is costed at its optimal point (the 3×3 solve of `quadric.rs`, in `f64`, with a
//!    condition check; otherwise the best point on the edge) and the cheapest valid collapses
//!    are performed (`collapse.rs`) in passes (`passes.rs`): each pass costs the edges that
//!    changed, sorts, and performs the cheapest collapses whose ends no other collapse of the
//!    pass touched, up to a limit that follows the target, until the triangle target is met
//!    (in parallel blocks of vertices; faces and adjacency are rebuilt between passes). The
//!    priority adds a tiny edge-length term to the quadric error, and collapses that would
//!    leave slivers wait for a pass whose limit covers their raised priority.
//! 4. A collapse is rejected when it would break the link condition (non-manifold result), join
//!    two boundary vertices through the interior, or flip or degenerate a surviving face; with
//!    `lock_boundary` boundary vertices neither move nor disappear.
//!
//! The result is deterministic: the same input gives the same output bytes, for any number of
//! threads (sorting is stable; the parallel steps map in a fixed order, and the blocks of
//! collapses are cut by the data alone).
//!
//! ```
//! use phong::simplify::{SimplifyOptions, simplify};
//! let sphere = phong::mesh::shapes::sphere(32);
//! let opts = SimplifyOptions { target_triangles: 200, max_error: None, lock_boundary: false };
//! let out = simplify(&sphere, &opts);
//! assert!(out.triangles_after <= 200 && out.triangles_after >= 198);
//! ```

mod boundary;
mod collapse;
pub mod error;
mod parallel;
mod passes;
mod plan;
mod quadric;
mod sort;
mod topology;

#[cfg(test)]
mod tests;

pub use topology::{ManifoldReport, manifold_report};

use crate::mesh::Mesh;
use boundary::boundary_penalty;
use collapse::State;
use glam::Vec3;
use parallel::{MIN_TASK, with_spinner};
use quadric::{Quadric, dvec};
use rayon::prelude::*;
use topology::Adjacency;

/// What to simplify to.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SimplifyOptions {
    /// Stop once the mesh has at most this many triangles.
    pub target_triangles: usize,
    /// Never perform a collapse whose error (the root mean squared distance to the planes merged
    /// into the vertex) exceeds this fraction of the bounding-box diagonal.
    pub max_error: Option<f32>,
    /// Boundary vertices neither move nor disappear (so the outline is kept bit for bit).
    pub lock_boundary: bool,
}

/// The simplified mesh and what happened.
#[derive(Clone, Debug, PartialEq)]
pub struct SimplifyResult {
    /// The simplified mesh, with no normals (renderers recompute area-weighted ones).
    pub mesh: Mesh,
    /// True when the target was not reached because further collapses exceeded `max_error`.
    pub stopped_by_error: bool,
    /// Triangles in the input.
    pub triangles_before: usize,
    /// Triangles in the output.
    pub triangles_after: usize,
    /// The largest error of a performed collapse, relative to the bounding-box diagonal.
    pub max_collapse_error: f32,
}

/// Simplifies `mesh` to at most `opts.target_triangles` triangles (see the module docs).
pub fn simplify(mesh: &Mesh, opts: &SimplifyOptions) -> SimplifyResult {
    with_spinner(|| simplify_here(mesh, opts))
}

fn simplify_here(mesh: &Mesh, opts: &SimplifyOptions) -> SimplifyResult {
    let diag = f64::from(bbox_diagonal(&mesh.positions)).max(f64::MIN_POSITIVE);
    let mut state = prepare(mesh, opts.lock_boundary);
    let max_error = opts.max_error.map(|e| f64::from(e) * diag);
    let outcome = passes::run(&mut state, opts.target_triangles, max_error);
    let triangles_before = mesh.indices.len();
    let out = compact(&state, mesh);
    SimplifyResult {
        stopped_by_error: outcome.skipped_for_error && out.indices.len() > opts.target_triangles,
        triangles_before,
        triangles_after: out.indices.len(),
        max_collapse_error: (outcome.worst_error / diag) as f32,
        mesh: out,
    }
}

/// The length of the diagonal of the axis-aligned bounding box of `points` (0 when empty).
pub fn bbox_diagonal(points: &[Vec3]) -> f32 {
    if points.is_empty() {
        return 0.0;
    }
    let (lo, hi) = points.iter().fold((points[0], points[0]), |(lo, hi), &p| {
        (lo.min(p), hi.max(p))
    });
    (hi - lo).length()
}

/// Welds, builds the adjacency, the quadrics and the boundary flags.
fn prepare(mesh: &Mesh, lock_boundary: bool) -> State {
    let topology::Welded {
        positions: pos,
        faces,
        face_source,
        vertex_of,
    } = topology::weld_in_morton_order(mesh);
    let adj = Adjacency::build(pos.len(), &faces);
    // Each face's plane, and its input normal for the flip test.
    let (planes, normal0): (Vec<Plane>, Vec<[i8; 3]>) = faces
        .par_iter()
        .with_min_len(MIN_TASK)
        .map(|t| {
            let p = t.map(|i| pos[i as usize]);
            let normal = collapse::pack_direction((p[1] - p[0]).cross(p[2] - p[0]));
            (face_plane(p), normal)
        })
        .unzip();
    // Each vertex sums its faces' planes in face order (its adjacency list's), then its
    // boundary penalty.
    let (quad, boundary): (Vec<Quadric>, Vec<bool>) = (0..pos.len() as u32)
        .into_par_iter()
        .with_min_len(MIN_TASK)
        .map(|v| {
            let mut q = Quadric::default();
            let at = dvec(pos[v as usize]);
            for &f in adj.faces(v) {
                let p = &planes[f as usize];
                let n = dvec(Vec3::from_array(p.n));
                q += Quadric::from_nd(n, -n.dot(at), f64::from(p.weight));
            }
            let (pen, on_boundary) = boundary_penalty(v, &pos, &faces, &adj);
            if on_boundary {
                q += pen;
            }
            (q, on_boundary)
        })
        .unzip();
    let mut state = State::new(pos, quad, boundary, faces, normal0, adj, lock_boundary);
    state.face_source = face_source;
    state.vertex_of = vertex_of;
    state
}

/// A face's unit normal `n` and its weight (its area), in `f32`: 16 bytes a face instead of 40
/// for the plane in `f64` (the array is written once and read by each corner; on a first call
/// each 4 KiB of it costs a page fault). Each corner `v` takes the plane `n·(x − v) = 0`
/// through itself, so its quadric is zero at its position (up to rounding); `n` is within
/// `f32` rounding (about 1e-7 radians) of the face's normal.
struct Plane {
    n: [f32; 3],
    weight: f32,
}

/// The normal of a triangle and its area, computed in `f64` (a zero normal and weight for a
/// degenerate one; an area beyond `f32`'s range is clamped to its largest value).
fn face_plane(p: [Vec3; 3]) -> Plane {
    let [a, b, c] = p.map(dvec);
    let n = (b - a).cross(c - a);
    let len = n.length();
    if len.is_nan() || len <= 0.0 {
        return Plane {
            n: [0.0; 3],
            weight: 0.0,
        };
    }
    Plane {
        n: (n / len).as_vec3().to_array(),
        weight: (0.5 * len).min(f64::from(f32::MAX)) as f32,
    }
}

/// The live vertices (in input order) and faces (in input order; [`State::compact`]ed) as a
/// mesh, each face with the material of the `input` face it comes from, and with texture
/// coordinates when the input has them (see [`corner_uvs`]).
fn compact(state: &State, input: &Mesh) -> Mesh {
    if !input.uvs.is_empty() {
        return corner_uvs(state, input);
    }
    let mut new_id = vec![u32::MAX; state.pos.len()];
    let mut positions = Vec::with_capacity(state.live_vertices);
    for (v, id) in new_id.iter_mut().enumerate() {
        if state.vertex_alive[v] {
            *id = positions.len() as u32;
            positions.push(state.pos[v]);
        }
    }
    let indices = state
        .faces
        .iter()
        .map(|t| t.map(|i| new_id[i as usize]))
        .collect();
    Mesh {
        positions,
        indices,
        materials: input.materials.clone(),
        face_materials: face_materials_of(state, input),
        ..Mesh::default()
    }
}

/// Each surviving face's material: its input face's.
fn face_materials_of(state: &State, input: &Mesh) -> Vec<u32> {
    match input.face_materials.is_empty() {
        true => Vec::new(),
        false => (state.face_source.iter())
            .map(|&f| input.face_materials[f as usize])
            .collect(),
    }
}

/// [`compact`] for a mesh with texture coordinates: the welded vertices have one position but
/// as many coordinates as the seams through them give, so each face corner takes its own. A
/// corner whose vertex is still the one its input face had keeps that input vertex's
/// coordinates; a corner that a collapse moved to another vertex takes, of the input vertices
/// welded into that one, the coordinates nearest its own (the copy on its side of a seam).
/// Output vertices are the distinct (vertex, coordinates) pairs, in order of first use, so a
/// seam stays a seam in the coordinates and closed in the positions.
fn corner_uvs(state: &State, input: &Mesh) -> Mesh {
    // The input vertices welded into each vertex (counting sort by welded id).
    let n = state.pos.len();
    let mut start = vec![0u32; n + 1];
    for &w in &state.vertex_of {
        start[w as usize + 1] += 1;
    }
    for v in 0..n {
        start[v + 1] += start[v];
    }
    let mut fill = start.clone();
    let mut members = vec![0u32; state.vertex_of.len()];
    for (i, &w) in state.vertex_of.iter().enumerate() {
        members[fill[w as usize] as usize] = i as u32;
        fill[w as usize] += 1;
    }
    let mut out = Mesh {
        materials: input.materials.clone(),
        face_materials: face_materials_of(state, input),
        ..Mesh::default()
    };
    let mut made: std::collections::HashMap<(u32, [u32; 2]), u32> = Default::default();
    for (t, &source) in state.faces.iter().zip(&state.face_source) {
        let corners = input.indices[source as usize];
        let mut face = [0u32; 3];
        for k in 0..3 {
            let (w, original) = (t[k], corners[k]);
            let own = input.uvs[original as usize];
            let uv = if state.vertex_of[original as usize] == w {
                own
            } else {
                let group = &members[start[w as usize] as usize..start[w as usize + 1] as usize];
                (group.iter())
                    .map(|&i| input.uvs[i as usize])
                    .min_by(|a, b| a.distance_squared(own).total_cmp(&b.distance_squared(own)))
                    .unwrap_or(own)
            };
            face[k] = *made
                .entry((w, uv.to_array().map(f32::to_bits)))
                .or_insert_with(|| {
                    out.positions.push(state.pos[w as usize]);
                    out.uvs.push(uv);
                    out.positions.len() as u32 - 1
                });
        }
        out.indices.push(face);
    }
    out
}
