#!/bin/sh
# bench.sh - figures, not tests (`make bench`): wall time of the host
# commands on the reference, and the cost of the core's step per number
# type (wall clock on this host, and instructions under callgrind, which
# are repeatable).
# Usage: bench.sh CRANKDAMP BENCH_CORE INI  (the commands' stderr, e.g. the sweep's design
# warnings, is not shown: timings only)
set -eu
cd_bin=$1
bench=$2
ini=$3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

avx=no
grep -qw avx /proc/cpuinfo 2>/dev/null && avx=yes
echo "machine: $(uname -m), $(grep -m1 'model name' /proc/cpuinfo 2>/dev/null | sed 's/.*: //'), $(nproc) cores, AVX $avx (the sweep's four-lane path)"
echo "compiler: $(${CC:-gcc} --version | head -n 1)"
echo "load average before the timings: $(cut -d' ' -f1-3 /proc/loadavg 2>/dev/null) (1, 5, 15 min; other processes share the cores)"
echo

ms() { # median wall time in ms of N runs of a command (robust to another process's burst)
  n=$1; shift
  i=0
  while [ $i -lt "$n" ]; do
    t0=$(date +%s%N)
    "$@" > /dev/null 2>&1
    t1=$(date +%s%N)
    echo $((t1 - t0))
    i=$((i + 1))
  done | sort -n | awk '{ t[NR] = $1 } END { m = NR % 2 ? t[(NR + 1) / 2] : (t[NR / 2] + t[NR / 2 + 1]) / 2; printf "%.2f", m / 1e6 }'
}
echo "host commands on $ini (wall time, the median of 20 runs; of 11 for the sweeps, 3 for doe and fatigue, 1 for calibrate)"
echo "  crankdamp modes        $(ms 20 "$cd_bin" modes "$ini") ms"
echo "  crankdamp tables       $(ms 20 "$cd_bin" tables "$ini" -o "$tmp" --quiet) ms"
echo "  crankdamp sweep        $(ms 11 "$cd_bin" sweep "$ini") ms (600..2300 rpm, 25 rpm steps, load schedule)"
# The 1701-point sweep with the thermal fixed point at every speed (target
# 100 ms); the yardstick is openTorsion's forced response of its 9-mass ICE
# example, quoted at 4.0 ms per speed point and measured at 3.4 ms on the
# development machine when quiet (README), beside crankdamp's own run on the
# same 9 masses (tests/bench/ice9_mass_elastic.csv, driven by --torque).
for mode in schedule full; do
  case $mode in schedule) extra="" ; what="load schedule" ;; full) extra="--load 1" ; what="full load" ;; esac
  t=$(ms 11 "$cd_bin" sweep "$ini" --rpm 600:2300:1 $extra)
  echo "  crankdamp sweep        $t ms (600..2300 rpm at 1 rpm: 1701 points, $what, thermal fixed point at each;"
  echo "                         $(echo "$t" | awk '{ printf "%.0f", 1000 * $1 / 1701 }') us per point wall on $(nproc) cores; target 100 ms)"
done
t=$(ms 11 "$cd_bin" sweep "$ini" --rpm 600:2300:1 --criticals)
echo "  crankdamp sweep        $t ms (the same on the schedule with --criticals: the analysis without the 3 MB CSV)"
ice=$(dirname "$0")/../../tests/bench/ice9_mass_elastic.csv
t=$(ms 11 "$cd_bin" sweep "$ice" --rpm 1000:2550:1 --torque crank1:100)
echo "  crankdamp sweep        $t ms (openTorsion's 9-mass ICE train, 1000..2550 rpm at 1 rpm: 1551 points, 48 orders;"
echo "                         $(echo "$t" | awk '{ printf "%.0f", 1000 * $1 / 1551 }') us per point wall, against openTorsion's 4000 us quoted, 3400 measured)"
echo "  crankdamp frf          $(ms 20 "$cd_bin" frf "$ini" --at damper_housing --freq 1:3000:0.5) ms (1..3000 Hz, 0.5 Hz steps; target 50 ms)"
echo "  crankdamp campbell     $(ms 20 "$cd_bin" campbell "$ini") ms (600..2300 rpm, orders 0.5..24; target 50 ms)"
echo "  crankdamp doe --l18    $(ms 3 "$cd_bin" doe "$ini" --l18) ms (18 runs + confirmation, 7 factors, eta at 3 speeds, stress every 50 rpm; target 2000 ms)"
echo "  crankdamp fatigue      $(ms 3 "$cd_bin" fatigue "$ini" --duty tests/data/fatigue_duty.csv) ms (one duty point: the core 1 s + 2 x 4 engine cycles)"
echo "  crankdamp calibrate    $(ms 1 "$cd_bin" calibrate "$ini" --measured tables/ruby70_bench.csv) ms ($(sed -n '/^\[calibrate\]/,/^\[/p' "$ini" | grep -c '=') parameters against the seed's Table 2, tables/ruby70_bench.csv; target 10 s)"
echo "  table sizes: $(wc -c < "$tmp/cd_ruby70.c") bytes of C source, $(wc -c < "$tmp/cd_ruby70.h") of header"
"$cd_bin" tables "$ini" -o "$tmp" | grep 'table arrays' | sed 's/^ */  /'
echo

"$bench" "$ini"
echo

if command -v valgrind > /dev/null 2>&1; then
  echo "instructions per step (valgrind callgrind, cd_step only: the state, without the outputs; 20000 steps)"
  for t in double float fixed; do
    case $t in double) f=cd_step_f64 ;; float) f=cd_step_f32 ;; fixed) f=cd_step_q31 ;; esac
    valgrind --tool=callgrind --callgrind-out-file="$tmp/cg.$t" --toggle-collect="$f" \
      "$bench" "$ini" --steps $t 20000 > /dev/null 2> "$tmp/vg.$t"
    ir=$(awk '/^summary:/ { print $2 }' "$tmp/cg.$t")
    echo "  $t: $(echo "$ir" | awk '{ printf "%.0f", $1 / 20000 }') instructions per step"
  done
  # the sweep's cost per speed point (sweep_point: the solves, the thermal
  # fixed point, the peaks of every signal), 171 points of the schedule
  valgrind --tool=callgrind --callgrind-out-file="$tmp/cg.sweep" --toggle-collect=sweep_point \
    "$cd_bin" sweep "$ini" --rpm 600:2300:10 > /dev/null 2> "$tmp/vg.sweep"
  ir=$(awk '/^summary:/ { print $2 }' "$tmp/cg.sweep")
  echo "  sweep: $(echo "$ir" | awk '{ printf "%.2f", $1 / 171 / 1e6 }') million instructions per speed point (600..2300 rpm, 10 rpm steps)"
else
  echo "valgrind not installed: no instruction counts (make deps)"
fi
