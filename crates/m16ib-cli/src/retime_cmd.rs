//! `m16ib retime`: the fastest motion along a trajectory's path (TOPP-RA).

use std::process::ExitCode;
use std::time::Instant;

use m16ib_core::dynamics::read_trajectory;
use m16ib_core::retime::{retime, RetimeSpec};
use m16ib_core::{csv, trj, Result};

use crate::args::RetimeArgs;
use crate::outputs;
use crate::robot_arg::load_robot;
use crate::verdict;

pub fn run(a: &RetimeArgs) -> Result<ExitCode> {
    let started = Instant::now();
    let (robot, _) = load_robot(&a.robot, a.limits.strict)?;
    let limits = verdict::load(&a.limits, &robot)?;
    let drives = verdict::load_drives(&a.drives)?;
    let stem = format!("{}.retimed", outputs::stem_of(&a.trj, "trj")?);
    let input = read_trajectory(&a.trj)?;
    let spec = RetimeSpec { grid: a.grid, dt: a.dt.unwrap_or(input.dt) };
    let r = retime(&robot, &input, &limits, drives.as_ref(), &spec)?;
    let duration = r.profile.duration() * r.slowdown;
    let (traj, summary, json) = verdict::summarise(&robot, &limits, r.traj, drives.as_ref(), a.drives.dwell, "retime")?;
    let computed = started.elapsed();

    let extra = if a.visuals.no_plots {
        Vec::new()
    } else {
        vec![m16ib_viz::phase_plane_figure(&robot, &r.profile.s, &r.profile.x, &r.x_max, duration)?]
    };
    let files = vec![
        (format!("{stem}.trj"), trj::to_trj_string(&traj).into_bytes()),
        (format!("{stem}.csv"), csv::to_csv_string(&traj).into_bytes()),
        (format!("{stem}.summary.json"), json.into_bytes()),
    ];
    let run = outputs::Run { robot: &robot, traj: &traj, plan: None, extra_figures: extra, drives: drives.as_ref() };
    let written = outputs::write_run(&a.out, &stem, files, &run, &a.visuals)?;

    say!(
        "m16ib retime: {}, {} kg: the fastest motion along its path takes {duration:.6} s (the input: {} s)",
        a.trj.display(),
        a.robot.mass,
        input.t.last().copied().unwrap_or(0.0) - input.t.first().copied().unwrap_or(0.0)
    );
    say!(
        "  TOPP-RA on {} grid intervals ({}); {} samples at dt {} s",
        r.profile.u.len(),
        crate::lift_cmd::slowdown_note(r.slowdown),
        traj.len(),
        traj.dt
    );
    say!("  binding limits:");
    for b in &r.binding {
        say!("    {:<24} s {:.4} … {:.4}   t {:.4} … {:.4} s", b.limit.to_string(), b.s.0, b.s.1, b.t.0, b.t.1);
    }
    say_raw!("{summary}");
    let code = verdict::report(&a.limits, &limits, &summary);
    outputs::say_written(written, &a.visuals, started, computed, "computing")?;
    Ok(code)
}
