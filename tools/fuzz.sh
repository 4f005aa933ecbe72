#!/usr/bin/env bash
# Builds the libFuzzer harnesses (tests/fuzz/fuzz_*.cpp) with clang, ASan and UBSan in
# build-fuzz/, and runs each for a bounded time on its seed corpus
# (tests/fuzz/corpus/{scene,set,state,sweep,checkpoint}/: scene files, --set values,
# state files, sweep files and viewer scripts, checkpoints). Any crash, sanitizer report, uncaught
# exception other than InputError, hang (-timeout) or runaway allocation (-rss_limit_mb,
# -malloc_limit_mb) fails the script; the reproducer is left in build-fuzz/artifacts/.
#
#   FUZZ_SECONDS=30 (per harness)   FUZZ_JOBS=2 (harnesses run at once)   FUZZ_SEED=1
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${FUZZ_SECONDS:-30}
jobs=${FUZZ_JOBS:-2}
build=build-fuzz
command -v clang++ >/dev/null || { echo "fuzz: clang++ missing (bash tools/install-deps.sh --tests)"; exit 1; }

san="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g -O1"
# The engine library, instrumented for coverage (fuzzer-no-link) and the sanitizers.
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Fuzz \
  -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_CXX_FLAGS="$san -fsanitize=fuzzer-no-link" \
  -DSTAPLES_RENDER=OFF -DSTAPLES_VIEWER=OFF -DSTAPLES_BENCH=OFF -DSTAPLES_TESTS=OFF >/dev/null
cmake --build "$build" -j2 --target staples_engine
includes=($(for d in src/*/; do printf -- "-I%s " "${d%/}"; done) -Iinclude/staples -Iinclude -I"$build/src/generated" -I/usr/include/eigen3)
harnesses="scene set state sweep checkpoint"
for h in $harnesses; do
  src=tests/fuzz/fuzz_$h.cpp bin=$build/fuzz_$h
  # The sweep harness also compiles the sweep reader and the viewer's script reader.
  extra=()
  # (As the engine's CMake target does, they use the toml++ shared library, not its headers.)
  [ "$h" = sweep ] && extra=(-DTOML_HEADER_ONLY=0 -DTOML_SHARED_LIB=1 -Iapp -Iui app/sweep_file.cpp ui/view_script.cpp)
  if [ ! -x "$bin" ] || [ "$src" -nt "$bin" ] || [ "$build/src/libstaples_engine.a" -nt "$bin" ] ||
     { [ "$h" = sweep ] && { [ app/sweep_file.cpp -nt "$bin" ] || [ ui/view_script.cpp -nt "$bin" ]; }; }; then
    echo "fuzz: building $bin"
    clang++ -std=c++20 $san -fsanitize=fuzzer -pthread "${includes[@]}" "$src" "${extra[@]}" \
      "$build/src/libstaples_engine.a" -ltomlplusplus -o "$bin"
  fi
done

mkdir -p "$build/artifacts"
export ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=0
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
run_one() {
  local h=$1 work=$build/corpus-$1
  mkdir -p "$work"
  # New inputs go to the scratch corpus; the seed corpus in the tree stays as it is.
  "$build/fuzz_$h" "$work" "tests/fuzz/corpus/$h" \
    -seed="${FUZZ_SEED:-1}" -max_total_time="$seconds" -timeout=5 -rss_limit_mb=2048 -malloc_limit_mb=1024 \
    -max_len=4096 -artifact_prefix="$build/artifacts/$h-" -print_final_stats=1 \
    > "$build/fuzz_$h.log" 2>&1
}
start=$(date +%s)
status=0
pids=()
names=()
for h in $harnesses; do
  while [ "$(jobs -rp | wc -l)" -ge "$jobs" ]; do sleep 1; done
  run_one "$h" &
  pids+=($!) names+=("$h")
done
for k in "${!pids[@]}"; do
  h=${names[$k]}
  if wait "${pids[$k]}"; then
    echo "fuzz: $h ok ($(grep -m1 -o 'stat::number_of_executed_units: *[0-9]*' "$build/fuzz_$h.log" | grep -o '[0-9]*$') runs)"
  else
    echo "fuzz: $h FAILED; see $build/fuzz_$h.log and $build/artifacts/"
    tail -n 40 "$build/fuzz_$h.log"
    status=1
  fi
done
echo "fuzz: $(( $(date +%s) - start )) s of fuzzing"
exit $status
