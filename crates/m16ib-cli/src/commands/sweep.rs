//! `m16ib sweep`: `lift` at every point of a payload × height × time grid
//! ([`m16ib_core::jobs::sweep`]), on every core; `DIR/sweep.csv` and the heat maps
//! `DIR/plots/sweep_*.png`, written all or nothing. A progress bar on standard
//! error when it is a terminal; Ctrl-C stops the sweep after the points under
//! way and writes nothing (exit 130).

use clap::Args;
use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use indicatif::{ProgressBar, ProgressStyle};
use m16ib_core::jobs::lift::LiftSpec;
use m16ib_core::jobs::sweep::{self, Axis, Point, SweepSpec, Times};
use m16ib_core::math::error::Number;
use m16ib_core::timing::path::LinePath;
use m16ib_core::{model::presets, Error, Result};
use m16ib_viz::{heat_map_png, HeatMap};
use nalgebra::{Vector3, Vector6};

use crate::args::{inertia6, vec3, ChainArgs, DrivesArgs, LimitsArgs, PathArgs, RobotArgs};
use crate::commands::lift::DEFAULT_TIME;
use crate::outputs;
use crate::robot_arg::{load_robot, payload, robot_from};
use crate::verdict;

/// `m16ib sweep`.
#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
pub struct SweepArgs {
    /// Payload masses (kg): a list `a,b,c` or a range `start:stop:step` (stop included when it
    /// falls on the grid).
    #[arg(long, value_name = "SPEC", allow_hyphen_values = true)]
    pub mass: String,
    /// Heights (m): a list or a range, as --mass.
    #[arg(long, value_name = "SPEC", allow_hyphen_values = true)]
    pub height: String,
    /// Durations (s): a list or a range, as --mass; or `min`: the shortest duration at each
    /// payload and height (as `lift --time min`).
    #[arg(long, value_name = "SPEC|min", allow_hyphen_values = true)]
    pub time: String,
    #[command(flatten)]
    pub path: PathArgs,
    #[command(flatten)]
    pub chain: ChainArgs,
    /// The payload's centre of mass in F_7 (m), as for `lift`.
    #[arg(long, value_name = "X,Y,Z", value_parser = vec3, allow_hyphen_values = true)]
    pub payload_com: Option<[f64; 3]>,
    /// The payload's inertia about its centre of mass (kg·m²), as for `lift`.
    #[arg(long, value_name = "IXX,IYY,IZZ[,IXY,IXZ,IYZ]", value_parser = inertia6, allow_hyphen_values = true)]
    pub payload_inertia: Option<[f64; 6]>,
    /// JSON limits file, as for `lift --limits`.
    #[arg(long, value_name = "FILE")]
    pub limits: Option<PathBuf>,
    #[command(flatten)]
    pub drives: DrivesArgs,
    /// Threads [default: every core].
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..))]
    pub jobs: Option<u32>,
    /// Output folder (created if needed); receives sweep.csv and plots/sweep_*.png.
    #[arg(long, value_name = "DIR", default_value = "out")]
    pub out: PathBuf,
    /// Do not write the heat maps.
    #[arg(long)]
    pub no_plots: bool,
}

/// Set by the SIGINT handler.
static INTERRUPTED: AtomicBool = AtomicBool::new(false);

extern "C" fn on_interrupt(_: libc::c_int) {
    INTERRUPTED.store(true, Ordering::Relaxed);
    // A second Ctrl-C ends the process at once.
    // SAFETY: signal(2) is async-signal-safe; SIG_DFL installs no handler.
    unsafe {
        libc::signal(libc::SIGINT, libc::SIG_DFL);
    }
}

/// Ctrl-C asks the sweep to stop instead of killing the process.
fn catch_interrupt() {
    #[cfg(unix)]
    // SAFETY: the handler only stores to an atomic and calls signal(2), both async-signal-safe.
    unsafe {
        libc::signal(libc::SIGINT, on_interrupt as extern "C" fn(libc::c_int) as libc::sighandler_t);
    }
}

pub fn run(a: &SweepArgs) -> Result<ExitCode> {
    let started = Instant::now();
    // The table gives each point's shortest reducer life in hours; the years and the target
    // are the single runs' judgements.
    if let Some(s) = a.drives.service {
        let value = format!("{},{}", s.hours_per_day, s.days_per_year);
        return Err(Error::invalid(
            "service",
            value,
            "is not used by sweep (min_reducer_life_h is in hours); it is for lift, dynamics and retime",
        ));
    }
    if a.drives.life_target != m16ib_core::jobs::summary::DEFAULT_LIFE_TARGET_H {
        return Err(Error::invalid(
            "life-target",
            a.drives.life_target,
            "is not used by sweep (min_reducer_life_h is in hours); it is for lift, dynamics and retime",
        ));
    }
    let (mass, height, time) =
        (Axis::parse("mass", &a.mass)?, Axis::parse("height", &a.height)?, Times::parse(&a.time)?);
    // One robot per mass, each as `lift --mass` loads it.
    let args = |m: f64| RobotArgs {
        chain: a.chain.clone(),
        mass: m,
        payload_com: a.payload_com,
        payload_inertia: a.payload_inertia,
        payload_file: None,
    };
    let first = mass.0.first().copied().ok_or_else(|| Error::invalid("mass", &a.mass, "needs at least one value"))?;
    let (robot, preset) = load_robot(&args(first), false)?;
    let mut robots = vec![robot];
    for &m in &mass.0[1..] {
        let c = &a.chain;
        robots
            .push(robot_from(c.urdf.as_deref(), c.base_link.as_deref(), c.tip_link.as_deref(), payload(&args(m))?)?.0);
    }
    let limits = verdict::load(&LimitsArgs { limits: a.limits.clone(), strict: false }, &robots[0])?;
    let drives = verdict::load_drives(&a.drives)?;
    let task = preset.unwrap_or_else(presets::default_preset);
    let mut lift = LiftSpec { q0: Vector6::from(a.path.q0.unwrap_or(task.lift_q0)), ..LiftSpec::default() };
    lift.path = LinePath {
        start: a.path.start.map_or(task.lift_start, Vector3::from),
        orientation: task.lift_orientation,
        direction: LinePath::unit_direction(a.path.direction)?,
        height: 0.0,
        duration: DEFAULT_TIME,
        dt: a.path.dt,
    };
    let spec = SweepSpec {
        mass,
        height,
        time,
        lift,
        limits,
        drives,
        dwell: a.drives.dwell,
        threads: a.jobs.map_or(0, |j| j as usize),
    };
    spec.validate()?;
    let n = spec.points();
    let threads =
        if spec.threads == 0 { std::thread::available_parallelism().map_or(1, |p| p.get()) } else { spec.threads };
    say!(
        "m16ib sweep: {} on {} thread{}",
        sweep::describe(&spec),
        threads.min(n),
        if threads.min(n) == 1 { "" } else { "s" }
    );

    let bar = if std::io::stderr().is_terminal() { ProgressBar::new(n as u64) } else { ProgressBar::hidden() };
    if let Ok(style) = ProgressStyle::with_template("{bar:40} {pos}/{len} points  {per_sec}  ETA {eta}") {
        bar.set_style(style);
    }
    catch_interrupt();
    let computing = Instant::now();
    let rows = sweep::sweep(&robots, &spec, 0..n, &mut |done| {
        bar.set_position(done as u64);
        INTERRUPTED.load(Ordering::Relaxed)
    });
    bar.finish_and_clear();
    let rows = rows?;
    let computed = computing.elapsed();

    let csv = sweep::to_csv_string(&rows, sweep::Columns::of(&spec));
    let plots = if a.no_plots { Vec::new() } else { heat_maps(&spec, &rows, robots[0].names().robot.as_str())? };
    if INTERRUPTED.load(Ordering::Relaxed) {
        return Err(Error::SweepInterrupted { done: n, total: n });
    }
    let written = outputs::write_files(&a.out, &[("sweep.csv".to_string(), csv.into_bytes())], &plots)?;

    let feasible = rows.iter().filter(|r| r.feasible).count();
    let failed = rows.iter().filter(|r| r.figures.is_none()).count();
    say!("feasible: {feasible} of {n} points; {failed} without a lift (unreachable or no feasible duration; see `reason`)");
    say!("{:.1} points/s", n as f64 / computed.as_secs_f64().max(1e-12));
    outputs::say_paths(&written, started, computed, "sweeping");
    Ok(ExitCode::SUCCESS)
}

/// The largest peak |τ_i| of a row (N·m; NaN without a lift).
fn most_loaded(r: &Point) -> f64 {
    r.figures.as_ref().map_or(f64::NAN, |f| f.peak_tau.iter().copied().fold(f64::NEG_INFINITY, f64::max))
}

/// The heat maps: per height, feasibility and the most loaded joint's peak torque over mass ×
/// time (`sweep_height_<H>m.png`); with `--time min`, the shortest time over mass × height.
fn heat_maps(spec: &SweepSpec, rows: &[Point], robot: &str) -> Result<Vec<(String, Vec<u8>)>> {
    let masses = &spec.mass.0;
    let reducers = sweep::Columns::of(spec).reducers;
    let mut out = Vec::new();
    match &spec.time {
        Times::Fixed(times) => {
            let (nm, nt) = (masses.len(), times.0.len());
            for (ih, &h) in spec.height.0.iter().enumerate() {
                // The point of (mass m, height ih, time t) is number (m · heights + ih) · times + t.
                let at = |m: usize, t: usize| &rows[(m * spec.height.0.len() + ih) * nt + t];
                let cells: Vec<&Point> =
                    (0..nt).flat_map(|t| (0..nm).map(move |m| (m, t))).map(|(m, t)| at(m, t)).collect();
                let values: Vec<f64> = cells.iter().map(|r| most_loaded(r)).collect();
                let feasible: Vec<bool> = cells.iter().map(|r| r.feasible).collect();
                let title = format!("Lift of {} m: peak torque of the most loaded joint", Number(h));
                let subtitle =
                    format!("{robot}; {} of {} points feasible", feasible.iter().filter(|f| **f).count(), cells.len());
                let png = heat_map_png(&HeatMap {
                    title: &title,
                    subtitle: &subtitle,
                    x: ("payload (kg)", masses),
                    y: ("duration (s)", &times.0),
                    value_label: "max_i peak |tau_i| (N·m)",
                    values: &values,
                    feasible: &feasible,
                })?;
                out.push((format!("sweep_height_{}m.png", Number(h)), png));
                if reducers {
                    let lives: Vec<f64> = cells.iter().map(|r| shortest_life(r)).collect();
                    let png = reducer_map(
                        &format!("Lift of {} m", Number(h)),
                        robot,
                        masses,
                        ("duration (s)", &times.0),
                        &lives,
                        &feasible,
                    )?;
                    out.push((format!("sweep_reducer_life_height_{}m.png", Number(h)), png));
                }
            }
        }
        Times::Min => {
            let (nm, nh) = (masses.len(), spec.height.0.len());
            let cells: Vec<&Point> = (0..nh).flat_map(|h| (0..nm).map(move |m| &rows[m * nh + h])).collect();
            let values: Vec<f64> = cells.iter().map(|r| r.min_time).collect();
            let feasible: Vec<bool> = cells.iter().map(|r| r.feasible).collect();
            let subtitle =
                format!("{robot}; {} of {} points have one", feasible.iter().filter(|f| **f).count(), cells.len());
            let png = heat_map_png(&HeatMap {
                title: "The shortest duration under the limits",
                subtitle: &subtitle,
                x: ("payload (kg)", masses),
                y: ("height (m)", &spec.height.0),
                value_label: "shortest duration (s)",
                values: &values,
                feasible: &feasible,
            })?;
            out.push(("sweep_min_time.png".to_string(), png));
            if reducers {
                let lives: Vec<f64> = cells.iter().map(|r| shortest_life(r)).collect();
                let png = reducer_map(
                    "The shortest lifts",
                    robot,
                    masses,
                    ("height (m)", &spec.height.0),
                    &lives,
                    &feasible,
                )?;
                out.push(("sweep_min_time_reducer_life.png".to_string(), png));
            }
        }
    }
    Ok(out)
}

/// log10 of a row's shortest reducer life (h; NaN without one).
fn shortest_life(r: &Point) -> f64 {
    r.figures.as_ref().and_then(|f| f.min_reducer_life).map_or(f64::NAN, |(l, _)| l.log10())
}

/// The heat map of the shortest reducer life (log10 h) over payload `masses` × `y`.
fn reducer_map(
    what: &str,
    robot: &str,
    masses: &[f64],
    y: (&str, &[f64]),
    lives: &[f64],
    feasible: &[bool],
) -> Result<Vec<u8>> {
    let with = lives.iter().filter(|l| l.is_finite()).count();
    heat_map_png(&HeatMap {
        title: &format!("{what}: the shortest reducer life"),
        subtitle: &format!("{robot}; {with} of {} points with a finite life", lives.len()),
        x: ("payload (kg)", masses),
        y,
        value_label: "log10 of the shortest reducer life (h)",
        values: lives,
        feasible,
    })
}
