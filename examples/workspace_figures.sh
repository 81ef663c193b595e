#!/bin/sh
# The workspace figures of the three bundled robots (docs/robot-analysis.md), written to
# results/workspace/<robot>/ (workspace.csv, workspace.png, summary.json). CoGiRo's anchors all
# lie at one height, so its box is given down to the floor. Run from the checkout: sh examples/workspace_figures.sh
set -e
CABLEROBOTS=${CABLEROBOTS:-.venv/bin/cablerobots}
OUT=${1:-results/workspace}
"$CABLEROBOTS" workspace --robot CABLAR --out "$OUT/CABLAR"
"$CABLEROBOTS" workspace --robot IPAnema2 --step 0.1 --interference --out "$OUT/IPAnema2"
"$CABLEROBOTS" workspace --robot CoGiRo --box=-7.5,7.5,-5.5,5.5,0,5.4 --step 0.2 --out "$OUT/CoGiRo"
