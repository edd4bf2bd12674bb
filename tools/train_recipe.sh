#!/bin/bash
# The recipe behind models/gate_detector.evnn (docs/MODEL.md): simulate the data sets, train the
# paper's three stages and the two real-data-only baselines, evaluate the four variants.
#
# Usage: bash tools/train_recipe.sh OUT_DIR [SCALE]
#   OUT_DIR  work folder (data sets, runs, logs, tables); about 12 GB at SCALE 1
#   SCALE    multiplies every stage's window count and step schedule (default 1: about 2 h on 2 cores)
#
# The two chains (transfer: sim-vgg -> real-vgg -> rnn-transfer; baselines: real-only-vgg ->
# real-only-rnn) run side by side with one engine thread each: on this 2-core machine that gives
# about 1.3x the throughput of one chain at two threads. Same seeds and thread counts give the
# same models bit for bit.
set -euo pipefail

out=${1:?usage: bash tools/train_recipe.sh OUT_DIR [SCALE]}
scale=${2:-1}
here=$(cd "$(dirname "$0")/.." && pwd)
evrace=${EVRACE:-$here/build/release/tools/evrace}
[ -x "$evrace" ] || { echo "train_recipe: $evrace not built (cmake --preset release && cmake --build --preset release)" >&2; exit 1; }
mkdir -p "$out/logs" "$out/runs"
cd "$out"

windows() { awk -v n="$1" -v s="$scale" 'BEGIN { v = int(n * s); printf "%d", v < 1 ? 1 : v }'; }
stamp() { date +"%F %T $*" | tee -a times.log; }

# Data: the paper's simulated set (contrast threshold per recording) and the real-like set
# (DAVIS240 lens, noisier pixel, light 100/50/varied, moved gates); the test set has its own seed,
# so none of its recordings is used in training.
if [ ! -f sim/manifest.json ]; then
  stamp datagen sim
  "$evrace" datagen sim --preset sim --recordings 24 --duration-s 30 --seed 101 --split 0.9,0.1,0 --preview --no-progress
fi
if [ ! -f real/manifest.json ]; then
  stamp datagen real
  "$evrace" datagen real --preset real-like --recordings 36 --duration-s 20 --seed 202 --split 0.9,0.1,0 --preview --no-progress
fi
if [ ! -f realtest/manifest.json ]; then
  stamp datagen realtest
  "$evrace" datagen realtest --preset real-like --recordings 12 --duration-s 20 --seed 303 --split 0,0,1 --preview --video --no-progress
fi

train() {  # name, then evrace train options
  local name=$1; shift
  if [ -f "runs/$name/model.evnn" ]; then return; fi
  stamp "$name start"
  if [ -d "runs/$name/checkpoint" ]; then set -- "$@" --resume; fi
  "$evrace" train "$@" --out "runs/$name" --threads 1 --no-val --progress > "logs/$name.log" 2>&1
  stamp "$name end"
}

# Learning rates: 10x the paper's 1e-4 for the stages that start from scratch (the budget is a few
# thousand updates, not the paper's many epochs); the recurrent stages update once per 20 windows
# x 15 lanes (200 updates here), so they get 1e-3 too, after a short warm-up (Adam's first steps
# move every weight by the full rate), stepped down near the end.
transfer_chain() {
  train s1_sim_vgg --stage sim-vgg --data sim --windows "$(windows 18000)" --lr 1e-3 --lr-step "$(windows 900)" --lr-gamma 0.3
  train s2_real_vgg --stage real-vgg --data real --init runs/s1_sim_vgg --windows "$(windows 15000)" \
    --lr 3e-4 --lr-step "$(windows 700)" --lr-gamma 0.3
  train s3_rnn_transfer --stage rnn-transfer --data real --init runs/s2_real_vgg --windows "$(windows 60000)" \
    --lr 1e-3 --warmup "$(windows 20)" --lr-step "$(windows 140)" --lr-gamma 0.3 --fp16
}
baseline_chain() {
  train r_vgg --stage real-only-vgg --data real --windows "$(windows 30000)" --lr 1e-3 --lr-step "$(windows 1500)" --lr-gamma 0.3
  train r_rnn --stage real-only-rnn --data real --windows "$(windows 60000)" --lr 1e-3 --warmup "$(windows 20)" \
    --lr-step "$(windows 140)" --lr-gamma 0.3 --fp16
}
transfer_chain &
a=$!
baseline_chain &
b=$!
wait $a
wait $b

stamp eval
"$evrace" eval --data realtest/test --threads 2 --no-progress --per-recording \
  --model runs/r_vgg/model.evnn --model runs/r_rnn/model.evnn \
  --model runs/s2_real_vgg/model.evnn --model runs/s3_rnn_transfer/model.evnn \
  --json eval.json --pr-png pr.png | tee eval.txt
stamp done
echo "train_recipe: the shipped model is $out/runs/s3_rnn_transfer/model.evnn"
