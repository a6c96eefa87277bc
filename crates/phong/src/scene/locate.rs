//! Finding where a key stands in TOML text, for error messages.

use toml_edit::{ImDocument, Item};

/// 1-based (line, column) of the end of `prefix` (the column counts characters).
pub fn line_col(prefix: &[u8]) -> (usize, usize) {
    let line = prefix.iter().filter(|&&b| b == b'\n').count() + 1;
    let start = prefix
        .iter()
        .rposition(|&b| b == b'\n')
        .map_or(0, |i| i + 1);
    let column = String::from_utf8_lossy(&prefix[start..]).chars().count() + 1;
    (line, column)
}

/// One step of a key path like `lights[1].attenuation.radius`.
enum Step<'a> {
    Key(&'a str),
    Index(usize),
}

fn steps(path: &str) -> Vec<Step<'_>> {
    let mut out = Vec::new();
    for part in path.split('.') {
        let (name, rest) = part.split_once('[').unwrap_or((part, ""));
        if !name.is_empty() {
            out.push(Step::Key(name));
        }
        for index in rest.split('[') {
            if let Ok(i) = index.trim_end_matches(']').parse() {
                out.push(Step::Index(i));
            }
        }
    }
    out
}

/// The (line, column) of the deepest part of `path` present in `text`: the key itself when it
/// is written, else the nearest enclosing table or array element.
pub fn find_key(text: &str, path: &str) -> Option<(usize, usize)> {
    let doc = ImDocument::parse(text).ok()?;
    let mut item: &Item = doc.as_item();
    let mut best = None;
    for step in steps(path) {
        let found = match step {
            Step::Key(k) => item
                .as_table_like()
                .and_then(|t| t.get_key_value(k))
                .map(|(key, value)| (key.span().or(value.span()), value)),
            Step::Index(i) => item.get(i).map(|value| (value.span(), value)),
        };
        let Some((span, next)) = found else { break };
        best = span.or(best);
        item = next;
    }
    best.map(|span| line_col(&text.as_bytes()[..span.start]))
}

/// The key path (`objects[0].material.colr`) of the key or value whose text spans `offset`.
pub fn path_at(text: &str, offset: usize) -> Option<String> {
    let doc = ImDocument::parse(text).ok()?;
    let mut path = String::new();
    descend(doc.as_item(), offset, &mut path).then_some(path)
}

fn contains(span: Option<std::ops::Range<usize>>, offset: usize) -> bool {
    span.is_some_and(|s| s.contains(&offset))
}

/// Extends `path` with the deepest entry of `item` that contains `offset`.
fn descend(item: &Item, offset: usize, path: &mut String) -> bool {
    if let Some(table) = item.as_table_like() {
        for (k, v) in table.iter() {
            let key_span = table.get_key_value(k).and_then(|(key, _)| key.span());
            let sep = if path.is_empty() { "" } else { "." };
            let mut sub = format!("{path}{sep}{k}");
            if descend(v, offset, &mut sub)
                || contains(key_span, offset)
                || contains(v.span(), offset)
            {
                *path = sub;
                return true;
            }
        }
    }
    if let Some(array) = item.as_array_of_tables() {
        for (i, t) in array.iter().enumerate() {
            let mut sub = format!("{path}[{i}]");
            let found = descend(&Item::Table(t.clone()), offset, &mut sub);
            if found || contains(t.span(), offset) {
                *path = sub;
                return true;
            }
        }
    }
    false
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_key_in_inline_table_of_array_element() {
        let text = "[[lights]]\ntype = \"point\"\n\n[[lights]]\nattenuation = { model = \"window\", radius = -2 }\n";
        assert_eq!(
            find_key(text, "lights[1].attenuation.radius"),
            Some((5, 35))
        );
        assert_eq!(find_key(text, "lights[0].type"), Some((2, 1)));
    }

    #[test]
    fn path_at_names_the_enclosing_keys() {
        let text =
            "[[objects]]\nprimitive = \"sphere\"\n[objects.material]\ncolr = [1.0, 0.0, 0.0]\n";
        let at = text.find("colr").unwrap();
        assert_eq!(
            path_at(text, at).as_deref(),
            Some("objects[0].material.colr")
        );
        let text = "[[lights]]\nattenuation = { model = \"window\", radius = -2 }\n";
        let at = text.find("-2").unwrap();
        assert_eq!(
            path_at(text, at).as_deref(),
            Some("lights[0].attenuation.radius")
        );
    }

    #[test]
    fn falls_back_to_enclosing_key() {
        let text = "[camera]\nnear = 5.0\n";
        assert_eq!(find_key(text, "camera.far"), Some((1, 2)));
        assert_eq!(find_key(text, "camera.near"), Some((2, 1)));
    }
}
