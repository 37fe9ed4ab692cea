//! The light loop: past the unroll limit a light set's `shade` reads its
//! lights from storage buffers in the engine's layout. Dispatched on the GPU
//! (lavapipe on CI), it must equal the f64 sum of the IR's light functions
//! over the same lights, with the caps computed from positions and radii.

use crate::common;

use std::sync::LazyLock;

use common::random::Random;
use shgen::backends::Lang;
use shgen::bands::Bands;
use shgen::emit::batch_record_floats;
use shgen::generate::{Contents, Request};
use shgen::gpu::{AdapterChoice, Buffer, Gpu, Job, Shader};
use shgen::ir::{Interpreter, LIGHT_STRIDE, Name};
use shgen::methods::lights::{Light, LightBuffers, LightSet, UNROLL_LIMIT, lights_module};
use shgen::methods::paths::Terms;

static GPU: LazyLock<Gpu> =
    LazyLock::new(|| Gpu::new(&AdapterChoice::Auto).unwrap_or_else(|e| panic!("{e}")));

const BANDS: u32 = 4;
const SPHERES: usize = 24;
const DIRECTIONAL: usize = 3;
const POINTS: usize = 16;

fn bytes(values: &[f32]) -> Vec<u8> {
    values.iter().flat_map(|v| v.to_le_bytes()).collect()
}

/// Two vec3 per light, at offsets 0 and 16, with a scalar at 12.
fn records(lights: &[([f64; 3], f64, [f64; 3])]) -> Vec<u8> {
    let mut words = Vec::new();
    for (a, scalar, b) in lights {
        words.extend(a.map(|x| x as f32));
        words.push(*scalar as f32);
        words.extend(b.map(|x| x as f32));
        words.push(0.0);
    }
    assert_eq!(words.len() * 4, lights.len() * LIGHT_STRIDE);
    bytes(&words)
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn norm(a: [f64; 3]) -> f64 {
    a.iter().map(|x| x * x).sum::<f64>().sqrt()
}

#[test]
fn past_the_unroll_limit_a_light_set_loops_over_buffers() {
    let many = LightSet::new(
        Bands::of(BANDS),
        vec![Light::Sphere; UNROLL_LIMIT + 1],
        Terms::BOTH,
    )
    .unwrap();
    let few = LightSet::new(
        Bands::of(BANDS),
        vec![Light::Sphere; UNROLL_LIMIT],
        Terms::BOTH,
    )
    .unwrap();
    assert!(many.light_loop().is_some());
    assert!(few.light_loop().is_none());
    let wgsl = crate::common::pipeline::output(&Request::of(Contents::Lights(many)), Lang::Wgsl);
    let text = std::str::from_utf8(wgsl.as_bytes()).unwrap();
    assert!(text.contains("arrayLength(&sh_sphere_lights)"), "{text}");
    assert!(
        text.contains("@group(0) @binding(3) var<storage, read> sh_sphere_lights"),
        "{text}"
    );
}

#[test]
fn the_light_loop_equals_the_sum_of_its_lights_on_the_gpu() {
    let kinds: Vec<Light> = std::iter::repeat_n(Light::Sphere, SPHERES)
        .chain(std::iter::repeat_n(Light::Directional, DIRECTIONAL))
        .chain([Light::Environment])
        .collect();
    let set = LightSet::new(Bands::of(BANDS), kinds, Terms::BOTH)
        .unwrap()
        .in_buffers(LightBuffers {
            group: 0,
            binding: 3,
        })
        .unwrap();
    let light_loop = set.light_loop().unwrap().clone();
    assert_eq!(light_loop.sphere_binding, Some(3));
    assert_eq!(light_loop.directional_binding, Some(4));
    let request = Request::of(Contents::Lights(set));
    let wgsl = crate::common::pipeline::output(&request, Lang::Wgsl);
    let wgsl = std::str::from_utf8(wgsl.as_bytes()).unwrap();

    let mut random = Random(7);
    let spheres: Vec<([f64; 3], f64, [f64; 3])> = (0..SPHERES)
        .map(|_| {
            let direction = random.unit();
            let distance = 2.0 + 8.0 * random.unit_interval();
            let position = direction.map(|c| c * distance);
            let radius = 0.05 + 0.5 * random.unit_interval();
            let radiance = [(); 3].map(|_| random.unit_interval());
            (position, radius, radiance)
        })
        .collect();
    let directional: Vec<([f64; 3], f64, [f64; 3])> = (0..DIRECTIONAL)
        .map(|_| (random.unit(), 0.0, [(); 3].map(|_| random.unit_interval())))
        .collect();
    let count = (BANDS * BANDS) as usize;
    let environment: Vec<f64> = (0..3 * count).map(|_| 0.2 * random.next()).collect();

    // p, n, r, s, albedo, specular, environment_l, flattened per record.
    let points: Vec<Vec<Vec<f64>>> = (0..POINTS)
        .map(|_| {
            vec![
                random.unit().map(|c| c * random.unit_interval()).to_vec(),
                random.unit().to_vec(),
                random.unit().to_vec(),
                vec![1.0 + 60.0 * random.unit_interval()],
                [(); 3].map(|_| random.unit_interval()).to_vec(),
                vec![random.unit_interval()],
                environment.clone(),
            ]
        })
        .collect();
    // Each record padded to whole vec4s, as the batch kernels read it.
    let input: Vec<f32> = points
        .iter()
        .flat_map(|record| {
            let floats: Vec<f32> = record.iter().flatten().map(|&x| x as f32).collect();
            let zeros = batch_record_floats(floats.len()) - floats.len();
            floats.into_iter().chain(std::iter::repeat_n(0.0, zeros))
        })
        .collect();
    let mut batch = (POINTS as u32).to_le_bytes().to_vec();
    batch.resize(16, 0);
    let sphere_bytes = records(&spheres);
    let directional_bytes = records(&directional);
    let input = bytes(&input);
    let output = GPU
        .run(&Job {
            shader: Shader::Wgsl(wgsl),
            entry_point: "sh_shade_kernel",
            buffers: vec![
                Buffer::Storage(&input),
                Buffer::ReadWrite {
                    size: (POINTS * batch_record_floats(3) * 4) as u64,
                },
                Buffer::Uniform(&batch),
                Buffer::Storage(&sphere_bytes),
                Buffer::Storage(&directional_bytes),
            ],
            workgroups: [1, 1, 1],
            repeats: 1,
        })
        .unwrap();
    let gpu: Vec<f32> = output.read_back[0]
        .chunks_exact(4)
        .map(|b| f32::from_le_bytes(b.try_into().unwrap()))
        .collect();

    let interpreter = Interpreter::new(&lights_module(BANDS));
    let run = |name: Name, args: &[Vec<f64>]| interpreter.run(name, args).unwrap();
    for (k, args) in points.iter().enumerate() {
        let p = [args[0][0], args[0][1], args[0][2]];
        let point = run(Name::ShadingPoint, &args[1..6]);
        let mut terms: Vec<Vec<f64>> = Vec::new();
        for (position, radius, radiance) in &spheres {
            let to_light = sub(*position, p);
            let distance = norm(to_light);
            let sin_half: f64 = (radius / distance).min(1.0);
            let direction = to_light.map(|c| c / distance);
            terms.push(run(
                Name::SphereLight,
                &[
                    point.clone(),
                    direction.to_vec(),
                    vec![(1.0 - sin_half * sin_half).sqrt()],
                    radiance.to_vec(),
                ],
            ));
        }
        for (direction, _, radiance) in &directional {
            terms.push(run(
                Name::DirectionalLight,
                &[point.clone(), direction.to_vec(), radiance.to_vec()],
            ));
        }
        terms.push(run(
            Name::EnvironmentLight,
            &[point.clone(), args[6].clone()],
        ));
        for c in 0..3 {
            let expected: f64 = terms.iter().map(|t| t[c]).sum();
            let scale: f64 = terms.iter().map(|t| t[c].abs()).sum();
            let got = f64::from(gpu[batch_record_floats(3) * k + c]);
            assert!(
                (got - expected).abs() <= 1e-4 * scale + 1e-6,
                "point {k}, channel {c}: GPU {got}, f64 {expected} (scale {scale})"
            );
        }
    }
}
