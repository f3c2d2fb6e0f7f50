//! The figures of the report, from the study's rows.

use super::super::plot::charts::{grouped_bars_ci, heat_maps, line_chart_ci, Panel, Series};
use super::super::plot::{Colour, Figure};
use super::super::stats::{grid_success, wilson, Tally};
use super::super::study::{gripper_set, Study};
use super::{k_label, Tallies};
use regrasp_query::support::SupportSet;

/// The colour of a support set in every figure (the paper: red plane, green gripper).
pub fn set_colour(set: SupportSet) -> Colour {
    match set.name().as_str() {
        "plane" => Colour(214, 39, 40),
        "plane+pin" => Colour(31, 119, 180),
        "plane+gripper" => Colour(44, 160, 44),
        _ => Colour(148, 103, 189),
    }
}

/// A distinct colour per object.
fn object_colour(i: usize) -> Colour {
    const C: [Colour; 10] = [
        Colour(31, 119, 180),
        Colour(255, 127, 14),
        Colour(44, 160, 44),
        Colour(214, 39, 40),
        Colour(148, 103, 189),
        Colour(140, 86, 75),
        Colour(227, 119, 194),
        Colour(127, 127, 127),
        Colour(188, 189, 34),
        Colour(23, 190, 207),
    ];
    C[i % C.len()]
}

fn success(t: &Tallies, object: &str, set: SupportSet, k: u32) -> f64 {
    t.get(&(object.to_string(), set.name(), k))
        .map_or(f64::NAN, Tally::success)
}

/// The object whose heat maps are drawn: the one with the lowest mean success over the support
/// sets at the default k (where failures are most visible); ties by name.
pub fn heat_map_object(study: &Study, t: &Tallies) -> Option<String> {
    let mean = |o: &str| {
        SupportSet::PAPER
            .iter()
            .map(|s| success(t, o, *s, study.options.k))
            .sum::<f64>()
            / 4.0
    };
    study
        .objects
        .iter()
        .min_by(|a, b| mean(a).total_cmp(&mean(b)).then(a.cmp(b)))
        .cloned()
}

/// (success rate, Wilson interval) of a support set at k over `objects` together (NaN without
/// trials).
fn pooled(t: &Tallies, objects: &[String], set: &str, k: u32) -> (f64, (f64, f64)) {
    let (f, n) = objects
        .iter()
        .filter_map(|o| t.get(&(o.clone(), set.to_string(), k)))
        .fold((0u64, 0u64), |(f, n), x| {
            (f + x.found as u64, n + x.trials as u64)
        });
    if n == 0 {
        (f64::NAN, (f64::NAN, f64::NAN))
    } else {
        (f as f64 / n as f64, wilson(f, n))
    }
}

/// (file stem, figure) of every figure: success per object and support set with Wilson error
/// bars (the shape of the paper's Fig. 7), success against k with them, and the heat maps.
pub fn figures(study: &Study, t: &Tallies) -> Vec<(String, Figure)> {
    let k = study.options.k;
    let mut out = Vec::new();
    let mut categories = study.objects.clone();
    categories.push("all objects".into());
    let at = |o: &str, s: SupportSet, kk: u32| -> (f64, (f64, f64)) {
        if o == "all objects" {
            return pooled(t, &study.objects, &s.name(), kk);
        }
        t.get(&(o.to_string(), s.name(), kk))
            .map_or((f64::NAN, (f64::NAN, f64::NAN)), |x| {
                (x.success(), x.interval())
            })
    };
    let series: Vec<Series> = SupportSet::PAPER
        .iter()
        .map(|&s| Series {
            name: s.name(),
            values: categories.iter().map(|o| at(o, s, k).0).collect(),
            colour: set_colour(s),
            width: 1.0,
        })
        .collect();
    let intervals: Vec<Vec<(f64, f64)>> = SupportSet::PAPER
        .iter()
        .map(|&s| categories.iter().map(|o| at(o, s, k).1).collect())
        .collect();
    let title = format!(
        "Success rate per object and support set (k = {k}, {} trials each; 95 % Wilson intervals)",
        study.grid.nx * study.grid.ny * study.options.trials
    );
    out.push((
        "success_by_support".to_string(),
        grouped_bars_ci(&title, &categories, &series, &intervals, "success rate"),
    ));
    if !study.ks.is_empty() {
        let ks = super::timing::sweep_order(study);
        let labels: Vec<String> = ks.iter().map(|&k| k_label(k)).collect();
        let mut lines: Vec<Series> = study
            .objects
            .iter()
            .enumerate()
            .map(|(i, o)| Series {
                name: o.clone(),
                values: ks.iter().map(|&k| at(o, gripper_set(), k).0).collect(),
                colour: object_colour(i),
                width: 1.5,
            })
            .collect();
        let mut intervals: Vec<Vec<(f64, f64)>> = study
            .objects
            .iter()
            .map(|o| ks.iter().map(|&k| at(o, gripper_set(), k).1).collect())
            .collect();
        lines.push(Series {
            name: "all objects".into(),
            values: ks
                .iter()
                .map(|&k| at("all objects", gripper_set(), k).0)
                .collect(),
            colour: Colour::BLACK,
            width: 3.0,
        });
        intervals.push(
            ks.iter()
                .map(|&k| at("all objects", gripper_set(), k).1)
                .collect(),
        );
        out.push((
            "success_vs_k".to_string(),
            line_chart_ci(
                "Success rate against k, support set plane+gripper (95 % Wilson intervals)",
                &labels,
                &lines,
                &intervals,
                "k (number of grasp clusters; all = before clustering)",
                "success rate",
            ),
        ));
    }
    if let Some(object) = heat_map_object(study, t) {
        let (nx, ny) = (study.grid.nx, study.grid.ny);
        let panels: Vec<Panel> = SupportSet::PAPER
            .iter()
            .map(|&s| {
                let key = (object.clone(), s.name(), k);
                Panel {
                    title: format!("{} ({:.0} %)", s.name(), 100.0 * success(t, &object, s, k)),
                    shares: grid_success(&study.rows, &key, nx, ny),
                }
            })
            .collect();
        let title = format!("Where tasks of `{object}` fail: success per grid square (k = {k})");
        let note = format!(
            "top view: world x up, y left; {} trials per square",
            study.options.trials
        );
        out.push((
            format!("success_grid_{object}"),
            heat_maps(&title, &panels, nx as usize, ny as usize, &note),
        ));
    }
    out
}
