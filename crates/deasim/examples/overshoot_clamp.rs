//! How much the clamp of the overshoot at 0 matters: the paper study ranked with
//! Mp = max(0, (A_max − As)/As) (what deasim reports and ranks) and with the signed
//! value, in both preload modes.
//!
//! `cargo run --release -p deasim --example overshoot_clamp`

use deasim::design::ranking::{rank, DesignSettings, Row};
use deasim::design::study::{self, Study};
use deasim::physics::model::Preload;
fn main() {
    for preload in [Preload::DeadLoad, Preload::Released] {
        let s = Study::paper(preload);
        let plan = s.plan().unwrap();
        let outs = study::run(&plan, 2, &|_| false, &|_| ()).unwrap();
        let negative = outs
            .iter()
            .filter(|o| o.planned.modulator.is_none() && o.planned.group != "fig2")
            .filter_map(|o| {
                o.simulation
                    .as_ref()?
                    .indicators
                    .as_ref()?
                    .overshoot_signed_percent
            })
            .filter(|m| *m < 0.0)
            .count();
        println!(
            "{preload:?}: {negative} cases of the main space have A_max < As (Mp clamped to 0)"
        );
        for signed in [false, true] {
            let rows: Vec<Row> = outs
                .iter()
                .filter(|o| {
                    o.planned.parameter.is_some()
                        && o.planned.group != "fig2"
                        && o.planned.modulator.is_none()
                })
                .map(|o| {
                    let sim = o.simulation.as_ref();
                    let i = sim.and_then(|s| s.indicators.as_ref());
                    Row {
                        id: o.planned.id,
                        group: o.planned.parameter.clone().unwrap(),
                        label: o.planned.label.clone(),
                        ok: o.status == "ok",
                        values: [
                            i.map(|i| i.steady_amplitude),
                            i.and_then(|i| {
                                if signed {
                                    i.overshoot_signed_percent
                                } else {
                                    i.overshoot_percent
                                }
                            }),
                            i.and_then(|i| i.settling_time),
                            i.map(|i| i.lambda_max),
                            i.map(|i| i.lambda_min),
                        ],
                    }
                })
                .collect();
            let r = rank(&rows, &DesignSettings::default()).unwrap();
            let best: Vec<String> = r
                .best_per_group
                .iter()
                .map(|b| format!("{}={}", b.group, b.label))
                .collect();
            let inf: Vec<String> = r.influence.iter().map(|i| i.group.clone()).collect();
            println!("{preload:?} signed={signed}: best {best:?}; influence {inf:?}");
        }
    }
}
