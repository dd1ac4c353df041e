#!/bin/bash
# The app's screenshots in docs/screenshots/ and the frame times of docs/measurements/desktop-app.md:
# the real binary under xvfb-run at 1280x800 and 1920x1080 (label with a prediction, train during
# a run, evaluate mid-run, dataset). Run from the repository root after `cargo build --release`.
# OUT (default docs/screenshots) is where the PNGs and frame-time CSVs go.
set -euo pipefail
BIN=./target/release/pickmap
OUT=${OUT:-docs/screenshots}
TRAIN_FRAMES=${TRAIN_FRAMES:-2000}
EVAL_FRAMES=${EVAL_FRAMES:-500}
mkdir -p "$OUT"
export XDG_RUNTIME_DIR=${XDG_RUNTIME_DIR:-$(mktemp -d)}
chmod 700 "$XDG_RUNTIME_DIR"
# A relative work folder, so the paths the panels print in the screenshots are the repository's.
work=out/screenshots-work
rm -rf "$work" && mkdir -p "$work"
trap 'rm -rf "$work"' EXIT
xvfb() { xvfb-run -a -s "-screen 0 1920x1080x24" "$BIN" gui "$@" > /dev/null; }
# Ten labels (two per training object) so a training run's epochs end within seconds.
mkdir -p "$work/labels10"
python3 - "$work/labels10" <<'PY'
import json, shutil, sys
out = sys.argv[1]
labels = json.load(open('data/labels/labels.json'))
small = {name: grasps[:2] for name, grasps in labels.items()}
json.dump(small, open(f'{out}/labels.json', 'w'))
for name in small:
    for i in range(2):
        shutil.copy(f'data/labels/{name}_{i}_rgb.png', f'{out}/{name}_{i}_rgb.png')
PY
# The evaluate tab writes its results under its data folder: a copy of the shipped models.
mkdir -p "$work/models"
cp -r data/affordance data/affordance_improved data/action_regression "$work/models/"
rm -rf "$work"/models/*/eval_*
for size in 1280x800 1920x1080; do
  fresh="$work/fresh-$size" && mkdir -p "$fresh"
  xvfb --mode label --labels "$fresh" --data data --predict --frames 80 --window-size "$size" \
    --screenshot "$OUT/label_$size.png"
  runs="$work/data-$size" && mkdir -p "$runs"
  xvfb --mode train --labels "$work/labels10" --data "$runs" --start-training --frames "$TRAIN_FRAMES" \
    --window-size "$size" --frame-times "$OUT/train_frames_$size.csv" --screenshot "$OUT/train_$size.png"
  xvfb --mode eval --labels "$fresh" --data "$work/models" --start-eval --frames "$EVAL_FRAMES" \
    --window-size "$size" --screenshot "$OUT/eval_$size.png"
  anim="$work/anim-$size" && mkdir -p "$anim"
  xvfb --mode label --labels "$anim" --data data --oracle-grasp --frames 150 --window-size "$size" \
    --frame-times "$OUT/label_animation_frames_$size.csv" --screenshot "$work/anim-$size.png"
done
xvfb --mode dataset --labels data/labels --data data --frames 40 --window-size 1280x800 \
  --screenshot "$OUT/dataset_1280x800.png"
# Median frame (interval between frame starts) while training, and over the first 2.9 s of the
# label tab, while the oracle's grasp plays in real time.
python3 - "$OUT" <<'PY'
import glob, statistics, sys
for path in sorted(glob.glob(f'{sys.argv[1]}/*_frames_*.csv')):
    rows = [l.strip().split(',') for l in open(path).readlines()[1:]]
    intervals = [float(r[1]) for r in rows if len(r) > 1 and r[1]]
    if 'label_animation' in path:
        t, kept = 0.0, []
        for v in intervals[1:]:
            if t > 2900:
                break
            kept.append(v)
            t += v
        intervals = kept
    s = sorted(intervals)
    print(f'{path}: {len(s)} frames, median {statistics.median(s):.1f} ms, p90 {s[int(0.9 * len(s))]:.1f} ms')
PY
