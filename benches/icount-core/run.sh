#!/bin/bash
# Instruction counts per call of the core's algorithms on biped11 in f64 and in f32 (feature `f32`), with the
# callgrind harness of benches/icount/run.sh. Usage: benches/icount-core/run.sh   (OPS="fk rnea" to choose)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
export OPS=${OPS:-fk rnea crba aba sincos sincos_libm}
for precision in f64 f32; do
  features=(); [ "$precision" = f32 ] && features=(--features f32)
  CARGO_TARGET_DIR="$here/target/$precision" cargo build --release -q --manifest-path "$here/Cargo.toml" "${features[@]}"
  echo "# $precision"
  B="$here/target/$precision/release/bipedyn-icount-core" "$here/../icount/run.sh"
done
