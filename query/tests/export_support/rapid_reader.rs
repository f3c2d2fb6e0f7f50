//! An independent reader of the RAPID modules `export::rapid` writes, for the round-trip and
//! structure tests: it shares no code with the writer. It knows the subset of RAPID the writer
//! uses (data declarations with aggregate values, `PROC main()`, `MoveAbsJ`, `MoveL`, `ConfJ`,
//! `ConfL` and calls of procedures with one number) and checks the structure as the controller
//! would refuse it: one MODULE ... ENDMODULE, every PROC closed by ENDPROC, every other
//! statement terminated by `;`, identifiers of at most 32 characters starting with a letter,
//! declared once (case-insensitively), every name used in `main` declared.

#![allow(dead_code)]

use std::collections::BTreeMap;

/// An aggregate value: a number, a boolean or a list.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    Num(f64),
    Bool(bool),
    List(Vec<Value>),
}

impl Value {
    pub fn list(&self) -> &[Value] {
        match self {
            Value::List(v) => v,
            other => panic!("expected a list, got {other:?}"),
        }
    }
    pub fn num(&self) -> f64 {
        match self {
            Value::Num(x) => *x,
            other => panic!("expected a number, got {other:?}"),
        }
    }
    pub fn nums(&self) -> Vec<f64> {
        self.list().iter().map(Value::num).collect()
    }
}

/// A declared data item.
#[derive(Clone, Debug)]
pub struct Data {
    pub storage: String,
    pub ty: String,
    pub value: Value,
}

/// One instruction of `main`.
#[derive(Clone, Debug, PartialEq)]
pub enum Instr {
    MoveAbsJ {
        target: String,
        speed: String,
        time: Option<f64>,
        zone: String,
        tool: String,
    },
    MoveL {
        target: String,
        speed: String,
        time: Option<f64>,
        zone: String,
        tool: String,
        wobj: String,
    },
    Call {
        name: String,
        arg: f64,
    },
    Conf {
        name: String,
    },
}

#[derive(Debug)]
pub struct Module {
    pub name: String,
    pub data: BTreeMap<String, Data>,
    pub main: Vec<Instr>,
}

pub fn is_identifier(s: &str) -> bool {
    !s.is_empty()
        && s.len() <= 32
        && s.starts_with(|c: char| c.is_ascii_alphabetic())
        && s.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
}

fn parse_value(s: &str) -> Result<Value, String> {
    fn go(b: &[u8], i: &mut usize) -> Result<Value, String> {
        while *i < b.len() && b[*i] == b' ' {
            *i += 1;
        }
        if *i < b.len() && b[*i] == b'[' {
            *i += 1;
            let mut items = Vec::new();
            loop {
                items.push(go(b, i)?);
                match b.get(*i) {
                    Some(b',') => *i += 1,
                    Some(b']') => {
                        *i += 1;
                        return Ok(Value::List(items));
                    }
                    other => {
                        return Err(format!(
                            "expected , or ] at {i}, got {:?}",
                            other.map(|c| *c as char)
                        ))
                    }
                }
            }
        }
        let start = *i;
        while *i < b.len() && !matches!(b[*i], b',' | b']') {
            *i += 1;
        }
        let tok = std::str::from_utf8(&b[start..*i]).unwrap().trim();
        match tok {
            "TRUE" => Ok(Value::Bool(true)),
            "FALSE" => Ok(Value::Bool(false)),
            _ => tok
                .parse::<f64>()
                .map(Value::Num)
                .map_err(|_| format!("not a number: `{tok}`")),
        }
    }
    let b = s.as_bytes();
    let mut i = 0;
    let v = go(b, &mut i)?;
    if i != b.len() {
        return Err(format!("trailing text after the value: `{}`", &s[i..]));
    }
    Ok(v)
}

/// Splits `a, b\X:=1, c` into its comma-separated arguments (none of ours contain brackets).
fn args(s: &str) -> Vec<String> {
    s.split(',').map(|a| a.trim().to_string()).collect()
}

/// `name\T:=1.5` -> ("name", Some(1.5)); `name\NoEOffs` -> ("name", None).
fn split_opt(a: &str, opt: &str) -> Result<(String, Option<f64>), String> {
    let mut parts = a.split('\\');
    let base = parts.next().unwrap().trim().to_string();
    let mut value = None;
    for p in parts {
        if let Some(v) = p.strip_prefix(&format!("{opt}:=")) {
            value = Some(
                v.trim()
                    .parse::<f64>()
                    .map_err(|_| format!("bad \\{opt} in `{a}`"))?,
            );
        } else if p != "NoEOffs" && !p.starts_with("WObj:=") {
            return Err(format!("unknown optional argument `\\{p}` in `{a}`"));
        }
    }
    Ok((base, value))
}

fn declare(name: &str, what: &str, seen: &mut BTreeMap<String, String>) -> Result<(), String> {
    if !is_identifier(name) {
        return Err(format!("{what} `{name}` is not a RAPID identifier"));
    }
    if let Some(old) = seen.insert(name.to_ascii_lowercase(), name.to_string()) {
        return Err(format!("`{name}` is declared twice (also `{old}`)"));
    }
    Ok(())
}

/// Reads a module, checking its structure.
pub fn read(text: &str) -> Result<Module, String> {
    let mut module: Option<String> = None;
    let mut ended = false;
    let mut in_proc: Option<String> = None;
    let mut procs = Vec::new();
    let mut data = BTreeMap::new();
    let mut main = Vec::new();
    let mut seen_lower = BTreeMap::new();
    for (n, raw) in text.lines().enumerate() {
        let line = raw.split('!').next().unwrap().trim();
        let at = |m: String| format!("line {}: {m}: `{raw}`", n + 1);
        if line.is_empty() {
            continue;
        }
        if ended {
            return Err(at("text after ENDMODULE".into()));
        }
        if let Some(name) = line.strip_prefix("MODULE ") {
            if module.is_some() {
                return Err(at("a second MODULE".into()));
            }
            declare(name.trim(), "module", &mut seen_lower).map_err(at)?;
            module = Some(name.trim().to_string());
            continue;
        }
        if module.is_none() {
            return Err(at("text before MODULE".into()));
        }
        if line == "ENDMODULE" {
            if let Some(p) = &in_proc {
                return Err(at(format!(
                    "PROC {p} is not closed by ENDPROC before ENDMODULE"
                )));
            }
            ended = true;
            continue;
        }
        if let Some(rest) = line.strip_prefix("PROC ") {
            if in_proc.is_some() {
                return Err(at("PROC inside a PROC".into()));
            }
            let name = rest
                .strip_suffix("()")
                .ok_or_else(|| at("a PROC with parameters".into()))?;
            declare(name, "procedure", &mut seen_lower).map_err(at)?;
            in_proc = Some(name.to_string());
            procs.push(name.to_string());
            continue;
        }
        if line == "ENDPROC" {
            if in_proc.take().is_none() {
                return Err(at("ENDPROC without PROC".into()));
            }
            continue;
        }
        let stmt = line
            .strip_suffix(';')
            .ok_or_else(|| at("an instruction not terminated by `;`".into()))?;
        if stmt.contains(';') {
            return Err(at("two statements on a line".into()));
        }
        match &in_proc {
            None => {
                // [LOCAL] CONST|PERS|VAR type name := value
                let (decl, value) = stmt
                    .split_once(":=")
                    .ok_or_else(|| at("a declaration without :=".into()))?;
                let words: Vec<&str> = decl.split_whitespace().collect();
                let words = if words.first() == Some(&"LOCAL") {
                    &words[1..]
                } else {
                    &words[..]
                };
                let [storage, ty, name] = words else {
                    return Err(at(
                        "a declaration that is not `[LOCAL] CONST|PERS|VAR type name`".into(),
                    ));
                };
                if !["CONST", "PERS", "VAR"].contains(storage) {
                    return Err(at(format!("unknown storage `{storage}`")));
                }
                declare(name, "data", &mut seen_lower).map_err(at)?;
                let value = parse_value(value.trim()).map_err(at)?;
                data.insert(
                    name.to_string(),
                    Data {
                        storage: storage.to_string(),
                        ty: ty.to_string(),
                        value,
                    },
                );
            }
            Some(p) if p == "main" => {
                let (op, rest) = stmt.split_once(' ').unwrap_or((stmt, ""));
                let instr = match op {
                    "MoveAbsJ" | "MoveL" => {
                        let a = args(rest);
                        if a.len() != 4 {
                            return Err(at(format!("{op} with {} arguments", a.len())));
                        }
                        let (target, _) = split_opt(&a[0], "T").map_err(at)?;
                        let (speed, time) = split_opt(&a[1], "T").map_err(at)?;
                        let zone = a[2].clone();
                        let (tool, _) = split_opt(&a[3], "T").map_err(at)?;
                        if op == "MoveAbsJ" {
                            Instr::MoveAbsJ {
                                target,
                                speed,
                                time,
                                zone,
                                tool,
                            }
                        } else {
                            let wobj = a[3].split("\\WObj:=").nth(1).unwrap_or("wobj0").to_string();
                            Instr::MoveL {
                                target,
                                speed,
                                time,
                                zone,
                                tool,
                                wobj,
                            }
                        }
                    }
                    "ConfJ" | "ConfL" => Instr::Conf {
                        name: format!("{op} {}", rest.trim()),
                    },
                    _ => {
                        if !is_identifier(op) {
                            return Err(at(format!("`{op}` is not a procedure name")));
                        }
                        let arg = rest
                            .trim()
                            .parse::<f64>()
                            .map_err(|_| at("a call whose argument is not one number".into()))?;
                        Instr::Call {
                            name: op.to_string(),
                            arg,
                        }
                    }
                };
                main.push(instr);
            }
            Some(p) => return Err(at(format!("unexpected statement in PROC {p}"))),
        }
    }
    let name = module.ok_or("no MODULE")?;
    if !ended {
        return Err("no ENDMODULE".into());
    }
    if in_proc.is_some() {
        return Err("a PROC is not closed".into());
    }
    if !procs.iter().any(|p| p == "main") {
        return Err("no PROC main()".into());
    }
    for i in &main {
        let names: Vec<&String> = match i {
            Instr::MoveAbsJ {
                target,
                speed,
                zone,
                tool,
                ..
            } => vec![target, speed, zone, tool],
            Instr::MoveL {
                target,
                speed,
                zone,
                tool,
                ..
            } => vec![target, speed, zone, tool],
            _ => vec![],
        };
        for n in names {
            if !data.contains_key(n) {
                return Err(format!("`{n}` is used in main but not declared"));
            }
        }
    }
    Ok(Module { name, data, main })
}
