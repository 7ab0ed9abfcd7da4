#!/usr/bin/env bash
# Regenerates the message catalogue of docs/errors.md from the real binary:
#   cargo build --release && bash docs/gen-errors.sh target/release/deasim > /tmp/catalogue.md
set -u
D=$(realpath "${1:-target/release/deasim}")
work=$(mktemp -d)
cd "$work" || exit 1
printf 'thicknes = "1mm"\n' > typo-case.toml
printf 'voltage = "5kV"\nVoltage = "6kV"\n' > twice-case.toml
printf '[vary]\nmode = "oat"\nthickness = ["1mm", "0"]\n' > zero-study.toml
printf '[vary]\nmode = "oat"\nvoltage = ["1kV", "1000V"]\n' > twice-value-study.toml
printf '[optimize]\nobjectives = ["max steady_amplitude"]\npopulation = 1000000000\n[vary]\nthickness = { min = "0.5mm", max = "1mm" }\n' > bigpop-optimize.toml
printf 'my,notes\n1,2\n' > notes.csv
printf 'stretch,nominal_stress_pa\n1.0,0\n1.5,30000\n2.0,52000\n' > u.csv
printf 'voltage = [1, 2]\n' > type-case.toml
printf 'voltage = \n' > syntax-case.toml
printf 'model = "ogden"\ndensty = 960\nrelative_permittivity = 4.7\nmu = [3e4]\nalpha = [2]\n' > typo-material.toml
printf 'model = "ogden"\ndensity = 960\nrelative_permittivity = 4.7\nmu = [-3e4]\nalpha = [2]\n' > unstable-material.toml
printf 'model = "gent"\ndensity = 960\nrelative_permittivity = 4.7\n' > model-material.toml
printf '[vary]\nmode = "oat"\nvoltag = ["1kV"]\n' > typo-study.toml
printf '[vary]\nmode = "random"\nvoltage = ["1kV"]\n' > mode-study.toml
printf '[vary]\nmode = "oat"\n' > empty-study.toml
printf '[vary]\nmode = "sobol"\nsamples = 100\nvoltage = { min = "1kV", max = "8kV" }\n' > samples-study.toml
printf '[vary]\nmode = "sobol"\nsamples = 8\nmaterial = { min = 1, max = 2 }\n' > range-study.toml
printf '[vary]\nmode = "sobol"\nsamples = 8\nprestretch = { min = 0.5, max = 2.0 }\n' > end-study.toml
printf '[varry]\nvoltage = ["1kV"]\n' > top-study.toml
printf 'case_id,group\nx,y\n' > bad-cases.csv
printf 'model = "neo-hookean"\nshear_modulus = 2e4\ndensity = 960\nrelative_permittivity = 4.7\n[[maxwell]]\nmodel = "neo-hookean"\nshear_modulus = 4e4\n' > tau-material.toml
printf 'model = "neo-hookean"\nshear_modulus = 2e4\ndensity = 960\nrelative_permittivity = 4.7\n[[maxwell]]\nmodel = "yeoh"\nshear_modulus = 4e4\nrelaxation_time = 1\n' > spring-material.toml
printf 'model = "neo-hookean"\nshear_modulus = 2e4\ndensity = 960\nrelative_permittivity = 4.7\n[[maxwell]]\nmodel = "neo-hookean"\nshear_modulus = 4e4\nrelaxation_time = 1\n' > ve-material.toml
printf 'model = "gent"\nshear_modulus = 2e4\njlim = 0.5\ndensity = 960\nrelative_permittivity = 4.7\n' > gent-material.toml
printf 'model = "ogden"\nshear_modulus = 2e4\nmu = [3e4]\nalpha = [2]\ndensity = 960\nrelative_permittivity = 4.7\n' > mixed-material.toml
printf 'model = "neo-hookean"\nshear_modulus = 2e4\ndensity = 960\nrelative_permittivity = 4.7\n[[maxwell]]\nmodel = "neo-hookean"\nshear_modulus = -4e4\nrelaxation_time = 1\n' > negative-branch.toml
printf 'model = "yeoh"\nc10 = 1e4\nc20 = -5e4\nc30 = 0\ndensity = 960\nrelative_permittivity = 4.7\n' > yeoh-material.toml
printf 'name = "s"\n[vary]\nmode = "oat"\nvoltage = ["1kV", "5 kv"]\n' > badvalue-study.toml
printf 'name = "s"\n[vary]\nmode = "oat"\nvoltage = ["1kV", "3kV"]\n' > voltage-study.toml
printf 'name = "huge"\n[vary]\nmode = "factorial"\nvoltage = [1e3,2e3,3e3,4e3,5e3,6e3,7e3,8e3,9e3,1e4]\nfrequency = [1,2,3,4,5,6,7,8,9,10]\nlength = [0.01,0.02,0.03,0.04,0.05,0.06,0.07,0.08,0.09,0.1]\nthickness = [1e-4,2e-4,3e-4,4e-4,5e-4,6e-4,7e-4,8e-4,9e-4,1e-3]\nprestretch = [1.1,1.2,1.3,1.4,1.5,1.6,1.7,1.8,1.9,2.0]\nduration = [1,2,3,4,5,6,7,8,9,10]\n' > huge-study.toml
printf 'case_id,group,value\n0,voltage,1kV\n' > renamed-cases.csv
printf '[baseline]\nduration = "0.05s"\n[optimize]\nobjectives = [\"max steady_amplitud\"]\nconstraints = [\"lambda_min >= 0.25\"]\npopulation = 8\ngenerations = 3\n[vary]\nlength = { min = \"5mm\", max = \"40mm\" }\nthickness = { min = \"0.2mm\", max = \"1mm\" }\n' > objective-optimize.toml
printf '[baseline]\nduration = "0.05s"\n[optimize]\nobjectives = [\"max regime\"]\nconstraints = [\"lambda_min >= 0.25\"]\npopulation = 8\ngenerations = 3\n[vary]\nlength = { min = \"5mm\", max = \"40mm\" }\nthickness = { min = \"0.2mm\", max = \"1mm\" }\n' > text-optimize.toml
printf '[baseline]\nduration = "0.05s"\n[optimize]\nobjectives = [\"max steady_amplitude\"]\nconstraints = [\"lambda_min 0.25\"]\npopulation = 8\ngenerations = 3\n[vary]\nlength = { min = \"5mm\", max = \"40mm\" }\nthickness = { min = \"0.2mm\", max = \"1mm\" }\n' > constraint-optimize.toml
printf '[baseline]\nduration = "0.05s"\n[optimize]\nobjectives = [\"max steady_amplitude\"]\nconstraints = [\"lambda_min >= 0.25\"]\npopulation = 7\ngenerations = 3\n[vary]\nlength = { min = \"5mm\", max = \"40mm\" }\nthickness = { min = \"0.2mm\", max = \"1mm\" }\n' > population-optimize.toml
printf '[baseline]\nduration = "0.05s"\n[optimize]\nobjectives = [\"max steady_amplitude\"]\nconstraints = [\"lambda_min >= 0.25\"]\npopulation = 8\ngenerations = 3\n[vary]\nlength = { min = \"5mm\", max = \"40mm\" }\nwaveform = { min = 1, max = 2 }\n' > range-optimize.toml
mkdir -p full && touch full/something && mkdir -p empty
ln -s empty link
mkfifo fifo
run() {
    local out code
    out=$("$D" "$@" 2>&1 >/dev/null); code=$?
    printf '| `deasim %s` | %s | `` %s `` |\n' "$*" "$code" "$(printf '%s' "$out" | head -1 | sed 's/|/\\|/g')"
}
echo '| command | exit | message |'
echo '|---|---|---|'
run simulate --material unobtainium
run simulate --thickness 0
run simulate --length -1mm
run simulate --length 10kV
run simulate --prestretch 0.9
run simulate --frequency 0 --waveform sine
run simulate --waveform sinus
run simulate --preload held
run simulate --solver euler
run simulate --solver dprkn12 --damping-ratio 0.05
run simulate --solver rk4 --dt 0
run simulate --solver rk4 --output-step 1e-6
run simulate --solver rk4 --output-step 1.5e-5
run simulate --duration -5s
run simulate --output-step 10s --duration 5s
run simulate --rtol 2
run simulate --voltage 1GV
run simulate --thickness 1um --duration 60s
run simulate --duration 2000
run simulate --critical-amplitude --amplitude-tolerance 0
run simulate --config twice-case.toml
run study zero-study.toml --out z
run study twice-value-study.toml --out z
run optimize bigpop-optimize.toml --out z
run statics --curve notes.csv --force
run fit --uniaxial u.csv --model neo-hookean --density 960 --relative-permittivity 4.7 --out u.csv --force
run plot u.csv
run simulate --max-steps 0.5
run simulate --spectrum-window blackman
run simulate --spectrum-start 9s --duration 5s
run simulate --config typo-case.toml
run simulate --breakdown-field 3e20
run simulate --rupture-stretch 0.5
run simulate --source-resistance 1MV
run simulate --leakage-conductivity 1e-12
run simulate --source-resistance 1MOhm --prestretch-y 1.4
run simulate --critical-amplitude --scan-points 0
run simulate --critical-amplitude --plot
run envelope --prestretch-range 4..1
run envelope --voltage-range 0..30mm
run simulate --config type-case.toml
run simulate --config syntax-case.toml
run simulate --config missing.toml
run simulate --material typo-material.toml
run simulate --material unstable-material.toml
run simulate --material model-material.toml
run simulate --material tau-material.toml
run simulate --material spring-material.toml
run simulate --damping-ratio 0.1 --damping-coefficient 5
run simulate --damping-coefficient -5
run simulate --prestretch-y 0.5
run simulate --prestretch-y 1.2 --damping-ratio 0.1
run simulate --prestretch-y 1.2 --material ve-material.toml
run simulate --atol 1e300
run simulate --rtol 0.5
run simulate --frequency 1MHz
run simulate --duration 50000s
run simulate --prestretch 1e300
run simulate --solver rk4 --dt 1e-300
run simulate --length 1e300
run simulate --material gent-material.toml
run simulate --material mixed-material.toml
run simulate --material negative-branch.toml
run simulate --material yeoh-material.toml
run simulate --material missing/film.toml
run simulate --material VHB4911
run simulate --config /dev/zero
run simulate --out link
run simulate --config fifo
run statics --prestretch 1 --curve fifo
run simulate --duration 1e-4
run simulate --plot --format jpeg
run simulate --plot --steady-window 0s
run plot missing
run plot empty
run simulate --out full/something
run prestress --stress -5kPa
run prestress --stress 1e300
run prestress --prestretch 0.5
run statics --thickness 0
run statics --material missing.toml
run study typo-study.toml
run study mode-study.toml
run study empty-study.toml
run study samples-study.toml
run study range-study.toml
run study end-study.toml
run study top-study.toml
run study paper --preload held
run study paper --out full
run study badvalue-study.toml
run study voltage-study.toml --voltage 3kV
run study huge-study.toml
run study paper --threads 100000
run optimize objective-optimize.toml
run optimize text-optimize.toml
run optimize constraint-optimize.toml
run optimize population-optimize.toml
run optimize range-optimize.toml
run frequency-response --frequency 5Hz
run frequency-response --duration 1s
run frequency-response --points 1000000000
run frequency-response --periods 1
run frequency-response --waveform dc
run simulate --lyapunov maybe
run bifurcation --vary voltag --from 1kV --to 12kV --points 10
run bifurcation --vary material --from 1 --to 2 --points 10
run bifurcation --vary voltage --from 1kV --to 12kV --points 1
run bifurcation --vary voltage --from 5kV --to 5kV --points 10
run bifurcation --vary voltage --from 1kV --to 12kV --points 10 --voltage 3kV
run bifurcation --vary output_step --from 1e-4 --to 2e-4 --points 10
run bifurcation --vary voltage --from 1kV --to 12kV --points 10 --waveform dc
run bifurcation --vary voltage --from 1kV --to 12kV --points 10 --lyapunov off
run bifurcation --vary voltage --from 1kV --to 12kV --points 10 --periods 0
run regime-map --x thickness --x-from 0.2mm --x-to 1mm --x-points 200 --y frequency --y-from 5Hz --y-to 30Hz --y-points 200
run regime-map --x voltage --x-from -1kV --x-to 1kV --x-points 5 --x-scale log --y frequency --y-from 5Hz --y-to 30Hz --y-points 5
run rank bad-cases.csv
run rank renamed-cases.csv
run rank /dev/zero
run rank missing.csv
run rank full/something --weights As=0,Mp=0,Ts=0,lambda_max=0,lambda_min=0
run rank full/something --weights Q=1
run rank full/something --weights As=-1
run rank full/something --weights Mp=inf
run rank full/something --directions As=up
run rank full/something --weight-samples 0
run rank full/something --indicator-noise -0.1
run rank full/something --weight-bounds As=0.5..0.2
run rank full/something --weight-bounds Ass=0.1..0.2
run rank full/something --weight-bounds As=0.6..,Mp=0.6..
run rank full/something --min-margin 2
"$D" study voltage-study.toml --shard 1/2 --out shard1 --quiet >/dev/null 2>&1
"$D" study voltage-study.toml --shard 1/3 --out other1 --quiet >/dev/null 2>&1
run study voltage-study.toml --shard 4/3 --out s4
run study voltage-study.toml --shard 0/3 --out s0
run study voltage-study.toml --shard-from-env --out senv
run study voltage-study.toml --shard 1/2 --plot --out sp
run merge merged shard1
run merge merged shard1 other1
run merge merged shard1 shard1
run merge merged empty
rm -rf "$work"
