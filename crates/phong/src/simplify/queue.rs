//! The collapse order: a binary heap holding, for each vertex, its cheapest edge, with lazy
//! invalidation by version stamps.
//!
//! Garland & Heckbert keep every edge in the heap. With lazy deletion that fills the heap with
//! stale entries — each collapse re-costs the ~6 edges around the survivor and strands their old
//! entries — and on a million-triangle mesh most pops are then stale ones, each a cache-missing
//! sift. Keeping one entry per vertex (its best edge, as `best_priority` / `best_target`) makes
//! the heap about three times smaller and most re-costing pushes nothing:
//!
//! - an entry `(v → t)` stores `version[v] + version[t]`; both only grow, so the entry is current
//!   exactly while the sum is unchanged and both are alive;
//! - after a collapse into `k`, `k` gets its new best edge; a neighbour `w` gets an entry for
//!   its edge to `k` if its best edge led to `k` or to the removed vertex, or if the edge to `k`
//!   became its cheapest (its other edges are picked up when `w` or their far ends change);
//! - a popped collapse that would break the mesh is replaced by the vertex's best *allowed*
//!   edge at its quality-adjusted priority, marked final; one that would leave a sliver (see
//!   [`State::quality_factor`]) is pushed back at a raised priority, marked final, so that
//!   nothing is postponed twice.
//!
//! Ties are broken by vertex index, so the order is deterministic.

use super::collapse::{Plan, State};
use rayon::prelude::*;
use std::cmp::Ordering;

/// A heap entry: collapse `v`'s edge to `t` at priority `cost` (`f32` bits, which order like
/// the non-negative floats they encode); current while `version[v] + version[t]` equals
/// `stamp >> 1`; the low bit of `stamp` marks a final (already re-evaluated) entry.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Entry {
    cost: u32,
    v: u32,
    t: u32,
    stamp: u32,
}

impl Ord for Entry {
    /// By priority, ties to the lower vertex index (the heap pops the least).
    fn cmp(&self, o: &Self) -> Ordering {
        let key = |e: &Entry| (u64::from(e.cost) << 32) | u64::from(e.v);
        match key(self).cmp(&key(o)) {
            Ordering::Equal => (self.t, self.stamp).cmp(&(o.t, o.stamp)),
            unequal => unequal,
        }
    }
}

impl PartialOrd for Entry {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}

/// A 4-ary min-heap of entries: half the depth of a binary heap, and the four children of a
/// node share one 64-byte cache line, so a sift costs about half the cache misses.
struct QuadHeap {
    items: Vec<Entry>,
}

impl QuadHeap {
    fn from_vec(items: Vec<Entry>) -> QuadHeap {
        let mut heap = QuadHeap { items };
        for i in (0..heap.items.len() / 4 + 1).rev() {
            heap.sift_down(i);
        }
        heap
    }

    fn push(&mut self, e: Entry) {
        let mut i = self.items.len();
        self.items.push(e);
        while i > 0 {
            let parent = (i - 1) / 4;
            if self.items[parent] <= e {
                break;
            }
            self.items[i] = self.items[parent];
            i = parent;
        }
        self.items[i] = e;
    }

    fn pop(&mut self) -> Option<Entry> {
        let last = self.items.pop()?;
        if self.items.is_empty() {
            return Some(last);
        }
        let top = std::mem::replace(&mut self.items[0], last);
        self.sift_down(0);
        Some(top)
    }

    fn sift_down(&mut self, mut i: usize) {
        let n = self.items.len();
        if i >= n {
            return;
        }
        let e = self.items[i];
        loop {
            let first = 4 * i + 1;
            if first >= n {
                break;
            }
            let end = (first + 4).min(n);
            let mut best = first;
            for c in first + 1..end {
                if self.items[c] < self.items[best] {
                    best = c;
                }
            }
            if self.items[best] >= e {
                break;
            }
            self.items[i] = self.items[best];
            i = best;
        }
        self.items[i] = e;
    }
}

/// What the loop did, for [`super::SimplifyResult`].
pub(crate) struct Outcome {
    /// The largest error of a performed collapse (absolute RMS distance).
    pub worst_error: f64,
    /// Whether some collapse was refused for exceeding the error bound.
    pub skipped_for_error: bool,
}

/// The heap and each vertex's best known edge.
struct Queue {
    heap: QuadHeap,
    best_priority: Vec<f32>,
    best_target: Vec<u32>,
}

/// `priority` as heap bits (non-finite values sort last).
fn bits(priority: f64) -> u32 {
    let p = priority as f32;
    if p.is_finite() {
        p.to_bits()
    } else {
        f32::MAX.to_bits()
    }
}

impl Queue {
    /// Records and pushes `v → t` at `priority`.
    fn push(&mut self, state: &State, v: u32, t: u32, priority: f64, final_: bool) {
        let versions = state.version[v as usize].wrapping_add(state.version[t as usize]);
        let cost = bits(priority);
        self.heap.push(Entry {
            cost,
            v,
            t,
            stamp: (versions << 1) | u32::from(final_),
        });
        self.best_priority[v as usize] = f32::from_bits(cost);
        self.best_target[v as usize] = t;
    }

    /// Forgets `v`'s best edge (it has no entry now).
    fn clear(&mut self, v: u32) {
        self.best_priority[v as usize] = f32::INFINITY;
        self.best_target[v as usize] = u32::MAX;
    }
}

/// The cheapest plan among `v`'s edges, with its other end (ties: the lower index).
fn best_edge(state: &State, v: u32, around: &mut Vec<u32>) -> Option<(u32, Plan)> {
    state.neighbours(v, around);
    let mut best: Option<(u32, Plan)> = None;
    for &w in around.iter() {
        if let Some(p) = state.plan(v, w)
            && best.is_none_or(|(_, b)| p.priority < b.priority)
        {
            best = Some((w, p));
        }
    }
    best
}

/// Every vertex's best edge, computed in parallel and heapified.
fn initial(state: &State) -> Queue {
    let n = state.pos.len();
    let best: Vec<Option<(u32, f64)>> = (0..n as u32)
        .into_par_iter()
        .map_init(Vec::new, |around, v| {
            best_edge(state, v, around).map(|(t, p)| (t, p.priority))
        })
        .collect();
    let mut queue = Queue {
        heap: QuadHeap { items: Vec::new() },
        best_priority: vec![f32::INFINITY; n],
        best_target: vec![u32::MAX; n],
    };
    let mut entries = Vec::with_capacity(n);
    for (v, b) in best.into_iter().enumerate() {
        if let Some((t, priority)) = b {
            let versions = state.version[v].wrapping_add(state.version[t as usize]);
            let cost = bits(priority);
            entries.push(Entry {
                cost,
                v: v as u32,
                t,
                stamp: versions << 1,
            });
            queue.best_priority[v] = f32::from_bits(cost);
            queue.best_target[v] = t;
        }
    }
    queue.heap = QuadHeap::from_vec(entries);
    queue
}

/// Collapses edges of `state` until it has at most `target` faces, the heap runs dry, or only
/// collapses above `max_error` (absolute RMS distance) remain.
///
/// The loop's invariant: every live vertex with an allowed collapse has a current entry at
/// (or below) the priority of its best edge, or is a neighbour of a vertex whose next change
/// will give it one; stale entries are skipped when popped.
pub(crate) fn run(state: &mut State, target: usize, max_error: Option<f64>) -> Outcome {
    let mut queue = initial(state);
    let mut out = Outcome {
        worst_error: 0.0,
        skipped_for_error: false,
    };
    let mut around = Vec::new();
    while state.live_faces > target {
        let Some(e) = queue.heap.pop() else { break };
        let (v, t) = (e.v, e.t);
        let alive = state.vertex_alive[v as usize] && state.vertex_alive[t as usize];
        let versions = state.version[v as usize].wrapping_add(state.version[t as usize]);
        if !alive || versions << 1 != e.stamp & !1 {
            continue;
        }
        let Some(plan) = state.plan(v, t) else {
            continue;
        };
        let err = (plan.cost / plan.weight.max(f64::MIN_POSITIVE)).sqrt();
        if max_error.is_some_and(|m| err > m) {
            out.skipped_for_error = true;
            queue.clear(v);
            continue;
        }
        if !state.allowed(&plan) {
            reconsider(state, &mut queue, v, &mut around);
            continue;
        }
        if e.stamp & 1 == 0 {
            let factor = state.quality_factor(&plan);
            if factor > 1.0 {
                queue.push(state, v, t, plan.priority * factor, true);
                continue;
            }
        }
        state.collapse(&plan);
        out.worst_error = out.worst_error.max(err);
        after_collapse(state, &mut queue, &plan, &mut around);
    }
    out
}

/// Pushes `v`'s best allowed edge at its quality-adjusted priority, as a final entry.
fn reconsider(state: &mut State, queue: &mut Queue, v: u32, around: &mut Vec<u32>) {
    state.neighbours(v, around);
    let mut best: Option<(u32, f64)> = None;
    for &w in around.iter() {
        let Some(p) = state.plan(v, w) else { continue };
        if best.is_some_and(|(_, b)| p.priority >= b) || !state.allowed(&p) {
            continue;
        }
        let priority = p.priority * state.quality_factor(&p);
        if best.is_none_or(|(_, b)| priority < b) {
            best = Some((w, priority));
        }
    }
    match best {
        Some((w, priority)) => queue.push(state, v, w, priority, true),
        None => queue.clear(v),
    }
}

/// Re-costs around the survivor `plan.keep` (see the module docs).
fn after_collapse(state: &State, queue: &mut Queue, plan: &Plan, around: &mut Vec<u32>) {
    let (k, r) = (plan.keep, plan.remove);
    queue.clear(r);
    state.neighbours(k, around);
    let mut best: Option<(u32, f64)> = None;
    for &w in around.iter() {
        let Some(p) = state.plan(k, w) else { continue };
        if best.is_none_or(|(_, b)| p.priority < b) {
            best = Some((w, p.priority));
        }
        let wt = queue.best_target[w as usize];
        if wt == k || wt == r || (p.priority as f32) < queue.best_priority[w as usize] {
            queue.push(state, w, k, p.priority, false);
        }
    }
    match best {
        Some((w, priority)) => queue.push(state, k, w, priority, false),
        None => queue.clear(k),
    }
}
