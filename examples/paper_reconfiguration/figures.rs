//! The paper's figures as SVG, drawn with plotters: convergence (Fig. 3),
//! trajectories (Figs 4-9), pair distances (Figs 10-11), controls and
//! heading (Figs 12-17), and a box plot of final objectives over seeds.
//! Each is drawn into a string, so that the result set writes it
//! atomically.

use hpsoga::Error;
use hpsoga::formation::{NoFlyZone, Trajectory};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

type Result<T, E = Box<dyn std::error::Error>> = std::result::Result<T, E>;
type Area<'a> = DrawingArea<SVGBackend<'a>, Shift>;

/// An SVG drawn by `draw` on a fresh 900 x 600 canvas.
fn svg(draw: impl FnOnce(&Area<'_>) -> Result<()>) -> Result<String, Error> {
    let mut out = String::new();
    let paint = || -> Result<()> {
        let root = SVGBackend::with_string(&mut out, (900, 600)).into_drawing_area();
        root.fill(&WHITE)?;
        draw(&root)?;
        Ok(root.present()?)
    };
    let reason = |e: Box<dyn std::error::Error>| e.to_string();
    paint().map_err(|e| Error::Format {
        what: "figure",
        reason: reason(e),
    })?;
    Ok(out)
}

fn colour(i: usize) -> RGBAColor {
    Palette99::pick(i).to_rgba()
}

/// A vehicle's position at a node, km.
fn km(traj: &Trajectory<6, 3>, node: usize, vehicle: usize) -> [f64; 3] {
    let s = traj.state(node, vehicle).copied().unwrap_or_default();
    [s[3] * 1e-3, s[4] * 1e-3, s[5] * 1e-3]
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

/// A labelled curve.
type Series = (String, Vec<(f64, f64)>);

/// A line chart: its title and axes, optional labelled horizontal lines,
/// start "o" and end "*" markers, and a log scale.
#[derive(Default)]
struct Chart<'a> {
    title: String,
    x: &'a str,
    y: &'a str,
    lines: &'a [(f64, &'a str)],
    markers: bool,
    log_y: bool,
    /// Closed outlines drawn dashed in grey (the no-fly zones), labelled.
    outlines: &'a [Series],
}

impl Chart<'_> {
    fn draw(&self, series: &[Series]) -> Result<String, Error> {
        svg(|root| {
            let tf = |v: f64| if self.log_y { v.max(1e-300).log10() } else { v };
            let points = || series.iter().chain(self.outlines).flat_map(|s| s.1.iter());
            let xs = span(points().map(|p| p.0));
            let ys = span(
                points()
                    .map(|p| tf(p.1))
                    .chain(self.lines.iter().map(|h| tf(h.0))),
            );
            let mut chart = ChartBuilder::on(root)
                .caption(&self.title, ("sans-serif", 22))
                .margin(12)
                .x_label_area_size(45)
                .y_label_area_size(70)
                .build_cartesian_2d(xs.0..xs.1, ys.0..ys.1)?;
            let y = format!("{}{}", if self.log_y { "log10 " } else { "" }, self.y);
            chart.configure_mesh().x_desc(self.x).y_desc(y).draw()?;
            for (i, (label, pts)) in series.iter().enumerate() {
                let c = colour(i);
                let line = pts.iter().map(|&(x, y)| (x, tf(y)));
                chart
                    .draw_series(LineSeries::new(line, c.stroke_width(2)))?
                    .label(label)
                    .legend(move |(x, y)| {
                        PathElement::new([(x, y), (x + 18, y)], c.stroke_width(2))
                    });
                if let (true, Some(&(x0, y0)), Some(&(x1, y1))) =
                    (self.markers, pts.first(), pts.last())
                {
                    chart.draw_series([Circle::new((x0, tf(y0)), 5, c.stroke_width(2))])?;
                    chart.draw_series([Text::new("*", (x1, tf(y1)), star(c))])?;
                }
            }
            for (label, pts) in self.outlines {
                let c = BLACK.mix(0.5);
                let line = pts.iter().map(|&(x, y)| (x, tf(y)));
                chart
                    .draw_series(DashedLineSeries::new(line, 6, 4, c.stroke_width(2)))?
                    .label(label)
                    .legend(move |(x, y)| PathElement::new([(x, y), (x + 18, y)], c));
            }
            for (i, &(y, label)) in self.lines.iter().enumerate() {
                let c = BLACK.mix(0.6);
                let width = if i == 0 { 2 } else { 1 };
                chart
                    .draw_series(LineSeries::new(
                        [(xs.0, tf(y)), (xs.1, tf(y))],
                        c.stroke_width(width),
                    ))?
                    .label(label)
                    .legend(move |(x, y)| PathElement::new([(x, y), (x + 18, y)], c));
            }
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .position(SeriesLabelPosition::UpperRight)
                .draw()?;
            Ok(())
        })
    }
}

/// The end marker "*", centred on its point.
fn star(c: RGBAColor) -> TextStyle<'static> {
    ("sans-serif", 28)
        .into_font()
        .color(&c)
        .pos(Pos::new(HPos::Center, VPos::Center))
}

/// Fig. 3: the best penalised objective after every iteration, one curve
/// per algorithm, on a log scale.
pub fn convergence(curves: &[(String, Vec<f64>)]) -> Result<String, Error> {
    let series: Vec<Series> = curves
        .iter()
        .map(|(name, v)| {
            (
                name.clone(),
                v.iter().enumerate().map(|(i, &v)| (i as f64, v)).collect(),
            )
        })
        .collect();
    let title = "Convergence: best penalised objective (eq. 22)".to_string();
    Chart {
        title,
        x: "iteration",
        y: "objective + violation",
        log_y: true,
        ..Chart::default()
    }
    .draw(&series)
}

/// Every figure of one algorithm's solution, as (file name, SVG).
/// `slots`, when the slots were assigned by the search, names the one
/// each UAV takes in every legend.
pub fn solution_figures(
    name: &str,
    traj: &Trajectory<6, 3>,
    slots: Option<&[usize]>,
    zones: &[NoFlyZone],
    d_safe: f64,
    d_comm: f64,
) -> Result<Vec<(&'static str, String)>, Error> {
    let n = traj.vehicles();
    let labels: Vec<String> = (0..n)
        .map(|u| match slots {
            Some(s) => format!("UAV {} to slot {}", u + 1, s[u]),
            None => format!("UAV {}", u + 1),
        })
        .collect();
    let per_uav = |f: &dyn Fn(usize, usize) -> (f64, f64)| -> Vec<Series> {
        (0..n)
            .map(|u| {
                (
                    labels[u].clone(),
                    (0..traj.len()).map(|k| f(k, u)).collect(),
                )
            })
            .collect()
    };
    let t = |k: usize| traj.times[k];
    let mut out = vec![("trajectory_3d.svg", trajectory_3d(name, traj, &labels)?)];
    let z = "z (km, the paper's axis: a climb lowers z)";
    for (file, view, y, axis) in [
        ("horizontal.svg", "horizontal", "y (km)", 1),
        ("vertical.svg", "vertical", z, 2),
    ] {
        let title = format!("{name}: {view} trajectory (o start, * end)");
        let series = per_uav(&|k, u| (km(traj, k, u)[0], km(traj, k, u)[axis]));
        let outlines: Vec<Series> = zones
            .iter()
            .enumerate()
            .map(|(i, z)| (format!("no-fly zone {}", i + 1), outline(z, axis)))
            .collect();
        out.push((
            file,
            Chart {
                title,
                x: "x (km)",
                y,
                markers: true,
                outlines: &outlines,
                ..Chart::default()
            }
            .draw(&series)?,
        ));
    }
    let mut pairs = Vec::new();
    for i in 0..n {
        for j in i + 1..n {
            let d = |k: usize| {
                let (a, b) = (km(traj, k, i), km(traj, k, j));
                (
                    t(k),
                    (0..3).map(|c| (a[c] - b[c]).powi(2)).sum::<f64>().sqrt(),
                )
            };
            pairs.push((
                format!("{}-{}", i + 1, j + 1),
                (0..traj.len()).map(d).collect(),
            ));
        }
    }
    let lines = [(d_safe * 1e-3, "D_safe"), (d_comm * 1e-3, "D_comm")];
    let title = format!("{name}: distance between every pair");
    let chart = Chart {
        title,
        x: "t (s)",
        y: "distance (km)",
        lines: &lines,
        ..Chart::default()
    };
    out.push(("distances.svg", chart.draw(&pairs)?));
    let deg = 180.0 / std::f64::consts::PI;
    let plots = [
        ("thrust.svg", "thrust", "thrust (kN)", 1e-3, 0, true),
        (
            "load_factor.svg",
            "load factor",
            "load factor n",
            1.0,
            1,
            true,
        ),
        ("bank.svg", "bank angle", "bank angle (deg)", deg, 2, true),
        ("heading.svg", "heading", "heading chi (deg)", deg, 2, false),
    ];
    for (file, what, y, scale, index, is_control) in plots {
        let series = per_uav(&|k, u| {
            let v = if is_control {
                traj.control(k, u).map(|c| c[index])
            } else {
                traj.state(k, u).map(|s| s[index])
            };
            (t(k), v.unwrap_or_default() * scale)
        });
        out.push((
            file,
            Chart {
                title: format!("{name}: {what}"),
                x: "t (s)",
                y,
                ..Chart::default()
            }
            .draw(&series)?,
        ));
    }
    Ok(out)
}

/// A zone's outline in km seen from above (`axis` 1: x-y) or from the
/// side (`axis` 2: x-z), closed.
fn outline(zone: &NoFlyZone, axis: usize) -> Vec<(f64, f64)> {
    let circle = |cx: f64, cy: f64, r: f64| -> Vec<(f64, f64)> {
        (0..=72)
            .map(|k| {
                let a = k as f64 * std::f64::consts::TAU / 72.0;
                ((cx + r * a.cos()) * 1e-3, (cy + r * a.sin()) * 1e-3)
            })
            .collect()
    };
    match *zone {
        NoFlyZone::Cylinder { centre, radius, z } if axis == 2 => {
            let (x0, x1) = ((centre[0] - radius) * 1e-3, (centre[0] + radius) * 1e-3);
            let (z0, z1) = (z.0 * 1e-3, z.1 * 1e-3);
            vec![(x0, z0), (x1, z0), (x1, z1), (x0, z1), (x0, z0)]
        }
        NoFlyZone::Cylinder { centre, radius, .. } => circle(centre[0], centre[1], radius),
        NoFlyZone::Sphere { centre, radius } => circle(centre.x, centre[axis], radius),
        _ => Vec::new(),
    }
}

/// Figs 4-5: the trajectories in 3-D, in an oblique projection.
fn trajectory_3d(name: &str, traj: &Trajectory<6, 3>, labels: &[String]) -> Result<String, Error> {
    svg(|root| {
        let all =
            || (0..traj.len()).flat_map(move |k| (0..traj.vehicles()).map(move |u| km(traj, k, u)));
        let (xr, yr, zr) = (
            span(all().map(|p| p[0])),
            span(all().map(|p| p[1])),
            span(all().map(|p| p[2])),
        );
        let title = format!("{name}: trajectories (o start, * end; z is the paper's axis)");
        let mut chart = ChartBuilder::on(root)
            .caption(title, ("sans-serif", 22))
            .margin(20)
            .build_cartesian_3d(xr.0..xr.1, zr.0..zr.1, yr.0..yr.1)?;
        chart.with_projection(|mut p| {
            (p.yaw, p.pitch, p.scale) = (0.6, 0.35, 0.85);
            p.into_matrix()
        });
        chart
            .configure_axes()
            .x_formatter(&|v| format!("x {v:.0} km"))
            .y_formatter(&|v| format!("z {v:.0} km"))
            .z_formatter(&|v| format!("y {v:.0} km"))
            .draw()?;
        for (u, label) in labels.iter().enumerate() {
            let c = colour(u);
            let p = |k: usize| {
                let [x, y, z] = km(traj, k, u);
                (x, z, y)
            };
            chart
                .draw_series(LineSeries::new((0..traj.len()).map(p), c.stroke_width(2)))?
                .label(label)
                .legend(move |(x, y)| PathElement::new([(x, y), (x + 18, y)], c.stroke_width(2)));
            chart.draw_series([Circle::new(p(0), 5, c.stroke_width(2))])?;
            chart.draw_series([Text::new("*", p(traj.len() - 1), star(c))])?;
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()?;
        Ok(())
    })
}

/// A box plot of the final penalised objective of each algorithm over
/// seeds, on a log scale.
pub fn boxplot(samples: &[(String, Vec<f64>)]) -> Result<String, Error> {
    svg(|root| {
        let logs: Vec<Vec<f32>> = samples
            .iter()
            .map(|(_, v)| v.iter().map(|x| x.max(1e-300).log10() as f32).collect())
            .collect();
        let (lo, hi) = span(logs.iter().flatten().map(|&v| v as f64));
        let mut chart = ChartBuilder::on(root)
            .caption("Final penalised objective over seeds", ("sans-serif", 22))
            .margin(12)
            .x_label_area_size(45)
            .y_label_area_size(70)
            .build_cartesian_2d(
                (0..samples.len() as u32).into_segmented(),
                lo as f32..hi as f32,
            )?;
        chart
            .configure_mesh()
            .x_desc("algorithm")
            .y_desc("log10 (objective + violation)")
            .x_label_formatter(&|v| match v {
                SegmentValue::CenterOf(i) | SegmentValue::Exact(i) => samples
                    .get(*i as usize)
                    .map(|s| s.0.clone())
                    .unwrap_or_default(),
                SegmentValue::Last => String::new(),
            })
            .draw()?;
        for (i, values) in logs.iter().enumerate().filter(|(_, v)| !v.is_empty()) {
            let q = Quartiles::new(values);
            let plot = Boxplot::new_vertical(SegmentValue::CenterOf(i as u32), &q);
            chart.draw_series([plot.width(60).style(colour(i).stroke_width(2))])?;
        }
        Ok(())
    })
}
