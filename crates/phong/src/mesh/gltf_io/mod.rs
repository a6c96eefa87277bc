//! glTF 2.0 reading (`.gltf` with external or data-URI buffers, `.glb`) and writing.
//!
//! The `gltf` crate parses and validates the JSON document; the binary data (GLB container,
//! buffers, accessors) is read by [`data`] with bounds checks of its own.
//!
//! Read: every primitive of mode `TRIANGLES` of every mesh instance in the default scene
//! (else the first scene; else all root nodes; else, without nodes, every mesh), with node
//! transforms applied: positions by the world matrix, normals by its inverse transpose, and
//! the winding flipped where the matrix mirrors. Normals are kept only if every primitive
//! has them; texture coordinates where any primitive has them (zeros for those without):
//! each primitive reads the `TEXCOORD_n` set its material's `baseColorTexture` names
//! (`texCoord`, 0 by default), and where that set is missing, `TEXCOORD_0` (or zeros) with a
//! warning.
//!
//! Materials (SPEC §6): every material of the document, in index order, with its base colour
//! factor and its `baseColorTexture` (PNG or JPEG, from a buffer view, a data URI or a file
//! beside the glTF file, with its sampler's wrap); each face keeps its primitive's material.
//! A texture whose image is missing or given only through an extension is a warning;
//! animations, skins and extensions we do not draw are ignored. Only an `extensionsRequired`
//! entry is an error.

mod data;
mod write;

use std::borrow::Cow;

use glam::{Mat3, Mat4, Vec2, Vec3};
use std::collections::{HashMap, HashSet};
use std::sync::Arc;

use super::text::check_utf8;
use super::{Failure, FileMaterial, Loaded, Mesh, MeshFormat, NO_MATERIAL, Parsed, Source};
use crate::texture::{TextureImage, TextureRef, Wrap, decode_texture};
pub(crate) use write::{encode_glb, encode_gltf};

/// Deepest node nesting accepted (deeper means a cycle, most likely).
const MAX_DEPTH: usize = 64;
/// Most node instances accepted in one scene.
const MAX_INSTANCES: usize = 100_000;
/// Most triangles accepted after instancing.
const MAX_TRIANGLES: usize = 50_000_000;
/// Most vertices accepted after instancing.
const MAX_VERTICES: usize = 50_000_000;

/// Parses a glTF or GLB file.
pub(crate) fn load(bytes: &[u8], format: MeshFormat, source: Source<'_>) -> Parsed<Loaded> {
    let glb = bytes.starts_with(b"glTF");
    if format == MeshFormat::Glb && !glb {
        return Err(Failure::msg(
            "not a GLB file: it does not start with 'glTF'",
        ));
    }
    let (json, blob) = if glb {
        data::split_glb(bytes)?
    } else {
        (bytes, None)
    };
    let doc = parse_document(json, !glb)?;
    let buffers = data::load_buffers(&doc, blob, source)?;
    let mut warnings = Vec::new();
    let materials = materials(&doc, &buffers, source, &mut warnings)?;
    let mut out = Collector {
        mesh: Mesh::default(),
        normals_complete: true,
        any_uvs: false,
        warnings,
        warned: HashSet::new(),
    };
    out.mesh.materials = materials;
    if doc.nodes().len() == 0 {
        for mesh in doc.meshes() {
            out.add_mesh(&mesh, Mat4::IDENTITY, &buffers)?;
        }
    }
    for (node, world) in instances(&doc)? {
        if let Some(mesh) = node.mesh() {
            out.add_mesh(&mesh, world, &buffers)?;
        }
    }
    let (mut mesh, warnings) = (out.mesh, out.warnings);
    if mesh.face_materials.iter().all(|&m| m == NO_MATERIAL) {
        mesh.face_materials.clear();
    }
    if !out.any_uvs {
        mesh.uvs.clear();
    }
    Ok(Loaded { mesh, warnings })
}

/// Every material of `doc` (see the module docs).
fn materials(
    doc: &gltf::Document,
    buffers: &[Cow<'_, [u8]>],
    source: Source<'_>,
    warnings: &mut Vec<Failure>,
) -> Parsed<Vec<FileMaterial>> {
    let mut decoded: HashMap<usize, Option<Arc<TextureImage>>> = HashMap::new();
    let mut out = Vec::new();
    for material in doc.materials() {
        let i = material.index().unwrap_or(0);
        let name = material
            .name()
            .map_or_else(|| format!("material{i}"), str::to_string);
        let pbr = material.pbr_metallic_roughness();
        let [r, g, b, _] = pbr.base_color_factor();
        let mut m = FileMaterial::gltf(&name, Vec3::new(r, g, b));
        if let Some(info) = pbr.base_color_texture() {
            let texture = info.texture();
            let image = match texture.source() {
                None => {
                    warnings.push(Failure::msg(format!(
                        "material '{name}': texture {} has no image we can read (an extension's \
                         only?); the material keeps its colour",
                        texture.index()
                    )));
                    None
                }
                Some(image) => {
                    let k = image.index();
                    if let Some(done) = decoded.get(&k) {
                        done.clone()
                    } else {
                        let bytes = data::image_bytes(&image, buffers, source)?;
                        let what = match image.source() {
                            gltf::image::Source::Uri { uri, .. } if !uri.starts_with("data:") => {
                                format!("image {k} ({})", super::text::shorten(uri))
                            }
                            _ => format!("image {k}"),
                        };
                        let value = match bytes {
                            None => {
                                warnings.push(Failure::msg(format!(
                                    "material '{name}': {what} not found; the material keeps its colour"
                                )));
                                None
                            }
                            Some(bytes) => Some(Arc::new(
                                decode_texture(&bytes, &what)
                                    .map_err(|e| Failure::msg(e.to_string()))?,
                            )),
                        };
                        decoded.insert(k, value.clone());
                        value
                    }
                }
            };
            let sampler = texture.sampler();
            let wrap = |mode| match mode {
                gltf::texture::WrappingMode::ClampToEdge => Wrap::ClampToEdge,
                gltf::texture::WrappingMode::MirroredRepeat => Wrap::MirroredRepeat,
                gltf::texture::WrappingMode::Repeat => Wrap::Repeat,
            };
            m.texture = image.map(|image| TextureRef {
                image,
                wrap: [wrap(sampler.wrap_s()), wrap(sampler.wrap_t())],
            });
        }
        out.push(m);
    }
    Ok(out)
}

/// What the crate's validation leaves to `Image::source`, which panics on it (found by
/// fuzzing): an image needs a `uri` or a `bufferView`, and one in a `bufferView` a `mimeType`.
fn check_images(root: &gltf::json::Root) -> Parsed<()> {
    for (i, image) in root.images.iter().enumerate() {
        let problem = match (&image.buffer_view, &image.uri, &image.mime_type) {
            (Some(_), _, None) => "has a bufferView but no mimeType",
            (None, None, _) => "has neither a uri nor a bufferView",
            _ => continue,
        };
        return Err(Failure::msg(format!("invalid glTF: image {i} {problem}")));
    }
    Ok(())
}

/// Parses and validates the JSON document; `text_file` gives errors a line.
fn parse_document(json: &[u8], text_file: bool) -> Parsed<gltf::Document> {
    let text = check_utf8(json).map_err(|f| match text_file {
        true => f,
        false => Failure::msg("the GLB JSON chunk is not valid UTF-8"),
    })?;
    let root: gltf::json::Root = gltf::json::deserialize::from_str(text).map_err(|e| {
        let message = format!("invalid glTF JSON: {e}");
        match text_file && e.line() > 0 {
            true => Failure::at(e.line(), message),
            false => Failure::msg(message),
        }
    })?;
    check_position_accessors(&root)?;
    check_images(&root)?;
    if let Some(ext) = root.extensions_required.first() {
        return Err(Failure::msg(format!(
            "the file requires extension {}, which phong cannot honour",
            super::text::shorten(ext)
        )));
    }
    // The crate's validation, less one rule the glTF 2.0 specification does not make: an
    // accessor without a buffer view is valid and holds zeros (§3.6.2.4; `data` reads it so).
    use gltf::json::validation::{Error, Validate};
    let mut errors = Vec::new();
    root.validate(&root, gltf::json::Path::new, &mut |path, error| {
        let path = path().to_string();
        let zeros = matches!(error, Error::Missing)
            && path.starts_with("accessors[")
            && path.ends_with("].bufferView");
        if !zeros {
            errors.push(format!("{path}: {error}"));
        }
    });
    if errors.is_empty() {
        return Ok(gltf::Document::from_json_without_validation(root));
    }
    let mut message = format!("invalid glTF: {}", errors.join("; "));
    if message.len() > 300 {
        let cut = (0..=300)
            .rev()
            .find(|&i| message.is_char_boundary(i))
            .unwrap_or(0);
        message.truncate(cut);
        message += "...";
    }
    Err(Failure::msg(message))
}

/// Checks the `POSITION` accessor indices, which `gltf` validation indexes unchecked.
fn check_position_accessors(root: &gltf::json::Root) -> Parsed<()> {
    let key = gltf::json::validation::Checked::Valid(gltf::json::mesh::Semantic::Positions);
    for (m, mesh) in root.meshes.iter().enumerate() {
        for (p, prim) in mesh.primitives.iter().enumerate() {
            let Some(index) = prim.attributes.get(&key) else {
                continue;
            };
            if index.value() >= root.accessors.len() {
                return Err(Failure::msg(format!(
                    "mesh {m} primitive {p}: POSITION refers to accessor {}, but there are only {}",
                    index.value(),
                    root.accessors.len()
                )));
            }
        }
    }
    Ok(())
}

/// Every node instance of the scene with its world matrix (see the module docs).
fn instances(doc: &gltf::Document) -> Parsed<Vec<(gltf::Node<'_>, Mat4)>> {
    let roots: Vec<gltf::Node<'_>> = match doc.default_scene().or_else(|| doc.scenes().next()) {
        Some(scene) => scene.nodes().collect(),
        None => {
            let mut is_child = vec![false; doc.nodes().len()];
            doc.nodes()
                .flat_map(|n| n.children())
                .for_each(|c| is_child[c.index()] = true);
            doc.nodes().filter(|n| !is_child[n.index()]).collect()
        }
    };
    let mut stack: Vec<_> = roots
        .into_iter()
        .rev()
        .map(|n| (n, Mat4::IDENTITY, 0))
        .collect();
    let mut out = Vec::new();
    while let Some((node, parent, depth)) = stack.pop() {
        if depth > MAX_DEPTH {
            let message = format!("node hierarchy is deeper than {MAX_DEPTH} levels (cyclic?)");
            return Err(Failure::msg(message));
        }
        if out.len() >= MAX_INSTANCES {
            return Err(Failure::msg(format!(
                "more than {MAX_INSTANCES} node instances"
            )));
        }
        let world = parent * Mat4::from_cols_array_2d(&node.transform().matrix());
        stack.extend(node.children().map(|c| (c, world, depth + 1)));
        out.push((node, world));
    }
    Ok(out)
}

/// One primitive's data in its own space.
struct Part {
    /// Positions.
    positions: Vec<Vec3>,
    /// Normals, one per position, if the primitive has them.
    normals: Option<Vec<Vec3>>,
    /// Texture coordinates, one per position, if the primitive has them: the set its
    /// material's texture names, else `TEXCOORD_0` (see `missing_set`).
    uvs: Option<Vec<Vec2>>,
    /// The set the material's texture names and the primitive lacks, if so.
    missing_set: Option<u32>,
    /// The primitive's material, if it has one.
    material: u32,
    /// Triangle list indices (a multiple of 3, all in range).
    indices: Vec<u32>,
}

/// Reads and checks one primitive.
fn read_primitive(prim: &gltf::Primitive<'_>, buffers: &[Cow<'_, [u8]>]) -> Parsed<Part> {
    let position = prim
        .get(&gltf::Semantic::Positions)
        .ok_or_else(|| Failure::msg("no POSITION attribute"))?;
    let positions = data::read_vec3(&position, buffers, "POSITION")?;
    let normals = match prim.get(&gltf::Semantic::Normals) {
        Some(acc) => Some(data::read_vec3(&acc, buffers, "NORMAL")?),
        None => None,
    };
    let set = texcoord_set(prim);
    let (accessor, missing_set) = match prim.get(&gltf::Semantic::TexCoords(set)) {
        Some(acc) => (Some(acc), None),
        None if set != 0 => (prim.get(&gltf::Semantic::TexCoords(0)), Some(set)),
        None => (None, None),
    };
    let uvs = match accessor {
        Some(acc) => Some(data::read_texcoords(&acc, buffers)?),
        None => None,
    };
    let n = positions.len();
    if let Some(len) = normals.as_ref().map(Vec::len).filter(|&len| len != n) {
        return Err(Failure::msg(format!("{len} normals for {n} positions")));
    }
    if let Some(len) = uvs.as_ref().map(Vec::len).filter(|&len| len != n) {
        return Err(Failure::msg(format!(
            "{len} texture coordinates for {n} positions"
        )));
    }
    let indices = match prim.indices() {
        Some(acc) => data::read_indices(&acc, buffers)?,
        None => (0..u32::try_from(n).unwrap_or(u32::MAX)).collect(),
    };
    if indices.len() % 3 != 0 {
        let message = format!("{} indices do not make whole triangles", indices.len());
        return Err(Failure::msg(message));
    }
    if let Some(bad) = indices.iter().find(|&&i| i as usize >= n) {
        return Err(Failure::msg(format!(
            "index {bad} is out of range: the primitive has {n} vertices"
        )));
    }
    let material = prim.material().index().map_or(NO_MATERIAL, |i| i as u32);
    Ok(Part {
        positions,
        normals,
        uvs,
        missing_set,
        material,
        indices,
    })
}

/// The `TEXCOORD_n` set the primitive's material samples its base colour texture by (`texCoord`,
/// 0 without a material or texture).
fn texcoord_set(prim: &gltf::Primitive<'_>) -> u32 {
    let material = prim.material();
    let info = material.pbr_metallic_roughness().base_color_texture();
    info.map_or(0, |info| info.tex_coord())
}

/// Accumulates the transformed primitives into one mesh.
struct Collector {
    /// The merged mesh so far.
    mesh: Mesh,
    /// Whether every primitive so far had normals.
    normals_complete: bool,
    /// Whether any primitive so far had texture coordinates.
    any_uvs: bool,
    /// The warnings so far (the materials', then the primitives').
    warnings: Vec<Failure>,
    /// The (mesh, primitive) pairs warned about, so an instanced mesh warns once.
    warned: HashSet<(usize, usize)>,
}

impl Collector {
    /// Adds the triangle primitives of one mesh instance.
    fn add_mesh(
        &mut self,
        mesh: &gltf::Mesh<'_>,
        world: Mat4,
        buffers: &[Cow<'_, [u8]>],
    ) -> Parsed<()> {
        for prim in mesh.primitives() {
            if prim.mode() != gltf::mesh::Mode::Triangles {
                continue;
            }
            let part = read_primitive(&prim, buffers).map_err(|mut f| {
                f.message = format!(
                    "mesh {} primitive {}: {}",
                    mesh.index(),
                    prim.index(),
                    f.message
                );
                f
            })?;
            let set = part.missing_set;
            if let Some(set) = set.filter(|_| self.warned.insert((mesh.index(), prim.index()))) {
                let material = prim.material();
                let name = material.name().map_or_else(
                    || format!("material{}", material.index().unwrap_or(0)),
                    str::to_string,
                );
                let fallback = match part.uvs {
                    Some(_) => "TEXCOORD_0 is used instead",
                    None => "it has no texture coordinates (zeros)",
                };
                self.warnings.push(Failure::msg(format!(
                    "mesh {} primitive {}: material '{name}' samples its texture by \
                     TEXCOORD_{set}, which the primitive does not have; {fallback}",
                    mesh.index(),
                    prim.index()
                )));
            }
            self.append(part, world)?;
        }
        Ok(())
    }

    /// Appends `part` transformed by `world`.
    fn append(&mut self, part: Part, world: Mat4) -> Parsed<()> {
        let base = u32::try_from(self.mesh.positions.len() + part.positions.len())
            .map(|end| end - part.positions.len() as u32)
            .map_err(|_| Failure::msg("too many vertices for 32-bit indices"))?;
        let triangles = self.mesh.indices.len() + part.indices.len() / 3;
        let vertices = self.mesh.positions.len() + part.positions.len();
        if triangles > MAX_TRIANGLES || vertices > MAX_VERTICES {
            let message = format!(
                "more than {MAX_TRIANGLES} triangles or {MAX_VERTICES} vertices after instancing"
            );
            return Err(Failure::msg(message));
        }
        if world == Mat4::IDENTITY {
            // The common case, kept bit-exact.
            return self.extend(part, Mat3::IDENTITY, false, base, |p| p);
        }
        let linear = Mat3::from_mat4(world);
        let det = linear.determinant();
        let normal_matrix = match det != 0.0 && det.is_finite() {
            true => linear.inverse().transpose(),
            false => Mat3::ZERO,
        };
        let flip = det < 0.0;
        self.extend(part, normal_matrix, flip, base, |p| {
            world.transform_point3(p)
        })
    }

    /// Appends `part` with positions mapped by `position`, normals by `normal_matrix`
    /// (identity: unchanged), offsetting indices by `base` and flipping the winding if asked.
    fn extend(
        &mut self,
        part: Part,
        normal_matrix: Mat3,
        flip: bool,
        base: u32,
        position: impl Fn(Vec3) -> Vec3,
    ) -> Parsed<()> {
        let count = part.positions.len();
        self.mesh
            .positions
            .extend(part.positions.into_iter().map(position));
        match part.uvs {
            Some(uvs) => {
                self.any_uvs = true;
                self.mesh.uvs.extend(uvs);
            }
            None => self
                .mesh
                .uvs
                .resize(self.mesh.uvs.len() + count, Vec2::ZERO),
        }
        let triangles = self.mesh.indices.len() + part.indices.len() / 3;
        self.mesh.face_materials.resize(triangles, part.material);
        match part.normals {
            Some(normals) if self.normals_complete => {
                let identity = normal_matrix == Mat3::IDENTITY;
                let map = |n: Vec3| {
                    if identity {
                        n
                    } else {
                        (normal_matrix * n).normalize_or_zero()
                    }
                };
                self.mesh.normals.extend(normals.into_iter().map(map));
            }
            Some(_) => {}
            None => {
                self.normals_complete = false;
                self.mesh.normals = Vec::new();
            }
        }
        for t in part.indices.chunks_exact(3) {
            let [a, b, c] = [t[0] + base, t[1] + base, t[2] + base];
            self.mesh
                .indices
                .push(if flip { [a, c, b] } else { [a, b, c] });
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests;
