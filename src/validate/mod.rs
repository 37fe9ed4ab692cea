//! `shgen validate`: runs every generated function on a GPU in f32 and
//! checks it against an f64 reference within a proven rounding bound.
//!
//! # What is compared
//!
//! For each band count, the module is generated exactly as `shgen emit`
//! generates it (optimised, split, WGSL with batch kernels); each kernel is
//! compiled once, from the emitted WGSL of its function and callees (the
//! same text as in the whole module, without the rest for the GPU's
//! compiler to parse again per pipeline). Every function of the library — eval, dot,
//! diffuse_from_product, triple, each method's functions and the natives —
//! runs on a batch of inputs ([`inputs`]): labelled hard cases (axes,
//! normals within 1e-7 of ±z and ±x, within 1e-16 of ±z, coefficients of
//! magnitude 1e-6 to 1e6) and seeded random ones.
//!
//! The reference is the unoptimised library, straight from the exact
//! brackets (each constant rounded once to f64), run by the f64
//! [`Interpreter`] on the same f32 inputs. It shares nothing with the
//! optimiser, the splitter or the emitter, so a wrong constant or a lost
//! term in what runs on the GPU shows up as an error.
//!
//! # Tolerance
//!
//! An output computed in f32 by n sequential roundings (u = 2⁻²⁴) from
//! exact inputs differs from its exact value by at most
//! γ_n·M, with γ_n = n·u/(1 − n·u), where M is the same computation on
//! |inputs| and |constants| with subtractions made additions; for
//! y = Σ c_t·x_t, M = Σ |c_t·x_t|. [`Interpreter::run_bounded`] computes M
//! and n per output over the IR that runs on the GPU: an addition takes the
//! deeper operand's depth plus one, a product the sum of both plus one, a
//! constant that f32 cannot hold exactly starts at depth one (its rounding
//! to f32 is the u·|c·x| term). Natives are black boxes: |value|, with
//! their operation count plus [`crate::ir::NATIVE_BUILTIN_ROUNDINGS`] for the 2-ULP
//! builtins WGSL allows. The tolerance adds n·2⁻¹²⁶ for GPUs that flush
//! subnormal results to zero, and the f64 reference's own bound (γ_n at
//! u = 2⁻⁵³). A function passes iff |gpu − reference| ≤ tolerance for
//! every output of every record. A fused multiply-add only removes
//! roundings, so contraction by the shader compiler stays within the bound;
//! an emitted `fma` is bounded as a product and a sum, as WGSL lets a
//! driver evaluate it.
//!
//! # NaN and infinity
//!
//! Records with one NaN, +Inf or −Inf input are checked apart, not by
//! tolerance: each output must be NaN, +Inf, −Inf or finite exactly as the
//! f64 evaluation of the same IR is, so NaN reaches every output that
//! depends on the NaN input and no other (f64 propagates as f32 does). WGSL
//! does not promise IEEE behaviour here; a GPU that breaks it fails.

mod check;
pub mod inputs;
mod report;

use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

use serde::Serialize;

use crate::bands::Bands;
use crate::emit;
use crate::error::{Error, Result};
use crate::generate::{Contents, ModuleOptions, Pipeline, Request};
use crate::gpu::{AdapterChoice, Buffer, Gpu, Job, Shader};
use crate::ir::{FunctionId, Interpreter, Module, Name, Param, Role, Ty};
use crate::methods::{self, Method, TripleProduct};

use check::{Errors, NonFinite};
use inputs::Record;

/// A module under test at one band count, and the reference it must match.
#[derive(Clone, Debug)]
pub struct Subject {
    pub bands: Bands,
    /// The unoptimised library from the exact brackets: what each function means.
    pub reference: Module,
    /// What runs on the GPU; normally `generate::module`, which tests may mutate.
    pub tested: Module,
    /// Functions of `reference` not dispatched here: the subject of the
    /// methods at the same band count validates them.
    pub skip: Vec<FunctionId>,
}

impl Subject {
    /// `contents`'s unoptimised module as the reference, and what `emit`
    /// makes of that same module as the tested one. A path's subject skips
    /// what the library of its method holds (eval, dot, triple, the
    /// method's functions), which that library's subject covers: a 9-band
    /// triple alone takes seconds to compile.
    pub fn new(contents: Contents) -> Subject {
        let mut skip: Vec<FunctionId> = match &contents {
            Contents::Path(shading) => {
                // The triple product too: the library of eq5 validates it.
                let mut names =
                    methods::library_names(shading.bands().get(), shading.method().as_slice());
                names.push(Name::Triple);
                names.into_iter().map(FunctionId::from).collect()
            }
            // The light functions: the library of eq11-rot validates them.
            Contents::Lights(set) => methods::library_names(set.bands().get(), &[Method::Eq11Rot])
                .into_iter()
                .map(FunctionId::from)
                .collect(),
            Contents::Library { .. } => Vec::new(),
        };
        let checked = Request::of(contents)
            .check()
            .expect("checked contents hold together");
        let pipeline = Pipeline::new(&checked);
        let tested = pipeline.optimised().clone();
        // A path's shade_rgb means its shade once per colour channel.
        let meaning = match checked.contents() {
            Contents::Path(shading) => shading.reference_module(),
            _ => pipeline.meaning().clone(),
        };
        // The light composites mean today's per-channel magenta path.
        let reference = if meaning.function(Name::ShadeSphereLight).is_some() {
            methods::lights::per_channel_reference(&meaning, checked.bands().get())
        } else {
            meaning
        };
        // What only the reference needs is not dispatched.
        skip.extend(
            reference
                .ids()
                .filter(|id| tested.function(*id).is_none() && tested.native(*id).is_none()),
        );
        Subject {
            bands: checked.bands(),
            tested,
            reference,
            skip,
        }
    }

    /// `triple` by `algorithm`, optimised and split as `emit --triple`
    /// makes it, against the unoptimised Gaunt product: every algorithm
    /// is held to the same meaning, on the same inputs.
    pub fn triple(bands: Bands, algorithm: TripleProduct) -> Subject {
        let alone = |algorithm: TripleProduct| {
            let mut module = Module::default();
            module.add(algorithm.build(bands.get()));
            module
        };
        Subject {
            bands,
            reference: alone(TripleProduct::Gaunt),
            tested: optimised(bands, alone(algorithm)),
            skip: Vec::new(),
        }
    }

    /// The run-time zonal helpers at `bands`: `cap_zh` (caps from α = 10⁻³
    /// to π/2), `phong_zh` and `zh_rotate`, optimised and split as `emit` does.
    pub fn zonal(bands: Bands) -> Subject {
        let reference = methods::zonal_module(bands.get());
        let tested = optimised(bands, reference.clone());
        Subject {
            bands,
            reference,
            tested,
            // zh_rotate calls eval, which the library's subject validates.
            skip: vec![Name::Eval.into()],
        }
    }
}

/// `module` at `bands` through the passes and the split, as `emit` makes it.
fn optimised(bands: Bands, module: Module) -> Module {
    Pipeline::of_module(module, &ModuleOptions::new(bands))
        .optimised()
        .clone()
}

/// The result of validating one function at one band count.
#[derive(Clone, Debug, Serialize)]
pub struct FunctionReport {
    pub bands: Bands,
    pub function: String,
    /// The method whose T this function computes, if any.
    pub method: Option<&'static str>,
    pub records: usize,
    pub components: usize,
    pub max_abs: f64,
    pub max_abs_input: String,
    /// |gpu − reference| / max(|reference|, 2⁻¹²⁶).
    pub max_rel: f64,
    pub max_rel_input: String,
    /// |gpu − reference| / M, M the reference's magnitude bound (Σ|terms| of
    /// the unoptimised reference): the error in units of the scale of what
    /// the function means.
    pub max_scaled: f64,
    pub max_scaled_input: String,
    pub max_tolerance: f64,
    /// Largest error / tolerance; above 1 fails.
    pub max_error_over_tolerance: f64,
    pub worst_input: String,
    pub out_of_tolerance: usize,
    pub non_finite_records: usize,
    pub non_finite_mismatches: usize,
    pub non_finite_examples: Vec<String>,
    /// Pipeline compilation, dispatch and read-back, in seconds.
    pub gpu_seconds: f64,
    pub pass: bool,
}

/// A full validation run.
#[derive(Clone, Debug, Serialize)]
pub struct Report {
    pub adapter: String,
    pub functions: Vec<FunctionReport>,
    pub band_seconds: Vec<BandTime>,
    pub seconds: f64,
    pub pass: bool,
}

/// Wall time of one band count: generation, reference, GPU.
#[derive(Clone, Debug, Serialize)]
pub struct BandTime {
    pub bands: Bands,
    pub seconds: f64,
}

pub use report::{TABLE_HEADER, table_line};

/// What `shgen validate --triple` appends to the name of `triple` by
/// `algorithm` in its reports.
pub fn triple_suffix(algorithm: TripleProduct) -> String {
    format!(" [triple {}]", algorithm.name())
}

/// One device per core on the adapter `choice` selects. lavapipe compiles
/// the pipelines of one device one at a time, so [`validate`] compiles on
/// several devices at once.
pub fn open_devices(choice: &AdapterChoice) -> Result<Vec<Gpu>> {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    (0..cores).map(|_| Gpu::new(choice)).collect()
}

/// Validates every function of `subject.reference` by running its kernel
/// from `subject.tested`, calling `progress` as each finishes. Functions
/// run on one thread per device in `gpus`, largest first: pipeline
/// compilation dominates.
pub fn validate(
    gpus: &[Gpu],
    subject: &Subject,
    progress: &(dyn Fn(&FunctionReport) + Sync),
) -> Result<Vec<FunctionReport>> {
    let context = Context::new(subject);
    // Each function keeps its position among all of the reference's, which
    // seeds its inputs whatever the subject skips.
    let targets: Vec<_> = subject
        .reference
        .signatures()
        .into_iter()
        .enumerate()
        .filter(|(_, (id, _, _))| !subject.skip.contains(id))
        .collect();
    let mut order: Vec<usize> = (0..targets.len()).collect();
    order.sort_by_key(|&i| std::cmp::Reverse(statements(&subject.tested, targets[i].1.0)));
    let next = AtomicUsize::new(0);
    let results: Mutex<Vec<Option<Result<FunctionReport>>>> =
        Mutex::new((0..targets.len()).map(|_| None).collect());
    std::thread::scope(|scope| {
        for gpu in gpus {
            scope.spawn(|| {
                while let Some(&index) = order.get(next.fetch_add(1, Ordering::Relaxed)) {
                    let (position, signature) = targets[index];
                    let result = context.function(gpu, position, signature);
                    if let Ok(report) = &result {
                        progress(report);
                    }
                    results.lock().expect("no worker panics holding it")[index] = Some(result);
                }
            });
        }
    });
    results
        .into_inner()
        .expect("workers are done")
        .into_iter()
        .map(|r| r.unwrap_or_else(|| Err(Error::internal("no GPU device given"))))
        .collect()
}

/// Validates `function` of `subject` as a shader of the caller's own runs
/// it: `entry_point` of `shader`, composed from shgen's output by a shader
/// composer, must read the records and write the outputs as shgen's batch
/// kernels do, but flat, one float after another (binding 0 the parameters
/// flattened, binding 1 the results, binding 2 the record count in a
/// uniform `vec4<u32>`'s x, workgroups of [`emit::WORKGROUP_SIZE`]). The
/// inputs, reference and tolerance are `validate`'s for that function.
pub fn validate_composed(
    gpu: &Gpu,
    subject: &Subject,
    function: FunctionId,
    shader: Shader,
    entry_point: &str,
) -> Result<FunctionReport> {
    let (index, signature) = subject
        .reference
        .signatures()
        .into_iter()
        .enumerate()
        .find(|(_, (id, _, _))| *id == function)
        .ok_or_else(|| Error::usage(format!("no function {function} to validate")))?;
    Context::new(subject).check(index, signature, |records, components| {
        dispatch(gpu, shader, entry_point, records, components, |floats| {
            floats
        })
    })
}

/// What every function's validation shares.
struct Context<'a> {
    subject: &'a Subject,
    /// The options every function is emitted under.
    options: ModuleOptions,
    reference: Interpreter,
    tested: Interpreter,
}

impl Context<'_> {
    fn new(subject: &Subject) -> Context<'_> {
        Context {
            subject,
            options: ModuleOptions::new(subject.bands),
            reference: Interpreter::new(&subject.reference),
            tested: Interpreter::new(&subject.tested),
        }
    }

    /// Validates the function at `index` among the reference's, `(id, params, result)`,
    /// by its own batch kernel.
    fn function(
        &self,
        gpu: &Gpu,
        index: usize,
        signature: (FunctionId, &[Param], Ty),
    ) -> Result<FunctionReport> {
        let name = signature.0;
        // The emitted WGSL of the function and its callees: the same text as
        // in the whole module, which each pipeline would otherwise parse again.
        let module = self.subject.tested.reachable_from(&[name]);
        let wgsl = Pipeline::of_optimised(module, &self.options).kernels_wgsl()?;
        let kernel = emit::kernel_name(&self.options.prefix, name);
        self.check(index, signature, |records, components| {
            dispatch(
                gpu,
                Shader::Wgsl(&wgsl),
                &kernel,
                records,
                components,
                emit::batch_record_floats,
            )
        })
    }

    /// Runs `run` on the function's inputs, `(records, outputs per record)`
    /// to outputs per record, and compares them with the reference.
    fn check(
        &self,
        index: usize,
        (name, params, result): (FunctionId, &[Param], Ty),
        run: impl FnOnce(&[&Record], usize) -> Result<Vec<Vec<f32>>>,
    ) -> Result<FunctionReport> {
        let kinds: Vec<(String, Role)> = params.iter().map(|p| (p.name.clone(), p.role)).collect();
        let seed = u64::from(self.subject.bands.get()) << 32 | index as u64;
        let finite = inputs::finite_records(&kinds, seed);
        let non_finite = inputs::non_finite_records(&kinds, seed);
        let start = Instant::now();
        let all: Vec<&Record> = finite.iter().chain(&non_finite).collect();
        let outputs = run(&all, result.components())?;
        let gpu_seconds = start.elapsed().as_secs_f64();

        let mut errors = Errors::default();
        for (record, gpu_out) in finite.iter().zip(&outputs) {
            let args = record.args_f64();
            let exact = self.reference.run_bounded(name, &args)?;
            let bound = self.tested.run_bounded(name, &args)?;
            for ((&got, exact), bound) in gpu_out.iter().zip(&exact).zip(&bound) {
                errors.add(&record.label, got, exact, bound);
            }
        }
        let mut nan_check = NonFinite::default();
        for (record, gpu_out) in non_finite.iter().zip(&outputs[finite.len()..]) {
            let args = record.args_f64();
            let ieee = self.tested.run(name, &args)?;
            let folded = self.tested.run_folding_zero_products(name, &args)?;
            let infinite_input = record.args.iter().flatten().any(|x| x.is_infinite());
            nan_check.add(&record.label, infinite_input, gpu_out, &ieee, &folded);
        }
        Ok(FunctionReport {
            bands: self.subject.bands,
            function: name.to_string(),
            method: Method::ALL
                .iter()
                .find(|m| name == m.function())
                .map(|m| m.name()),
            records: finite.len(),
            components: errors.components,
            max_abs: errors.max_abs.value,
            max_abs_input: errors.max_abs.input,
            max_rel: errors.max_rel.value,
            max_rel_input: errors.max_rel.input,
            max_scaled: errors.max_scaled.value,
            max_scaled_input: errors.max_scaled.input,
            max_tolerance: errors.max_tolerance,
            max_error_over_tolerance: errors.max_ratio.value,
            worst_input: errors.max_ratio.input,
            out_of_tolerance: errors.out_of_tolerance,
            non_finite_records: nan_check.records,
            non_finite_mismatches: nan_check.mismatches,
            non_finite_examples: nan_check.described,
            gpu_seconds,
            pass: errors.out_of_tolerance == 0 && nan_check.mismatches == 0,
        })
    }
}

/// Operations in `name` and everything it calls: a proxy for compile time.
fn statements(module: &Module, name: FunctionId) -> usize {
    module
        .reachable_from(&[name])
        .functions
        .iter()
        .map(|f| f.body.len())
        .sum()
}

/// Runs `kernel` of `shader` on `records` and returns each record's outputs.
/// A record of n floats, parameters or outputs, takes `record_floats(n)` in
/// its buffer, padded with zeros: [`emit::batch_record_floats`] for shgen's
/// batch kernels, n itself for a composed shader's flat records.
fn dispatch(
    gpu: &Gpu,
    shader: Shader,
    kernel: &str,
    records: &[&Record],
    outputs_per_record: usize,
    record_floats: fn(usize) -> usize,
) -> Result<Vec<Vec<f32>>> {
    let input: Vec<u8> = records
        .iter()
        .flat_map(|r| {
            let floats: Vec<f32> = r.args.iter().flatten().copied().collect();
            let zeros = record_floats(floats.len()) - floats.len();
            floats.into_iter().chain(std::iter::repeat_n(0.0, zeros))
        })
        .flat_map(|x| x.to_le_bytes())
        .collect();
    let output_stride = record_floats(outputs_per_record);
    // `{count: u32}`, padded to the 16 bytes of a uniform block.
    let mut batch = (records.len() as u32).to_le_bytes().to_vec();
    batch.resize(16, 0);
    let workgroups = (records.len() as u32).div_ceil(emit::WORKGROUP_SIZE);
    let job = Job {
        shader,
        entry_point: kernel,
        buffers: vec![
            Buffer::Storage(&input),
            Buffer::ReadWrite {
                size: (records.len() * output_stride * 4) as u64,
            },
            Buffer::Uniform(&batch),
        ],
        workgroups: [workgroups, 1, 1],
        repeats: 1,
    };
    let output = gpu.run(&job)?;
    let values: Vec<f32> = output.read_back[0]
        .chunks_exact(4)
        .map(|b| f32::from_le_bytes(b.try_into().expect("4 bytes")))
        .collect();
    Ok(values
        .chunks_exact(output_stride)
        .map(|record| record[..outputs_per_record].to_vec())
        .collect())
}
