#!/usr/bin/env bash
# The bad-input catalogue: runs every case of cases.tsv against the octoclear binary and checks
#   - the exit code (2 for bad input, 1 for a valid input whose task is impossible; never a
#     signal, never 3),
#   - that stdout+stderr match the case's pattern (the file and the field or line at fault),
#   - that every file present before the run is byte-identical afterwards (sha256),
#   - for exit 2: that no new regular file was left anywhere in the case's folder; for other
#     codes: that none of the case's `absent` files exists.
# Usage: run_catalogue.sh OCTOCLEAR_BINARY SOURCE_DIR WORK_DIR [NAME_REGEX]
# See docs/reliability.md for the table's columns.
set -uo pipefail
BIN="$(realpath "$1")"
SRC="$(realpath "$2")"
WORK="$(realpath -m "$3")"
FILTER="${4:-.}"
TABLE="$SRC/tests/catalogue/cases.tsv"
CASE_TIMEOUT_S=30

rm -rf "$WORK"
mkdir -p "$WORK/template"
T="$WORK/template"
# Shared fixtures: a small generated scene with its cloud (PCD and PLY), PDDL files, configs.
"$BIN" scene generate --objects 4 --seed 3 --camera-width 160 --camera-height 120 --fx 131 --fy 131 \
  --out "$T/gen" --quiet || { echo "catalogue: cannot generate the fixture scene" >&2; exit 1; }
"$BIN" scene generate --objects 4 --seed 3 --camera-width 160 --camera-height 120 --fx 131 --fy 131 \
  --format ply-ascii --out "$T/genply" --quiet || exit 1
cp "$T/gen/scene.json" "$T/scene.json"
# A valid plan of that scene (point arm) for the plan.json reader's cases.
"$BIN" plan --scene "$T/scene.json" --motion point-arm --no-timing --out "$T/planout" >/dev/null || exit 1
cp "$T/planout/plan.json" "$T/good_plan.json"
rm -rf "$T/planout"
cp "$SRC"/tests/catalogue/fixtures/* "$T/"
cp "$SRC"/datasets/robots/* "$T/"
mkdir -p "$T/ipc/mini"
cp "$T/domain.pddl" "$T/problem.pddl" "$T/ipc/mini/"
printf 'domain\tproblem\tdomain_file\tstatus\tlength\ttime_s\nmini\tproblem.pddl\tdomain.pddl\tplan\t3\t0.01\n' \
  > "$T/ipc/reference.tsv"

checksums() { (cd "$1" && find . -type f -print0 | sort -z | xargs -0 -r sha256sum); }

pass=0
fail=0
failed=()
line_no=0
while IFS=$'\t' read -r name prep args want_exit pattern absent || [ -n "${name:-}" ]; do
  line_no=$((line_no + 1))
  [ -z "${name:-}" ] && continue
  case "$name" in \#*|name) continue ;; esac
  [[ "$name" =~ $FILTER ]] || continue
  D="$WORK/cases/$name"
  mkdir -p "$D"
  cp -a "$T/." "$D/"
  why=""
  if [ "$prep" != "-" ]; then
    if ! (cd "$D" && eval "$prep") >"$D.prep.log" 2>&1; then
      why="the preparation failed: $(head -c 300 "$D.prep.log")"
    fi
  fi
  if [ -z "$why" ]; then
    checksums "$D" >"$D.before"
    t0=$(date +%s%N)
    (cd "$D" && eval "timeout -s KILL $CASE_TIMEOUT_S \"\$BIN\" $args") >"$D.out" 2>&1 </dev/null
    got=$?
    echo "$(( ($(date +%s%N) - t0) / 1000000 )) $name" >>"$WORK/times"

    if [ "$got" != "$want_exit" ]; then
      why="exit $got, expected $want_exit"
      [ "$got" -ge 128 ] && why="$why (signal $((got - 128)); 137 = killed after ${CASE_TIMEOUT_S} s)"
    elif ! grep -Eq -- "$pattern" "$D.out"; then
      why="the output does not match /$pattern/"
    elif ! (cd "$D" && sha256sum --quiet -c "$D.before") >/dev/null 2>&1; then
      why="an input changed: $( (cd "$D" && sha256sum --quiet -c "$D.before") 2>&1 | head -3 | tr '\n' ' ')"
    else
      if [ "$want_exit" = "2" ]; then
        new=$(checksums "$D" | awk '{print $2}' | sort | comm -13 <(awk '{print $2}' "$D.before" | sort) -)
        [ -n "$new" ] && why="bad input, yet files were written: $(echo "$new" | head -3 | tr '\n' ' ')"
      fi
      if [ -z "$why" ] && [ -n "${absent:-}" ] && [ "$absent" != "-" ]; then
        for f in $absent; do
          [ -e "$D/$f" ] && why="$f exists, expected none" && break
        done
      fi
    fi
  fi
  if [ -z "$why" ]; then
    pass=$((pass + 1))
    rm -rf "$D" "$D.before" "$D.out" "$D.prep.log"
  else
    fail=$((fail + 1))
    failed+=("$name")
    echo "FAIL $name (cases.tsv line $line_no): $why"
    echo "  octoclear $args"
    sed 's/^/  | /' "$D.out" 2>/dev/null | head -8
  fi
done <"$TABLE"

echo "catalogue: $pass passed, $fail failed; slowest cases (ms):"
sort -rn "$WORK/times" 2>/dev/null | head -5 | sed 's/^/  /'
[ "$fail" -eq 0 ]
