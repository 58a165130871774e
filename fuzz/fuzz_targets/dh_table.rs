//! D-H tables: a JSON list of rows (`DhRow`), built as a standard and as a modified chain.
#![no_main]

use bipedyn_core::model::dh::{DhConvention, DhRow};
use bipedyn_core::{Inertia, ModelBuilder, SE3};
use libfuzzer_sys::fuzz_target;

mod common;

fuzz_target!(|data: &[u8]| {
    let Ok(rows) = serde_json::from_slice::<Vec<DhRow>>(data) else {
        return;
    };
    for conv in [DhConvention::Standard, DhConvention::Modified] {
        let mut b = ModelBuilder::new("dh", "base", Inertia::zero());
        if b.add_dh_chain(conv, 0, SE3::identity(), &rows).is_err() {
            continue;
        }
        if let Ok(model) = b.build() {
            common::exercise(&model);
        }
    }
});
