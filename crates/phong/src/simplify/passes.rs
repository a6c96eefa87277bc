//! The collapse order, in passes (the scheme of meshoptimizer's simplifier, with
//! Garland–Heckbert costs and optimal placement).
//!
//! A heap that re-costs the edges around every survivor is bound by cache-missing sifts and
//! re-costing. Here each pass instead
//!
//! 1. costs the edges of the current mesh (in parallel; a plan depends only on the quadrics,
//!    positions and boundary flags of its two ends, so only the edges at the survivors of the
//!    last pass's collapses are costed again, found by a scan of the faces, and the others
//!    keep their plans),
//! 2. sorts the new plans by priority and merges them into the kept ones (stable, ties by edge
//!    order, so the result is deterministic), and
//! 3. picks, cheapest first, the collapses whose two ends no earlier pick of the pass has —
//!    so each plan is exactly what a heap would compute for that edge now — and performs them
//!    (see [`apply_round`]), each checked against the mesh as it is then (link condition,
//!    flips); a rejected pick frees its ends for a second round of picking.
//!
//! The picks of a round run in vertex (Morton) order, for locality, in up to eight blocks of
//! vertex ids in parallel ([`super::collapse::Block`]): collapses whose neighbourhoods stay in
//! their block touch nothing another block reads. Each block stops at its share of the faces
//! still to remove. Those whose neighbourhood crosses a cut run next, in blocks cut half a
//! block further on, and the few left after that one after another. The cuts follow the picks
//! (equal shares), never the thread count, so the output is the same for any number of
//! threads.
//!
//! The limit is 1.5 times the priority of the plan at which all cheaper collapses would meet
//! the target, but never below the worst priority already performed, and picking goes on past
//! it until a sixth of what the pass could do is picked (meshoptimizer's rule). A collapse that
//! would leave a sliver (see [`Block::check`]) counts at its raised priority, so it waits for a
//! pass whose limit reaches that. A pass that removes under an eighth of the faces still to go
//! (the cheap collapses left are mostly such waiting ones) multiplies the next limit by 4, so
//! the waiting ones are reached in priority order instead of stalling pass after pass. A pass
//! that performs nothing is followed by one without limit; when that one performs nothing
//! either, no allowed collapse is left.

use super::collapse::{Block, BlockSummary, State, Verdict};
use super::plan::LANES;
use super::sort::{radix_sort, radix_sort_parts};
use rayon::prelude::*;

/// How far past the priority that would meet the target a pass may go.
const PASS_LIMIT_FACTOR: f64 = 1.5;
/// Selection rounds per pass (see [`run`]).
const MAX_ROUNDS: usize = 2;

/// `priority` as sortable bits (non-negative floats order like their bits; non-finite last).
fn bits(priority: f64) -> u32 {
    let p = priority as f32;
    if p.is_finite() && p >= 0.0 {
        p.to_bits()
    } else {
        f32::MAX.to_bits()
    }
}

/// Whether some live face of `from` has the directed edge `from → to`.
fn has_half_edge(state: &State, from: u32, to: u32) -> bool {
    state.adj.faces(from).iter().any(|&f| {
        let t = state.faces[f as usize];
        (0..3).any(|k| t[k] == from && t[(k + 1) % 3] == to)
    })
}

/// Pushes the edges of `faces` onto `out` (unplanned, lower end first) that have an end for
/// which `changed` holds, each edge of the mesh once: from the face where it runs from its
/// lower end to its higher one, or, for a boundary edge that runs the other way in its one
/// face, from that face.
#[inline(always)]
fn face_edges(
    state: &State,
    faces: &[[u32; 3]],
    changed: &impl Fn(u32) -> bool,
    out: &mut Vec<Cand>,
) {
    for t in faces {
        let c = t.map(changed);
        // The three edges and whether each is kept, without branching on that (a coin toss,
        // and a misprediction is costly).
        let edge = |k: usize| {
            let (u, w) = (t[k], t[(k + 1) % 3]);
            let any = c[k] | c[(k + 1) % 3];
            let forward = u < w;
            let mut keep = forward & any;
            // Rare (both ends on the boundary), so a branch that predicts well.
            if state.boundary[u as usize] & state.boundary[w as usize] {
                keep |= !forward & any && !has_half_edge(state, w, u);
            }
            let cand = Cand {
                prio: NO_PLAN,
                a: u.min(w),
                b: u.max(w),
            };
            (cand, usize::from(keep))
        };
        let ((e0, k0), (e1, k1), (e2, k2)) = (edge(0), edge(1), edge(2));
        // All three are pushed, the kept ones moved to the front and the rest cut off again:
        // stores of values in registers only (building the kept list on the stack and copying
        // it stalled on reading back what had just been written there).
        let len = out.len();
        out.push(e0);
        out.push(e1);
        out.push(e2);
        out[len + k0] = e1;
        out[len + k0 + k1] = e2;
        out.truncate(len + k0 + k1 + k2);
    }
}

/// Faces per parallel task when planning.
const PLAN_CHUNK: usize = 2048;

/// The priority of an edge not planned yet, or without a plan (above every [`bits`] value).
const NO_PLAN: u32 = u32::MAX;

/// The planning of a chunk of faces, as a [`crate::simd::Kernel`]: their edges (see
/// [`face_edges`]) with their priorities, in [`LANES`] at a time.
struct PlanChunk<'a, F> {
    state: &'a State,
    faces: &'a [[u32; 3]],
    changed: &'a F,
    out: &'a mut Vec<Cand>,
}

impl<F: Fn(u32) -> bool> crate::simd::Kernel for PlanChunk<'_, F> {
    type Output = ();
    #[inline(always)]
    fn run<I: crate::simd::Isa>(self, _isa: I) {
        let PlanChunk {
            state,
            faces,
            changed,
            out,
        } = self;
        out.clear();
        // Room for three edges a face, so no regrowth.
        out.reserve(3 * faces.len());
        face_edges(state, faces, changed, out);
        for start in (0..out.len()).step_by(LANES) {
            // The quadrics (88 bytes each, in an array larger than the caches) of the edges
            // two groups ahead are asked for now, so that their loads do not wait for memory.
            for c in out.iter().skip(start + 2 * LANES).take(LANES) {
                state.prefetch_quadrics(c.a, c.b);
            }
            let end = (start + LANES).min(out.len());
            let group = &mut out[start..end];
            // A short last group repeats its first edge.
            let edges = std::array::from_fn(|i| {
                let c = group.get(i).unwrap_or(&group[0]);
                [c.a, c.b]
            });
            let prios = state.plan_priorities(edges);
            for (c, p) in group.iter_mut().zip(prios) {
                c.prio = p.map_or(NO_PLAN, bits);
            }
        }
        if state.lock_boundary {
            out.retain(|c| c.prio != NO_PLAN);
        }
    }
}

/// What the loop did, for [`super::SimplifyResult`] (also per block, then merged).
#[derive(Clone, Copy, Default)]
pub(crate) struct Outcome {
    /// The largest error of a performed collapse (absolute RMS distance).
    pub worst_error: f64,
    /// Whether some collapse was refused for exceeding the error bound.
    pub skipped_for_error: bool,
}

impl Outcome {
    /// Takes in what another part of the work did.
    fn merge(&mut self, o: Outcome) {
        self.worst_error = self.worst_error.max(o.worst_error);
        self.skipped_for_error |= o.skipped_for_error;
    }
}

/// A candidate collapse: the edge `(a, b)` at priority `prio` (`f32` bits).
#[derive(Clone, Copy, Debug, Default)]
struct Cand {
    prio: u32,
    a: u32,
    b: u32,
}

/// Marks a candidate picked in this pass (priorities are non-negative, so their top bit is
/// free).
const TAKEN: u32 = 1 << 31;

/// The sort key of [`radix_sort`].
fn key(c: &Cand) -> u32 {
    c.prio >> 10
}

/// `a` and `b`, each sorted by [`key`], merged into `out` (ties: `a` first).
fn merge(a: &[Cand], b: &[Cand], out: &mut Vec<Cand>) {
    out.clear();
    out.reserve(a.len() + b.len());
    let (mut i, mut j) = (0, 0);
    while i < a.len() && j < b.len() {
        if key(&b[j]) < key(&a[i]) {
            out.push(b[j]);
            j += 1;
        } else {
            out.push(a[i]);
            i += 1;
        }
    }
    out.extend_from_slice(&a[i..]);
    out.extend_from_slice(&b[j..]);
}

/// Decides and, when allowed, performs the collapse of edge `(a, b)` (both owned by `block`):
/// within `max_error`, allowed by [`Block::check`], and, with the sliver penalty, within `limit`
/// (`u32::MAX`: no limit, no penalty).
fn try_collapse(block: &mut Block, a: u32, b: u32, ctx: &Ctx, acc: &mut Outcome) -> Verdict {
    let Ctx {
        limit, max_error, ..
    } = *ctx;
    match block.gather_ends(a, b) {
        None => return Verdict::Reject,
        Some(false) => return Verdict::Defer,
        Some(true) => {}
    }
    let Some(plan) = block.plan(a, b) else {
        return Verdict::Reject;
    };
    let err = (plan.cost / plan.weight.max(f64::MIN_POSITIVE)).sqrt();
    if max_error.is_some_and(|m| err > m) {
        acc.skipped_for_error = true;
        return Verdict::Reject;
    }
    let (verdict, shared) = block.check(&plan);
    let Verdict::Allow(factor) = verdict else {
        return verdict;
    };
    if limit != u32::MAX && factor > 1.0 && bits(plan.priority * factor) > limit {
        return Verdict::Reject;
    }
    block.collapse(&plan, shared);
    acc.worst_error = acc.worst_error.max(err);
    verdict
}

/// An edge picked for collapse in a round: its ends (lower id first) and its priority.
#[derive(Clone, Copy, Debug, Default)]
struct Pick {
    low: u32,
    high: u32,
    prio: u32,
}

/// Picks per block at least, for the parallel run of a round's picks.
const BLOCK_PICKS: usize = 512;
/// Blocks at most (a constant, not the thread count, so that the result is the same for any).
const MAX_BLOCKS: usize = 8;

/// Asks for what the picks after `picks[i]` will read to be brought into the caches, in a
/// pipeline: the ends' spans, quadrics and positions three picks ahead, their face lists two
/// ahead (the spans are there by then), their faces one ahead (so are the lists). A pick's
/// reads chain (span, list, face, corners), so without this each waits for the one before;
/// a pick's work is longer than a read from memory, so one pick ahead per step is enough.
#[inline(always)]
fn prefetch_ahead(block: &Block, picks: &[Pick], i: usize) {
    if let Some(p) = picks.get(i + 3) {
        block.prefetch_ends(p.low, p.high);
    }
    if let Some(p) = picks.get(i + 2) {
        block.prefetch_lists(p.low, p.high);
    }
    if let Some(p) = picks.get(i + 1) {
        block.prefetch_faces(p.low, p.high);
    }
}

/// Runs one round's picks (sorted by their ends) up to the target: whether each was performed.
/// With many picks, in blocks of vertices (cut between picks, so each holds an equal share) in
/// parallel, each up to its share of the faces still to remove; those whose neighbourhood left
/// their block then run in blocks cut half a block further on; what is left after that, one
/// after another.
fn apply_round(
    state: &mut State,
    picks: &[Pick],
    target: usize,
    limit: u32,
    max_error: Option<f64>,
    out: &mut Outcome,
) -> Vec<bool> {
    let blocks = (picks.len() / BLOCK_PICKS).min(MAX_BLOCKS);
    // In parallel only while even all picks together (one vertex each) cannot reach the
    // five-vertex floor.
    let parallel = blocks >= 2 && state.live_vertices > 4 + picks.len();
    let mut verdicts = vec![Verdict::Defer; picks.len()];
    let ctx = Ctx {
        target,
        limit,
        max_error,
    };
    if parallel {
        let at = |num: usize, den: usize| picks[num * picks.len() / den].low;
        let cuts: Vec<u32> = (1..blocks).map(|i| at(i, blocks)).collect();
        run_blocks(state, picks, &mut verdicts, &cuts, &ctx, out);
        let (deferred, again) = deferred(picks, &verdicts);
        let mut second = vec![Verdict::Defer; again.len()];
        let cuts: Vec<u32> = (0..blocks).map(|i| at(2 * i + 1, 2 * blocks)).collect();
        run_blocks(state, &again, &mut second, &cuts, &ctx, out);
        for (&i, v) in deferred.iter().zip(second) {
            verdicts[i] = v;
        }
    }
    // The rest (all picks when not parallel), in order, up to the target.
    let live = state.live_faces;
    let mut whole = state.blocks(&[], true);
    let block = &mut whole[0];
    let mut acc = Outcome::default();
    // After the parallel runs only a few picks are left, scattered through `picks`.
    let (rest, rest_picks) = deferred(picks, &verdicts);
    for (n, (&i, pick)) in rest.iter().zip(&rest_picks).enumerate() {
        prefetch_ahead(block, &rest_picks, n);
        verdicts[i] = if live - block.removed_faces() <= target {
            Verdict::Reject
        } else {
            try_collapse(block, pick.low, pick.high, &ctx, &mut acc)
        };
    }
    out.merge(acc);
    let summary = block.summary();
    drop(whole);
    state.absorb(&[summary]);
    verdicts
        .iter()
        .map(|v| matches!(v, Verdict::Allow(_)))
        .collect()
}

/// The positions of the picks still [`Verdict::Defer`] in `verdicts`, in order, and those
/// picks.
fn deferred(picks: &[Pick], verdicts: &[Verdict]) -> (Vec<usize>, Vec<Pick>) {
    (0..verdicts.len())
        .filter(|&i| verdicts[i] == Verdict::Defer)
        .map(|i| (i, picks[i]))
        .unzip()
}

/// The bounds of a round's collapses.
#[derive(Clone, Copy)]
struct Ctx {
    target: usize,
    limit: u32,
    max_error: Option<f64>,
}

/// Runs `picks` (sorted by their lower end) in parallel in the blocks of vertices cut at `cuts`
/// (increasing), each block up to its share (by picks) of the faces still to remove, setting
/// their `verdicts`; a pick whose neighbourhood leaves its block stays [`Verdict::Defer`].
fn run_blocks(
    state: &mut State,
    picks: &[Pick],
    verdicts: &mut [Verdict],
    cuts: &[u32],
    ctx: &Ctx,
    out: &mut Outcome,
) {
    if picks.is_empty() {
        return;
    }
    let mut cuts = cuts.to_vec();
    cuts.dedup();
    let to_remove = state.live_faces.saturating_sub(ctx.target);
    // Each block's picks are a contiguous run of `picks`.
    let bounds: Vec<usize> = std::iter::once(0)
        .chain(cuts.iter().map(|&c| picks.partition_point(|p| p.low < c)))
        .chain([picks.len()])
        .collect();
    let mut runs = Vec::with_capacity(bounds.len() - 1);
    let mut rest = verdicts;
    for w in bounds.windows(2) {
        let (mine, tail) = rest.split_at_mut(w[1] - w[0]);
        runs.push((w[0], mine));
        rest = tail;
    }
    let mut bs = state.blocks(&cuts, false);
    let results: Vec<(Outcome, BlockSummary)> = bs
        .par_iter_mut()
        .zip(runs)
        .map(|(block, (first, mine))| {
            let mut acc = Outcome::default();
            let budget = to_remove * mine.len() / picks.len();
            let own = &picks[first..first + mine.len()];
            for (
                i,
                (
                    v,
                    &Pick {
                        low: a, high: b, ..
                    },
                ),
            ) in mine.iter_mut().zip(own).enumerate()
            {
                prefetch_ahead(block, own, i);
                if block.removed_faces() >= budget {
                    *v = Verdict::Reject;
                } else if block.owns(b) {
                    // A pick with its upper end in a later block is deferred.
                    *v = try_collapse(block, a, b, ctx, &mut acc);
                }
            }
            (acc, block.summary())
        })
        .collect();
    drop(bs);
    let mut summaries = Vec::with_capacity(results.len());
    for (acc, summary) in results {
        out.merge(acc);
        summaries.push(summary);
    }
    state.absorb(&summaries);
}

/// Collapses edges of `state` until it has at most `target` faces or no allowed collapse within
/// `max_error` (absolute RMS distance) is left.
pub(crate) fn run(state: &mut State, target: usize, max_error: Option<f64>) -> Outcome {
    let mut out = Outcome::default();
    let mut touched = vec![0u32; state.pos.len()];
    let mut pass = 0u32;
    let mut unlimited = false;
    let mut boost = 1.0f64;
    let mut worst_priority = 0u32;
    let (mut cands, mut fresh, mut tmp): (Vec<Cand>, Vec<Cand>, Vec<Cand>) =
        (Vec::new(), Vec::new(), Vec::new());
    let (mut selected, mut selected_tmp): (Vec<Pick>, Vec<Pick>) = (Vec::new(), Vec::new());
    let vertex_bits = u32::BITS - (state.pos.len() as u32).leading_zeros();
    let mut found: Vec<Vec<Cand>> = Vec::new();
    while state.live_faces > target {
        pass += 1;
        if pass > 1 {
            state.compact(true);
        }
        // A plan depends only on its two ends, so the plans of edges whose ends no collapse of
        // the last pass changed are carried over (still sorted); the others are computed anew,
        // sorted and merged in.
        let prev = pass - 1;
        // In the first pass every vertex counts as changed (and no plans are kept yet).
        let changed = |v: u32| prev == 0 || touched[v as usize] == prev;
        // Compacted without branching on which stay (about half, by chance).
        let mut kept = 0;
        for i in 0..cands.len() {
            let c = cands[i];
            cands[kept] = Cand {
                prio: c.prio & !TAKEN,
                ..c
            };
            kept += usize::from(!changed(c.a) & !changed(c.b));
        }
        cands.truncate(kept);
        let st: &State = state;
        // Into one buffer per chunk of faces, kept from pass to pass (fresh memory costs a
        // page fault per 4 KiB).
        let chunks = st.faces.len().div_ceil(PLAN_CHUNK);
        if found.len() < chunks {
            found.resize_with(chunks, Vec::new);
        }
        st.faces
            .par_chunks(PLAN_CHUNK)
            .zip(found[..chunks].par_iter_mut())
            .for_each(|(faces, out)| {
                crate::simd::with_best_simd(PlanChunk {
                    state: st,
                    faces,
                    changed: &changed,
                    out,
                });
            });
        // By the top 22 bits of the priority (sign, exponent and 13 bits of mantissa: a
        // relative resolution of about 1e-4, far finer than the passes' limits).
        radix_sort_parts(&found[..chunks], &mut fresh, &mut tmp, key);
        if cands.is_empty() {
            std::mem::swap(&mut cands, &mut fresh);
        } else {
            merge(&cands, &fresh, &mut tmp);
            std::mem::swap(&mut cands, &mut tmp);
        }
        let goal_faces = state.live_faces - target;
        let goal_edges = goal_faces.div_ceil(2);
        let limit = if unlimited || goal_edges >= cands.len() {
            u32::MAX
        } else {
            let at = f64::from(f32::from_bits(cands[goal_edges].prio));
            bits(PASS_LIMIT_FACTOR * boost * at).max(worst_priority)
        };
        let faces_at_start = state.live_faces;
        // Rounds of selection, cheapest first (a collapse is picked when neither end is taken
        // yet in this pass), then application in vertex (Morton) order, for locality, each
        // checked against the mesh as it is then. A rejected collapse frees its ends for the
        // next round, so that it does not block its neighbours for the whole pass.
        let rounds = if unlimited { usize::MAX } else { MAX_ROUNDS };
        // Candidates before `first` are all taken (the later rounds skip them).
        let mut first = 0;
        for _round in 0..rounds {
            let removed = faces_at_start - state.live_faces;
            let mut planned = removed;
            while first < cands.len() && cands[first].prio & TAKEN != 0 {
                first += 1;
            }
            // The most picks: each adds 2 to `planned`, and none is made once it reaches
            // 2 · goal_faces; each takes two live vertices.
            let most = (cands.len() - first)
                .min((2 * goal_faces).saturating_sub(removed) / 2 + 1)
                .min(state.live_vertices / 2);
            selected.clear();
            selected.resize(most + 1, Pick::default());
            let mut picks = 0;
            // Without branching on whether a candidate is free (a coin toss): every one is
            // written to the next slot (one more than the most picks), and the slot advances
            // when it is.
            for c in cands[first..].iter_mut() {
                let taken = c.prio & TAKEN != 0;
                if !taken & (c.prio > limit) & (planned > goal_faces / 6)
                    | (planned >= 2 * goal_faces)
                {
                    break;
                }
                let (ta, tb) = (touched[c.a as usize], touched[c.b as usize]);
                let free = !taken & (ta != pass) & (tb != pass);
                touched[c.a as usize] = if free { pass } else { ta };
                touched[c.b as usize] = if free { pass } else { tb };
                selected[picks] = Pick {
                    low: c.a.min(c.b),
                    high: c.a.max(c.b),
                    prio: c.prio,
                };
                c.prio |= u32::from(free) << 31;
                picks += usize::from(free);
                planned += 2 * usize::from(free);
            }
            selected.truncate(picks);
            if selected.is_empty() {
                break;
            }
            // By lower end, which is distinct between picks.
            radix_sort(&mut selected, &mut selected_tmp, vertex_bits, |s| s.low);
            let done = apply_round(state, &selected, target, limit, max_error, &mut out);
            let mut rejected = 0;
            for (
                &Pick {
                    low: a,
                    high: b,
                    prio,
                },
                ok,
            ) in selected.iter().zip(done)
            {
                if ok {
                    worst_priority = worst_priority.max(prio);
                } else {
                    touched[a as usize] = 0;
                    touched[b as usize] = 0;
                    rejected += 1;
                }
            }
            if rejected == 0 || state.live_faces <= target {
                break;
            }
        }
        let removed = faces_at_start - state.live_faces;
        if removed == 0 && unlimited {
            break;
        }
        unlimited = removed == 0;
        boost = if removed < goal_faces / 8 {
            boost * 4.0
        } else {
            1.0
        };
    }
    state.compact(false);
    out
}
