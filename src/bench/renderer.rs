//! The renderer: each kernel's shader generated once for every scene, its
//! dispatches, the reference and its cache file, a scene's rows, and the
//! Fig. 5 case.

use std::cell::{OnceCell, RefCell};
use std::collections::HashMap;
use std::path::Path;
use std::rc::Rc;

use crate::brackets::Window;
use crate::error::Result;
use crate::exact::Cut;
use crate::gpu::{Gpu, Job, Shader};
use crate::isa::Driver;
use crate::methods::{Method, TripleProduct};
use crate::output::write_output;
use crate::report::ShaderStatistics;

use super::PAPER_BANDS;
use super::image::Image;
use super::options::{Options, SlowDown, WORKGROUP_SIDE};
use super::progress::Progress;
use super::results::{Paired, Ringing, Row, SceneResults};
use super::scene::Scene;
use super::series::{Diffuse, Series};
use super::shader::{self, Kernel};
use super::summary::{eq5_over_eq11, mean_and_deviation, orderings, time_per_op};
use super::timing::{Samples, Timed};

/// Reference samples per light and pixel: `REFERENCE_STRATA`² strata in
/// (cos θ, φ), for scenes of up to 3 lights (`REFERENCE_RAYS` / 10,000).
pub const REFERENCE_STRATA: u32 = 100;
/// The reference's rays per pixel over all lights: past 3 lights each
/// light gets fewer strata, down to [`MIN_REFERENCE_STRATA`]², so that a
/// scene of 10,000 lights renders in seconds.
const REFERENCE_RAYS: u32 = 30_000;
const MIN_REFERENCE_STRATA: u32 = 4;
/// llvmpipe (lavapipe) stops loops after about 65,535 iterations in one
/// invocation, counted over every entry (LP_MAX_TGSI_LOOP_ITERATIONS): past
/// 6 lights of 10,000 rays the reference lost the rest. Its loops run
/// lights × (1 + strata + strata²) times, so it is dispatched for chunks of
/// lights that stay within half of that; the chunks' images add up.
const LOOP_ITERATIONS_PER_DISPATCH: u32 = 32_767;

/// Strata per side of each light's reference among `lights` lights.
pub fn reference_strata(lights: usize) -> u32 {
    let per_light = REFERENCE_RAYS / u32::try_from(lights.max(1)).unwrap_or(u32::MAX);
    per_light
        .isqrt()
        .clamp(MIN_REFERENCE_STRATA, REFERENCE_STRATA)
}

/// What a kernel's shader depends on: the kernel, the scene's cone,
/// whether the scene has an environment map, and its GGX α.
type ShaderKey = (Kernel, Option<Cut>, bool, Option<Cut>);

pub(super) struct Renderer<'a> {
    pub(super) gpu: &'a Gpu,
    pub(super) width: u32,
    pub(super) height: u32,
    out: &'a Path,
    triple: Option<TripleProduct>,
    /// The operations of Eq. 5 at [`PAPER_BANDS`] by each triple product:
    /// the same for every scene.
    eq5_ops: OnceCell<Vec<(TripleProduct, u64)>>,
    /// The drivers that compile each kernel for its statistics, by family.
    compilers: &'a [(String, Driver)],
    /// Their statistics by WGSL text: scenes share kernels.
    compiled: RefCell<HashMap<String, Vec<ShaderStatistics>>>,
    /// Each kernel's shader by what of a scene it depends on (its cone and
    /// whether it has an environment map): scenes share kernels, and
    /// generating one takes longer than rendering it.
    shaders: RefCell<HashMap<ShaderKey, Rc<shader::Shader>>>,
    pub(super) time_limit: std::time::Duration,
    pub(super) slow_down: Option<SlowDown>,
}

impl<'a> Renderer<'a> {
    pub(super) fn new(
        gpu: &'a Gpu,
        options: &'a Options,
        compilers: &'a [(String, Driver)],
    ) -> Self {
        Renderer {
            gpu,
            width: options.width,
            height: options.height,
            out: &options.out,
            triple: options.triple,
            eq5_ops: OnceCell::new(),
            compilers,
            shaders: RefCell::new(HashMap::new()),
            compiled: RefCell::new(HashMap::new()),
            time_limit: options.time_limit,
            slow_down: options.slow_down,
        }
    }

    /// What each compiler makes of the kernel `wgsl`.
    pub(super) fn statistics(&self, wgsl: &str) -> Result<Vec<ShaderStatistics>> {
        if let Some(known) = self.compiled.borrow().get(wgsl) {
            return Ok(known.clone());
        }
        let statistics = self
            .compilers
            .iter()
            .map(|(family, driver)| {
                let compiled = crate::isa::compile_wgsl(driver, wgsl, "shade_samples")?;
                Ok(compiled.summary(family, crate::isa::Front::Naga))
            })
            .collect::<Result<Vec<_>>>()?;
        self.compiled
            .borrow_mut()
            .insert(wgsl.to_string(), statistics.clone());
        Ok(statistics)
    }

    /// Dispatches `kernel` `repeats` times, with `strata` for the reference
    /// (0 for other kernels); the image of the last dispatch and every time.
    fn dispatch(
        &self,
        scene: &Scene,
        wgsl: &str,
        seed: u32,
        strata: u32,
        repeats: u32,
    ) -> Result<(Image, Vec<f64>)> {
        let inputs = scene.inputs(scene.frame_bytes(self.width, self.height, seed, strata, (0, 0)));
        let pixels = u64::from(self.width) * u64::from(self.height);
        let job = Job {
            shader: Shader::Wgsl(wgsl),
            entry_point: "main",
            buffers: inputs.buffers(pixels * 16, None),
            workgroups: [
                self.width.div_ceil(WORKGROUP_SIDE),
                self.height.div_ceil(WORKGROUP_SIDE),
                1,
            ],
            repeats,
        };
        let output = self.gpu.run(&job)?;
        let image = Image::from_bytes(self.width, self.height, &output.read_back[0])?;
        Ok((image, output.times_ms))
    }

    /// One scene: its references, baseline and every series, with the
    /// images into `files` under the scene's name; and its first reference.
    /// `stepped` runs after each reference and each series.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn scene(
        &self,
        scene: &Scene,
        samples: &Samples,
        options: &Options,
        seeds: &[u32],
        progress: &Progress,
        files: &mut Vec<(String, Vec<u8>)>,
        stepped: &mut dyn FnMut() -> Result<()>,
    ) -> Result<(SceneResults, Image)> {
        let stem = file_stem(&scene.name);
        let mut references = Vec::with_capacity(seeds.len());
        for &seed in seeds {
            progress.step(&format!("{}: reference, seed {seed}", scene.name));
            references.push(self.reference(scene, seed)?);
            stepped()?;
        }
        let (reference, reference_file) = references[0].clone();
        files.push((format!("{stem}-reference.png"), reference.to_png()?));

        progress.step(&format!("{}: baseline", scene.name));
        let baseline = self.timed(scene, samples, &Kernel::Baseline)?.timing;
        stepped()?;

        let shaded = options.shaded(scene);
        let mut rows = Vec::with_capacity(shaded.len());
        for (series, bands, window) in shaded {
            let series_name = windowed(&series.name(), window);
            progress.step(&format!("{}: {series_name} at {bands} bands", scene.name));
            let kernel = Kernel::Shading {
                series,
                bands,
                window,
            };
            let Timed {
                image,
                timing,
                repeats,
                ops,
                compiled,
            } = self.timed(scene, samples, &kernel)?;
            let ops = ops.expect("shading kernels count their operations");
            let name = file_stem(&format!("{stem}-{series_name}-{bands}"));
            files.push((format!("{name}.png"), image.to_png()?));
            files.push((
                format!("{name}-diff.png"),
                image.difference_png(&reference)?,
            ));
            let ops_per_pixel = ops.setup + ops.per_light * scene.lights.len() as u64;
            let operations = samples.pixels.len() as f64 * ops_per_pixel.total() as f64;
            let per_op = timing.per(operations / 1e9);
            let rmse_by_reference_x100: Vec<f64> = references
                .iter()
                .map(|(r, _)| 100.0 * image.rmse(r))
                .collect();
            let (_, rmse_uncertainty_x100) = mean_and_deviation(&rmse_by_reference_x100);
            rows.push(Row {
                series: series_name,
                method: series.method(),
                diffuse: series.diffuse(),
                window,
                bands,
                timing,
                repeats,
                sh_time: timing.minus(&baseline),
                ps_per_op: per_op.into(),
                error: image.error(&reference),
                rmse_uncertainty_x100,
                rmse_by_reference_x100,
                ops: ops.product,
                ops_per_pixel,
                compiled,
            });
            stepped()?;
        }
        let measured = SceneResults {
            scene: scene.name.clone(),
            lights: scene.lights.len(),
            environment: scene.environment.as_ref().map(|e| e.file.clone()),
            visibility: scene.cone.map_or("no visibility".to_string(), |c| {
                format!("visibility n·ω > {c}")
            }),
            reference_file,
            reference_samples_per_light: reference_strata(scene.lights.len()).pow(2),
            baseline,
            // Filled in by `paired` once the run's blocks are done.
            ratio: None,
            lights_over_eq11_rot: None,
            paired: Vec::new(),
            orderings: orderings(&rows),
            time_per_op: time_per_op(&rows),
            covered_pixels: samples.pixels.len(),
            rows,
        };
        Ok((measured, reference))
    }

    /// `paired`, timed across the run, into the scene it was timed in:
    /// eq5 over eq11 as Table 2's ratio, the light list over eq11-rot.
    pub(super) fn paired(
        &self,
        scene: &mut SceneResults,
        paired: Paired,
        triple: Option<TripleProduct>,
    ) {
        let is =
            |a: Series, b: Series| paired.numerator == a.name() && paired.denominator == b.name();
        if is(Series::product(Method::Eq5), Series::product(Method::Eq11)) {
            scene.ratio = eq5_over_eq11(&scene.rows, Some(paired.ratio), triple, || {
                let count = |t| (t, shader::eq5_ops(PAPER_BANDS, t).total());
                let by_triple = || TripleProduct::ALL.map(count).to_vec();
                self.eq5_ops.get_or_init(by_triple).clone()
            });
        }
        if is(Series::Lights, Series::product(Method::Eq11Rot)) {
            scene.lights_over_eq11_rot = Some(paired.ratio);
        }
        scene.paired.push(paired);
    }

    /// `kernel`'s shader for `scene`, generated once for every scene alike.
    pub(super) fn shader(&self, scene: &Scene, kernel: Kernel) -> Result<Rc<shader::Shader>> {
        let key = (kernel, scene.cone, scene.environment.is_some(), scene.ggx);
        if let Some(shader) = self.shaders.borrow().get(&key) {
            return Ok(shader.clone());
        }
        let shader = Rc::new(kernel.shader(scene, self.triple)?);
        self.shaders.borrow_mut().insert(key, shader.clone());
        Ok(shader)
    }

    /// One untimed render of `kernel`.
    pub(super) fn image(&self, scene: &Scene, kernel: &Kernel) -> Result<Image> {
        let shader = self.shader(scene, *kernel)?;
        let (image, _) = self.dispatch(scene, &shader.wgsl, 0, 0, 1)?;
        Ok(image)
    }

    /// The reference of `scene` for `seed`, from the cache file under `out`
    /// when present, and that file's name.
    pub(super) fn reference(&self, scene: &Scene, seed: u32) -> Result<(Image, String)> {
        let strata = reference_strata(scene.lights.len());
        let key = format!(
            "{}|{}x{}|seed {seed}|strata {strata}",
            serde_json::to_string(scene).expect("scene serialises"),
            self.width,
            self.height
        );
        let name = format!("reference-{:016x}.bin", fnv1a(key.as_bytes()));
        let path = self.out.join(&name);
        if let Ok(bytes) = std::fs::read(&path)
            && let Ok(image) = Image::from_bytes(self.width, self.height, &bytes)
        {
            return Ok((image, name));
        }
        let shader = self.shader(scene, Kernel::Reference)?;
        let iterations_per_light = 1 + strata + strata * strata;
        let chunk = (LOOP_ITERATIONS_PER_DISPATCH / iterations_per_light).max(1) as usize;
        // Chunks of lights, then the environment alone: each its own
        // dispatch, with its own jitter.
        let mut parts: Vec<Scene> = scene
            .lights
            .chunks(chunk)
            .map(|lights| Scene {
                lights: lights.to_vec(),
                environment: None,
                ..scene.clone()
            })
            .collect();
        if scene.environment.is_some() {
            parts.push(Scene {
                lights: Vec::new(),
                ..scene.clone()
            });
        }
        let mut image: Option<Image> = None;
        for (k, part) in (0u32..).zip(&parts) {
            let seed = seed.wrapping_add(k.wrapping_mul(0x9e37_79b9));
            let (rendered, _) = self.dispatch(part, &shader.wgsl, seed, strata, 1)?;
            image = Some(match image {
                None => rendered,
                Some(sum) => sum.plus(&rendered),
            });
        }
        let image = match image {
            Some(image) => image,
            None => self.dispatch(scene, &shader.wgsl, seed, strata, 1)?.0,
        };
        write_output(&path, &image.to_bytes())?;
        Ok((image, name))
    }

    /// Fig. 5: images of both diffuse paths and their RMSE, at each of the
    /// ringing band counts under each window of `options`.
    pub(super) fn ringing(
        &self,
        options: &Options,
        progress: &Progress,
        files: &mut Vec<(String, Vec<u8>)>,
    ) -> Result<Vec<Ringing>> {
        let scene = Scene::ringing();
        progress.step("ringing reference");
        let (reference, _) = self.reference(&scene, options.seed)?;
        files.push(("ringing-reference.png".to_string(), reference.to_png()?));
        let mut out = Vec::new();
        for window in options.rendered_windows() {
            for bands in options.ringing_bands() {
                let mut measured = Vec::new();
                for (diffuse, name) in [
                    (Diffuse::IrradianceMap, "irrmap"),
                    (Diffuse::FromProduct, "product"),
                ] {
                    let name =
                        file_stem(&format!("ringing-{}-{bands}", windowed(name, window))) + ".png";
                    progress.step(&name);
                    let series = Series::PerChannel {
                        method: Method::Eq11,
                        diffuse,
                    };
                    let kernel = Kernel::Shading {
                        series,
                        bands,
                        window,
                    };
                    let image = self.image(&scene, &kernel)?;
                    files.push((name, image.to_png()?));
                    measured.push(image.error(&reference));
                }
                out.push(Ringing {
                    bands,
                    window,
                    irradiance_map: measured[0],
                    from_product: measured[1],
                });
            }
        }
        Ok(out)
    }
}

/// `name` under `window`: itself, or `eq11+hann:9` for a windowed series.
fn windowed(name: &str, window: Window) -> String {
    match window.is_none() {
        true => name.to_string(),
        false => format!("{name}+{window}"),
    }
}

/// `name` with every character but letters, digits, `-` and `+` made `-`,
/// for a file name.
fn file_stem(name: &str) -> String {
    name.chars()
        .map(|c| match c {
            'a'..='z' | 'A'..='Z' | '0'..='9' | '-' | '+' => c,
            _ => '-',
        })
        .collect()
}

/// 64-bit FNV-1a: a cache key stable across runs and Rust versions.
pub(super) fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |hash, &byte| {
        (hash ^ u64::from(byte)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_reference_gives_fewer_strata_to_many_lights_within_the_loop_limit() {
        assert_eq!(reference_strata(3), REFERENCE_STRATA);
        assert_eq!(reference_strata(100), 17);
        assert_eq!(reference_strata(10_000), MIN_REFERENCE_STRATA);
        for lights in [1, 3, 7, 100, 10_000] {
            let strata = reference_strata(lights);
            let chunk = (LOOP_ITERATIONS_PER_DISPATCH / (1 + strata + strata * strata)).max(1);
            assert!(chunk * (1 + strata + strata * strata) <= LOOP_ITERATIONS_PER_DISPATCH);
        }
    }

    #[test]
    fn fnv1a_matches_the_published_vector() {
        assert_eq!(fnv1a(b"a"), 0xaf63_dc4c_8601_ec8c);
    }
}
