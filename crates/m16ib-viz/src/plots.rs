//! The report's figures (Figs. 5–12) as PNG: joint angles, velocities and
//! accelerations, the end effector's position, velocity and acceleration in
//! the base frame, its 3-D path, and the motor torques. Time runs from 0
//! (the report's `linspace(1, T, points)` starts at 1: docs/annex-defects.md §8);
//! torques are the motors' own, positive about each joint's z axis, as in
//! `lift.csv`. The end effector is O_7, the flange origin where the block
//! sits; its acceleration is p̈ without gravity (the report's Fig. 10 folds
//! gravity in and uses the block's axes).
//!
//! Each figure is 1000 × 640 px with a title, a subtitle naming the run,
//! axis labels with units, tick labels, a grid, a zero line and a legend per
//! series; overlapping curves stay apart by dash pattern as well as colour.

use std::path::{Path, PathBuf};

use m16ib_core::io::output::Staged;
use m16ib_core::model::drives::Drives;
use m16ib_core::{Error, Result, Trajectory};
use m16ib_core::{Robot, NJ};
use nalgebra::Vector3;

use crate::canvas::{Canvas, Font, HAlign, Rgb, VAlign, BLACK, WHITE};
use crate::motion::{check_trajectory, end_effector};

/// One encoded figure.
#[derive(Clone, Debug, PartialEq)]
pub struct Figure {
    /// File name inside `plots/`, e.g. `fig05_joint_angles.png`.
    pub file_name: &'static str,
    /// The figure's title.
    pub title: &'static str,
    /// The PNG bytes.
    pub png: Vec<u8>,
}

/// Figure size (px).
pub const WIDTH: usize = 1000;
/// Figure height (px).
pub const HEIGHT: usize = 640;

/// The data area of a time chart: left, top, right, bottom (px).
pub const PLOT_AREA: [f64; 4] = [112.0, 80.0, WIDTH as f64 - 190.0, HEIGHT as f64 - 72.0];

/// Series colours (matplotlib's "tab10", first six): joints 1 … 6, or x, y, z.
pub const COLORS: [Rgb; 6] =
    [[31, 119, 180], [255, 127, 14], [44, 160, 44], [214, 39, 40], [148, 103, 189], [140, 86, 75]];
const DASHES: [&[f64]; 6] = [&[], &[], &[], &[12.0, 6.0], &[2.0, 5.0], &[12.0, 5.0, 2.0, 5.0]];
pub(crate) const GRID: Rgb = [222, 222, 222];
const ZERO: Rgb = [150, 150, 150];
pub(crate) const SUBTLE: Rgb = [90, 90, 90];
const LINE_WIDTH: f64 = 2.2;

/// One curve of a time chart.
struct Series {
    label: String,
    color: Rgb,
    dash: &'static [f64],
    y: Vec<f64>,
}

/// A "nice" tick step near `span / target` (1, 2 or 5 × 10^k) and the decimals it needs.
fn nice_step(span: f64, target: f64) -> (f64, usize) {
    let raw = span / target;
    let mut e = raw.log10().floor();
    let n = raw / 10f64.powf(e);
    let m = if n < 1.5 {
        1.0
    } else if n < 3.5 {
        2.0
    } else if n < 7.5 {
        5.0
    } else {
        e += 1.0;
        1.0
    };
    (m * 10f64.powf(e), (-e).max(0.0) as usize)
}

/// Multiples of `step` within [lo, hi].
pub(crate) fn ticks(lo: f64, hi: f64, step: f64) -> Vec<f64> {
    let i0 = (lo / step - 1e-9).ceil() as i64;
    let i1 = (hi / step + 1e-9).floor() as i64;
    (i0..=i1).map(|i| i as f64 * step).collect()
}

pub(crate) fn tick_label(v: f64, step: f64, decimals: usize) -> String {
    let v = if v.abs() < 1e-9 * step { 0.0 } else { v };
    format!("{v:.decimals$}")
}

/// Axis limits rounded out to whole tick steps around [min, max]. A flat
/// range (all values equal to within 1e-12 of their size) gets ±10 % (or ±1).
pub(crate) fn value_axis(min: f64, max: f64, target: f64) -> (f64, f64, f64, usize) {
    let size = min.abs().max(max.abs());
    let (min, max) = if max - min <= 1e-12 * size.max(1.0) {
        let c = 0.5 * (min + max);
        let h = if c.abs() > 1e-12 { 0.1 * c.abs() } else { 1.0 };
        (c - h, c + h)
    } else {
        (min, max)
    };
    let (step, dec) = nice_step(max - min, target);
    ((min / step - 1e-9).floor() * step, (max / step + 1e-9).ceil() * step, step, dec)
}

/// x + 0.5 snapped to a pixel centre, for crisp one-pixel lines.
pub(crate) fn snap(v: f64) -> f64 {
    v.floor() + 0.5
}

/// A legend box with one row per (label, colour, dash) at the top left (x, y).
pub(crate) fn legend(c: &mut Canvas, x: f64, y: f64, entries: &[(&str, Rgb, &[f64], bool)]) {
    let (cw, ch) = Font::Normal.cell();
    let longest = entries.iter().map(|e| e.0.chars().count()).max().unwrap_or(0);
    let row = ch as f64 + 8.0;
    let (w, h) = (54.0 + (cw * longest) as f64 + 12.0, row * entries.len() as f64 + 10.0);
    c.fill_rect(x, y, x + w, y + h, WHITE);
    c.rect(snap(x), snap(y), snap(x + w), snap(y + h), [160, 160, 160]);
    for (k, (label, color, dash, marker)) in entries.iter().enumerate() {
        let yc = y + 5.0 + row * (k as f64 + 0.5);
        if *marker {
            c.disc(x + 27.0, yc, 6.0, *color);
        } else {
            c.polyline(&[(x + 10.0, yc), (x + 44.0, yc)], LINE_WIDTH, *color, dash);
        }
        c.text(label, x + 54.0, yc, Font::Normal, BLACK, HAlign::Left, VAlign::Middle);
    }
}

/// Title and subtitle, centred over [l, r].
pub(crate) fn heading(c: &mut Canvas, title: &str, subtitle: &str, l: f64, r: f64) {
    c.text(title, 0.5 * (l + r), 14.0, Font::Title, BLACK, HAlign::Center, VAlign::Top);
    c.text(subtitle, 0.5 * (l + r), 46.0, Font::Small, SUBTLE, HAlign::Center, VAlign::Top);
}

/// A chart of `series` against time, t from 0 to the last sample.
fn time_chart(title: &str, subtitle: &str, y_label: &str, t: &[f64], series: &[Series]) -> Canvas {
    line_chart(title, subtitle, "time (s)", y_label, t, series)
}

/// A chart of `series` against `t` (from 0 or its first value, whichever is lower), the x axis labelled `x_label`.
fn line_chart(title: &str, subtitle: &str, x_label: &str, y_label: &str, t: &[f64], series: &[Series]) -> Canvas {
    let mut c = Canvas::new(WIDTH, HEIGHT, WHITE);
    let [l, top, r, bot] = PLOT_AREA;
    heading(&mut c, title, subtitle, l, r);

    let xlo = t[0].min(0.0);
    let t_end = t[t.len() - 1];
    let xhi = if t_end - xlo > 1e-9 { t_end } else { xlo + 1.0 }; // one sample at t = 0: a 1 s axis
    let (xstep, xdec) = nice_step(xhi - xlo, 10.0);
    let (ymin, ymax) = series
        .iter()
        .flat_map(|s| s.y.iter())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
    let (ylo, yhi, ystep, ydec) = value_axis(ymin, ymax, 7.0);
    let px = |x: f64| l + (x - xlo) / (xhi - xlo) * (r - l);
    let py = |y: f64| bot - (y - ylo) / (yhi - ylo) * (bot - top);

    let xt = ticks(xlo, xhi, xstep);
    let yt = ticks(ylo, yhi, ystep);
    for &x in &xt {
        c.polyline(&[(snap(px(x)), top), (snap(px(x)), bot)], 1.0, GRID, &[]);
    }
    for &y in &yt {
        c.polyline(&[(l, snap(py(y))), (r, snap(py(y)))], 1.0, GRID, &[]);
    }
    if ylo < 0.0 && yhi > 0.0 {
        c.polyline(&[(l, snap(py(0.0))), (r, snap(py(0.0)))], 1.0, ZERO, &[]);
    }

    c.clip(l, top, r, bot);
    for s in series {
        let pts: Vec<(f64, f64)> = t.iter().zip(&s.y).map(|(&x, &y)| (px(x), py(y))).collect();
        c.polyline(&pts, LINE_WIDTH, s.color, s.dash);
    }
    c.unclip();

    c.rect(snap(l), snap(top), snap(r), snap(bot), BLACK);
    for &x in &xt {
        let xp = snap(px(x));
        c.polyline(&[(xp, bot), (xp, bot + 6.0)], 1.0, BLACK, &[]);
        c.text(&tick_label(x, xstep, xdec), xp, bot + 9.0, Font::Small, BLACK, HAlign::Center, VAlign::Top);
    }
    let mut widest = 0;
    for &y in &yt {
        let yp = snap(py(y));
        let s = tick_label(y, ystep, ydec);
        widest = widest.max(Canvas::text_size(&s, Font::Small).0);
        c.polyline(&[(l - 6.0, yp), (l, yp)], 1.0, BLACK, &[]);
        c.text(&s, l - 9.0, yp, Font::Small, BLACK, HAlign::Right, VAlign::Middle);
    }
    c.text(x_label, 0.5 * (l + r), bot + 34.0, Font::Normal, BLACK, HAlign::Center, VAlign::Top);
    let ylx = (l - 9.0 - widest as f64 - 18.0).max(14.0);
    c.text_up(y_label, ylx, 0.5 * (top + bot), Font::Normal, BLACK);

    let entries: Vec<(&str, Rgb, &[f64], bool)> =
        series.iter().map(|s| (s.label.as_str(), s.color, s.dash, false)).collect();
    legend(&mut c, r + 18.0, top, &entries);
    c
}

fn joint_series(robot: &Robot, values: &[nalgebra::Vector6<f64>]) -> Vec<Series> {
    (0..NJ)
        .map(|i| Series {
            label: robot.names().joints[i].clone(),
            color: COLORS[i],
            dash: DASHES[i],
            y: values.iter().map(|v| v[i]).collect(),
        })
        .collect()
}

fn xyz_series(values: &[Vector3<f64>]) -> Vec<Series> {
    ["x", "y", "z"]
        .iter()
        .enumerate()
        .map(|(i, name)| Series {
            label: name.to_string(),
            color: COLORS[i],
            dash: [&[][..], &[12.0, 6.0][..], &[12.0, 5.0, 2.0, 5.0][..]][i],
            y: values.iter().map(|v| v[i]).collect(),
        })
        .collect()
}

/// The 3-D path of O_7 in a box with equal scales, seen from azimuth −37.5°
/// and elevation 30° (MATLAB's default `view(3)`), with its shadow on the floor.
fn path_chart(title: &str, subtitle: &str, pts: &[Vector3<f64>]) -> Canvas {
    let mut c = Canvas::new(WIDTH, HEIGHT, WHITE);
    let (l, r, top, bot) = (90.0, WIDTH as f64 - 210.0, 92.0, HEIGHT as f64 - 64.0);
    heading(&mut c, title, subtitle, l, r);

    let mut lo = pts[0];
    let mut hi = pts[0];
    for p in pts {
        lo = lo.inf(p);
        hi = hi.sup(p);
    }
    let span = (hi - lo).max() * 1.25;
    let span = if span > 0.1 { span } else { 0.1 };
    let (step, dec) = nice_step(span, 4.0);
    let mid = (lo + hi) * 0.5;
    let blo = mid.map(|m| ((m - 0.5 * span) / step - 1e-9).floor() * step);
    let bhi = mid.map(|m| ((m + 0.5 * span) / step + 1e-9).ceil() * step);

    let (az, el) = ((-37.5f64).to_radians(), 30f64.to_radians());
    let phi = az - std::f64::consts::FRAC_PI_2;
    let view = Vector3::new(el.cos() * phi.cos(), el.cos() * phi.sin(), el.sin());
    let right = Vector3::new(-phi.sin(), phi.cos(), 0.0);
    let up = view.cross(&right);
    let corners: Vec<Vector3<f64>> = (0..8)
        .map(|k| {
            Vector3::new(
                if k & 1 == 0 { blo.x } else { bhi.x },
                if k & 2 == 0 { blo.y } else { bhi.y },
                if k & 4 == 0 { blo.z } else { bhi.z },
            )
        })
        .collect();
    let (mut s0, mut s1) = ((f64::INFINITY, f64::INFINITY), (f64::NEG_INFINITY, f64::NEG_INFINITY));
    for p in &corners {
        let (u, v) = (p.dot(&right), p.dot(&up));
        s0 = (s0.0.min(u), s0.1.min(v));
        s1 = (s1.0.max(u), s1.1.max(v));
    }
    let scale = ((r - l) / (s1.0 - s0.0)).min((bot - top) / (s1.1 - s0.1));
    let (cx, cy) = (0.5 * (l + r), 0.5 * (top + bot));
    let (mu, mv) = (0.5 * (s0.0 + s1.0), 0.5 * (s0.1 + s1.1));
    let proj = |p: Vector3<f64>| (cx + (p.dot(&right) - mu) * scale, cy - (p.dot(&up) - mv) * scale);
    let line3 = |c: &mut Canvas, a: Vector3<f64>, b: Vector3<f64>, w: f64, col: Rgb, dash: &[f64]| {
        c.polyline(&[proj(a), proj(b)], w, col, dash);
    };

    // The walls the viewer looks at from inside: floor z = lo, and the far x and y walls.
    let back_x = if view.x < 0.0 { bhi.x } else { blo.x };
    let back_y = if view.y < 0.0 { bhi.y } else { blo.y };
    let front_x = if back_x == bhi.x { blo.x } else { bhi.x };
    let front_y = if back_y == bhi.y { blo.y } else { bhi.y };
    let (xt, yt, zt) = (ticks(blo.x, bhi.x, step), ticks(blo.y, bhi.y, step), ticks(blo.z, bhi.z, step));
    for &x in &xt {
        line3(&mut c, Vector3::new(x, blo.y, blo.z), Vector3::new(x, bhi.y, blo.z), 1.0, GRID, &[]);
        line3(&mut c, Vector3::new(x, back_y, blo.z), Vector3::new(x, back_y, bhi.z), 1.0, GRID, &[]);
    }
    for &y in &yt {
        line3(&mut c, Vector3::new(blo.x, y, blo.z), Vector3::new(bhi.x, y, blo.z), 1.0, GRID, &[]);
        line3(&mut c, Vector3::new(back_x, y, blo.z), Vector3::new(back_x, y, bhi.z), 1.0, GRID, &[]);
    }
    for &z in &zt {
        line3(&mut c, Vector3::new(back_x, blo.y, z), Vector3::new(back_x, bhi.y, z), 1.0, GRID, &[]);
        line3(&mut c, Vector3::new(blo.x, back_y, z), Vector3::new(bhi.x, back_y, z), 1.0, GRID, &[]);
    }
    let edge = [120, 120, 120];
    let floor = [
        Vector3::new(blo.x, blo.y, blo.z),
        Vector3::new(bhi.x, blo.y, blo.z),
        Vector3::new(bhi.x, bhi.y, blo.z),
        Vector3::new(blo.x, bhi.y, blo.z),
    ];
    for k in 0..4 {
        line3(&mut c, floor[k], floor[(k + 1) % 4], 1.0, edge, &[]);
    }
    line3(&mut c, Vector3::new(back_x, back_y, blo.z), Vector3::new(back_x, back_y, bhi.z), 1.0, edge, &[]);
    line3(&mut c, Vector3::new(back_x, front_y, blo.z), Vector3::new(back_x, front_y, bhi.z), 1.0, edge, &[]);
    line3(&mut c, Vector3::new(front_x, back_y, blo.z), Vector3::new(front_x, back_y, bhi.z), 1.0, edge, &[]);
    line3(&mut c, Vector3::new(back_x, blo.y, bhi.z), Vector3::new(back_x, bhi.y, bhi.z), 1.0, edge, &[]);
    line3(&mut c, Vector3::new(blo.x, back_y, bhi.z), Vector3::new(bhi.x, back_y, bhi.z), 1.0, edge, &[]);

    // Tick labels on the front floor edges, pushed outwards across their edge
    // (so the two sets part at the shared corner), and on the leftmost vertical edge.
    let label_axis =
        |c: &mut Canvas, ts: &[f64], at: &dyn Fn(f64) -> Vector3<f64>, outward: Vector3<f64>, name: &str| {
            let (a, b) = (proj(at(ts[0])), proj(at(ts[0]) + outward));
            let n = ((b.0 - a.0), (b.1 - a.1));
            let len = (n.0 * n.0 + n.1 * n.1).sqrt().max(1e-9);
            let n = (n.0 / len, n.1 / len);
            for &v in ts {
                let (x, y) = proj(at(v));
                let s = tick_label(v, step, dec);
                let half = 0.5 * Canvas::text_size(&s, Font::Small).0 as f64;
                let d = 14.0 + half * n.0.abs();
                c.text(&s, x + n.0 * d, y + n.1 * d, Font::Small, BLACK, HAlign::Center, VAlign::Middle);
            }
            let m = 0.5 * (ts[0] + ts[ts.len() - 1]);
            let (x, y) = proj(at(m));
            c.text(name, x + n.0 * 70.0, y + n.1 * 70.0, Font::Normal, BLACK, HAlign::Center, VAlign::Middle);
        };
    let (out_x, out_y) = (Vector3::new(front_x - back_x, 0.0, 0.0), Vector3::new(0.0, front_y - back_y, 0.0));
    label_axis(&mut c, &xt, &|x| Vector3::new(x, front_y, blo.z), out_y, "x (m)");
    label_axis(&mut c, &yt, &|y| Vector3::new(front_x, y, blo.z), out_x, "y (m)");
    let zc = [(blo.x, blo.y), (bhi.x, blo.y), (blo.x, bhi.y), (bhi.x, bhi.y)]
        .into_iter()
        .min_by(|a, b| {
            let pa = proj(Vector3::new(a.0, a.1, blo.z)).0;
            let pb = proj(Vector3::new(b.0, b.1, blo.z)).0;
            pa.total_cmp(&pb)
        })
        .unwrap_or((blo.x, blo.y));
    for &z in &zt {
        let (x, y) = proj(Vector3::new(zc.0, zc.1, z));
        c.polyline(&[(x - 6.0, y), (x, y)], 1.0, BLACK, &[]);
        c.text(&tick_label(z, step, dec), x - 9.0, y, Font::Small, BLACK, HAlign::Right, VAlign::Middle);
    }
    let (x, y) = proj(Vector3::new(zc.0, zc.1, 0.5 * (blo.z + bhi.z)));
    c.text_up("z (m)", x - 70.0, y, Font::Normal, BLACK);

    // The path, its shadow on the floor, and drop lines from its ends.
    let shadow: Vec<(f64, f64)> = pts.iter().map(|p| proj(Vector3::new(p.x, p.y, blo.z))).collect();
    c.polyline(&shadow, 1.5, [170, 170, 170], &[8.0, 5.0]);
    let (first, last) = (pts[0], pts[pts.len() - 1]);
    for p in [first, last] {
        line3(&mut c, p, Vector3::new(p.x, p.y, blo.z), 1.2, [150, 150, 150], &[2.0, 4.0]);
    }
    let path: Vec<(f64, f64)> = pts.iter().map(|p| proj(*p)).collect();
    c.polyline(&path, 3.0, COLORS[0], &[]);
    let (start_c, end_c) = (COLORS[2], COLORS[3]);
    let (sx, sy) = proj(first);
    c.disc(sx, sy, 6.0, start_c);
    let (ex, ey) = proj(last);
    c.disc(ex, ey, 6.0, end_c);

    legend(
        &mut c,
        r + 24.0,
        top,
        &[
            ("path of O_7", COLORS[0], &[], false),
            ("start", start_c, &[], true),
            ("end", end_c, &[], true),
            ("floor shadow", [170, 170, 170], &[8.0, 5.0], false),
        ],
    );
    c
}

/// Every figure of `traj`, encoded. `robot` is the model the trajectory was planned with.
pub fn figures(robot: &Robot, traj: &Trajectory) -> Result<Vec<Figure>> {
    check_trajectory(traj)?;
    let subtitle = format!(
        "{}, {} kg payload, {} samples at dt = {} s",
        m16ib_core::model::presets::title(robot),
        robot.members()[NJ].mass,
        traj.len(),
        traj.dt
    );
    let ee: Vec<_> = (0..traj.len()).map(|k| end_effector(robot, &traj.q[k], &traj.qd[k], &traj.qdd[k])).collect();
    let pos: Vec<Vector3<f64>> = ee.iter().map(|e| e.pose.translation.vector).collect();
    let vel: Vec<Vector3<f64>> = ee.iter().map(|e| e.velocity).collect();
    let acc: Vec<Vector3<f64>> = ee.iter().map(|e| e.acceleration).collect();
    let t = &traj.t;
    let charts: [(&'static str, &'static str, Canvas); 8] = [
        (
            "fig05_joint_angles.png",
            "Joint angles",
            time_chart("Joint angles", &subtitle, "angle (rad)", t, &joint_series(robot, &traj.q)),
        ),
        (
            "fig06_joint_velocities.png",
            "Joint velocities",
            time_chart("Joint velocities", &subtitle, "angular velocity (rad/s)", t, &joint_series(robot, &traj.qd)),
        ),
        (
            "fig07_joint_accelerations.png",
            "Joint accelerations",
            time_chart(
                "Joint accelerations",
                &subtitle,
                "angular acceleration (rad/s²)",
                t,
                &joint_series(robot, &traj.qdd),
            ),
        ),
        (
            "fig08_end_effector_position.png",
            "End-effector position (base frame)",
            time_chart("End-effector position O_7 (base frame)", &subtitle, "position (m)", t, &xyz_series(&pos)),
        ),
        (
            "fig09_end_effector_velocity.png",
            "End-effector velocity (base frame)",
            time_chart("End-effector velocity (base frame)", &subtitle, "velocity (m/s)", t, &xyz_series(&vel)),
        ),
        (
            "fig10_end_effector_acceleration.png",
            "End-effector acceleration (base frame, without gravity)",
            time_chart(
                "End-effector acceleration (base frame, without gravity)",
                &subtitle,
                "acceleration (m/s²)",
                t,
                &xyz_series(&acc),
            ),
        ),
        (
            "fig11_path_3d.png",
            "3-D path of the end effector (base frame)",
            path_chart("3-D path of the end effector (base frame)", &subtitle, &pos),
        ),
        (
            "fig12_joint_torques.png",
            "Motor torques",
            time_chart("Motor torques", &subtitle, "torque (N·m)", t, &joint_series(robot, &traj.tau)),
        ),
    ];
    charts.into_iter().map(|(file_name, title, c)| Ok(Figure { file_name, title, png: c.to_png()? })).collect()
}

/// Writes every figure into `dir` (created if needed), all or nothing; returns the paths.
pub fn write_plots(dir: impl AsRef<Path>, robot: &Robot, traj: &Trajectory) -> Result<Vec<PathBuf>> {
    let dir = dir.as_ref();
    let figs = figures(robot, traj)?;
    std::fs::create_dir_all(dir).map_err(|source| Error::Io {
        action: "create the plots folder",
        path: dir.to_path_buf(),
        source,
    })?;
    let mut staged = Staged::new();
    for f in &figs {
        staged.add(dir.join(f.file_name), &f.png)?;
    }
    staged.commit()
}

/// The tracking error e = q_ref − q of a simulated run against time, one
/// curve per joint: `tracking_error.png`.
pub fn tracking_error_figure(robot: &Robot, t: &[f64], err: &[nalgebra::Vector6<f64>]) -> Result<Figure> {
    if t.is_empty() || t.len() != err.len() || !err.iter().all(|e| e.iter().all(|x| x.is_finite())) {
        return Err(Error::invalid(
            "tracking error",
            format!("{} samples", err.len()),
            "needs one finite error per time",
        ));
    }
    let subtitle = format!("{}, {} samples", m16ib_core::model::presets::title(robot), t.len());
    let c = time_chart("Tracking error q_ref − q", &subtitle, "error (rad)", t, &joint_series(robot, err));
    Ok(Figure { file_name: "tracking_error.png", title: "Tracking error", png: c.to_png()? })
}

/// A recorded motion's measured joint torques (solid) beside those m16ib computes for it
/// (dashed, the same colour): `fig17_measured_torques.png`.
pub fn measured_torque_figure(robot: &Robot, traj: &Trajectory, measured: &[nalgebra::Vector6<f64>]) -> Result<Figure> {
    let n = traj.len();
    if n == 0 || measured.len() != n || traj.tau.len() != n || !measured.iter().all(|e| e.iter().all(|x| x.is_finite()))
    {
        return Err(Error::invalid(
            "measured torque",
            format!("{} samples", measured.len()),
            "needs one finite torque per sample",
        ));
    }
    let subtitle =
        format!("{}, {} samples; solid: measured, dashed: computed", m16ib_core::model::presets::title(robot), n);
    let mut series = Vec::new();
    for i in 0..NJ {
        let name = &robot.names().joints[i];
        series.push(Series {
            label: format!("{name} measured"),
            color: COLORS[i],
            dash: &[],
            y: measured.iter().map(|v| v[i]).collect(),
        });
        series.push(Series {
            label: format!("{name} computed"),
            color: COLORS[i],
            dash: &[8.0, 5.0],
            y: traj.tau.iter().map(|v| v[i]).collect(),
        });
    }
    let c = time_chart("Measured and computed joint torques", &subtitle, "torque (N·m)", &traj.t, &series);
    Ok(Figure {
        file_name: "fig17_measured_torques.png",
        title: "Measured and computed joint torques",
        png: c.to_png()?,
    })
}

/// Fig. 13, with drives: per motor the operating points (|ω_m|, |τ_m|) of
/// every sample (rpm, N·m), beside the motor's rated torque (dashed), peak
/// torque (solid) and top speed (vertical), where the drives give them:
/// `fig13_motor_operating_points.png`. Needs the trajectory's motor columns
/// ([`Trajectory::with_motors`]).
pub fn motor_operating_points_figure(robot: &Robot, traj: &Trajectory, drives: &Drives) -> Result<Figure> {
    let n = traj.len();
    let finite = |v: &[nalgebra::Vector6<f64>]| v.iter().all(|x| x.iter().all(|y| y.is_finite()));
    if n == 0
        || traj.tau_motor.len() != n
        || traj.speed_motor.len() != n
        || !finite(&traj.tau_motor)
        || !finite(&traj.speed_motor)
    {
        return Err(Error::invalid(
            "motor operating points",
            format!("{} motor samples for {n} samples", traj.tau_motor.len()),
            "need one finite motor torque and speed per sample",
        ));
    }
    let rpm = 60.0 / std::f64::consts::TAU;
    let mut c = Canvas::new(WIDTH, HEIGHT, WHITE);
    let subtitle = format!(
        "{}, {} kg payload, {n} samples; dashed: rated torque, solid: peak torque, vertical: top speed",
        m16ib_core::model::presets::title(robot),
        robot.members()[NJ].mass
    );
    heading(&mut c, "Motor operating points", &subtitle, 0.0, WIDTH as f64);
    let cols = 3usize; // and two rows
    let (x0, y0, cell_w, cell_h) = (8.0, 70.0, (WIDTH as f64 - 16.0) / 3.0, (HEIGHT as f64 - 78.0) / 2.0);
    for i in 0..NJ {
        let (col, row) = ((i % cols) as f64, (i / cols) as f64);
        let (l, top) = (x0 + col * cell_w + 62.0, y0 + row * cell_h + 26.0);
        let (r, bot) = (x0 + (col + 1.0) * cell_w - 14.0, y0 + (row + 1.0) * cell_h - 44.0);
        let speeds: Vec<f64> = traj.speed_motor.iter().map(|w| w[i].abs() * rpm).collect();
        let torques: Vec<f64> = traj.tau_motor.iter().map(|t| t[i].abs()).collect();
        let (rated, peak, top_speed) =
            (drives.rated_torque[i], drives.peak_torque[i], drives.max_speed[i].map(|v| v * rpm));
        let xmax = speeds.iter().copied().chain(top_speed).fold(0.0, f64::max);
        let ymax = torques.iter().copied().chain(rated).chain(peak).fold(0.0, f64::max);
        let (_, xhi, xstep, xdec) = value_axis(0.0, xmax * 1.05, 4.0);
        let (_, yhi, ystep, ydec) = value_axis(0.0, ymax * 1.08, 5.0);
        let px = |x: f64| l + x / xhi * (r - l);
        let py = |y: f64| bot - y / yhi * (bot - top);
        let (xt, yt) = (ticks(0.0, xhi, xstep), ticks(0.0, yhi, ystep));
        for &x in &xt {
            c.polyline(&[(snap(px(x)), top), (snap(px(x)), bot)], 1.0, GRID, &[]);
        }
        for &y in &yt {
            c.polyline(&[(l, snap(py(y))), (r, snap(py(y)))], 1.0, GRID, &[]);
        }
        c.clip(l, top, r, bot);
        let limit_color: Rgb = [200, 30, 30];
        if let Some(v) = rated {
            c.polyline(&[(l, py(v)), (r, py(v))], 1.6, limit_color, &[10.0, 6.0]);
        }
        if let Some(v) = peak {
            c.polyline(&[(l, py(v)), (r, py(v))], 1.6, limit_color, &[]);
        }
        if let Some(v) = top_speed {
            c.polyline(&[(px(v), top), (px(v), bot)], 1.6, SUBTLE, &[]);
        }
        for (&x, &y) in speeds.iter().zip(&torques) {
            c.disc(px(x), py(y), 2.0, COLORS[i]);
        }
        c.unclip();
        c.rect(snap(l), snap(top), snap(r), snap(bot), BLACK);
        for &x in &xt {
            let xp = snap(px(x));
            c.polyline(&[(xp, bot), (xp, bot + 4.0)], 1.0, BLACK, &[]);
            c.text(&tick_label(x, xstep, xdec), xp, bot + 6.0, Font::Small, BLACK, HAlign::Center, VAlign::Top);
        }
        for &y in &yt {
            let yp = snap(py(y));
            c.polyline(&[(l - 4.0, yp), (l, yp)], 1.0, BLACK, &[]);
            c.text(&tick_label(y, ystep, ydec), l - 6.0, yp, Font::Small, BLACK, HAlign::Right, VAlign::Middle);
        }
        let name = format!("motor {} ({})", i + 1, robot.names().joints[i]);
        c.text(&name, 0.5 * (l + r), top - 6.0, Font::Normal, BLACK, HAlign::Center, VAlign::Bottom);
        c.text("|speed| (rpm)", 0.5 * (l + r), bot + 22.0, Font::Small, SUBTLE, HAlign::Center, VAlign::Top);
        c.text_up("|torque| (N·m)", l - 50.0, 0.5 * (top + bot), Font::Small, SUBTLE);
    }
    Ok(Figure { file_name: "fig13_motor_operating_points.png", title: "Motor operating points", png: c.to_png()? })
}

/// Fig. 14 of a retimed motion: the path speed ṡ against the path parameter
/// s, the chosen profile beside the speed bounds' maximum-velocity curve
/// √x̄(s) (drawn where finite): `fig14_phase_plane.png`.
pub fn phase_plane_figure(robot: &Robot, s: &[f64], x: &[f64], x_max: &[f64], duration: f64) -> Result<Figure> {
    let n = s.len();
    if n < 2 || x.len() != n || x_max.len() != n || !s.iter().chain(x).all(|v| v.is_finite()) {
        return Err(Error::invalid("phase plane", format!("{n} grid points"), "needs ≥ 2 finite points of s and ṡ²"));
    }
    let top = x.iter().fold(0.0, |a: f64, &b| a.max(b)).sqrt();
    // The bound where it is finite, capped at twice the profile's top so that the profile stays readable.
    let cap = if top > 0.0 { 2.0 * top } else { 1.0 };
    let series = vec![
        Series {
            label: "profile".into(),
            color: COLORS[0],
            dash: DASHES[0],
            y: x.iter().map(|v| v.max(0.0).sqrt()).collect(),
        },
        Series {
            label: "speed bound".into(),
            color: COLORS[3],
            dash: DASHES[3],
            y: x_max.iter().map(|v| if v.is_finite() { v.max(0.0).sqrt().min(cap) } else { cap }).collect(),
        },
    ];
    let subtitle = format!("{}, {n} grid points, {duration:.4} s", m16ib_core::model::presets::title(robot));
    let c = line_chart("Phase plane: path speed against path parameter", &subtitle, "s", "ds/dt (1/s)", s, &series);
    Ok(Figure { file_name: "fig14_phase_plane.png", title: "Phase plane", png: c.to_png()? })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nice_steps_are_one_two_five() {
        assert_eq!(nice_step(10.0, 10.0), (1.0, 0));
        assert_eq!(nice_step(0.2, 4.0), (0.05, 2));
        assert_eq!(nice_step(490.0, 7.0), (50.0, 0));
        assert_eq!(nice_step(0.9, 10.0).1, 1);
    }

    #[test]
    fn flat_ranges_still_span_an_axis() {
        let (lo, hi, step, _) = value_axis(-0.2, -0.2, 7.0);
        assert!(lo < -0.2 && hi > -0.2 && step > 0.0);
        let (lo, hi, _, _) = value_axis(0.0, 1e-17, 7.0);
        assert!(lo <= -0.5 && hi >= 0.5);
    }

    #[test]
    fn legends_name_the_joints_as_the_robot_does() {
        let robot = Robot::m16ib(2.0);
        let values = vec![nalgebra::Vector6::zeros(); 3];
        let labels: Vec<String> = joint_series(&robot, &values).into_iter().map(|s| s.label).collect();
        assert_eq!(labels, robot.names().joints.to_vec());
        assert_eq!(labels[0], "joint_1");
    }

    #[test]
    fn tick_labels_have_no_negative_zero() {
        assert_eq!(tick_label(-1e-17, 0.1, 1), "0.0");
        assert_eq!(tick_label(-0.5, 0.1, 1), "-0.5");
    }
}

/// A heat map of a sweep ([`heat_map_png`]): one cell per grid point (x across, y up,
/// equally spaced whatever the values), coloured by `values`, over the points' feasibility.
#[derive(Clone, Copy, Debug)]
pub struct HeatMap<'a> {
    /// Title.
    pub title: &'a str,
    /// Subtitle (the run).
    pub subtitle: &'a str,
    /// The x axis' label (with unit) and values.
    pub x: (&'a str, &'a [f64]),
    /// The y axis' label (with unit) and values.
    pub y: (&'a str, &'a [f64]),
    /// What the colour shows (with unit).
    pub value_label: &'a str,
    /// The value of cell (ix, iy) at `iy · x.len() + ix`; NaN where the point has none (its
    /// lift failed: drawn grey).
    pub values: &'a [f64],
    /// Whether each cell's point is feasible (same layout); the others are hatched, and a
    /// thick line separates the feasible cells from the rest: where the limits are reached.
    pub feasible: &'a [bool],
}

/// Colour of `u` ∈ [0, 1] on the viridis scale (matplotlib's, by five of its stops).
fn viridis(u: f64) -> Rgb {
    const STOPS: [[f64; 3]; 5] =
        [[68.0, 1.0, 84.0], [59.0, 82.0, 139.0], [33.0, 145.0, 140.0], [94.0, 201.0, 98.0], [253.0, 231.0, 37.0]];
    let x = u.clamp(0.0, 1.0) * 4.0;
    let k = (x.floor() as usize).min(3);
    let f = x - k as f64;
    std::array::from_fn(|c| (STOPS[k][c] + f * (STOPS[k + 1][c] - STOPS[k][c])).round() as u8)
}

/// The PNG of a sweep's heat map (1000 × 640 px): cells coloured by value with a colour bar,
/// infeasible cells hatched, failed points grey, and the feasibility boundary drawn thick.
/// Fails, naming the map, when the values or flags do not fill the grid.
pub fn heat_map_png(map: &HeatMap) -> Result<Vec<u8>> {
    let (nx, ny) = (map.x.1.len(), map.y.1.len());
    if nx == 0 || ny == 0 || map.values.len() != nx * ny || map.feasible.len() != nx * ny {
        return Err(Error::invalid(
            "heat map",
            map.title,
            format!("needs {nx} × {ny} values and flags, got {} and {}", map.values.len(), map.feasible.len()),
        ));
    }
    let mut c = Canvas::new(WIDTH, HEIGHT, WHITE);
    let [l, top, _, _] = PLOT_AREA;
    let (r, bot) = (WIDTH as f64 - 260.0, HEIGHT as f64 - 96.0);
    heading(&mut c, map.title, map.subtitle, l, WIDTH as f64 - 112.0);
    let (cw, ch) = ((r - l) / nx as f64, (bot - top) / ny as f64);
    let cell = |ix: usize, iy: usize| (l + ix as f64 * cw, bot - (iy + 1) as f64 * ch);
    let (lo, hi) = map
        .values
        .iter()
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
    // The colours span the values exactly (the lowest value is the scale's first colour).
    let (vlo, vhi) = match lo.partial_cmp(&hi) {
        Some(std::cmp::Ordering::Less) => (lo, hi),
        Some(_) => {
            let (a, b, _, _) = value_axis(lo, hi, 6.0); // one value: ±10 % around it
            (a, b)
        }
        None => (0.0, 1.0),
    };
    let (vstep, vdec) = nice_step(vhi - vlo, 6.0);
    let grey: Rgb = [200, 200, 200];
    for iy in 0..ny {
        for ix in 0..nx {
            let k = iy * nx + ix;
            let (x0, y0) = cell(ix, iy);
            let v = map.values[k];
            let fill = if v.is_finite() { viridis((v - vlo) / (vhi - vlo)) } else { grey };
            c.fill_rect(x0, y0, x0 + cw, y0 + ch, fill);
            if !map.feasible[k] {
                c.clip(x0, y0, x0 + cw, y0 + ch);
                let mut d = -ch;
                while d < cw {
                    c.polyline(&[(x0 + d, y0 + ch), (x0 + d + ch, y0)], 1.4, WHITE, &[]);
                    d += 9.0;
                }
                c.unclip();
            }
        }
    }
    // The feasibility boundary: between neighbours that differ, and around feasible edge cells.
    let f = |ix: usize, iy: usize| map.feasible[iy * nx + ix];
    let edge: Rgb = [200, 30, 30];
    for iy in 0..ny {
        for ix in 0..nx {
            let (x0, y0) = cell(ix, iy);
            if ix + 1 < nx && f(ix, iy) != f(ix + 1, iy) {
                c.polyline(&[(x0 + cw, y0), (x0 + cw, y0 + ch)], 3.5, edge, &[]);
            }
            if iy + 1 < ny && f(ix, iy) != f(ix, iy + 1) {
                c.polyline(&[(x0, y0), (x0 + cw, y0)], 3.5, edge, &[]);
            }
        }
    }
    c.rect(snap(l), snap(top), snap(r), snap(bot), BLACK);
    // Axis labels at the cell centres, at most about ten per axis.
    let label = |v: f64| format!("{}", m16ib_core::math::error::Number(v));
    for ix in (0..nx).step_by(nx.div_ceil(10)) {
        let xp = snap(l + (ix as f64 + 0.5) * cw);
        c.polyline(&[(xp, bot), (xp, bot + 6.0)], 1.0, BLACK, &[]);
        c.text(&label(map.x.1[ix]), xp, bot + 9.0, Font::Small, BLACK, HAlign::Center, VAlign::Top);
    }
    let mut widest = 0;
    for iy in (0..ny).step_by(ny.div_ceil(12)) {
        let yp = snap(bot - (iy as f64 + 0.5) * ch);
        let s = label(map.y.1[iy]);
        widest = widest.max(Canvas::text_size(&s, Font::Small).0);
        c.polyline(&[(l - 6.0, yp), (l, yp)], 1.0, BLACK, &[]);
        c.text(&s, l - 9.0, yp, Font::Small, BLACK, HAlign::Right, VAlign::Middle);
    }
    c.text(map.x.0, 0.5 * (l + r), bot + 34.0, Font::Normal, BLACK, HAlign::Center, VAlign::Top);
    c.text_up(map.y.0, (l - 9.0 - widest as f64 - 18.0).max(14.0), 0.5 * (top + bot), Font::Normal, BLACK);
    // The colour bar and its ticks.
    let (bl, br) = (r + 40.0, r + 64.0);
    let steps = 200;
    for s in 0..steps {
        let (y0, y1) = (bot - (s + 1) as f64 * (bot - top) / steps as f64, bot - s as f64 * (bot - top) / steps as f64);
        c.fill_rect(bl, y0, br, y1, viridis((s as f64 + 0.5) / steps as f64));
    }
    c.rect(snap(bl), snap(top), snap(br), snap(bot), BLACK);
    for v in ticks(vlo, vhi, vstep) {
        let yp = snap(bot - (v - vlo) / (vhi - vlo) * (bot - top));
        c.polyline(&[(br, yp), (br + 5.0, yp)], 1.0, BLACK, &[]);
        c.text(&tick_label(v, vstep, vdec), br + 8.0, yp, Font::Small, BLACK, HAlign::Left, VAlign::Middle);
    }
    c.text_up(map.value_label, br + 78.0, 0.5 * (top + bot), Font::Normal, BLACK);
    let key = "hatched: a limit exceeded   grey: no lift (unreachable, or no duration)   red line: where the limits are reached";
    c.text(key, 0.5 * (l + r), bot + 64.0, Font::Small, SUBTLE, HAlign::Center, VAlign::Top);
    c.to_png()
}
