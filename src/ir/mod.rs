//! A straight-line program IR for shader functions.
//!
//! A [`Function`] is a list of operations in SSA form: operation `n` defines
//! value `n`. Operands are parameters, exact constants, earlier values or
//! elements of an earlier call's result. [`Op::Linear`] is a sum of exact
//! coefficients times operands; the passes lower it to binary operations.

mod check;
mod count;
mod interpret;
mod light_loop;
mod live;
mod name;

use crate::exact::Radical;

pub use check::{check_function, check_module};
pub use count::OpCount;
pub use interpret::{Bounded, Interpreter, NATIVE_BUILTIN_ROUNDINGS};
pub use light_loop::{
    DEFAULT_LIGHT_BINDING, DIRECTIONAL_LIGHT, DIRECTIONAL_LIGHTS, LIGHT_STRIDE, LightLoop,
    SPHERE_LIGHT, SPHERE_LIGHTS,
};
pub use live::{function_max_live, max_live};
pub use name::{FunctionId, Name};

/// Index of an operation in [`Function::body`], and of the value it defines.
pub type ValueId = usize;

/// Shapes of parameters and results.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Ty {
    Scalar,
    Vec3,
    /// Four packed scalars, e.g. the angles (cos α, sin α, cos β, sin β) of a rotation.
    Vec4,
    /// A 3×3 matrix, column-major: component 3c + r is row r of column c.
    Mat3,
    Array(usize),
    /// RGB values, one vec3 per entry: component 3i + c is channel c of entry i.
    RgbArray(usize),
    /// The same values one vec4 per entry, lane c of entry i holding
    /// component 3i + c; lane w is never read (std140 and std430 lay a vec3
    /// array out so).
    PaddedRgb(usize),
    /// RGB values packed four floats to a vec4: component 3i + c is channel c
    /// of entry i, at vec4 (3i + c)/4; the last vec4's lanes past 3n pad it.
    PackedRgb(usize),
}

impl Ty {
    /// Number of f32 components.
    pub fn components(self) -> usize {
        match self {
            Ty::Scalar => 1,
            Ty::Vec3 => 3,
            Ty::Vec4 => 4,
            Ty::Mat3 => 9,
            Ty::Array(n) => n,
            Ty::RgbArray(n) | Ty::PaddedRgb(n) => 3 * n,
            Ty::PackedRgb(n) => 4 * (3 * n).div_ceil(4),
        }
    }
}

/// What a parameter means: its shape, and the inputs that make sense for
/// it (validation draws its hard cases from the role).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Role {
    /// The N² SH coefficients of N bands, at radiance scale.
    Sh { bands: u32 },
    /// The N² RGB SH coefficients of N bands, one vec3 per coefficient.
    ShRgb { bands: u32 },
    /// The same, packed four floats to a vec4 (a pre-scaled probe).
    ShRgbPacked { bands: u32 },
    /// `ShRgb` one vec4 per coefficient, `.xyz` used ([`Ty::PaddedRgb`]).
    ShRgbPadded { bands: u32 },
    /// RGB radiance, each channel ≥ 0.
    Radiance,
    /// RGB reflectance, each channel in [0, 1].
    Albedo,
    /// What a shading point holds for its lights: G = K·F_N (N²), albedo/π (3)
    /// and the normal frame's angles (4), as `shading_point` packs them.
    ShadingPoint { bands: u32 },
    /// One zonal coefficient z_l per band.
    Zonal { bands: u32 },
    /// A unit direction or normal.
    Direction,
    /// A point in world space, as light buffers hold light positions.
    Position,
    /// (cos α, sin α, cos β, sin β) = `normal_frame_angles(n)` of a unit normal.
    FrameAngles,
    /// A rotation matrix, as engines hold one.
    Rotation,
    /// A Gaussian splat's RGB SH as a 3DGS .ply stores it: f_dc, then
    /// f_rest channel-major.
    Splat { bands: u32 },
    /// The band blocks of one rotation past band 0, row-major from band 1:
    /// Σ_{1≤l<N} (2l+1)² floats.
    BandBlocks { bands: u32 },
    /// A Phong exponent s > −1.
    Exponent,
    /// cos α of a spherical cap of half-angle α.
    CapCosine,
    /// A weight in [0, 1]: albedo, specular.
    Weight,
    /// Values that one part of a split function hands to the next.
    Carried { count: usize },
    /// The N² SH coefficients of a radiance that is nowhere negative, as a
    /// probe holds it: what the low-order forms (Geomerics, ZH3, the
    /// dominant light) are defined on.
    Probe { bands: u32 },
    /// The same, one vec3 per coefficient.
    ProbeRgb { bands: u32 },
    /// `ProbeRgb` one vec4 per coefficient, `.xyz` used.
    ProbeRgbPadded { bands: u32 },
    /// A ZH3 probe: L1 and the zonal L2 coefficient about its axis
    /// ([`ZH3_COEFFICIENTS`] per channel), one vec3 each when `rgb`.
    Zh3 { rgb: bool },
    /// A pre-scaled Geomerics probe, (w, p, A, B) per channel
    /// ([`GEOMERICS_COEFFICIENTS`]), one vec3 each when `rgb`.
    Geomerics { rgb: bool },
}

/// Floats per channel of a ZH3 probe: L0, L1 and the zonal coefficient.
pub const ZH3_COEFFICIENTS: usize = 5;

/// Floats per channel of a pre-scaled Geomerics probe: w (3), p, A and B.
pub const GEOMERICS_COEFFICIENTS: usize = 6;

impl Role {
    /// The role of the same values one vec3 per entry, where an RGB form
    /// takes them so.
    pub fn rgb(self) -> Option<Role> {
        match self {
            Role::Sh { bands } => Some(Role::ShRgb { bands }),
            Role::Probe { bands } => Some(Role::ProbeRgb { bands }),
            Role::Zh3 { rgb: false } => Some(Role::Zh3 { rgb: true }),
            Role::Geomerics { rgb: false } => Some(Role::Geomerics { rgb: true }),
            _ => None,
        }
    }

    /// The role of the same values one vec4 per entry, `.xyz` used, where
    /// a padded form takes them so: the RGB SH inputs.
    pub fn padded(self) -> Option<Role> {
        match self {
            Role::ShRgb { bands } => Some(Role::ShRgbPadded { bands }),
            Role::ProbeRgb { bands } => Some(Role::ProbeRgbPadded { bands }),
            _ => None,
        }
    }

    /// The shape of a parameter with this role.
    pub fn ty(self) -> Ty {
        match self {
            Role::Sh { bands } => Ty::Array((bands * bands) as usize),
            Role::ShRgb { bands } => Ty::RgbArray((bands * bands) as usize),
            Role::ShRgbPacked { bands } => Ty::PackedRgb((bands * bands) as usize),
            Role::ShRgbPadded { bands } | Role::ProbeRgbPadded { bands } => {
                Ty::PaddedRgb((bands * bands) as usize)
            }
            Role::Radiance | Role::Albedo => Ty::Vec3,
            Role::ShadingPoint { bands } => Ty::Array((bands * bands) as usize + 7),
            Role::Zonal { bands } => Ty::Array(bands as usize),
            Role::Direction | Role::Position => Ty::Vec3,
            Role::FrameAngles => Ty::Vec4,
            Role::Rotation => Ty::Mat3,
            Role::Splat { bands } => Ty::Array(3 * (bands * bands) as usize),
            Role::BandBlocks { bands } => {
                Ty::Array((1..bands as usize).map(|l| (2 * l + 1) * (2 * l + 1)).sum())
            }
            Role::Exponent | Role::CapCosine | Role::Weight => Ty::Scalar,
            Role::Carried { count } => Ty::Array(count),
            Role::Probe { bands } => Ty::Array((bands * bands) as usize),
            Role::ProbeRgb { bands } => Ty::RgbArray((bands * bands) as usize),
            Role::Zh3 { rgb: false } => Ty::Array(ZH3_COEFFICIENTS),
            Role::Zh3 { rgb: true } => Ty::RgbArray(ZH3_COEFFICIENTS),
            Role::Geomerics { rgb: false } => Ty::Array(GEOMERICS_COEFFICIENTS),
            Role::Geomerics { rgb: true } => Ty::RgbArray(GEOMERICS_COEFFICIENTS),
        }
    }
}

#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Param {
    pub name: String,
    pub role: Role,
}

impl Param {
    pub fn ty(&self) -> Ty {
        self.role.ty()
    }
}

#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Operand {
    /// Component of a parameter (0 for scalars).
    Param {
        param: usize,
        component: usize,
    },
    Const(Radical),
    /// The scalar defined by an arithmetic operation.
    Value(ValueId),
    /// Component of the result of a call.
    Element {
        call: ValueId,
        component: usize,
    },
}

impl Operand {
    pub fn constant(&self) -> Option<&Radical> {
        match self {
            Operand::Const(c) => Some(c),
            _ => None,
        }
    }
}

/// A WGSL built-in applied to scalars, for what arithmetic cannot express:
/// roots, magnitudes, clamps and powers. Their
/// arguments are never constants that decide anything: no pass folds them
/// but `abs` of an exact constant.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Builtin {
    Sqrt,
    InverseSqrt,
    Abs,
    Max,
    Min,
    /// x^p for x ≥ 0 (WGSL: as exp2(p·log2(x))).
    Pow,
}

impl Builtin {
    /// How many scalars it takes.
    pub fn arity(self) -> usize {
        match self {
            Builtin::Max | Builtin::Min | Builtin::Pow => 2,
            _ => 1,
        }
    }

    /// Its name in WGSL, which is also GLSL's but for `inversesqrt`.
    pub fn wgsl(self) -> &'static str {
        match self {
            Builtin::Sqrt => "sqrt",
            Builtin::InverseSqrt => "inverseSqrt",
            Builtin::Abs => "abs",
            Builtin::Max => "max",
            Builtin::Min => "min",
            Builtin::Pow => "pow",
        }
    }
}

#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum Op {
    Add(Operand, Operand),
    Sub(Operand, Operand),
    Mul(Operand, Operand),
    /// a / b, for run-time quotients (e.g. of a Phong exponent).
    Div(Operand, Operand),
    /// a·b + c.
    Fma(Operand, Operand, Operand),
    /// a·b − c, one fused instruction: the negation is a free source
    /// modifier (`fma(a, b, -c)`).
    Fms(Operand, Operand, Operand),
    /// c − a·b, one fused instruction (`fma(-a, b, c)`).
    Fnma(Operand, Operand, Operand),
    /// Σ coefficient·operand.
    Linear(Vec<(Radical, Operand)>),
    /// A built-in of [`Builtin::arity`] arguments.
    Builtin(Builtin, Vec<Operand>),
    /// Calls another function of the module; each argument lists the
    /// components of one parameter.
    Call {
        callee: FunctionId,
        args: Vec<Vec<Operand>>,
    },
}

impl Op {
    pub fn operands(&self) -> Vec<&Operand> {
        match self {
            Op::Add(a, b) | Op::Sub(a, b) | Op::Mul(a, b) | Op::Div(a, b) => vec![a, b],
            Op::Fma(a, b, c) | Op::Fms(a, b, c) | Op::Fnma(a, b, c) => vec![a, b, c],
            Op::Linear(terms) => terms.iter().map(|(_, x)| x).collect(),
            Op::Builtin(_, args) => args.iter().collect(),
            Op::Call { args, .. } => args.iter().flatten().collect(),
        }
    }

    /// The same operation with every operand mapped through `f`.
    pub fn map_operands(&self, mut f: impl FnMut(&Operand) -> Operand) -> Op {
        match self {
            Op::Add(a, b) => Op::Add(f(a), f(b)),
            Op::Sub(a, b) => Op::Sub(f(a), f(b)),
            Op::Mul(a, b) => Op::Mul(f(a), f(b)),
            Op::Div(a, b) => Op::Div(f(a), f(b)),
            Op::Fma(a, b, c) => Op::Fma(f(a), f(b), f(c)),
            Op::Fms(a, b, c) => Op::Fms(f(a), f(b), f(c)),
            Op::Fnma(a, b, c) => Op::Fnma(f(a), f(b), f(c)),
            Op::Linear(terms) => Op::Linear(terms.iter().map(|(c, x)| (c.clone(), f(x))).collect()),
            Op::Builtin(builtin, args) => Op::Builtin(*builtin, args.iter().map(&mut f).collect()),
            Op::Call { callee, args } => Op::Call {
                callee: *callee,
                args: args
                    .iter()
                    .map(|arg| arg.iter().map(&mut f).collect())
                    .collect(),
            },
        }
    }
}

#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Function {
    pub id: FunctionId,
    /// One line of documentation for the emitted code.
    pub doc: String,
    pub params: Vec<Param>,
    pub result: Ty,
    pub body: Vec<Op>,
    /// The components of the result.
    pub outputs: Vec<Operand>,
}

impl Function {
    /// The components of every parameter, as a call passes them.
    pub fn param_operands(&self) -> Vec<Vec<Operand>> {
        self.params
            .iter()
            .enumerate()
            .map(|(param, p)| {
                (0..p.ty().components())
                    .map(|component| Operand::Param { param, component })
                    .collect()
            })
            .collect()
    }

    /// The functions this one calls, in first-call order.
    pub fn callees(&self) -> Vec<FunctionId> {
        let mut ids: Vec<FunctionId> = Vec::new();
        for op in &self.body {
            if let Op::Call { callee, .. } = op
                && !ids.contains(callee)
            {
                ids.push(*callee);
            }
        }
        ids
    }
}

/// The f64 twin of a [`Native`]: parameter components in, result components out.
pub type NativeEval = fn(&[Vec<f64>]) -> Vec<f64>;

/// A hand-written WGSL function that IR functions may call, for what the
/// IR cannot express (square roots, selects). Its arithmetic is counted by
/// hand and checked against naga's count of the emitted module.
#[derive(Clone, Debug)]
pub struct Native {
    pub id: FunctionId,
    pub params: Vec<Param>,
    pub result: Ty,
    /// The WGSL definition, with `{name}` where its prefixed name goes.
    pub wgsl: &'static str,
    pub ops: OpCount,
    /// The same function in f64, for the interpreter.
    pub eval: NativeEval,
}

/// Functions in dependency order: every callee comes before its callers.
#[derive(Clone, Debug, Default)]
pub struct Module {
    pub natives: Vec<Native>,
    pub functions: Vec<Function>,
}

impl Module {
    pub fn function(&self, id: impl Into<FunctionId>) -> Option<&Function> {
        let id = id.into();
        self.functions.iter().find(|f| f.id == id)
    }

    pub fn native(&self, id: impl Into<FunctionId>) -> Option<&Native> {
        let id = id.into();
        self.natives.iter().find(|f| f.id == id)
    }

    /// Adds `native` unless it is already present.
    pub fn add_native(&mut self, native: Native) {
        if self.native(native.id).is_none() {
            self.natives.push(native);
        }
    }

    /// Id, parameters and result of every native, then every function.
    pub fn signatures(&self) -> Vec<(FunctionId, &[Param], Ty)> {
        let natives = self
            .natives
            .iter()
            .map(|n| (n.id, n.params.as_slice(), n.result));
        let functions = self
            .functions
            .iter()
            .map(|f| (f.id, f.params.as_slice(), f.result));
        natives.chain(functions).collect()
    }

    /// Parameters and result of the function or native `id`.
    pub fn signature(&self, id: impl Into<FunctionId>) -> Option<(&[Param], Ty)> {
        let id = id.into();
        self.function(id)
            .map(|f| (f.params.as_slice(), f.result))
            .or_else(|| self.native(id).map(|n| (n.params.as_slice(), n.result)))
    }

    /// Every id, natives first: what the module defines.
    pub fn ids(&self) -> impl Iterator<Item = FunctionId> + '_ {
        self.natives
            .iter()
            .map(|n| n.id)
            .chain(self.functions.iter().map(|f| f.id))
    }

    /// Adds `function` unless a function of that id is already present.
    pub fn add(&mut self, function: Function) {
        if self.function(function.id).is_none() {
            self.functions.push(function);
        }
    }

    /// Puts `function` in place of the function of its id, if there is one.
    /// Puts what `build` makes in place of the function `name`, if the
    /// module has it: otherwise nothing is built.
    pub fn replace(&mut self, name: Name, build: impl FnOnce() -> Function) {
        if let Some(slot) = self.functions.iter_mut().find(|f| f.id == name) {
            let function = build();
            debug_assert_eq!(function.id, name, "the builder makes the named function");
            *slot = function;
        }
    }

    /// Adds what `build` makes, unless the function `name` is there
    /// already: then nothing is built.
    pub fn add_with(&mut self, name: Name, build: impl FnOnce() -> Function) {
        if self.function(name).is_none() {
            let function = build();
            debug_assert_eq!(function.id, name, "the builder makes the named function");
            self.functions.push(function);
        }
    }

    /// The module restricted to `roots` and the functions they reach.
    pub fn reachable_from(&self, roots: &[FunctionId]) -> Module {
        let mut keep: Vec<FunctionId> = Vec::new();
        let mut stack: Vec<FunctionId> = roots.to_vec();
        while let Some(id) = stack.pop() {
            if keep.contains(&id) {
                continue;
            }
            keep.push(id);
            if let Some(function) = self.function(id) {
                stack.extend(function.callees());
            } else {
                assert!(self.native(id).is_some(), "unknown function {id}");
            }
        }
        Module {
            natives: self
                .natives
                .iter()
                .filter(|n| keep.contains(&n.id))
                .cloned()
                .collect(),
            functions: self
                .functions
                .iter()
                .filter(|f| keep.contains(&f.id))
                .cloned()
                .collect(),
        }
    }
}

/// Builds a [`Function`] one operation at a time.
pub struct FunctionBuilder {
    function: Function,
}

impl FunctionBuilder {
    pub fn new(id: impl Into<FunctionId>, doc: impl Into<String>) -> Self {
        FunctionBuilder {
            function: Function {
                id: id.into(),
                doc: doc.into(),
                params: Vec::new(),
                result: Ty::Scalar,
                body: Vec::new(),
                outputs: Vec::new(),
            },
        }
    }

    /// Declares a parameter and returns its components.
    pub fn param(&mut self, name: &str, role: Role) -> Vec<Operand> {
        let param = self.function.params.len();
        self.function.params.push(Param {
            name: name.to_string(),
            role,
        });
        (0..role.ty().components())
            .map(|component| Operand::Param { param, component })
            .collect()
    }

    fn push(&mut self, op: Op) -> ValueId {
        self.function.body.push(op);
        self.function.body.len() - 1
    }

    pub fn add(&mut self, a: Operand, b: Operand) -> Operand {
        Operand::Value(self.push(Op::Add(a, b)))
    }

    pub fn sub(&mut self, a: Operand, b: Operand) -> Operand {
        Operand::Value(self.push(Op::Sub(a, b)))
    }

    pub fn mul(&mut self, a: Operand, b: Operand) -> Operand {
        Operand::Value(self.push(Op::Mul(a, b)))
    }

    pub fn div(&mut self, a: Operand, b: Operand) -> Operand {
        Operand::Value(self.push(Op::Div(a, b)))
    }

    pub fn linear(&mut self, terms: Vec<(Radical, Operand)>) -> Operand {
        Operand::Value(self.push(Op::Linear(terms)))
    }

    /// `builtin` of `args`, as many as its arity.
    pub fn builtin(&mut self, builtin: Builtin, args: Vec<Operand>) -> Operand {
        assert_eq!(args.len(), builtin.arity(), "arguments of {builtin:?}");
        Operand::Value(self.push(Op::Builtin(builtin, args)))
    }

    /// Calls `callee` (whose result has `result` shape) and returns the result's components.
    pub fn call(
        &mut self,
        callee: impl Into<FunctionId>,
        args: Vec<Vec<Operand>>,
        result: Ty,
    ) -> Vec<Operand> {
        let call = self.push(Op::Call {
            callee: callee.into(),
            args,
        });
        (0..result.components())
            .map(|component| Operand::Element { call, component })
            .collect()
    }

    pub fn finish(mut self, result: Ty, outputs: Vec<Operand>) -> Function {
        assert_eq!(
            result.components(),
            outputs.len(),
            "result shape of {}",
            self.function.id
        );
        self.function.result = result;
        self.function.outputs = outputs;
        self.function
    }
}
