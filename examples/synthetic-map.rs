//! Writes one of `shgen::environment`'s synthetic environments as a
//! 2048×1024 equirectangular Radiance `.hdr` map, for `shgen project`:
//!
//! ```sh
//! cargo run --release --example synthetic-map -- [bench|overcast|sun|window] [OUT.hdr]
//! ```
//!
//! By default it writes the `bench` environment (the bench's three lights)
//! to `synthetic.hdr`. `scripts/refresh-docs` times `shgen project` on it.

use shgen::environment::Synthetic;

/// The map's height in texels; its width is twice that.
const HEIGHT: usize = 1024;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let environment: Synthetic = args.next().as_deref().unwrap_or("bench").parse()?;
    let path = args.next().unwrap_or_else(|| "synthetic.hdr".to_string());
    let map = environment.map(HEIGHT);
    let raw: Vec<f32> = map.texels().iter().flatten().copied().collect();
    let image = image::Rgb32FImage::from_raw(map.width() as u32, map.height() as u32, raw)
        .ok_or("the texels do not fill the image")?;
    image::DynamicImage::ImageRgb32F(image).save(&path)?;
    println!(
        "{path}: {environment}, {}×{} equirectangular",
        map.width(),
        map.height()
    );
    Ok(())
}
