//! ROS 2 in and out, without ROS: the joint motion of rosbag2 MCAP files (MoveIt's planned
//! trajectories, recorded joint states) read into m16ib's [`Trajectory`](m16ib_core::Trajectory),
//! and trajectories written back as bags that `ros2 bag play`, rosbags and Foxglove read.
//!
//! | module | contents |
//! |---|---|
//! | [`messages`] | the ROS 2 message types, their `ros2msg` schemas, the schema check |
//! | [`read`] | a bag's motion: topic choice, joint matching by name, strict checks |
//! | [`write`](mod@write) | a trajectory as a rosbag2 MCAP file |

pub mod messages;
pub mod read;
pub mod write;

pub use read::{parse_bag, read_bag, BagMotion, BagSpec, Kind};
pub use write::to_ros2_mcap;
