#!/usr/bin/env bash
# Compares what two softik binaries write for the same scenes, byte for byte.
#
#   tests/compare_builds.sh OLD_BINARY NEW_BINARY [SCENE ...]
#
# Scenes default to the built-in scene and scenes/paper/*.toml. For every scene both binaries run
# `check`, `ik`, `simulate` and `run` (full render at the scene's own size); the built-in scene is
# also rendered with `render --png --size 320x180` (every frame as PNG). Each binary runs in its
# own folder with the same relative output paths, so stdout (which names the folder) is
# comparable too. Then every file of the two output trees is compared:
#   - PNG, MP4, TOML, CSS and every other file: byte for byte (cmp);
#   - CSV: byte for byte, except ik.csv's solve_us column (a wall-clock time);
#   - JSON: byte for byte after the timing and build fields are set to null (solve times, wall
#     times, real-time factors, stage seconds, dates, git revisions), which keeps every other
#     byte's position (the files are pretty-printed one key per line);
#   - HTML: byte for byte after the date, the revision and the timing table cells are masked.
# Exit codes and stdout of every command must match as well. Prints one line per difference and a
# total; exits 0 when everything matches, 1 otherwise.
#
# Environment: WORK=folder for the outputs (default: a fresh mktemp -d, kept for inspection).
set -euo pipefail

if [ $# -lt 2 ]; then
  sed -n '2,20p' "$0" >&2
  exit 2
fi
old_bin=$(realpath "$1")
new_bin=$(realpath "$2")
shift 2
repo=$(cd "$(dirname "$0")/.." && pwd)
if [ $# -gt 0 ]; then
  scenes=()
  for s in "$@"; do  # files as absolute paths: each binary runs in its own folder
    if [ -f "$s" ]; then scenes+=("$(realpath "$s")"); else scenes+=("$s"); fi
  done
else
  scenes=(default "$repo"/scenes/paper/*.toml)
fi
work=${WORK:-$(mktemp -d /tmp/softik-compare.XXXXXX)}
mkdir -p "$work"
echo "compare_builds: outputs in $work"

# Runs one command of one binary in its side's folder; records exit code and stdout.
run_side() {  # side binary name args...
  local side=$1 bin=$2 name=$3
  shift 3
  local dir="$work/$side"
  mkdir -p "$dir/log"
  local rc=0
  (cd "$dir" && "$bin" "$@" >"log/$name.stdout" 2>"log/$name.stderr") || rc=$?
  echo "$rc" >"$dir/log/$name.rc"
}

run_both() {  # name args...
  local name=$1
  shift
  run_side old "$old_bin" "$name" "$@"
  run_side new "$new_bin" "$name" "$@"
}

for scene in "${scenes[@]}"; do
  base=$(basename "$scene" .toml)
  echo "compare_builds: $base"
  run_both "$base.check" check "$scene"
  run_both "$base.ik" ik "$scene" -o "out/$base/ik"
  run_both "$base.simulate" simulate "$scene" -o "out/$base/simulate"
  run_both "$base.run" run "$scene" -o "out/$base/run"
  if [ "$scene" = default ]; then
    run_both "$base.render" render "$scene" --png --size 320x180 -o "out/$base/render"
  fi
  # check's output is a file like any other
  for side in old new; do
    mkdir -p "$work/$side/out/$base"
    cp "$work/$side/log/$base.check.stdout" "$work/$side/out/$base/check.toml"
  done
done

# Normalises one file for comparison (prints the normalised bytes).
normalise() {  # file
  local f=$1
  case "$f" in
    */ik.csv)
      python3 - "$f" <<'EOF'
import sys
rows = open(sys.argv[1], newline="").read().split("\n")
col = rows[0].split(",").index("solve_us")
out = []
for r in rows:
    cells = r.split(",")
    if len(cells) > col:
        cells[col] = "-"
    out.append(",".join(cells))
sys.stdout.write("\n".join(out))
EOF
      ;;
    *.json)
      python3 - "$f" <<'EOF'
import re, sys
timing = ("mean_solve_us", "median_solve_us", "git_revision", "revision", "date_utc", "wall_s",
          "real_time_factor", "mean_solve_ms", "max_solve_ms", "total_solve_s", "seconds",
          "total_seconds")
text = open(sys.argv[1]).read()
pattern = r'("(?:%s)": )(?:"[^"]*"|[-0-9.eE+]+|null)' % "|".join(timing)
text = re.sub(pattern, r"\1null", text)
# The check on the IK time per point compares a timing: mask its value and verdict.
text = re.sub(r'("key": "max_ms_per_point",(?:\s*"[a-z_]+": [^\n]*\n)*?\s*"passed": )(true|false)',
              r"\1null", text)
sys.stdout.write(text)
EOF
      ;;
    *.html)
      python3 - "$f" <<'EOF'
import re, sys
text = open(sys.argv[1]).read()
text = re.sub(r"\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ", "DATE", text)
text = re.sub(r"<code>([0-9a-f]{12}|unknown)</code>", "<code>REV</code>", text)
text = re.sub(r"\(([0-9a-f]{12}|unknown)\)</p></footer>", "(REV)</p></footer>", text)
# Table cells whose value is a time: IK time per point, total solve time, stage timings, and the
# check on the IK time per point (its value and verdict).
timed = ("time per point \\(mean / max\\)", "total solve time", "ik", "write ik", "simulate",
         "write sim", "render", "total")
for label in timed:
    text = re.sub(r'(<th scope="row">%s</th><td class="num">)[^<]*' % label, r"\1TIME", text)
text = re.sub(r'(<td>IK time per point</td><td class="num">[^<]*</td><td class="num">)[^<]*',
              r"\1TIME", text)
text = re.sub(r'<tr class="(pass|fail)">(<td>IK time per point <code>max_ms_per_point</code>.*?)'
              r'<td class="num">[^<]*</td><td><span class="badge small (pass|fail)">(pass|fail)</span>',
              r'<tr class="X">\2<td class="num">TIME</td><td><span class="badge small X">X</span>', text)
sys.stdout.write(text)
EOF
      ;;
    *) cat "$f" ;;
  esac
}

differences=0
note() {
  echo "DIFF $*"
  differences=$((differences + 1))
}

# Exit codes and stdout of every command.
for f in "$work"/old/log/*.rc "$work"/old/log/*.stdout; do
  name=${f#"$work/old/"}
  if ! cmp -s "$f" "$work/new/$name"; then note "$name"; fi
done

# Every file of both output trees.
(cd "$work/old/out" && find . -type f ! -name '.softik-output' | sort) >"$work/old.files"
(cd "$work/new/out" && find . -type f ! -name '.softik-output' | sort) >"$work/new.files"
if ! cmp -s "$work/old.files" "$work/new.files"; then
  note "file lists differ:"
  diff "$work/old.files" "$work/new.files" | sed 's/^/  /' || true
fi
compared=0
while read -r rel; do
  [ -f "$work/new/out/$rel" ] || continue
  compared=$((compared + 1))
  if ! cmp -s <(normalise "$work/old/out/$rel") <(normalise "$work/new/out/$rel"); then
    note "$rel"
  fi
done <"$work/old.files"

echo "compare_builds: $compared files compared, $differences differences"
[ "$differences" -eq 0 ]
