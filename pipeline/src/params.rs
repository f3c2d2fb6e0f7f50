//! Stage parameters declared once: name, default, unit, range, whether whole, and a sentence of
//! doc each. One declaration (`declare_params!`) gives a stage its parameter struct, its defaults,
//! the CLI help, the artifact's recorded inputs (`describe`), the setter by name (`set`) and the
//! range check (`problems`).

/// One declared parameter.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParamDecl {
    /// The name (the struct field and the `--param` key).
    pub name: &'static str,
    /// The default value, in `unit`.
    pub default: f64,
    /// The unit ("m", "rad", "deg", or "1" for a plain number).
    pub unit: &'static str,
    /// The smallest allowed value.
    pub min: f64,
    /// The largest allowed value.
    pub max: f64,
    /// Whether the value must be a whole number (a count or a seed).
    pub whole: bool,
    /// What it does.
    pub doc: &'static str,
}

impl ParamDecl {
    /// The rule `value` breaks ("must be within [0, 1] m", "must be a whole number"), or `None`.
    pub fn broken_rule(&self, value: f64) -> Option<String> {
        if !(value.is_finite() && value >= self.min && value <= self.max) {
            Some(format!(
                "must be within [{}, {}] {}",
                self.min, self.max, self.unit
            ))
        } else if self.whole && value.fract() != 0.0 {
            Some("must be a whole number".to_string())
        } else {
            None
        }
    }

    /// Why `value` is not allowed, naming the parameter and the value, or `None` when it is.
    pub fn problem(&self, value: f64) -> Option<String> {
        self.broken_rule(value)
            .map(|rule| format!("{} = {value}: {rule}", self.name))
    }
}

/// Every problem of a set of values against their declarations, in declaration order.
pub fn problems(decls: &[ParamDecl], values: &[(&'static str, f64)]) -> Vec<String> {
    decls
        .iter()
        .zip(values)
        .filter_map(|(d, (_, v))| d.problem(*v))
        .collect()
}

/// The first value that breaks its declaration, as (name, value, the rule it breaks): what a
/// stage's `validate` turns into its own error.
pub fn first_broken(
    decls: &[ParamDecl],
    values: &[(&'static str, f64)],
) -> Option<(&'static str, f64, String)> {
    decls
        .iter()
        .zip(values)
        .find_map(|(d, &(name, v))| d.broken_rule(v).map(|rule| (name, v, rule)))
}

/// The CLI help text listing the parameters.
pub fn help(decls: &[ParamDecl]) -> String {
    let mut s = String::from("Parameters (--param name=value):\n");
    for d in decls {
        s += &format!(
            "  {:<24} default {} {}: {}\n",
            d.name, d.default, d.unit, d.doc
        );
    }
    s
}

/// A stage's declared parameters as the stage driver ([`crate::stage::Config`]) handles them:
/// defaults, overrides by name, the range check and the values to record. `declare_params!`
/// implements it; the struct's own `validate` is the check.
pub trait StageParams: Default + Clone {
    /// The stage's error for an unknown name or a bad value.
    type Error: std::error::Error + Send + Sync + 'static;
    /// Every parameter, in declaration order.
    const DECLARATIONS: &'static [ParamDecl];
    /// Sets the parameter `name` to `value`; an unknown name is an error naming it.
    fn set_param(&mut self, name: &str, value: f64) -> Result<(), Self::Error>;
    /// Checks every value (the struct's `validate`).
    fn check(&self) -> Result<(), Self::Error>;
    /// The (name, value) pairs to record, in declaration order.
    fn values(&self) -> Vec<(&'static str, f64)>;
}

/// A stage's parameters from `name=value` words (the benches' command lines; other words are
/// ignored), checked; the error names the word or the value.
pub fn from_words<P: StageParams>(words: impl IntoIterator<Item = String>) -> Result<P, String> {
    let mut params = P::default();
    for word in words {
        let Some((name, value)) = word.split_once('=') else {
            continue;
        };
        let v: f64 = value.parse().map_err(|_| format!("{word}: not a number"))?;
        params.set_param(name, v).map_err(|e| e.to_string())?;
    }
    params.check().map_err(|e| e.to_string())?;
    Ok(params)
}

/// Declares a stage's parameter struct `$ty` and its declarations `$decls`; `set` reports an
/// unknown name with the struct-like error variant `$err::$variant { name }`.
#[macro_export]
macro_rules! declare_params {
    ($ty:ident, $decls:ident, $err:ident :: $variant:ident,
     $( $name:ident = $default:expr, $unit:literal, [$min:expr, $max:expr], $whole:expr, $doc:literal; )*) => {
        #[doc = concat!("The parameters of the stage; see [`", stringify!($decls), "`] for units and ranges.")]
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub struct $ty {
            $( #[doc = $doc] #[doc = concat!(" Unit: ", $unit, ".")] pub $name: f64, )*
        }

        impl Default for $ty {
            fn default() -> Self {
                $ty { $( $name: $default, )* }
            }
        }

        /// Every parameter of the stage, in declaration order.
        pub const $decls: &[$crate::params::ParamDecl] = &[
            $( $crate::params::ParamDecl {
                name: stringify!($name), default: $default, unit: $unit, min: $min, max: $max, whole: $whole, doc: $doc,
            }, )*
        ];

        impl $ty {
            /// The (name, value) pairs to record in the artifact, in declaration order.
            pub fn describe(&self) -> Vec<(&'static str, f64)> {
                vec![ $( (stringify!($name), self.$name), )* ]
            }

            /// Sets the parameter `name` to `value`; an unknown name is an error naming it.
            pub fn set(&mut self, name: &str, value: f64) -> Result<(), $err> {
                match name {
                    $( stringify!($name) => self.$name = value, )*
                    _ => return Err($err::$variant { name: name.to_string() }),
                }
                Ok(())
            }

            /// Every value outside its declared range (or not whole where it must be).
            pub fn problems(&self) -> Vec<String> {
                $crate::params::problems($decls, &self.describe())
            }
        }

        impl $crate::params::StageParams for $ty {
            type Error = $err;
            const DECLARATIONS: &'static [$crate::params::ParamDecl] = $decls;
            fn set_param(&mut self, name: &str, value: f64) -> Result<(), $err> {
                self.set(name, value)
            }
            fn check(&self) -> Result<(), $err> {
                self.validate()
            }
            fn values(&self) -> Vec<(&'static str, f64)> {
                self.describe()
            }
        }
    };
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, PartialEq, thiserror::Error)]
    pub enum DemoError {
        #[error("unknown {name}")]
        Unknown { name: String },
        #[error("{0:?}")]
        Bad(Vec<String>),
    }

    crate::declare_params! { Demo, DEMO, DemoError::Unknown,
        width = 0.5, "m", [0.0, 1.0], false, "A width.";
        count = 3.0, "1", [1.0, 10.0], true, "A count.";
    }

    impl Demo {
        fn validate(&self) -> Result<(), DemoError> {
            let p = self.problems();
            if p.is_empty() {
                Ok(())
            } else {
                Err(DemoError::Bad(p))
            }
        }
    }

    #[test]
    fn declarations_feed_defaults_set_and_checks() {
        let mut d = Demo::default();
        assert_eq!(d.describe(), vec![("width", 0.5), ("count", 3.0)]);
        assert!(d.problems().is_empty());
        d.set("count", 2.5).unwrap();
        d.set("width", 7.0).unwrap();
        let p = d.problems();
        assert_eq!(p.len(), 2, "{p:?}");
        assert!(
            p[0].contains("width = 7") && p[1].contains("whole"),
            "{p:?}"
        );
        assert_eq!(
            d.set("depth", 1.0),
            Err(DemoError::Unknown {
                name: "depth".into()
            })
        );
        assert!(help(DEMO).contains("count") && help(DEMO).contains("A width."));
        assert!(StageParams::check(&d).is_err());
        let broken = first_broken(DEMO, &d.describe()).unwrap();
        assert_eq!((broken.0, broken.1), ("width", 7.0));
        assert!(first_broken(DEMO, &Demo::default().describe()).is_none());
        let words = ["micro", "count=4"].map(String::from);
        assert_eq!(from_words::<Demo>(words).unwrap().count, 4.0);
        assert!(from_words::<Demo>(["count=x".to_string()])
            .unwrap_err()
            .contains("count=x"));
        assert!(from_words::<Demo>(["count=0".to_string()]).is_err());
        assert!(StageParams::check(&Demo::default()).is_ok());
    }
}
