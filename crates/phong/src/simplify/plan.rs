//! Planning an edge collapse (Garland & Heckbert 1997): the merged quadric of the edge's ends,
//! the point that minimises it (trusted only where the system is well conditioned and the
//! point near the edge, else the best point on the edge), which end is kept, and the cost and
//! priority of the collapse; four edges at a time where the optimum is trusted.

use super::quadric::{Quadric, dvec};
use glam::{DVec3, Vec3};

/// An optimum farther than this many edge lengths from the edge's midpoint is distrusted (a
/// nearly singular system) and replaced by the best point on the edge.
const MAX_OPTIMUM_DISTANCE: f64 = 2.0;
/// The priority adds `LENGTH_WEIGHT · weight · length²` to the quadric error, so that where the
/// error is (nearly) zero — planar regions — short edges go first and triangles stay round
/// instead of fanning out around one vertex. It must stay below every error that matters: at
/// 1e-12 it equals an RMS distance of 1e-6 edge lengths, near the `f64` rounding of the
/// quadrics, so it only orders what is zero-error up to rounding (a larger weight lets short
/// edges with a small real error go before zero-error ones on finely subdivided meshes).
const LENGTH_WEIGHT: f64 = 1e-12;
/// A planned collapse: `remove` merges into `keep`, which moves to `pos`; `cost` is the merged
/// quadric's value there, `weight` its total plane weight, and `priority` the heap key.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Plan {
    pub keep: u32,
    pub remove: u32,
    pub pos: Vec3,
    pub cost: f64,
    pub weight: f64,
    pub priority: f64,
}

/// The per-vertex data that [`plan_edge`] reads, for vertices `offset..` (a whole [`State`] or a
/// [`Block`]).
pub(super) struct Ends<'a> {
    pub offset: u32,
    pub quad: &'a [Quadric],
    pub pos: &'a [Vec3],
    pub boundary: &'a [bool],
    pub lock_boundary: bool,
}

impl Ends<'_> {
    /// Whether the boundary lock holds an edge with ends `la`, `lb` (relative to `offset`): one
    /// of them may not move.
    #[inline(always)]
    fn pinned(&self, la: usize, lb: usize) -> bool {
        self.lock_boundary && (self.boundary[la] || self.boundary[lb])
    }
}

/// Edges planned together by [`plan_priorities`].
pub(crate) const LANES: usize = 4;

/// The optimum of `q` (the merged quadric of an edge from `pa` to `pb`) and whether it is
/// trusted: `A` well conditioned and the point within [`MAX_OPTIMUM_DISTANCE`] edge lengths of
/// the midpoint. Without branches, for [`plan_priorities`].
#[inline(always)]
pub(super) fn trusted_optimum(q: &Quadric, pa: DVec3, pb: DVec3) -> (DVec3, bool) {
    let mid = (pa + pb) * 0.5;
    let limit = MAX_OPTIMUM_DISTANCE * MAX_OPTIMUM_DISTANCE * pa.distance_squared(pb);
    let (x, conditioned) = q.solve();
    (x, conditioned & (x.distance_squared(mid) <= limit))
}

/// The cost (`q` at `pos`) and priority of collapsing the edge `pa pb` to `pos`.
#[inline(always)]
fn cost_and_priority(q: &Quadric, pa: DVec3, pb: DVec3, pos: Vec3) -> (f64, f64) {
    let cost = q.eval(dvec(pos));
    (
        cost,
        cost + LENGTH_WEIGHT * q.weight * pa.distance_squared(pb),
    )
}

/// Which end of edge `(a, b)` (both in `ends`) a collapse keeps and which it removes: the lower
/// one is kept, except that under the boundary lock a boundary end is kept (`None` when both
/// are on the boundary: the lock forbids the collapse).
#[inline(always)]
pub(super) fn roles(ends: &Ends, a: u32, b: u32) -> Option<(u32, u32)> {
    let (la, lb) = ((a - ends.offset) as usize, (b - ends.offset) as usize);
    if ends.pinned(la, lb) {
        return match (ends.boundary[la], ends.boundary[lb]) {
            (true, true) => None,
            (true, false) => Some((a, b)),
            _ => Some((b, a)),
        };
    }
    Some((a.min(b), a.max(b)))
}

/// The cheapest way to collapse edge `(a, b)` (both in `ends`), or `None` when the boundary lock
/// forbids it.
pub(super) fn plan_edge(ends: &Ends, a: u32, b: u32) -> Option<Plan> {
    let (la, lb) = ((a - ends.offset) as usize, (b - ends.offset) as usize);
    let q = ends.quad[la].sum(ends.quad[lb]);
    let (pos_a, pos_b) = (ends.pos[la], ends.pos[lb]);
    let (pa, pb) = (dvec(pos_a), dvec(pos_b));
    let plan = |keep: u32, remove: u32, pos: Vec3| {
        let (cost, priority) = cost_and_priority(&q, pa, pb, pos);
        Some(Plan {
            keep,
            remove,
            pos,
            cost,
            weight: q.weight,
            priority,
        })
    };
    let (keep, remove) = roles(ends, a, b)?;
    if ends.pinned(la, lb) {
        // The kept end stays where it is.
        return plan(keep, remove, if keep == a { pos_a } else { pos_b });
    }
    let p = match trusted_optimum(&q, pa, pb) {
        (x, true) => x,
        _ => q.best_on_segment(pa, pb).0,
    };
    plan(keep, remove, p.as_vec3())
}

/// `plan_edge(ends, a, b).map(|p| p.priority)` for [`LANES`] edges at once, bit for bit: the
/// trusted optimum's arithmetic, lane by lane in a loop that vectorises. Lanes without a
/// trusted optimum (rare on scanned meshes, about half on finely subdivided flat ones) or held
/// by the boundary lock take `plan_edge` itself.
#[inline(always)]
pub(super) fn plan_priorities(ends: &Ends, edges: [[u32; 2]; LANES]) -> [Option<f64>; LANES] {
    // The lanes' inputs, component-major. Each lane's values are gathered first and the rows
    // then built from them (rows filled element by element on the stack would make their
    // first vector read wait for those narrow stores).
    let (mut at, mut sums) = ([(0, 0); LANES], [[0.0; 11]; LANES]);
    for (i, &[a, b]) in edges.iter().enumerate() {
        let (la, lb) = ((a - ends.offset) as usize, (b - ends.offset) as usize);
        at[i] = (la, lb);
        sums[i] = ends.quad[la].sum(ends.quad[lb]).to_array();
    }
    let quad: [[f64; LANES]; 11] = std::array::from_fn(|k| std::array::from_fn(|i| sums[i][k]));
    let ends_at: [[f64; LANES]; 6] = std::array::from_fn(|k| {
        std::array::from_fn(|i| {
            let (la, lb) = at[i];
            f64::from(if k < 3 {
                ends.pos[la][k]
            } else {
                ends.pos[lb][k - 3]
            })
        })
    });
    let special: [bool; LANES] = std::array::from_fn(|i| ends.pinned(at[i].0, at[i].1));
    let (mut priority, mut trusted) = ([0.0; LANES], [false; LANES]);
    for i in 0..LANES {
        let q = Quadric::from_array(std::array::from_fn(|k| quad[k][i]));
        let at = |k: usize| DVec3::new(ends_at[k][i], ends_at[k + 1][i], ends_at[k + 2][i]);
        let (pa, pb) = (at(0), at(3));
        let (x, ok) = trusted_optimum(&q, pa, pb);
        priority[i] = cost_and_priority(&q, pa, pb, x.as_vec3()).1;
        trusted[i] = ok;
    }
    std::array::from_fn(|i| {
        if trusted[i] && !special[i] {
            Some(priority[i])
        } else {
            let [a, b] = edges[i];
            plan_edge(ends, a, b).map(|p| p.priority)
        }
    })
}
