//! Closed forms: a quad facing the camera must reproduce SPEC §1 at chosen pixels within 1/255,
//! for every attenuation model, light type and for Blinn-Phong. The reference below is an
//! independent f64 transcription of the equations, not the library's code.

use crate::common::{covered, pixel, render, scene};
use phong::Aov;

const W: u32 = 64;
const H: u32 = 48;
const EYE: [f64; 3] = [0.0, 0.0, 5.0];
const FOV_Y: f64 = 45.0;

type V = [f64; 3];
fn sub(a: V, b: V) -> V {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn dot(a: V, b: V) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
fn scale(a: V, s: f64) -> V {
    [a[0] * s, a[1] * s, a[2] * s]
}
fn norm(a: V) -> V {
    scale(a, 1.0 / dot(a, a).sqrt())
}

/// Where the ray through the centre of pixel (x, y) meets the plane z = 0.
fn hit_point(x: u32, y: u32) -> V {
    hit_plane(x, y, [0.0, 0.0, 1.0])
}

/// Where the ray through the centre of pixel (x, y) meets the plane through the origin with
/// normal `n`.
fn hit_plane(x: u32, y: u32, n: V) -> V {
    let t = (FOV_Y.to_radians() / 2.0).tan();
    let ndc_x = (x as f64 + 0.5) / W as f64 * 2.0 - 1.0;
    let ndc_y = 1.0 - (y as f64 + 0.5) / H as f64 * 2.0;
    let aspect = W as f64 / H as f64;
    let d = [ndc_x * t * aspect, ndc_y * t, -1.0];
    let s = -dot(EYE, n) / dot(d, n);
    [EYE[0] + d[0] * s, EYE[1] + d[1] * s, EYE[2] + d[2] * s]
}

/// The quad's normal when the +y-facing plane is rotated by `tilt` degrees about x.
fn quad_normal(tilt: f64) -> V {
    let t = tilt.to_radians();
    [0.0, t.cos(), t.sin()]
}

/// The light as the reference sees it.
enum RefLight {
    Point {
        pos: V,
        f_att: fn(f64) -> f64,
    },
    Directional {
        dir: V,
    },
    Spot {
        pos: V,
        dir: V,
        inner: f64,
        outer: f64,
    },
}

const MAT_CD: V = [0.8, 0.5, 0.3];
const MAT_CA: V = [0.2, 0.4, 0.6];
const MAT_CS: V = [1.0, 0.9, 0.7];
const KA: f64 = 0.5;
const KD: f64 = 0.7;
const KS: f64 = 0.6;
const SHININESS: f64 = 20.0;
const IA: V = [0.2, 0.18, 0.16];
const IP: V = [1.8, 1.71, 1.62];

/// SPEC §1 at point p with normal n; returns (ambient, diffuse, specular) per channel.
fn reference(p: V, n: V, light: &RefLight, blinn: bool) -> [V; 3] {
    let v = norm(sub(EYE, p));
    let (l, f) = match light {
        RefLight::Point { pos, f_att } => {
            let d = sub(*pos, p);
            (norm(d), f_att(dot(d, d).sqrt()))
        }
        RefLight::Directional { dir } => (scale(norm(*dir), -1.0), 1.0),
        RefLight::Spot {
            pos,
            dir,
            inner,
            outer,
        } => {
            let d = sub(*pos, p);
            let l = norm(d);
            let cos_t = -dot(l, norm(*dir));
            let (ci, co) = (inner.to_radians().cos(), outer.to_radians().cos());
            let t = ((cos_t - co) / (ci - co)).clamp(0.0, 1.0);
            (
                l,
                t * t * (3.0 - 2.0 * t) * (1.0 - (dot(d, d).sqrt() / 30.0).powi(2)),
            )
        }
    };
    let n_dot_l = dot(n, l);
    let r = sub(scale(n, 2.0 * n_dot_l), l);
    let lobe = if blinn {
        dot(n, norm([l[0] + v[0], l[1] + v[1], l[2] + v[2]]))
    } else {
        dot(v, r)
    };
    let spec = if n_dot_l > 0.0 {
        lobe.max(0.0).powf(SHININESS)
    } else {
        0.0
    };
    let mut out = [[0.0; 3]; 3];
    for c in 0..3 {
        out[0][c] = IA[c] * KA * MAT_CA[c];
        out[1][c] = IP[c] * f * KD * MAT_CD[c] * n_dot_l.max(0.0);
        out[2][c] = IP[c] * f * KS * MAT_CS[c] * spec;
    }
    out
}

fn quantize(v: f64) -> i32 {
    (v.clamp(0.0, 1.0) * 255.0).round() as i32
}

/// A quad [−1.5, 1.5]² at z = 0 facing the camera, lit by `light_toml`.
fn quad_scene(light_toml: &str, specular: &str) -> String {
    tilted_quad_scene(light_toml, specular, 90.0)
}

/// The quad rotated by `tilt` degrees about x from the +y-facing plane (90 faces the camera).
fn tilted_quad_scene(light_toml: &str, specular: &str, tilt: f64) -> String {
    format!(
        r#"
[render]
width = {W}
height = {H}
specular = "{specular}"
[camera]
position = [0.0, 0.0, 5.0]
fov_y = {FOV_Y}
[ambient]
color = [1.0, 0.9, 0.8]
intensity = 0.2
[[lights]]
color = [1.0, 0.95, 0.9]
intensity = 1.8
{light_toml}
[[objects]]
primitive = "plane"
rotate = [{tilt}, 0.0, 0.0]
scale = 1.5
[objects.material]
color = [0.8, 0.5, 0.3]
ambient_color = [0.2, 0.4, 0.6]
specular_color = [1.0, 0.9, 0.7]
ka = 0.5
kd = 0.7
ks = 0.6
shininess = 20.0
"#
    )
}

const PIXELS: [(u32, u32); 6] = [(32, 24), (20, 15), (44, 30), (28, 34), (16, 38), (47, 9)];

fn check(light_toml: &str, light: RefLight, blinn: bool) {
    check_tilted(light_toml, light, blinn, 90.0, &PIXELS);
}

fn check_tilted(light_toml: &str, light: RefLight, blinn: bool, tilt: f64, pixels: &[(u32, u32)]) {
    let specular = if blinn { "blinn" } else { "phong" };
    let frame = render(&scene(&tilted_quad_scene(light_toml, specular, tilt)));
    let n = quad_normal(tilt);
    for &(x, y) in pixels {
        assert!(
            covered(&frame, x, y),
            "pixel ({x}, {y}) should be on the quad"
        );
        let terms = reference(hit_plane(x, y, n), n, &light, blinn);
        let total: V = std::array::from_fn(|c| terms[0][c] + terms[1][c] + terms[2][c]);
        for (aov, want) in [
            (Aov::Ambient, terms[0]),
            (Aov::Diffuse, terms[1]),
            (Aov::Specular, terms[2]),
            (Aov::Final, total),
        ] {
            let got = pixel(&frame, aov, x, y);
            for c in 0..3 {
                let diff = (got[c] as i32 - quantize(want[c])).abs();
                assert!(
                    diff <= 1,
                    "{light_toml} {specular}: {aov} at ({x}, {y}) channel {c}: got {}, want {:.3}",
                    got[c],
                    want[c] * 255.0
                );
            }
        }
    }
}

const LIGHT_POS: V = [0.6, 0.4, 1.5];
const POS: &str = "position = [0.6, 0.4, 1.5]";

#[test]
fn quad_matches_formula_with_window_attenuation() {
    let f = |d: f64| (1.0 - (d / 3.0) * (d / 3.0)).max(0.0);
    let toml = format!("{POS}\nattenuation = {{ model = \"window\", radius = 3.0 }}");
    check(
        &toml,
        RefLight::Point {
            pos: LIGHT_POS,
            f_att: f,
        },
        false,
    );
}

#[test]
fn tilted_quad_matches_formula_with_perspective_correct_positions() {
    // Tilted away from the camera, w varies across the quad: affine interpolation of the
    // position would put the light's fall-off and highlight in the wrong place.
    let f = |d: f64| (1.0 - (d / 2.5) * (d / 2.5)).max(0.0);
    let toml = "position = [0.2, 0.6, 0.8]\nattenuation = { model = \"window\", radius = 2.5 }";
    let (n, tilt) = (quad_normal(35.0), 35f64.to_radians());
    let along = [0.0, -tilt.sin(), tilt.cos()];
    let pixels: Vec<(u32, u32)> = (0..H)
        .step_by(2)
        .flat_map(|y| (0..W).step_by(3).map(move |x| (x, y)))
        .filter(|&(x, y)| {
            let p = hit_plane(x, y, n);
            p[0].abs() < 1.35 && dot(p, along).abs() < 1.35
        })
        .collect();
    assert!(pixels.len() > 40, "{} pixels on the quad", pixels.len());
    check_tilted(
        toml,
        RefLight::Point {
            pos: [0.2, 0.6, 0.8],
            f_att: f,
        },
        false,
        35.0,
        &pixels,
    );
}

#[test]
fn quad_matches_formula_with_inverse_square_attenuation() {
    let toml = format!("{POS}\nattenuation = {{ model = \"inverse_square\" }}");
    let f = |d: f64| 1.0 / (d * d);
    check(
        &toml,
        RefLight::Point {
            pos: LIGHT_POS,
            f_att: f,
        },
        false,
    );
}

#[test]
fn quad_matches_formula_with_quadratic_attenuation() {
    let toml = format!(
        "{POS}\nattenuation = {{ model = \"quadratic\", constant = 0.5, linear = 0.2, quadratic = 0.1 }}"
    );
    let f = |d: f64| 1.0 / (0.5 + 0.2 * d + 0.1 * d * d);
    check(
        &toml,
        RefLight::Point {
            pos: LIGHT_POS,
            f_att: f,
        },
        false,
    );
}

#[test]
fn quad_matches_formula_without_attenuation() {
    let toml = format!("{POS}\nattenuation = {{ model = \"none\" }}");
    check(
        &toml,
        RefLight::Point {
            pos: LIGHT_POS,
            f_att: |_| 1.0,
        },
        false,
    );
}

#[test]
fn quad_matches_formula_with_blinn_specular() {
    let f = |d: f64| (1.0 - (d / 3.0) * (d / 3.0)).max(0.0);
    let toml = format!("{POS}\nattenuation = {{ model = \"window\", radius = 3.0 }}");
    check(
        &toml,
        RefLight::Point {
            pos: LIGHT_POS,
            f_att: f,
        },
        true,
    );
}

#[test]
fn quad_matches_formula_with_directional_light() {
    let toml = "type = \"directional\"\ndirection = [-0.3, -0.2, -1.0]";
    check(
        toml,
        RefLight::Directional {
            dir: [-0.3, -0.2, -1.0],
        },
        false,
    );
}

#[test]
fn quad_matches_formula_with_spot_light() {
    let toml = "type = \"spot\"\nposition = [0.3, 0.0, 2.0]\ndirection = [0.0, 0.0, -1.0]\n\
                inner_angle = 15.0\nouter_angle = 35.0\nattenuation = { model = \"window\", radius = 30.0 }";
    let light = RefLight::Spot {
        pos: [0.3, 0.0, 2.0],
        dir: [0.0, 0.0, -1.0],
        inner: 15.0,
        outer: 35.0,
    };
    check(toml, light, false);
}

#[test]
fn specular_and_diffuse_vanish_when_light_is_behind_surface() {
    let toml = "position = [0.0, 0.0, -1.0]\nattenuation = { model = \"none\" }";
    let frame = render(&scene(&quad_scene(toml, "phong")));
    // The quad faces the camera; its front side gets no direct light at all.
    for (x, y) in PIXELS {
        assert_eq!(pixel(&frame, Aov::Specular, x, y), [0, 0, 0]);
        assert_eq!(pixel(&frame, Aov::Diffuse, x, y), [0, 0, 0]);
        assert_eq!(
            pixel(&frame, Aov::Final, x, y),
            pixel(&frame, Aov::Ambient, x, y)
        );
    }
}

#[test]
fn ambient_only_is_flat() {
    let mut s = scene(&quad_scene("", "phong"));
    s.lights.clear();
    s.objects[0].primitive = Some(phong::scene::Primitive::Sphere);
    let frame = render(&s);
    let want = [0.2 * 0.5 * 0.2, 0.18 * 0.5 * 0.4, 0.16 * 0.5 * 0.6].map(quantize);
    let mut count = 0;
    for y in 0..H {
        for x in 0..W {
            if covered(&frame, x, y) {
                count += 1;
                let got = pixel(&frame, Aov::Final, x, y).map(i32::from);
                assert_eq!(got, want, "({x}, {y})");
            }
        }
    }
    assert!(
        count > 300,
        "the sphere should cover many pixels, got {count}"
    );
}

#[test]
fn specular_peaks_where_view_and_reflection_align() {
    // Light and eye symmetric about the quad's normal through (0.5, 0, 0): the mirror point.
    let toml = "type = \"point\"\nposition = [1.0, 0.0, 5.0]\nattenuation = { model = \"none\" }";
    let frame = render(&scene(&quad_scene(toml, "phong")));
    // The blue channel (Ip·ks·Cs = 0.68) does not saturate; take the centroid of the maxima.
    let spec = |x, y| pixel(&frame, Aov::Specular, x, y)[2];
    let top = (0..H)
        .flat_map(|y| (0..W).map(move |x| (x, y)))
        .map(|(x, y)| spec(x, y))
        .max()
        .unwrap();
    assert!(top > 150, "peak value {top}");
    let peaks: Vec<V> = (0..H)
        .flat_map(|y| (0..W).map(move |x| (x, y)))
        .filter(|&(x, y)| spec(x, y) == top)
        .map(|(x, y)| hit_point(x, y))
        .collect();
    let p = scale(
        peaks
            .iter()
            .fold([0.0; 3], |a, q| [a[0] + q[0], a[1] + q[1], 0.0]),
        1.0 / peaks.len() as f64,
    );
    assert!(
        (p[0] - 0.5).abs() < 0.1 && p[1].abs() < 0.1,
        "peak at {p:?}"
    );
}

/// The linear depth image (`depth_linear`) is the distance along the view axis, from near
/// (0) to far (1): on the quad tilted by 60° it follows `5 − z` of the point each pixel sees,
/// to within 2 of its 65,535 codes, and is 1 (white) where nothing is drawn.
#[test]
fn linear_depth_is_the_distance_along_the_view_axis() {
    let scene = scene(&tilted_quad_scene("type = \"directional\"", "phong", 60.0));
    let world = scene.to_world(std::path::Path::new(".")).unwrap();
    let (near, far) = (f64::from(world.camera.near), f64::from(world.camera.far));
    let frame = render(&scene);
    let linear = frame.linear_depth();
    let n = quad_normal(60.0);
    let (mut checked, mut worst) = (0, 0.0_f64);
    for y in 0..H {
        for x in 0..W {
            let got = f64::from(linear[(y * W + x) as usize]);
            let want = if covered(&frame, x, y) {
                checked += 1;
                ((EYE[2] - hit_plane(x, y, n)[2]) - near) / (far - near)
            } else {
                1.0
            };
            worst = worst.max((got - want).abs() * 65535.0);
        }
    }
    assert!(checked > 500, "{checked} covered pixels");
    assert!(worst <= 2.0, "linear depth off by {worst:.2} codes");
    let png = frame
        .png(Aov::DepthLinear, phong::Encoding::Linear)
        .unwrap();
    assert_eq!(&png[1..4], b"PNG");
}
