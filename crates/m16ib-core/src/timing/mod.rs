//! Motion in time: the report's straight-line path and its profile, rates from
//! samples (uniform or not), uneven samples onto a uniform grid, the C² joint path through samples, time-optimal path
//! parameterisation (TOPP-RA), and the sampled result.

pub mod differentiate;
pub mod path;
pub mod resample;
pub mod spline;
pub mod topp;
pub mod trajectory;
