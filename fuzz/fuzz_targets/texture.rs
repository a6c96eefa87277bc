//! Fuzzes the texture decoders (PNG and JPEG, told apart by their signature): any bytes give
//! an image or an error, never a panic, a hang or an allocation beyond the size limits.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(image) = phong::texture::decode_texture(data, "fuzz.png") {
        assert_eq!(
            image.texels.len(),
            image.width as usize * image.height as usize
        );
    }
});
