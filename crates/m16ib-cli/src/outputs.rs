//! Writing a command's results: the files it names itself (`.trj`, `.csv`),
//! then, unless skipped, the Foxglove log (streamed into its temporary file)
//! and layout and the figures. All of them are one staged set
//! ([`m16ib_core::output`]): a failure at any point leaves the earlier outputs
//! as they were, and removes what this run created (temporaries, folders).

use std::path::{Path, PathBuf};

use m16ib_core::drives::Drives;
use m16ib_core::output::Staged;
use m16ib_core::{Error, Result, Robot, Trajectory};
use m16ib_viz::layout::{layout_json, layout_json_with_plan};
use m16ib_viz::{Figure, McapOptions};

use crate::args::VisualArgs;
use crate::outdir::OutDir;

/// Prints each file written, then the run's time and the share `doing` (computing, simulating) took.
pub fn say_written(written: &[PathBuf], started: std::time::Instant, computed: std::time::Duration, doing: &str) {
    for p in written {
        say!("wrote {}", p.display());
    }
    say!("took {:.2} ms ({:.2} ms {doing})", started.elapsed().as_secs_f64() * 1e3, computed.as_secs_f64() * 1e3);
}

/// The stem of the input file `path` (given as `--name`) that names a run's outputs.
pub fn stem_of(path: &Path, name: &'static str) -> Result<String> {
    path.file_stem()
        .filter(|s| !s.is_empty())
        .map(|s| s.to_string_lossy().into_owned())
        .ok_or_else(|| Error::invalid(name, path.display(), "has no file name to name the output after"))
}

/// What the visual outputs show: `traj` of `robot`, beside the `plan` it
/// followed (a simulation), with figures of its own besides the usual ones,
/// and with `drives` its motors (the MCAP's `/motors`, Fig. 13).
pub struct Run<'a> {
    pub robot: &'a Robot,
    pub traj: &'a Trajectory,
    pub plan: Option<&'a Trajectory>,
    pub extra_figures: Vec<Figure>,
    pub drives: Option<&'a Drives>,
}

/// Writes `files` (name, bytes) and the visual outputs of `run` named after
/// `stem` into `dir`; the figures are named `plots/<file>` for a plain run and
/// `plots/<stem>_<file>` beside a plan.
pub fn write_run(
    dir: &Path,
    stem: &str,
    files: Vec<(String, Vec<u8>)>,
    run: &Run,
    visuals: &VisualArgs,
) -> Result<Vec<PathBuf>> {
    let (robot, traj) = (run.robot, run.traj);
    let mut files = files;
    if !visuals.no_mcap {
        let layout = if run.plan.is_some() { layout_json_with_plan(robot) } else { layout_json(robot) };
        files.push((format!("{stem}.layout.json"), layout.into_bytes()));
    }
    let mut figures = if visuals.no_plots { Vec::new() } else { m16ib_viz::figures(robot, traj)? };
    if !visuals.no_plots {
        figures.extend(run.extra_figures.iter().cloned());
        if let Some(d) = run.drives {
            figures.push(m16ib_viz::motor_operating_points_figure(robot, traj, d)?);
        }
    }
    let prefix = if run.plan.is_some() { format!("{stem}_") } else { String::new() };

    let out = OutDir::create(dir)?;
    let plots = if figures.is_empty() {
        None
    } else {
        Some(OutDir::create(&out.path.join("plots")).inspect_err(|_| out.remove_created())?)
    };
    let written = (|| {
        let mut staged = Staged::new();
        for (name, bytes) in &files {
            staged.add(out.path.join(name), bytes)?;
        }
        if !visuals.no_mcap {
            let opts = McapOptions { drives: run.drives.copied(), ..McapOptions::default() };
            let log = |w: &mut _| m16ib_viz::write_log(w, robot, traj, run.plan, &opts).map(drop);
            staged.add_with(out.path.join(format!("{stem}.mcap")), log)?;
        }
        if let Some(plots) = &plots {
            for f in &figures {
                staged.add(plots.path.join(format!("{prefix}{}", f.file_name)), &f.png)?;
            }
        }
        staged.commit()
    })();
    written.inspect_err(|_| {
        plots.iter().for_each(OutDir::remove_created);
        out.remove_created()
    })
}

/// Writes `files` (name, bytes) into `dir` and `plots` into `dir/plots/` as one staged set
/// (all or nothing; the folders this run created are removed again on failure).
pub fn write_files(dir: &Path, files: &[(String, Vec<u8>)], plots: &[(String, Vec<u8>)]) -> Result<Vec<PathBuf>> {
    let out = OutDir::create(dir)?;
    let plot_dir = if plots.is_empty() {
        None
    } else {
        Some(OutDir::create(&out.path.join("plots")).inspect_err(|_| out.remove_created())?)
    };
    let written = (|| {
        let mut staged = Staged::new();
        for (name, bytes) in files {
            staged.add(out.path.join(name), bytes)?;
        }
        if let Some(p) = &plot_dir {
            for (name, bytes) in plots {
                staged.add(p.path.join(name), bytes)?;
            }
        }
        staged.commit()
    })();
    written.inspect_err(|_| {
        plot_dir.iter().for_each(OutDir::remove_created);
        out.remove_created()
    })
}
