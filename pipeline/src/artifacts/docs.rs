//! The column reference of `docs/artifacts.md`, generated from the schemas so that the document
//! cannot drift from the code (a test compares them).

use super::Schema;

/// The markdown table of every column of `schema`.
pub fn schema_markdown(schema: &Schema) -> String {
    let mut s = format!(
        "### `{}` (schema version {})\n\n| column | type | unit | meaning |\n|---|---|---|---|\n",
        schema.file_name(),
        schema.version
    );
    for c in schema.columns {
        s += &format!(
            "| `{}` | {} | {} | {} |\n",
            c.name,
            c.kind.name(),
            c.unit,
            c.doc
        );
    }
    s
}

/// The generated part of `docs/artifacts.md`: every schema in pipeline order.
pub fn reference_markdown(schemas: &[&Schema]) -> String {
    schemas
        .iter()
        .map(|s| schema_markdown(s))
        .collect::<Vec<_>>()
        .join("\n")
}

#[cfg(test)]
mod tests {
    use super::*;

    const BEGIN: &str = "<!-- generated from pipeline/src/artifacts: begin -->\n";
    const END: &str = "<!-- generated from pipeline/src/artifacts: end -->";

    /// docs/artifacts.md holds exactly the generated reference between its markers; run with
    /// REGRASP_BLESS=1 to rewrite that part after changing a schema.
    #[test]
    fn docs_artifacts_md_matches_the_schemas() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../docs/artifacts.md");
        let doc = std::fs::read_to_string(&path).expect("docs/artifacts.md exists");
        let (head, rest) = doc.split_once(BEGIN).expect("begin marker");
        let (_, tail) = rest.split_once(END).expect("end marker");
        let generated = reference_markdown(super::super::ALL_SCHEMAS);
        let expected = format!("{head}{BEGIN}{generated}{END}{tail}");
        if std::env::var_os("REGRASP_BLESS").is_some() {
            std::fs::write(&path, &expected).unwrap();
            return;
        }
        assert!(
            doc == expected,
            "docs/artifacts.md is stale; rerun this test with REGRASP_BLESS=1"
        );
    }
}
