//! Numbers and data: the constants and input bounds, the one error type, poses
//! and their errors, and sine and cosine together. Everything else builds on these;
//! they use nothing above them.

pub mod consts;
pub mod error;
pub mod pose;
pub mod trig;
