//! The PLY header: format line, elements and their properties.

use super::super::text::shorten;
use super::super::{Failure, Parsed};

/// How the body is encoded.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Encoding {
    /// Whitespace-separated text.
    Ascii,
    /// Binary, little endian.
    BinaryLe,
    /// Binary, big endian.
    BinaryBe,
}

/// A PLY scalar type.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Scalar {
    /// `char` / `int8`.
    I8,
    /// `uchar` / `uint8`.
    U8,
    /// `short` / `int16`.
    I16,
    /// `ushort` / `uint16`.
    U16,
    /// `int` / `int32`.
    I32,
    /// `uint` / `uint32`.
    U32,
    /// `float` / `float32`.
    F32,
    /// `double` / `float64`.
    F64,
}

impl Scalar {
    /// The type named `name`, if it is a PLY type name.
    fn from_name(name: &str) -> Option<Scalar> {
        Some(match name {
            "char" | "int8" => Scalar::I8,
            "uchar" | "uint8" => Scalar::U8,
            "short" | "int16" => Scalar::I16,
            "ushort" | "uint16" => Scalar::U16,
            "int" | "int32" => Scalar::I32,
            "uint" | "uint32" => Scalar::U32,
            "float" | "float32" => Scalar::F32,
            "double" | "float64" => Scalar::F64,
            _ => return None,
        })
    }

    /// Size in bytes in a binary body.
    pub fn size(self) -> usize {
        match self {
            Scalar::I8 | Scalar::U8 => 1,
            Scalar::I16 | Scalar::U16 => 2,
            Scalar::I32 | Scalar::U32 | Scalar::F32 => 4,
            Scalar::F64 => 8,
        }
    }

    /// Whether this is an integer type.
    pub fn is_integer(self) -> bool {
        !matches!(self, Scalar::F32 | Scalar::F64)
    }
}

/// The type of a property.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Kind {
    /// One value.
    Scalar(Scalar),
    /// A count followed by that many items.
    List {
        /// Type of the count.
        count: Scalar,
        /// Type of each item.
        item: Scalar,
    },
}

impl Kind {
    /// Fewest bytes the property can take in a binary body.
    pub fn min_size(self) -> usize {
        match self {
            Kind::Scalar(s) => s.size(),
            Kind::List { count, .. } => count.size(),
        }
    }
}

/// A named property of an element.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) struct Property {
    /// Name, like `x` or `vertex_indices`.
    pub name: String,
    /// Type.
    pub kind: Kind,
}

/// An element declaration: name, count and properties in order.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) struct Element {
    /// Name, like `vertex` or `face`.
    pub name: String,
    /// How many the header claims.
    pub count: usize,
    /// Properties in file order.
    pub props: Vec<Property>,
    /// Header line of the declaration.
    pub line: usize,
}

/// A parsed header.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) struct Header {
    /// Body encoding.
    pub encoding: Encoding,
    /// Elements in file order.
    pub elements: Vec<Element>,
    /// Byte offset of the body.
    pub body_start: usize,
    /// Line number of the first body line (for ascii bodies).
    pub body_line: usize,
}

/// Parses the header at the start of `bytes`.
pub(crate) fn parse(bytes: &[u8]) -> Parsed<Header> {
    let mut pos = 0;
    let mut format = None;
    let mut elements: Vec<Element> = Vec::new();
    let mut n = 0;
    loop {
        n += 1;
        let (line, next) = next_line(bytes, pos, n)?;
        pos = next;
        if n == 1 {
            if line.trim_end() != "ply" {
                return Err(Failure::at(
                    1,
                    "not a PLY file: the first line must be 'ply'",
                ));
            }
            continue;
        }
        if header_line(line, n, &mut format, &mut elements)? {
            break;
        }
    }
    let Some(encoding) = format else {
        return Err(Failure::at(n, "PLY header has no 'format' line"));
    };
    Ok(Header {
        encoding,
        elements,
        body_start: pos,
        body_line: n + 1,
    })
}

/// Interprets header line `n` (after the first); returns whether it is `end_header`.
fn header_line(
    line: &str,
    n: usize,
    format: &mut Option<Encoding>,
    elements: &mut Vec<Element>,
) -> Parsed<bool> {
    let mut words = line.split_ascii_whitespace();
    match words.next() {
        None | Some("comment" | "obj_info") => {}
        Some("format") => *format = Some(parse_format(words, n)?),
        Some("element") => elements.push(parse_element(words, n)?),
        Some("property") => {
            let Some(element) = elements.last_mut() else {
                return Err(Failure::at(n, "'property' before any 'element'"));
            };
            element.props.push(parse_property(words, n)?);
        }
        Some("end_header") => return Ok(true),
        Some(other) => {
            let message = format!("unknown PLY header keyword '{}'", shorten(other));
            return Err(Failure::at(n, message));
        }
    }
    Ok(false)
}

/// The header line starting at `pos` (without `\r\n`) and the offset after it.
fn next_line(bytes: &[u8], pos: usize, n: usize) -> Parsed<(&str, usize)> {
    let rest = &bytes[pos.min(bytes.len())..];
    let Some(len) = rest.iter().position(|&b| b == b'\n') else {
        let what = if n == 1 {
            "not a PLY file"
        } else {
            "truncated PLY header"
        };
        return Err(Failure::at(n, format!("{what}: no 'end_header' line")));
    };
    let raw = &rest[..len];
    let raw = raw.strip_suffix(b"\r").unwrap_or(raw);
    let line = std::str::from_utf8(raw)
        .map_err(|_| Failure::at(n, "PLY header line is not valid UTF-8 text"))?;
    Ok((line, pos + len + 1))
}

/// `format ascii|binary_little_endian|binary_big_endian 1.0`.
fn parse_format<'a>(mut words: impl Iterator<Item = &'a str>, n: usize) -> Parsed<Encoding> {
    let encoding = match words.next() {
        Some("ascii") => Encoding::Ascii,
        Some("binary_little_endian") => Encoding::BinaryLe,
        Some("binary_big_endian") => Encoding::BinaryBe,
        Some(other) => {
            let other = shorten(other);
            return Err(Failure::at(n, format!("unknown PLY format '{other}'")));
        }
        None => return Err(Failure::at(n, "'format' without an encoding")),
    };
    match (words.next(), words.next()) {
        (Some("1.0" | "1"), None) => Ok(encoding),
        _ => Err(Failure::at(
            n,
            "unsupported PLY format version (expected 1.0)",
        )),
    }
}

/// `element NAME COUNT`.
fn parse_element<'a>(mut words: impl Iterator<Item = &'a str>, n: usize) -> Parsed<Element> {
    let (Some(name), Some(count), None) = (words.next(), words.next(), words.next()) else {
        return Err(Failure::at(n, "expected 'element NAME COUNT'"));
    };
    let count = count.parse::<usize>().map_err(|_| {
        let count = shorten(count);
        Failure::at(n, format!("invalid element count '{count}' for '{name}'"))
    })?;
    Ok(Element {
        name: name.to_string(),
        count,
        props: Vec::new(),
        line: n,
    })
}

/// `property TYPE NAME` or `property list COUNT_TYPE ITEM_TYPE NAME`.
fn parse_property<'a>(words: impl Iterator<Item = &'a str>, n: usize) -> Parsed<Property> {
    let words: Vec<&str> = words.collect();
    let scalar = |name: &str| {
        Scalar::from_name(name).ok_or_else(|| {
            let name = shorten(name);
            Failure::at(n, format!("unknown PLY property type '{name}'"))
        })
    };
    let (kind, name) = match words.as_slice() {
        ["list", count, item, name] => {
            let count = scalar(count)?;
            if !count.is_integer() {
                return Err(Failure::at(n, "list count type must be an integer type"));
            }
            (
                Kind::List {
                    count,
                    item: scalar(item)?,
                },
                name,
            )
        }
        [ty, name] if *ty != "list" => (Kind::Scalar(scalar(ty)?), name),
        _ => {
            let message = "expected 'property TYPE NAME' or 'property list COUNT_TYPE TYPE NAME'";
            return Err(Failure::at(n, message));
        }
    };
    Ok(Property {
        name: name.to_string(),
        kind,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_elements_and_properties() {
        let text = "ply\r\nformat binary_big_endian 1.0\r\ncomment hi\r\nelement vertex 2\r\n\
                    property double x\r\nproperty list ushort uint vertex_index\r\n\
                    element thing 0\r\nend_header\r\nBODY";
        let h = parse(text.as_bytes()).unwrap();
        assert_eq!(h.encoding, Encoding::BinaryBe);
        assert_eq!(h.elements.len(), 2);
        assert_eq!(h.elements[0].count, 2);
        assert_eq!(h.elements[0].props[0].kind, Kind::Scalar(Scalar::F64));
        let list = Kind::List {
            count: Scalar::U16,
            item: Scalar::U32,
        };
        assert_eq!(h.elements[0].props[1].kind, list);
        assert_eq!(&text.as_bytes()[h.body_start..], b"BODY");
        assert_eq!(h.body_line, 9);
    }

    /// Bad headers with the line and message text they must fail with.
    const BAD_HEADERS: [(&str, usize, &str); 11] = [
        ("plx\nend_header\n", 1, "not a PLY file"),
        (
            "ply\nformat ascii 1.0\nelement vertex\nend_header\n",
            3,
            "element NAME COUNT",
        ),
        (
            "ply\nformat ascii 1.0\nelement vertex -5\nend_header\n",
            3,
            "invalid element count",
        ),
        (
            "ply\nformat ascii 1.0\nproperty float x\nend_header\n",
            3,
            "before any 'element'",
        ),
        (
            "ply\nformat ascii 1.0\nelement v 1\nproperty quad x\n",
            4,
            "unknown PLY property type",
        ),
        (
            "ply\nformat ascii 1.0\nelement v 1\nproperty list float int i\n",
            4,
            "count type",
        ),
        ("ply\nformat ascii 2.0\n", 2, "version"),
        ("ply\nformat utf8 1.0\n", 2, "unknown PLY format"),
        (
            "ply\nformat ascii 1.0\nbogus\n",
            3,
            "unknown PLY header keyword 'bogus'",
        ),
        ("ply\nelement v 1\nend_header\n", 3, "no 'format' line"),
        (
            "ply\nformat ascii 1.0\nelement v 1\n",
            4,
            "truncated PLY header",
        ),
    ];

    #[test]
    fn header_errors_name_the_line() {
        let cases = BAD_HEADERS;
        for (text, line, message) in cases {
            let err = parse(text.as_bytes()).unwrap_err();
            assert_eq!(err.line, Some(line), "{text:?}: {err:?}");
            assert!(err.message.contains(message), "{text:?}: {err:?}");
        }
        let err = parse(b"ply\nformat ascii 1.0\ncomment \xff\n").unwrap_err();
        assert_eq!(err.line, Some(3));
        assert!(err.message.contains("not valid UTF-8"));
    }
}
