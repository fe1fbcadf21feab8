//! Passivity certificates (the KYP lemma): rational P and ν_c, verified by exact LDLᵀ, and their
//! JSON form. The SDP that finds them is `analysis::stability::passivity::kyp`.

use num_rational::BigRational;
use num_traits::{ToPrimitive, Zero};

use super::rational::{
    first_nonpositive_pivot, rational_from_json, rationals_from_json, rationals_to_json,
};
use super::CertificateError;

/// A passivity certificate: the (scaled, rational) realisation, P and ν_c, such that
/// P ≻ 0 and [AᵀP + PA, PB − Cᵀ; BᵀP − C, 2ν_c I − (D + Dᵀ)] ≺ 0. With the scales ω0 (rad/s)
/// and σ ((m/s)/N) it proves Y(jω) + Y(jω)ᴴ ⪰ 2σν_c I for every ω.
#[derive(Debug, Clone, PartialEq)]
pub struct PassivityCertificate {
    pub a: Vec<Vec<BigRational>>,
    pub b: Vec<Vec<BigRational>>,
    pub c: Vec<Vec<BigRational>>,
    pub d: Vec<Vec<BigRational>>,
    pub p: Vec<Vec<BigRational>>,
    pub nu: BigRational,
    pub omega0: f64,
    pub sigma: f64,
}

/// Verifies a passivity certificate exactly (LDLᵀ pivots of P and of −M).
pub fn verify_passivity(c: &PassivityCertificate) -> Result<(), CertificateError> {
    let n = c.a.len();
    let k = c.d.len();
    let shape = |m: &Vec<Vec<BigRational>>, r: usize, cols: usize| {
        m.len() == r && m.iter().all(|row| row.len() == cols)
    };
    if !(shape(&c.a, n, n)
        && shape(&c.b, n, k)
        && shape(&c.c, k, n)
        && shape(&c.d, k, k)
        && shape(&c.p, n, n))
    {
        return Err(CertificateError::Shape);
    }
    for i in 0..n {
        for j in 0..i {
            if c.p[i][j] != c.p[j][i] {
                return Err(CertificateError::NotSymmetric);
            }
        }
    }
    if let Some(i) = first_nonpositive_pivot(&c.p) {
        return Err(CertificateError::PNotPositive(i));
    }
    let big = n + k;
    let mut neg_m = vec![vec![BigRational::zero(); big]; big];
    for i in 0..n {
        for j in 0..n {
            let mut s = BigRational::zero();
            for l in 0..n {
                s += &c.a[l][i] * &c.p[l][j] + &c.p[i][l] * &c.a[l][j];
            }
            neg_m[i][j] = -s;
        }
        for j in 0..k {
            let mut s = BigRational::zero();
            for l in 0..n {
                s += &c.p[i][l] * &c.b[l][j];
            }
            s -= &c.c[j][i];
            neg_m[i][n + j] = -s.clone();
            neg_m[n + j][i] = -s;
        }
    }
    let two = BigRational::from_integer(2.into());
    for i in 0..k {
        for j in 0..k {
            let mut s = -(&c.d[i][j] + &c.d[j][i]);
            if i == j {
                s += &two * &c.nu;
            }
            neg_m[n + i][n + j] = -s;
        }
    }
    if let Some(i) = first_nonpositive_pivot(&neg_m) {
        return Err(CertificateError::NotDecreasing(i));
    }
    Ok(())
}

impl PassivityCertificate {
    /// ν_c in physical units, (m/s)/N: Y(jω) + Y(jω)ᴴ ⪰ 2 ν I.
    pub fn nu_physical(&self) -> f64 {
        self.nu.to_f64().unwrap_or(f64::NAN) * self.sigma
    }

    /// As JSON: rationals as "p/q" strings.
    pub fn to_json(&self) -> serde_json::Value {
        let m = rationals_to_json;
        serde_json::json!({
            "kind": "passivity (KYP)",
            "a": m(&self.a), "b": m(&self.b), "c": m(&self.c), "d": m(&self.d),
            "p": m(&self.p), "nu": self.nu.to_string(),
            "omega0_rad_per_s": self.omega0, "sigma_m_per_s_per_n": self.sigma,
        })
    }

    /// From the JSON of [`PassivityCertificate::to_json`].
    pub fn from_json(v: &serde_json::Value) -> Result<Self, CertificateError> {
        let mat = rationals_from_json;
        let num = |k: &str| v[k].as_f64().ok_or(CertificateError::Shape);
        Ok(PassivityCertificate {
            a: mat(&v["a"])?,
            b: mat(&v["b"])?,
            c: mat(&v["c"])?,
            d: mat(&v["d"])?,
            p: mat(&v["p"])?,
            nu: rational_from_json(&v["nu"])?,
            omega0: num("omega0_rad_per_s")?,
            sigma: num("sigma_m_per_s_per_n")?,
        })
    }
}
