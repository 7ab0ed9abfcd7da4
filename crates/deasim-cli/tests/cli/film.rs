//! Whole-film inputs: `film_voltage`, `film_thickness` and `film_length` (2V₀, 2H₀,
//! 2L₀) give, to the bit, what the one-eighth model's keys give, wherever a key is
//! accepted; giving both of a pair is refused, naming both; every record shows both
//! views.

use crate::common::*;

fn files_equal(a: &std::path::Path, b: &std::path::Path, names: &[&str]) {
    for n in names {
        let (x, y) = (
            std::fs::read(a.join(n)).unwrap(),
            std::fs::read(b.join(n)).unwrap(),
        );
        assert!(
            x == y,
            "{n} differs between {} and {}",
            a.display(),
            b.display()
        );
    }
}

#[test]
fn whole_film_flags_give_the_one_eighth_models_run_to_the_bit() {
    let dir = scratch("film-flags");
    let film = deasim(
        &[
            "simulate",
            "--film-voltage",
            "20kV",
            "--film-thickness",
            "2mm",
            "--film-length",
            "80mm",
            "--duration",
            "0.2s",
            "--out",
            "film",
        ],
        &dir,
    );
    assert!(film.status.success(), "{}", stderr(&film));
    let half = deasim(
        &[
            "simulate",
            "--voltage",
            "10kV",
            "--thickness",
            "1mm",
            "--length",
            "40mm",
            "--duration",
            "0.2s",
            "--out",
            "half",
        ],
        &dir,
    );
    assert!(half.status.success(), "{}", stderr(&half));
    files_equal(
        &dir.join("film"),
        &dir.join("half"),
        &["trajectory.csv", "spectrum.csv", "indicators.json"],
    );
    // Both views in the summary and the record.
    let head = stdout(&film);
    assert!(
        head.contains("L0 = 40 mm (film 80 mm square)")
            && head.contains("H0 = 1 mm (film 2 mm thick)")
            && head.contains("V0 = 10 kV (20 kV across the film)"),
        "{head}"
    );
    let json: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.join("film/indicators.json")).unwrap()).unwrap();
    let case = &json["case"];
    assert_eq!(case["voltage_v"], 10000.0);
    assert_eq!(case["film_voltage_v"], 20000.0);
    assert_eq!(case["film_thickness_m"], 0.002);
    assert_eq!(case["film_length_m"], 0.08);
}

#[test]
fn a_case_file_takes_whole_film_keys_and_refuses_both_of_a_pair() {
    let dir = scratch("film-case");
    std::fs::write(
        dir.join("c.toml"),
        "film_voltage = \"8kV\"\nfilm_thickness = \"0.5mm\"\nduration = \"0.05s\"\n",
    )
    .unwrap();
    let a = deasim(&["simulate", "--config", "c.toml", "--out", "a"], &dir);
    assert!(a.status.success(), "{}", stderr(&a));
    let b = deasim(
        &[
            "simulate",
            "--voltage",
            "4kV",
            "--thickness",
            "0.25mm",
            "--duration",
            "0.05s",
            "--out",
            "b",
        ],
        &dir,
    );
    assert!(b.status.success(), "{}", stderr(&b));
    files_equal(&dir.join("a"), &dir.join("b"), &["trajectory.csv"]);
    // A flag overrides the file's value in either spelling (the later setting wins).
    let o = deasim(
        &[
            "simulate",
            "--config",
            "c.toml",
            "--voltage",
            "4kV",
            "--out",
            "x",
        ],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    files_equal(&dir.join("x"), &dir.join("b"), &["trajectory.csv"]);
    // Both keys of a pair in one source are refused, naming both: a file, or flags.
    std::fs::write(
        dir.join("both.toml"),
        "voltage = \"4kV\"\nfilm_voltage = \"8kV\"\n",
    )
    .unwrap();
    let o = deasim(&["simulate", "--config", "both.toml", "--out", "y"], &dir);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(
        e.contains("'film_voltage'") && e.contains("'voltage'") && e.contains("both.toml"),
        "{e}"
    );
    let o = deasim(
        &[
            "simulate",
            "--voltage",
            "4kV",
            "--film-voltage",
            "8kV",
            "--out",
            "y",
        ],
        &dir,
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("film_voltage") && stderr(&o).contains("--voltage"));
    assert!(!dir.join("y").exists());
    // A whole-film value out of range is told in the whole film's terms.
    let o = deasim(&["simulate", "--film-thickness", "1nm"], &dir);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("film_thickness = 1e-9"),
        "{}",
        stderr(&o)
    );
    // A whole-film length must be positive, and the error says which key.
    let o = deasim(&["simulate", "--film-length", "-80mm"], &dir);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("film_length"), "{}", stderr(&o));
}

#[test]
fn a_study_varies_a_whole_film_key_as_its_half() {
    let dir = scratch("film-study");
    let study = |key: &str, values: &str| {
        format!("name = \"v\"\n[baseline]\nduration = \"0.05s\"\n[vary]\n{key} = [{values}]\n")
    };
    std::fs::write(
        dir.join("film.toml"),
        study("film_voltage", "\"4kV\", \"8kV\""),
    )
    .unwrap();
    std::fs::write(dir.join("half.toml"), study("voltage", "\"2kV\", \"4kV\"")).unwrap();
    for s in ["film", "half"] {
        let o = deasim(
            &["study", &format!("{s}.toml"), "--out", s, "--quiet"],
            &dir,
        );
        assert!(o.status.success(), "{}", stderr(&o));
    }
    let rows = |s: &str| -> Vec<Vec<String>> {
        let mut r = csv::Reader::from_path(dir.join(s).join("cases.csv")).unwrap();
        let h = r.headers().unwrap().clone();
        let keep: Vec<usize> = h
            .iter()
            .enumerate()
            .filter(|(_, n)| !matches!(*n, "parameter" | "group" | "value"))
            .map(|(i, _)| i)
            .collect();
        r.records()
            .map(|x| {
                let x = x.unwrap();
                keep.iter().map(|&i| x[i].to_string()).collect()
            })
            .collect()
    };
    // The same cases, indicators and all; only the words the study used differ.
    assert_eq!(rows("film"), rows("half"));
    let mut r = csv::Reader::from_path(dir.join("film/cases.csv")).unwrap();
    let h = r.headers().unwrap().clone();
    let at = |n: &str| h.iter().position(|c| c == n).unwrap();
    let first = r.records().next().unwrap().unwrap();
    assert_eq!(&first[at("film_voltage_v")], "4000.0");
    assert_eq!(&first[at("voltage_v")], "2000.0");
    assert_eq!(&first[at("parameter")], "film_voltage");
    // A flag for the quantity the study varies, in either spelling, is refused.
    let o = deasim(
        &["study", "half.toml", "--film-voltage", "6kV", "--out", "x"],
        &dir,
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("varies voltage"), "{}", stderr(&o));
}

/// The docs' example of physical outputs (docs/units-and-loads.md) is what the command prints.
#[test]
fn the_readme_example_of_physical_outputs_is_what_simulate_prints() {
    let readme = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../docs/units-and-loads.md"
    ))
    .unwrap();
    let start = readme
        .find("$ deasim simulate --film-thickness 2mm --film-voltage 5kV --out out/film")
        .expect("the example is in the docs");
    let block = &readme[start..readme[start..].find("```").unwrap() + start];
    let dir = scratch("film-readme");
    let o = deasim(
        &[
            "simulate",
            "--film-thickness",
            "2mm",
            "--film-voltage",
            "5kV",
            "--out",
            "out/film",
        ],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let printed = stdout(&o);
    let lines: Vec<&str> = block.lines().skip(1).filter(|l| *l != "…").collect();
    assert!(lines.len() >= 5);
    for line in lines {
        assert!(
            printed.contains(line),
            "the docs say\n{line}\nbut simulate printed\n{printed}"
        );
    }
}

/// The docs' loaded examples (a simulation and the shipped optimisation) print
/// what the docs show, wall times aside.
#[test]
fn the_readme_examples_of_a_load_are_what_deasim_prints() {
    let readme = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../docs/units-and-loads.md"
    ))
    .unwrap();
    let examples = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples");
    let dir = scratch("film-readme-load");
    std::fs::create_dir_all(dir.join("examples")).unwrap();
    std::fs::copy(
        format!("{examples}/load_5g_1mm_20hz.toml"),
        dir.join("examples/load_5g_1mm_20hz.toml"),
    )
    .unwrap();
    let wall = |s: &str| {
        s.split(" in ")
            .enumerate()
            .map(|(i, part)| match (i, part.split_once(" s;")) {
                (i, Some((_, rest))) if i > 0 => format!("T s;{rest}"),
                _ => part.to_string(),
            })
            .collect::<Vec<_>>()
            .join(" in ")
    };
    for command in [
        "deasim simulate --load-mass 5g --load-stiffness 1kN/m --out out/loaded",
        "deasim optimize examples/load_5g_1mm_20hz.toml --out out/load",
    ] {
        let start = readme
            .find(&format!("$ {command}\n"))
            .unwrap_or_else(|| panic!("the docs show `{command}`"));
        let block = &readme[start..readme[start..].find("```").unwrap() + start];
        let args: Vec<&str> = command.split_whitespace().skip(1).collect();
        let o = deasim(&args, &dir);
        assert!(o.status.success(), "{command}: {}", stderr(&o));
        let printed = wall(&(stdout(&o) + &stderr(&o)));
        let lines: Vec<&str> = block.lines().skip(1).filter(|l| *l != "…").collect();
        assert!(lines.len() >= 4, "{command}");
        for line in lines {
            assert!(
                printed.contains(&wall(line)),
                "the docs say\n{line}\nbut `{command}` printed\n{printed}"
            );
        }
    }
}

/// A command that varies a key refuses a setting of the same quantity in either
/// spelling (before, `--film-voltage` beside a varied `voltage` was taken and then
/// ignored), and `envelope` takes the whole film's thickness.
#[test]
fn a_varied_key_refuses_its_twin_and_envelope_takes_the_film_thickness() {
    let dir = scratch("film-twins");
    std::fs::write(
        dir.join("p.toml"),
        "[baseline]\nduration = \"0.3s\"\n[optimize]\nobjectives = [\"max steady_amplitude\"]\npopulation = 4\ngenerations = 2\n[vary]\nvoltage = { min = \"1kV\", max = \"8kV\" }\n",
    )
    .unwrap();
    let o = deasim(
        &["optimize", "p.toml", "--film-voltage", "5kV", "--out", "o"],
        &dir,
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("the problem varies voltage"),
        "{}",
        stderr(&o)
    );
    assert!(!dir.join("o").exists());
    let o = deasim(
        &[
            "bifurcation",
            "--vary",
            "voltage",
            "--from",
            "1kV",
            "--to",
            "2kV",
            "--points",
            "2",
            "--film-voltage",
            "5kV",
            "--out",
            "b",
        ],
        &dir,
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("remove --film-voltage 5kV"),
        "{}",
        stderr(&o)
    );
    for (flag, value, out) in [
        ("--film-thickness", "2mm", "e1"),
        ("--thickness", "1mm", "e2"),
    ] {
        let o = deasim(
            &["envelope", flag, value, "--points", "3", "--out", out],
            &dir,
        );
        assert!(o.status.success(), "{}", stderr(&o));
    }
    files_equal(
        &dir.join("e1"),
        &dir.join("e2"),
        &["envelope.csv", "envelope.json"],
    );
}
