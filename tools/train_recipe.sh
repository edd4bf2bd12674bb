#!/bin/bash
# The recipe behind models/gate_detector.evnn (docs/MODEL.md): simulate the data sets, train the
# paper's three stages (the third continued for 600 more updates, then 300 on the frozen backbone)
# and the two real-data-only baselines, evaluate the four variants.
#
# Usage: [ALL_EVALS=1] bash tools/train_recipe.sh OUT_DIR [SCALE]
#   OUT_DIR    work folder (data sets, runs, logs, tables); about 12 GB at SCALE 1
#   SCALE      multiplies every stage's window count and step schedule (default 1: about 2 h 57 min
#              on 2 cores, plus 4 min of datagen)
#   ALL_EVALS  1: also the test-set AP of stage 3 and the continued blocks (about 9 min more)
#   LABELS     the truth of a window (evrace train --labels): interpolate (default, each track at
#              the window's middle) or inside (the old rule the shipped model was trained with: the
#              recipe then reproduces its weights bit for bit)
#
# The two chains (transfer: sim-vgg -> real-vgg -> rnn-transfer; baselines: real-only-vgg ->
# real-only-rnn) run side by side with one engine thread each: on this 2-core machine that gives
# about twice the throughput of one chain at two threads. Same seeds and thread counts give the
# same models bit for bit (thread counts do not change them).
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
  "$evrace" train "$@" --out "runs/$name" --threads "${THREADS:-1}" --no-val --progress \
    --labels "${LABELS:-interpolate}" --recipe "tools/train_recipe.sh ($name)" > "logs/$name.log" 2>&1
  stamp "$name end"
}

# Learning rates: the paper's 1e-4 for the stages that start from scratch, after a 100-update
# warm-up and with the YOLO output layer drawn small (--output-init-std 0.01). The faster 1e-3 of
# the first recipe killed the head: its first updates, on a loss near 40 from the He-initialised
# output layer, switched off all but 2-3 of the 1024 fc1 units for good (docs/MODEL.md). The
# recurrent stages update once per 20 windows x 15 lanes (about 100-200 updates here), so they take
# 3e-4 after a short warm-up, stepped down near the end.
transfer_chain() {
  train s1_sim_vgg --stage sim-vgg --data sim --windows "$(windows 18000)" --lr 1e-4 --warmup 100 \
    --output-init-std 0.01 --lr-step "$(windows 900)" --lr-gamma 0.3
  train s2_real_vgg --stage real-vgg --data real --init runs/s1_sim_vgg --windows "$(windows 15000)" \
    --lr 1e-4 --warmup 50 --lr-step "$(windows 700)" --lr-gamma 0.3
  # s2 is evaluated by the baseline chain, which is done first (this one is the longer).
  train s3_rnn_transfer --stage rnn-transfer --data real --init runs/s2_real_vgg --windows "$(windows 60000)" \
    --lr 3e-4 --warmup "$(windows 20)" --lr-step "$(windows 140)" --lr-gamma 0.3 --fp16
  # Stage 3 continued: 200 more recurrent updates, lanes in another order.
  # The real-only-rnn stage is the one that takes a recurrent --init.
  THREADS=2 train s4_rnn_continued --stage real-only-rnn --data real --init runs/s3_rnn_transfer \
    --windows "$(windows 60000)" --lr 2e-4 --warmup "$(windows 5)" --lr-step "$(windows 120)" \
    --lr-gamma 0.3 --seed 2 --fp16
  progression s4_rnn_continued
  # And once more. The continued blocks run alone (chain 2 is done by then): two engine threads
  # (training gives the same bits at any thread count).
  THREADS=2 train s5_rnn_continued2 --stage real-only-rnn --data real --init runs/s4_rnn_continued \
    --windows "$(windows 60000)" --lr 2e-4 --warmup "$(windows 5)" --lr-step "$(windows 120)" \
    --lr-gamma 0.3 --seed 3 --fp16
  progression s5_rnn_continued2
  # A third time at half the learning rate, chosen over s5 on the real-like validation split
  # (eval_val_*.json), not on the test set.
  THREADS=2 train s6_rnn_continued3 --stage real-only-rnn --data real --init runs/s5_rnn_continued2 \
    --windows "$(windows 60000)" --lr 1e-4 --warmup "$(windows 5)" --lr-step "$(windows 140)" \
    --lr-gamma 0.3 --seed 4 --fp16
  progression s6_rnn_continued3
  # Then the GRU and the head alone on the frozen backbone (the shipped model): its features are
  # computed once per window, so 300 updates cost about a third of a 200-update block; chosen over
  # s6 on the validation split.
  THREADS=2 train s7_rnn_frozen --stage real-only-rnn --data real --init runs/s6_rnn_continued3 --freeze-backbone \
    --windows "$(windows 90000)" --lr 1e-4 --warmup "$(windows 5)" --lr-step "$(windows 210)" \
    --lr-gamma 0.3 --seed 5 --fp16
  validate s5_rnn_continued2
  validate s6_rnn_continued3
  validate s7_rnn_frozen
}
baseline_chain() {
  train r_vgg --stage real-only-vgg --data real --windows "$(windows 30000)" --lr 1e-4 --warmup 100 \
    --output-init-std 0.01 --lr-step "$(windows 1500)" --lr-gamma 0.3
  evaluate r_vgg 1
  train r_rnn --stage real-only-rnn --data real --windows "$(windows 30000)" --lr 3e-4 --warmup "$(windows 20)" \
    --output-init-std 0.01 --lr-step "$(windows 70)" --lr-gamma 0.3 --fp16
  evaluate r_rnn 1  # while chain 1 still trains stage 3
  # Then chain 1's VGG transfer, beside its stage 3 (waits for the model if chain 1 is behind).
  await_model s2_real_vgg
  evaluate s2_real_vgg 1
}
await_model() {  # run name: waits for chain 1 to write it; fails if chain 1 ended without it
  until [ -f "runs/$1/model.evnn" ]; do
    kill -0 "$chain1" 2>/dev/null || [ -f "runs/$1/model.evnn" ] || { echo "train_recipe: chain 1 ended without runs/$1" >&2; return 1; }
    sleep 10
  done
}

# One evaluation report per model: PREFIX_NAME.{json,txt} (skipped when the JSON exists).
report() {  # prefix, data folder, run name, engine threads, more evrace eval arguments...
  local prefix=$1 data=$2 name=$3 threads=$4
  shift 4
  if [ -f "${prefix}_$name.json" ]; then return; fi
  stamp "$prefix $name start"
  "$evrace" eval --data "$data" --threads "$threads" --no-progress --per-recording \
    --model "runs/$name/model.evnn" --json "${prefix}_$name.json" "$@" > "${prefix}_$name.txt" 2>&1
  stamp "$prefix $name end"
}
# AP on the held-out test set (SPEC.md section 7), one report per model. Inside a chain at one
# thread, beside the other chain's training; at the end at two (two recordings side by side).
evaluate() { report eval realtest/test "$1" "$2" --pr-png "pr_$1.png"; }  # run name, engine threads
# AP on the real-like validation split (recordings of the training set's seed, never trained on):
# what chooses between the continued blocks, so that the test set only reports.
validate() { report eval_val real/val "$1" 2; }  # run name
# The test-set AP of the models between the four variants (stage 3 and the continued blocks:
# docs/MODEL.md's progression rows) only with ALL_EVALS=1, about 9 min more; the test set
# chooses nothing.
progression() { if [ "${ALL_EVALS:-0}" = 1 ]; then evaluate "$1" 2; fi; }  # run name

transfer_chain &
chain1=$!
baseline_chain &
chain2=$!
wait $chain1
wait $chain2
progression s3_rnn_transfer
evaluate s7_rnn_frozen 2
cat eval_*.txt
stamp done
echo "train_recipe: the shipped model is $out/runs/s7_rnn_frozen/model.evnn"
