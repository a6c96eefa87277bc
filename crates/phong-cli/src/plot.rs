//! `phong plot`: the reflection model's curves as a PNG or an SVG, drawn with `plotters`.
//! No system font is needed: text is measured with the embedded font (plotters' `ab_glyph`
//! feature) and, in PNGs, drawn with it by [`GlyphBackend`]; the SVG names the family
//! `sans-serif`. PNGs are drawn at twice their size and averaged down 2×2, so that lines and
//! text are smooth (plotters' bitmap lines are not anti-aliased).
//!
//! - `attenuation`: `f_att(d)` of each point and spot light of the scene (the library's own
//!   `Attenuation::factor`, as the viewer's live plot shows), beside the inverse-square law.
//! - `lobe`: the specular lobe `max(cos α, 0)^n` against α for each shininess n.
//! - `falloff`: the diffuse term `kd·max(cos θ, 0)` against θ, beside the unclamped `cos θ`.

use crate::image::RgbImage;
use crate::output::{check_output, write_atomic};
use crate::plot_text::GlyphBackend;
use crate::scene_source::{SceneSource, parse_sets};
use crate::text::{FONT_BYTES, font};
use clap::{Args, ValueEnum};
use phong::{Attenuation, LightKind, World};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::PathBuf;

/// Options of `phong plot`.
#[derive(Args)]
pub struct PlotArgs {
    /// Which curve.
    #[arg(value_enum)]
    kind: PlotKind,
    /// Scene file whose lights (attenuation) or materials (lobe, falloff) are plotted. Default:
    /// the built-in default scene's lights; n = 1, 5, 50; kd = 1.
    #[arg(value_name = "SCENE.toml")]
    scene: Option<PathBuf>,
    /// Set a scene key first, KEY=VALUE (as `phong sweep --set`).
    #[arg(long, value_name = "KEY=VALUE")]
    set: Vec<String>,
    /// The shininess values of `lobe`, e.g. 1,5,50 [default: the scene's, or 1, 5, 50].
    #[arg(long, value_name = "N,...", value_delimiter = ',')]
    shininess: Vec<f32>,
    /// The largest distance of `attenuation` [default: the largest window radius, else twice
    /// the camera's distance to its target].
    #[arg(long, value_name = "D")]
    max_distance: Option<f64>,
    /// Plot width in pixels.
    #[arg(long, value_name = "W", default_value_t = 640)]
    width: u32,
    /// Plot height in pixels.
    #[arg(long, value_name = "H", default_value_t = 400)]
    height: u32,
    /// The plot: .png or .svg.
    #[arg(short, long, value_name = "OUT.png|OUT.svg")]
    output: PathBuf,
}

/// The curves `phong plot` draws.
#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum PlotKind {
    /// f_att(d) of the scene's lights.
    Attenuation,
    /// The specular lobe max(cos α, 0)^n.
    Lobe,
    /// The diffuse term kd·max(cos θ, 0).
    Falloff,
}

/// One curve: its legend and its points.
struct Curve {
    label: String,
    points: Vec<(f64, f64)>,
    /// A reference drawn dashed and grey (the inverse-square law, the unclamped cosine).
    reference: bool,
}

/// Everything a chart shows.
struct Chart {
    title: String,
    x_desc: &'static str,
    y_desc: &'static str,
    x_range: std::ops::Range<f64>,
    y_range: std::ops::Range<f64>,
    curves: Vec<Curve>,
}

/// PNGs are drawn this many times larger in each direction, then averaged down.
const SUPERSAMPLE: u32 = 2;
/// Samples per curve.
const SAMPLES: usize = 361;
/// The curves' colours, in order.
const COLOURS: [RGBColor; 6] = [
    RGBColor(200, 60, 40),
    RGBColor(40, 100, 200),
    RGBColor(30, 150, 70),
    RGBColor(160, 70, 180),
    RGBColor(220, 140, 20),
    RGBColor(20, 160, 170),
];

/// `count` evenly spaced values from `a` to `b` inclusive.
fn linspace(a: f64, b: f64, count: usize) -> impl Iterator<Item = f64> {
    (0..count).map(move |i| a + (b - a) * i as f64 / (count - 1) as f64)
}

/// `f` sampled over `range`, keeping the points inside `y_range` (so `1/d²` starts where it
/// falls below the top instead of running off the chart).
fn sample(
    range: &std::ops::Range<f64>,
    y: &std::ops::Range<f64>,
    f: impl Fn(f64) -> f64,
) -> Vec<(f64, f64)> {
    linspace(range.start, range.end, SAMPLES)
        .map(|x| (x, f(x)))
        .filter(|(_, v)| v.is_finite() && y.contains(v))
        .collect()
}

/// How an attenuation reads in a legend.
fn describe(attenuation: Attenuation) -> String {
    match attenuation {
        Attenuation::Window { radius } => format!("window: max(1 − (d/{radius})², 0)"),
        Attenuation::InverseSquare => "inverse_square: 1/d²".into(),
        Attenuation::Quadratic {
            constant,
            linear,
            quadratic,
        } => format!("quadratic: 1/({constant} + {linear}·d + {quadratic}·d²)"),
        Attenuation::None => "none: 1".into(),
    }
}

fn attenuation_chart(
    world: &World,
    name: &str,
    max_distance: Option<f64>,
) -> Result<Chart, String> {
    let lights: Vec<(usize, Attenuation)> = world
        .lights
        .iter()
        .enumerate()
        .filter_map(|(i, light)| match light.kind {
            LightKind::Point { attenuation, .. } | LightKind::Spot { attenuation, .. } => {
                Some((i, attenuation))
            }
            LightKind::Directional { .. } => None,
        })
        .collect();
    if lights.is_empty() {
        return Err(format!(
            "{name}: no point or spot lights to plot (directional lights are not attenuated)"
        ));
    }
    let widest = lights
        .iter()
        .filter_map(|(_, a)| match a {
            Attenuation::Window { radius } => Some(f64::from(*radius)),
            _ => None,
        })
        .fold(None, |m: Option<f64>, r| Some(m.map_or(r, |m| m.max(r))));
    let camera = f64::from((world.camera.position - world.camera.target).length());
    let d_max = max_distance.or(widest).unwrap_or(2.0 * camera).max(1e-3);
    if !d_max.is_finite() {
        return Err(format!(
            "--max-distance must be a positive number, got {d_max}"
        ));
    }
    let (x_range, y_range) = (0.0..d_max, 0.0..1.05);
    let mut curves: Vec<Curve> = lights
        .iter()
        .map(|&(i, a)| Curve {
            label: format!("lights[{i}]  {}", describe(a)),
            points: sample(&x_range, &y_range, |d| f64::from(a.factor(d as f32))),
            reference: false,
        })
        .collect();
    if !lights.iter().any(|(_, a)| *a == Attenuation::InverseSquare) {
        curves.push(Curve {
            label: "1/d², the inverse-square law".into(),
            points: sample(&x_range, &y_range, |d| 1.0 / (d * d)),
            reference: true,
        });
    }
    Ok(Chart {
        title: format!("attenuation f_att(d) of {name}'s lights"),
        x_desc: "d: distance from the point to the light",
        y_desc: "f_att(d)",
        x_range,
        y_range,
        curves,
    })
}

/// The distinct values of `values` in the order first seen (bitwise equal counts as equal).
fn distinct(values: impl Iterator<Item = f32>) -> Vec<f32> {
    let mut out: Vec<f32> = Vec::new();
    for v in values {
        if !out.iter().any(|o| o.to_bits() == v.to_bits()) {
            out.push(v);
        }
    }
    out
}

fn lobe_chart(shininess: &[f32]) -> Chart {
    let (x_range, y_range) = (-90.0..90.0, 0.0..1.05);
    let curves = shininess
        .iter()
        .map(|&n| Curve {
            label: format!("n = {n}"),
            // 0^0 = 1 (SPEC §1), as f64::powf gives.
            points: sample(&x_range, &y_range, |a: f64| {
                a.to_radians().cos().max(0.0).powf(f64::from(n))
            }),
            reference: false,
        })
        .collect();
    Chart {
        title: "specular lobe max(cos α, 0)^n, α the angle between R and V".into(),
        x_desc: "α (degrees)",
        y_desc: "max(V·R, 0)^n",
        x_range,
        y_range,
        curves,
    }
}

fn falloff_chart(kds: &[f32]) -> Chart {
    let (x_range, y_range) = (-180.0..180.0, -1.05..1.05);
    let mut curves: Vec<Curve> = kds
        .iter()
        .map(|&kd| Curve {
            label: format!("kd = {kd}: kd·max(cos θ, 0)"),
            points: sample(&x_range, &y_range, |t: f64| {
                f64::from(kd) * t.to_radians().cos().max(0.0)
            }),
            reference: false,
        })
        .collect();
    curves.push(Curve {
        label: "cos θ = L·n, unclamped".into(),
        points: sample(&x_range, &y_range, |t: f64| t.to_radians().cos()),
        reference: true,
    });
    Chart {
        title: "diffuse falloff max(L·n, 0) = max(cos θ, 0)".into(),
        x_desc: "θ: angle between L and n (degrees)",
        y_desc: "diffuse factor",
        x_range,
        y_range,
        curves,
    }
}

/// A tick label: whole numbers without decimals, others with one; never `-0`.
fn tick(v: &f64) -> String {
    let v = if v.abs() < 1e-9 { 0.0 } else { *v };
    if (v - v.round()).abs() < 1e-9 {
        format!("{}", v.round() as i64)
    } else {
        format!("{v:.1}")
    }
}

/// Draws `chart` on `root` (any plotters backend), every length multiplied by `scale`.
fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    chart: &Chart,
    scale: u32,
) -> Result<(), String> {
    let fail = |e: DrawingAreaErrorKind<DB::ErrorType>| format!("plot: {e}");
    let (s, px) = (scale as i32, f64::from(scale));
    root.fill(&WHITE).map_err(fail)?;
    let mut ctx = ChartBuilder::on(root)
        .caption(&chart.title, ("sans-serif", 17.0 * px))
        .margin(14 * s)
        .x_label_area_size(40 * s)
        .y_label_area_size(48 * s)
        .build_cartesian_2d(chart.x_range.clone(), chart.y_range.clone())
        .map_err(fail)?;
    ctx.configure_mesh()
        .x_desc(chart.x_desc)
        .y_desc(chart.y_desc)
        .x_label_formatter(&tick)
        .y_label_formatter(&tick)
        .label_style(("sans-serif", 13.0 * px))
        .axis_desc_style(("sans-serif", 13.0 * px))
        .bold_line_style(RGBColor(215, 215, 215).stroke_width(scale))
        .light_line_style(RGBColor(242, 242, 242).stroke_width(scale))
        .axis_style(RGBColor(90, 90, 90).stroke_width(scale))
        .draw()
        .map_err(fail)?;
    let mut next_colour = COLOURS.iter().cycle();
    for curve in &chart.curves {
        let style = if curve.reference {
            RGBColor(140, 140, 140).stroke_width(scale)
        } else {
            next_colour
                .next()
                .copied()
                .unwrap_or(BLACK)
                .stroke_width(2 * scale)
        };
        let points = curve.points.iter().copied();
        let drawn = if curve.reference {
            ctx.draw_series(DashedLineSeries::new(points, 6 * s, 4 * s, style))
        } else {
            ctx.draw_series(LineSeries::new(points, style))
        };
        drawn
            .map_err(fail)?
            .label(&curve.label)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20 * s, y)], style));
    }
    ctx.configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .label_font(("sans-serif", 13.0 * px))
        .margin(10 * s)
        .legend_area_size(30 * s)
        .background_style(WHITE.mix(0.85))
        .border_style(RGBColor(180, 180, 180).stroke_width(scale))
        .draw()
        .map_err(fail)?;
    root.present().map_err(fail)
}

/// `image` averaged down by `factor` in each direction (sizes divisible by it), rounding.
fn downsample(image: &RgbImage, factor: u32) -> RgbImage {
    let (w, h) = (image.width / factor, image.height / factor);
    let n = factor * factor;
    let mut pixels = Vec::with_capacity(3 * w as usize * h as usize);
    for y in 0..h {
        for x in 0..w {
            for c in 0..3 {
                let mut sum = 0u32;
                for sy in 0..factor {
                    for sx in 0..factor {
                        let i = 3 * ((y * factor + sy) * image.width + x * factor + sx) + c;
                        sum += u32::from(image.pixels[i as usize]);
                    }
                }
                pixels.push(((sum + n / 2) / n) as u8);
            }
        }
    }
    RgbImage {
        width: w,
        height: h,
        pixels,
    }
}

/// Hands the embedded font to plotters (once) as its `sans-serif`.
fn register_font() -> Result<(), String> {
    static REGISTERED: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| {
        plotters::style::register_font("sans-serif", FontStyle::Normal, FONT_BYTES).is_ok()
    });
    ok.then_some(())
        .ok_or_else(|| "the embedded font: plotters could not read it".into())
}

/// The chart `args` asks for.
fn chart(args: &PlotArgs) -> Result<Chart, String> {
    let edits = parse_sets(&args.set)?;
    let scene_given = args.scene.is_some() || !edits.is_empty();
    let world = || -> Result<(World, String), String> {
        let mut source = SceneSource::open(args.scene.as_deref())?;
        let scene = source.scene_with(&edits.iter().collect::<Vec<_>>())?;
        let name = match &args.scene {
            Some(path) => path.file_name().map_or_else(
                || path.display().to_string(),
                |n| n.to_string_lossy().into(),
            ),
            None => "the default scene".into(),
        };
        Ok((source.world(&scene)?, name))
    };
    Ok(match args.kind {
        PlotKind::Attenuation => {
            let (world, name) = world()?;
            attenuation_chart(&world, &name, args.max_distance)?
        }
        PlotKind::Lobe => {
            let shininess = match (&args.shininess[..], scene_given) {
                ([], true) => distinct(world()?.0.materials.iter().map(|m| m.shininess)),
                ([], false) => vec![1.0, 5.0, 50.0],
                (given, _) => given.to_vec(),
            };
            if let Some(bad) = shininess.iter().find(|n| !(n.is_finite() && **n >= 0.0)) {
                return Err(format!("--shininess must be ≥ 0, got {bad}"));
            }
            lobe_chart(&shininess)
        }
        PlotKind::Falloff => {
            let kds = if scene_given {
                distinct(world()?.0.materials.iter().map(|m| m.kd))
            } else {
                vec![1.0]
            };
            falloff_chart(&kds)
        }
    })
}

pub fn run(args: &PlotArgs) -> Result<(), String> {
    let format = check_output(&args.output, "phong plot", &["png", "svg"])?;
    if !(64..=8192).contains(&args.width) || !(64..=8192).contains(&args.height) {
        return Err(format!(
            "--width and --height must be in [64, 8192], got {}x{}",
            args.width, args.height
        ));
    }
    let chart = chart(args)?;
    register_font()?;
    let size = (args.width, args.height);
    let bytes = if format == "svg" {
        let mut svg = String::new();
        draw(
            &SVGBackend::with_string(&mut svg, size).into_drawing_area(),
            &chart,
            1,
        )?;
        svg.into_bytes()
    } else {
        let (w, h) = (args.width * SUPERSAMPLE, args.height * SUPERSAMPLE);
        let mut image = RgbImage::filled(w, h, [255; 3]);
        let backend = GlyphBackend {
            inner: BitMapBackend::with_buffer(&mut image.pixels, (w, h)),
            font: font()?,
        };
        draw(&backend.into_drawing_area(), &chart, SUPERSAMPLE)?;
        downsample(&image, SUPERSAMPLE).png()?
    };
    write_atomic(&args.output, &bytes)?;
    say!(
        "wrote {} ({}x{})",
        args.output.display(),
        args.width,
        args.height
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn attenuation_of_the_default_scene_has_a_curve_per_light_and_the_law() {
        let world = phong::Scene::default_scene()
            .to_world(std::path::Path::new("."))
            .unwrap();
        let chart = attenuation_chart(&world, "default", None).unwrap();
        assert_eq!(chart.curves.len(), world.lights.len() + 1);
        // The widest window reaches zero at the chart's right edge.
        let last = chart.curves[0].points.last().unwrap();
        assert!(last.0 <= chart.x_range.end);
        // 1/d² is cut where it leaves the chart, not drawn above it.
        let law = chart.curves.last().unwrap();
        assert!(law.points.iter().all(|(_, y)| *y < 1.05));
    }

    #[test]
    fn lobe_narrows_as_shininess_grows() {
        let chart = lobe_chart(&[1.0, 50.0]);
        let at_30 = |c: &Curve| {
            c.points
                .iter()
                .find(|(a, _)| (*a - 30.0).abs() < 0.3)
                .unwrap()
                .1
        };
        assert!(at_30(&chart.curves[1]) < at_30(&chart.curves[0]));
    }

    #[test]
    fn distinct_keeps_first_appearances() {
        assert_eq!(
            distinct([5.0, 1.0, 5.0, 50.0].into_iter()),
            vec![5.0, 1.0, 50.0]
        );
        assert_eq!(tick(&-1e-17), "0");
        assert_eq!((tick(&-80.0), tick(&0.25)), ("-80".into(), "0.2".into()));
    }
}
