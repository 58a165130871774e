//! The URDF importer on arbitrary text (fixed and free-flying root).
#![no_main]

use libfuzzer_sys::fuzz_target;

mod common;

fuzz_target!(|data: &[u8]| {
    let Ok(xml) = std::str::from_utf8(data) else {
        return;
    };
    for opts in [
        bipedyn_core::urdf::UrdfOptions::default(),
        bipedyn_core::urdf::UrdfOptions::free_flyer(),
    ] {
        if let Ok(model) = bipedyn_core::urdf::from_str(xml, &opts) {
            common::exercise(&model);
        }
    }
});
