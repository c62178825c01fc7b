//! The PNG figures decoded back: they exist, are not blank, carry text, and
//! put each curve where its values say (signs and the time axis).

use m16ib_core::jobs::lift::{lift, LiftSpec};
use m16ib_core::{Robot, Trajectory};
use m16ib_viz::plots::{figures, write_plots, Figure, COLORS, HEIGHT, PLOT_AREA, WIDTH};

struct Image {
    w: usize,
    h: usize,
    rgb: Vec<u8>,
}

impl Image {
    fn px(&self, x: usize, y: usize) -> [u8; 3] {
        let i = 3 * (y * self.w + x);
        [self.rgb[i], self.rgb[i + 1], self.rgb[i + 2]]
    }

    /// Pixels of colour `c` (to within 30 per channel: a line's antialiased
    /// core) inside the data area.
    fn in_area(&self, c: [u8; 3]) -> Vec<(usize, usize)> {
        let [l, t, r, b] = PLOT_AREA.map(|v| v as usize);
        let mut out = Vec::new();
        for y in t + 2..b - 1 {
            for x in l + 2..r - 1 {
                if self.px(x, y).iter().zip(c).all(|(&a, b)| a.abs_diff(b) <= 30) {
                    out.push((x, y));
                }
            }
        }
        out
    }
}

fn decode(f: &Figure) -> Image {
    let dec = png::Decoder::new(std::io::Cursor::new(&f.png));
    let mut reader = dec.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!(info.color_type, png::ColorType::Rgb, "{}", f.file_name);
    assert_eq!(info.bit_depth, png::BitDepth::Eight);
    buf.truncate(info.buffer_size());
    Image { w: info.width as usize, h: info.height as usize, rgb: buf }
}

fn report() -> (Robot, Trajectory, Vec<Figure>) {
    let robot = Robot::m16ib(2.0);
    let traj = lift(&robot, &LiftSpec::default()).unwrap();
    let figs = figures(&robot, &traj).unwrap();
    (robot, traj, figs)
}

fn mean_y(px: &[(usize, usize)]) -> f64 {
    px.iter().map(|p| p.1 as f64).sum::<f64>() / px.len() as f64
}

#[test]
fn every_figure_exists_and_is_not_blank() {
    let (_, _, figs) = report();
    let names: Vec<&str> = figs.iter().map(|f| f.file_name).collect();
    assert_eq!(
        names,
        [
            "fig05_joint_angles.png",
            "fig06_joint_velocities.png",
            "fig07_joint_accelerations.png",
            "fig08_end_effector_position.png",
            "fig09_end_effector_velocity.png",
            "fig10_end_effector_acceleration.png",
            "fig11_path_3d.png",
            "fig12_joint_torques.png",
        ]
    );
    for f in &figs {
        let img = decode(f);
        assert_eq!((img.w, img.h), (WIDTH, HEIGHT), "{}", f.file_name);
        let ink = img.rgb.chunks(3).filter(|p| p != &[255, 255, 255]).count();
        assert!(ink > img.w * img.h / 50, "{} is nearly blank ({ink} pixels drawn)", f.file_name);
        // The title is drawn (dark text in the top band), from the font built into the binary.
        let title_ink =
            (0..40).flat_map(|y| (0..img.w).map(move |x| (x, y))).filter(|&(x, y)| img.px(x, y)[0] < 80).count();
        assert!(title_ink > 200, "{} has no title", f.file_name);
        // The curves themselves, not only the legend: series colours inside the data area
        // (curves near zero may hide one another; at least two show in every chart).
        if f.file_name != "fig11_path_3d.png" {
            let shown = COLORS.iter().filter(|&&c| img.in_area(c).len() > 100).count();
            assert!(shown >= 2, "{}: {shown} curves in the data area", f.file_name);
        }
    }
}

#[test]
fn curves_sit_where_their_values_say() {
    let (_, traj, figs) = report();
    let img = |name: &str| decode(figs.iter().find(|f| f.file_name == name).unwrap());

    // Fig. 12: τ_2 (≈ −245 … −93 N·m) lies below τ_3 (≈ +30 … −17 N·m) everywhere.
    let torques = img("fig12_joint_torques.png");
    let (j2, j3) = (torques.in_area(COLORS[1]), torques.in_area(COLORS[2]));
    assert!(traj.tau.iter().all(|t| t[1] < t[2]));
    assert!(mean_y(&j2) > mean_y(&j3) + 100.0, "joint 2 is not drawn below joint 3");
    // Time runs over the whole axis: joint 2's curve reaches both ends of the data area.
    let [l, _, r, _] = PLOT_AREA;
    let xs: Vec<f64> = j2.iter().map(|p| p.0 as f64).collect();
    assert!(xs.iter().cloned().fold(f64::INFINITY, f64::min) < l + 6.0);
    assert!(xs.iter().cloned().fold(0.0, f64::max) > r - 6.0);
    // τ_2 starts at ≈ −245 N·m and ends at ≈ −93 N·m: it is drawn lower on the left than on the right.
    let left: Vec<_> = j2.iter().filter(|p| (p.0 as f64) < l + 40.0).copied().collect();
    let right: Vec<_> = j2.iter().filter(|p| (p.0 as f64) > r - 40.0).copied().collect();
    assert!(mean_y(&left) > mean_y(&right) + 100.0);

    // Fig. 8: y = 0.6 m above z (0.38 … 0.58 m) above x = −0.2 m.
    let pos = img("fig08_end_effector_position.png");
    let (x, y, z) = (pos.in_area(COLORS[0]), pos.in_area(COLORS[1]), pos.in_area(COLORS[2]));
    assert!(mean_y(&y) < mean_y(&z) && mean_y(&z) < mean_y(&x));

    // Fig. 9: ż ≥ 0 rises from zero to its peak at t = 5 s and back: its highest pixel is mid-axis.
    let vel = img("fig09_end_effector_velocity.png");
    let zv = vel.in_area(COLORS[2]);
    let top = zv.iter().min_by_key(|p| p.1).unwrap();
    let mid = 0.5 * (l + r);
    assert!((top.0 as f64 - mid).abs() < 20.0, "peak at x = {} px, want ≈ {mid}", top.0);
}

#[test]
fn write_plots_writes_every_figure_and_nothing_else() {
    let robot = Robot::m16ib(0.0);
    let spec = LiftSpec {
        path: m16ib_core::timing::path::LinePath { duration: 2.0, dt: 0.02, ..Default::default() },
        ..Default::default()
    };
    let traj = lift(&robot, &spec).unwrap();
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("viz-write-plots/plots");
    let _ = std::fs::remove_dir_all(&dir);
    let written = write_plots(&dir, &robot, &traj).unwrap();
    assert_eq!(written.len(), 8);
    let mut names: Vec<_> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().file_name()).collect();
    names.sort();
    assert_eq!(names.len(), 8);
    for (p, n) in written.iter().zip(&names) {
        assert_eq!(p.file_name().unwrap(), n.as_os_str());
        assert!(std::fs::read(p).unwrap().starts_with(b"\x89PNG\r\n\x1a\n"));
    }
    assert!(write_plots(&dir, &robot, &Trajectory::default()).is_err());
}

#[test]
fn a_single_sample_still_draws() {
    let robot = Robot::m16ib(2.0);
    let full = lift(&robot, &LiftSpec::default()).unwrap();
    let one = Trajectory {
        dt: full.dt,
        t: vec![0.0],
        q: vec![full.q[0]],
        qd: vec![full.qd[0]],
        qdd: vec![full.qdd[0]],
        tau: vec![full.tau[0]],
        ..Default::default()
    };
    for f in figures(&robot, &one).unwrap() {
        let img = decode(&f);
        assert_eq!((img.w, img.h), (WIDTH, HEIGHT));
    }
    assert_eq!(m16ib_viz::mcap_bytes(&robot, &one, &Default::default()).unwrap()[..8], *b"\x89MCAP0\r\n");
}
