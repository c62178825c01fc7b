//! # m16ib-core
//!
//! The FANUC M-16iB of the report "Project 3: Inverse dynamics with the
//! Fanuc Arc Mate M16iB" (Janvier & Bracher): its DH chain, the projected
//! resolved-motion-rate inverse kinematics, exact joint rates along a path,
//! and the Newton–Euler outward and inward recursions.
//!
//! The file layout is the table of contents, one algorithm per file, in
//! layers: each module uses only those above it in this table (checked by
//! the workspace's `tests/checks/architecture.rs`).
//!
//! | layer | module | what |
//! |---|---|---|
//! | data | [`consts`] | `NJ`, `NM`, `G`, `CONTINUOUS_RANGE`, `MAX_POINTS`; the bounds of inputs (mass, lengths, angles, rates, torques) and of a job's memory |
//! | | [`error`] | the one error type |
//! | | [`pose`] | `Pose`, its check, the rotation log and the pose error |
//! | | [`inertia`] | `Inertial`, `Payload`, the parallel-axis shift, lumping bodies |
//! | | [`trig`] | sin and cos together, fast |
//! | chain | [`dh`] | the DH transform T_i of one member |
//! | | [`kinematics`] | the chain F_{i+1} = F_i Rz(θ_i) M_i: DH rows or general placements |
//! | bodies | [`bodies`] | the bodies as the fast recursions use them (with the spatial constants of `spatial`), built once per robot |
//! | | [`opw`] | the closed-form IK's geometry (axes, wrist centre), derived once per robot |
//! | model | [`robot`] | the immutable model: chain, ranges, speeds, members, payload, names, rotor inertias |
//! | | [`dh_table`] | a robot from its DH table, standard or Craig's modified convention |
//! | | [`drives`] | each joint's gearbox and motor: ratio, efficiency, rotor inertia, friction, motor limits |
//! | presets | [`presets`] | built-in robots, each in one file with its sources ([`presets::m16ib`]) |
//! | algorithms | [`fk`] | the frames F_1 … F_7 |
//! | | [`jacobian`] | the geometric Jacobian and J̇θ̇ |
//! | | [`ik`] | the projected resolved-motion-rate reach loop |
//! | | [`ik_closed`], [`configuration`] | every IK solution in closed form (OPW arms); FANUC's configuration names |
//! | | [`path`] | the report's straight-line path and its s(t) profile |
//! | | [`rates`], [`differentiate`] | exact joint rates; second-order θ̇, θ̈ from samples |
//! | | [`rnea`] | the outward (eqs. 2–10) and inward (eqs. 11–17) recursions: the reference |
//! | | [`rnea_fast`] | the same recursion rearranged for speed (behind `Robot::rnea`) |
//! | | [`crba`] | the joint-space inertia matrix M(θ): composite-rigid-body algorithm |
//! | | [`nonlinear_effects`] | h(θ, θ̇) = C θ̇ + g and g(θ): the recursion at θ̈ = 0 |
//! | | [`aba`] | forward dynamics θ̈(θ, θ̇, τ): articulated-body algorithm |
//! | | [`fd_cholesky`] | the same θ̈ as M⁻¹(τ − h) by the LTDL factorisation (what `simulate` uses) |
//! | | [`batch`] | RNEA, M(θ) and forward dynamics over many states, on every core |
//! | | [`motor`] | what each motor delivers behind its gearbox: τ_m, ω_m |
//! | | [`spline`] | the C² joint path through samples (natural cubic spline, chord-length knots) |
//! | | [`topp`] | time-optimal path parameterisation by reachability analysis (TOPP-RA) |
//! | | [`trajectory`] | the sampled result: t, θ, θ̇, θ̈, τ (and every member's state) |
//! | files | [`input`], [`output`] | bounded reads, all-or-nothing writes |
//! | | [`json_table`] | the JSON files of six values per key, read strictly |
//! | | [`trj`], [`csv`] | the report's `.trj` file and the CSV: writers and strict readers |
//! | | [`limits`] | joint, speed, acceleration and torque limits; the verdict |
//! | | [`drives_file`] | the drives file (`--drives`) |
//! | | [`robot_file`] | the robot file (`--robot FILE.json`): an arm by its DH table |
//! | | [`urdf`], [`urdf_export`], [`xml_scan`] | a robot from a URDF (any 6-joint serial arm); the URDF of a robot; the bounded, strict pre-scan of its XML |
//! | jobs | [`summary`] | a trajectory's at-a-glance figures, with drives the motors' sizing |
//! | | [`summary_json`] | `STEM.summary.json`: the summary for scripts |
//! | | [`lift`] | the whole job: path → IK → rates → torques |
//! | | [`dynamics`] | any trajectory: file → rates from samples → torques |
//! | | [`min_time`] | `lift --time min`: the shortest duration of the report's profile under the limits |
//! | | [`retime`] | the fastest motion along a trajectory's path under the limits (TOPP-RA) |
//! | | [`simulate`] | the torques applied: forward dynamics, PD loop, RK4 |
//! | | [`sweep`] | the lift's envelope: every point of a mass × height × time grid, on every core |
//!
//! Conventions: SI units and radians; frames as in the report (F_i carries
//! joint i's axis as z; link i carries F_{i+1}); twists and Jacobian rows are
//! ω then v in the base frame; torques are those the motors apply, positive
//! about each joint's z axis; gravity is 9.81 m/s² along −z of the base.

pub mod aba;
pub mod batch;
pub mod bodies;
pub mod configuration;
pub mod consts;
pub mod crba;
pub mod csv;
pub mod dh;
pub mod dh_table;
pub mod differentiate;
pub mod drives;
pub mod drives_file;
pub mod dynamics;
pub mod error;
pub mod fd_cholesky;
pub mod fk;
pub mod ik;
pub mod ik_closed;
pub mod inertia;
pub mod input;
pub mod jacobian;
pub mod json_table;
pub mod kinematics;
pub mod lift;
pub mod limits;
pub mod min_time;
pub mod motor;
pub mod nonlinear_effects;
pub mod opw;
pub mod output;
pub mod path;
pub mod pose;
pub mod presets;
pub mod rates;
pub mod retime;
pub mod rnea;
pub mod rnea_fast;
pub mod robot;
pub mod robot_file;
pub mod simulate;
mod spatial;
pub mod spline;
pub mod summary;
pub mod summary_json;
pub mod sweep;
pub mod topp;
pub mod trajectory;
pub mod trig;
pub mod trj;
pub mod urdf;
pub mod urdf_export;
pub mod xml_scan;

pub use consts::{NJ, NM};
pub use error::{Error, Result};
pub use inertia::{Inertial, Payload};
pub use kinematics::Kinematics;
pub use pose::Pose;
pub use robot::{JointLimits, Names, Robot};
pub use trajectory::Trajectory;

use nalgebra::{Matrix6, Vector6};

/// The algorithms as methods, under the same names as the free functions.
impl Robot {
    /// Pose of F_7 in the base frame: [`fk::fk`].
    pub fn fk(&self, q: &Vector6<f64>) -> Pose {
        fk::fk(self, q)
    }

    /// Geometric Jacobian of O_7, rows ω then v (base frame): [`jacobian::jacobian`].
    pub fn jacobian(&self, q: &Vector6<f64>) -> Matrix6<f64> {
        jacobian::jacobian(self, q)
    }

    /// Projected resolved-motion-rate IK: [`ik::ik`].
    pub fn ik(&self, target: &Pose, q0: &Vector6<f64>, opts: &ik::IkOptions) -> Result<ik::IkSolution> {
        ik::ik(self, target, q0, opts)
    }

    /// [`Robot::ik`] that asks `interrupt` now and then whether to stop: [`ik::ik_interruptible`].
    pub fn ik_interruptible(
        &self,
        target: &Pose,
        q0: &Vector6<f64>,
        opts: &ik::IkOptions,
        interrupt: &mut dyn FnMut() -> bool,
    ) -> Result<ik::IkSolution> {
        ik::ik_interruptible(self, target, q0, opts, interrupt)
    }

    /// Every closed-form IK solution of `target`, up to 8: [`ik_closed::ik_all`].
    pub fn ik_all(&self, target: &Pose) -> Result<Vec<ik_closed::ClosedSolution>> {
        ik_closed::ik_all(self, target)
    }

    /// The closed-form IK solution inside the limits nearest to `q_ref`: [`ik_closed::ik_nearest`].
    pub fn ik_nearest(&self, target: &Pose, q_ref: &Vector6<f64>) -> Result<ik_closed::ClosedSolution> {
        ik_closed::ik_nearest(self, target, q_ref)
    }

    /// Motor torques τ (N·m) for θ, θ̇, θ̈: the recursion of [`rnea::rnea`] in
    /// its fast form ([`rnea_fast`]), equal to it within 1e-12 relative. No heap allocation.
    ///
    /// ```
    /// use m16ib_core::Robot;
    /// use nalgebra::Vector6;
    /// let robot = Robot::m16ib(2.0);
    /// let z = Vector6::zeros();
    /// let tau = robot.rnea(&z, &z, &z);
    /// assert!(tau[0].abs() < 1e-9); // gravity has no moment about the vertical axis 1
    /// ```
    #[inline]
    pub fn rnea(&self, q: &Vector6<f64>, qd: &Vector6<f64>, qdd: &Vector6<f64>) -> Vector6<f64> {
        let tau = rnea_fast::rnea(&self.bodies, q, qd, qdd);
        self.plus_armature(tau, qdd)
    }

    /// τ + diag(armature) θ̈: the rotor inertias' share ([`Robot::with_armature`]).
    #[inline(always)]
    pub(crate) fn plus_armature(&self, mut tau: Vector6<f64>, qdd: &Vector6<f64>) -> Vector6<f64> {
        let a = &self.bodies.spatial.armature;
        if *a != [0.0; NJ] {
            for i in 0..NJ {
                tau[i] += a[i] * qdd[i];
            }
        }
        tau
    }

    /// True when [`Robot::rnea`] runs the code specialised for the M-16iB's links 1–5.
    pub fn rnea_is_specialised(&self) -> bool {
        rnea_fast::is_specialised(&self.bodies)
    }

    /// τ and every member's state: [`rnea::inverse_dynamics`].
    pub fn inverse_dynamics(&self, q: &Vector6<f64>, qd: &Vector6<f64>, qdd: &Vector6<f64>) -> rnea::Dynamics {
        rnea::inverse_dynamics(self, q, qd, qdd)
    }

    /// Joint-space inertia matrix M(θ) (kg·m²), payload included, exactly symmetric: [`crba::mass_matrix`].
    ///
    /// ```
    /// use m16ib_core::Robot;
    /// use nalgebra::Vector6;
    /// let robot = Robot::m16ib(2.0);
    /// let q = Vector6::new(0.3, -0.5, 0.8, 1.2, -0.7, 2.0);
    /// let m = robot.mass_matrix(&q);
    /// assert_eq!(m, m.transpose());
    /// // Column 2 is the torque of a unit θ̈_2 less the gravity torques.
    /// let e2 = Vector6::new(0.0, 1.0, 0.0, 0.0, 0.0, 0.0);
    /// let col = robot.rnea(&q, &Vector6::zeros(), &e2) - robot.gravity_torques(&q);
    /// assert!((m.column(1) - col).amax() < 1e-9 * col.amax());
    /// ```
    pub fn mass_matrix(&self, q: &Vector6<f64>) -> Matrix6<f64> {
        crba::mass_matrix(self, q)
    }

    /// h(θ, θ̇) = C(θ, θ̇) θ̇ + g(θ) (N·m), the torques at θ̈ = 0: [`nonlinear_effects::nonlinear_effects`].
    pub fn nonlinear_effects(&self, q: &Vector6<f64>, qd: &Vector6<f64>) -> Vector6<f64> {
        nonlinear_effects::nonlinear_effects(self, q, qd)
    }

    /// g(θ) (N·m), the torques that hold the arm still: [`nonlinear_effects::gravity_torques`].
    pub fn gravity_torques(&self, q: &Vector6<f64>) -> Vector6<f64> {
        nonlinear_effects::gravity_torques(self, q)
    }

    /// θ̈ (rad/s²) for the motor torques τ at θ, θ̇, the inverse of [`Robot::rnea`]: [`aba::forward_dynamics`].
    ///
    /// ```
    /// use m16ib_core::Robot;
    /// use nalgebra::Vector6;
    /// let robot = Robot::m16ib(2.0);
    /// let (q, qd) = (Vector6::new(0.1, -0.4, 0.3, 0.2, 0.5, -0.1), Vector6::repeat(0.5));
    /// let qdd = Vector6::new(1.0, -2.0, 0.5, 3.0, -1.0, 2.0);
    /// let tau = robot.rnea(&q, &qd, &qdd);
    /// assert!((robot.forward_dynamics(&q, &qd, &tau) - qdd).amax() < 1e-9);
    /// ```
    pub fn forward_dynamics(&self, q: &Vector6<f64>, qd: &Vector6<f64>, tau: &Vector6<f64>) -> Vector6<f64> {
        aba::forward_dynamics(self, q, qd, tau)
    }

    /// The same θ̈ as [`Robot::forward_dynamics`], by M(θ)⁻¹ (τ − h(θ, θ̇)) with
    /// the LTDL factorisation: [`fd_cholesky::forward_dynamics_cholesky`].
    ///
    /// ```
    /// use m16ib_core::Robot;
    /// use nalgebra::Vector6;
    /// let robot = Robot::m16ib(2.0);
    /// let (q, qd, tau) = (Vector6::new(0.1, -0.4, 0.3, 0.2, 0.5, -0.1), Vector6::repeat(0.5), Vector6::repeat(3.0));
    /// let (aba, ltdl) = (robot.forward_dynamics(&q, &qd, &tau), robot.forward_dynamics_cholesky(&q, &qd, &tau));
    /// assert!((aba - ltdl).amax() < 1e-10 * aba.amax());
    /// ```
    pub fn forward_dynamics_cholesky(&self, q: &Vector6<f64>, qd: &Vector6<f64>, tau: &Vector6<f64>) -> Vector6<f64> {
        fd_cholesky::forward_dynamics_cholesky(self, q, qd, tau)
    }
}
