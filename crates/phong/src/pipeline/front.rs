//! The geometry front end of a frame: vertex → clip → setup, producing the screen triangles
//! that binning and the tiles read.
//!
//! Every vertex is transformed to clip space, classified against the clip planes
//! ([`outcode`]) and projected to window space once. A triangle whose three vertices lie
//! inside every plane is set up from those projections; one outside a single plane entirely is
//! dropped; only the rest go through the homogeneous clipper, whose polygon is drawn as a fan.
//! Triangles are set up in parallel chunks of [`SETUP_CHUNK`]; each chunk keeps its own list,
//! and ids `chunk << LOCAL_BITS | position` (see [`super::bin`]) increase in submission order,
//! so the result does not depend on the thread count.

use super::bin::{LOCAL_BITS, split_id, tile_range};
use super::clip::{ClipVertex, Clipped, clip_triangle, outcode};
use super::raster::Triangles;
use super::samples::Samples;
use super::setup::{ScreenTri, Viewport, WindowVertex, setup_triangle, setup_window, to_window};
use super::vertex::transform_into;
use crate::world::World;
use glam::{Mat4, Vec3, Vec4};
use rayon::prelude::*;

/// Source triangles per parallel work item of the setup stage.
const SETUP_CHUNK: usize = 2048;

// A chunk of `SETUP_CHUNK` source triangles yields at most 7 screen triangles each (a triangle
// clipped by six planes is a polygon of at most 9 vertices), and ids must fit `LOCAL_BITS`.
const _: () = assert!(SETUP_CHUNK * 7 <= 1 << LOCAL_BITS);

/// A vertex classified against the clip planes and projected to window space.
#[derive(Clone, Copy, Debug)]
struct ProjectedVertex {
    /// The clip codes of [`outcode`].
    outcode: u16,
    /// The projection, meaningful where the vertex is inside every plane.
    window: WindowVertex,
}

/// The front end's arrays, kept between frames so that their memory is reused.
#[derive(Default)]
pub(crate) struct FrontScratch {
    pos_clip: Vec<Vec4>,
    vertices: Vec<ProjectedVertex>,
    /// Screen triangles per setup chunk, addressed by [`TriStore`] ids (kept apart, not
    /// concatenated: the copy would double the largest array of the frame).
    chunks: Vec<Vec<ScreenTri>>,
    /// Each screen triangle's tile range `[tx0, ty0, tx1, ty1]`, per chunk (what binning reads).
    pub ranges: Vec<Vec<[u16; 4]>>,
}

impl FrontScratch {
    /// The screen triangles of the last [`clip_and_setup`].
    pub fn triangles(&self) -> TriStore<'_> {
        TriStore {
            chunks: &self.chunks,
        }
    }
}

/// The screen triangles of a frame, by id `chunk << LOCAL_BITS | position in chunk`.
#[derive(Clone, Copy)]
pub(crate) struct TriStore<'a> {
    chunks: &'a [Vec<ScreenTri>],
}

impl Triangles for TriStore<'_> {
    #[inline(always)]
    fn tri(&self, id: u32) -> &ScreenTri {
        let (chunk, i) = split_id(id);
        &self.chunks[chunk][i]
    }
}

impl TriStore<'_> {
    /// How many screen triangles there are.
    pub fn len(&self) -> usize {
        self.chunks.iter().map(Vec::len).sum()
    }

    /// The screen triangles chunk by chunk, in id order.
    pub fn chunks(&self) -> &[Vec<ScreenTri>] {
        self.chunks
    }
}

/// What the front end draws: the world's triangles seen through one projection into one
/// viewport (the camera's, or a light's for a shadow map).
pub(crate) struct FrontView<'a> {
    /// World-space vertex positions.
    pub positions: &'a [Vec3],
    /// Triangles, as indices into `positions`.
    pub triangles: &'a [[u32; 3]],
    /// Each triangle's submission rank (ties in depth go to the lower); a triangle past the
    /// end of this list ranks as its index.
    pub triangle_rank: &'a [u32],
    /// The projection.
    pub clip_from_world: Mat4,
    /// The image the projection fills.
    pub viewport: Viewport,
    /// The sample pattern.
    pub samples: Samples,
}

impl<'a> FrontView<'a> {
    /// The world seen by its camera.
    pub fn camera(world: &'a World) -> FrontView<'a> {
        FrontView {
            positions: &world.positions,
            triangles: &world.triangles,
            triangle_rank: &world.triangle_rank,
            clip_from_world: world.clip_from_world(),
            viewport: world.viewport,
            samples: world.samples,
        }
    }
}

/// The vertex stage: every world position to clip space.
pub(crate) fn transform(view: &FrontView, scratch: &mut FrontScratch) {
    transform_into(view.positions, view.clip_from_world, &mut scratch.pos_clip);
}

/// Clips and sets up every triangle of `view` (after [`transform`]); returns how many source
/// triangles had to be cut by a clip plane.
pub(crate) fn clip_and_setup(view: &FrontView, scratch: &mut FrontScratch) -> usize {
    let vp = view.viewport;
    let FrontScratch {
        pos_clip,
        vertices,
        chunks,
        ranges,
    } = scratch;
    vertices.clear();
    vertices.par_extend(
        pos_clip
            .par_iter()
            .with_min_len(4096)
            .map(|&p| ProjectedVertex {
                outcode: outcode(p),
                window: to_window(p, vp),
            }),
    );
    let (pos_clip, vertices) = (&*pos_clip, &*vertices);
    let n_chunks = view.triangles.len().div_ceil(SETUP_CHUNK);
    chunks.resize_with(n_chunks, Vec::new);
    chunks.truncate(n_chunks);
    ranges.resize_with(n_chunks, Vec::new);
    ranges.truncate(n_chunks);
    chunks
        .par_iter_mut()
        .zip(ranges.par_iter_mut())
        .zip(view.triangles.par_chunks(SETUP_CHUNK))
        .enumerate()
        .map(|(chunk, ((out, range), tris))| {
            out.clear();
            let first = chunk * SETUP_CHUNK;
            let clipped = setup_chunk(view, pos_clip, vertices, first, tris, out);
            range.clear();
            range.extend(out.iter().map(|t| tile_range(t.bbox)));
            clipped
        })
        .sum()
}

/// Sets up the source triangles `tris` (the first one is `first`) into `out`; returns how many
/// were cut by a clip plane.
fn setup_chunk(
    view: &FrontView,
    pos_clip: &[Vec4],
    vertices: &[ProjectedVertex],
    first: usize,
    tris: &[[u32; 3]],
    out: &mut Vec<ScreenTri>,
) -> usize {
    let (vp, samples) = (view.viewport, &view.samples);
    let mut clipped = 0;
    for (k, tri) in tris.iter().enumerate() {
        let source = (first + k) as u32;
        let rank = view.triangle_rank.get(source as usize).copied();
        let ranked = |mut t: ScreenTri| {
            t.rank = rank.unwrap_or(source);
            t
        };
        let v = tri.map(|i| vertices[i as usize]);
        let codes = v.map(|v| v.outcode);
        if codes[0] & codes[1] & codes[2] & 0xff != 0 {
            continue; // all three outside one plane
        }
        if (codes[0] | codes[1] | codes[2]) >> 8 == 0 {
            let w = v.map(|v| v.window);
            out.extend(setup_window(source, w, Vec3::AXES, vp, samples).map(ranked));
            continue;
        }
        let p = tri.map(|i| pos_clip[i as usize]);
        match clip_triangle(p) {
            Clipped::Outside => {}
            Clipped::Inside => {
                let verts = [0, 1, 2].map(|i| ClipVertex {
                    pos_clip: p[i],
                    bary: Vec3::AXES[i],
                });
                out.extend(setup_triangle(source, verts, vp, samples).map(ranked));
            }
            Clipped::Polygon(poly) => {
                clipped += 1;
                for i in 1..poly.len() - 1 {
                    let verts = [poly[0], poly[i], poly[i + 1]];
                    out.extend(setup_triangle(source, verts, vp, samples).map(ranked));
                }
            }
        }
    }
    clipped
}
