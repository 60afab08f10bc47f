#!/usr/bin/env bash
# The main job on the bundled NR 667 App 3 sample ship: hydrostatic balance of its loading
# conditions, the NR 667 preliminary check with the App 3 figures, its GZ curves in calm
# water and on a wave of its own length, one time-domain simulation, and the polar plots of
# App 3 Figs 4-6 (Hs 5, 6, 7 m, Tp 12.5 s, GM 2.75 m) from a reduced set of simulations (3
# realizations of 20 minutes per cell instead of the rule's 20 of one hour). Pictures go to
# out/app3/.
set -euo pipefail
cd "$(dirname "$0")/.."
SHIP=config/nr667-app3.toml
OUT=${OUT:-out/app3}
cargo build --release --quiet
BIN=target/release/paroll
mkdir -p "$OUT"
"$BIN" hull --ship "$SHIP" --plot "$OUT"
echo
"$BIN" loading --ship "$SHIP"
echo
"$BIN" check --ship "$SHIP" --plot "$OUT"
echo
"$BIN" gz --ship "$SHIP" --condition "App 3 condition" --wave-height-m 4.4 --plot "$OUT"
echo
"$BIN" simulate --ship "$SHIP" --condition "App 3 condition" --hs-m 7 --tp-s 12.5 \
    --heading-deg 180 --speed-kn 0 --duration-s 1200 --plot "$OUT" --csv "$OUT/simulation.csv"
echo
"$BIN" polar --ship "$SHIP" --condition "App 3 condition" --hs-m 5,6,7 --tp-s 12.5 \
    --realizations 3 --duration-s 1200 --plot "$OUT"
echo
echo "Pictures: $(ls "$OUT"/*.png | tr '\n' ' ')"
