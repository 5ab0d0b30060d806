//! The x86-64-v3 step's tests (`RUSTFLAGS="-C target-cpu=x86-64-v3" cargo test -p
//! dynctl-tests --no-default-features --test v3`; without the `full` feature, which only `it`
//! needs): with FMA, generated code's `fma(..)` and the runtime's primitives are single
//! roundings, and generated still equals generic to 1e-12 and lanes still equal the scalar calls
//! bit for bit. The same check modules as the `it` binary's (these files are `it`'s modules
//! too), on its core robots: every fixed-base group (robot, frames with the fused terms,
//! centroidal, regressor, parameters, derivatives, batch) on the SCARA, the floating base with
//! frames and centroidal on Solo12, the floating regressor, parameter and derivative groups on
//! `floating_groups`' tree; generated and generic. `it`'s other robots and modules need no FMA
//! build of their own. Not run by a plain `cargo test` (`test = false`: `it` runs these
//! modules already).

#[path = "../it/floating_groups.rs"]
mod floating_groups;
#[path = "../it/generated_core.rs"]
mod generated_core;
#[path = "../it/lanes_core.rs"]
mod lanes_core;
#[path = "../it/robots_core.rs"]
mod robots_core;
