//! Real dispatches on whatever Vulkan/Metal/DX12 adapter exists (lavapipe on CI).
//! Without an adapter these tests fail: the GPU layer is required, not optional.

use std::sync::LazyLock;

use shgen::error::ErrorKind;
use shgen::gpu::{AdapterChoice, Buffer, Gpu, Job, MAX_REPEATS, Shader, TimingSource};

static GPU: LazyLock<Gpu> =
    LazyLock::new(|| Gpu::new(&AdapterChoice::Auto).unwrap_or_else(|e| panic!("{e}")));

const AFFINE: &str = r#"
@group(0) @binding(0) var<storage, read> xs: array<f32>;
@group(0) @binding(1) var<storage, read_write> ys: array<f32>;

@compute @workgroup_size(64)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x;
    if i < arrayLength(&xs) {
        ys[i] = 2.0 * xs[i] + 1.0;
    }
}
"#;

fn f32_bytes(values: &[f32]) -> Vec<u8> {
    values.iter().flat_map(|v| v.to_le_bytes()).collect()
}

fn f32s(bytes: &[u8]) -> Vec<f32> {
    bytes
        .chunks_exact(4)
        .map(|b| f32::from_le_bytes(b.try_into().unwrap()))
        .collect()
}

fn affine_job<'a>(input: &'a [u8], count: usize, repeats: u32) -> Job<'a> {
    Job {
        shader: Shader::Wgsl(AFFINE),
        entry_point: "main",
        buffers: vec![
            Buffer::Storage(input),
            Buffer::ReadWrite {
                size: (count * 4) as u64,
            },
        ],
        workgroups: [count.div_ceil(64) as u32, 1, 1],
        repeats,
    }
}

fn shader_error(job: &Job) -> String {
    match GPU.run(job) {
        Err(e) if e.kind == ErrorKind::Internal && e.message.starts_with("shader error: ") => {
            e.message["shader error: ".len()..].to_string()
        }
        other => panic!("expected a shader error, got {other:?}"),
    }
}

#[test]
fn affine_kernel_matches_exactly() {
    let xs: Vec<f32> = (0..10_000).map(|i| i as f32 * 0.37 - 1234.5).collect();
    let input = f32_bytes(&xs);
    let output = GPU.run(&affine_job(&input, xs.len(), 1)).unwrap();
    assert_eq!(output.read_back.len(), 1);
    let ys = f32s(&output.read_back[0]);
    assert_eq!(ys.len(), xs.len());
    for (i, (x, y)) in xs.iter().zip(&ys).enumerate() {
        assert_eq!(*y, 2.0 * x + 1.0, "element {i}");
    }
}

#[test]
fn uniform_parameters_reach_the_shader() {
    let wgsl = r#"
        struct Params { scale: f32, offset: f32, count: u32, _pad: u32 }
        @group(0) @binding(0) var<uniform> params: Params;
        @group(0) @binding(1) var<storage, read_write> out: array<f32>;

        @compute @workgroup_size(32)
        fn fill(@builtin(global_invocation_id) id: vec3<u32>) {
            if id.x < params.count {
                out[id.x] = f32(id.x) * params.scale + params.offset;
            }
        }
    "#;
    let count = 100u32;
    let mut params = f32_bytes(&[3.0, -0.5]);
    params.extend(count.to_le_bytes());
    params.extend(0u32.to_le_bytes());
    // One more slot than `count`: it must stay zero.
    let job = Job {
        shader: Shader::Wgsl(wgsl),
        entry_point: "fill",
        buffers: vec![
            Buffer::Uniform(&params),
            Buffer::ReadWrite {
                size: u64::from(count + 1) * 4,
            },
        ],
        workgroups: [count.div_ceil(32), 1, 1],
        repeats: 1,
    };
    let out = f32s(&GPU.run(&job).unwrap().read_back[0]);
    let expected: Vec<f32> = (0..count)
        .map(|i| i as f32 * 3.0 - 0.5)
        .chain([0.0])
        .collect();
    assert_eq!(out, expected);
}

#[test]
fn read_write_buffers_come_back_in_binding_order_with_exact_sizes() {
    let wgsl = r#"
        @group(0) @binding(0) var<storage, read_write> first: array<u32>;
        @group(0) @binding(1) var<storage, read> unused: array<u32>;
        @group(0) @binding(2) var<storage, read_write> second: array<u32>;

        @compute @workgroup_size(1)
        fn main() {
            first[0] = 0x11111111u;
            second[0] = 0x22222222u;
            second[1] = 0x33333333u;
        }
    "#;
    let input = [0u8; 4];
    let job = Job {
        shader: Shader::Wgsl(wgsl),
        entry_point: "main",
        // 6 bytes: not a multiple of 4, so the read-back must be trimmed.
        buffers: vec![
            Buffer::ReadWrite { size: 4 },
            Buffer::Storage(&input),
            Buffer::ReadWrite { size: 6 },
        ],
        workgroups: [1, 1, 1],
        repeats: 1,
    };
    let read_back = GPU.run(&job).unwrap().read_back;
    assert_eq!(
        read_back,
        vec![vec![0x11; 4], vec![0x22, 0x22, 0x22, 0x22, 0x33, 0x33]]
    );
}

#[test]
fn one_device_runs_many_jobs() {
    for n in 1..=100usize {
        let xs: Vec<f32> = (0..n).map(|i| i as f32).collect();
        let input = f32_bytes(&xs);
        let output = GPU.run(&affine_job(&input, n, 1)).unwrap();
        let expected: Vec<f32> = xs.iter().map(|x| 2.0 * x + 1.0).collect();
        assert_eq!(f32s(&output.read_back[0]), expected, "job {n}");
    }
}

#[test]
fn one_time_per_repeat_from_the_advertised_source() {
    let xs = vec![1.0f32; 4096];
    let input = f32_bytes(&xs);
    let output = GPU.run(&affine_job(&input, xs.len(), 5)).unwrap();
    assert_eq!(output.times_ms.len(), 5);
    assert!(output.times_ms.iter().all(|t| t.is_finite() && *t >= 0.0));
    let expected_source = if GPU.has_timestamps() {
        TimingSource::Timestamps
    } else {
        TimingSource::WallClock
    };
    assert_eq!(output.timing_source, expected_source);
    assert_eq!(f32s(&output.read_back[0]), vec![3.0; 4096]);
}

#[test]
fn invalid_wgsl_is_a_one_line_shader_error_with_position() {
    let job = Job {
        shader: Shader::Wgsl("@compute @workgroup_size(1)\nfn main() {\n    let x = ;\n}\n"),
        entry_point: "main",
        buffers: vec![],
        workgroups: [1, 1, 1],
        repeats: 1,
    };
    let message = shader_error(&job);
    assert!(!message.contains('\n'), "{message}");
    assert!(message.starts_with("3:"), "{message}");
}

#[test]
fn type_errors_are_shader_errors() {
    let job = Job {
        shader: Shader::Wgsl(
            "@compute @workgroup_size(1)\nfn main() {\n    let x: u32 = 1.5;\n}\n",
        ),
        entry_point: "main",
        buffers: vec![],
        workgroups: [1, 1, 1],
        repeats: 1,
    };
    let message = shader_error(&job);
    assert!(!message.contains('\n'), "{message}");
}

#[test]
fn missing_entry_point_and_binding_mismatch_are_shader_errors() {
    let input = f32_bytes(&[1.0]);
    let mut job = affine_job(&input, 1, 1);
    job.entry_point = "absent";
    let message = shader_error(&job);
    assert!(!message.contains('\n'), "{message}");
    assert!(message.contains("absent"), "{message}");

    // The shader writes binding 1, but the job declares it read-only.
    let mut job = affine_job(&input, 1, 1);
    job.buffers[1] = Buffer::Storage(&input);
    let message = shader_error(&job);
    assert!(!message.contains('\n'), "{message}");
}

#[test]
fn bad_job_shapes_are_device_errors() {
    let input = f32_bytes(&[1.0]);
    for repeats in [0, MAX_REPEATS + 1] {
        let result = GPU.run(&affine_job(&input, 1, repeats));
        assert!(
            matches!(&result, Err(e) if e.kind == ErrorKind::Device),
            "{result:?}"
        );
    }
    let mut job = affine_job(&input, 1, 1);
    job.workgroups = [u32::MAX, 1, 1];
    let error = GPU.run(&job).unwrap_err();
    assert_eq!(error.kind, ErrorKind::Device, "{error:?}");
    assert_eq!(error.exit_code(), 1);
    assert!(!error.to_string().contains('\n'), "{error}");
}

#[test]
fn named_adapter_selection() {
    let name = GPU.adapter_name();
    let first_word = name.split_whitespace().next().unwrap().to_uppercase();
    let chosen = Gpu::new(&AdapterChoice::Named(first_word)).unwrap();
    assert_eq!(chosen.adapter_name(), name);

    let error = Gpu::new(&AdapterChoice::Named("no-such-adapter".into()))
        .err()
        .expect("no adapter is called no-such-adapter");
    assert_eq!(error.kind, ErrorKind::NoAdapter, "{error:?}");
    assert_eq!(error.exit_code(), 3);
    let message = error.to_string();
    assert!(message.contains("no-such-adapter"), "{message}");
    assert!(
        message.contains(&name),
        "lists available adapters: {message}"
    );
}

#[test]
fn adapter_is_never_gl() {
    let name = GPU.adapter_name();
    assert!(!name.contains("[Gl,"), "{name}");
}

#[test]
fn kept_pipelines_serve_only_their_own_shader_entry_point_and_bindings() {
    let gpu = Gpu::new(&AdapterChoice::Auto)
        .unwrap_or_else(|e| panic!("{e}"))
        .keeping_pipelines();
    // Two entry points in one source, and a second source.
    let two_entries = format!(
        "{AFFINE}\n@compute @workgroup_size(64)\nfn negate(@builtin(global_invocation_id) id: vec3<u32>) {{\n    if id.x < arrayLength(&xs) {{\n        ys[id.x] = -xs[id.x];\n    }}\n}}\n"
    );
    let squares = AFFINE.replace("2.0 * xs[i] + 1.0", "xs[i] * xs[i]");
    let xs = [1.5f32, -2.0, 3.0];
    let input = f32_bytes(&xs);
    let run = |wgsl: &str, entry_point: &str| {
        let job = Job {
            shader: Shader::Wgsl(wgsl),
            entry_point,
            ..affine_job(&input, xs.len(), 1)
        };
        f32s(&gpu.run(&job).unwrap().read_back[0])
    };
    for _ in 0..2 {
        assert_eq!(run(AFFINE, "main"), [4.0, -3.0, 7.0]);
        assert_eq!(run(&two_entries, "main"), [4.0, -3.0, 7.0]);
        assert_eq!(run(&two_entries, "negate"), [-1.5, 2.0, -3.0]);
        assert_eq!(run(&squares, "main"), [2.25, 4.0, 9.0]);
    }
}
