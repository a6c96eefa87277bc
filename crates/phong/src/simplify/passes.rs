//! The collapse order, in passes (the scheme of meshoptimizer's simplifier, with
//! Garland–Heckbert costs and optimal placement).
//!
//! A heap that re-costs the edges around every survivor is bound by cache-missing sifts and
//! re-costing. Here each pass instead
//!
//! 1. costs the edges of the current mesh (in parallel; a plan depends only on the quadrics,
//!    positions and boundary flags of its two ends, so only edges at a vertex that the last
//!    pass changed are costed again, the others keep their plans),
//! 2. sorts the new plans by priority and merges them into the kept ones (stable, ties by edge
//!    order, so the result is deterministic), and
//! 3. picks, cheapest first, the collapses whose two ends no earlier pick of the pass has —
//!    so each plan is exactly what a heap would compute for that edge now — and performs them
//!    in vertex (Morton) order, for locality, each checked against the mesh as it is then
//!    (link condition, flips); a rejected pick frees its ends for a second round of picking.
//!
//! The limit is 1.5 times the priority of the plan at which all cheaper collapses would meet
//! the target, but never below the worst priority already performed, and picking goes on past
//! it until a sixth of what the pass could do is picked (meshoptimizer's rule). A collapse that
//! would leave a sliver (see [`State::check`]) counts at its raised priority, so it waits for a
//! pass whose limit reaches that. A pass that removes under an eighth of the faces still to go
//! (the cheap collapses left are mostly such waiting ones) multiplies the next limit by 4, so
//! the waiting ones are reached in priority order instead of stalling pass after pass. A pass
//! that performs nothing is followed by one without limit; when that one performs nothing
//! either, no allowed collapse is left.

use super::collapse::State;
use rayon::prelude::*;

/// How far past the priority that would meet the target a pass may go.
const PASS_LIMIT_FACTOR: f64 = 1.5;
/// Items per parallel task at least: smaller passes run on one thread, since on a busy
/// machine a task stolen by a thread that is then descheduled stalls the whole pass (seen
/// here as 2.5 ms for 3,000 plans).
pub(crate) const MIN_TASK: usize = 8192;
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

/// The edges of face `f`, each once over the mesh: the directed edge `a → b` counts when
/// `a < b`, or when `b → a` does not exist (a boundary edge seen from its one face).
fn face_edges(state: &State, f: u32) -> impl Iterator<Item = (u32, u32)> + '_ {
    let t = state.faces[f as usize];
    (0..3).filter_map(move |k| {
        let (a, b) = (t[k], t[(k + 1) % 3]);
        let keep = a < b
            || (state.boundary[a as usize]
                && state.boundary[b as usize]
                && !has_half_edge(state, b, a));
        keep.then_some((a, b))
    })
}

/// What the loop did, for [`super::SimplifyResult`].
pub(crate) struct Outcome {
    /// The largest error of a performed collapse (absolute RMS distance).
    pub worst_error: f64,
    /// Whether some collapse was refused for exceeding the error bound.
    pub skipped_for_error: bool,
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

/// Sorts `v` by the top 22 bits of `prio` (sign, exponent and 13 bits of mantissa: a relative
/// resolution of about 1e-4, far finer than the passes' limits), stably (ties keep their
/// order), by two 11-bit LSD radix passes through `tmp`; a pass whose digit is the same for all
/// is skipped.
fn radix_sort(v: &mut Vec<Cand>, tmp: &mut Vec<Cand>) {
    tmp.clear();
    tmp.resize(v.len(), Cand::default());
    for shift in [10u32, 21] {
        let mut count = [0usize; 2048];
        for c in v.iter() {
            count[((c.prio >> shift) & 2047) as usize] += 1;
        }
        if count.contains(&v.len()) {
            continue;
        }
        let mut sum = 0;
        for n in count.iter_mut() {
            let here = *n;
            *n = sum;
            sum += here;
        }
        for c in v.iter() {
            let d = ((c.prio >> shift) & 2047) as usize;
            tmp[count[d]] = *c;
            count[d] += 1;
        }
        std::mem::swap(v, tmp);
    }
}

/// Performs the collapse of edge `(a, b)` when it is within `max_error`, allowed, and, with the
/// sliver penalty, within `limit` (`u32::MAX`: no limit, no penalty); whether it did.
fn try_collapse(
    state: &mut State,
    a: u32,
    b: u32,
    limit: u32,
    max_error: Option<f64>,
    out: &mut Outcome,
) -> bool {
    let Some(plan) = state.plan(a, b) else {
        return false;
    };
    let err = (plan.cost / plan.weight.max(f64::MIN_POSITIVE)).sqrt();
    if max_error.is_some_and(|m| err > m) {
        out.skipped_for_error = true;
        return false;
    }
    let Some(factor) = state.check(&plan) else {
        return false;
    };
    if limit != u32::MAX && factor > 1.0 && bits(plan.priority * factor) > limit {
        return false;
    }
    state.collapse(&plan);
    out.worst_error = out.worst_error.max(err);
    true
}

/// Collapses edges of `state` until it has at most `target` faces or no allowed collapse within
/// `max_error` (absolute RMS distance) is left.
pub(crate) fn run(state: &mut State, target: usize, max_error: Option<f64>) -> Outcome {
    let mut out = Outcome {
        worst_error: 0.0,
        skipped_for_error: false,
    };
    let mut live: Vec<u32> = (0..state.faces.len() as u32)
        .filter(|&f| state.face_alive[f as usize])
        .collect();
    let mut touched = vec![0u32; state.pos.len()];
    let mut pass = 0u32;
    let mut unlimited = false;
    let mut boost = 1.0f64;
    let mut worst_priority = 0u32;
    let (mut cands, mut fresh, mut tmp): (Vec<Cand>, Vec<Cand>, Vec<Cand>) =
        (Vec::new(), Vec::new(), Vec::new());
    let mut selected: Vec<(u32, u32, u32)> = Vec::new();
    while state.live_faces > target {
        pass += 1;
        live.retain(|&f| state.face_alive[f as usize]);
        // A plan depends only on its two ends, so the plans of edges whose ends no collapse of
        // the last pass changed are carried over (still sorted); the others are computed anew,
        // sorted and merged in.
        let prev = pass - 1;
        let changed = |v: u32| prev > 0 && touched[v as usize] == prev;
        cands.retain_mut(|c| {
            c.prio &= !TAKEN;
            !changed(c.a) && !changed(c.b)
        });
        let st: &State = state;
        fresh.clear();
        fresh.par_extend(live.par_iter().with_min_len(MIN_TASK).flat_map_iter(|&f| {
            face_edges(st, f)
                .filter(|&(a, b)| prev == 0 || changed(a) || changed(b))
                .filter_map(|(a, b)| {
                    st.plan(a, b).map(|p| Cand {
                        prio: bits(p.priority),
                        a,
                        b,
                    })
                })
        }));
        radix_sort(&mut fresh, &mut tmp);
        merge(&cands, &fresh, &mut tmp);
        std::mem::swap(&mut cands, &mut tmp);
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
            selected.clear();
            let removed = faces_at_start - state.live_faces;
            let mut planned = removed;
            while first < cands.len() && cands[first].prio & TAKEN != 0 {
                first += 1;
            }
            for c in cands[first..].iter_mut() {
                if c.prio & TAKEN != 0 {
                    continue;
                }
                if planned >= 2 * goal_faces || (c.prio > limit && planned > goal_faces / 6) {
                    break;
                }
                if touched[c.a as usize] == pass || touched[c.b as usize] == pass {
                    continue;
                }
                touched[c.a as usize] = pass;
                touched[c.b as usize] = pass;
                selected.push((c.a.min(c.b), c.a.max(c.b), c.prio));
                c.prio |= TAKEN;
                planned += 2;
            }
            if selected.is_empty() {
                break;
            }
            selected.sort_unstable_by_key(|s| (s.0, s.1));
            let mut rejected = 0;
            for &(a, b, prio) in &selected {
                if state.live_faces <= target {
                    break;
                }
                let ok = try_collapse(state, a, b, limit, max_error, &mut out);
                if ok {
                    worst_priority = worst_priority.max(prio);
                }
                if !ok {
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
    out
}
