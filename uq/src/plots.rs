//! The paper's Figures 8, 9 and 10 (docs/paper-comparison.md) as PNG and SVG: histograms of the
//! inputs and QoIs over the runs; kernel densities of the QoIs from surrogate samples against
//! the runs; total Sobol' indices per QoI.
//!
//! Text is rendered with ab_glyph from a TrueType font found at run time: the file named by
//! the environment variable `SRTHS_FONT`, else DejaVu Sans / Liberation Sans / Arial in the
//! usual system locations.

use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// A tick label as a plain number with three significant digits and no exponent ("0.000215",
/// "7000", "1.25"): figures read at a glance in engineering units.
pub fn plain(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return "0".into();
    }
    let digits = (2 - v.abs().log10().floor() as i32).clamp(0, 12) as usize;
    let t = format!("{v:.digits$}");
    if t.contains('.') {
        t.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        t
    }
}

/// One histogram panel: values and axis label.
pub struct Histogram<'a> {
    /// Axis label, with the unit.
    pub label: String,
    /// The values to bin.
    pub values: &'a [f64],
}

/// One density panel of Fig. 9.
pub struct DensityPanel<'a> {
    /// Axis label, with the unit.
    pub label: String,
    /// The runs (histogram, density-normalised).
    pub runs: &'a [f64],
    /// Density curves: (legend, x, pdf).
    pub curves: Vec<(String, &'a [f64], &'a [f64])>,
}

/// Total Sobol' indices of Fig. 10: input names and, per QoI, (legend, totals).
pub struct SobolBars<'a> {
    /// Input names, one bar group each.
    pub inputs: &'a [String],
    /// Per QoI: (legend, total index of each input, in the order of `inputs`).
    pub series: Vec<(String, Vec<f64>)>,
}

const FONT_CANDIDATES: [&str; 8] = [
    "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
    "/usr/share/fonts/TTF/DejaVuSans.ttf",
    "/usr/share/fonts/dejavu/DejaVuSans.ttf",
    "/usr/share/fonts/dejavu-sans-fonts/DejaVuSans.ttf",
    "/usr/share/fonts/truetype/liberation/LiberationSans-Regular.ttf",
    "/usr/share/fonts/liberation-sans/LiberationSans-Regular.ttf",
    "/System/Library/Fonts/Supplemental/Arial.ttf",
    "C:\\Windows\\Fonts\\arial.ttf",
];

/// Registers a TrueType font as plotters' "sans-serif" once per process: `$SRTHS_FONT`, else
/// the first of the usual system locations that loads. Every srths figure needs it for text.
pub fn ensure_font() -> Result<(), String> {
    static DONE: OnceLock<Result<(), String>> = OnceLock::new();
    DONE.get_or_init(|| {
        let mut tried: Vec<PathBuf> = Vec::new();
        if let Some(p) = std::env::var_os("SRTHS_FONT") {
            tried.push(PathBuf::from(p));
        }
        tried.extend(FONT_CANDIDATES.iter().map(PathBuf::from));
        for p in &tried {
            if let Ok(bytes) = std::fs::read(p) {
                let bytes: &'static [u8] = Box::leak(bytes.into_boxed_slice());
                if plotters::style::register_font("sans-serif", FontStyle::Normal, bytes).is_ok() {
                    return Ok(());
                }
            }
        }
        Err(format!(
            "figures: no TrueType font found; set SRTHS_FONT to a .ttf file (tried {})",
            tried
                .iter()
                .map(|p| p.display().to_string())
                .collect::<Vec<_>>()
                .join(", ")
        ))
    })
    .clone()
}

fn e<T: std::fmt::Debug>(x: T) -> String {
    format!("figures: drawing failed: {x:?}")
}

fn range(v: &[f64]) -> (f64, f64) {
    let (a, b) = v
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        });
    if b > a { (a, b) } else { (a - 0.5, b + 0.5) }
}

/// Histogram counts of `v` on `bins` equal bins of [lo, hi].
pub fn histogram(v: &[f64], lo: f64, hi: f64, bins: usize) -> Vec<f64> {
    let mut c = vec![0.0; bins];
    for &x in v {
        let k = (((x - lo) / (hi - lo)) * bins as f64).floor();
        let k = (k.max(0.0) as usize).min(bins - 1);
        c[k] += 1.0;
    }
    c
}

fn draw_histograms<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    panels: &[Histogram],
) -> Result<(), String> {
    root.fill(&WHITE).map_err(e)?;
    let cols = HISTOGRAM_COLUMNS;
    let rows = panels.len().div_ceil(cols);
    let areas = root.split_evenly((rows, cols));
    for (p, area) in panels.iter().zip(areas) {
        let (lo, hi) = range(p.values);
        let bins = 15;
        let c = histogram(p.values, lo, hi, bins);
        let top = c.iter().cloned().fold(0.0, f64::max) * 1.1;
        let mut ch = ChartBuilder::on(&area)
            .margin(8)
            .x_label_area_size(38)
            .y_label_area_size(40)
            .build_cartesian_2d(lo..hi, 0.0..top)
            .map_err(e)?;
        ch.configure_mesh()
            .disable_mesh()
            .x_desc(p.label.as_str())
            .y_desc("runs")
            .x_labels(4)
            .y_labels(5)
            .x_label_formatter(&|v| plain(*v))
            .label_style(("sans-serif", 11))
            .draw()
            .map_err(e)?;
        let w = (hi - lo) / bins as f64;
        ch.draw_series(c.iter().enumerate().map(|(k, &n)| {
            let x0 = lo + k as f64 * w;
            Rectangle::new([(x0, 0.0), (x0 + w, n)], RGBColor(70, 110, 170).filled())
        }))
        .map_err(e)?;
    }
    root.present().map_err(e)
}

fn draw_densities<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    panels: &[DensityPanel],
) -> Result<(), String> {
    root.fill(&WHITE).map_err(e)?;
    let cols = panels.len().clamp(1, DENSITY_COLUMNS);
    let areas = root.split_evenly((panels.len().div_ceil(cols).max(1), cols));
    let colours = [
        RGBColor(200, 40, 40),
        RGBColor(30, 120, 30),
        RGBColor(120, 60, 160),
    ];
    for (p, area) in panels.iter().zip(areas) {
        let (lo, hi) = range(p.runs);
        let pad = 0.15 * (hi - lo);
        let (lo, hi) = (lo - pad, hi + pad);
        let bins = 15;
        let w = (hi - lo) / bins as f64;
        let c: Vec<f64> = histogram(p.runs, lo, hi, bins)
            .iter()
            .map(|n| n / (p.runs.len() as f64 * w))
            .collect();
        let mut top = c.iter().cloned().fold(0.0, f64::max);
        for (_, x, y) in &p.curves {
            for (xi, yi) in x.iter().zip(*y) {
                if *xi >= lo && *xi <= hi {
                    top = top.max(*yi);
                }
            }
        }
        let mut ch = ChartBuilder::on(&area)
            .margin(10)
            .caption(p.label.as_str(), ("sans-serif", 16))
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(lo..hi, 0.0..top * 1.1)
            .map_err(e)?;
        ch.configure_mesh()
            .disable_mesh()
            .x_desc(p.label.as_str())
            .y_desc("probability density")
            .x_labels(5)
            .x_label_formatter(&|v| plain(*v))
            .y_label_formatter(&|v| plain(*v))
            .label_style(("sans-serif", 12))
            .draw()
            .map_err(e)?;
        ch.draw_series(c.iter().enumerate().map(|(k, &n)| {
            let x0 = lo + k as f64 * w;
            Rectangle::new([(x0, 0.0), (x0 + w, n)], RGBColor(160, 185, 220).filled())
        }))
        .map_err(e)?
        .label(format!("{} runs (histogram)", p.runs.len()))
        .legend(|(x, y)| {
            Rectangle::new(
                [(x, y - 5), (x + 15, y + 5)],
                RGBColor(160, 185, 220).filled(),
            )
        });
        for (k, (name, x, y)) in p.curves.iter().enumerate() {
            let col = colours[k % colours.len()];
            ch.draw_series(LineSeries::new(
                x.iter()
                    .zip(*y)
                    .filter(|(a, _)| **a >= lo && **a <= hi)
                    .map(|(a, b)| (*a, *b)),
                col.stroke_width(2),
            ))
            .map_err(e)?
            .label(name.as_str())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 15, y)], col.stroke_width(2)));
        }
        ch.configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .label_font(("sans-serif", 11))
            .position(SeriesLabelPosition::UpperRight)
            .draw()
            .map_err(e)?;
    }
    root.present().map_err(e)
}

fn draw_sobol<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    bars: &SobolBars,
) -> Result<(), String> {
    root.fill(&WHITE).map_err(e)?;
    let n = bars.inputs.len();
    let s = bars.series.len().max(1);
    let top = bars
        .series
        .iter()
        .flat_map(|(_, v)| v.iter())
        .cloned()
        .fold(0.0, f64::max)
        .max(0.01)
        * 100.0
        * 1.15;
    let mut ch = ChartBuilder::on(root)
        .margin(15)
        .caption("Total Sobol' indices", ("sans-serif", 18))
        .x_label_area_size(40)
        .y_label_area_size(55)
        .build_cartesian_2d(0.0..n as f64, 0.0..top)
        .map_err(e)?;
    let names = bars.inputs.to_vec();
    ch.configure_mesh()
        .disable_x_mesh()
        .x_labels(n * 2 + 1)
        .x_label_formatter(&|v| {
            let k = v.floor() as usize;
            if (v - k as f64 - 0.5).abs() < 1e-6 && k < names.len() {
                names[k].clone()
            } else {
                String::new()
            }
        })
        .y_desc("total index (%)")
        .label_style(("sans-serif", 13))
        .draw()
        .map_err(e)?;
    let colours = [
        RGBColor(50, 90, 160),
        RGBColor(210, 110, 30),
        RGBColor(60, 150, 60),
    ];
    let w = 0.8 / s as f64;
    for (k, (name, v)) in bars.series.iter().enumerate() {
        let col = colours[k % colours.len()];
        ch.draw_series(v.iter().enumerate().map(|(i, &t)| {
            let x0 = i as f64 + 0.1 + k as f64 * w;
            Rectangle::new([(x0, 0.0), (x0 + w, (t * 100.0).max(0.0))], col.filled())
        }))
        .map_err(e)?
        .label(name.as_str())
        .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 15, y + 5)], col.filled()));
        ch.draw_series(v.iter().enumerate().map(|(i, &t)| {
            let x0 = i as f64 + 0.1 + (k as f64 + 0.5) * w;
            Text::new(
                format!("{:.1}", t * 100.0),
                (x0 - 0.12, (t * 100.0).max(0.0) + top * 0.02),
                ("sans-serif", 11),
            )
        }))
        .map_err(e)?;
    }
    ch.configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .label_font(("sans-serif", 12))
        .position(SeriesLabelPosition::UpperRight)
        .draw()
        .map_err(e)
}

macro_rules! both {
    ($stem:expr, $size:expr, $caption:expr, $draw:ident, $data:expr) => {{
        ensure_font()?;
        let png = $stem.with_extension("png");
        let svg = $stem.with_extension("svg");
        {
            let root = BitMapBackend::new(&png, $size).into_drawing_area();
            $draw(&captioned(&root, $caption)?, $data)?;
        }
        {
            let root = SVGBackend::new(&svg, $size).into_drawing_area();
            $draw(&captioned(&root, $caption)?, $data)?;
        }
        Ok(vec![png, svg])
    }};
}

/// The area below a caption line (the study, the record and its intensity) across the top of
/// a figure; the whole area when the caption is empty.
fn captioned<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    caption: &str,
) -> Result<DrawingArea<DB, Shift>, String> {
    root.fill(&WHITE).map_err(e)?;
    if caption.is_empty() {
        return Ok(root.clone());
    }
    root.titled(caption, ("sans-serif", 12)).map_err(e)
}

/// Panels per row of Fig. 8.
const HISTOGRAM_COLUMNS: usize = 4;
/// Panels per row of Fig. 9.
const DENSITY_COLUMNS: usize = 3;

/// Fig. 8: histograms of the inputs and QoIs, four panels a row (1400 px wide, 325 px a row,
/// at least two rows); writes `<stem>.png` and `<stem>.svg`.
/// `caption` (may be empty) goes across the top.
pub fn figure_histograms(
    stem: &Path,
    caption: &str,
    panels: &[Histogram],
) -> Result<Vec<PathBuf>, String> {
    let rows = panels.len().div_ceil(HISTOGRAM_COLUMNS).max(2) as u32;
    both!(stem, (1400, 325 * rows), caption, draw_histograms, panels)
}

/// Fig. 9: densities of the QoIs from surrogate samples against the runs, up to three panels
/// a row (650 px a panel, at least 1300 px wide; 520 px a row).
/// `caption` (may be empty) goes across the top.
pub fn figure_densities(
    stem: &Path,
    caption: &str,
    panels: &[DensityPanel],
) -> Result<Vec<PathBuf>, String> {
    let cols = panels.len().clamp(1, DENSITY_COLUMNS);
    let rows = panels.len().div_ceil(cols).max(1);
    let size = (650 * cols.max(2) as u32, 520 * rows as u32);
    both!(stem, size, caption, draw_densities, panels)
}

/// Fig. 10: total Sobol' indices per QoI (900 px wide up to six inputs, 150 px an input above).
/// `caption` (may be empty) goes across the top.
pub fn figure_sobol(stem: &Path, caption: &str, bars: &SobolBars) -> Result<Vec<PathBuf>, String> {
    let width = (150 * bars.inputs.len() as u32).max(900);
    both!(stem, (width, 520), caption, draw_sobol, bars)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plain_tick_labels() {
        assert_eq!(plain(7000.0), "7000");
        assert_eq!(plain(0.0002), "0.0002");
        assert_eq!(plain(0.000215), "0.000215");
        assert_eq!(plain(1.25), "1.25");
        assert_eq!(plain(-3.5e-3), "-0.0035");
        assert_eq!(plain(0.0), "0");
    }
}
