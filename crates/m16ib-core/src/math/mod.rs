//! Numbers and data: the constants and input bounds, the one error type, poses
//! and their errors, sine and cosine together, and the named choices of the settings. Everything else builds on these;
//! they use nothing above them.

pub mod choice;
pub mod consts;
pub mod error;
pub mod pose;
pub mod trig;
