//! The crate's own tests (std, the system allocator): the header, the status table, the heap, and the C ABI
//! called from Rust with good and bad input.

use std::path::PathBuf;

fn crate_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The committed header is what cbindgen makes of the sources now (`BIPEDYN_BLESS=1` rewrites it).
#[test]
fn header_is_up_to_date() {
    let dir = crate_dir();
    let config = cbindgen::Config::from_file(dir.join("cbindgen.toml")).expect("cbindgen.toml");
    let bindings = cbindgen::Builder::new()
        .with_crate(&dir)
        .with_config(config)
        .generate()
        .expect("cbindgen parses the crate");
    let mut generated = Vec::new();
    bindings.write(&mut generated);
    let path = dir.join("include/bipedyn.h");
    if std::env::var_os("BIPEDYN_BLESS").is_some() {
        std::fs::write(&path, &generated).expect("write the header");
    }
    let committed = std::fs::read(&path).unwrap_or_default();
    assert!(
        committed == generated,
        "include/bipedyn.h is not what cbindgen generates from the sources: run `make embed-header`"
    );
}
