//! The unit vector of the multi-input integral law (m > 1), in the arithmetic of
//! `codegen::integral_mimo`: ν = (HB)ᵀσ, μ = max|ν_c|, a = (ν/μ)/‖ν/μ‖ (0 at ν = 0 or a
//! non-finite μ), scaled by min(1, ‖σ‖/φ) with a boundary layer φ. The generated code folds
//! constant HB entries (0 and 1 drop out); that changes no bit of ν for finite σ.

/// a with ‖a‖ = min(1, ‖σ‖/φ) (1 without φ), the direction of (HB)ᵀσ; `hb` row-major m×m.
pub(super) fn unit(hb: &[f64], sigma: &[f64], phi: Option<f64>) -> Vec<f64> {
    let m = sigma.len();
    let nu: Vec<f64> = (0..m)
        .map(|c| {
            sigma
                .iter()
                .enumerate()
                .map(|(r, s)| hb.get(r * m + c).copied().unwrap_or(f64::NAN) * s)
                .sum()
        })
        .collect();
    let mut mu = 0.0f64;
    for v in &nu {
        let q = v.abs();
        if q > mu {
            mu = q;
        }
    }
    if !(mu > 0.0 && mu.is_finite()) {
        return vec![0.0; m];
    }
    let scale = match phi {
        None => 1.0,
        Some(p) => {
            let sn = sigma.iter().map(|s| s * s).sum::<f64>().sqrt() * (1.0 / p);
            if sn < 1.0 {
                sn
            } else {
                1.0
            }
        }
    };
    let a: Vec<f64> = nu.iter().map(|v| v / mu).collect();
    let norm = a.iter().map(|v| v * v).sum::<f64>().sqrt();
    let k = scale / norm;
    a.iter().map(|v| v * k).collect()
}
