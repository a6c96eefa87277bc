//! `phong sweep`: one render per combination of the values of one or two scene keys, laid out
//! as a labelled contact sheet; with `--terms`, each render as its ambient, diffuse, specular
//! and final images.
//!
//! Each value is set in the scene's TOML tree at its key path and the whole scene is checked
//! again by the library (see `scene_source`), so a bad value gets the scene file's message.
//! Every combination is checked before the first render, so a bad value costs no rendering.

use crate::contact_sheet::{Cell, Panel, SheetShape, assemble, sheet_size};
use crate::image::RgbImage;
use crate::key_path::{Edit, KeyValues};
use crate::output::{check_output, write_atomic};
use crate::progress;
use crate::scene_source::{SceneSource, parse_sets, size_edits};
use clap::Args;
use phong::{Aov, RenderOptions, Renderer, Scene, World};
use std::path::PathBuf;

/// Options of `phong sweep`.
#[derive(Args)]
pub struct SweepArgs {
    /// Scene file (TOML, or JSON by extension). Default: the built-in default scene.
    #[arg(value_name = "SCENE.toml")]
    scene: Option<PathBuf>,
    /// A scene key and its values, KEY=V1,V2,... (e.g. objects[0].material.shininess=1,5,50;
    /// render.shading=flat,gouraud,phong; lights[0].position=[0,3,3],[3,3,0]). The first
    /// --vary makes the columns, a second the rows. Values are TOML (strings may be
    /// written bare) and are checked like the scene file's.
    #[arg(long, value_name = "KEY=V1,V2,...")]
    vary: Vec<String>,
    /// Set a scene key for every cell, KEY=VALUE (the value whole, commas included).
    #[arg(long, value_name = "KEY=VALUE")]
    set: Vec<String>,
    /// Show each cell as four images: ambient, diffuse, specular and final. Each combination
    /// is then a row: the first --vary runs down, a second across.
    #[arg(long)]
    terms: bool,
    /// Width of each render in pixels [default: the scene's].
    #[arg(long, value_name = "W", allow_negative_numbers = true)]
    width: Option<i64>,
    /// Height of each render in pixels [default: the scene's].
    #[arg(long, value_name = "H", allow_negative_numbers = true)]
    height: Option<i64>,
    /// Worker threads [default: one per core]. The sheet is the same for any count.
    #[arg(long, value_name = "N")]
    threads: Option<usize>,
    /// The contact sheet (PNG). Each cell is a render under a band of 16-pixel label lines,
    /// 4 pixels apart.
    #[arg(short, long, value_name = "SHEET.png")]
    output: PathBuf,
}

/// The terms of `--terms`, left to right.
const TERMS: [Aov; 4] = [Aov::Ambient, Aov::Diffuse, Aov::Specular, Aov::Final];

/// The cells of the sheet in layout order (row-major), each the edits that make it, and the
/// number of columns.
struct Grid<'a> {
    cells: Vec<Vec<&'a Edit>>,
    columns: usize,
}

/// Lays out the combinations of `varies` (at most two).
fn grid(varies: &[KeyValues], terms: bool) -> Grid<'_> {
    let values = |i: usize| -> Vec<Option<&Edit>> {
        varies
            .get(i)
            .map_or_else(|| vec![None], |v| v.edits.iter().map(Some).collect())
    };
    let (first, second) = (values(0), values(1));
    // Without --terms the first key runs along the row; with it each cell is already a row of
    // four images, so the first key runs down instead.
    let (across, down) = if terms {
        (&second, &first)
    } else {
        (&first, &second)
    };
    let mut cells = Vec::new();
    for d in down {
        for a in across {
            // Edits in --vary order, so captions read the same in both layouts.
            let (one, two) = if terms { (d, a) } else { (a, d) };
            cells.push(one.iter().chain(two.iter()).copied().collect());
        }
    }
    Grid {
        cells,
        columns: across.len(),
    }
}

/// The parsed --vary options, checked: at most two, each key once.
fn parse_varies(args: &SweepArgs) -> Result<Vec<KeyValues>, String> {
    let varies = args
        .vary
        .iter()
        .map(|v| KeyValues::parse("--vary", v, false))
        .collect::<Result<Vec<_>, _>>()?;
    match varies.as_slice() {
        [] if !args.terms => Err("nothing to sweep: give --vary KEY=V1,V2,... (or --terms)".into()),
        [a, b] if a.key == b.key => Err(format!("--vary {}: the key is given twice", a.key)),
        [_, _, _, ..] => Err("at most two --vary: one makes a row, two a grid".into()),
        _ => Ok(varies),
    }
}

/// Refuses, before any rendering, a sheet whose cells would differ in size (a varied
/// `render.width` or `render.height`) or that would be too large.
fn check_sheet(
    scenes: &[Scene],
    layout: &Grid,
    varies: &[KeyValues],
    terms: bool,
) -> Result<(), String> {
    let size = |s: &Scene| (s.render.width, s.render.height);
    let (width, height) = scenes.first().map(size).ok_or("nothing to render")?;
    if scenes.iter().any(|s| size(s) != (width, height)) {
        return Err(
            "render.width and render.height cannot be varied: the cells of a sheet are one size"
                .into(),
        );
    }
    sheet_size(SheetShape {
        cells: scenes.len(),
        columns: layout.columns,
        panels: if terms { TERMS.len() } else { 1 },
        panel_width: width,
        panel_height: height,
        band_lines: varies.len() as u32 + u32::from(terms),
    })
    .map(|_| ())
}

/// Renders `world` and cuts the frame into the cell's panels: the final image, or with
/// `terms` the ambient, diffuse, specular and final ones, titled.
fn render_panels(
    renderer: &mut Renderer,
    world: &World,
    terms: bool,
) -> Result<Vec<Panel>, String> {
    let layers: &[Aov] = if terms {
        &[Aov::Ambient, Aov::Diffuse, Aov::Specular]
    } else {
        &[]
    };
    let options = RenderOptions {
        layers,
        progress: None,
    };
    let (frame, _) = renderer.render(world, &options);
    let aovs: &[Aov] = if terms { &TERMS } else { &[Aov::Final] };
    aovs.iter()
        .map(|&aov| {
            let pixels = frame.rgb8(aov, world.encoding).map_err(|e| e.to_string())?;
            Ok(Panel {
                title: terms.then(|| aov.name().to_string()),
                image: RgbImage {
                    width: frame.width,
                    height: frame.height,
                    pixels,
                },
            })
        })
        .collect()
}

pub fn run(args: &SweepArgs) -> Result<(), String> {
    check_output(&args.output, "phong sweep", &["png"])?;
    if args.threads == Some(0) {
        return Err("--threads: must be at least 1".into());
    }
    let varies = parse_varies(args)?;
    let mut fixed = size_edits(args.width, args.height);
    fixed.extend(parse_sets(&args.set)?);
    let mut source = SceneSource::open(args.scene.as_deref())?;
    let layout = grid(&varies, args.terms);
    // Every combination checked before anything is rendered.
    let scenes = layout
        .cells
        .iter()
        .map(|cell| {
            let edits: Vec<&Edit> = fixed.iter().chain(cell.iter().copied()).collect();
            source.scene_with(&edits)
        })
        .collect::<Result<Vec<_>, _>>()?;
    check_sheet(&scenes, &layout, &varies, args.terms)?;
    let mut renderer = Renderer::new(args.threads).map_err(|e| e.to_string())?;
    let bar = progress::bar(scenes.len(), "rendering cells");
    let mut cells = Vec::with_capacity(scenes.len());
    for (scene, edits) in scenes.iter().zip(&layout.cells) {
        let world = source.world(scene)?;
        cells.push(Cell {
            caption: edits.iter().map(|e| e.to_string()).collect(),
            panels: render_panels(&mut renderer, &world, args.terms)?,
        });
        bar.inc(1);
    }
    bar.finish_and_clear();
    let sheet = assemble(&cells, layout.columns)?;
    write_atomic(&args.output, &sheet.png()?)?;
    say!(
        "wrote {} ({}x{}, {} renders)",
        args.output.display(),
        sheet.width,
        sheet.height,
        cells.len()
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn kv(text: &str) -> KeyValues {
        KeyValues::parse("--vary", text, false).unwrap()
    }

    fn captions(g: &Grid) -> Vec<String> {
        g.cells
            .iter()
            .map(|c| {
                c.iter()
                    .map(|e| e.text.as_str())
                    .collect::<Vec<_>>()
                    .join(" ")
            })
            .collect()
    }

    #[test]
    fn one_key_is_a_row_and_two_a_grid() {
        let one = [kv("a=1,2,3")];
        let g = grid(&one, false);
        assert_eq!(
            (g.columns, captions(&g)),
            (3, vec!["1".into(), "2".into(), "3".into()])
        );
        let two = [kv("a=1,2"), kv("b=x,y,z")];
        let g = grid(&two, false);
        assert_eq!(g.columns, 2);
        assert_eq!(captions(&g), ["1 x", "2 x", "1 y", "2 y", "1 z", "2 z"]);
    }

    #[test]
    fn with_terms_the_first_key_runs_down() {
        let one = [kv("a=1,2,3")];
        let g = grid(&one, true);
        assert_eq!((g.columns, g.cells.len()), (1, 3));
        let two = [kv("a=1,2"), kv("b=x,y,z")];
        let g = grid(&two, true);
        assert_eq!(g.columns, 3);
        assert_eq!(captions(&g), ["1 x", "1 y", "1 z", "2 x", "2 y", "2 z"]);
        let none = grid(&[], true);
        assert_eq!((none.columns, none.cells.len()), (1, 1));
    }
}
