#!/usr/bin/env bash
# Issue 21: every command that writes refuses an output that is one of its inputs (the same file,
# a folder holding one, a file of a fit's set) or that is a device or a FIFO, and a command that fails once its output set is
# open leaves the old set as it was. For each case of the table below: exit 2, exactly one message
# line containing the expected fragment, the protected file or folder byte for byte as before, no
# temporary, staging folder or lock file left anywhere in the work folder.
# usage: output_is_input.sh <flightid> <source root>
set -uo pipefail
flightid=$1; src=$2
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
cd "$work" || exit 1

# The fixtures: the small short-period experiment of tests/data/bad, a maneuver and model for
# simulate, design, trim and linearize, a fit's folder with its report, a reference table.
cp "$src/tests/data/bad/support/good.csv" "$src/tests/data/bad/support/good_model.yaml" .
printf 'model: good_model.yaml\ntime: time\ndata: [good.csv]\nchannels: {alpha: alpha, q: q, de: de}\nfit: {outputs: [alpha, q]}\n' > exp.yaml
printf 'model: good_model.yaml\ntime: time\ndata: [good.csv]\nchannels: {alpha: alpha, q: q, de: de}\nfit: {outputs: [alpha, q], method: frequency_equation_error, band: [1, 5]}\n' > expf.yaml
sed "s|../../../datasets|$src/datasets|" "$src/tests/data/stepwise/maneuver.yaml" > man.yaml
cp "$src/datasets/models/short_period_bias.yaml" model.yaml
mkdir d && cp good.csv d/timehistories.csv && sed 's|good.csv|d/timehistories.csv|' exp.yaml > exp_d.yaml
mkdir fr && cp good.csv fr/frequency_response.csv && sed 's|good.csv|fr/frequency_response.csv|' expf.yaml > expf_fr.yaml
mkdir rc && sed "s|\.\./\.\./|$src/datasets/|g" "$src/datasets/experiments/fpr-six-dof/experiment.yaml" > rc/experiment.yaml
printf 'name,value,unit\nMq,-1.08,1/s\n' > ref.csv
printf 'name,value,unit\nMq,fast,1/s\n' > bad_ref.csv
printf 'experiment,out\nexp.yaml,batch_out\n' > manifest.csv
"$flightid" fit exp.yaml --out=fitdir --report > /dev/null 2>&1 || { echo "the fixture fit failed"; exit 1; }
cp -a fitdir fitdir.before

# name <TAB> protected path <TAB> expected fragment <TAB> command (run by bash in the work folder)
cases=$(cat <<'EOF'
simulate log is the maneuver	man.yaml	--log=man.yaml: is the input	simulate --maneuver=man.yaml --log=man.yaml
simulate log is the model	model.yaml	--log=model.yaml: is the input	simulate --maneuver=man.yaml --aircraft=model.yaml --log=model.yaml
simulate log is a fit's data	good.csv	--log=good.csv: is the input	simulate --maneuver=man.yaml --parameters=fitdir --log=good.csv
simulate log inside a fit folder	fitdir	lies inside the flightid output folder	simulate --maneuver=man.yaml --log=fitdir/x.csv
design signals is the maneuver	man.yaml	--signals=man.yaml: is the input	design man.yaml --signals=man.yaml
trim operating point is the model	model.yaml	--operating_point=model.yaml: is the input	trim model.yaml --given=alpha=0,q=0 --free=de --zero=q_dot --operating_point=model.yaml
linearize state space is the model	model.yaml	--state_space=model.yaml: is the input	linearize model.yaml --at=alpha=0,q=0,de=0 --state_space=model.yaml
fit out holds the log	d	--out=d: holds the input	fit exp_d.yaml --out=d
fit out is the current folder	exp.yaml	--out=.: is the current folder	fit exp.yaml --out=.
fit out is the log	good.csv	--out=good.csv: is a regular file, not a folder	fit exp.yaml --out=good.csv
fit that fails keeps the old set	fitdir	no_such.csv: cannot open flight log	fit exp_missing.yaml --out=fitdir
reconstruct out holds the experiment	rc	--out=rc: holds the input	reconstruct rc/experiment.yaml --out=rc
report html is fit.json	fitdir	writing fit.json would replace the input fit.json	report fitdir --html=fitdir/fit.json
report html is the experiment	exp.yaml	--html=exp.yaml: is the input	report fitdir --html=exp.yaml
report html is the fit's data	good.csv	--html=good.csv: is the input	report fitdir --html=good.csv
validate into a folder with a foreign file	fitdir_foreign	holds files flightid did not write (validation.csv)	validate --estimates=fitdir_foreign --reference=fitdir_foreign/validation.csv
validate that fails keeps the old set	fitdir	bad_ref.csv:2	validate --estimates=fitdir --reference=bad_ref.csv
predict that fails keeps the old set	fitdir	no_such.csv: cannot open flight log	predict exp_missing.yaml --parameters=fitdir
frequency-response out holds the log	fr	writing frequency_response.csv would replace the input	frequency-response expf_fr.yaml --fr_out=fr
batch summary is the manifest	manifest.csv	--summary=manifest.csv: is the input	batch manifest.csv --summary=manifest.csv
init experiment is the log	good.csv	good.csv: exists; flightid init does not replace it	init --log=good.csv --model=good_model.yaml --experiment=good.csv
report html is a device	fitdir	--html=/dev/null: is a character device, not a regular file	report fitdir --html=/dev/null
simulate log is a FIFO	man.yaml	--log=fifo.csv: is a FIFO (named pipe), not a regular file	simulate --maneuver=man.yaml --log=fifo.csv
EOF
)
sed 's|good.csv|no_such.csv|' exp.yaml > exp_missing.yaml
mkfifo fifo.csv
cp -a fitdir fitdir_foreign && cp ref.csv fitdir_foreign/validation.csv

fingerprint() {  # the bytes of a file, or of every file of a folder with its names
  if [ -d "$1" ]; then (cd "$1" && find . -type f | LC_ALL=C sort | xargs sha256sum)
  else sha256sum < "$1"; fi
}
passed=0; failed=0
while IFS=$'\t' read -r name protected expected command; do
  [ -z "$name" ] && continue
  before=$(fingerprint "$protected")
  eval "\"\$flightid\" $command" > stdout.txt 2> stderr.txt < /dev/null
  code=$?
  problems=()
  [ "$code" -eq 2 ] || problems+=("exit $code, not 2")
  lines=$(wc -l < stderr.txt)
  [ "$lines" -eq 1 ] || problems+=("$lines message lines")
  grep -qF -- "$expected" stderr.txt || problems+=("message lacks: $expected")
  [ "$(fingerprint "$protected")" = "$before" ] || problems+=("$protected was changed")
  left=$(find . -name '.*flightid-*' ! -name '.flightid-set' | head -3)
  [ -z "$left" ] || problems+=("left $left")
  if [ ${#problems[@]} -eq 0 ]; then
    passed=$((passed + 1))
  else
    failed=$((failed + 1))
    printf 'FAIL %s: %s\n  got: %s\n' "$name" "$(IFS='; '; echo "${problems[*]}")" "$(head -c 400 stderr.txt)"
  fi
done <<< "$cases"
# The refusals left the fit's folder as the fixture fit wrote it.
diff -r fitdir fitdir.before > /dev/null || { echo "FAIL: fitdir differs from its fixture"; failed=$((failed + 1)); }
echo "outputs that are inputs: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
