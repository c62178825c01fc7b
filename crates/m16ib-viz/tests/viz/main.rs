//! The figures and logs of `m16ib-viz` read back as their users' tools read them, in
//! one test binary (`cargo test -p m16ib-viz --test viz`), a module per output.

mod heat_map;
mod mcap;
mod plots;
