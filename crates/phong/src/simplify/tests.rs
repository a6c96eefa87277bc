//! Tests of [`simplify`](super::simplify) on built-in shapes and (with the shared meshes) on
//! the Stanford bunny.

use super::boundary::closed_fan;
use super::error::{Bvh, surface_error};
use super::*;
use crate::mesh::shapes;
use std::collections::BTreeSet;
use std::path::Path;

/// Reads a mesh with the library's loaders.
fn read_ply(path: &Path) -> Mesh {
    crate::mesh::load_mesh(path)
        .unwrap_or_else(|e| panic!("{e}"))
        .mesh
}

/// `mesh` welded by position (the shapes repeat vertices along their seams, with rounding
/// differences of about 1e-7): positions snapped to a 1e-5 grid, then welded.
fn welded(mesh: &Mesh) -> Mesh {
    let snap = |p: Vec3| (p * 1e5).round() / 1e5 + Vec3::ZERO;
    let snapped = Mesh {
        positions: mesh.positions.iter().map(|&p| snap(p)).collect(),
        ..mesh.clone()
    };
    let (positions, indices, _) = topology::weld(&snapped);
    Mesh {
        positions,
        normals: Vec::new(),
        indices,
        ..Default::default()
    }
}

fn to(target: usize) -> SimplifyOptions {
    SimplifyOptions {
        target_triangles: target,
        max_error: None,
        lock_boundary: false,
    }
}

fn assert_near_target(out: &SimplifyResult, target: usize) {
    let n = out.mesh.indices.len();
    assert_eq!(n, out.triangles_after);
    assert!(
        n <= target && n as f64 >= 0.99 * target as f64,
        "{n} triangles for {target}"
    );
}

/// Every output face faces the same way as the input surface nearest to it: the sum of the
/// unit normals of the input faces nearest to seven points spread over the face must have a
/// positive dot product with the face's normal.
fn assert_no_flips(input: &Mesh, output: &Mesh) {
    let bvh = Bvh::new(input);
    let unit_normal = |m: &Mesh, t: [u32; 3]| {
        let p = t.map(|i| m.positions[i as usize]);
        (p[1] - p[0]).cross(p[2] - p[0]).normalize_or_zero()
    };
    let weights = [
        [1.0, 1.0, 1.0],
        [4.0, 1.0, 1.0],
        [1.0, 4.0, 1.0],
        [1.0, 1.0, 4.0],
    ];
    let weights = weights
        .iter()
        .chain(&[[1.0, 1.0, 0.2], [0.2, 1.0, 1.0], [1.0, 0.2, 1.0]]);
    let mut bad = 0;
    for &t in &output.indices {
        let p = t.map(|i| output.positions[i as usize]);
        let mut around = Vec3::ZERO;
        for w in weights.clone() {
            let point = (p[0] * w[0] + p[1] * w[1] + p[2] * w[2]) / (w[0] + w[1] + w[2]);
            around += unit_normal(input, input.indices[bvh.nearest(point).1]);
        }
        if unit_normal(output, t).dot(around) <= 0.0 {
            bad += 1;
            eprintln!("face {t:?} at {p:?} is flipped against {around}");
        }
    }
    assert_eq!(bad, 0, "of {}", output.indices.len());
}

/// Simplifies a closed shape and checks count, closedness, orientation and error.
fn check_closed(input: &Mesh, target: usize, max_mean_error: f64) {
    assert!(manifold_report(input).is_closed_manifold());
    let out = simplify(input, &to(target));
    assert_near_target(&out, target);
    assert_eq!(manifold_report(&out.mesh), ManifoldReport::default());
    assert_no_flips(input, &out.mesh);
    let e = surface_error(input, &out.mesh, 20_000, 1);
    assert!(e.mean < max_mean_error, "{e:?}");
}

#[test]
fn sphere_reaches_its_target_and_stays_closed() {
    let sphere = welded(&shapes::sphere(128));
    check_closed(&sphere, sphere.indices.len() / 10, 2e-3);
}

#[test]
fn torus_reaches_its_target_and_stays_closed() {
    let torus = welded(&shapes::torus(128));
    check_closed(&torus, torus.indices.len() / 10, 2e-3);
    check_closed(&torus, 100, 2e-2);
}

#[test]
fn open_seams_stay_manifold() {
    // The raw UV sphere is open along its seam (the seam's copies differ by rounding).
    let sphere = shapes::sphere(64);
    assert!(manifold_report(&sphere).boundary_edges > 0);
    let out = simplify(&sphere, &to(500));
    assert_near_target(&out, 500);
    let report = manifold_report(&out.mesh);
    assert_eq!(
        (report.nonmanifold_edges, report.misoriented_edges),
        (0, 0),
        "{report:?}"
    );
    assert!(out.mesh.normals.is_empty());
}

#[test]
#[ignore = "needs the shared meshes"]
fn bunny_meets_targets_closed_and_unflipped() {
    let path = phong_testdata::shared_mesh("bunny.ply");
    let bunny = read_ply(&path);
    for ratio in [0.1, 0.01] {
        let target = (bunny.indices.len() as f64 * ratio) as usize;
        check_closed(&bunny, target, 2e-3);
    }
}

/// The positions of the vertices on boundary edges, as bits.
fn boundary_positions(m: &Mesh) -> BTreeSet<[u32; 3]> {
    let mut count = std::collections::BTreeMap::new();
    for t in &m.indices {
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            *count.entry((a.min(b), a.max(b))).or_insert(0) += 1;
        }
    }
    let on = count
        .iter()
        .filter(|(_, c)| **c == 1)
        .flat_map(|(e, _)| [e.0, e.1]);
    on.map(|v| m.positions[v as usize].to_array().map(f32::to_bits))
        .collect()
}

#[test]
fn locked_boundary_is_kept_bit_for_bit() {
    let mut grid = shapes::plane(24);
    // A gentle bump so that interior collapses have a cost and the grid is not trivially flat.
    for p in &mut grid.positions {
        p.y = 0.1 * (p.x * 2.0).sin() * (p.z * 3.0).cos();
    }
    let before = boundary_positions(&grid);
    let opts = SimplifyOptions {
        lock_boundary: true,
        ..to(300)
    };
    let out = simplify(&grid, &opts);
    assert!(
        out.triangles_after < grid.indices.len() / 2,
        "{}",
        out.triangles_after
    );
    assert_eq!(boundary_positions(&out.mesh), before);
    let unlocked = simplify(&grid, &to(300));
    assert_ne!(
        boundary_positions(&unlocked.mesh),
        before,
        "the lock must matter"
    );
}

#[test]
fn max_error_stops_early() {
    let sphere = shapes::sphere(64);
    let opts = SimplifyOptions {
        max_error: Some(1e-3),
        ..to(50)
    };
    let out = simplify(&sphere, &opts);
    assert!(out.stopped_by_error);
    assert!(out.triangles_after > 50);
    assert!(out.max_collapse_error <= 1e-3 && out.max_collapse_error > 0.0);
    let free = simplify(&sphere, &to(50));
    assert!(!free.stopped_by_error && free.max_collapse_error > 1e-3);
}

#[test]
fn same_input_same_output() {
    let torus = shapes::torus(96);
    let a = simplify(&torus, &to(700));
    let b = simplify(&torus, &to(700));
    assert_eq!(a, b);
}

#[test]
fn same_output_for_any_thread_count() {
    // Large enough for the passes to run their picks in parallel blocks (see `passes.rs`).
    let sphere = welded(&shapes::sphere(128));
    let target = sphere.indices.len() / 10;
    let run = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("thread pool")
            .install(|| simplify(&sphere, &to(target)))
    };
    let one = run(1);
    assert_near_target(&one, target);
    assert_eq!(manifold_report(&one.mesh), ManifoldReport::default());
    for threads in [2, 3, 4] {
        assert_eq!(run(threads), one, "{threads} threads");
    }
}

#[test]
fn a_panic_in_the_work_is_passed_on_not_a_hang() {
    // The spinner waits for the work's flag; a panic must still set it, or the join would wait
    // forever. Run on a pool of two so that the spinner really is a second thread.
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap();
    let caught = pool.install(|| {
        std::panic::catch_unwind(|| with_spinner(|| -> u32 { panic!("the work failed") }))
    });
    assert!(caught.is_err());
    assert_eq!(pool.install(|| with_spinner(|| 7)), 7);
}

/// The faces of a fan of `n` triangles around vertex 0 (rim 1..=n), closed or not, as
/// `closed_fan` reads them.
fn fan(n: u32, closed: bool) -> Vec<[u32; 3]> {
    let rim = |i: u32| 1 + i % n;
    (0..if closed { n } else { n - 1 })
        .map(|i| [0, rim(i), rim(i + 1)])
        .collect()
}

#[test]
fn closed_fan_tells_closed_fans_of_every_size_from_open_ones() {
    for n in 3..=20u32 {
        for closed in [true, false] {
            let faces = fan(n, closed);
            let ids: Vec<u32> = (0..faces.len() as u32).collect();
            // Up to 16 faces the quick test decides; beyond, it leaves them to the general one.
            let expect = closed && n <= 16;
            assert_eq!(closed_fan(0, &ids, &faces), expect, "n {n} closed {closed}");
            // The same with the centre in another corner of each face.
            let turned: Vec<[u32; 3]> = faces.iter().map(|t| [t[1], t[2], t[0]]).collect();
            assert_eq!(closed_fan(0, &ids, &turned), expect, "turned, n {n}");
        }
        // A face listed twice: an edge with three faces, not a closed fan.
        let mut faces = fan(n, true);
        faces.push(faces[0]);
        let ids: Vec<u32> = (0..faces.len() as u32).collect();
        assert!(!closed_fan(0, &ids, &faces), "doubled, n {n}");
        // Two faces flipped against their neighbours.
        let mut faces = fan(n, true);
        faces[1] = [0, faces[1][2], faces[1][1]];
        let ids: Vec<u32> = (0..faces.len() as u32).collect();
        assert!(!closed_fan(0, &ids, &faces), "flipped, n {n}");
    }
}
