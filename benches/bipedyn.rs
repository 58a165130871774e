//! The one criterion target: `cargo bench --bench bipedyn [-- <filter>]`. Each module `benches/<topic>.rs`
//! adds a group: a `mod <topic>;` line and its functions in `criterion_group!` below.

use criterion::{criterion_group, criterion_main};

mod controller;
mod dynamics;
mod gait;
mod ik;
mod kinematics;
mod sim;

criterion_group!(
    benches,
    kinematics::benches,
    kinematics::sincos_floor,
    dynamics::dynamics,
    ik::benches,
    gait::benches,
    sim::benches,
    controller::benches
);
criterion_main!(benches, dynamics::cpu);
