//! Ascii PLY bodies: whitespace-separated values, errors with line numbers.

use super::header::{Element, Header, Kind};
use super::{Builder, Layout, Role};
use crate::mesh::text::{Tokens, check_utf8, shorten};
use crate::mesh::{Failure, Parsed};

/// Reads all elements of an ascii body into `out`.
pub(super) fn read(body: &[u8], header: &Header, layout: &Layout, out: &mut Builder) -> Parsed<()> {
    let text = check_utf8(body).map_err(|mut f| {
        f.line = f.line.map(|l| l + header.body_line - 1);
        f
    })?;
    let mut t = Tokens::new(text, header.body_line);
    for (e, el) in header.elements.iter().enumerate() {
        if e == layout.vertex {
            read_vertices(&mut t, el, &layout.vertex_roles, out)?;
        } else if e == layout.face {
            read_faces(&mut t, el, &layout.face_roles, out)?;
        } else if !el.props.is_empty() {
            for i in 0..el.count {
                for prop in &el.props {
                    skip_property(&mut t, prop.kind, el, i)?;
                }
            }
        }
    }
    if t.next_token().is_some() {
        return Err(Failure::at(
            t.line(),
            "unexpected data after the last element: the header's element counts do not match the data",
        ));
    }
    Ok(())
}

/// The next value, inside element number `i` of `el`.
fn value(t: &mut Tokens<'_>, el: &Element, i: usize) -> Parsed<f64> {
    let Some(token) = t.next_token() else {
        return Err(Failure::at(
            t.line(),
            format!(
                "unexpected end of file inside {} {i} of {}: the header's counts do not match \
                 the data (file truncated?)",
                el.name, el.count
            ),
        ));
    };
    token.parse::<f64>().map_err(|_| {
        let token = shorten(token);
        Failure::at(
            t.line(),
            format!("expected a number in {} {i}, found '{token}'", el.name),
        )
    })
}

/// The next value as an integer (counts, indices); integral decimals are accepted.
fn integer(t: &mut Tokens<'_>, el: &Element, i: usize) -> Parsed<i64> {
    let v = value(t, el, i)?;
    if v.fract() != 0.0 || v.abs() > 1e18 {
        let message = format!("expected an integer in {} {i}, found {v}", el.name);
        return Err(Failure::at(t.line(), message));
    }
    Ok(v as i64)
}

/// A list length.
fn list_len(t: &mut Tokens<'_>, el: &Element, i: usize) -> Parsed<usize> {
    let n = integer(t, el, i)?;
    usize::try_from(n).map_err(|_| {
        let message = format!("{} {i} has an invalid list length {n}", el.name);
        Failure::at(t.line(), message)
    })
}

/// Moves past one property value.
fn skip_property(t: &mut Tokens<'_>, kind: Kind, el: &Element, i: usize) -> Parsed<()> {
    let n = match kind {
        Kind::Scalar(_) => 1,
        // Each item needs a token, so this loop ends at the end of the text at the latest.
        Kind::List { .. } => list_len(t, el, i)?,
    };
    for _ in 0..n {
        value(t, el, i)?;
    }
    Ok(())
}

/// Reads the vertex element, checking that coordinates are finite.
fn read_vertices(
    t: &mut Tokens<'_>,
    el: &Element,
    roles: &[Role],
    out: &mut Builder,
) -> Parsed<()> {
    for i in 0..el.count {
        let mut p = [0.0; 3];
        let mut n = [0.0; 3];
        for (prop, role) in el.props.iter().zip(roles) {
            match (prop.kind, *role) {
                (Kind::Scalar(_), Role::Position(k)) => p[k] = value(t, el, i)?,
                (Kind::Scalar(_), Role::Normal(k)) => n[k] = value(t, el, i)?,
                (kind, _) => skip_property(t, kind, el, i)?,
            }
        }
        if !p.iter().all(|c| (*c as f32).is_finite()) {
            let message = format!(
                "vertex {i} has a non-finite coordinate ({}, {}, {})",
                p[0], p[1], p[2]
            );
            return Err(Failure::at(t.line(), message));
        }
        out.vertex(p, n);
    }
    Ok(())
}

/// Reads the face element.
fn read_faces(t: &mut Tokens<'_>, el: &Element, roles: &[Role], out: &mut Builder) -> Parsed<()> {
    for f in 0..el.count {
        for (prop, role) in el.props.iter().zip(roles) {
            if *role != Role::Indices {
                skip_property(t, prop.kind, el, f)?;
                continue;
            }
            out.start_face(f);
            for _ in 0..list_len(t, el, f)? {
                let v = integer(t, el, f)?;
                out.corner(v)
                    .map_err(|message| Failure::at(t.line(), message))?;
            }
        }
    }
    Ok(())
}
