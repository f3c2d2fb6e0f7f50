//! A text column held dictionary-coded: each distinct value once, and a key per row.
//!
//! The artifacts' text columns repeat a handful of values over millions of rows (the object's
//! name on every row, a reach failure's reason over a run of grasps). Held as one `String` per
//! row, reading the screw's `reach.parquet` allocated 9 M strings; held as keys it allocates
//! none per row. The values and their order of rows are exactly those of a `Vec<String>`: the
//! column's checksum and the Parquet bytes written from it are the same.

use std::collections::HashMap;

/// A column of strings: `values[keys[row]]` is the row's text.
#[derive(Clone, Debug, Default)]
pub struct Strings {
    values: Vec<String>,
    keys: Vec<u32>,
    index: HashMap<String, u32>,
}

impl Strings {
    /// An empty column.
    pub fn new() -> Strings {
        Strings::default()
    }

    /// An empty column with room for `rows` keys.
    pub fn with_capacity(rows: usize) -> Strings {
        let mut s = Strings::new();
        s.keys.reserve_exact(rows);
        s
    }

    /// `n` rows of `value`.
    pub fn repeat(value: &str, n: usize) -> Strings {
        let mut s = Strings::new();
        if n > 0 {
            s.push(value);
            s.keys.resize(n, 0);
        }
        s
    }

    /// Appends a row.
    pub fn push(&mut self, value: &str) {
        // Runs of one value are the common case: no hashing for them.
        if let Some(&last) = self.keys.last() {
            if self.values[last as usize] == value {
                self.keys.push(last);
                return;
            }
        }
        let key = self.intern(value);
        self.keys.push(key);
    }

    /// Appends the rows `values[key]` for each of `keys` (a dictionary-coded batch as Parquet
    /// gives it): each value is looked up once, when a row first uses it.
    /// Panics when a key is not an index into `values` (Parquet's reader checks its keys).
    pub fn extend_dictionary<'a>(&mut self, values: impl Iterator<Item = &'a str>, keys: &[i32]) {
        const UNSEEN: u32 = u32::MAX;
        let values: Vec<&str> = values.collect();
        // The first row of each value the batch uses; then the values interned in that order
        // (so the values keep their order of first appearance) and the keys mapped in one pass.
        let mut first = vec![usize::MAX; values.len()];
        for (row, &k) in keys.iter().enumerate() {
            let k = usize::try_from(k).expect("a dictionary key is not negative");
            if first[k] == usize::MAX {
                first[k] = row;
            }
        }
        let mut used: Vec<usize> = (0..values.len())
            .filter(|&k| first[k] != usize::MAX)
            .collect();
        used.sort_unstable_by_key(|&k| first[k]);
        let mut mine = vec![UNSEEN; values.len()];
        for k in used {
            mine[k] = self.intern(values[k]);
        }
        self.keys.extend(keys.iter().map(|&k| mine[k as usize]));
    }

    /// The key of `value`, added to the values when new.
    fn intern(&mut self, value: &str) -> u32 {
        if let Some(&k) = self.index.get(value) {
            return k;
        }
        let k = self.values.len() as u32;
        self.values.push(value.to_string());
        self.index.insert(value.to_string(), k);
        k
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.keys.len()
    }

    /// True when there are no rows.
    pub fn is_empty(&self) -> bool {
        self.keys.is_empty()
    }

    /// The distinct values, in order of first appearance.
    pub fn values(&self) -> &[String] {
        &self.values
    }

    /// The key of each row (an index into [`Strings::values`]).
    pub fn keys(&self) -> &[u32] {
        &self.keys
    }

    /// The rows' texts in order.
    pub fn iter(&self) -> impl ExactSizeIterator<Item = &str> + '_ {
        self.keys.iter().map(|&k| self.values[k as usize].as_str())
    }
}

impl std::ops::Index<usize> for Strings {
    type Output = str;

    fn index(&self, row: usize) -> &str {
        &self.values[self.keys[row] as usize]
    }
}

impl PartialEq for Strings {
    /// Equal when the rows' texts are (whatever the order of first appearance of the values).
    fn eq(&self, other: &Strings) -> bool {
        self.len() == other.len() && self.iter().eq(other.iter())
    }
}

impl<S: AsRef<str>> FromIterator<S> for Strings {
    fn from_iter<I: IntoIterator<Item = S>>(iter: I) -> Strings {
        let mut s = Strings::new();
        for v in iter {
            s.push(v.as_ref());
        }
        s
    }
}

impl<S: AsRef<str>> Extend<S> for Strings {
    fn extend<I: IntoIterator<Item = S>>(&mut self, iter: I) {
        for v in iter {
            self.push(v.as_ref());
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_read_back_as_pushed_with_each_value_stored_once() {
        let rows = ["a", "a", "", "b", "a", "", "", "é"];
        let s: Strings = rows.iter().collect();
        assert_eq!(s.len(), rows.len());
        assert_eq!(s.iter().collect::<Vec<_>>(), rows);
        for (r, want) in rows.iter().enumerate() {
            assert_eq!(&s[r], *want);
        }
        assert_eq!(s.values(), ["a", "", "b", "é"]);
        assert_eq!(s.keys(), [0, 0, 1, 2, 0, 1, 1, 3]);
    }

    #[test]
    fn dictionary_batches_append_their_rows_and_only_the_values_rows_use() {
        let mut s: Strings = ["b"].into_iter().collect();
        // A batch whose dictionary holds a value no row uses, and one already known.
        s.extend_dictionary(["x", "unused", "b"].into_iter(), &[2, 0, 0, 2]);
        s.extend_dictionary(["x"].into_iter(), &[0]);
        assert_eq!(s.iter().collect::<Vec<_>>(), ["b", "b", "x", "x", "b", "x"]);
        assert_eq!(s.values(), ["b", "x"]);
        // New values are added in the order the rows first use them, not the dictionary's.
        s.extend_dictionary(["p", "q", "x"].into_iter(), &[1, 2, 0, 1]);
        assert_eq!(s.values(), ["b", "x", "q", "p"]);
        assert_eq!(&s.keys()[6..], [2, 1, 3, 2]);
    }

    #[test]
    fn equality_is_by_rows_not_by_dictionary_order() {
        let mut a = Strings::new();
        a.extend(["x", "y"]);
        let mut b: Strings = ["y"].into_iter().collect();
        assert_ne!(a, b);
        b = Strings::new();
        b.push("x");
        b.push("y");
        assert_eq!(a, b);
        assert_ne!(a, ["y", "x"].into_iter().collect::<Strings>());
        assert_eq!(
            Strings::repeat("el", 3),
            ["el", "el", "el"].into_iter().collect()
        );
        assert!(Strings::repeat("el", 0).is_empty());
        assert!(Strings::repeat("el", 0).values().is_empty());
    }
}
