//! The built-in analytic scene and its GPU buffers.

use std::sync::Arc;

use serde::Serialize;

use crate::environment::{EnvironmentMap, Rotation};
use crate::error::{Error, Result};
use crate::exact::Cut;
use crate::gpu::Buffer;
use crate::scene::Scene as Description;

use super::bytes::Bytes;

/// The built-in scenes of Table 1's columns (`shgen bench --scenes`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
#[serde(rename_all = "kebab-case")]
pub enum TableScene {
    /// Diffuse to glossy spheres under lights of 20° to 40° (Fig. 1a).
    Mixed,
    /// Nearly Lambert materials under large soft lights (Fig. 1b).
    Diffuse,
    /// Phong exponents up to 256 under small bright lights (Fig. 1c).
    Glossy,
    /// Lights straddling the horizon of most shading points.
    Horizon,
    /// The mixed scene's lights on GGX of roughness α = 0.2 (α itself, not
    /// its square root): the reference renders D, Smith's G and Schlick's F.
    #[cfg_attr(feature = "cli", value(name = "ggx-0.2"))]
    #[serde(rename = "ggx-0.2")]
    GgxSharp,
    /// The same at α = 0.5.
    #[cfg_attr(feature = "cli", value(name = "ggx-0.5"))]
    #[serde(rename = "ggx-0.5")]
    GgxBroad,
}

impl TableScene {
    pub const ALL: [TableScene; 6] = [
        TableScene::Mixed,
        TableScene::Diffuse,
        TableScene::Glossy,
        TableScene::Horizon,
        TableScene::GgxSharp,
        TableScene::GgxBroad,
    ];

    pub fn name(self) -> &'static str {
        match self {
            TableScene::Mixed => "mixed",
            TableScene::Diffuse => "diffuse",
            TableScene::Glossy => "glossy",
            TableScene::Horizon => "horizon",
            TableScene::GgxSharp => "ggx-0.2",
            TableScene::GgxBroad => "ggx-0.5",
        }
    }

    pub fn scene(self) -> Scene {
        match self {
            TableScene::Mixed => Scene::standard(),
            TableScene::Diffuse => Scene::diffuse(),
            TableScene::Glossy => Scene::glossy(),
            TableScene::Horizon => Scene::horizon(),
            TableScene::GgxSharp => Scene::ggx(self.name(), Cut::new(1, 5).expect("1/5")),
            TableScene::GgxBroad => Scene::ggx(self.name(), Cut::new(1, 2).expect("1/2")),
        }
    }
}

/// How far from the origin [`Scene::from_description`] puts a described light.
pub const LIGHT_DISTANCE: f64 = 20.0;

impl Scene {
    /// The built-in geometry under the spherical lights and with the BRDF of
    /// `scene`, or why the bench cannot render it. The lights are caps seen
    /// from the origin, so each one sits `LIGHT_DISTANCE` out along its
    /// direction with the radius that keeps its solid angle there. The spheres
    /// take the lowest, the geometric-mean and the highest Phong exponent, the
    /// ground the lowest.
    pub fn from_description(scene: &Description) -> Result<Scene> {
        let name = scene.source.display().to_string();
        let unsupported = if !scene.directional.is_empty() {
            Some("directional lights")
        } else if !scene.environment.is_empty() && scene.environment_map.is_none() {
            Some("an environment of SH coefficients without its map")
        } else if scene.light_frame == crate::scene::Frame::Local {
            Some("lights in the normal frame")
        } else if scene.spherical.is_empty() && scene.environment.is_empty() {
            Some("no spherical light")
        } else if scene.lobe.is_some() {
            Some("a fixed zonal lobe (brdf.lobe), where it renders Phong")
        } else {
            None
        };
        if let Some(what) = unsupported {
            return Err(Error::usage(format!(
                "{name}: bench renders world-frame spherical lights and environment maps only, the scene has {what}"
            )));
        }
        let specular = match &scene.phong {
            Some(p) if p.specular.iter().any(|&c| c != p.specular[0]) => {
                return Err(Error::usage(format!(
                    "{name}: bench needs the same Phong specular in every channel, got {:?}",
                    p.specular
                )));
            }
            Some(p) => p.specular[0] as f32,
            None => 0.0,
        };
        let albedo = scene
            .lambert
            .as_ref()
            .map_or([0.0; 3], |l| l.albedo.map(|c| c as f32));
        let (low, high) = scene
            .phong
            .as_ref()
            .map_or((1.0, 1.0), |p| (p.exponent_min, p.exponent_max));
        let materials = [low, (low * high).sqrt(), high]
            .map(|exponent| Material {
                albedo,
                specular,
                exponent: exponent as f32,
            })
            .to_vec();
        let lights = scene
            .spherical
            .iter()
            .map(|l| Light {
                position: l.direction.map(|c| (c * LIGHT_DISTANCE) as f32),
                radius: (l.sin_half_angle * LIGHT_DISTANCE) as f32,
                colour: l.radiance.map(|c| c as f32),
            })
            .collect();
        let environment = scene.environment_map.as_ref().map(|light| Environment {
            file: light.file.display().to_string(),
            coefficients: scene.environment.clone(),
            map: light.map.clone(),
            to_map: light.rotation.inverse(),
        });
        Ok(Scene {
            cone: scene.visibility.cone(),
            environment,
            ..Scene::built_in_geometry(name, lights, materials)
        })
    }
}

/// Spheres on the ground plane z = 0 (z is up), lit by spherical lights.
#[derive(Clone, Debug, Serialize)]
pub struct Scene {
    /// A [`TableScene`]'s name, or the scene file whose lights and BRDF it has.
    pub name: String,
    pub eye: [f32; 3],
    pub target: [f32; 3],
    /// Vertical field of view in degrees.
    pub field_of_view: f32,
    pub spheres: Vec<Sphere>,
    pub ground_material: u32,
    pub lights: Vec<Light>,
    pub materials: Vec<Material>,
    /// Visibility a cone of half-angle acos C about each normal: light
    /// reaches a point from the directions ω with n·ω > C only.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cone: Option<Cut>,
    /// An environment map around the scene, with its SH.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub environment: Option<Environment>,
    /// Every material's specular lobe is GGX of this roughness α, with its
    /// `specular` the Fresnel F0; none: normalized Phong of its `exponent`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ggx: Option<Cut>,
}

/// An environment map at infinity: the reference samples its texels, the
/// series shade its SH.
#[derive(Clone, Debug)]
pub struct Environment {
    pub file: String,
    /// L_lm [r, g, b] in the world frame, ACN order: the map projected
    /// under its rotation.
    pub coefficients: Vec<[f64; 3]>,
    pub map: Arc<EnvironmentMap>,
    /// World directions to the map's: the scene's rotation inverted.
    pub to_map: Rotation,
}

impl Environment {
    pub fn bands(&self) -> u32 {
        self.coefficients.len().isqrt() as u32
    }
}

/// What the reference cache's key needs: the map by a hash of its texels.
impl Serialize for Environment {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;
        let texels = self.map.texel_bytes();
        let mut state = serializer.serialize_struct("Environment", 5)?;
        state.serialize_field("file", &self.file)?;
        state.serialize_field("bands", &self.bands())?;
        state.serialize_field("size", &[self.map.width(), self.map.height()])?;
        state.serialize_field(
            "texels",
            &format!("{:016x}", super::renderer::fnv1a(&texels)),
        )?;
        state.serialize_field("to_map", &self.to_map.rows())?;
        state.end()
    }
}

#[derive(Clone, Debug, Serialize)]
pub struct Sphere {
    pub center: [f32; 3],
    pub radius: f32,
    pub material: u32,
}

/// A scene's buffers for one dispatch.
pub(super) struct Inputs {
    frame: Vec<u8>,
    spheres: Vec<u8>,
    lights: Vec<u8>,
    materials: Vec<u8>,
    environment_sh: Vec<u8>,
    environment_map: Vec<u8>,
}

/// Binding 5's stand-in where a kernel reads no samples.
const NO_SAMPLES: [u8; 48] = [0; 48];

impl Inputs {
    /// Bindings 0 to 7 of templates/bench.wgsl, with `output` bytes to
    /// write and `samples` (the G-buffer's) to read.
    pub(super) fn buffers<'a>(&'a self, output: u64, samples: Option<&'a [u8]>) -> Vec<Buffer<'a>> {
        vec![
            Buffer::Uniform(&self.frame),
            Buffer::Storage(&self.spheres),
            Buffer::Storage(&self.lights),
            Buffer::Storage(&self.materials),
            Buffer::ReadWrite { size: output },
            Buffer::Storage(samples.unwrap_or(&NO_SAMPLES)),
            Buffer::Storage(&self.environment_sh),
            Buffer::Storage(&self.environment_map),
        ]
    }
}

/// A sphere of uniform radiance `colour`.
#[derive(Clone, Debug, Serialize)]
pub struct Light {
    pub position: [f32; 3],
    pub radius: f32,
    pub colour: [f32; 3],
}

/// Lambert `albedo` plus `specular`·normalized Phong of `exponent`.
#[derive(Clone, Debug, Serialize)]
pub struct Material {
    pub albedo: [f32; 3],
    pub specular: f32,
    pub exponent: f32,
}

impl Scene {
    /// The built-in geometry under `lights`, named `name`: sphere k (of the
    /// three) takes material k and the ground material 0.
    pub fn built_in_geometry(name: String, lights: Vec<Light>, materials: Vec<Material>) -> Scene {
        let standard = Scene::standard();
        let spheres = standard
            .spheres
            .iter()
            .zip(0..)
            .map(|(s, material)| Sphere {
                material,
                ..s.clone()
            })
            .collect();
        Scene {
            name,
            spheres,
            ground_material: 0,
            lights,
            materials,
            ..standard
        }
    }

    /// Three spheres, diffuse to glossy (s = 1, 8, 32), on a Lambert ground,
    /// under three lights of different radius, colour and distance: the
    /// mixed scene, like the paper's Fig. 1a.
    pub fn standard() -> Scene {
        Scene {
            name: TableScene::Mixed.name().to_string(),
            eye: [0.0, -6.5, 3.2],
            target: [0.0, 0.0, 0.6],
            field_of_view: 40.0,
            spheres: vec![
                sphere([-2.0, 0.3, 0.8], 0.8, 1),
                sphere([0.0, 0.0, 0.8], 0.8, 2),
                sphere([2.0, 0.3, 0.8], 0.8, 3),
            ],
            ground_material: 0,
            lights: vec![
                light([-3.0, -2.5, 4.0], 1.9, [9.8, 7.6, 5.5]),
                light([3.5, -1.0, 1.6], 1.3, [4.5, 6.7, 10.2]),
                light([0.5, 3.5, 4.5], 2.9, [3.1, 3.1, 3.6]),
            ],
            materials: vec![
                material([0.55, 0.55, 0.5], 0.0, 1.0),
                material([0.7, 0.25, 0.2], 0.25, 1.0),
                material([0.25, 0.6, 0.3], 0.4, 8.0),
                material([0.3, 0.35, 0.7], 0.5, 32.0),
            ],
            cone: None,
            environment: None,
            ggx: None,
        }
    }

    /// Mainly diffuse, like Fig. 1b: nearly Lambert materials (s ≤ 4, weak
    /// specular) under three large soft lights.
    pub fn diffuse() -> Scene {
        Scene {
            name: TableScene::Diffuse.name().to_string(),
            lights: vec![
                light([-4.0, -3.0, 5.0], 3.2, [3.6, 3.0, 2.4]),
                light([4.5, -1.5, 3.0], 2.6, [2.0, 2.6, 3.6]),
                light([0.0, 4.5, 5.5], 3.6, [1.8, 1.8, 2.0]),
            ],
            materials: vec![
                material([0.6, 0.6, 0.55], 0.0, 1.0),
                material([0.75, 0.3, 0.25], 0.05, 1.0),
                material([0.3, 0.65, 0.35], 0.05, 2.0),
                material([0.35, 0.4, 0.75], 0.1, 4.0),
            ],
            ..Scene::standard()
        }
    }

    /// Glossy, like Fig. 1c: Phong exponents 64, 128 and 256 on the spheres
    /// and 16 on the ground, under small bright lights.
    pub fn glossy() -> Scene {
        Scene {
            name: TableScene::Glossy.name().to_string(),
            lights: vec![
                light([-3.0, -2.5, 4.0], 0.45, [160.0, 125.0, 90.0]),
                light([3.5, -1.0, 1.6], 0.3, [110.0, 160.0, 240.0]),
                light([0.5, 3.5, 4.5], 0.6, [60.0, 60.0, 70.0]),
            ],
            materials: vec![
                material([0.45, 0.45, 0.4], 0.2, 16.0),
                material([0.5, 0.15, 0.1], 0.7, 64.0),
                material([0.1, 0.4, 0.15], 0.8, 128.0),
                material([0.1, 0.15, 0.5], 0.9, 256.0),
            ],
            ..Scene::standard()
        }
    }

    /// The mixed scene's lights and albedos on GGX of roughness `alpha`
    /// with F0 from 0.04 (the ground, a dielectric's) to 0.9.
    pub fn ggx(name: &str, alpha: Cut) -> Scene {
        let standard = Scene::standard();
        let materials = standard
            .materials
            .iter()
            .zip([0.04, 0.5, 0.7, 0.9])
            .map(|(m, f0)| material(m.albedo, f0, 1.0))
            .collect();
        Scene {
            name: name.to_string(),
            materials,
            ggx: Some(alpha),
            ..standard
        }
    }

    /// Lights low over the ground, straddling the horizon of the ground's
    /// points and grazing much of each sphere, where the projected cosine rings.
    pub fn horizon() -> Scene {
        Scene {
            name: TableScene::Horizon.name().to_string(),
            lights: vec![
                light([-5.0, -1.5, 0.5], 1.6, [9.8, 7.6, 5.5]),
                light([5.0, -0.5, 0.3], 1.4, [4.5, 6.7, 10.2]),
                light([0.5, 5.0, 0.6], 1.8, [3.1, 3.1, 3.6]),
            ],
            ..Scene::standard()
        }
    }

    /// The scene of Fig. 5: one light behind the middle sphere, so that its
    /// visible side is unlit and ringing shows.
    pub fn ringing() -> Scene {
        Scene {
            lights: vec![light([0.0, 2.4, 1.6], 0.5, [40.0, 40.0, 40.0])],
            ..Scene::standard()
        }
    }

    /// The frame uniform (see `Frame` in templates/bench.wgsl).
    /// The `Frame` uniform; `samples` and `repeats` are what `shade_samples` shades.
    pub(super) fn frame_bytes(
        &self,
        width: u32,
        height: u32,
        seed: u32,
        strata: u32,
        (samples, repeats): (u32, u32),
    ) -> Vec<u8> {
        let forward = normalize(sub(self.target, self.eye));
        let right = normalize(cross(forward, [0.0, 0.0, 1.0]));
        let up = cross(right, forward);
        let half_height = (self.field_of_view.to_radians() / 2.0).tan();
        let half_width = half_height * width as f32 / height as f32;
        let mut bytes = Bytes::default();
        bytes.vec4(self.eye, 0.0);
        bytes.vec4(forward, 0.0);
        bytes.vec4(scale(right, half_width), 0.0);
        bytes.vec4(scale(up, half_height), 0.0);
        for word in [
            width,
            height,
            self.lights.len() as u32,
            self.spheres.len() as u32,
            self.ground_material,
            seed,
            strata,
            (self.cone.map_or(0.0, Cut::to_f64) as f32).to_bits(),
            samples,
            repeats,
        ] {
            bytes.u32(word);
        }
        let environment = self.environment.as_ref();
        let map = environment.map(|e| &e.map);
        let arrangement = map.map_or(0, |m| m.layout().arrangement());
        for word in [
            environment.map_or(0, Environment::bands),
            arrangement,
            map.map_or(0, |m| m.width() as u32),
            map.map_or(0, |m| m.height() as u32),
            0,
            0,
        ] {
            bytes.u32(word);
        }
        let rows = environment.map_or(Rotation::IDENTITY, |e| e.to_map).rows();
        for row in rows {
            bytes.vec4(row.map(|c| c as f32), 0.0);
        }
        bytes.0
    }

    /// The buffers of a dispatch of `frame` (see [`Scene::frame_bytes`]).
    pub(super) fn inputs(&self, frame: Vec<u8>) -> Inputs {
        Inputs {
            frame,
            spheres: self.sphere_bytes(),
            lights: self.light_bytes(),
            materials: self.material_bytes(),
            environment_sh: self.environment_sh_bytes(),
            environment_map: self.environment_map_bytes(),
        }
    }

    /// `environment_sh`: a vec4 per coefficient (one zero vec4 without an
    /// environment: a binding is never empty).
    pub(super) fn environment_sh_bytes(&self) -> Vec<u8> {
        let mut bytes = Bytes::default();
        match &self.environment {
            Some(e) => e
                .coefficients
                .iter()
                .for_each(|c| bytes.vec4(c.map(|c| c as f32), 0.0)),
            None => bytes.vec4([0.0; 3], 0.0),
        }
        bytes.0
    }

    /// `environment_map`: a vec4 per texel, row-major from the top.
    pub(super) fn environment_map_bytes(&self) -> Vec<u8> {
        match &self.environment {
            Some(e) => e.map.texel_bytes(),
            None => vec![0; 16],
        }
    }

    /// `array<Sphere>`: 32 bytes each under WGSL's storage layout.
    pub(super) fn sphere_bytes(&self) -> Vec<u8> {
        let mut bytes = Bytes::default();
        for s in &self.spheres {
            bytes.vec4(s.center, s.radius);
            bytes.u32(s.material);
            bytes.pad_to(32);
        }
        bytes.0
    }

    /// `array<Light>`: 32 bytes each.
    pub(super) fn light_bytes(&self) -> Vec<u8> {
        let mut bytes = Bytes::default();
        for l in &self.lights {
            bytes.vec4(l.position, l.radius);
            bytes.vec4(l.colour, 0.0);
        }
        // An environment alone has no light; a binding is never empty.
        if self.lights.is_empty() {
            bytes.vec4([0.0; 3], 0.0);
            bytes.vec4([0.0; 3], 0.0);
        }
        bytes.0
    }

    /// `array<Material>`: 32 bytes each, GGX's α after the exponent (0: Phong).
    pub(super) fn material_bytes(&self) -> Vec<u8> {
        let alpha = self.ggx.map_or(0.0, Cut::to_f64) as f32;
        let mut bytes = Bytes::default();
        for m in &self.materials {
            bytes.vec4(m.albedo, m.specular);
            bytes.f32(m.exponent);
            bytes.f32(alpha);
            bytes.pad_to(32);
        }
        bytes.0
    }
}

fn sphere(center: [f32; 3], radius: f32, material: u32) -> Sphere {
    Sphere {
        center,
        radius,
        material,
    }
}

fn light(position: [f32; 3], radius: f32, colour: [f32; 3]) -> Light {
    Light {
        position,
        radius,
        colour,
    }
}

fn material(albedo: [f32; 3], specular: f32, exponent: f32) -> Material {
    Material {
        albedo,
        specular,
        exponent,
    }
}

fn sub(a: [f32; 3], b: [f32; 3]) -> [f32; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn scale(a: [f32; 3], s: f32) -> [f32; 3] {
    a.map(|x| x * s)
}

fn cross(a: [f32; 3], b: [f32; 3]) -> [f32; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn normalize(a: [f32; 3]) -> [f32; 3] {
    let length = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
    scale(a, 1.0 / length)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn buffers_follow_the_wgsl_layout() {
        let scene = Scene::standard();
        assert_eq!(scene.frame_bytes(4, 2, 0, 1, (0, 0)).len(), 176);
        assert_eq!(scene.sphere_bytes().len(), 32 * scene.spheres.len());
        assert_eq!(scene.light_bytes().len(), 32 * scene.lights.len());
        assert_eq!(scene.material_bytes().len(), 32 * scene.materials.len());
    }
}
