//! The paper's run figures (docs/paper-comparison.md) from a recorded series, as PNG and SVG:
//! Fig. 4 ground motion, Fig. 5 damper force, Fig. 7 tracking (target x1 vs measured x_m).

use crate::coupling::Series;
use anyhow::{Context, Result, anyhow, bail};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// One curve of a figure.
struct Curve<'a> {
    label: &'a str,
    y: &'a [f64],
    color: RGBColor,
}

/// A time-history figure: curves over `t`, scaled by `scale` for display.
struct Figure<'a> {
    file_stem: &'a str,
    title: String,
    y_label: &'a str,
    scale: f64,
    curves: Vec<Curve<'a>>,
    /// Time window shown (s).
    window: (f64, f64),
}

/// Most points drawn per curve: longer windows are reduced to the minimum and maximum of each
/// of `MAX_POINTS / 2` equal buckets (in time order), which keeps every peak visible.
const MAX_POINTS: usize = 4000;

/// The (t, y) points of a curve to draw inside `window`.
fn envelope(t: &[f64], y: &[f64], window: (f64, f64), scale: f64) -> Vec<(f64, f64)> {
    let idx: Vec<usize> = (0..t.len())
        .filter(|&k| t[k] >= window.0 && t[k] <= window.1)
        .collect();
    if idx.len() <= MAX_POINTS {
        return idx.iter().map(|&k| (t[k], y[k] * scale)).collect();
    }
    let buckets = MAX_POINTS / 2;
    let mut out = Vec::with_capacity(MAX_POINTS);
    for b in 0..buckets {
        let chunk = &idx[b * idx.len() / buckets..(b + 1) * idx.len() / buckets];
        let (mut lo, mut hi) = (chunk[0], chunk[0]);
        for &k in chunk {
            if y[k] < y[lo] {
                lo = k;
            }
            if y[k] > y[hi] {
                hi = k;
            }
        }
        for k in [lo.min(hi), lo.max(hi)] {
            out.push((t[k], y[k] * scale));
        }
    }
    out
}

fn draw<DB: DrawingBackend>(area: DrawingArea<DB, Shift>, t: &[f64], f: &Figure) -> Result<()>
where
    DB::ErrorType: 'static,
{
    area.fill(&WHITE).map_err(|e| anyhow!("{e:?}"))?;
    let (t0, t1) = f.window;
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for c in &f.curves {
        for (ti, y) in t.iter().zip(c.y) {
            if *ti >= t0 && *ti <= t1 {
                lo = lo.min(y * f.scale);
                hi = hi.max(y * f.scale);
            }
        }
    }
    if !(lo.is_finite() && hi.is_finite()) {
        bail!("figure {}: nothing to draw", f.file_stem);
    }
    let pad = 0.05 * (hi - lo).max(1e-12);
    let mut chart = ChartBuilder::on(&area)
        .caption(&f.title, ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(t0..t1, (lo - pad)..(hi + pad))
        .map_err(|e| anyhow!("{e:?}"))?;
    chart
        .configure_mesh()
        .x_desc("time (s)")
        .y_desc(f.y_label)
        .x_label_formatter(&|v| srths_uq::plots::plain(*v))
        .y_label_formatter(&|v| srths_uq::plots::plain(*v))
        .label_style(("sans-serif", 15))
        .draw()
        .map_err(|e| anyhow!("{e:?}"))?;
    for c in &f.curves {
        let color = c.color;
        chart
            .draw_series(LineSeries::new(
                envelope(t, c.y, f.window, f.scale),
                color.stroke_width(1),
            ))
            .map_err(|e| anyhow!("{e:?}"))?
            .label(c.label)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color));
    }
    if f.curves.len() > 1 {
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .label_font(("sans-serif", 15))
            .draw()
            .map_err(|e| anyhow!("{e:?}"))?;
    }
    area.present().map_err(|e| anyhow!("{e:?}"))?;
    Ok(())
}

fn write_both(dir: &Path, t: &[f64], f: &Figure) -> Result<Vec<PathBuf>> {
    let png = dir.join(format!("{}.png", f.file_stem));
    let svg = dir.join(format!("{}.svg", f.file_stem));
    draw(
        BitMapBackend::new(&png, (1200, 500)).into_drawing_area(),
        t,
        f,
    )
    .with_context(|| format!("drawing {}", png.display()))?;
    draw(SVGBackend::new(&svg, (1200, 500)).into_drawing_area(), t, f)
        .with_context(|| format!("drawing {}", svg.display()))?;
    Ok(vec![png, svg])
}

/// Which recorded signals the run figures show (columns of the series); a figure whose signal
/// the study does not record is left out.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FigureSignals {
    /// Fig. 4: the ground acceleration (m/s^2).
    pub ground: Option<String>,
    /// Fig. 5: the damper force (N).
    pub force: Option<String>,
    /// Fig. 7: the tracking pair (target, measured), displacements (m).
    pub tracking: Option<(String, String)>,
    /// What every caption says besides its figure: the study, the record and its intensity.
    pub context: String,
}

impl FigureSignals {
    /// The paper's columns (tests).
    pub fn paper() -> FigureSignals {
        FigureSignals {
            ground: Some("a_g_m_s2".into()),
            force: Some("f_N".into()),
            tracking: Some(("x1_m".into(), "x_m_m".into())),
            context: "paper study, El Centro 1940 N-S x 0.4".into(),
        }
    }
}

/// Draws Figures 4, 5 and 7 of the paper into `dir`; returns the files written. Figure 7 shows
/// the whole run and a zoom on the 2 s around the peak of the target.
pub fn run_figures(series: &Series, which: &FigureSignals, dir: &Path) -> Result<Vec<PathBuf>> {
    srths_uq::plots::ensure_font().map_err(|e| anyhow!(e))?;
    let t = &series.time;
    let end = *t.last().context("empty series")?;
    let mut figures = Vec::new();
    if let Some(g) = &which.ground {
        figures.push(Figure {
            file_stem: "fig4_ground_motion",
            title: format!("Fig. 4: ground acceleration ({})", which.context),
            y_label: "a_g (m/s^2)",
            scale: 1.0,
            curves: vec![Curve {
                label: "a_g",
                y: series.column(g)?,
                color: BLUE,
            }],
            window: (0.0, end),
        });
    }
    if let Some(f) = &which.force {
        figures.push(Figure {
            file_stem: "fig5_damper_force",
            title: format!("Fig. 5: MR damper force ({})", which.context),
            y_label: "f (kN)",
            scale: 1e-3,
            curves: vec![Curve {
                label: f,
                y: series.column(f)?,
                color: RED,
            }],
            window: (0.0, end),
        });
    }
    let Some((target, measured)) = &which.tracking else {
        let mut files = Vec::new();
        for f in &figures {
            files.extend(write_both(dir, t, f)?);
        }
        return Ok(files);
    };
    let x1 = series.column(target)?;
    let xm = series.column(measured)?;
    let k_peak = x1
        .iter()
        .enumerate()
        .fold(0, |b, (k, v)| if v.abs() > x1[b].abs() { k } else { b });
    let tp = t[k_peak];
    let zoom = ((tp - 1.0).max(0.0), (tp + 1.0).min(end));
    let tracking = |file_stem, title: &str, window| Figure {
        file_stem,
        title: format!("{title} ({})", which.context),
        y_label: "displacement (mm)",
        scale: 1e3,
        curves: vec![
            Curve {
                label: target,
                y: x1,
                color: BLACK,
            },
            Curve {
                label: measured,
                y: xm,
                color: RED,
            },
        ],
        window,
    };
    figures.extend([
        tracking(
            "fig7_tracking",
            "Fig. 7: tracking, target x1 vs measured x_m",
            (0.0, end),
        ),
        tracking(
            "fig7_tracking_zoom",
            "Fig. 7 (zoom on the peak): target x1 vs measured x_m",
            zoom,
        ),
    ]);
    let mut files = Vec::new();
    for f in &figures {
        files.extend(write_both(dir, t, f)?);
    }
    Ok(files)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn figures_are_written_as_png_and_svg() {
        let n = 20_000;
        let time: Vec<f64> = (0..n)
            .map(|k| k as f64 * srths_numerics::SIM_STEP)
            .collect();
        let wave = |phase: f64| -> Vec<f64> {
            time.iter()
                .map(|t| 1e-3 * (2.0 * std::f64::consts::PI * 3.6 * t + phase).sin())
                .collect()
        };
        let series = Series {
            names: ["a_g_m_s2", "x1_m", "x_m_m", "f_N"]
                .map(String::from)
                .to_vec(),
            columns: vec![wave(0.0), wave(0.1), wave(0.2), wave(0.3)],
            time,
        };
        let dir = tempfile::tempdir().unwrap();
        let files = run_figures(&series, &FigureSignals::paper(), dir.path()).unwrap();
        assert_eq!(files.len(), 8);
        for f in &files {
            let bytes = std::fs::read(f).unwrap();
            if f.extension().unwrap() == "png" {
                assert_eq!(&bytes[1..4], b"PNG", "{}", f.display());
            } else {
                let text = String::from_utf8(bytes).unwrap();
                assert!(
                    text.contains("<svg") && text.contains("Fig."),
                    "{}",
                    f.display()
                );
                // The envelope keeps long curves to at most MAX_POINTS points.
                assert!(
                    text.len() < 2_000_000,
                    "{}: {} bytes",
                    f.display(),
                    text.len()
                );
            }
        }
    }
}
