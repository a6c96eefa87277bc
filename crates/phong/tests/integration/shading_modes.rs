//! Flat, Gouraud and Phong shading differ where they must on a coarse sphere.

use crate::common::{covered, pixel, render, scene};
use phong::scene::Scene;
use phong::{Aov, Shading};
use std::collections::HashSet;

fn coarse_sphere(shading: &str) -> Scene {
    scene(&format!(
        "[render]\nwidth = 96\nheight = 96\nshading = \"{shading}\"\n\
         [camera]\nposition = [0.0, 0.0, 4.0]\n\
         [[lights]]\nposition = [1.0, 1.5, 4.0]\nattenuation = {{ model = \"none\" }}\n\
         [[objects]]\nprimitive = \"sphere\"\nresolution = 8\n\
         [objects.material]\nks = 1.0\nshininess = 60.0\n"
    ))
}

fn peak(frame: &phong::Frame, aov: Aov) -> u8 {
    (0..96)
        .flat_map(|y| (0..96).map(move |x| (x, y)))
        .map(|(x, y)| pixel(frame, aov, x, y)[0])
        .max()
        .unwrap()
}

#[test]
fn flat_gouraud_and_phong_differ_on_a_coarse_sphere() {
    let flat = render(&coarse_sphere("flat"));
    let gouraud = render(&coarse_sphere("gouraud"));
    let phong = render(&coarse_sphere("phong"));
    // Same geometry, so the same silhouette.
    assert_eq!(flat.depth, gouraud.depth);
    assert_eq!(gouraud.depth, phong.depth);
    // Flat: one colour per triangle, so at most as many colours as the 8×4 sphere's 48 faces.
    let mut colours = HashSet::new();
    for y in 0..96 {
        for x in 0..96 {
            if covered(&flat, x, y) {
                colours.insert(pixel(&flat, Aov::Final, x, y));
            }
        }
    }
    assert!(
        colours.len() <= 48,
        "flat shading produced {} colours",
        colours.len()
    );
    // Gouraud interpolates: many more colours than faces.
    let mut smooth = HashSet::new();
    for y in 0..96 {
        for x in 0..96 {
            smooth.insert(pixel(&gouraud, Aov::Final, x, y));
        }
    }
    assert!(
        smooth.len() > 200,
        "gouraud produced only {} colours",
        smooth.len()
    );
    // A sharp highlight inside a big face: Phong finds it, Gouraud misses most of it.
    let (pg, pp) = (peak(&gouraud, Aov::Specular), peak(&phong, Aov::Specular));
    assert!(
        pp > 200 && pg + 100 < pp,
        "specular peak: gouraud {pg}, phong {pp}"
    );
    assert_ne!(
        flat.rgb8(Aov::Final, Default::default()),
        gouraud.rgb8(Aov::Final, Default::default())
    );
}

#[test]
fn shading_mode_names_round_trip_through_scene() {
    for (name, mode) in [
        ("flat", Shading::Flat),
        ("gouraud", Shading::Gouraud),
        ("phong", Shading::Phong),
    ] {
        assert_eq!(coarse_sphere(name).render.shading, mode);
    }
}
