//! Contact sheets: a grid of equally sized cells, each one or more panels (images) side by side
//! under a label band, on a dark background.
//!
//! Geometry, fixed so that a sheet's size follows from its grid alone: cells and panels are
//! [`GAP`] pixels apart and from the sheet's edges; a cell's band has one [`LINE_HEIGHT`] line
//! per caption line, plus one for the panels' titles when they have any. So a grid of `c × r`
//! cells of `p` panels of `w × h` pixels with `l` band lines is
//! `c·(p·w + (p−1)·GAP) + (c+1)·GAP` wide and `r·(l·LINE_HEIGHT + h) + (r+1)·GAP` high.

use crate::image::RgbImage;
use crate::text::{LINE_HEIGHT, TextBox, draw_line, font};

/// Pixels between cells, between panels, and around the sheet.
pub const GAP: u32 = 4;
/// The sheet's background.
pub const BACKGROUND: [u8; 3] = [24, 24, 28];
/// The labels' colour.
pub const INK: [u8; 3] = [235, 235, 235];
/// The panel titles' colour (dimmer than the captions).
pub const TITLE_INK: [u8; 3] = [170, 175, 185];

/// One image of a cell, with an optional title above it (`diffuse`).
pub struct Panel {
    /// Drawn above this panel, in the band's last line.
    pub title: Option<String>,
    /// The picture.
    pub image: RgbImage,
}

/// One cell: caption lines (`objects[0].material.shininess=5`) over its panels.
pub struct Cell {
    /// One line each, at the top of the band.
    pub caption: Vec<String>,
    /// Side by side, left to right.
    pub panels: Vec<Panel>,
}

/// The largest side of a sheet, in pixels.
pub const MAX_SIDE: u64 = 32768;

/// What a sheet's size depends on.
#[derive(Clone, Copy, Debug)]
pub struct SheetShape {
    /// Cells, laid out row-major.
    pub cells: usize,
    /// Cells per row (at least 1, at most `cells`).
    pub columns: usize,
    /// Panels per cell (at least 1).
    pub panels: usize,
    /// Each panel's width and height in pixels.
    pub panel_width: u32,
    pub panel_height: u32,
    /// Lines in each cell's label band.
    pub band_lines: u32,
}

/// The width and height of a sheet of `shape` (see the module's formula), or an error when a
/// side would exceed [`MAX_SIDE`], so that a sweep can refuse before it renders anything.
pub fn sheet_size(shape: SheetShape) -> Result<(u32, u32), String> {
    let columns = shape.columns.clamp(1, shape.cells.max(1)) as u64;
    let rows = (shape.cells as u64).div_ceil(columns);
    let panels = shape.panels.max(1) as u64;
    let gap = u64::from(GAP);
    let cell_w = panels * u64::from(shape.panel_width) + (panels - 1) * gap;
    let cell_h = u64::from(shape.band_lines * LINE_HEIGHT) + u64::from(shape.panel_height);
    let width = columns * cell_w + (columns + 1) * gap;
    let height = rows * cell_h + (rows + 1) * gap;
    if width > MAX_SIDE || height > MAX_SIDE {
        return Err(format!(
            "the contact sheet would be {width}×{height} pixels (at most {MAX_SIDE} a side): \
             give fewer values or a smaller --width/--height"
        ));
    }
    Ok((width as u32, height as u32))
}

/// Lays out `cells` in rows of `columns`, in order (row-major). Every cell must have the same
/// number of panels of the same size and the same number of caption lines.
pub fn assemble(cells: &[Cell], columns: usize) -> Result<RgbImage, String> {
    let first = cells
        .first()
        .ok_or("a contact sheet needs at least one cell")?;
    let panel = &first.panels.first().ok_or("a cell needs a panel")?.image;
    let (w, h, panels) = (panel.width, panel.height, first.panels.len() as u32);
    let has_titles = cells
        .iter()
        .any(|c| c.panels.iter().any(|p| p.title.is_some()));
    let band_lines = first.caption.len() as u32 + u32::from(has_titles);
    let band = band_lines * LINE_HEIGHT;
    let columns = columns.clamp(1, cells.len());
    let (sheet_w, sheet_h) = sheet_size(SheetShape {
        cells: cells.len(),
        columns,
        panels: panels as usize,
        panel_width: w,
        panel_height: h,
        band_lines,
    })?;
    let columns = columns as u32;
    let cell_w = panels * w + (panels - 1) * GAP;
    let font = font()?;
    let mut sheet = RgbImage::filled(sheet_w, sheet_h, BACKGROUND);
    for (i, cell) in cells.iter().enumerate() {
        let uniform = cell.panels.len() as u32 == panels
            && cell.caption.len() == first.caption.len()
            && cell
                .panels
                .iter()
                .all(|p| p.image.width == w && p.image.height == h);
        if !uniform {
            return Err("the cells of a contact sheet differ in size".into());
        }
        let (column, row) = (i as u32 % columns, i as u32 / columns);
        let x0 = GAP + column * (cell_w + GAP);
        let y0 = GAP + row * (band + h + GAP);
        for (line, text) in cell.caption.iter().enumerate() {
            let place = TextBox {
                x: x0,
                y: y0 + line as u32 * LINE_HEIGHT,
                width: cell_w,
            };
            draw_line(&mut sheet, &font, place, text, INK);
        }
        for (k, p) in cell.panels.iter().enumerate() {
            let x = x0 + k as u32 * (w + GAP);
            if let Some(title) = &p.title {
                let place = TextBox {
                    x,
                    y: y0 + band - LINE_HEIGHT,
                    width: w,
                };
                draw_line(&mut sheet, &font, place, title, TITLE_INK);
            }
            sheet.blit(&p.image, x, y0 + band);
        }
    }
    Ok(sheet)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cell(caption: &[&str], panels: usize, colour: u8) -> Cell {
        Cell {
            caption: caption.iter().map(|s| s.to_string()).collect(),
            panels: (0..panels)
                .map(|_| Panel {
                    title: None,
                    image: RgbImage::filled(10, 6, [colour; 3]),
                })
                .collect(),
        }
    }

    #[test]
    fn sheet_size_follows_the_grid() {
        let cells: Vec<Cell> = (0..6).map(|i| cell(&["a=1"], 1, i)).collect();
        let sheet = assemble(&cells, 3).unwrap();
        assert_eq!(sheet.width, 3 * 10 + 4 * GAP);
        assert_eq!(sheet.height, 2 * (LINE_HEIGHT + 6) + 3 * GAP);
        // The second row's first cell starts below the first row and its band.
        let y = GAP + (LINE_HEIGHT + 6) + GAP + LINE_HEIGHT;
        assert_eq!(sheet.pixel(GAP, y), [3; 3]);
    }

    #[test]
    fn panels_sit_side_by_side_in_a_cell() {
        let sheet = assemble(&[cell(&[], 4, 200)], 1).unwrap();
        assert_eq!(sheet.width, 4 * 10 + 3 * GAP + 2 * GAP);
        assert_eq!(sheet.height, 6 + 2 * GAP);
        assert_eq!(sheet.pixel(GAP + 10, GAP), BACKGROUND);
        assert_eq!(sheet.pixel(GAP + 10 + GAP, GAP), [200; 3]);
    }

    #[test]
    fn unequal_cells_are_refused() {
        let err = assemble(&[cell(&["a"], 1, 0), cell(&["a"], 2, 0)], 2).err();
        assert!(err.is_some());
    }
}
