//! f(z) of each zonal function in f64, for the references that integrate a
//! lobe over rays (a scene's expected error with `[brdf.lobe]`).

use std::f64::consts::PI;

use super::ZonalKernel;
use super::quadrature::{NUMERIC_COEFFICIENTS, legendre, y_l0_scale};

impl ZonalKernel {
    /// f(z), z the cosine between ω and the axis; 0 off its cap.
    pub fn value(self, z: f64) -> f64 {
        let on = |lower: f64, f: f64| if z >= lower { f } else { 0.0 };
        match self {
            ZonalKernel::Cos => z.max(0.0),
            ZonalKernel::CosPow(k) => on(0.0, z.powi(k as i32)),
            ZonalKernel::Phong(s) => on(0.0, f64::from(s + 1) / (2.0 * PI) * z.powi(s as i32)),
            ZonalKernel::Cap(c) => on(c.to_f64(), 1.0),
            ZonalKernel::CosCap(c) => on(c.to_f64(), z),
            ZonalKernel::Hg(g) => henyey_greenstein(g.to_f64(), z),
            ZonalKernel::CornetteShanks(g) => {
                let g = g.to_f64();
                3.0 * (1.0 + z * z) / (2.0 * (2.0 + g * g)) * henyey_greenstein(g, z)
            }
            ZonalKernel::Wrap(w) => {
                let w = w.to_f64();
                on(-w, (z + w) / ((1.0 + w) * (1.0 + w)))
            }
            ZonalKernel::Ggx(alpha) => {
                // D(h)/(4·(h·ω)) with n·h = h·ω = cos(θ/2).
                let a2 = alpha.to_f64().powi(2);
                let c2 = (1.0 + z) / 2.0;
                let d = a2 / (PI * ((a2 - 1.0) * c2 + 1.0).powi(2));
                d / (4.0 * c2.sqrt())
            }
            ZonalKernel::Schlick(k) => {
                let k = k.to_f64();
                (1.0 - k * k) / (4.0 * PI * (1.0 - k * z).powi(2))
            }
            ZonalKernel::Zh(table) => {
                let mut p = [0.0; NUMERIC_COEFFICIENTS];
                legendre(z, &mut p);
                (0u32..)
                    .zip(table.coefficients().iter())
                    .map(|(l, f)| f * y_l0_scale(l) * p[l as usize])
                    .sum()
            }
        }
    }
}

fn henyey_greenstein(g: f64, z: f64) -> f64 {
    (1.0 - g * g) / (4.0 * PI * (1.0 + g * g - 2.0 * g * z).powf(1.5))
}

#[cfg(test)]
mod tests {
    use super::super::quadrature::gauss_legendre;
    use super::super::zonal_coefficient;
    use super::*;

    /// 2π∫ f(z)·Y_l0(z) dz by Gauss–Legendre in u = √(1 + z), which takes
    /// GGX's 1/√(1 + z) at z = −1, on panels split at the `kinks` in z.
    fn projected(kernel: ZonalKernel, l: u32, kinks: &[f64]) -> f64 {
        let rule = gauss_legendre(200);
        let mut edges = vec![0.0];
        edges.extend(kinks.iter().map(|z| (1.0 + z).sqrt()));
        edges.push(2f64.sqrt());
        let mut p = [0.0; NUMERIC_COEFFICIENTS];
        let integral: f64 = edges
            .windows(2)
            .map(|e| {
                let (mid, half) = ((e[0] + e[1]) / 2.0, (e[1] - e[0]) / 2.0);
                rule.iter()
                    .map(|&(x, w)| {
                        let u = mid + half * x;
                        let z = u * u - 1.0;
                        legendre(z, &mut p);
                        w * half * 2.0 * u * kernel.value(z) * p[l as usize]
                    })
                    .sum::<f64>()
            })
            .sum();
        2.0 * PI * y_l0_scale(l) * integral
    }

    #[test]
    fn each_value_projects_to_its_zonal_coefficients() {
        let table = ZonalKernel::Zh(super::super::ZhTable::of("test", vec![0.3, -0.2, 0.1]));
        let cases = [
            ("cos", vec![0.0]),
            ("cos-pow:3", vec![0.0]),
            ("phong:8", vec![0.0]),
            ("cap:-1/3", vec![-1.0 / 3.0]),
            ("cos-cap:1/2", vec![0.5]),
            ("hg:1/2", vec![]),
            ("cornette-shanks:-1/3", vec![]),
            ("wrap:1/2", vec![-0.5]),
            ("ggx:1/2", vec![]),
            ("schlick:1/4", vec![]),
        ];
        let kernels = cases
            .iter()
            .map(|(spec, kinks)| (ZonalKernel::parse(spec).unwrap(), kinks.clone()))
            .chain([(table, vec![])]);
        for (kernel, kinks) in kernels {
            for l in 0..5 {
                let expected = zonal_coefficient(kernel, l).to_f64();
                let got = projected(kernel, l, &kinks);
                assert!(
                    (got - expected).abs() < 1e-9,
                    "{kernel} l = {l}: {got} against {expected}"
                );
            }
        }
    }
}
