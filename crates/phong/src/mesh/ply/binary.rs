//! Binary PLY bodies (either byte order).

use super::header::{Element, Header, Kind, Property, Scalar};
use super::{Builder, Layout, Role};
use crate::mesh::{Failure, Parsed};

/// Why a value could not be read.
enum Stop {
    /// The data ended.
    Truncated,
    /// A negative list length.
    BadCount(i64),
    /// A bad face index (message from [`Builder::corner`]).
    Index(String),
}

/// A cursor over a binary body.
struct Reader<'a> {
    /// The whole body.
    data: &'a [u8],
    /// Offset of the next unread byte.
    pos: usize,
    /// Byte order of the values.
    big_endian: bool,
}

/// `N` bytes at the start of `b` in little-endian order (zeros where `b` is too short).
#[inline(always)]
fn bytes_at<const N: usize>(b: &[u8], big_endian: bool) -> [u8; N] {
    let mut array: [u8; N] = b.get(..N).and_then(|s| s.try_into().ok()).unwrap_or([0; N]);
    if big_endian {
        array.reverse();
    }
    array
}

/// The value of type `t` at the start of `b`, widened to `f64` (exact for PLY integers).
#[inline(always)]
fn scalar_at(b: &[u8], t: Scalar, big_endian: bool) -> f64 {
    let e = big_endian;
    match t {
        Scalar::I8 => f64::from(i8::from_le_bytes(bytes_at(b, e))),
        Scalar::U8 => f64::from(u8::from_le_bytes(bytes_at(b, e))),
        Scalar::I16 => f64::from(i16::from_le_bytes(bytes_at(b, e))),
        Scalar::U16 => f64::from(u16::from_le_bytes(bytes_at(b, e))),
        Scalar::I32 => f64::from(i32::from_le_bytes(bytes_at(b, e))),
        Scalar::U32 => f64::from(u32::from_le_bytes(bytes_at(b, e))),
        Scalar::F32 => f64::from(f32::from_le_bytes(bytes_at(b, e))),
        Scalar::F64 => f64::from_le_bytes(bytes_at(b, e)),
    }
}

/// The value of integer type `t` at the start of `b` (counts and indices).
#[inline]
fn int_at(b: &[u8], t: Scalar, big_endian: bool) -> i64 {
    let e = big_endian;
    match t {
        Scalar::I8 => i64::from(i8::from_le_bytes(bytes_at(b, e))),
        Scalar::U8 => i64::from(u8::from_le_bytes(bytes_at(b, e))),
        Scalar::I16 => i64::from(i16::from_le_bytes(bytes_at(b, e))),
        Scalar::U16 => i64::from(u16::from_le_bytes(bytes_at(b, e))),
        Scalar::I32 => i64::from(i32::from_le_bytes(bytes_at(b, e))),
        Scalar::U32 => i64::from(u32::from_le_bytes(bytes_at(b, e))),
        // The header only allows integer types for counts and indices.
        Scalar::F32 | Scalar::F64 => scalar_at(b, t, e) as i64,
    }
}

impl Reader<'_> {
    /// The rest of the data if it holds at least `n` bytes; moves past those `n`.
    #[inline]
    fn advance(&mut self, n: usize) -> Result<&[u8], Stop> {
        let rest = &self.data[self.pos..];
        if rest.len() < n {
            return Err(Stop::Truncated);
        }
        self.pos += n;
        Ok(rest)
    }

    /// The next value of type `t`, widened to `f64`.
    #[inline]
    fn value(&mut self, t: Scalar) -> Result<f64, Stop> {
        let big_endian = self.big_endian;
        Ok(scalar_at(self.advance(t.size())?, t, big_endian))
    }

    /// The next value of integer type `t`.
    #[inline]
    fn int(&mut self, t: Scalar) -> Result<i64, Stop> {
        let big_endian = self.big_endian;
        Ok(int_at(self.advance(t.size())?, t, big_endian))
    }

    /// Moves past `n` bytes.
    fn skip(&mut self, n: usize) -> Result<(), Stop> {
        match self.pos.checked_add(n) {
            Some(end) if end <= self.data.len() => {
                self.pos = end;
                Ok(())
            }
            _ => Err(Stop::Truncated),
        }
    }

    /// A list length whose `item`-typed entries fit in the remaining data.
    #[inline]
    fn list_len(&mut self, count: Scalar, item: Scalar) -> Result<usize, Stop> {
        let n = self.int(count)?;
        let n = usize::try_from(n).map_err(|_| Stop::BadCount(n))?;
        let remaining = self.data.len() - self.pos;
        if n.saturating_mul(item.size()) > remaining {
            return Err(Stop::Truncated);
        }
        Ok(n)
    }

    /// Moves past one property value.
    fn skip_property(&mut self, kind: Kind) -> Result<(), Stop> {
        match kind {
            Kind::Scalar(t) => self.skip(t.size()),
            Kind::List { count, item } => {
                let n = self.list_len(count, item)?;
                self.skip(n * item.size())
            }
        }
    }
}

/// Reads all elements of a binary body into `out`.
pub(super) fn read(
    body: &[u8],
    big_endian: bool,
    header: &Header,
    layout: &Layout,
    out: &mut Builder,
) -> Parsed<()> {
    let mut r = Reader {
        data: body,
        pos: 0,
        big_endian,
    };
    for (e, el) in header.elements.iter().enumerate() {
        let result = read_element(&mut r, e, el, layout, out);
        result.map_err(|(i, stop)| failure(&r, el, i, stop))?;
    }
    let rest = &body[r.pos..];
    if rest.iter().all(u8::is_ascii_whitespace) {
        Ok(())
    } else {
        Err(Failure::msg(format!(
            "{} bytes of unexpected data after the last element: \
             the header's element counts do not match the data",
            rest.len()
        )))
    }
}

/// Reads (or skips) element `e`, choosing the fast paths where the layout allows.
fn read_element(
    r: &mut Reader<'_>,
    e: usize,
    el: &Element,
    layout: &Layout,
    out: &mut Builder,
) -> Result<(), (usize, Stop)> {
    if e == layout.vertex {
        return match fixed_fields(el, &layout.vertex_roles) {
            Some(fixed) => read_fixed_vertices(r, el.count, &fixed, out),
            None => read_vertices(r, el, &layout.vertex_roles, out),
        };
    }
    if e != layout.face {
        return skip_element(r, el);
    }
    match el.props.as_slice() {
        [
            Property {
                kind:
                    Kind::List {
                        count: Scalar::U8,
                        item,
                    },
                ..
            },
        ] if matches!(item, Scalar::I32 | Scalar::U32) => {
            read_u8_int_faces(r, el.count, *item == Scalar::I32, out)
        }
        _ => read_faces(r, el, &layout.face_roles, out),
    }
}

/// The failure for `stop` inside element number `i` of `el`.
fn failure(r: &Reader<'_>, el: &Element, i: usize, stop: Stop) -> Failure {
    let (name, count) = (&el.name, el.count);
    Failure::msg(match stop {
        Stop::Truncated => format!(
            "truncated PLY file: the data ends inside {name} {i} of {count} \
             (body byte {}); the header's counts do not match the data",
            r.pos
        ),
        Stop::BadCount(n) => format!("{name} {i} has an invalid list length {n}"),
        Stop::Index(message) => message,
    })
}

/// Where the used fields lie in a fixed-size vertex record: `(offset, type)` of each.
struct Fixed {
    /// Record size.
    stride: usize,
    /// `x`, `y`, `z`.
    position: [(usize, Scalar); 3],
    /// `nx`, `ny`, `nz`, if read.
    normal: Option<[(usize, Scalar); 3]>,
}

/// The [`Fixed`] layout of a vertex element made of scalars only.
fn fixed_fields(el: &Element, roles: &[Role]) -> Option<Fixed> {
    let mut offset = 0;
    let mut position = [(0, Scalar::F32); 3];
    let mut normal = None::<[(usize, Scalar); 3]>;
    for (prop, &role) in el.props.iter().zip(roles) {
        let Kind::Scalar(t) = prop.kind else {
            return None;
        };
        match role {
            Role::Position(k) => position[k] = (offset, t),
            Role::Normal(k) => normal.get_or_insert([(0, Scalar::F32); 3])[k] = (offset, t),
            _ => {}
        }
        offset += t.size();
    }
    Some(Fixed {
        stride: offset,
        position,
        normal,
    })
}

/// Reads `count` fixed-size vertex records (the fast path of [`read_vertices`]).
fn read_fixed_vertices(
    r: &mut Reader<'_>,
    count: usize,
    fixed: &Fixed,
    out: &mut Builder,
) -> Result<(), (usize, Stop)> {
    let remaining = r.data.len() - r.pos;
    let total = fixed.stride.checked_mul(count).filter(|&t| t <= remaining);
    let Some(total) = total else {
        r.pos = r.data.len();
        return Err((remaining / fixed.stride.max(1), Stop::Truncated));
    };
    let records = &r.data[r.pos..r.pos + total];
    r.pos += total;
    let fields = fixed.position.iter().chain(fixed.normal.iter().flatten());
    let all_f32 = fields.into_iter().all(|f| f.1 == Scalar::F32);
    // One monomorphised loop per common case keeps type and byte-order tests out of it.
    let f32_le = |b: &[u8], _| f32::from_le_bytes(bytes_at(b, false));
    let f32_be = |b: &[u8], _| f32::from_be_bytes(bytes_at(b, false));
    let big_endian = r.big_endian;
    match (all_f32, big_endian) {
        (true, false) => vertices_with(records, fixed, out, f32_le),
        (true, true) => vertices_with(records, fixed, out, f32_be),
        _ => vertices_with(records, fixed, out, |b, t| {
            scalar_at(b, t, big_endian) as f32
        }),
    }
    Ok(())
}

/// The loop of [`read_fixed_vertices`], with `decode` reading one field.
#[inline(always)]
fn vertices_with(
    records: &[u8],
    fixed: &Fixed,
    out: &mut Builder,
    decode: impl Fn(&[u8], Scalar) -> f32,
) {
    for record in records.chunks_exact(fixed.stride.max(1)) {
        let get =
            |(offset, t): (usize, Scalar)| decode(record.get(offset..).unwrap_or_default(), t);
        let [x, y, z] = fixed.position;
        let p = [get(x), get(y), get(z)];
        let n = fixed
            .normal
            .map_or([0.0; 3], |[x, y, z]| [get(x), get(y), get(z)]);
        out.vertex_f32(p, n);
    }
}

/// Reads faces that are only a `list uchar int|uint` (the fast path of [`read_faces`]).
fn read_u8_int_faces(
    r: &mut Reader<'_>,
    count: usize,
    signed: bool,
    out: &mut Builder,
) -> Result<(), (usize, Stop)> {
    let le = |c: &[u8]| u32::from_le_bytes(bytes_at(c, false));
    let be = |c: &[u8]| u32::from_be_bytes(bytes_at(c, false));
    match (signed, r.big_endian) {
        (true, false) => faces_with(r, count, out, |c| i64::from(le(c) as i32)),
        (true, true) => faces_with(r, count, out, |c| i64::from(be(c) as i32)),
        (false, false) => faces_with(r, count, out, |c| i64::from(le(c))),
        (false, true) => faces_with(r, count, out, |c| i64::from(be(c))),
    }
}

/// The loop of [`read_u8_int_faces`], with `decode` reading one index.
#[inline(always)]
fn faces_with(
    r: &mut Reader<'_>,
    count: usize,
    out: &mut Builder,
    decode: impl Fn(&[u8]) -> i64,
) -> Result<(), (usize, Stop)> {
    let data = r.data;
    for f in 0..count {
        let n = data.get(r.pos).map(|&n| usize::from(n));
        let items = n.and_then(|n| data.get(r.pos + 1..r.pos + 1 + 4 * n));
        let Some(items) = items else {
            return Err((f, Stop::Truncated));
        };
        out.start_face(f);
        let result = match items {
            [a0, a1, a2, a3, b0, b1, b2, b3, c0, c1, c2, c3] => out.triangle([
                decode(&[*a0, *a1, *a2, *a3]),
                decode(&[*b0, *b1, *b2, *b3]),
                decode(&[*c0, *c1, *c2, *c3]),
            ]),
            _ => items
                .chunks_exact(4)
                .try_for_each(|c| out.corner(decode(c))),
        };
        result.map_err(|m| (f, Stop::Index(m)))?;
        r.pos += 1 + items.len();
    }
    Ok(())
}

/// Reads the vertex element; errors carry the vertex number.
fn read_vertices(
    r: &mut Reader<'_>,
    el: &Element,
    roles: &[Role],
    out: &mut Builder,
) -> Result<(), (usize, Stop)> {
    for i in 0..el.count {
        let mut p = [0.0; 3];
        let mut n = [0.0; 3];
        for (prop, role) in el.props.iter().zip(roles) {
            let step = match (prop.kind, *role) {
                (Kind::Scalar(t), Role::Position(k)) => r.value(t).map(|v| p[k] = v),
                (Kind::Scalar(t), Role::Normal(k)) => r.value(t).map(|v| n[k] = v),
                (kind, _) => r.skip_property(kind),
            };
            step.map_err(|stop| (i, stop))?;
        }
        out.vertex(p, n);
    }
    Ok(())
}

/// Reads the face element; errors carry the face number.
fn read_faces(
    r: &mut Reader<'_>,
    el: &Element,
    roles: &[Role],
    out: &mut Builder,
) -> Result<(), (usize, Stop)> {
    for f in 0..el.count {
        for (prop, role) in el.props.iter().zip(roles) {
            let step = match (prop.kind, *role) {
                (Kind::List { count, item }, Role::Indices) => {
                    out.start_face(f);
                    read_corners(r, count, item, out)
                }
                (kind, _) => r.skip_property(kind),
            };
            step.map_err(|stop| (f, stop))?;
        }
    }
    Ok(())
}

/// Reads one index list into the current face.
#[inline]
fn read_corners(
    r: &mut Reader<'_>,
    count: Scalar,
    item: Scalar,
    out: &mut Builder,
) -> Result<(), Stop> {
    let n = r.list_len(count, item)?;
    for _ in 0..n {
        out.corner(r.int(item)?).map_err(Stop::Index)?;
    }
    Ok(())
}

/// Moves past every instance of an element that is not needed.
fn skip_element(r: &mut Reader<'_>, el: &Element) -> Result<(), (usize, Stop)> {
    let fixed: Option<usize> = el
        .props
        .iter()
        .map(|p| match p.kind {
            Kind::Scalar(t) => Some(t.size()),
            Kind::List { .. } => None,
        })
        .sum();
    if let Some(size) = fixed {
        // Fixed-size (or property-less) elements are skipped in one step.
        let total = size.checked_mul(el.count).ok_or((0, Stop::Truncated))?;
        return r.skip(total).map_err(|stop| (0, stop));
    }
    for i in 0..el.count {
        for prop in &el.props {
            r.skip_property(prop.kind).map_err(|stop| (i, stop))?;
        }
    }
    Ok(())
}
