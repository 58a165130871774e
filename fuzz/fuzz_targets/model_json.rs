//! Models read from JSON (serde, through `ModelBuilder::build`).
#![no_main]

use libfuzzer_sys::fuzz_target;

mod common;

fuzz_target!(|data: &[u8]| {
    if let Ok(model) = serde_json::from_slice::<bipedyn_core::Model>(data) {
        common::exercise(&model);
    }
});
