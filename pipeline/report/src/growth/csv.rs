//! The growth curves' CSV files: a header line, then one line per row, fields separated by
//! commas; a field holding a comma, a quote or a line break is quoted (RFC 4180: `"` doubled).
//! Read back by [`parse`] when the figures are redrawn from the files (`growth --plot-only`).

use std::fmt::Write;

/// A CSV file read back: its header and rows, every row as long as the header.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Table {
    /// Column names.
    pub header: Vec<String>,
    /// Rows of fields.
    pub rows: Vec<Vec<String>>,
}

/// A CSV text that [`parse`] refuses.
#[derive(Debug, thiserror::Error, PartialEq, Eq)]
pub enum CsvError {
    /// No header line.
    #[error("empty CSV: no header line")]
    Empty,
    /// A row with another number of fields than the header.
    #[error("line {line}: {found} fields, the header has {expected}")]
    Width {
        /// 1-based line of the row's start.
        line: usize,
        /// Fields in the header.
        expected: usize,
        /// Fields in the row.
        found: usize,
    },
    /// A quoted field that is never closed.
    #[error("line {line}: a quoted field is not closed")]
    Unclosed {
        /// 1-based line where the field starts.
        line: usize,
    },
    /// A column the reader needs is missing.
    #[error("no column `{0}`")]
    Column(String),
}

impl Table {
    /// The index of column `name`.
    pub fn column(&self, name: &str) -> Result<usize, CsvError> {
        self.header
            .iter()
            .position(|h| h == name)
            .ok_or_else(|| CsvError::Column(name.to_string()))
    }
}

fn field(out: &mut String, f: &str) {
    if f.contains([',', '"', '\n', '\r']) {
        out.push('"');
        out.push_str(&f.replace('"', "\"\""));
        out.push('"');
    } else {
        out.push_str(f);
    }
}

/// The CSV text of a header and its rows (each line ends with `\n`).
pub fn to_csv(header: &[&str], rows: &[Vec<String>]) -> String {
    let mut out = String::new();
    let mut line = |fields: &mut dyn Iterator<Item = &str>| {
        for (i, f) in fields.enumerate() {
            if i > 0 {
                out.push(',');
            }
            field(&mut out, f);
        }
        out.push('\n');
    };
    line(&mut header.iter().copied());
    for r in rows {
        line(&mut r.iter().map(String::as_str));
    }
    out
}

/// A number for a CSV field: `NaN` (not measured) as the empty field, else with `digits`
/// decimals.
pub fn num(v: f64, digits: usize) -> String {
    if v.is_finite() {
        let mut s = String::new();
        let _ = write!(s, "{v:.digits$}");
        s
    } else {
        String::new()
    }
}

/// Parses a CSV text written by [`to_csv`] (or any RFC 4180 text with a header line).
pub fn parse(text: &str) -> Result<Table, CsvError> {
    let mut records: Vec<(usize, Vec<String>)> = Vec::new();
    let mut fields: Vec<String> = Vec::new();
    let mut cur = String::new();
    let mut chars = text.chars().peekable();
    let (mut line, mut start_line) = (1usize, 1usize);
    let mut quoted = false;
    let mut quote_line = 0;
    let mut any = false;
    while let Some(c) = chars.next() {
        if quoted {
            match c {
                '"' if chars.peek() == Some(&'"') => {
                    chars.next();
                    cur.push('"');
                }
                '"' => quoted = false,
                _ => {
                    if c == '\n' {
                        line += 1;
                    }
                    cur.push(c);
                }
            }
            continue;
        }
        match c {
            '"' if cur.is_empty() => {
                quoted = true;
                quote_line = line;
                any = true;
            }
            ',' => {
                fields.push(std::mem::take(&mut cur));
                any = true;
            }
            '\r' if chars.peek() == Some(&'\n') => {}
            '\n' => {
                fields.push(std::mem::take(&mut cur));
                records.push((start_line, std::mem::take(&mut fields)));
                line += 1;
                start_line = line;
                any = false;
            }
            _ => {
                cur.push(c);
                any = true;
            }
        }
    }
    if quoted {
        return Err(CsvError::Unclosed { line: quote_line });
    }
    if any || !cur.is_empty() {
        fields.push(cur);
        records.push((start_line, fields));
    }
    let mut it = records.into_iter();
    let (_, header) = it.next().ok_or(CsvError::Empty)?;
    let mut rows = Vec::new();
    for (l, r) in it {
        if r.len() == 1 && r[0].is_empty() {
            continue; // a blank line
        }
        if r.len() != header.len() {
            return Err(CsvError::Width {
                line: l,
                expected: header.len(),
                found: r.len(),
            });
        }
        rows.push(r);
    }
    Ok(Table { header, rows })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plain_fields_are_written_as_they_are() {
        let s = to_csv(
            &["a", "b"],
            &[vec!["1".into(), "x".into()], vec!["2".into(), "".into()]],
        );
        assert_eq!(s, "a,b\n1,x\n2,\n");
    }

    #[test]
    fn commas_quotes_and_line_breaks_are_quoted_and_read_back() {
        let rows = vec![
            vec!["cut: over the cap, 8 GiB".to_string(), "say \"hi\"".into()],
            vec!["two\nlines".into(), "".into()],
        ];
        let s = to_csv(&["status", "note"], &rows);
        assert_eq!(
            s,
            "status,note\n\"cut: over the cap, 8 GiB\",\"say \"\"hi\"\"\"\n\"two\nlines\",\n"
        );
        let t = parse(&s).unwrap();
        assert_eq!(t.header, vec!["status", "note"]);
        assert_eq!(t.rows, rows);
        assert_eq!(t.column("note").unwrap(), 1);
        assert_eq!(t.column("x"), Err(CsvError::Column("x".into())));
    }

    #[test]
    fn a_row_of_the_wrong_width_or_an_open_quote_is_refused() {
        assert_eq!(
            parse("a,b\n1,2\n3\n"),
            Err(CsvError::Width {
                line: 3,
                expected: 2,
                found: 1
            })
        );
        assert_eq!(parse("a,b\n1,\"2\n"), Err(CsvError::Unclosed { line: 2 }));
        assert_eq!(parse(""), Err(CsvError::Empty));
        // CRLF line ends, no final line end, and a blank line.
        let t = parse("a,b\r\n1,2\r\n\r\n3,4").unwrap();
        assert_eq!(t.rows, vec![vec!["1", "2"], vec!["3", "4"]]);
    }

    #[test]
    fn numbers_nan_is_empty() {
        assert_eq!(num(1.23456, 3), "1.235");
        assert_eq!(num(f64::NAN, 3), "");
        assert_eq!(num(2.0, 0), "2");
    }
}
