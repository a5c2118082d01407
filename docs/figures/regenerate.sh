#!/usr/bin/env bash
# Regenerate the README's figures from the paper's scenarios, with the documented command
# `taut run SCENARIO --plots DIR`:
#
#     bash docs/figures/regenerate.sh            # into docs/figures/
#     bash docs/figures/regenerate.sh OUT_DIR    # elsewhere (tests/figures.rs compares the two)
#
# The binary is $TAUT, else target/release/taut (built first if missing). The small print of
# each figure carries the date: set SOURCE_DATE_EPOCH (seconds) to fix it.
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
out="${1:-$root/docs/figures}"
taut="${TAUT:-$root/target/release/taut}"
if [ ! -x "$taut" ]; then
  (cd "$root" && cargo build --release --bin taut)
fi
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$out"
"$taut" run "$root/scenarios/paper_t1_line.toml" --plots "$tmp/t1" >/dev/null
"$taut" run "$root/scenarios/paper_t2_circle.toml" --plots "$tmp/t2" >/dev/null
"$taut" run "$root/scenarios/point_mass_4cable_circle.toml" --plots "$tmp/pm4" >/dev/null
# README name <- scenario's figure
cp "$tmp/t1/envelope_acceleration.svg" "$out/t1_envelope_acceleration.svg"
cp "$tmp/t1/tensions.svg" "$out/t1_tensions.svg"
cp "$tmp/t1/sew.svg" "$out/t1_sew.svg"
cp "$tmp/t2/tracking_error.svg" "$out/t2_tracking_error.svg"
cp "$tmp/pm4/sew.svg" "$out/point_mass_4cable_workspace.svg"
cp "$tmp/pm4/tensions.svg" "$out/point_mass_4cable_tensions.svg"
