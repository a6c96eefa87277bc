//! Scene key paths (`objects[0].material.shininess`, `lights[1].attenuation.radius`,
//! `render.shading`) and the edits `KEY=VALUE` that `phong sweep`, `phong turntable`,
//! `phong plot` and `phong view-url` make to a scene's parsed TOML tree.
//!
//! A path is names joined by `.`, each optionally followed by `[index]` into an array (of
//! tables, as `[[objects]]` writes, or of numbers). Setting a path creates the tables it passes
//! through that the scene does not write (`render.samples` in a scene without `[render]`), but
//! never array elements: an index past the end is an error naming the array and its length.
//! Whether the key exists and the value is in range is not decided here: the edited tree goes
//! through the library's strict scene checks, exactly as a scene file does.

use std::fmt;
use std::str::FromStr;

/// One step of a key path.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Step {
    /// A key of a table: `material`.
    Key(String),
    /// An element of an array: `[0]`.
    Index(usize),
}

/// A parsed key path, e.g. `objects[0].material.shininess`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct KeyPath {
    /// The steps from the root table; never empty, and the first is a [`Step::Key`].
    pub steps: Vec<Step>,
}

impl fmt::Display for KeyPath {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write_steps(f, &self.steps)
    }
}

/// Writes `steps` as a key path (`a.b[0].c`).
fn write_steps(f: &mut impl fmt::Write, steps: &[Step]) -> fmt::Result {
    for (i, step) in steps.iter().enumerate() {
        match step {
            Step::Key(name) if i == 0 => write!(f, "{name}")?,
            Step::Key(name) => write!(f, ".{name}")?,
            Step::Index(index) => write!(f, "[{index}]")?,
        }
    }
    Ok(())
}

/// `steps` as key-path text (for messages about a prefix of a path).
fn steps_text(steps: &[Step]) -> String {
    let mut text = String::new();
    let _ = write_steps(&mut text, steps);
    text
}

impl FromStr for KeyPath {
    type Err = String;

    /// Parses `name(.name | [index])*`; names are ASCII letters, digits and `_`.
    fn from_str(text: &str) -> Result<KeyPath, String> {
        let bad = |why: &str| format!("`{text}` is not a scene key path ({why})");
        let mut steps = Vec::new();
        for (i, part) in text.split('.').enumerate() {
            let (name, mut rest) = part.split_at(part.find('[').unwrap_or(part.len()));
            let is_name =
                |s: &str| !s.is_empty() && s.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
            if !is_name(name) {
                let why = if i == 0 && part.is_empty() {
                    "it is empty"
                } else {
                    "keys are letters, digits and _ joined by ."
                };
                return Err(bad(why));
            }
            steps.push(Step::Key(name.to_string()));
            while !rest.is_empty() {
                let close = rest
                    .find(']')
                    .filter(|_| rest.starts_with('['))
                    .ok_or_else(|| bad("an index is written [N]"))?;
                let index = rest[1..close]
                    .parse::<usize>()
                    .map_err(|_| bad("an index is a whole number ≥ 0"))?;
                steps.push(Step::Index(index));
                rest = &rest[close + 1..];
            }
        }
        Ok(KeyPath { steps })
    }
}

impl KeyPath {
    /// Sets the value at this path in `root`, creating the tables on the way that are missing.
    /// Errors name the part of the path that cannot be followed.
    pub fn set(&self, root: &mut toml::Table, value: toml::Value) -> Result<(), String> {
        let (Step::Key(first), rest) = (&self.steps[0], &self.steps[1..]) else {
            return Err(format!("{self}: a key path starts with a key"));
        };
        if rest.is_empty() {
            root.insert(first.clone(), value);
            return Ok(());
        }
        let slot = root
            .entry(first.clone())
            .or_insert_with(|| empty_container(&rest[0]));
        self.set_in(slot, 1, value)
    }

    /// Sets `value` at `self.steps[depth..]` inside `node` (reached by the steps before).
    fn set_in(
        &self,
        node: &mut toml::Value,
        depth: usize,
        value: toml::Value,
    ) -> Result<(), String> {
        let here = || steps_text(&self.steps[..depth]);
        let last = depth + 1 == self.steps.len();
        let child = match (&self.steps[depth], node) {
            (Step::Key(name), toml::Value::Table(table)) => {
                if last {
                    table.insert(name.clone(), value);
                    return Ok(());
                }
                let next = &self.steps[depth + 1];
                table
                    .entry(name.clone())
                    .or_insert_with(|| empty_container(next))
            }
            (Step::Index(index), toml::Value::Array(items)) => {
                let len = items.len();
                let item = items.get_mut(*index).ok_or_else(|| {
                    format!("{}[{index}]: no such element, the scene has {len}", here())
                })?;
                if last {
                    *item = value;
                    return Ok(());
                }
                item
            }
            (Step::Key(name), other) => {
                return Err(format!(
                    "{}: is {}, not a table, so it has no key `{name}`",
                    here(),
                    kind_of(other)
                ));
            }
            (Step::Index(index), other) => {
                return Err(format!(
                    "{}: is {}, not an array, so it has no element [{index}]",
                    here(),
                    kind_of(other)
                ));
            }
        };
        self.set_in(child, depth + 1, value)
    }
}

/// What a missing step creates: a table before a key. Before an index it creates an empty
/// array, so that the index is reported as past its end (elements are never invented).
fn empty_container(next: &Step) -> toml::Value {
    match next {
        Step::Key(_) => toml::Value::Table(toml::Table::new()),
        Step::Index(_) => toml::Value::Array(Vec::new()),
    }
}

/// "a number", "a string", ... for messages.
fn kind_of(value: &toml::Value) -> &'static str {
    match value {
        toml::Value::String(_) => "a string",
        toml::Value::Integer(_) | toml::Value::Float(_) => "a number",
        toml::Value::Boolean(_) => "a boolean",
        toml::Value::Datetime(_) => "a date",
        toml::Value::Array(_) => "an array",
        toml::Value::Table(_) => "a table",
    }
}

/// A value given on the command line: TOML when it parses as one (`50`, `true`, `[1, 2, 3]`,
/// `"map"`, `{ model = "inverse_square" }`), otherwise the text itself as a string (`map`,
/// `gouraud`), as a scene file would have to quote it.
pub fn parse_value(text: &str) -> toml::Value {
    let text = text.trim();
    match format!("v = {text}").parse::<toml::Table>() {
        Ok(mut table) if table.len() == 1 => table
            .remove("v")
            .unwrap_or_else(|| toml::Value::String(text.to_string())),
        _ => toml::Value::String(text.to_string()),
    }
}

/// Splits `1,5,50` or `[0,1,0],[1,0,0]` at the commas outside brackets, braces and quotes.
pub fn split_values(text: &str) -> Vec<&str> {
    let mut parts = Vec::new();
    let (mut depth, mut quote, mut start) = (0i32, None::<char>, 0);
    for (i, c) in text.char_indices() {
        match (quote, c) {
            (Some(q), c) if c == q => quote = None,
            (Some(_), _) => {}
            (None, '"' | '\'') => quote = Some(c),
            (None, '[' | '{') => depth += 1,
            (None, ']' | '}') => depth -= 1,
            (None, ',') if depth == 0 => {
                parts.push(text[start..i].trim());
                start = i + 1;
            }
            _ => {}
        }
    }
    parts.push(text[start..].trim());
    parts
}

/// One edit: the value `text` (as typed, for labels) parsed into `value`, at `key`.
#[derive(Clone, Debug, PartialEq)]
pub struct Edit {
    /// Where.
    pub key: KeyPath,
    /// The value as typed.
    pub text: String,
    /// The value as TOML.
    pub value: toml::Value,
}

impl fmt::Display for Edit {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}={}", self.key, self.text)
    }
}

/// `KEY=V1,V2,...` (`--vary`) or `KEY=VALUE` (`--set`): the key and the values it takes.
#[derive(Clone, Debug, PartialEq)]
pub struct KeyValues {
    /// The key path.
    pub key: KeyPath,
    /// The edits, one per value, in the order given.
    pub edits: Vec<Edit>,
}

impl KeyValues {
    /// Parses `KEY=V1,V2,...`; `flag` names the option in messages. With `single`, the whole
    /// text after `=` is one value (commas included).
    pub fn parse(flag: &str, text: &str, single: bool) -> Result<KeyValues, String> {
        let (key, values) = text
            .split_once('=')
            .ok_or_else(|| format!("{flag} {text}: write KEY=VALUE"))?;
        let key: KeyPath = key
            .trim()
            .parse()
            .map_err(|e| format!("{flag} {text}: {e}"))?;
        let texts = if single {
            vec![values.trim()]
        } else {
            split_values(values)
        };
        if let Some(empty) = texts.iter().position(|t| t.is_empty()) {
            return Err(format!(
                "{flag} {text}: value {} of {key} is empty",
                empty + 1
            ));
        }
        let edits = texts
            .into_iter()
            .map(|t| Edit {
                key: key.clone(),
                text: t.to_string(),
                value: parse_value(t),
            })
            .collect();
        Ok(KeyValues { key, edits })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tree(text: &str) -> toml::Table {
        text.parse().unwrap()
    }

    #[test]
    fn paths_parse_keys_and_indices_and_print_back() {
        let path: KeyPath = "objects[0].material.shininess".parse().unwrap();
        assert_eq!(
            path.steps,
            vec![
                Step::Key("objects".into()),
                Step::Index(0),
                Step::Key("material".into()),
                Step::Key("shininess".into()),
            ]
        );
        assert_eq!(path.to_string(), "objects[0].material.shininess");
        for bad in ["", "a..b", "a[", "a[x]", "a[-1]", "[0]", "a b", "a]"] {
            assert!(bad.parse::<KeyPath>().is_err(), "{bad:?} parsed");
        }
    }

    #[test]
    fn set_replaces_an_existing_value_inside_an_array_of_tables() {
        let mut t = tree("[[objects]]\nprimitive = 'sphere'\n[objects.material]\nshininess = 5\n");
        let path: KeyPath = "objects[0].material.shininess".parse().unwrap();
        path.set(&mut t, toml::Value::Integer(50)).unwrap();
        assert_eq!(
            t["objects"][0]["material"]["shininess"].as_integer(),
            Some(50)
        );
        assert_eq!(t["objects"][0]["primitive"].as_str(), Some("sphere"));
    }

    #[test]
    fn set_creates_missing_tables_but_not_array_elements() {
        let mut t = tree("[[objects]]\nprimitive = 'sphere'\n");
        let samples: KeyPath = "render.samples".parse().unwrap();
        samples.set(&mut t, toml::Value::Integer(4)).unwrap();
        assert_eq!(t["render"]["samples"].as_integer(), Some(4));
        let colour: KeyPath = "objects[0].material.ka".parse().unwrap();
        colour.set(&mut t, toml::Value::Float(0.5)).unwrap();
        assert_eq!(t["objects"][0]["material"]["ka"].as_float(), Some(0.5));
        let past: KeyPath = "objects[3].material.ka".parse().unwrap();
        let err = past.set(&mut t, toml::Value::Float(0.5)).unwrap_err();
        assert!(
            err.starts_with("objects[3]: ") && err.contains("has 1"),
            "{err}"
        );
        let none: KeyPath = "lights[0].intensity".parse().unwrap();
        let err = none.set(&mut t, toml::Value::Float(0.5)).unwrap_err();
        assert!(
            err.starts_with("lights[0]") && err.contains("has 0"),
            "{err}"
        );
    }

    #[test]
    fn set_through_a_value_that_is_not_a_table_names_it() {
        let mut t = tree("[render]\nwidth = 64\n");
        let path: KeyPath = "render.width.x".parse().unwrap();
        let err = path.set(&mut t, toml::Value::Integer(1)).unwrap_err();
        assert!(
            err.starts_with("render.width") && err.contains("a number"),
            "{err}"
        );
    }

    #[test]
    fn values_parse_as_toml_else_as_strings() {
        assert_eq!(parse_value("50"), toml::Value::Integer(50));
        assert_eq!(parse_value("0.5"), toml::Value::Float(0.5));
        assert_eq!(parse_value("true"), toml::Value::Boolean(true));
        assert_eq!(
            parse_value("gouraud"),
            toml::Value::String("gouraud".into())
        );
        assert_eq!(parse_value("\"map\""), toml::Value::String("map".into()));
        assert!(parse_value("[1, 2, 3]").is_array());
        assert!(parse_value("{ model = 'window', radius = 5 }").is_table());
        // Text that would smuggle a second key in stays one string.
        assert!(parse_value("1\nw = 2").is_str());
    }

    #[test]
    fn value_lists_split_at_top_level_commas_only() {
        assert_eq!(split_values("1,5, 50"), vec!["1", "5", "50"]);
        assert_eq!(
            split_values("[0,1,0],[1, 0, 0]"),
            vec!["[0,1,0]", "[1, 0, 0]"]
        );
        assert_eq!(
            split_values("{model='window',radius=4},'a,b'"),
            vec!["{model='window',radius=4}", "'a,b'"]
        );
    }

    #[test]
    fn key_values_name_the_flag_and_key_in_errors() {
        let kv = KeyValues::parse("--vary", "render.shading=flat,phong", false).unwrap();
        assert_eq!(kv.edits.len(), 2);
        assert_eq!(kv.edits[1].to_string(), "render.shading=phong");
        let err = KeyValues::parse("--vary", "render.shading", false).unwrap_err();
        assert!(err.contains("--vary render.shading"), "{err}");
        let err = KeyValues::parse("--vary", "render.shading=flat,", false).unwrap_err();
        assert!(err.contains("value 2 of render.shading is empty"), "{err}");
        let single = KeyValues::parse("--set", "lights[0].position=[1,2,3]", true).unwrap();
        assert_eq!(single.edits.len(), 1);
    }
}
