//! `m16ib lift`: the report's job end to end.

use std::process::ExitCode;
use std::time::Instant;

use m16ib_core::lift::{lift, LiftSpec};
use m16ib_core::output::Staged;
use m16ib_core::path::LinePath;
use m16ib_core::rates::RateMethod;
use m16ib_core::summary::Summary;
use m16ib_core::{csv, trj, Error, Payload, Result, Robot};
use m16ib_viz::layout::layout_json;
use m16ib_viz::McapOptions;
use nalgebra::Vector3;

use clap::ValueEnum;

use crate::args::{LiftArgs, Rates};
use crate::outdir::OutDir;
use crate::verdict;

/// The FANUC M-16iB/20's rated payload (kg).
const RATED_PAYLOAD: f64 = 20.0;

pub fn run(a: &LiftArgs) -> Result<ExitCode> {
    let started = Instant::now();
    let robot = Robot::m16ib_with_payload(Payload::point(a.mass)?);
    let limits = verdict::load(&a.limits, &robot)?;
    let direction = Vector3::from(a.direction);
    let norm = direction.norm();
    if norm == 0.0 {
        return Err(Error::invalid("direction", format!("{:?}", a.direction), "must not be the zero vector"));
    }
    let spec = LiftSpec {
        path: LinePath {
            start: Vector3::from(a.start),
            direction: direction / norm,
            height: a.height,
            duration: a.time,
            dt: a.dt,
            ..LinePath::default()
        },
        rates: match a.rates {
            Rates::Exact => RateMethod::Exact,
            Rates::FiniteDifference => RateMethod::FiniteDifference,
            Rates::FiniteDifferenceFiltered => RateMethod::FiniteDifferenceFiltered,
        },
        ..LiftSpec::default()
    };
    spec.path.validate()?;
    let traj = lift(&robot, &spec)?;
    let computed = started.elapsed();

    let trj_text = trj::to_trj_string(&traj);
    let csv_text = csv::to_csv_string(&traj);
    // Encoded before any folder is made, so an encoding failure leaves nothing behind.
    let mcap = if a.no_mcap { None } else { Some(m16ib_viz::mcap_bytes(&robot, &traj, &McapOptions::default())?) };
    let figures = if a.no_plots { Vec::new() } else { m16ib_viz::figures(&robot, &traj)? };
    let out = OutDir::create(&a.out)?;
    let plots = if figures.is_empty() {
        None
    } else {
        Some(OutDir::create(&out.path.join("plots")).inspect_err(|_| out.remove_created())?)
    };
    let written = (|| {
        let mut staged = Staged::new();
        staged.add(out.path.join("lift.trj"), trj_text.as_bytes())?;
        staged.add(out.path.join("lift.csv"), csv_text.as_bytes())?;
        if let Some(bytes) = &mcap {
            staged.add(out.path.join("lift.mcap"), bytes)?;
            staged.add(out.path.join("lift.layout.json"), layout_json().as_bytes())?;
        }
        if let Some(dir) = &plots {
            for f in &figures {
                staged.add(dir.path.join(f.file_name), &f.png)?;
            }
        }
        staged.commit()
    })();
    let written = written.inspect_err(|_| {
        plots.iter().for_each(OutDir::remove_created);
        out.remove_created()
    })?;

    let summary = Summary::with_limits(&limits, &traj);
    let d = spec.path.direction;
    say!(
        "m16ib lift: {} kg, {} m along ({:.3}, {:.3}, {:.3}) from ({}, {}, {}) m in {} s, dt {} s, {} rates",
        a.mass,
        a.height,
        d.x,
        d.y,
        d.z,
        a.start[0],
        a.start[1],
        a.start[2],
        a.time,
        a.dt,
        a.rates.to_possible_value().map(|v| v.get_name().to_string()).unwrap_or_default()
    );
    say_raw!("{summary}");
    let code = verdict::report(&a.limits, &limits, &traj);
    if a.mass > RATED_PAYLOAD {
        say!("warning: {} kg is above the M-16iB/20's rated payload of {RATED_PAYLOAD} kg", a.mass);
    }
    let iters = traj.ik_iterations.iter().max().copied().unwrap_or(0);
    say!("IK: at most {iters} iterations per point");
    for p in &written {
        say!("wrote {}", p.display());
    }
    say!("took {:.2} ms ({:.2} ms computing)", started.elapsed().as_secs_f64() * 1e3, computed.as_secs_f64() * 1e3);
    Ok(code)
}
