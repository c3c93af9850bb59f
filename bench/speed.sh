#!/bin/sh
# Simulation speed of the runs of the speed table (wall time, simulated cycles per wall second,
# DDR bytes simulated per wall second). Prints figures only; nothing is asserted.
#
#   bench/speed.sh [BUILD_DIR] [RUNS] [BASE_BUILD_DIR]
# BUILD_DIR defaults to build (its scenarios/ holds the binaries), RUNS (default 3) runs of each
# command, the median is printed. Set BENCH_SKIP_REPRODUCE=1 to leave out the reproduce row.
# Simulated numbers do not depend on the build: compare two builds on the same machine, in turn.
# With BASE_BUILD_DIR the two builds run in turn (new, base, new, base ...) and each row also
# prints the base's median wall and the median of the per-pair ratios new / base (pairing
# cancels the drift of a loaded machine).
set -eu
src=$(cd "$(dirname "$0")/.." && pwd)
bin=${1:-build}/scenarios
runs=${2:-3}
base=${3:+$3/scenarios}
cfg=$src/scenarios/configs
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# JSON value of a flat metric key ("metrics" object of the scenario report).
metric() { grep -o "\"$2\": [-0-9][-0-9.e+]*" "$1" | head -1 | sed 's/.*: //'; }
now() { date +%s.%N; }
median() { sort -g | awk '{v[NR]=$1} END {print (NR % 2) ? v[(NR+1)/2] : (v[NR/2]+v[NR/2+1])/2}'; }

# One timed run of a command: prints its wall seconds.
timed() {
  t0=$(now)
  "$@" > /dev/null 2>&1 || echo "$name: exit code $?" >&2
  t1=$(now)
  echo "$t1 - $t0" | bc -l
}

# row NAME BINARY ARGS...: RUNS runs (in turn with the base build's, if any), median wall; the
# report of the last run gives the rest.
row() {
  name=$1; shift
  exe=$1; shift
  : > "$tmp/walls"
  : > "$tmp/bwalls"
  : > "$tmp/ratios"
  i=0
  while [ "$i" -lt "$runs" ]; do
    a=$(timed "$bin/$exe" "$@" --quiet --json "$tmp/r.json")
    echo "$a" >> "$tmp/walls"
    if [ -n "$base" ]; then
      b=$(timed "$base/$exe" "$@" --quiet)
      echo "$b" >> "$tmp/bwalls"
      echo "$a / $b" | bc -l >> "$tmp/ratios"
    fi
    i=$((i + 1))
  done
  wall=$(median < "$tmp/walls")
  pl=$(metric "$tmp/r.json" sim.pl.active_cycles)
  sk=$(metric "$tmp/r.json" sim.pl.skipped_cycles)
  simt=$(metric "$tmp/r.json" sim.sim_time_s)
  # Bytes through the DDR controller: the read and write bytes of its ports.
  ddr=$(grep -o '"ports\.ddr\.port[0-9a-z_]*\.\(read\|write\)_bytes": [0-9.e+]*' "$tmp/r.json" |
        sed 's/.*: //' | awk '{s += $1} END {print s + 0}')
  awk -v n="$name" -v w="$wall" -v s="$simt" -v pl="${pl:-0}" -v sk="${sk:-0}" -v ddr="$ddr" \
      'BEGIN {
    printf "%-34s %8.2f s %10.3f ms %9.2f M %9.2f M %10.1f", n, w, s * 1e3, (pl + sk) / w / 1e6,
           pl / w / 1e6, ddr / w / 1e6 }'
  if [ -n "$base" ]; then
    printf " %8.2f s %7.3f" "$(median < "$tmp/bwalls")" "$(median < "$tmp/ratios")"
  fi
  echo
}

printf "%-34s %10s %13s %11s %11s %10s" run wall simulated "PL cyc/s" "stepped/s" "DDR MB/s"
if [ -n "$base" ]; then printf " %10s %7s" "base wall" ratio; fi
echo
row "cnn_vgg16 Z7045, one image" cnn_vgg16 --config "$cfg/cnn_vgg16_z7045_tm8_tn8.ini"
# The Z7020 design (T_N = 2: four times the PL cycles of the Z7045's CONV pass), and both without
# the FC layers + softmax on the PS (the PS cost model's share of the rows above).
row "cnn_vgg16 Z7020, one image" cnn_vgg16 --config "$cfg/cnn_vgg16_z7020_tm8_tn2.ini"
row "cnn_vgg16 Z7045, CONV only" cnn_vgg16 --config "$cfg/cnn_vgg16_z7045_tm8_tn8.ini" --set net.fc=none
row "cnn_vgg16 Z7020, CONV only" cnn_vgg16 --config "$cfg/cnn_vgg16_z7020_tm8_tn2.ini" --set net.fc=none
row "cnn_reconf ZU9EG VGG-16" cnn_reconf --config "$cfg/cnn_reconf_vgg16_zu9eg.ini"
row "stereo PL8 HW, one 640x480 frame" stereo --config "$cfg/stereo_z7045_pl8_hw.ini" --set stereo.frames=1
row "stereo PL2 SW, 3 frames" stereo --config "$cfg/stereo_z7045_pl2_sw.ini"
row "iim system, 3 frames" iim --config "$cfg/iim_z7020_65.ini"
row "ddr_bw 4 HP" ddr_bw --config "$cfg/ddr_bw_4hp.ini"
# The 64 MiB row is short (start-up and the report are a tenth of its wall time): 512 MiB
# measures the DDR path itself.
row "ddr_bw 4 HP, 512 MiB" ddr_bw --config "$cfg/ddr_bw_4hp.ini" --set tg.hp0.total_kb=131072 \
    --set tg.hp1.total_kb=131072 --set tg.hp2.total_kb=131072 --set tg.hp3.total_kb=131072
# The instruction-set simulator: executed ARM instructions per wall second of the compiled
# kernels on a 640x480 input, timing models on / issue model only / off (bench/iss_speed.cpp).
iss=${1:-build}/bench/iss_speed
if [ -x "$iss" ]; then
  "$iss" --repeat "$runs" 2>/dev/null | grep -E '^(kernel|refine|iim) '
fi
if [ "${BENCH_SKIP_REPRODUCE:-0}" != 1 ]; then
  : > "$tmp/walls"
  : > "$tmp/bwalls"
  : > "$tmp/ratios"
  name=reproduce
  i=0
  while [ "$i" -lt "$runs" ]; do
    a=$(timed "$bin/reproduce" --jobs 2 --out "$tmp/out")
    echo "$a" >> "$tmp/walls"
    if [ -n "$base" ]; then
      b=$(timed "$base/reproduce" --jobs 2 --out "$tmp/out")
      echo "$b" >> "$tmp/bwalls"
      echo "$a / $b" | bc -l >> "$tmp/ratios"
    fi
    i=$((i + 1))
  done
  printf "%-34s %8.2f s" "reproduce (all rows), --jobs 2" "$(median < "$tmp/walls")"
  if [ -n "$base" ]; then
    printf " %55s %8.2f s %7.3f" "" "$(median < "$tmp/bwalls")" "$(median < "$tmp/ratios")"
  fi
  echo
fi
echo "PL cyc/s: PL-domain cycles simulated (stepped + skipped) per wall second; stepped/s: cycles"
echo "the PL domain stepped per wall second; DDR MB/s: bytes through the DDR controller per wall s."
if [ -n "$base" ]; then echo "ratio: median of the paired wall ratios (this build / the base build)."; fi
echo "The native int8 reference of the CNN rows: build/scenarios/cnn_bench."
