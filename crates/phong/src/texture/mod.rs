//! Diffuse textures (SPEC §6): images decoded from PNG or JPEG ([`decode`]), their mip chains
//! of linear values ([`mip`]), and trilinear filtering with the level chosen from the exact
//! screen derivatives of the texture coordinates ([`sample`]).
//!
//! A mesh file carries its textures as [`TextureImage`]s (8-bit texels as stored); a world
//! builds one [`MipChain`] per image and output encoding, since `encoding = "srgb"` decodes
//! the texels from sRGB before they are averaged.

pub mod decode;
pub mod mip;
pub mod sample;

use std::sync::Arc;

pub use decode::{
    MAX_TEXTURE_PIXELS, MAX_TEXTURE_SIDE, TextureError, decode_texture, encode_png, load_texture,
};
pub use mip::MipChain;
pub use sample::{TexCoordDerivatives, Wrap};

/// A decoded texture image: 8-bit RGB texels as the file stores them.
#[derive(Clone, Debug, PartialEq)]
pub struct TextureImage {
    /// Where the image came from (a path, or the glTF image it was embedded as), for messages.
    pub source: String,
    /// Width in texels, ≥ 1.
    pub width: u32,
    /// Height in texels, ≥ 1.
    pub height: u32,
    /// Row-major texels, row 0 at the *bottom* of the image (v = 0), so that texel (i, j)
    /// covers u ∈ [i/W, (i+1)/W], v ∈ [j/H, (j+1)/H].
    pub texels: Vec<[u8; 3]>,
}

impl TextureImage {
    /// A `width × height` image whose texel (i, j) (j = 0 the bottom row) is `texel(i, j)`;
    /// `source` names it in messages.
    pub fn from_fn(
        source: &str,
        width: u32,
        height: u32,
        texel: impl Fn(u32, u32) -> [u8; 3],
    ) -> TextureImage {
        let texels = (0..height)
            .flat_map(|j| (0..width).map(move |i| (i, j)))
            .map(|(i, j)| texel(i, j))
            .collect();
        TextureImage {
            source: source.to_string(),
            width,
            height,
            texels,
        }
    }
}

/// A texture as a material uses it: the image and how coordinates outside [0, 1] wrap.
#[derive(Clone, Debug, PartialEq)]
pub struct TextureRef {
    /// The decoded image (shared by every material and mesh that uses it).
    pub image: Arc<TextureImage>,
    /// Wrap of u and of v.
    pub wrap: [Wrap; 2],
}

impl TextureRef {
    /// `image` with the default `repeat` wrap in both directions.
    pub fn repeating(image: Arc<TextureImage>) -> Self {
        TextureRef {
            image,
            wrap: [Wrap::Repeat; 2],
        }
    }
}
