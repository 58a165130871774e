#!/usr/bin/env bash
# Runs every cargo-fuzz target of this directory for a bounded time: `make fuzz` (FUZZ_SECONDS=60 each by
# default; FUZZ_TARGETS="urdf params" to choose). Works on a stable toolchain: cargo-fuzz needs nightly flags
# (-Zsanitizer=address), which RUSTC_BOOTSTRAP=1 unlocks on stable. Installs cargo-fuzz (≈ 2 min) if missing.
# Each target starts from its committed seeds (seeds/<target>/) and grows corpus/<target>/ (not committed);
# a crash leaves its input in artifacts/<target>/ and fails the run.
set -euo pipefail
cd "$(dirname "$0")"
FUZZ_SECONDS="${FUZZ_SECONDS:-60}"
export RUSTC_BOOTSTRAP=1
if ! cargo fuzz --version >/dev/null 2>&1; then
    echo "== installing cargo-fuzz"
    cargo install cargo-fuzz --locked
fi
targets="${FUZZ_TARGETS:-$(cargo fuzz list)}"
echo "== building fuzz targets: $(echo $targets)"
cargo fuzz build -O
for t in $targets; do
    echo "== fuzz $t for ${FUZZ_SECONDS} s"
    mkdir -p "corpus/$t" "seeds/$t"
    cargo fuzz run -O "$t" "corpus/$t" "seeds/$t" -- \
        -max_total_time="$FUZZ_SECONDS" -rss_limit_mb=2048 -timeout=10 -max_len=65536 -print_final_stats=1
done
echo "== fuzz: no crash in $(echo $targets | wc -w) targets"
