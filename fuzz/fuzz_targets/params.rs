//! Parameter files of the 11-DOF biped (`Biped11Params`, JSON or TOML as the CLI's `--params` reads them).
#![no_main]

use bipedyn_core::model::biped11::Biped11Params;
use libfuzzer_sys::fuzz_target;

mod common;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let parsed = serde_json::from_str::<Biped11Params>(text)
        .ok()
        .or_else(|| toml::from_str::<Biped11Params>(text).ok());
    if let Some(params) = parsed {
        if let Ok(model) = params.build() {
            common::exercise(&model);
        }
    }
});
