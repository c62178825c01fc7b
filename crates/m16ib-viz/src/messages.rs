//! m16ib's own channels: the values Foxglove has no well-known schema for
//! (the end effector's velocity and acceleration, the joint wrenches, the
//! motors), as Rust types whose JSON Schemas are generated from them
//! (schemars, draft 7, every definition inlined as Foxglove wants), each under
//! an `m16ib.*` name. Their messages are JSON; Foxglove plots them like any
//! other message. The well-known channels use the SDK's own types
//! ([`foxglove::messages`]) and their official schemas.

use foxglove::bytes::BufMut;
use schemars::JsonSchema;
use serde::Serialize;

/// The JSON Schema of `T`, titled and named `name`.
fn json_schema<T: JsonSchema>(name: &str) -> foxglove::Schema {
    let generator = schemars::generate::SchemaSettings::draft07().with(|s| s.inline_subschemas = true).into_generator();
    let mut schema = generator.into_root_schema_for::<T>();
    schema.insert("title".into(), name.into());
    let data = serde_json::to_vec(&schema).unwrap_or_default();
    foxglove::Schema::new(name, "jsonschema", data)
}

/// A JSON channel's message: its schema from the type, its encoding `json`.
macro_rules! json_message {
    ($ty:ident, $name:literal) => {
        impl $ty {
            /// The schema's name.
            pub const SCHEMA_NAME: &'static str = $name;
        }

        impl foxglove::Encode for $ty {
            type Error = serde_json::Error;

            fn get_schema() -> Option<foxglove::Schema> {
                Some(json_schema::<$ty>($name))
            }

            fn get_message_encoding() -> String {
                "json".into()
            }

            fn encode(&self, buf: &mut impl BufMut) -> Result<(), Self::Error> {
                serde_json::to_writer(buf.writer(), self)
            }
        }
    };
}

/// A time as Foxglove writes it: seconds and nanoseconds since the Unix epoch.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Time {
    /// Whole seconds since the Unix epoch.
    pub sec: u32,
    /// Nanoseconds past `sec` (0 … 999 999 999).
    #[schemars(range(max = 999_999_999))]
    pub nsec: u32,
}

/// A vector of three components in the axes of the message's `frame_id`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Xyz {
    /// x component.
    pub x: f64,
    /// y component.
    pub y: f64,
    /// z component.
    pub z: f64,
}

impl From<&nalgebra::Vector3<f64>> for Xyz {
    fn from(v: &nalgebra::Vector3<f64>) -> Self {
        Xyz { x: v.x, y: v.y, z: v.z }
    }
}

/// `m16ib.EndEffectorState`: motion of the flange origin O_7 (the tip link's
/// frame, the report's F7, where the block sits), in the axes of `frame_id`.
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct EndEffectorState {
    /// Sample time.
    pub timestamp: Time,
    /// Frame whose axes the vectors use (the base link).
    pub frame_id: String,
    /// Position of O_7 (m).
    pub position: Xyz,
    /// Velocity of O_7, ṗ = J_v θ̇ (m/s).
    pub velocity: Xyz,
    /// Acceleration of O_7, p̈ = J_v θ̈ + (J̇θ̇)_v, gravity not included (m/s²).
    pub acceleration: Xyz,
    /// Angular velocity of the tip link, ω = J_ω θ̇ (rad/s).
    pub angular_velocity: Xyz,
    /// Angular acceleration of the tip link, ω̇ = J_ω θ̈ + (J̇θ̇)_ω (rad/s²).
    pub angular_acceleration: Xyz,
}
json_message!(EndEffectorState, "m16ib.EndEffectorState");

/// Force and moment that member i−1 exerts on member i at joint i (the
/// report's F_i and σ_i), in the axes of the message's `frame_id`.
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct JointWrench {
    /// The robot's joint name, or `payload` (what link 6 exerts on the block).
    pub name: String,
    /// Frame whose origin O_i the moment is taken about (link i, or the tip link).
    pub origin_frame_id: String,
    /// Force F_i (N).
    pub force: Xyz,
    /// Moment σ_i about O_i (N·m).
    pub moment: Xyz,
}

/// `m16ib.JointWrenches`: the joint forces and moments of the Newton–Euler
/// inward recursion at one sample.
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct JointWrenches {
    /// Sample time.
    pub timestamp: Time,
    /// Frame whose axes the vectors use (the base link).
    pub frame_id: String,
    /// Joints 1 … 6, then the payload.
    pub wrenches: Vec<JointWrench>,
}
json_message!(JointWrenches, "m16ib.JointWrenches");

/// One joint's motor, motor side, SI (the model of docs/motor-sizing.md).
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct MotorState {
    /// The joint the motor drives (the robot's joint name).
    pub name: String,
    /// Motor torque τ_m (N·m).
    pub torque: f64,
    /// Motor speed ω_m = N·θ̇ (rad/s).
    pub speed: f64,
    /// Motor speed (rpm).
    pub speed_rpm: f64,
    /// |τ_m| / the motor's peak torque (%); null without a peak torque.
    pub torque_use: Option<f64>,
    /// |ω_m| / the motor's top speed (%); null without a top speed.
    pub speed_use: Option<f64>,
}

/// `m16ib.MotorStates`: each motor's torque and speed behind its gearbox, and
/// how much of its peak torque and top speed it uses, at one sample.
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct MotorStates {
    /// Sample time.
    pub timestamp: Time,
    /// Motors 1 … 6.
    pub motors: Vec<MotorState>,
}
json_message!(MotorStates, "m16ib.MotorStates");
