//! `m16ib lift`: the report's job end to end.

use std::process::ExitCode;
use std::time::Instant;

use m16ib_core::lift::{lift, LiftSpec, REPORT_Q0};
use m16ib_core::output::Staged;
use m16ib_core::path::LinePath;
use m16ib_core::rates::RateMethod;
use m16ib_core::summary::Summary;
use m16ib_core::{csv, trj, Error, Result};
use nalgebra::{Vector3, Vector6};

use clap::ValueEnum;

use crate::args::{LiftArgs, Rates};
use crate::outdir::OutDir;
use crate::robot_arg::load_robot;

/// The FANUC M-16iB/20's rated payload (kg).
const RATED_PAYLOAD: f64 = 20.0;

pub fn run(a: &LiftArgs) -> Result<ExitCode> {
    let started = Instant::now();
    let robot = load_robot(a.robot.as_deref(), a.mass)?;
    if let (Err(e), Some(path)) = (robot.check_dynamics(), &a.robot) {
        return Err(Error::invalid("robot", path.display(), e.to_string()));
    }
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
        q0: Vector6::from(a.q0.unwrap_or(REPORT_Q0)),
        ..LiftSpec::default()
    };
    spec.path.validate()?;
    let traj = lift(&robot, &spec)?;
    let computed = started.elapsed();

    let trj_text = trj::to_trj_string(&traj);
    let csv_text = csv::to_csv_string(&traj);
    let out = OutDir::create(&a.out)?;
    let written = (|| {
        let mut staged = Staged::new();
        staged.add(out.path.join("lift.trj"), trj_text.as_bytes())?;
        staged.add(out.path.join("lift.csv"), csv_text.as_bytes())?;
        staged.commit()
    })();
    let written = written.inspect_err(|_| out.remove_created())?;

    let summary = Summary::new(&robot, &traj);
    let d = spec.path.direction;
    println!(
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
    if let Some(path) = &a.robot {
        println!("robot '{}' from {}", robot.names().robot, path.display());
    }
    print!("{summary}");
    for (i, j) in summary.joints.iter().enumerate() {
        if j.speed.value > j.speed_limit {
            println!("warning: joint {} exceeds its speed limit at t = {} s", i + 1, j.speed.t);
        }
    }
    if a.robot.is_none() && a.mass > RATED_PAYLOAD {
        println!("warning: {} kg is above the M-16iB/20's rated payload of {RATED_PAYLOAD} kg", a.mass);
    }
    let iters = traj.ik_iterations.iter().max().copied().unwrap_or(0);
    println!("IK: at most {iters} iterations per point");
    for p in &written {
        println!("wrote {}", p.display());
    }
    println!("took {:.2} ms ({:.2} ms computing)", started.elapsed().as_secs_f64() * 1e3, computed.as_secs_f64() * 1e3);
    Ok(ExitCode::SUCCESS)
}
