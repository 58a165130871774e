//! Models read from TOML (serde, through `ModelBuilder::build`).
#![no_main]

use libfuzzer_sys::fuzz_target;

mod common;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(model) = toml::from_str::<bipedyn_core::Model>(text) {
        common::exercise(&model);
    }
});
