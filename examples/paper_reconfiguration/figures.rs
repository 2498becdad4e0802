//! The paper's figures as SVG, drawn with plotters: convergence (Fig. 3),
//! trajectories (Figs 4-9), pair distances (Figs 10-11), controls and
//! heading (Figs 12-17), and a box plot of final objectives over seeds.

use std::path::Path;

use hpsoga::formation::Trajectory;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

type Result<T> = std::result::Result<T, Box<dyn std::error::Error>>;

const SIZE: (u32, u32) = (900, 600);

/// One colour per vehicle or algorithm.
fn colour(i: usize) -> RGBColor {
    const C: [RGBColor; 10] = [
        RGBColor(31, 119, 180),
        RGBColor(255, 127, 14),
        RGBColor(44, 160, 44),
        RGBColor(214, 39, 40),
        RGBColor(148, 103, 189),
        RGBColor(140, 86, 75),
        RGBColor(227, 119, 194),
        RGBColor(127, 127, 127),
        RGBColor(188, 189, 34),
        RGBColor(23, 190, 207),
    ];
    C[i % C.len()]
}

/// The end marker "*", centred on its point.
fn star_style(c: RGBColor) -> TextStyle<'static> {
    ("sans-serif", 28)
        .into_font()
        .color(&c)
        .pos(Pos::new(HPos::Center, VPos::Center))
}

/// Range of the values with a margin, never empty.
fn span(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let pad = ((hi - lo) * 0.05).max(1e-9 * lo.abs().max(1.0));
    (lo - pad, hi + pad)
}

pub struct Series {
    pub label: String,
    pub points: Vec<(f64, f64)>,
}

/// A plain line chart, with optional labelled horizontal lines, start "o"
/// and end "*" markers.
#[allow(clippy::too_many_arguments)]
fn line_chart(
    root: &DrawingArea<SVGBackend<'_>, Shift>,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
    hlines: &[(f64, &str)],
    markers: bool,
    log_y: bool,
) -> Result<()> {
    root.fill(&WHITE)?;
    let tf = |v: f64| if log_y { v.max(1e-300).log10() } else { v };
    let xs = span(series.iter().flat_map(|s| s.points.iter().map(|p| p.0)));
    let ys = span(
        series
            .iter()
            .flat_map(|s| s.points.iter().map(|p| tf(p.1)))
            .chain(hlines.iter().map(|h| tf(h.0))),
    );
    let mut chart = ChartBuilder::on(root)
        .caption(title, ("sans-serif", 22))
        .margin(12)
        .x_label_area_size(45)
        .y_label_area_size(70)
        .build_cartesian_2d(xs.0..xs.1, ys.0..ys.1)?;
    let y_desc = if log_y {
        format!("log10 {y_label}")
    } else {
        y_label.to_string()
    };
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc(y_desc)
        .draw()?;
    for (i, s) in series.iter().enumerate() {
        let c = colour(i);
        chart
            .draw_series(LineSeries::new(
                s.points.iter().map(|&(x, y)| (x, tf(y))),
                c.stroke_width(2),
            ))?
            .label(s.label.clone())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], c.stroke_width(2)));
        if markers && !s.points.is_empty() {
            let (x0, y0) = s.points[0];
            let (x1, y1) = s.points[s.points.len() - 1];
            chart.draw_series(std::iter::once(Circle::new(
                (x0, tf(y0)),
                5,
                c.stroke_width(2),
            )))?;
            chart.draw_series(std::iter::once(Text::new("*", (x1, tf(y1)), star_style(c))))?;
        }
    }
    for (i, &(y, label)) in hlines.iter().enumerate() {
        let c = BLACK.mix(0.6);
        chart
            .draw_series(LineSeries::new(
                [(xs.0, tf(y)), (xs.1, tf(y))],
                c.stroke_width(if i == 0 { 2 } else { 1 }),
            ))?
            .label(label.to_string())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], c));
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .position(SeriesLabelPosition::UpperRight)
        .draw()?;
    root.present()?;
    Ok(())
}

fn svg<'a>(path: &'a Path) -> DrawingArea<SVGBackend<'a>, Shift> {
    SVGBackend::new(path, SIZE).into_drawing_area()
}

/// Fig. 3: the best penalised objective after every iteration, one curve
/// per algorithm, on a log scale.
pub fn convergence(path: &Path, curves: &[(String, Vec<f64>)]) -> Result<()> {
    let series: Vec<Series> = curves
        .iter()
        .map(|(name, values)| Series {
            label: name.clone(),
            points: values
                .iter()
                .enumerate()
                .map(|(i, &v)| (i as f64, v))
                .collect(),
        })
        .collect();
    line_chart(
        &svg(path),
        "Convergence: best penalised objective (eq. 22)",
        "iteration",
        "objective + violation",
        &series,
        &[],
        false,
        true,
    )
}

/// Every figure of one algorithm's solution into `dir`.
pub fn solution_figures(
    dir: &Path,
    name: &str,
    traj: &Trajectory<6, 3>,
    d_safe: f64,
    d_comm: f64,
) -> Result<()> {
    let n = traj.vehicles();
    let per_uav = |f: &dyn Fn(usize, usize) -> (f64, f64)| -> Vec<Series> {
        (0..n)
            .map(|u| Series {
                label: format!("UAV {}", u + 1),
                points: (0..traj.len()).map(|k| f(k, u)).collect(),
            })
            .collect()
    };
    let t = |k: usize| traj.times[k];
    let km = 1e-3;

    trajectory_3d(&dir.join("trajectory_3d.svg"), name, traj)?;
    line_chart(
        &svg(&dir.join("horizontal.svg")),
        &format!("{name}: horizontal trajectory (o start, * end)"),
        "x (km)",
        "y (km)",
        &per_uav(&|k, u| (traj.state(k, u)[3] * km, traj.state(k, u)[4] * km)),
        &[],
        true,
        false,
    )?;
    line_chart(
        &svg(&dir.join("vertical.svg")),
        &format!("{name}: vertical trajectory (o start, * end)"),
        "x (km)",
        "z (km, the paper's axis: a climb lowers z)",
        &per_uav(&|k, u| (traj.state(k, u)[3] * km, traj.state(k, u)[5] * km)),
        &[],
        true,
        false,
    )?;
    let mut pairs = Vec::new();
    for i in 0..n {
        for j in i + 1..n {
            pairs.push(Series {
                label: format!("{}-{}", i + 1, j + 1),
                points: (0..traj.len())
                    .map(|k| {
                        let (a, b) = (traj.state(k, i), traj.state(k, j));
                        let d =
                            ((a[3] - b[3]).powi(2) + (a[4] - b[4]).powi(2) + (a[5] - b[5]).powi(2))
                                .sqrt();
                        (t(k), d * km)
                    })
                    .collect(),
            });
        }
    }
    line_chart(
        &svg(&dir.join("distances.svg")),
        &format!("{name}: distance between every pair"),
        "t (s)",
        "distance (km)",
        &pairs,
        &[(d_safe * km, "D_safe"), (d_comm * km, "D_comm")],
        false,
        false,
    )?;
    let controls: [(&str, &str, &str, f64, usize, bool); 4] = [
        ("thrust.svg", "thrust", "thrust (kN)", 1e-3, 0, true),
        (
            "load_factor.svg",
            "load factor",
            "load factor n",
            1.0,
            1,
            true,
        ),
        (
            "bank.svg",
            "bank angle",
            "bank angle (deg)",
            180.0 / std::f64::consts::PI,
            2,
            true,
        ),
        (
            "heading.svg",
            "heading",
            "heading chi (deg)",
            180.0 / std::f64::consts::PI,
            2,
            false,
        ),
    ];
    for (file, what, label, scale, index, is_control) in controls {
        line_chart(
            &svg(&dir.join(file)),
            &format!("{name}: {what}"),
            "t (s)",
            label,
            &per_uav(&|k, u| {
                let v = if is_control {
                    traj.control(k, u)[index]
                } else {
                    traj.state(k, u)[index]
                };
                (t(k), v * scale)
            }),
            &[],
            false,
            false,
        )?;
    }
    Ok(())
}

/// Figs 4-5: the trajectories in 3-D, in an oblique projection.
fn trajectory_3d(path: &Path, name: &str, traj: &Trajectory<6, 3>) -> Result<()> {
    let root = svg(path);
    root.fill(&WHITE)?;
    let km = 1e-3;
    let all =
        |i: usize| (0..traj.len()).flat_map(move |k| (0..traj.vehicles()).map(move |u| (k, u, i)));
    let r = |i: usize| span(all(i).map(|(k, u, i)| traj.state(k, u)[i] * km));
    let (xr, yr, zr) = (r(3), r(4), r(5));
    let mut chart = ChartBuilder::on(&root)
        .caption(
            format!("{name}: trajectories (o start, * end; z is the paper's axis)"),
            ("sans-serif", 22),
        )
        .margin(20)
        .build_cartesian_3d(xr.0..xr.1, zr.0..zr.1, yr.0..yr.1)?;
    chart.with_projection(|mut p| {
        p.yaw = 0.6;
        p.pitch = 0.35;
        p.scale = 0.85;
        p.into_matrix()
    });
    chart
        .configure_axes()
        .x_formatter(&|v| format!("x {v:.0} km"))
        .y_formatter(&|v| format!("z {v:.0} km"))
        .z_formatter(&|v| format!("y {v:.0} km"))
        .draw()?;
    for u in 0..traj.vehicles() {
        let c = colour(u);
        let p = |k: usize| {
            let s = traj.state(k, u);
            (s[3] * km, s[5] * km, s[4] * km)
        };
        chart
            .draw_series(LineSeries::new((0..traj.len()).map(p), c.stroke_width(2)))?
            .label(format!("UAV {}", u + 1))
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], c.stroke_width(2)));
        chart.draw_series(std::iter::once(Circle::new(p(0), 5, c.stroke_width(2))))?;
        chart.draw_series(std::iter::once(Text::new(
            "*",
            p(traj.len() - 1),
            star_style(c),
        )))?;
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()?;
    root.present()?;
    Ok(())
}

/// A box plot of the final penalised objective of each algorithm over
/// seeds, on a log scale.
pub fn boxplot(path: &Path, samples: &[(String, Vec<f64>)]) -> Result<()> {
    let root = svg(path);
    root.fill(&WHITE)?;
    let logs: Vec<Vec<f32>> = samples
        .iter()
        .map(|(_, v)| v.iter().map(|x| x.max(1e-300).log10() as f32).collect())
        .collect();
    let (lo, hi) = span(logs.iter().flatten().map(|&v| v as f64));
    let n = samples.len() as u32;
    let mut chart = ChartBuilder::on(&root)
        .caption("Final penalised objective over seeds", ("sans-serif", 22))
        .margin(12)
        .x_label_area_size(45)
        .y_label_area_size(70)
        .build_cartesian_2d((0..n).into_segmented(), lo as f32..hi as f32)?;
    let names: Vec<String> = samples.iter().map(|s| s.0.clone()).collect();
    chart
        .configure_mesh()
        .x_desc("algorithm")
        .y_desc("log10 (objective + violation)")
        .x_label_formatter(&|v| match v {
            SegmentValue::CenterOf(i) | SegmentValue::Exact(i) => {
                names.get(*i as usize).cloned().unwrap_or_default()
            }
            SegmentValue::Last => String::new(),
        })
        .draw()?;
    for (i, values) in logs.iter().enumerate() {
        if values.is_empty() {
            continue;
        }
        let q = Quartiles::new(values);
        chart.draw_series(std::iter::once(
            Boxplot::new_vertical(SegmentValue::CenterOf(i as u32), &q)
                .width(60)
                .style(colour(i).stroke_width(2)),
        ))?;
    }
    root.present()?;
    Ok(())
}
