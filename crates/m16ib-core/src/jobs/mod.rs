//! What a user asks for, end to end: the limits and their verdict, the summary,
//! the report's lift, the dynamics of any trajectory, the fastest motion, the
//! simulation of a plan, the envelope over a grid the excitation motion for identification and the payload identified from a log.

pub mod dynamics;
pub mod excite;
pub mod identify;
pub mod lift;
pub mod limits;
pub mod min_time;
pub mod retime;
pub mod simulate;
pub mod summary;
pub mod summary_json;
pub mod sweep;
