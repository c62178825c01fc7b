//! An independent reference for robots read from a URDF: every link on its
//! own (no lumping, no change of frames), its world pose composed straight
//! from the file as P · O · R(u, q) (nalgebra's rpy and axis–angle), and the
//! Lagrangian τ = M θ̈ + C θ̇ + g with every derivative a central finite
//! difference of those poses. It shares urdf-rs's parsing with
//! `m16ib_core::io::urdf` and nothing else.

use std::collections::HashMap;

use nalgebra::{Isometry3, Matrix3, Matrix3x6, Matrix6, Translation3, Unit, UnitQuaternion, Vector3, Vector6};

/// Step of the finite differences of poses (rad).
const H: f64 = 1e-6;

/// A URDF with its six chain joints named, read link by link.
pub struct UrdfReference {
    urdf: urdf_rs::Robot,
    base: String,
    chain: [String; 6],
    /// Gravity in the base link's frame (m/s²).
    pub gravity: Vector3<f64>,
}

/// One link's mass, centre of mass and inertia about it, in the base frame.
pub struct LinkState {
    /// The link's name.
    pub name: String,
    /// Its mass (kg).
    pub mass: f64,
    /// Its centre of mass (m, base frame).
    pub com: Vector3<f64>,
    /// Its inertia about the centre of mass (kg·m², base-frame axes).
    pub inertia: Matrix3<f64>,
}

fn origin(o: &urdf_rs::Pose) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(o.xyz[0], o.xyz[1], o.xyz[2]),
        UnitQuaternion::from_euler_angles(o.rpy[0], o.rpy[1], o.rpy[2]),
    )
}

impl UrdfReference {
    /// Reads `xml`; `chain` names joints 1 … 6, whose positions are θ_1 … θ_6
    /// (every other joint stays at 0).
    pub fn new(xml: &str, base: &str, chain: [&str; 6]) -> UrdfReference {
        UrdfReference {
            urdf: urdf_rs::read_from_string(xml).expect("a valid URDF"),
            base: base.to_string(),
            chain: chain.map(str::to_string),
            gravity: Vector3::new(0.0, 0.0, -9.81),
        }
    }

    /// The world pose of every link below the base link at θ.
    pub fn link_poses(&self, q: &Vector6<f64>) -> HashMap<String, Isometry3<f64>> {
        let mut poses = HashMap::new();
        poses.insert(self.base.clone(), Isometry3::identity());
        // Joints in any order: sweep until no new link is placed.
        loop {
            let mut added = false;
            for j in &self.urdf.joints {
                if poses.contains_key(&j.child.link) {
                    continue;
                }
                let Some(parent) = poses.get(&j.parent.link).copied() else { continue };
                let angle = self.chain.iter().position(|n| *n == j.name).map_or(0.0, |k| q[k]);
                let motion = match j.joint_type {
                    urdf_rs::JointType::Revolute | urdf_rs::JointType::Continuous => {
                        let u = Unit::new_normalize(Vector3::new(j.axis.xyz[0], j.axis.xyz[1], j.axis.xyz[2]));
                        Isometry3::from_parts(Translation3::identity(), UnitQuaternion::from_axis_angle(&u, angle))
                    }
                    _ => Isometry3::identity(),
                };
                poses.insert(j.child.link.clone(), parent * origin(&j.origin) * motion);
                added = true;
            }
            if !added {
                return poses;
            }
        }
    }

    /// Mass, centre of mass and inertia (base frame) of every link below the base link, the base link excluded.
    pub fn links(&self, q: &Vector6<f64>) -> Vec<LinkState> {
        let poses = self.link_poses(q);
        let mut out: Vec<LinkState> = self
            .urdf
            .links
            .iter()
            .filter(|l| l.name != self.base)
            .filter_map(|l| {
                let frame = poses.get(&l.name)? * origin(&l.inertial.origin);
                let i = &l.inertial.inertia;
                let local = Matrix3::new(i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz);
                let r = frame.rotation.to_rotation_matrix().into_inner();
                Some(LinkState {
                    name: l.name.clone(),
                    mass: l.inertial.mass.value,
                    com: frame.translation.vector,
                    inertia: r * local * r.transpose(),
                })
            })
            .collect();
        out.sort_by(|a, b| a.name.cmp(&b.name));
        out
    }

    /// The world pose of link `name` at θ.
    pub fn pose(&self, q: &Vector6<f64>, name: &str) -> Isometry3<f64> {
        self.link_poses(q)[name]
    }

    /// Potential energy −Σ m gᵀ c (J).
    pub fn potential_energy(&self, q: &Vector6<f64>) -> f64 {
        self.links(q).iter().map(|l| -l.mass * self.gravity.dot(&l.com)).sum()
    }

    /// M(θ) = Σ m Jvᵀ Jv + Jωᵀ I Jω over the links, Jv and Jω by central differences of the link poses.
    pub fn mass_matrix(&self, q: &Vector6<f64>) -> Matrix6<f64> {
        let here = self.links(q);
        let poses = |q: &Vector6<f64>| self.link_poses(q);
        let mut jv = vec![Matrix3x6::zeros(); here.len()];
        let mut jw = vec![Matrix3x6::zeros(); here.len()];
        for k in 0..6 {
            let mut e = Vector6::zeros();
            e[k] = H;
            let (lp, lm) = (self.links(&(q + e)), self.links(&(q - e)));
            let (pp, pm) = (poses(&(q + e)), poses(&(q - e)));
            for (n, l) in here.iter().enumerate() {
                jv[n].set_column(k, &((lp[n].com - lm[n].com) / (2.0 * H)));
                let rel = pp[&l.name].rotation * pm[&l.name].rotation.inverse();
                jw[n].set_column(k, &(rel.scaled_axis() / (2.0 * H)));
            }
        }
        let mut m = Matrix6::zeros();
        for (n, l) in here.iter().enumerate() {
            m += l.mass * jv[n].transpose() * jv[n] + jw[n].transpose() * l.inertia * jw[n];
        }
        m
    }

    /// Kinetic energy ½ θ̇ᵀ M θ̇ (J).
    pub fn kinetic_energy(&self, q: &Vector6<f64>, qd: &Vector6<f64>) -> f64 {
        0.5 * (qd.transpose() * self.mass_matrix(q) * qd)[0]
    }

    /// g(θ) = ∂PE/∂θ by central differences.
    pub fn gravity_torque(&self, q: &Vector6<f64>) -> Vector6<f64> {
        Vector6::from_fn(|k, _| {
            let mut e = Vector6::zeros();
            e[k] = H;
            (self.potential_energy(&(q + e)) - self.potential_energy(&(q - e))) / (2.0 * H)
        })
    }

    /// τ = M θ̈ + (Ṁ θ̇ − ½ ∂(θ̇ᵀ M θ̇)/∂θ) + g, the derivatives of M by central differences of step `h`.
    pub fn lagrange_torque(&self, q: &Vector6<f64>, qd: &Vector6<f64>, qdd: &Vector6<f64>, h: f64) -> Vector6<f64> {
        let m_dot = (self.mass_matrix(&(q + qd * h)) - self.mass_matrix(&(q - qd * h))) / (2.0 * h);
        let grad = Vector6::from_fn(|k, _| {
            let mut e = Vector6::zeros();
            e[k] = h;
            (self.kinetic_energy(&(q + e), qd) - self.kinetic_energy(&(q - e), qd)) / (2.0 * h)
        });
        self.mass_matrix(q) * qdd + m_dot * qd - grad + self.gravity_torque(q)
    }
}
