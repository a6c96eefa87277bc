//! Simplification keeps what the mesh carries (SPEC §6): vertices repeated along texture and
//! normal seams collapse together, so a mesh closed in its positions stays closed, and texture
//! coordinates and materials stay with their faces.

use phong::mesh::shapes::{sphere, torus};
use phong::mesh::{Mesh, load_mesh, mesh_info};
use phong::{SimplifyOptions, simplify};
use std::path::Path;

fn assets(name: &str) -> Mesh {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../assets/meshes")
        .join(name);
    load_mesh(&path).unwrap().mesh
}

#[test]
fn closed_meshes_with_seams_stay_closed_and_keep_their_coordinates_and_materials() {
    let meshes = [
        ("sphere", sphere(64)),
        ("torus", torus(64)),
        ("spot", assets("spot/spot_triangulated.obj")),
        ("six materials", assets("six_materials.obj")),
    ];
    for (name, mesh) in meshes {
        let before = mesh_info(&mesh);
        assert!(before.closed && before.manifold, "{name}: {before:?}");
        assert!(before.seam_vertices > 0, "{name} has seams");
        for ratio in [0.1, 0.01] {
            let options = SimplifyOptions {
                target_triangles: ((mesh.indices.len() as f64 * ratio).round() as usize).max(4),
                max_error: None,
                lock_boundary: false,
            };
            let out = simplify(&mesh, &options).mesh;
            let info = mesh_info(&out);
            assert!(info.closed && info.manifold, "{name} at {ratio}: {info:?}");
            assert_eq!(
                out.uvs.len(),
                out.positions.len(),
                "{name} at {ratio}: coordinates"
            );
            assert!(out.uvs.iter().all(|uv| uv.is_finite()));
            assert_eq!(out.materials, mesh.materials, "{name}");
            if !mesh.face_materials.is_empty() {
                assert_eq!(out.face_materials.len(), out.indices.len(), "{name}");
            }
        }
    }
}

/// Each surviving face keeps its input face's material: simplifying the six-material cube
/// (12 triangles) to 12 changes nothing but the order, and every face's material is the one
/// its plane had.
#[test]
fn faces_keep_their_materials() {
    let mesh = assets("six_materials.obj");
    let options = SimplifyOptions {
        target_triangles: 12,
        max_error: None,
        lock_boundary: false,
    };
    let out = simplify(&mesh, &options).mesh;
    assert_eq!(out.indices.len(), 12);
    let normal_of = |m: &Mesh, t: [u32; 3]| {
        let p = t.map(|i| m.positions[i as usize]);
        (p[1] - p[0]).cross(p[2] - p[0]).normalize()
    };
    for (t, &material) in out.indices.iter().zip(&out.face_materials) {
        let n = normal_of(&out, *t);
        let source = (mesh.indices.iter().zip(&mesh.face_materials))
            .find(|(s, _)| normal_of(&mesh, **s).dot(n) > 0.999)
            .map(|(_, &m)| m);
        assert_eq!(source, Some(material));
    }
}
