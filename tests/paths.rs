//! The shading paths of Fig. 3: every `shade`, run by the f64 interpreter
//! after the exact passes, against quadrature; the emitted WGSL of each is
//! valid, holds only what `shade` reaches, and counts what the IR counts.
//!
//! What is compared. L, V and the packed inputs are random band-limited SH
//! vectors; F is the Phong lobe projected to N bands (its zonal
//! coefficients by quadrature, rotated to r). The reference is
//! L_o = albedo/π·∫ A·c dω + specular·∫ A·c·F dω, where A is the function
//! multiplied by the cosine (L, or P_N[L·V] for general) and c the cosine
//! the method uses: the exact clamped cosine over the hemisphere of n for
//! eq11 and eq11-rot, so that their only approximation is the projection of
//! F; the cosine projected to N bands (eq5, eq10) or to 3 bands (eq10-l3)
//! over the sphere. For prt and cos-light it is ∫ A·B and ∫ A·B·F over the
//! sphere for the two packed inputs.

use crate::common;
use crate::reference;

use std::f64::consts::PI;

use common::naga_count::{assert_counts_agree, reachable_from};
use common::random::Random;
use shgen::backends::{Lang, Output};
use shgen::bands::Bands;
use shgen::exact::coefficient_count;
use shgen::generate::{Contents, Request};
use shgen::ir::{Interpreter, Name};
use shgen::methods::Method;
use shgen::methods::paths::{Path, Shading, Terms};
use shgen::passes::{Options, optimize_module};

fn interpreter(bands: u32, path: Path, method: Option<Method>) -> Interpreter {
    Interpreter::new(&optimised(bands, path, method, path.default_terms()))
}

/// The path's module of `terms`, through the passes.
fn optimised(bands: u32, path: Path, method: Option<Method>, terms: Terms) -> shgen::ir::Module {
    let module = shading(bands, path, method, terms).unwrap().module();
    optimize_module(&module, Options::default())
}

fn shading(
    bands: u32,
    path: Path,
    method: Option<Method>,
    terms: Terms,
) -> shgen::error::Result<Shading> {
    Shading::new(Bands::of(bands), path, method, terms)
}

/// The cosine a method multiplies by.
#[derive(Clone, Copy)]
enum Cosine {
    /// max(0, n·ω), exactly.
    Clamped,
    /// The clamped cosine projected to this many bands around n.
    Projected(u32),
}

impl Cosine {
    fn of(method: Method, bands: u32) -> Cosine {
        match method {
            Method::Eq11 | Method::Eq11Rot => Cosine::Clamped,
            Method::Eq5 | Method::Eq10 => Cosine::Projected(bands),
            Method::Eq10L3 => Cosine::Projected(bands.min(3)),
        }
    }
}

/// Inputs of one shading point, in the world frame.
struct Point {
    bands: u32,
    n: [f64; 3],
    r: [f64; 3],
    s: f64,
    albedo: f64,
    specular: f64,
}

impl Point {
    fn random(bands: u32, random: &mut Random) -> Point {
        Point {
            bands,
            n: random.unit(),
            r: random.unit(),
            s: [1.0, 4.5, 20.0, 150.0][(random.next().abs() * 4.0) as usize % 4],
            albedo: 0.5 + 0.5 * random.next().abs(),
            specular: 0.5 * random.next().abs(),
        }
    }

    /// F: the Phong lobe about r projected to N bands.
    fn lobe(&self) -> Vec<f64> {
        let z = reference::phong_zonal_f64(self.bands, self.s);
        let y = reference::sh_eval_f64(self.bands, self.r);
        y.iter()
            .enumerate()
            .map(|(i, y)| {
                let l = (i as f64).sqrt() as usize;
                (4.0 * PI / (2 * l + 1) as f64).sqrt() * z[l] * y
            })
            .collect()
    }

    /// albedo/π·∫ a·c + specular·∫ a·c·F for the SH function a and cosine c.
    fn with_cosine(&self, a: &[f64], cosine: Cosine) -> f64 {
        let f = self.lobe();
        let n = self.n;
        let degree = 2 * self.bands;
        let (quadrature, cos) = match cosine {
            Cosine::Clamped => (reference::hemisphere_about(n, degree), None),
            Cosine::Projected(m) => (
                reference::Quadrature::sphere(degree + m),
                Some(
                    (0..m)
                        .map(|l| {
                            reference::cos_zonal_f64(l) * ((2 * l + 1) as f64 / (4.0 * PI)).sqrt()
                        })
                        .collect::<Vec<f64>>(),
                ),
            ),
        };
        let c = |w: [f64; 3]| {
            let t = n[0] * w[0] + n[1] * w[1] + n[2] * w[2];
            match &cos {
                None => t,
                Some(z) => z
                    .iter()
                    .enumerate()
                    .map(|(l, zl)| zl * reference::legendre(l as u32, t))
                    .sum(),
            }
        };
        let value = |w| reference::sh_value_f64(a, w);
        let diffuse = quadrature.integrate(|w| value(w) * c(w));
        let specular = quadrature.integrate(|w| value(w) * c(w) * reference::sh_value_f64(&f, w));
        self.albedo / PI * diffuse + self.specular * specular
    }

    /// albedo/π·∫ a·b + specular·∫ a·b·F over the sphere.
    fn packed(&self, a: &[f64], b: &[f64]) -> f64 {
        let f = self.lobe();
        let quadrature = reference::Quadrature::sphere(3 * self.bands);
        let ab = |w| reference::sh_value_f64(a, w) * reference::sh_value_f64(b, w);
        let diffuse = quadrature.integrate(ab);
        let specular = quadrature.integrate(|w| ab(w) * reference::sh_value_f64(&f, w));
        self.albedo / PI * diffuse + self.specular * specular
    }

    fn scalars(&self) -> [Vec<f64>; 3] {
        [vec![self.s], vec![self.albedo], vec![self.specular]]
    }
}

/// P_N[a·b] by quadrature.
fn product_f64(bands: u32, a: &[f64], b: &[f64]) -> Vec<f64> {
    reference::project_f64(
        bands,
        |w| reference::sh_value_f64(a, w) * reference::sh_value_f64(b, w),
        false,
    )
}

/// Coefficients of f∘Rᵀ for the rotation R that takes n to +z, by
/// quadrature: the inputs of eq11, which expects them in the normal frame.
fn to_normal_frame(bands: u32, coefficients: &[f64], n: [f64; 3]) -> Vec<f64> {
    let [t1, t2] = frame(n);
    // d in the normal frame is d_x·t1 + d_y·t2 + d_z·n in the world.
    let world = |d: [f64; 3]| [0, 1, 2].map(|i| d[0] * t1[i] + d[1] * t2[i] + d[2] * n[i]);
    reference::project_f64(
        bands,
        |d| reference::sh_value_f64(coefficients, world(d)),
        false,
    )
}

/// Direction `d` (world) in the normal frame of [`to_normal_frame`].
fn direction_to_normal_frame(d: [f64; 3], n: [f64; 3]) -> [f64; 3] {
    let [t1, t2] = frame(n);
    let along = |a: [f64; 3]| a[0] * d[0] + a[1] * d[1] + a[2] * d[2];
    [along(t1), along(t2), along(n)]
}

/// Two unit vectors completing n to a right-handed orthonormal frame.
fn frame(n: [f64; 3]) -> [[f64; 3]; 2] {
    let helper = if n[0].abs() < 0.9 {
        [1.0, 0.0, 0.0]
    } else {
        [0.0, 1.0, 0.0]
    };
    let along = helper[0] * n[0] + helper[1] * n[1] + helper[2] * n[2];
    let t1 = reference::normalised([0, 1, 2].map(|i| helper[i] - along * n[i]));
    let t2 = [
        n[1] * t1[2] - n[2] * t1[1],
        n[2] * t1[0] - n[0] * t1[2],
        n[0] * t1[1] - n[1] * t1[0],
    ];
    [t1, t2]
}

fn close(got: f64, want: f64, what: &str) {
    assert!(
        (got - want).abs() <= 1e-10 * (1.0 + want.abs()),
        "{what}: {got} vs {want}"
    );
}

/// `shade` of magenta or general with `method`; `visibility` for general.
fn check_cosine_path(path: Path, method: Method, bands: u32, random: &mut Random) {
    let run = interpreter(bands, path, Some(method));
    let count = coefficient_count(bands);
    for _ in 0..3 {
        let point = Point::random(bands, random);
        let l = random.vector(count);
        let v = (path == Path::General).then(|| random.vector(count));
        let multiplied = match &v {
            Some(v) => product_f64(bands, &l, v),
            None => l.clone(),
        };
        let want = point.with_cosine(&multiplied, Cosine::of(method, bands));
        let [s, albedo, specular] = point.scalars();
        let (inputs, r): (Vec<Vec<f64>>, Vec<f64>) = if method == Method::Eq11 {
            // Everything in the normal frame, no n.
            let frame_of = |c: &[f64]| to_normal_frame(bands, c, point.n);
            let mut inputs = vec![frame_of(&l)];
            inputs.extend(v.iter().map(|v| frame_of(v)));
            (inputs, direction_to_normal_frame(point.r, point.n).to_vec())
        } else {
            let mut inputs = vec![l.clone()];
            inputs.extend(v.clone());
            inputs.push(point.n.to_vec());
            (inputs, point.r.to_vec())
        };
        let mut args = inputs;
        args.extend([r, s, albedo, specular]);
        let got = run.run(Name::Shade, &args).unwrap()[0];
        close(
            got,
            want,
            &format!("{} {} {bands} bands", path.name(), method.name()),
        );
    }
}

#[test]
fn magenta_matches_quadrature_for_every_method() {
    let mut random = Random(1);
    for bands in [1, 2, 3, 5] {
        for method in Method::ALL {
            check_cosine_path(Path::Magenta, method, bands, &mut random);
        }
    }
    for method in [Method::Eq11, Method::Eq11Rot] {
        check_cosine_path(Path::Magenta, method, 9, &mut random);
    }
}

#[test]
fn general_matches_quadrature_for_every_method() {
    let mut random = Random(2);
    for bands in [1, 2, 3, 4] {
        for method in Method::ALL {
            check_cosine_path(Path::General, method, bands, &mut random);
        }
    }
}

#[test]
fn prt_and_cos_light_match_quadrature() {
    let mut random = Random(3);
    for path in [Path::Prt, Path::CosLight] {
        for bands in [1, 2, 3, 5] {
            let run = interpreter(bands, path, None);
            let count = coefficient_count(bands);
            for _ in 0..3 {
                let point = Point::random(bands, &mut random);
                let (a, b) = (random.vector(count), random.vector(count));
                let want = point.packed(&a, &b);
                let [s, albedo, specular] = point.scalars();
                let args = [a, b, point.r.to_vec(), s, albedo, specular];
                let got = run.run(Name::Shade, &args).unwrap()[0];
                close(got, want, &format!("{} {bands} bands", path.name()));
            }
        }
    }
}

#[test]
fn irradiance_matches_quadrature_and_eq9_at_every_band_count() {
    let mut random = Random(4);
    for bands in [1, 3, 5, 9] {
        let world = interpreter(bands, Path::Irradiance, None);
        let local = interpreter(bands, Path::Irradiance, Some(Method::Eq11));
        let magenta = interpreter(bands, Path::Magenta, Some(Method::Eq11Rot));
        let magenta_local = interpreter(bands, Path::Magenta, Some(Method::Eq11));
        let count = coefficient_count(bands);
        for _ in 0..10 {
            let point = Point::random(bands, &mut random);
            let l = random.vector(count);
            let e = world
                .run(
                    Name::Shade,
                    &[l.clone(), point.n.to_vec(), vec![point.albedo]],
                )
                .unwrap()[0];
            let diffuse_only = Point {
                specular: 0.0,
                ..point
            };
            let what = format!("irradiance {bands} bands");
            close(e, diffuse_only.with_cosine(&l, Cosine::Clamped), &what);
            // Eq. 9 from the product with the exact cosine, through the zxzxz rotation.
            let [s, albedo, specular] = diffuse_only.scalars();
            let args = [l.clone(), point.n.to_vec(), point.r.to_vec(), s.clone()];
            let args = [&args[..], &[albedo.clone(), specular.clone()]].concat();
            let eq9 = magenta.run(Name::Shade, &args).unwrap()[0];
            assert!((e - eq9).abs() < 1e-12, "{what}: E {e} vs Eq. 9 {eq9}");
            // In the normal frame: row 0 of K against Eq. 11 without rotation.
            let d = local
                .run(Name::Shade, &[l.clone(), albedo.clone()])
                .unwrap()[0];
            let args = [l, point.r.to_vec(), s, albedo, specular];
            let eq11 = magenta_local.run(Name::Shade, &args).unwrap()[0];
            assert!((d - eq11).abs() < 1e-12, "{what}: D {d} vs Eq. 11 {eq11}");
        }
    }
}

#[test]
fn transfer_shades_the_precomputed_product() {
    let mut random = Random(5);
    for bands in [1, 2, 4, 9] {
        let run = interpreter(bands, Path::Transfer, None);
        let count = coefficient_count(bands);
        let mut one = vec![0.0; count];
        one[0] = (4.0 * PI).sqrt();
        for _ in 0..3 {
            let point = Point::random(bands, &mut random);
            let t = random.vector(count);
            let want = point.packed(&t, &one);
            let [s, albedo, specular] = point.scalars();
            let got = run
                .run(Name::Shade, &[t, point.r.to_vec(), s, albedo, specular])
                .unwrap()[0];
            close(got, want, &format!("transfer {bands} bands"));
        }
    }
}

/// Runs `shade` of `terms` with the named arguments it takes out of `all`.
fn shade_with(
    bands: u32,
    path: Path,
    method: Option<Method>,
    terms: Terms,
    all: &[(&str, Vec<f64>)],
) -> f64 {
    let module = optimised(bands, path, method, terms);
    let (params, _) = module.signature(Name::Shade).unwrap();
    let args: Vec<Vec<f64>> = params
        .iter()
        .map(|p| {
            all.iter()
                .find(|(name, _)| *name == p.name)
                .unwrap_or_else(|| panic!("no argument {}", p.name))
                .1
                .clone()
        })
        .collect();
    Interpreter::new(&module).run(Name::Shade, &args).unwrap()[0]
}

#[test]
fn one_term_alone_is_the_full_shade_with_the_other_weighted_zero() {
    let diffuse = Terms {
        diffuse: true,
        specular: false,
    };
    let specular = Terms {
        diffuse: false,
        specular: true,
    };
    let mut random = Random(6);
    for path in Path::ALL.into_iter().filter(|p| *p != Path::Irradiance) {
        for bands in [1, 3] {
            let count = coefficient_count(bands);
            let method = path.default_method();
            let mut all: Vec<(&str, Vec<f64>)> = ["l", "t", "t_vis", "v"]
                .into_iter()
                .map(|name| (name, random.vector(count)))
                .collect();
            let point = Point::random(bands, &mut random);
            all.extend([
                ("n", point.n.to_vec()),
                ("r", point.r.to_vec()),
                ("s", vec![point.s]),
            ]);
            let weighted = |albedo: f64, weight: f64| {
                let mut all = all.clone();
                all.extend([("albedo", vec![albedo]), ("specular", vec![weight])]);
                all
            };
            let full = |albedo, weight| {
                shade_with(bands, path, method, Terms::BOTH, &weighted(albedo, weight))
            };
            let what = format!("{} {bands} bands", path.name());
            close(
                shade_with(bands, path, method, diffuse, &weighted(0.7, 0.0)),
                full(0.7, 0.0),
                &format!("{what} diffuse"),
            );
            close(
                shade_with(bands, path, method, specular, &weighted(0.0, 0.4)),
                full(0.0, 0.4),
                &format!("{what} specular"),
            );
        }
    }
    // Without the specular term the packed paths need no product.
    for path in [Path::Prt, Path::CosLight] {
        let module = shading(5, path, None, diffuse).unwrap().module();
        assert!(module.function(Name::Triple).is_none(), "{}", path.name());
    }
    assert_eq!(
        shading(
            3,
            Path::Magenta,
            None,
            Terms {
                diffuse: false,
                specular: false
            }
        )
        .unwrap_err()
        .message,
        "shade needs the diffuse or the specular term"
    );
}

/// The emitted WGSL of `path` (include mode: functions alone) and its IR.
fn emitted(bands: u32, path: Path, method: Option<Method>) -> (shgen::ir::Module, String) {
    let shading = shading(bands, path, method, path.default_terms()).unwrap();
    let request = Request::of(Contents::Path(shading)).include(true);
    crate::common::pipeline::optimised_and_wgsl(&request)
}

fn path_methods(path: Path) -> Vec<Option<Method>> {
    match (path, path.default_method()) {
        (_, Some(_)) => Method::ALL.into_iter().map(Some).collect(),
        (Path::Irradiance, None) => vec![None, Some(Method::Eq11)],
        (_, None) => vec![None],
    }
}

#[test]
fn every_path_emits_valid_wgsl_of_exactly_what_shade_reaches_with_the_irs_counts() {
    let mut table = Vec::new();
    for path in Path::ALL {
        for method in path_methods(path) {
            // Every band count of the report for the default method, fewer for the others.
            let all_bands: &[u32] = if method == path.default_method() {
                &[1, 3, 5, 7, 9]
            } else {
                &[1, 3, 5]
            };
            for &bands in all_bands {
                let (module, text) = emitted(bands, path, method);
                let (parsed, _) = shgen::backends::parse(&text).unwrap_or_else(|e| panic!("{e}"));
                let mut names: Vec<String> = parsed
                    .functions
                    .iter()
                    .map(|(_, f)| f.name.clone().unwrap())
                    .collect();
                names.sort();
                assert!(parsed.entry_points.is_empty());
                // The comparison methods have no RGB shade.
                let roots: Vec<&str> = ["sh_shade", "sh_shade_rgb"]
                    .into_iter()
                    .filter(|root| names.iter().any(|n| n == root))
                    .collect();
                assert_eq!(reachable_from(&parsed, &roots), names, "{}", path.name());
                let ir = assert_counts_agree(&module, &parsed, &format!("{bands}"));
                let method_name = method.map_or("-", Method::name);
                let shade = ir[&Name::Shade.into()];
                table.push(format!(
                    "{:<10} {:<8} N={bands}: mul {} add {} div {} total {}",
                    path.name(),
                    method_name,
                    shade.mul,
                    shade.add,
                    shade.div,
                    shade.total()
                ));
            }
        }
    }
    println!("{}", table.join("\n"));
}

#[test]
fn shade_signatures_are_documented_ones() {
    let signature = |path, method: Option<Method>| {
        let (_, text) = emitted(3, path, method);
        text.lines()
            .find(|line| line.starts_with("fn sh_shade("))
            .unwrap()
            .to_string()
    };
    let k = "array<f32, 9>";
    let tail = "r: vec3<f32>, s: f32, albedo: f32, specular: f32) -> f32 {";
    assert_eq!(
        signature(Path::Magenta, None),
        format!("fn sh_shade(l: {k}, n: vec3<f32>, {tail}")
    );
    assert_eq!(
        signature(Path::Magenta, Some(Method::Eq11)),
        format!("fn sh_shade(l: {k}, {tail}")
    );
    assert_eq!(
        signature(Path::Prt, None),
        format!("fn sh_shade(l: {k}, t_vis: {k}, {tail}")
    );
    assert_eq!(
        signature(Path::CosLight, None),
        format!("fn sh_shade(t: {k}, v: {k}, {tail}")
    );
    assert_eq!(
        signature(Path::General, None),
        format!("fn sh_shade(l: {k}, v: {k}, n: vec3<f32>, {tail}")
    );
    assert_eq!(
        signature(Path::Transfer, None),
        format!("fn sh_shade(t: {k}, {tail}")
    );
    assert_eq!(
        signature(Path::Irradiance, None),
        format!("fn sh_shade(l: {k}, n: vec3<f32>, albedo: f32) -> f32 {{")
    );
    assert_eq!(
        signature(Path::Irradiance, Some(Method::Eq11)),
        format!("fn sh_shade(l: {k}, albedo: f32) -> f32 {{")
    );
}

#[test]
fn invalid_combinations_are_one_line_errors() {
    let cases = [
        (
            Path::Prt,
            Some(Method::Eq11),
            3,
            "path prt takes no method, got eq11",
        ),
        (
            Path::Irradiance,
            Some(Method::Eq5),
            3,
            "path irradiance takes no method or eq11 (L in the normal frame), got eq5",
        ),
        (
            Path::CosLight,
            None,
            10,
            "path cos-light supports 1 to 9 bands, got 10",
        ),
        (
            Path::General,
            Some(Method::Eq11),
            12,
            "path general with method eq11 supports 1 to 9 bands, got 12",
        ),
        (
            Path::Magenta,
            Some(Method::Eq10),
            10,
            "path magenta with method eq10 supports 1 to 9 bands, got 10",
        ),
    ];
    for (path, method, bands, message) in cases {
        let error = shading(bands, path, method, Terms::BOTH).unwrap_err();
        assert_eq!(error.message, message);
    }
    assert!(shading(16, Path::Magenta, None, Terms::BOTH).is_ok());
}

/// Exit code, stdout and stderr of `shgen args…`.
fn shgen(args: &[&str]) -> (i32, String, String) {
    let output = common::binary::shgen(args);
    (
        output.status.code().unwrap(),
        String::from_utf8(output.stdout).unwrap(),
        String::from_utf8(output.stderr).unwrap(),
    )
}

#[test]
fn the_cli_emits_one_shade_per_path_and_keeps_the_library_without_path() {
    let (code, text, _) = shgen(&["emit", "--bands", "3", "--include", "--path", "cos-light"]);
    assert_eq!(code, 0);
    assert_eq!(text.matches("fn sh_shade(").count(), 1);
    assert!(!text.contains("fn sh_mul_cos"));
    let (code, default_path, _) =
        shgen(&["emit", "--bands", "3", "--include", "--path", "magenta"]);
    assert_eq!(code, 0);
    assert!(default_path.contains("fn sh_mul_cos_world("));
    // GLSL holds one entry point: a path's is the kernel of sh_shade.
    let (code, glsl, err) = shgen(&["emit", "--bands", "3", "--path", "prt", "--lang", "glsl"]);
    assert_eq!(code, 0, "{err}");
    assert!(glsl.contains("void main()") && glsl.contains("sh_shade("));
    let (_, library, _) = shgen(&["emit", "--bands", "3", "--include"]);
    let Output::Text(expected) = crate::common::pipeline::output(
        &Request::new(3)
            .include(true)
            .command_line("shgen emit --bands 3 --include"),
        Lang::Wgsl,
    ) else {
        panic!("WGSL is text");
    };
    assert_eq!(library, expected);
    assert!(!library.contains("fn sh_shade("));
    for (args, message) in [
        (
            vec!["emit", "--bands", "10", "--path", "prt"],
            "shgen: error: path prt supports 1 to 9 bands, got 10\n",
        ),
        (
            vec![
                "emit", "--bands", "3", "--path", "magenta", "--method", "eq5,eq11",
            ],
            "shgen: error: path magenta takes one method, got 2\n",
        ),
    ] {
        let (code, out, err) = shgen(&args);
        assert_eq!((code, out.as_str(), err.as_str()), (2, "", message));
    }
}

#[test]
fn paths_have_their_cli_and_json_names() {
    for path in Path::ALL {
        let json = serde_json::to_string(&path).unwrap();
        assert_eq!(json, format!("\"{}\"", path.name()));
        let value = <Path as clap::ValueEnum>::from_str(path.name(), false).unwrap();
        assert_eq!(value, path);
    }
    assert_eq!(Path::default(), Path::Magenta);
}

#[test]
fn every_rgb_shade_is_its_shade_per_channel_with_each_product_once() {
    use shgen::ir::{FunctionId, OpCount};
    let mut random = Random(17);
    let rgb = FunctionId::from(Name::Shade).rgb();
    for path in Path::ALL {
        let methods: &[Option<Method>] = match path {
            Path::Magenta | Path::General | Path::Irradiance => &[None, Some(Method::Eq11)],
            _ => &[None],
        };
        for &method in methods {
            for terms in [Terms::BOTH, Terms::DIFFUSE, Terms::SPECULAR] {
                for bands in [1, 2, 4] {
                    let Ok(shading) = shading(bands, path, method, terms) else {
                        continue;
                    };
                    let what = format!("{path:?} {method:?} {terms:?} {bands}");
                    let tested = optimize_module(&shading.module(), Options::default());
                    let reference = Interpreter::new(&shading.reference_module());
                    let (params, _) = tested.signature(rgb).unwrap_or_else(|| panic!("{what}"));
                    let args: Vec<Vec<f64>> = params
                        .iter()
                        .map(|p| match p.ty() {
                            shgen::ir::Ty::Vec3 => random.unit().to_vec(),
                            ty => random.vector(ty.components()),
                        })
                        .collect();
                    let args: Vec<Vec<f64>> = params
                        .iter()
                        .zip(args)
                        .map(|(p, a)| {
                            if p.name == "s" {
                                vec![5.0 + 20.0 * a[0].abs()]
                            } else {
                                a
                            }
                        })
                        .collect();
                    let got = Interpreter::new(&tested).run(rgb, &args).unwrap();
                    let expected = reference.run(rgb, &args).unwrap();
                    let scale = expected.iter().fold(1e-12f64, |m, x| m.max(x.abs()));
                    for (g, e) in got.iter().zip(&expected) {
                        assert!(
                            (g - e).abs() <= 1e-10 * scale,
                            "{what}: {got:?} vs {expected:?}"
                        );
                    }
                    // The product once: never more than three channels of shade.
                    let counts = OpCount::of_module(&tested);
                    let per_channel = counts[&Name::Shade.into()].total() * 3;
                    assert!(counts[&rgb].total() <= per_channel, "{what}");
                }
            }
        }
    }
}

#[test]
fn at_nine_bands_rgb_shades_cost_a_fraction_of_three_channels() {
    use shgen::ir::{FunctionId, OpCount};
    let rgb = FunctionId::from(Name::Shade).rgb();
    for path in Path::ALL {
        let shading = shading(9, path, None, path.default_terms()).unwrap();
        let counts = OpCount::of_module(&optimize_module(&shading.module(), Options::default()));
        let (one, three) = (
            counts[&rgb].total(),
            3 * counts[&Name::Shade.into()].total(),
        );
        eprintln!("{}: shade_rgb {one}, three shades {three}", path.name());
        assert!(one < three, "{path:?}: {one} vs {three}");
    }
}

#[test]
fn a_fixed_lobe_shades_as_the_phong_lobe_of_its_exponent() {
    // phong:8 as a fixed lobe: its f_l are phong_zh(8)'s, exactly, so the
    // two shadings differ only in the parameter s.
    let lobe = shgen::brackets::ZonalKernel::Phong(8);
    let mut random = Random(41);
    for (bands, method) in [(3, Method::Eq11), (9, Method::Eq11Rot)] {
        let phong =
            Shading::new(Bands::of(bands), Path::Magenta, Some(method), Terms::BOTH).unwrap();
        let fixed = phong.with_lobe(lobe, shgen::Window::NONE).unwrap();
        let run = |shading: Shading, args: &[Vec<f64>]| {
            let module = optimize_module(&shading.module(), Options::default());
            Interpreter::new(&module).run(Name::Shade, args).unwrap()[0]
        };
        let l = random.vector(coefficient_count(bands));
        let r = random.unit().to_vec();
        let mut args = vec![l];
        if method == Method::Eq11Rot {
            args.push(random.unit().to_vec());
        }
        args.push(r);
        let tail = [vec![0.7], vec![0.4]];
        let with_s: Vec<Vec<f64>> = args
            .iter()
            .cloned()
            .chain([vec![8.0]])
            .chain(tail.clone())
            .collect();
        let without_s: Vec<Vec<f64>> = args.into_iter().chain(tail).collect();
        let (expected, got) = (run(phong, &with_s), run(fixed, &without_s));
        assert!(
            (expected - got).abs() <= 1e-12 * expected.abs().max(1.0),
            "{bands} bands: {expected} against {got}"
        );
        let shade = fixed.module();
        let shade = shade.function(Name::Shade).unwrap();
        assert!(!shade.params.iter().any(|p| p.name == "s"), "no exponent");
        assert!(shade.doc.contains("phong:8"), "{}", shade.doc);
    }
    // Only a shading with a specular term takes a lobe.
    let diffuse = Shading::new(Bands::of(3), Path::Magenta, None, Terms::DIFFUSE).unwrap();
    assert!(diffuse.with_lobe(lobe, shgen::Window::NONE).is_err());
}
