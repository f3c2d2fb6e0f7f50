//! A generated catalogue: `n` parts drawn from the parametric shapes with the project's seeded
//! generator ([`regrasp_query::rng::SplitMix64`]), written as a manifest (`assets --generate N
//! --seed S --out DIR`: `DIR/manifest.toml` and `DIR/meshes/<name>.stl`).
//!
//! Every part is sized for the Robotiq 2F-85 (stroke 0–85 mm, pads 22 x 37.5 mm): the width it is
//! meant to be gripped across ([`grip_width`]) lies in [`GRIP_RANGE`], and no part is longer
//! than [`MAX_EXTENT`] mm; round parts get 24 to 48 segments, so every mesh is a few hundred
//! triangles and builds fast. Dimensions are rounded to 0.1 mm, as a drawing would give them.
//!
//! Deterministic: the same `n` and seed give the same manifest text, byte for byte, and the same
//! meshes; the parts of `n` are the first `n` of any larger count with that seed.

use super::shapes::{
    BracketShape, CrossShape, ElShape, HexNutShape, LidShape, ScrewShape, ShaftStep, Shape,
    StarShape, SteppedShaftShape, TeeShape, TubeShape, WasherShape, WedgeShape,
};
use regrasp_query::rng::SplitMix64;
use std::fmt::Write as _;

/// The widths, mm, a generated part is meant to be gripped across: above the 2F-85's fingertip
/// margin and 13 mm short of its 85 mm stroke, so the jaws still open around it.
pub const GRIP_RANGE: (f64, f64) = (6.0, 72.0);

/// The longest a generated part is along any axis, mm.
pub const MAX_EXTENT: f64 = 130.0;

/// The segment counts of the round parts' rings.
pub const SEGMENTS: [u32; 4] = [24, 32, 40, 48];

/// The most parts one call generates (the names have room for five digits).
pub const MAX_PARTS: usize = 99_999;

/// One generated part: its name (`<kind>_<index>`) and its shape.
#[derive(Clone, Debug, PartialEq)]
pub struct GeneratedPart {
    /// The part's name, `<kind>_<index, 3 digits or more>`.
    pub name: String,
    /// The shape, its dimensions rounded to 0.1 mm.
    pub shape: Shape,
}

/// The kinds drawn, in the order the index picks them (part `i` is of kind `KINDS[i % 12]`), so
/// every kind is as common as the others in any catalogue of 12 parts or more.
pub const KINDS: [&str; 12] = [
    "hex_nut",
    "washer",
    "tube",
    "bracket",
    "stepped_shaft",
    "wedge",
    "el",
    "tee",
    "cross",
    "star",
    "lid",
    "screw",
];

/// A length rounded to 0.1 mm.
fn r1(x: f64) -> f64 {
    (x * 10.0).round() / 10.0
}

/// A uniform length in [lo, hi), rounded to 0.1 mm.
fn len(rng: &mut SplitMix64, lo: f64, hi: f64) -> f64 {
    r1(rng.uniform(lo, hi))
}

/// One of [`SEGMENTS`].
fn segments(rng: &mut SplitMix64) -> u32 {
    SEGMENTS[rng.below(SEGMENTS.len())]
}

/// The `n` parts of the catalogue of `seed`. Each part has its own stream (the seed mixed with
/// its index), so part `i` does not depend on `n`.
///
/// Panics when `n` exceeds [`MAX_PARTS`] (the caller checks it as a usage error).
pub fn generate_parts(n: usize, seed: u64) -> Vec<GeneratedPart> {
    assert!(n <= MAX_PARTS, "{n} parts: at most {MAX_PARTS}");
    (0..n)
        .map(|i| {
            let mut mix = SplitMix64::new(seed ^ (i as u64).wrapping_mul(0xD1B5_4A32_D192_ED03));
            let mut rng = SplitMix64::new(mix.next_u64());
            let kind = KINDS[i % KINDS.len()];
            GeneratedPart {
                name: format!("{kind}_{i:03}"),
                shape: draw(kind, &mut rng),
            }
        })
        .collect()
}

/// A shape of `kind` with dimensions drawn from `rng`, inside the gripper's range.
fn draw(kind: &str, rng: &mut SplitMix64) -> Shape {
    match kind {
        "hex_nut" => {
            // M6 (10 mm across flats) to M30 (46 mm); across corners at most 53 mm.
            let across_flats = len(rng, 10.0, 46.0);
            Shape::HexNut(HexNutShape {
                across_flats,
                thickness: r1((across_flats * rng.uniform(0.45, 0.8)).max(6.0)),
                bore: r1(across_flats * rng.uniform(0.55, 0.68)),
                segments: segments(rng),
            })
        }
        "washer" => {
            let outside_diameter = len(rng, 20.0, 60.0);
            Shape::Washer(WasherShape {
                outside_diameter,
                inside_diameter: r1(outside_diameter * rng.uniform(0.4, 0.6)),
                thickness: len(rng, 3.0, 8.0),
                segments: segments(rng),
            })
        }
        "tube" => {
            let outside_diameter = len(rng, 14.0, 60.0);
            Shape::Tube(TubeShape {
                outside_diameter,
                wall: r1((outside_diameter * rng.uniform(0.06, 0.15)).max(1.5)),
                length: len(rng, 30.0, 100.0),
                segments: segments(rng),
            })
        }
        "bracket" => Shape::Bracket(BracketShape {
            leg_x: len(rng, 35.0, 80.0),
            leg_y: len(rng, 25.0, 60.0),
            plate: len(rng, 2.5, 6.0),
            width: len(rng, 15.0, 50.0),
        }),
        "stepped_shaft" => {
            let count = 2 + rng.below(3);
            let mut steps: Vec<ShaftStep> = Vec::with_capacity(count);
            for _ in 0..count {
                let mut diameter = len(rng, 10.0, 45.0);
                if let Some(last) = steps.last() {
                    // Neighbouring sections differ by 3 mm or more (equal ones would be one).
                    if (diameter - last.diameter).abs() < 3.0 {
                        diameter = r1(if last.diameter > 27.0 {
                            last.diameter - 5.0
                        } else {
                            last.diameter + 5.0
                        });
                    }
                }
                steps.push(ShaftStep {
                    diameter,
                    length: len(rng, 12.0, 110.0 / count as f64),
                });
            }
            Shape::SteppedShaft(SteppedShaftShape {
                steps,
                segments: segments(rng),
            })
        }
        "wedge" => Shape::Wedge(WedgeShape {
            length: len(rng, 45.0, 100.0),
            height: len(rng, 15.0, 40.0),
            width: len(rng, 15.0, 60.0),
        }),
        "el" => {
            let width = len(rng, 8.0, 20.0);
            Shape::El(ElShape {
                long_leg: len(rng, 50.0, 100.0),
                short_leg: r1(width + rng.uniform(20.0, 45.0)),
                width,
                thickness: len(rng, 8.0, 30.0),
            })
        }
        "tee" => {
            let stem_width = len(rng, 8.0, 20.0);
            Shape::Tee(TeeShape {
                bar_length: r1(stem_width + rng.uniform(30.0, 70.0)),
                bar_width: len(rng, 8.0, 20.0),
                stem_length: len(rng, 20.0, 60.0),
                stem_width,
                thickness: len(rng, 8.0, 30.0),
            })
        }
        "cross" => {
            let width = len(rng, 8.0, 20.0);
            Shape::Cross(CrossShape {
                span: r1(width + rng.uniform(30.0, 80.0)),
                width,
                thickness: len(rng, 8.0, 30.0),
            })
        }
        "star" => {
            let arms = 3 + rng.below(4) as u32;
            let arm_width = len(rng, 8.0, 18.0);
            let corner = arm_width / 2.0 / (std::f64::consts::PI / arms as f64).tan();
            let arm_length = r1(corner + rng.uniform(20.0, 45.0));
            // Half of the stars are webbed between their arms (a stub of their free length).
            let stub = (rng.below(2) == 1).then(|| r1((arm_length - corner) * 0.5));
            Shape::Star(StarShape {
                arms,
                arm_width,
                arm_length,
                stub,
                thickness: len(rng, 8.0, 30.0),
            })
        }
        "lid" => {
            let disc_diameter = len(rng, 40.0, 70.0);
            Shape::Lid(LidShape {
                disc_diameter,
                disc_thickness: len(rng, 4.0, 10.0),
                knob_diameter: r1(disc_diameter * rng.uniform(0.25, 0.5)),
                knob_height: len(rng, 8.0, 25.0),
                segments: segments(rng),
            })
        }
        "screw" => {
            let head_across_flats = len(rng, 10.0, 30.0);
            Shape::Screw(ScrewShape {
                head_across_flats,
                head_height: r1(head_across_flats * rng.uniform(0.5, 0.75)),
                shank_diameter: r1(head_across_flats * rng.uniform(0.45, 0.7)),
                shank_length: len(rng, 20.0, 90.0),
                segments: segments(rng),
            })
        }
        other => unreachable!("`{other}` is not one of KINDS"),
    }
}

/// The width, mm, the part is meant to be gripped across: the flats of a nut, the outside of a
/// washer, tube or lid, the widest section of a shaft (every section is narrower), the width of
/// a bracket or wedge, the thickness of an extruded profile, the flats of a screw's head.
pub fn grip_width(shape: &Shape) -> f64 {
    match shape {
        Shape::HexNut(s) => s.across_flats,
        Shape::Washer(s) => s.outside_diameter,
        Shape::Tube(s) => s.outside_diameter,
        Shape::Bracket(s) => s.width,
        Shape::SteppedShaft(s) => s.steps.iter().map(|t| t.diameter).fold(0.0, f64::max),
        Shape::Wedge(s) => s.width,
        Shape::El(s) => s.thickness,
        Shape::Tee(s) => s.thickness,
        Shape::Cross(s) => s.thickness,
        Shape::Star(s) => s.thickness,
        Shape::Lid(s) => s.disc_diameter,
        Shape::Screw(s) => s.head_across_flats,
    }
}

/// The manifest text of `parts`, their meshes at `<mesh_dir>/<name>.stl` (relative to the
/// manifest's folder), in millimetres. `header` becomes the opening comment (one `# ` line each).
pub fn manifest_text(parts: &[GeneratedPart], mesh_dir: &str, header: &[String]) -> String {
    let mut out = String::new();
    for line in header {
        let _ = writeln!(out, "# {line}");
    }
    for part in parts {
        let _ = writeln!(out, "\n[[object]]");
        let _ = writeln!(out, "name = \"{}\"", part.name);
        let _ = writeln!(out, "mesh = \"{mesh_dir}/{}.stl\"", part.name);
        let _ = writeln!(out, "unit = \"mm\"");
        let _ = writeln!(out, "[object.shape]");
        let _ = writeln!(out, "kind = \"{}\"", part.shape.kind());
        for (key, value) in fields(&part.shape) {
            let _ = writeln!(out, "{key} = {value}");
        }
    }
    out
}

/// A length as TOML: always with its decimal point (`12.0`), so it reads back as a float.
fn num(x: f64) -> String {
    format!("{x:.1}")
}

/// The shape table's fields after `kind`, as TOML values.
fn fields(shape: &Shape) -> Vec<(&'static str, String)> {
    match shape {
        Shape::HexNut(s) => vec![
            ("across_flats", num(s.across_flats)),
            ("thickness", num(s.thickness)),
            ("bore", num(s.bore)),
            ("segments", s.segments.to_string()),
        ],
        Shape::Washer(s) => vec![
            ("outside_diameter", num(s.outside_diameter)),
            ("inside_diameter", num(s.inside_diameter)),
            ("thickness", num(s.thickness)),
            ("segments", s.segments.to_string()),
        ],
        Shape::Tube(s) => vec![
            ("outside_diameter", num(s.outside_diameter)),
            ("wall", num(s.wall)),
            ("length", num(s.length)),
            ("segments", s.segments.to_string()),
        ],
        Shape::Bracket(s) => vec![
            ("leg_x", num(s.leg_x)),
            ("leg_y", num(s.leg_y)),
            ("plate", num(s.plate)),
            ("width", num(s.width)),
        ],
        Shape::SteppedShaft(s) => {
            let steps: Vec<String> = s
                .steps
                .iter()
                .map(|t| {
                    format!(
                        "{{ diameter = {}, length = {} }}",
                        num(t.diameter),
                        num(t.length)
                    )
                })
                .collect();
            vec![
                ("steps", format!("[{}]", steps.join(", "))),
                ("segments", s.segments.to_string()),
            ]
        }
        Shape::Wedge(s) => vec![
            ("length", num(s.length)),
            ("height", num(s.height)),
            ("width", num(s.width)),
        ],
        Shape::El(s) => vec![
            ("long_leg", num(s.long_leg)),
            ("short_leg", num(s.short_leg)),
            ("width", num(s.width)),
            ("thickness", num(s.thickness)),
        ],
        Shape::Tee(s) => vec![
            ("bar_length", num(s.bar_length)),
            ("bar_width", num(s.bar_width)),
            ("stem_length", num(s.stem_length)),
            ("stem_width", num(s.stem_width)),
            ("thickness", num(s.thickness)),
        ],
        Shape::Cross(s) => vec![
            ("span", num(s.span)),
            ("width", num(s.width)),
            ("thickness", num(s.thickness)),
        ],
        Shape::Star(s) => {
            let mut v = vec![
                ("arms", s.arms.to_string()),
                ("arm_width", num(s.arm_width)),
                ("arm_length", num(s.arm_length)),
            ];
            if let Some(stub) = s.stub {
                v.push(("stub", num(stub)));
            }
            v.push(("thickness", num(s.thickness)));
            v
        }
        Shape::Lid(s) => vec![
            ("disc_diameter", num(s.disc_diameter)),
            ("disc_thickness", num(s.disc_thickness)),
            ("knob_diameter", num(s.knob_diameter)),
            ("knob_height", num(s.knob_height)),
            ("segments", s.segments.to_string()),
        ],
        Shape::Screw(s) => vec![
            ("head_across_flats", num(s.head_across_flats)),
            ("head_height", num(s.head_height)),
            ("shank_diameter", num(s.shank_diameter)),
            ("shank_length", num(s.shank_length)),
            ("segments", s.segments.to_string()),
        ],
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::assets::Manifest;
    use std::path::Path;

    fn manifest(n: usize, seed: u64) -> String {
        manifest_text(&generate_parts(n, seed), "meshes", &["test".to_string()])
    }

    #[test]
    fn the_same_seed_gives_the_same_manifest_and_another_seed_another() {
        assert_eq!(manifest(120, 7), manifest(120, 7));
        assert_ne!(manifest(120, 7), manifest(120, 8));
        // Part i does not depend on how many are drawn.
        assert_eq!(generate_parts(30, 7)[..], generate_parts(120, 7)[..30]);
    }

    #[test]
    fn every_part_reads_back_builds_and_fits_the_gripper() {
        let n = 240;
        let text = manifest(n, 3);
        let m = Manifest::parse(Path::new("cat/manifest.toml"), &text).unwrap();
        assert_eq!(m.objects().len(), n);
        let parts = generate_parts(n, 3);
        for (entry, part) in m.objects().iter().zip(&parts) {
            let shape = entry.shape.as_ref().unwrap();
            // The text holds the drawn values exactly (they are rounded to 0.1 mm).
            assert_eq!(shape, &part.shape, "{}", entry.name);
            let w = grip_width(shape);
            assert!(
                w >= GRIP_RANGE.0 && w <= GRIP_RANGE.1,
                "{}: grip width {w} mm outside {GRIP_RANGE:?}",
                entry.name
            );
            let mesh = shape.build().unwrap();
            let checked = crate::mesh::validate(mesh).unwrap();
            assert!(!checked.flipped, "{}", entry.name);
            let (lo, hi) = checked.mesh.aabb();
            let size = (hi - lo) * 1e3;
            let (min, max) = (size.min(), size.max());
            assert!(
                max <= MAX_EXTENT && (2.0..=85.0).contains(&min),
                "{}: bounding box {size:?} mm",
                entry.name
            );
            assert!(
                checked.mesh.triangles.len() <= 1000,
                "{}: {} triangles",
                entry.name,
                checked.mesh.triangles.len()
            );
            if let Some(s) = shape_segments(shape) {
                assert!(SEGMENTS.contains(&s), "{}: {s} segments", entry.name);
            }
        }
        // Every kind is drawn.
        for kind in KINDS {
            assert!(parts.iter().any(|p| p.shape.kind() == kind), "{kind}");
        }
    }

    fn shape_segments(shape: &Shape) -> Option<u32> {
        match shape {
            Shape::HexNut(s) => Some(s.segments),
            Shape::Washer(s) => Some(s.segments),
            Shape::Tube(s) => Some(s.segments),
            Shape::SteppedShaft(s) => Some(s.segments),
            Shape::Lid(s) => Some(s.segments),
            Shape::Screw(s) => Some(s.segments),
            _ => None,
        }
    }
}
