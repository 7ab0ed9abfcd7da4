#!/usr/bin/env bash
# The bad-input census: hostile inputs for every command and file kind, each run
# against the real binary in a scratch folder, and the tally of what deasim made of
# them. Usage:
#
#   cargo build --release && bash scripts/census.sh [target/release/deasim]
#
# Each input is classified by its exit code and standard error:
#   refused   exit 2 with one `error:` line naming the problem (deasim's refusal),
#             after any `warning:` lines about the input
#   usage     exit 2 with clap's usage text (a flag or value clap itself refuses)
#   warned    exit 0 with `warning:` or `note:` lines
#   accepted  exit 0 without a word
#   ABORTED   anything else: a panic, a signal, an exit other than 0, 1 and 2, a run
#             past its time limit (20 s), or a file written outside the scratch folder
# and the script exits 1 when any input was ABORTED. `--list` prints every input.
set -u
D=$(realpath "${1:-target/release/deasim}")
LIST=${2:-}
work=$(mktemp -d)
outside=$(mktemp -d)
trap 'rm -rf "$work" "$outside"' EXIT
cd "$work" || exit 1

# Inputs that need files.
printf 'voltage = "5kV"\nVoltage = "6kV"\n' > twice.toml
printf 'output_step = "1ms"\noutput-step = "2ms"\n' > dash.toml
printf '[vary]\nmode = "oat"\nthickness = ["0"]\n' > zero.toml
printf '[vary]\nmode = "oat"\nprestretch = [0.5]\n' > half.toml
printf '[vary]\nmode = "oat"\nduration = ["1e308s"]\n' > forever.toml
printf '[vary]\nmode = "oat"\nvoltage = ["1kV", "1GV"]\n' > gigavolt.toml
printf '[vary]\nmode = "oat"\nvoltage = ["1kV", "1000V"]\n' > same.toml
printf '[vary]\nmode = "sobol"\nsamples = 8\nthickness = { min = "1nm", max = "1km" }\n' > sobol.toml
printf '[baseline]\nmaterial = "no-such.toml"\n[vary]\nvoltage = ["1kV"]\n' > nomaterial.toml
printf '[optimize]\nobjectives = ["max steady_amplitude"]\npopulation = 1000000000\n[vary]\nthickness = { min = "0.5mm", max = "1mm" }\n' > bigpop.toml
printf '[optimize]\nobjectives = ["max steady_amplitude"]\ngenerations = 1000000000\n[vary]\nthickness = { min = "0.5mm", max = "1mm" }\n' > biggen.toml
printf '[optimize]\nobjectives = ["max steady_amplitude"]\npopulation = 100000\ngenerations = 1000\n[vary]\nthickness = { min = "0.5mm", max = "1mm" }\n' > bigprod.toml
printf 'stretch,nominal_stress_pa\n1.0,0\n1.5,30000\n2.0,52000\n3.0,90000\n' > u.csv
printf 'my,notes\n1,2\n' > notes.csv
printf 'model = "neo-hookean"\nshear_modulus = 2e4\nSHEAR_MODULUS = 3e4\ndensity = 960\nrelative_permittivity = 4.7\n' > mat-twice.toml
mkdir -p planted && "$D" simulate --duration 0.05s --out planted --force >/dev/null 2>&1
rm -f planted/trajectory.csv && ln -s "$outside" planted/trajectory.csv
"$D" simulate --duration 0.05s --out deep >/dev/null 2>&1
mkdir -p deep/a && ln -s "$outside" deep/a/b

inputs=(
    # Extreme SI values and huge counts.
    "simulate --voltage 1GV --out o"
    "simulate --thickness 1nm --out o"
    "simulate --voltage 1e300 --out o"
    "simulate --voltage NaN --out o"
    "simulate --voltage inf --out o"
    "simulate --thickness -1mm --out o"
    "simulate --length 0 --out o"
    "simulate --prestretch 0.5 --out o"
    "simulate --duration 1e308s --out o"
    "simulate --duration 2000 --out o"
    "simulate --output-step 1e-300 --out o"
    "simulate --max-steps 0 --out o"
    "simulate --rtol 0 --out o"
    "simulate --critical-amplitude --amplitude-tolerance 0 --out o"
    "simulate --frequency 1e300Hz --out o"
    "simulate --voltage 5 kv --out o"
    "bifurcation --vary voltage --from 1kV --to 1GV --points 20 --out o"
    "bifurcation --vary voltage --from 1kV --to 2kV --points 100000000 --out o"
    "regime-map --x voltage --x-from 1kV --x-to 1GV --x-points 3 --y frequency --y-from 5Hz --y-to 10Hz --y-points 3 --out o"
    "frequency-response --from 1Hz --to 1e300Hz --out o"
    "frequency-response --voltage 1GV --out o"
    "frequency-response --from 1Hz --to 2Hz --points 100000000 --out o"
    "study zero.toml --out o --quiet"
    "study half.toml --out o --quiet"
    "study forever.toml --out o --quiet"
    "study gigavolt.toml --out o --quiet"
    "study same.toml --out o --quiet"
    "study sobol.toml --out o --quiet"
    "study nomaterial.toml --out o --quiet"
    "study paper --threads 100000 --out o --quiet"
    "optimize bigpop.toml --out o --quiet"
    "optimize biggen.toml --out o --quiet"
    "optimize bigprod.toml --out o --quiet"
    # Keys spelt two ways.
    "simulate --config twice.toml --out o"
    "simulate --config dash.toml --out o"
    "simulate --material mat-twice.toml --out o"
    # Files: inputs, user files, devices, links.
    "fit --uniaxial u.csv --model neo-hookean --density 960 --relative-permittivity 4.7 --out u.csv --force"
    "statics --curve notes.csv"
    "statics --curve notes.csv --force"
    "statics --curve /dev/null"
    "rank /dev/zero --out o"
    "study /dev/zero --out o"
    "simulate --config /dev/zero --out o"
    "simulate --duration 0.05s --out planted --force"
    "plot deep"
    "plot u.csv"
    "plot no-such-folder"
    "merge o no-such-shard"
    # Flags clap refuses.
    "simulate --no-such-flag"
    "study"
)

count() { printf '%s\n' "$@" | sort | uniq -c; }
declare -A tally
aborted=0
for line in "${inputs[@]}"; do
    rm -rf o
    # shellcheck disable=SC2086
    timeout 20 "$D" $line >stdout.txt 2>stderr.txt </dev/null
    rc=$?
    lines=$(grep -c '' stderr.txt)
    if [ -n "$(ls -A "$outside")" ]; then
        kind=ABORTED; why="wrote outside its folder"; rm -rf "${outside:?}"/*
    elif [ $rc = 2 ] && grep -q '^Usage:' stderr.txt; then
        kind=usage; why=""
    elif [ $rc = 2 ] && [ "$(grep -c '^error: ' stderr.txt)" = 1 ] \
        && [ "$(grep -vcE '^(error|warning): ' stderr.txt)" = 0 ]; then
        kind=refused; why=""
    elif [ $rc = 0 ] && grep -qE '^(warning|note): ' stderr.txt; then
        kind=warned; why=""
    elif [ $rc = 0 ]; then
        kind=accepted; why=""
    else
        kind=ABORTED; why="exit $rc, $lines lines on stderr"
    fi
    tally[$kind]=$(( ${tally[$kind]:-0} + 1 ))
    [ "$kind" = ABORTED ] && aborted=$((aborted + 1))
    if [ "$LIST" = --list ] || [ "$kind" = ABORTED ]; then
        printf '%-9s deasim %s\n' "$kind" "$line"
        [ -n "$why" ] && printf '          %s\n' "$why"
        [ "$LIST" = --list ] && sed 's/^/          /' stderr.txt | head -3
    fi
done
echo
echo "| inputs | refused | usage | warned | accepted | ABORTED |"
echo "|---|---|---|---|---|---|"
echo "| ${#inputs[@]} | ${tally[refused]:-0} | ${tally[usage]:-0} | ${tally[warned]:-0} | ${tally[accepted]:-0} | ${tally[ABORTED]:-0} |"
[ "$aborted" = 0 ]
