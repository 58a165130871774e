//! The generated Rust code of the general biped must be what `derive/biped.py` produces now.
//!
//! Needs a Python with the sympy pinned in `crates/bipedyn-sim/derive/requirements.txt` (another version may
//! print the same equations differently): the interpreter named by `BIPEDYN_PYTHON` (`make rust-test` sets it
//! to the project's `.venv/bin/python`, so that nothing is installed into the system Python), else `python3`
//! on `PATH`. Without sympy the test reports that it could not check and passes, unless
//! `BIPEDYN_REQUIRE_SYMPY=1` is set (for CI).

use std::process::Command;

#[test]
fn generated_code_is_current() {
    let dir = env!("CARGO_MANIFEST_DIR");
    let python = std::env::var("BIPEDYN_PYTHON").unwrap_or_else(|_| "python3".to_string());
    let has_sympy = Command::new(&python)
        .args(["-c", "import sympy"])
        .status()
        .map(|s| s.success())
        .unwrap_or(false);
    if !has_sympy {
        assert!(
            std::env::var("BIPEDYN_REQUIRE_SYMPY").is_err(),
            "{python} with sympy is required (BIPEDYN_REQUIRE_SYMPY is set)"
        );
        eprintln!("generated_code_is_current: {python} with sympy not found; NOT CHECKED");
        return;
    }
    let out = Command::new(&python)
        .current_dir(dir)
        .args(["derive/biped.py", "--check"])
        .output()
        .unwrap_or_else(|e| panic!("cannot run {python} derive/biped.py: {e}"));
    let msg = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    if out.status.code() == Some(2) {
        // a different sympy version than the one pinned in derive/requirements.txt
        assert!(std::env::var("BIPEDYN_REQUIRE_SYMPY").is_err(), "{msg}");
        eprintln!("generated_code_is_current: NOT CHECKED: {msg}");
        return;
    }
    assert!(out.status.success(), "{msg}");
}
