#!/usr/bin/env bash
# Recorder throughput: the load (a 24 Mev/s evt3 event stream in 1 ms packets, plus
# detections at 40 Hz and velocity setpoints at 100 Hz), all on the reliable profile, recorded by
# `evrace record` pinned to ONE core while the publishers run in other processes on the other
# core(s). Reports what was published and recorded per topic (loss), and the recorder's CPU time.
#   tests/recorder/bench_record.sh <build dir> [seconds=5] [compression=zstd]
set -euo pipefail
build=${1:?usage: bench_record.sh <build dir> [seconds] [compression]}
seconds=${2:-5}
compression=${3:-zstd}
evrace=$build/tools/evrace
make_load=$build/tests/recorder/recorder_make_load_bag
ncpu=$(nproc)
work=$(mktemp -d /tmp/evrace_bench_record.XXXXXX)
trap 'rm -rf "$work"' EXIT
export ROS_DOMAIN_ID=$((1 + $$ % 230))
pub_cores=1-$((ncpu - 1)); [ "$ncpu" -lt 2 ] && pub_cores=0

"$make_load" "$work/load"
taskset -c 0 /usr/bin/time -f "recorder CPU: user %U s + sys %S s over %e s wall (max RSS %M KB)" \
  "$evrace" record -o "$work/bag" --compression "$compression" --no-sync -q \
  /event_camera/events /detector/detections /controller/cmd_vel > "$work/record.log" 2> "$work/record.err" &
rec_pid=$!
sleep 1.5
taskset -c "$pub_cores" "$evrace" play "$work/load" --loop --wait-for-subscribers-s 5 2>/dev/null > "$work/play.log" &
play_pid=$!
taskset -c "$pub_cores" "$evrace" drive -p synthetic.rate_eps:=24000000 --encoding evt3 --reliable \
  --duration-s "$seconds" -q > "$work/drive.log"
kill -INT "$play_pid"; wait "$play_pid" || true
sleep 1
# GNU time ignores SIGINT: signal its child, the recorder.
pkill -INT -P "$rec_pid"; wait "$rec_pid" || true
tail -1 "$work/drive.log"
tail -1 "$work/play.log"
tail -1 "$work/record.log"
cat "$work/record.err" | grep -v "^\[" || true
"$evrace" bag info "$work/bag" | grep -E "Messages|Topic|Bag size|Compression"
