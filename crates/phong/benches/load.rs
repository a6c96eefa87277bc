//! Load-time benchmark of the 1.2 M-triangle `bunny_1m.ply` (one of the shared meshes: it fails,
//! saying where it looked, when they are absent): reading and parsing it, and the smooth normals
//! that a mesh without its own gets before it is drawn.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use phong::mesh::corner_normals::DEFAULT_CREASE_ANGLE;
use phong::mesh::{MeshFormat, load_mesh, load_mesh_bytes};

/// Loads `bunny_1m.ply` from disk and from memory, and times reading its bytes alone.
fn load_bunny_1m(c: &mut Criterion) {
    let path = phong_testdata::shared_mesh("bunny_1m.ply");
    c.bench_function("load bunny_1m.ply", |b| {
        b.iter(|| black_box(load_mesh(&path).expect("bunny_1m.ply loads")))
    });
    let bytes = std::fs::read(&path).expect("bunny_1m.ply reads");
    c.bench_function("parse bunny_1m.ply from memory", |b| {
        b.iter(|| {
            let loaded = load_mesh_bytes(&bytes, MeshFormat::Ply, &path);
            black_box(loaded.expect("bunny_1m.ply parses"))
        })
    });
    c.bench_function("read bunny_1m.ply bytes", |b| {
        b.iter(|| black_box(std::fs::read(&path).expect("bunny_1m.ply reads")))
    });
    let mesh = load_mesh(&path).expect("bunny_1m.ply loads").mesh;
    c.bench_function("smooth normals of bunny_1m.ply", |b| {
        b.iter(|| black_box(mesh.smooth_normals(DEFAULT_CREASE_ANGLE)))
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = load_bunny_1m
}
criterion_main!(benches);
