//! Tests of the manifest parser, the STL writer and the generator.

use super::manifest::{Manifest, ManifestError};
use super::stl::{encode_stl, header};
use super::{generate, select, AssetError};
use crate::mesh::Unit;
use std::path::{Path, PathBuf};

fn committed() -> Manifest {
    Manifest::from_file(&PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../assets/objects.toml"))
        .unwrap()
}

fn catalogue() -> Manifest {
    Manifest::from_file(&PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../assets/catalogue.toml"))
        .unwrap()
}

const USER_PART: &str = r#"
[[object]]
name = "bracket_2"
mesh = "parts/bracket.obj"
unit = "m"
"#;

fn parse(text: &str) -> Result<Manifest, ManifestError> {
    Manifest::parse(Path::new("cfg/objects.toml"), text)
}

/// The message of a refused manifest, which must name the file.
fn refused(text: &str) -> String {
    let msg = parse(text).unwrap_err().to_string();
    assert!(msg.starts_with("cfg/objects.toml: "), "{msg}");
    msg
}

#[test]
fn the_committed_manifest_lists_the_eight_objects_in_millimetres() {
    let m = committed();
    let names: Vec<&str> = m.objects().iter().map(|o| o.name.as_str()).collect();
    assert_eq!(
        names,
        ["el", "tmodel", "cross", "3t", "3ts", "3t2s", "1t1p", "screw"]
    );
    for o in m.objects() {
        assert_eq!(o.unit, Unit::Millimetre, "{}", o.name);
        assert_eq!(o.mesh, PathBuf::from(format!("objects/{}.stl", o.name)));
        assert!(o
            .mesh_path
            .ends_with(format!("assets/objects/{}.stl", o.name)));
        assert!(o.shape.is_some(), "{}", o.name);
    }
    assert_eq!(select(&m, None).unwrap().len(), 8);
}

#[test]
fn the_committed_catalogue_lists_its_parts_in_millimetres_under_catalogue() {
    let m = catalogue();
    let kinds: Vec<(&str, &str)> = m
        .objects()
        .iter()
        .map(|o| (o.name.as_str(), o.shape.as_ref().unwrap().kind()))
        .collect();
    assert_eq!(
        kinds,
        [
            ("nut_m16", "hex_nut"),
            ("washer_m16", "washer"),
            ("tube_40x2", "tube"),
            ("angle_bracket", "bracket"),
            ("stepped_shaft", "stepped_shaft"),
            ("door_wedge", "wedge"),
        ]
    );
    for o in m.objects() {
        assert_eq!(o.unit, Unit::Millimetre, "{}", o.name);
        assert_eq!(o.mesh, PathBuf::from(format!("catalogue/{}.stl", o.name)));
        assert!(o
            .mesh_path
            .ends_with(format!("assets/catalogue/{}.stl", o.name)));
        // No name of the paper's eight: both sets can share one data folder.
        assert!(committed().get(&o.name).is_none(), "{}", o.name);
    }
    assert_eq!(select(&m, None).unwrap().len(), 6);
}

#[test]
fn a_user_part_needs_no_shape_and_is_not_generated() {
    let m = parse(USER_PART).unwrap();
    let o = &m.objects()[0];
    assert_eq!(
        (o.name.as_str(), o.unit, o.shape.is_none()),
        ("bracket_2", Unit::Metre, true)
    );
    assert_eq!(o.mesh_path, PathBuf::from("cfg/parts/bracket.obj"));
    assert!(select(&m, None).unwrap().is_empty());
    assert!(matches!(
        select(&m, Some("bracket_2")),
        Err(AssetError::NoShape { .. })
    ));
    assert!(matches!(
        select(&m, Some("nut")),
        Err(AssetError::UnknownObject { .. })
    ));
}

#[test]
fn errors_name_the_entry_and_the_field() {
    let el = |extra: &str, width: &str| {
        format!(
            "[[object]]\nname = \"el\"\nmesh = \"el.stl\"\nunit = \"mm\"\n{extra}\n[object.shape]\nkind = \"el\"\n\
             long_leg = 100.0\nshort_leg = 70.0\nwidth = {width}\nthickness = 30.0\n"
        )
    };
    assert!(parse(&el("", "30.0")).is_ok());
    let msg = refused(&el("", "-3.0"));
    assert!(
        msg.contains("object[0] `el`: field `shape.width` = -3"),
        "{msg}"
    );
    let msg = refused(&el("", "70.0"));
    assert!(
        msg.contains("field `shape.width` = 70: must be below both leg lengths"),
        "{msg}"
    );
    let msg = refused(&el("", "nan"));
    assert!(msg.contains("`shape.width` = NaN"), "{msg}");
    let msg = refused(&el("colour = \"red\"", "30.0"));
    assert!(
        msg.contains("object[0] `el`") && msg.contains("colour"),
        "{msg}"
    );

    let msg = refused(&format!("{}{}", USER_PART, USER_PART));
    assert!(
        msg.contains("object[1] `bracket_2`: field `name`") && msg.contains("object[0]"),
        "{msg}"
    );
    let msg = refused(&USER_PART.replace("bracket_2", "Bracket 2"));
    assert!(msg.contains("field `name` = \"Bracket 2\""), "{msg}");
    let msg = refused(&USER_PART.replace("\"m\"", "\"ft\""));
    assert!(
        msg.contains("object[0] `bracket_2`: field `unit` = \"ft\""),
        "{msg}"
    );
    let msg = refused(&USER_PART.replace("unit = \"m\"\n", ""));
    assert!(
        msg.contains("object[0] `bracket_2`") && msg.contains("`unit`"),
        "{msg}"
    );
    let msg = refused(&format!("{USER_PART}[object.shape]\nkind = \"cube\"\n"));
    assert!(
        msg.contains("object[0] `bracket_2`: [object.shape]: ") && msg.contains("cube"),
        "{msg}"
    );
    let msg = refused(&el("", "30.0").replace("el.stl", "el.obj"));
    assert!(msg.contains("field `mesh`"), "{msg}");

    assert!(refused("").contains("no [[object]] entries"));
    assert!(refused("[[objects]]\nname = \"x\"\n").contains("objects"));
    assert!(refused("[[object]\n").contains("cfg/objects.toml"));
    let missing = Manifest::from_file(Path::new("/nonexistent/objects.toml")).unwrap_err();
    assert!(matches!(missing, ManifestError::Io { .. }), "{missing}");
}

#[test]
fn the_header_is_fixed_text_that_is_not_ascii_stl() {
    let h = header("el", Unit::Millimetre);
    assert_eq!(h.len(), 80);
    assert!(h.starts_with(b"regrasp asset el (binary STL, mm)"));
    assert!(h[34..].iter().all(|&c| c == b' '));
    assert_eq!(header("é", Unit::Metre)[14..16], *b"??");
}

#[test]
fn stl_round_trips_through_stl_io_with_the_same_triangles() {
    let (paper, parts) = (committed(), catalogue());
    for o in paper.objects().iter().chain(parts.objects()) {
        let mesh = o.shape.as_ref().unwrap().build().unwrap();
        let bytes = encode_stl(&mesh, o.unit, &o.name).unwrap();
        assert_eq!(bytes.len(), 84 + 50 * mesh.triangles.len());
        let read = stl_io::read_stl(&mut std::io::Cursor::new(&bytes)).unwrap();
        read.validate().unwrap();
        // stl_io welds by exact f32 bits: the same vertex count means every shared vertex was
        // written with identical bits and no two distinct vertices collapsed.
        assert_eq!(read.vertices.len(), mesh.vertices.len(), "{}", o.name);
        assert_eq!(read.faces.len(), mesh.triangles.len());
        for (t, face) in read.faces.iter().enumerate() {
            let corners = mesh.corners(t);
            for (k, &v) in face.vertices.iter().enumerate() {
                let want = corners[k].coords * 1e3;
                let got = read.vertices[v].0;
                for c in 0..3 {
                    assert_eq!(got[c], want[c] as f32, "{} triangle {t}", o.name);
                }
            }
            let n = mesh.normal(t);
            let got = face.normal.0;
            assert!(
                (0..3).all(|c| (got[c] as f64 - n[c]).abs() < 1e-6),
                "{} normal {t}",
                o.name
            );
        }
    }
}

#[test]
fn generating_twice_writes_identical_bytes_that_the_loader_reads_back() {
    for (committed, folder, count) in [(committed(), "objects", 8), (catalogue(), "catalogue", 6)] {
        generate_twice(&committed, folder, count);
    }
}

/// Generates every part of `committed`, copied into a temporary folder, twice, and checks both
/// runs write the same bytes into `folder`, which then holds `count` STL files and nothing else.
fn generate_twice(committed: &Manifest, folder: &str, count: usize) {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(committed.path()).unwrap();
    let m = Manifest::parse(
        &dir.path().join(committed.path().file_name().unwrap()),
        &text,
    )
    .unwrap();
    for entry in select(&m, None).unwrap() {
        let first = generate(entry).unwrap();
        let a = std::fs::read(&first.path).unwrap();
        let second = generate(entry).unwrap();
        assert_eq!(first, second);
        assert_eq!(a, std::fs::read(&second.path).unwrap(), "{}", entry.name);
        let loaded = crate::mesh::load_mesh(&first.path, entry.unit).unwrap();
        assert!(!loaded.flipped);
        assert_eq!(loaded.mesh.triangles.len(), first.triangles);
        assert!(
            (loaded.mass.volume - first.volume).abs() < 1e-6 * first.volume,
            "{}",
            entry.name
        );
    }
    // Only the parts' files: the temporary files were renamed away.
    let mut files: Vec<String> = std::fs::read_dir(dir.path().join(folder))
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    files.sort();
    assert_eq!(files.len(), count, "{files:?}");
    assert_eq!(
        std::fs::read_dir(dir.path()).unwrap().count(),
        1,
        "only {folder}/ was written"
    );
    assert!(files
        .iter()
        .all(|f| f.ends_with(".stl") && !f.starts_with('.')));
}

#[test]
fn generating_identical_bytes_leaves_the_file_and_its_time_alone() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(committed().path()).unwrap();
    let m = Manifest::parse(&dir.path().join("objects.toml"), &text).unwrap();
    let entry = select(&m, Some("el")).unwrap()[0];
    let first = generate(entry).unwrap();
    let old = std::time::SystemTime::UNIX_EPOCH + std::time::Duration::from_secs(1_000_000_000);
    std::fs::File::options()
        .write(true)
        .open(&first.path)
        .unwrap()
        .set_modified(old)
        .unwrap();
    generate(entry).unwrap();
    assert_eq!(
        std::fs::metadata(&first.path).unwrap().modified().unwrap(),
        old,
        "rewritten though unchanged"
    );
    // Different bytes are written.
    std::fs::write(&first.path, b"solid stale").unwrap();
    generate(entry).unwrap();
    assert_ne!(
        std::fs::metadata(&first.path).unwrap().modified().unwrap(),
        old
    );
    assert_ne!(std::fs::read(&first.path).unwrap(), b"solid stale");
}

#[test]
fn a_density_per_object_is_read_and_a_bad_one_is_refused_naming_the_field_and_value() {
    let m = parse("[[object]]\nname = \"a\"\nmesh = \"a.stl\"\nunit = \"mm\"\ndensity = 7850.0\n\n[[object]]\nname = \"b\"\nmesh = \"b.stl\"\nunit = \"mm\"\n").unwrap();
    assert_eq!(m.get("a").unwrap().density, Some(7850.0));
    assert_eq!(m.get("b").unwrap().density, None);
    // The placements stage takes it for that part, its own default for the others.
    let p = crate::placements::PlacementParams::default();
    assert_eq!(p.for_object(m.get("a").unwrap().density).density, 7850.0);
    assert_eq!(p.for_object(m.get("b").unwrap().density).density, 2700.0);
    for bad in ["0.0", "-5.0", "1e9", "nan"] {
        let msg = refused(&format!(
            "[[object]]\nname = \"a\"\nmesh = \"a.stl\"\nunit = \"mm\"\ndensity = {bad}\n"
        ));
        assert!(
            msg.contains("object[0] `a`: field `density`") && msg.contains("kg/m^3"),
            "{msg}"
        );
    }
    let msg =
        refused("[[object]]\nname = \"a\"\nmesh = \"a.stl\"\nunit = \"mm\"\ndensity = \"steel\"\n");
    assert!(msg.contains("density"), "{msg}");
}
