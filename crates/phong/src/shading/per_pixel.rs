//! Per-pixel Phong shading (SPEC §2): position and normal interpolated perspective-correctly,
//! the normal renormalised, and the model evaluated at every visible pixel, [`LANES`] pixels at
//! a time through the kernel of [`super::kernel`].
//!
//! A tile builds, for each triangle that won a pixel there, planes of world position and normal
//! ([`PhongTri`]). Its visible pixels are then gathered into packets of [`LANES`]: a run of
//! consecutive pixels of one row that shows at most two triangles becomes one *span* packet
//! (both triangles' planes evaluated for every lane, each lane keeping its own triangle's
//! values), and any other pixel is gathered one by one. Both give the same values per pixel.

use super::kernel::{FoldedMaterial, LightingCtx, MaterialLanes, lane_terms, light_lanes};
use super::lanes::{LANES, Lane, Lane3};
use super::phong::{Material, lighting_direction, lighting_directions};
use super::sample::{Sample, store};
use super::texturing::{UvPlanes, texel};
use crate::color::{Encoding, pack_rgba, quantize_linear_lanes};
use crate::pipeline::TILE;
use crate::pipeline::front::TriStore;
use crate::pipeline::interp::Planes;
use crate::pipeline::raster::{NO_TRIANGLE, Triangles};
use crate::pipeline::sample_planes::TILE_PIXELS;
use crate::pipeline::segment::Segment;
use crate::pipeline::setup::ScreenTri;

use crate::shadow::Occluders;
use crate::world::World;
use glam::Vec3;

/// The frame's inputs of per-pixel shading.
pub(crate) struct PhongInputs<'a> {
    /// Each material folded under the ambient light.
    pub folded: Vec<FoldedMaterial>,
    /// The materials as given (their `Cd` is the unlit image).
    pub materials: &'a [Material],
    /// The lights, the eye and the specular model, prepared for the kernel.
    pub lighting: LightingCtx,
    /// Only the 8-bit linear final image is written: packets quantise all lanes at once.
    pub fast_store: bool,
    /// The background's packed word in the frame's encoding.
    pub background_word: u32,
    /// The final image's encoding.
    pub encoding: Encoding,
    /// The frame's shadow casters, when it has shadows.
    pub shadows: Option<&'a Occluders>,
    /// The world (its lights and triangles, for the shadow rays; its textures).
    pub world: &'a World,
    /// Whether any material has a texture.
    pub textured: bool,
}

/// A tile's per-pixel working memory.
#[derive(Default)]
pub(crate) struct PhongScratch {
    /// The planes of the triangles that won a pixel of the tile, by slot.
    pub planes: Vec<PhongTri>,
    /// The plane slot of each entry of the tile's list that won a pixel.
    slot_of_entry: Vec<u32>,
}

impl PhongScratch {
    /// Builds planes for the triangles of `list` that won a pixel of the `w × h` tile, in order
    /// of first win, and turns `shown` from what the rasteriser left (each pixel's winner as
    /// a position in `list`) into each pixel's plane slot, in place ([`NO_TRIANGLE`] stays).
    /// Most triangles of a dense mesh win nothing and get no planes.
    #[inline(always)]
    pub fn prepare(
        &mut self,
        world: &World,
        tris: &TriStore,
        list: &[u32],
        shown: &mut [u32; TILE_PIXELS],
        [w, h]: [usize; 2],
    ) {
        self.slot_of_entry.clear();
        self.slot_of_entry.resize(list.len(), NO_TRIANGLE);
        self.planes.clear();
        for y in 0..h {
            for pixel in &mut shown[y * TILE..y * TILE + w] {
                if *pixel != NO_TRIANGLE {
                    let slot = &mut self.slot_of_entry[*pixel as usize];
                    if *slot == NO_TRIANGLE {
                        *slot = self.planes.len() as u32;
                        let t = tris.tri(list[*pixel as usize]);
                        self.planes.push(PhongTri::new(world, t));
                    }
                    *pixel = *slot;
                }
            }
        }
    }

    /// The plane slot of list entry `entry`, adding the triangle's planes when it has none yet
    /// (for the fragments of multisampled pixels, after [`PhongScratch::prepare`]).
    #[inline(always)]
    pub fn slot(&mut self, world: &World, tris: &TriStore, list: &[u32], entry: u32) -> u32 {
        let slot = &mut self.slot_of_entry[entry as usize];
        if *slot == NO_TRIANGLE {
            *slot = self.planes.len() as u32;
            self.planes
                .push(PhongTri::new(world, tris.tri(list[entry as usize])));
        }
        *slot
    }
}

/// Which lanes of a run of [`LANES`] pixels show which of (at most) two triangles.
#[derive(Clone, Copy)]
pub(crate) struct TwoTriangleRun {
    /// Bit k: pixel k is covered.
    pub covered: u32,
    /// The second triangle (plane slot), or [`NO_TRIANGLE`] when there is one.
    second: u32,
    /// Bit k: pixel k shows the second triangle.
    second_lanes: u32,
}

/// For the run of plane slots `slots` whose first pixel shows `first`: the run's layout if it
/// shows no third triangle, else the first lane that shows one.
#[inline(always)]
pub(crate) fn two_triangle_run(first: u32, slots: &[u32; LANES]) -> Result<TwoTriangleRun, usize> {
    let mut second = NO_TRIANGLE;
    let (mut covered, mut second_lanes) = (0u32, 0u32);
    for (k, &id) in slots.iter().enumerate() {
        if id != first && id != NO_TRIANGLE && second == NO_TRIANGLE {
            second = id;
        }
        if id != first && id != second && id != NO_TRIANGLE {
            return Err(k);
        }
        covered |= ((id != NO_TRIANGLE) as u32) << k;
        second_lanes |= ((id == second && id != first) as u32) << k;
    }
    Ok(TwoTriangleRun {
        covered,
        second,
        second_lanes,
    })
}

/// Up to [`LANES`] Phong-shaded pixels gathered for one pass of the batch kernel.
#[derive(Default)]
pub(crate) struct Packet {
    /// Lanes filled.
    pub count: usize,
    /// Set by [`Packet::set_span`]: lane k is pixel (x + k, y) of triangle `slot[0]`, or of
    /// `run.second` where `run.second_lanes` says so, and the background where not covered.
    run: Option<TwoTriangleRun>,
    /// Each lane's segment-local output pixel.
    index: [usize; LANES],
    /// Each lane's material.
    material: [u32; LANES],
    /// Each lane's plane slot (its triangle among the tile's [`PhongTri`]s).
    slot: [u32; LANES],
    /// Each lane's pixel.
    xy: [[i32; 2]; LANES],
    /// Each lane's shading point, in pixels from its pixel's centre (fragments of
    /// multisampled pixels; see [`Packet::push_at`]).
    sub: [[f32; 2]; LANES],
    /// World position.
    p: Lane3,
    /// Shading normal (unnormalised until the flush).
    n: Lane3,
    /// The folded ambient term.
    ambient: Lane3,
    /// +1 for a front face, −1 for a back face.
    sign: [f32; LANES],
    /// The rest of each lane's material.
    m: MaterialLanes,
    /// With shadows: each light's visibility per lane.
    visibility: Vec<Lane>,
    /// Each lane's `shadow` value (1 without shadows).
    shadow: ShadowLanes,
    /// With textures: each lane's filtered texel (multiplying its `Cd`).
    texel: Lane3,
}

/// The lanes' `shadow` values: no shadow (1) until a frame with shadows sets them.
#[derive(Clone, Copy)]
struct ShadowLanes(Lane);

impl Default for ShadowLanes {
    fn default() -> Self {
        ShadowLanes([1.0; LANES])
    }
}

/// What per-pixel Phong needs of a screen triangle: planes of world position and normal
/// (see [`Planes`]), its facing and its material.
pub(crate) struct PhongTri {
    planes: Planes<6>,
    sign: f32,
    material: u32,
    /// The source triangle (whose face normal shadow rays leave along).
    source: u32,
    /// The texture coordinates' planes, where the material has a texture.
    uv: Option<UvPlanes>,
}

impl PhongTri {
    /// The planes of the screen triangle `t`.
    pub fn new(w: &World, t: &ScreenTri) -> Self {
        let vi = w.triangles[t.source as usize].map(|v| v as usize);
        let attrs = t.bary.map(|b| {
            let p = w.positions[vi[0]] * b.x + w.positions[vi[1]] * b.y + w.positions[vi[2]] * b.z;
            let n = w.normals[vi[0]] * b.x + w.normals[vi[1]] * b.y + w.normals[vi[2]] * b.z;
            [p.x, p.y, p.z, n.x, n.y, n.z]
        });
        let material = w.triangle_material[t.source as usize];
        let textured = w.materials[material as usize].texture.is_some();
        PhongTri {
            planes: Planes::new(t, attrs),
            sign: if t.back_facing { -1.0 } else { 1.0 },
            material,
            source: t.source,
            uv: textured.then(|| UvPlanes::new(w, t)),
        }
    }
}

impl Packet {
    /// Adds output pixel `i`, at (x, y), covered by plane slot `slot`.
    #[inline(always)]
    pub fn push(&mut self, slot: u32, i: usize, x: i32, y: i32) {
        let k = self.count;
        self.slot[k] = slot;
        self.xy[k] = [x, y];
        self.index[k] = i;
        self.count += 1;
    }

    /// Fills every lane with consecutive pixels of one row laid out as `run`, the first covered
    /// by slot `slot`, from output pixel `i` at (x, y).
    #[inline(always)]
    pub fn set_span(&mut self, slot: u32, run: TwoTriangleRun, i: usize, x: i32, y: i32) {
        self.count = LANES;
        self.run = Some(run);
        self.slot[0] = slot;
        self.xy[0] = [x, y];
        for k in 0..LANES {
            self.index[k] = i + k;
        }
    }

    /// [`Packet::interpolate`] for a span: the planes are shared, so every lane's arithmetic
    /// is the same and vectorises.
    #[inline(always)]
    fn interpolate_span(
        &mut self,
        run: TwoTriangleRun,
        tris: &[PhongTri],
        folded: &[FoldedMaterial],
    ) {
        let (x, y) = (self.xy[0][0], self.xy[0][1]);
        let first = &tris[self.slot[0] as usize];
        fill_lanes(first, x, y, &mut self.p, &mut self.n);
        let m = &folded[first.material as usize];
        for c in 0..3 {
            self.ambient[c] = [m.ambient[c]; LANES];
            self.m.kd_cd[c] = [m.kd_cd[c]; LANES];
            self.m.ks_cs[c] = [m.ks_cs[c]; LANES];
        }
        self.m.shininess = [m.shininess; LANES];
        self.sign = [first.sign; LANES];
        self.material = [first.material; LANES];
        if run.second == NO_TRIANGLE {
            return;
        }
        // The second triangle's lanes, kept where it won (bit masks compile to selects).
        let t = &tris[run.second as usize];
        let m = &folded[t.material as usize];
        let (mut p, mut n) = ([[0.0; LANES]; 3], [[0.0; LANES]; 3]);
        fill_lanes(t, x, y, &mut p, &mut n);
        let mut mine = [0u32; LANES];
        for (k, bits) in mine.iter_mut().enumerate() {
            *bits = 0u32.wrapping_sub((run.second_lanes >> k) & 1);
        }
        #[inline(always)]
        fn pick(dst: &mut Lane, src: &Lane, mine: &[u32; LANES]) {
            for k in 0..LANES {
                dst[k] =
                    f32::from_bits((src[k].to_bits() & mine[k]) | (dst[k].to_bits() & !mine[k]));
            }
        }
        for c in 0..3 {
            pick(&mut self.p[c], &p[c], &mine);
            pick(&mut self.n[c], &n[c], &mine);
            pick(&mut self.ambient[c], &[m.ambient[c]; LANES], &mine);
            pick(&mut self.m.kd_cd[c], &[m.kd_cd[c]; LANES], &mine);
            pick(&mut self.m.ks_cs[c], &[m.ks_cs[c]; LANES], &mine);
        }
        pick(&mut self.m.shininess, &[m.shininess; LANES], &mine);
        pick(&mut self.sign, &[t.sign; LANES], &mine);
        for (material, &mine) in self.material.iter_mut().zip(&mine) {
            *material = (t.material & mine) | (*material & !mine);
        }
    }

    /// Lane `k` at offset (dx, dy) from the origin of `t`'s planes.
    #[inline(always)]
    fn set_lane(&mut self, k: usize, t: &PhongTri, m: &FoldedMaterial, dx: f32, dy: f32) {
        let pl = &t.planes;
        let inv = 1.0 / (pl.q[0] + pl.q[1] * dx + pl.q[2] * dy);
        for c in 0..3 {
            let (a, b) = (&pl.a[c], &pl.a[c + 3]);
            self.p[c][k] = (a[0] + a[1] * dx + a[2] * dy) * inv;
            self.n[c][k] = (b[0] + b[1] * dx + b[2] * dy) * inv;
            self.ambient[c][k] = m.ambient[c];
        }
        self.sign[k] = t.sign;
        self.material[k] = t.material;
        self.m.set(k, m);
    }

    /// Evaluates each lane's planes: position, unnormalised normal, facing and material.
    #[inline(always)]
    fn interpolate(&mut self, tris: &[PhongTri], folded: &[FoldedMaterial]) {
        if let Some(run) = self.run {
            return self.interpolate_span(run, tris, folded);
        }
        for k in 0..self.count {
            let t = &tris[self.slot[k] as usize];
            let dx = (self.xy[k][0] - t.planes.origin[0]) as f32;
            let dy = (self.xy[k][1] - t.planes.origin[1]) as f32;
            self.set_lane(k, t, &folded[t.material as usize], dx, dy);
        }
    }

    /// With shadows, each light's visibility in each shown lane (a lookup or a shadow ray per
    /// lane and light that can light it) and the lanes' `shadow` values; false without
    /// shadows. The same values as `shadow::visibility_of` lane by lane, taken light by light so
    /// that one light's map serves the packet's neighbouring points while they are in cache.
    #[inline(always)]
    fn see(&mut self, inputs: &PhongInputs, tris: &[PhongTri]) -> bool {
        let Some(occluders) = inputs.shadows else {
            return false;
        };
        let lights = &inputs.world.lights;
        self.visibility.resize(lights.len(), [1.0; LANES]);
        // Each shown lane's face normal (lanes of one triangle share the last one computed).
        let mut faces: Lane3 = [[0.0; LANES]; 3];
        let mut face_of: Option<(u32, Vec3)> = None;
        let mut shown_lanes = 0u32;
        for k in 0..LANES {
            let (shown, slot) = self.lane_slot(k);
            if !shown {
                continue;
            }
            shown_lanes |= 1 << k;
            let source = tris[slot as usize].source;
            let face = match face_of {
                Some((s, face)) if s == source => face,
                _ => {
                    let face = inputs.world.face_normal(source as usize);
                    face_of = Some((source, face));
                    face
                }
            };
            for (lanes, c) in faces.iter_mut().zip(face.to_array()) {
                lanes[k] = c;
            }
        }
        // Each lane's running mean of its visibilities (`shadow::MeanVisibility` lane-parallel).
        let (mut sum, mut count) = ([0.0f32; LANES], [0u32; LANES]);
        for (i, light) in lights.iter().enumerate() {
            let visibility = &mut self.visibility[i];
            if !occluders.casts(i) {
                *visibility = [1.0; LANES];
                continue;
            }
            if let Some(maps) = occluders.light_maps(i) {
                // The lanes' lookups in this light's maps at once: the directions first.
                let (to_light, looked_up) =
                    lighting_directions(light, &self.p, &self.n, shown_lanes);
                let lit = maps.visibility_lanes(&self.p, &faces, &to_light, looked_up);
                for k in 0..LANES {
                    let looked = (looked_up >> k) & 1 == 1;
                    visibility[k] = if looked { lit[k] } else { 1.0 };
                    sum[k] = if looked { sum[k] + lit[k] } else { sum[k] };
                    count[k] += looked as u32;
                }
                continue;
            }
            for k in 0..LANES {
                visibility[k] = 1.0;
                if (shown_lanes >> k) & 1 == 0 {
                    continue;
                }
                let lane = |v: &Lane3| Vec3::new(v[0][k], v[1][k], v[2][k]);
                let (p, n) = (lane(&self.p), lane(&self.n));
                if let Some(to_light) = lighting_direction(light, p, n) {
                    let v = occluders.visibility(i, p, lane(&faces), to_light);
                    visibility[k] = v;
                    sum[k] += v;
                    count[k] += 1;
                }
            }
        }
        for k in 0..LANES {
            self.shadow.0[k] = if count[k] == 0 {
                1.0
            } else {
                sum[k] / count[k] as f32
            };
        }
        true
    }

    /// Whether lane `k` shows a triangle, and its plane slot.
    #[inline(always)]
    fn lane_slot(&self, k: usize) -> (bool, u32) {
        match self.run {
            Some(run) => {
                let second = (run.second_lanes >> k) & 1 == 1;
                let slot = if second { run.second } else { self.slot[0] };
                ((run.covered >> k) & 1 == 1, slot)
            }
            None => (k < self.count, self.slot[k]),
        }
    }

    /// With textures: each shown lane's texel at its shading point (`sub` offsets for the
    /// fragments of multisampled pixels), multiplying its `kd·Cd` and, where `Ca` follows
    /// `Cd`, its ambient term (SPEC §6).
    #[inline(never)]
    fn apply_textures(&mut self, inputs: &PhongInputs, tris: &[PhongTri], sub: bool) {
        for k in 0..LANES {
            let (shown, slot) = self.lane_slot(k);
            let t = shown.then(|| &tris[slot as usize]);
            let Some((t, Some(uv))) = t.map(|t| (t, &t.uv)) else {
                for c in 0..3 {
                    self.texel[c][k] = 1.0;
                }
                continue;
            };
            let xy = match self.run {
                Some(_) => [self.xy[0][0] + k as i32, self.xy[0][1]],
                None => self.xy[k],
            };
            let offset = if sub { self.sub[k] } else { [0.0; 2] };
            let (at, d) = uv.at(xy, offset);
            let material = &inputs.materials[t.material as usize];
            let value = texel(inputs.world, material, at, &d);
            for c in 0..3 {
                self.texel[c][k] = value[c];
                self.m.kd_cd[c][k] *= value[c];
                if material.ambient_textured {
                    self.ambient[c][k] *= value[c];
                }
            }
        }
    }

    /// Lane `k`'s ambient term and unlit colour (its `Cd`, times its texel with textures).
    #[inline(always)]
    fn ambient_and_unlit(&self, inputs: &PhongInputs, k: usize) -> (Vec3, Vec3) {
        let ambient = Vec3::new(self.ambient[0][k], self.ambient[1][k], self.ambient[2][k]);
        let color = inputs.materials[self.material[k] as usize].color;
        if inputs.textured {
            let texel = Vec3::new(self.texel[0][k], self.texel[1][k], self.texel[2][k]);
            (ambient, color * texel)
        } else {
            (ambient, color)
        }
    }

    /// Adds the shading point `sub` pixels from the centre of pixel (x, y), covered by plane
    /// slot `slot`, whose result goes to entry `i` of [`Packet::flush_into`]'s output.
    #[inline(always)]
    pub fn push_at(&mut self, slot: u32, i: usize, [x, y]: [i32; 2], sub: [f32; 2]) {
        let k = self.count;
        self.sub[k] = sub;
        self.push(slot, i, x, y);
    }

    /// Shades the points gathered by [`Packet::push_at`] into `out`.
    #[inline(always)]
    pub fn flush_into(&mut self, inputs: &PhongInputs, tris: &[PhongTri], out: &mut [Sample]) {
        for k in 0..self.count {
            let t = &tris[self.slot[k] as usize];
            let dx = (self.xy[k][0] - t.planes.origin[0]) as f32 + self.sub[k][0];
            let dy = (self.xy[k][1] - t.planes.origin[1]) as f32 + self.sub[k][1];
            self.set_lane(k, t, &inputs.folded[t.material as usize], dx, dy);
        }
        if inputs.textured {
            self.apply_textures(inputs, tris, true);
        }
        normalize_lanes(&mut self.n, &self.sign);
        let shadowed = self.see(inputs, tris);
        let visibility = shadowed.then_some(&self.visibility[..]);
        let lit = light_lanes(&inputs.lighting, &self.p, &self.n, &self.m, visibility);
        for k in 0..self.count {
            let (ambient, unlit) = self.ambient_and_unlit(inputs, k);
            out[self.index[k]] = Sample {
                terms: lane_terms(&lit, k, ambient),
                unlit,
                normal: Vec3::new(self.n[0][k], self.n[1][k], self.n[2][k]),
                shadow: self.shadow.0[k],
            };
        }
        self.count = 0;
    }

    /// Shades the gathered pixels and stores them in `band`.
    #[inline(always)]
    pub fn flush(&mut self, inputs: &PhongInputs, tris: &[PhongTri], band: &mut Segment) {
        if self.count == 0 {
            return;
        }
        self.interpolate(tris, &inputs.folded);
        if inputs.textured {
            self.apply_textures(inputs, tris, false);
        }
        normalize_lanes(&mut self.n, &self.sign);
        let shadowed = self.see(inputs, tris);
        let visibility = shadowed.then_some(&self.visibility[..]);
        let lit = light_lanes(&inputs.lighting, &self.p, &self.n, &self.m, visibility);
        if inputs.fast_store {
            // Terms::total's order: ambient + diffuse + specular.
            let mut codes = [[0u32; LANES]; 3];
            for (c, code) in codes.iter_mut().enumerate() {
                let mut total = [0.0; LANES];
                for (k, t) in total.iter_mut().enumerate() {
                    *t = self.ambient[c][k] + lit.diffuse[c][k] + lit.specular[c][k];
                }
                *code = quantize_linear_lanes(&total);
            }
            let mut words = [0u32; LANES];
            for (k, w) in words.iter_mut().enumerate() {
                *w = pack_rgba(codes[0][k], codes[1][k], codes[2][k]);
            }
            if let Some(run) = self.run {
                // Consecutive pixels of one row: one 8-word store.
                for (k, word) in words.iter_mut().enumerate() {
                    let keep = 0u32.wrapping_sub((run.covered >> k) & 1);
                    *word = (*word & keep) | (inputs.background_word & !keep);
                }
                let i = self.index[0];
                let x = i % TILE;
                band.rgb[i / TILE][x..x + LANES].copy_from_slice(&words);
            } else {
                for (k, &index) in self.index[..self.count].iter().enumerate() {
                    *band.rgb_at(index) = words[k];
                }
            }
        } else {
            for k in 0..self.count {
                let shown = match self.run {
                    Some(run) => (run.covered >> k) & 1 == 1,
                    None => true,
                };
                if !shown {
                    // The background, already written.
                    continue;
                }
                let (ambient, unlit) = self.ambient_and_unlit(inputs, k);
                let s = Sample {
                    terms: lane_terms(&lit, k, ambient),
                    unlit,
                    normal: Vec3::new(self.n[0][k], self.n[1][k], self.n[2][k]),
                    shadow: self.shadow.0[k],
                };
                store(band, self.index[k], &s, inputs.encoding);
            }
        }
        self.count = 0;
    }
}

/// Position and unnormalised normal of `t`'s planes for the consecutive pixels from (x, y):
/// the same arithmetic as [`Packet::set_lane`], lane-parallel.
#[inline(always)]
fn fill_lanes(t: &PhongTri, x: i32, y: i32, p: &mut Lane3, n: &mut Lane3) {
    let pl = &t.planes;
    let dy = (y - pl.origin[1]) as f32;
    let x0 = x - pl.origin[0];
    // (Plain loops: `array::from_fn` is not always inlined, and then not vectorised.)
    let mut dx = [0.0; LANES];
    let mut inv = [0.0; LANES];
    for k in 0..LANES {
        dx[k] = (x0 + k as i32) as f32;
        inv[k] = 1.0 / (pl.q[0] + pl.q[1] * dx[k] + pl.q[2] * dy);
    }
    for c in 0..3 {
        let (a, b) = (&pl.a[c], &pl.a[c + 3]);
        for k in 0..LANES {
            p[c][k] = (a[0] + a[1] * dx[k] + a[2] * dy) * inv[k];
            n[c][k] = (b[0] + b[1] * dx[k] + b[2] * dy) * inv[k];
        }
    }
}

/// `n ← sign · n / |n|` per lane (the zero vector stays zero, as `normalize_or_zero`).
#[inline(always)]
fn normalize_lanes(n: &mut Lane3, sign: &[f32; LANES]) {
    for i in 0..LANES {
        let len = (n[0][i] * n[0][i] + n[1][i] * n[1][i] + n[2][i] * n[2][i]).sqrt();
        let inv = if len > 0.0 { sign[i] / len } else { 0.0 };
        for component in n.iter_mut() {
            component[i] *= inv;
        }
    }
}
