#!/usr/bin/env bash
# Runs flightid on every bad input of cases.tsv and checks what the README promises:
#   a non-zero exit, exactly one message line that contains the expected fragment (which names
#   the file and, where there is one, the line and column), no output written, the input untouched.
# A case whose file is an absolute path (/dev/zero) names that path in place of a file of the
# corpus; the generated cases (a FIFO, a directory, sparse files over the size limits, ...) are
# made here.
# usage: run.sh <flightid> <this folder>
set -uo pipefail
flightid=$1; here=$2
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
passed=0; failed=0
# What "the input untouched" compares: the bytes of a small regular file, else the kind, size and
# time of modification (a 5 GiB sparse file is not read, a FIFO cannot be).
fingerprint() {
  if [ -f "$1" ] && [ "$(stat -c %s "$1")" -le 67108864 ]; then sha256sum < "$1"
  else stat -L -c '%F %s %Y' "$1"; fi
}
while IFS=$'\t' read -r file kind expected; do
  [ -z "$file" ] || [ "${file:0:1}" = "#" ] && continue
  dir="$work/$file.d"; mkdir -p "$dir"
  cp "$here/support/good.csv" "$here/support/good_model.yaml" "$dir/"
  input="$dir/$file"
  if [ "${file:0:1}" = "/" ]; then
    input=$file
  elif [ "$file" = "log_fifo.csv" ]; then
    mkfifo "$input"
  elif [ "$file" = "log_directory.csv" ] || [ "$file" = "exp_directory.yaml" ]; then
    mkdir "$input"
  elif [ "$file" = "log_over_size_limit.csv" ]; then
    truncate -s 5G "$input"
  elif [ "$file" = "model_over_size_limit.yaml" ] || [ "$file" = "exp_over_size_limit.yaml" ]; then
    truncate -s 17M "$input"
  elif [ "$file" = "log_too_many_columns.csv" ]; then
    { printf 'time,alpha,q,de,'; seq -s, -f 'c%g' 4 100000
      printf '0,0,0,0,'; yes 0 | head -n 99997 | paste -sd,; } > "$input"
  elif [ "$file" = "log_long_line.csv" ]; then
    { printf 'time,alpha,q,de\n0,0,0,0\n0.04,'; head -c 1000000 /dev/zero | tr '\0' '7'; printf ',0,0\n'; } > "$dir/$file"
  elif [ "$file" = "model_deep_nesting.yaml" ]; then
    { printf 'states: {alpha: rad, q: rad/s}\ninputs: {de: rad}\nparameters: {Mq: -1}\nequations:\n'
      printf '  - alpha_dot = q\n  - q_dot = Mq*'; head -c 200000 /dev/zero | tr '\0' '('; printf 'q'
      head -c 200000 /dev/zero | tr '\0' ')'; printf '\noutputs: {alpha: rad, q: rad/s}\n'; } > "$dir/$file"
  elif [ "$file" = "model_deep_yaml.yaml" ]; then
    { printf 'states: '; head -c 100000 /dev/zero | tr '\0' '['; printf '\n'; } > "$dir/$file"
  else
    cp "$here/$file" "$dir/"
  fi
  before=$(fingerprint "$input")
  case "$kind" in
    log)
      printf 'model: good_model.yaml\ntime: time\ndata: [%s]\nchannels: {alpha: alpha, q: q, de: de}\nfit: {outputs: [alpha, q]}\n' "$file" > "$dir/exp.yaml"
      cmd=("$flightid" fit "$dir/exp.yaml" --out="$dir/out") ;;
    model|model_fit)
      printf 'model: %s\ntime: time\ndata: [good.csv]\nchannels: {alpha: alpha, q: q, de: de}\nfit: {outputs: [alpha, q]}\n' "$file" > "$dir/exp.yaml"
      cmd=("$flightid" fit "$dir/exp.yaml" --out="$dir/out") ;;
    exp)   cmd=("$flightid" fit "$input" --out="$dir/out") ;;
    table) cmd=("$flightid" modes --model="$dir/$file") ;;
    maneuver) cmd=("$flightid" simulate --maneuver="$dir/$file" --log="$dir/out") ;;
    *) echo "unknown kind $kind for $file"; failed=$((failed + 1)); continue ;;
  esac
  "${cmd[@]}" > "$dir/stdout" 2> "$dir/stderr" < /dev/null
  code=$?
  problems=()
  [ "$code" -ne 0 ] || problems+=("exit code 0")
  [ "$code" -lt 128 ] || problems+=("crashed (exit $code)")
  lines=$(wc -l < "$dir/stderr")
  [ "$lines" -eq 1 ] || problems+=("$lines message lines")
  grep -qF -- "$expected" "$dir/stderr" || problems+=("message lacks: $expected")
  [ ! -e "$dir/out" ] || problems+=("an output folder was written")
  [ "$(fingerprint "$input")" = "$before" ] || problems+=("the input was modified")
  if [ ${#problems[@]} -eq 0 ]; then
    passed=$((passed + 1))
  else
    failed=$((failed + 1))
    printf 'FAIL %s: %s\n  got: %s\n' "$file" "$(IFS='; '; echo "${problems[*]}")" "$(head -c 400 "$dir/stderr")"
  fi
done < "$here/cases.tsv"
echo "bad inputs: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
