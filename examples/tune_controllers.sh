#!/usr/bin/env bash
# Tunes every controller from outside the thesis on its own task at its natural rate with
# `deburr tune` (docs/tuning.md), and keeps each tune's report (tune.md, tune.json) and tuned
# scenario in docs/controllers/tuned/NAME/ (docs/controllers/tuned.md reads them). The two
# admittance starts are docs/controllers/tuned/*-spring.toml: with ros2_control's force filter a
# force-controlled axis (K_n = 0) is unstable at 1 kHz at any mass, and the tuner keeps a zero
# gain zero. About 3 minutes on 2 cores; run from the repository's root after `cargo build
# --release`.
set -euo pipefail
deburr=./target/release/deburr
out=docs/controllers/tuned
tune() { # NAME SCENARIO RATE DELAY [MORE FLAGS]
  rm -rf "$out/$1"
  "$deburr" tune "$2" --sample-rate "$3" --delay "$4" "${@:5}" --out "$out/$1" > /dev/null
  # The certificates and figures are 4–6 MB a tune: `deburr tune … --out` writes them again.
  rm -rf "$out/$1/certificates" "$out/$1"/*.svg
  echo "tuned $1"
}
tune admittance5-spring "$out/admittance5-spring.toml" 1000 1
tune admittance5-servo-spring "$out/admittance5-servo-spring.toml" 1000 1
tune cartesian_impedance5 cartesian_impedance5 1000 1
tune forward_dynamics5 forward_dynamics5 500 0
tune force_tracking5 force_tracking5 1000 1
# Parallel P/F's force integrator is marginal out of contact (z = 1) without the bleed.
tune parallel5 parallel5 1000 1 --anti-windup 0.1
tune fuzzy8 fuzzy8 1000 1
