//! Fig. 15, the reducers' lives and checks: `fig15_reducer_life.png`. On the
//! left each joint's rated life on a log axis against the target life (a red
//! line); on the right each joint's checks as bars of their use against 100 %
//! (the limit).

use m16ib_core::dynamics::reducer::ReducerQuantity;
use m16ib_core::jobs::summary::Reducers;
use m16ib_core::{Error, Result, Robot, NJ};

use crate::canvas::{Canvas, Font, HAlign, Rgb, VAlign, BLACK, WHITE};
use crate::plots::{heading, legend, snap, tick_label, ticks, value_axis, Figure, COLORS, GRID, HEIGHT, SUBTLE, WIDTH};

/// Decades shown on the life axis at most; a longer life is drawn to the top and labelled.
const DECADES: f64 = 8.0;
const LIMIT: Rgb = [200, 30, 30];

/// The figure of `reducers` for `robot` (see the module doc).
pub fn reducer_life_figure(robot: &Robot, reducers: &Reducers) -> Result<Figure> {
    let target = reducers.life_target_h;
    if !(target.is_finite() && target > 0.0) {
        return Err(Error::invalid("life target", target, "must be a number of hours > 0"));
    }
    let mut c = Canvas::new(WIDTH, HEIGHT, WHITE);
    let subtitle = format!(
        "{}, {} kg payload, dwell {} s; red: the target ({target} h) and the limits (100 %)",
        m16ib_core::model::presets::title(robot),
        robot.members()[NJ].mass,
        reducers.dwell
    );
    heading(&mut c, "Reducer life and load", &subtitle, 0.0, WIDTH as f64);
    let (top, bot) = (90.0, HEIGHT as f64 - 70.0);
    let slot = |l: f64, r: f64, i: usize| l + (i as f64 + 0.5) * (r - l) / NJ as f64;
    let labels = |c: &mut Canvas, l: f64, r: f64| {
        for i in 0..NJ {
            let kind = reducers.joints[i].kind.map_or("-", |k| k.name());
            c.text(&format!("{}", i + 1), slot(l, r, i), bot + 6.0, Font::Normal, BLACK, HAlign::Center, VAlign::Top);
            c.text(kind, slot(l, r, i), bot + 26.0, Font::Small, SUBTLE, HAlign::Center, VAlign::Top);
        }
    };

    // Left: life (h), log axis.
    let (l, r) = (90.0, 470.0);
    let lives: Vec<Option<f64>> =
        reducers.joints.iter().map(|j| j.life_h.filter(|v| v.is_finite() && *v > 0.0)).collect();
    let logs: Vec<f64> = lives.iter().flatten().map(|v| v.log10()).collect();
    let lo = logs.iter().copied().fold(target.log10(), f64::min).floor() - 1.0;
    let hi = logs.iter().copied().fold(target.log10(), f64::max).ceil().min(lo + DECADES).max(lo + 2.0);
    let py = |v: f64| bot - (v.clamp(lo, hi) - lo) / (hi - lo) * (bot - top);
    for d in ticks(lo, hi, 1.0) {
        let y = snap(py(d));
        c.polyline(&[(l, y), (r, y)], 1.0, GRID, &[]);
        c.text(&format!("1e{d}"), l - 8.0, y, Font::Small, BLACK, HAlign::Right, VAlign::Middle);
    }
    for (i, life) in lives.iter().enumerate() {
        let x = slot(l, r, i);
        match life {
            Some(v) => {
                c.fill_rect(x - 18.0, py(v.log10()), x + 18.0, bot, COLORS[i]);
                if v.log10() > hi {
                    c.text(&format!("{v:.1e} h"), x, top - 4.0, Font::Small, BLACK, HAlign::Center, VAlign::Bottom);
                }
            }
            None => {
                let why = if reducers.joints[i].kind.is_some() { "none" } else { "no data" };
                c.text(why, x, bot - 6.0, Font::Small, SUBTLE, HAlign::Center, VAlign::Bottom);
            }
        }
    }
    c.polyline(&[(l, py(target.log10())), (r, py(target.log10()))], 2.0, LIMIT, &[]);
    c.rect(snap(l), snap(top), snap(r), snap(bot), BLACK);
    labels(&mut c, l, r);
    c.text_up("rated life (h)", l - 70.0, 0.5 * (top + bot), Font::Small, SUBTLE);

    // Right: the checks' use (%), five bars a joint.
    let (l, r) = (560.0, WIDTH as f64 - 20.0);
    let uses: Vec<Vec<(usize, f64)>> = reducers
        .joints
        .iter()
        .map(|j| {
            j.checks
                .iter()
                .enumerate()
                .filter_map(|(k, ch)| ch.map(|ch| (k, 100.0 * ch.utilisation())).filter(|(_, u)| u.is_finite()))
                .collect()
        })
        .collect();
    let most = uses.iter().flatten().map(|u| u.1).fold(100.0, f64::max);
    let (_, yhi, ystep, ydec) = value_axis(0.0, most * 1.08, 5.0);
    let py = |u: f64| bot - u.clamp(0.0, yhi) / yhi * (bot - top);
    for u in ticks(0.0, yhi, ystep) {
        let y = snap(py(u));
        c.polyline(&[(l, y), (r, y)], 1.0, GRID, &[]);
        c.text(&tick_label(u, ystep, ydec), l - 8.0, y, Font::Small, BLACK, HAlign::Right, VAlign::Middle);
    }
    let width = (r - l) / NJ as f64 / 6.0;
    for (i, joint) in uses.iter().enumerate() {
        let x0 = slot(l, r, i) - 2.5 * width;
        for &(k, u) in joint {
            let x = x0 + k as f64 * width;
            c.fill_rect(x, py(u), x + width - 2.0, bot, COLORS[k]);
        }
    }
    c.polyline(&[(l, py(100.0)), (r, py(100.0))], 2.0, LIMIT, &[]);
    c.rect(snap(l), snap(top), snap(r), snap(bot), BLACK);
    labels(&mut c, l, r);
    c.text_up("use of the limit (%)", l - 50.0, 0.5 * (top + bot), Font::Small, SUBTLE);
    let entries: Vec<(&str, Rgb, &[f64], bool)> =
        ReducerQuantity::ALL.iter().enumerate().map(|(k, q)| (q.words(), COLORS[k], &[][..], true)).collect();
    if uses.iter().any(|u| !u.is_empty()) {
        legend(&mut c, l + 8.0, top + 8.0, &entries);
    } else {
        c.text(
            "no reducer limits given",
            0.5 * (l + r),
            0.5 * (top + bot),
            Font::Normal,
            SUBTLE,
            HAlign::Center,
            VAlign::Middle,
        );
    }
    Ok(Figure { file_name: "fig15_reducer_life.png", title: "Reducer life", png: c.to_png()? })
}
