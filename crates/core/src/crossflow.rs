//! Cross-flow drag by strip theory, with the Hoerner and cylinder 2-D coefficients
//! (gnc_blocks.md §9; Fossen 2021 §6.7).

use crate::lanes::Real;
use nalgebra::Vector6;

const HOERNER: [[f64; 2]; 20] = [
    [0.0108623, 1.96608],
    [0.176606, 1.96573],
    [0.353025, 1.89756],
    [0.451863, 1.78718],
    [0.472838, 1.58374],
    [0.492877, 1.27862],
    [0.493252, 1.21082],
    [0.558473, 1.08356],
    [0.646401, 0.998631],
    [0.833589, 0.87959],
    [0.988002, 0.828415],
    [1.30807, 0.759941],
    [1.63918, 0.691442],
    [1.85998, 0.657076],
    [2.31288, 0.630693],
    [2.59998, 0.596186],
    [3.00877, 0.586846],
    [3.45075, 0.585909],
    [3.7379, 0.559877],
    [4.00309, 0.559315],
];

fn interp(table: &[[f64; 2]], x: f64) -> f64 {
    let k = table.windows(2).position(|w| x <= w[1][0]).unwrap_or(table.len() - 2);
    let (a, b) = (table[k], table[k + 1]);
    a[1] + (x - a[0]) * (b[1] - a[1]) / (b[0] - a[0])
}

/// Hoerner's 2-D cross-flow drag coefficient of a section of beam `b` and draft `t` (m), from
/// s = B/(2T); constant 0.559315 above s = 4.00309. Below the table (s < 0.0108623) the source
/// returns NaN; here the first value is used there (and the caller can check `s` itself).
pub fn hoerner(b: f64, t: f64) -> f64 {
    let s = b / (2.0 * t);
    if s > HOERNER[19][0] {
        HOERNER[19][1]
    } else if s <= HOERNER[0][0] {
        HOERNER[0][1]
    } else {
        interp(&HOERNER, s)
    }
}

const CYL_RE_CD: [[f64; 2]; 28] = [
    [10211.0405297256, 1.20769],
    [15543.5423211490, 1.20369],
    [24434.8681540938, 1.20823],
    [35719.8807222993, 1.21060],
    [60880.7508493947, 1.21093],
    [86174.7436190610, 1.20901],
    [118086.431856986, 1.21134],
    [149262.255516420, 1.21148],
    [214708.876786124, 1.21171],
    [230940.445891927, 1.20109],
    [271581.385758833, 1.16918],
    [297098.185911873, 1.11163],
    [325252.018159382, 1.00926],
    [361942.848517458, 0.89411],
    [409798.156149477, 0.70855],
    [475302.392082697, 0.53155],
    [524734.960427919, 0.40785],
    [578921.928291835, 0.32683],
    [638292.879987135, 0.28422],
    [744046.366191920, 0.29711],
    [853237.628592033, 0.32280],
    [1068685.70450627, 0.38909],
    [1393381.37138896, 0.47033],
    [1831850.38455424, 0.53878],
    [2258395.50114555, 0.58372],
    [2899011.91287642, 0.62868],
    [3663279.03082383, 0.64803],
    [4937305.49552761, 0.67808],
];
const KAPPA_SUB: [[f64; 2]; 7] =
    [[2.0, 0.58], [5.0, 0.62], [10.0, 0.68], [20.0, 0.74], [40.0, 0.82], [50.0, 0.87], [100.0, 0.98]];
const KAPPA_SUPER: [[f64; 2]; 7] =
    [[2.0, 0.80], [5.0, 0.80], [10.0, 0.82], [20.0, 0.90], [40.0, 0.98], [50.0, 0.99], [100.0, 1.00]];

fn clamped(table: &[[f64; 2]], x: f64) -> f64 {
    if x <= table[0][0] {
        table[0][1]
    } else if x >= table[table.len() - 1][0] {
        table[table.len() - 1][1]
    } else {
        interp(table, x)
    }
}

/// 2-D drag coefficient of a cylinder of length `l` and diameter `b` (m) in cross flow
/// (DNV-RP-C205), with Re = U_cf L 10⁶ (the source uses L, not the diameter) and the aspect-ratio
/// factor κ(L/B) of the sub- or super-critical regime.
pub fn cylinder_drag(l: f64, b: f64, nu_r: &Vector6<f64>) -> f64 {
    let (sub, sup) = cylinder_kappa(l, b);
    cylinder_drag_real(l, sub, sup, nu_r[1], nu_r[2])
}

/// The aspect-ratio factors κ(L/B) of a cylinder of length `l` and diameter `b` (m) in the sub-
/// and the super-critical regime (DNV-RP-C205), constant for a hull.
pub fn cylinder_kappa(l: f64, b: f64) -> (f64, f64) {
    (clamped(&KAPPA_SUB, l / b), clamped(&KAPPA_SUPER, l / b))
}

/// [`cylinder_drag`] over [`Real`] from the relative sway and heave speeds (m/s), with the hull's
/// κ of [`cylinder_kappa`]: C_d(Re) κ(Re < 2·10⁵), Re = √(v_r² + w_r²) L 10⁶.
#[inline(always)]
pub fn cylinder_drag_real<R: Real>(l: R, kappa_sub: R, kappa_super: R, vr: R, wr: R) -> R {
    let u_cf = (vr * vr + wr * wr).sqrt();
    let re = u_cf * l * 1e6;
    let cd = clamped_real(&CYL_RE_CD, re);
    cd * R::select(re.lt(re.lit(2e5)), kappa_sub, kappa_super)
}

/// [`clamped`] over [`Real`]: each lane's segment chosen by selects, then the same operations as
/// [`interp`] (so the same bits as the scalar form).
#[inline(always)]
fn clamped_real<R: Real>(table: &[[f64; 2]], x: R) -> R {
    let n = table.len();
    // [x₀, y₀, y₁ − y₀, x₁ − x₀] of each lane's segment (no closure: see fleet::lanes)
    let mut s =
        [x.lit(table[0][0]), x.lit(table[0][1]), x.lit(table[1][1] - table[0][1]), x.lit(table[1][0] - table[0][0])];
    for k in 1..n - 1 {
        let (a, b) = (table[k], table[k + 1]);
        let later = x.lit(a[0]).lt(x);
        s[0] = R::select(later, x.lit(a[0]), s[0]);
        s[1] = R::select(later, x.lit(a[1]), s[1]);
        s[2] = R::select(later, x.lit(b[1] - a[1]), s[2]);
        s[3] = R::select(later, x.lit(b[0] - a[0]), s[3]);
    }
    let [x0, y0, dy, dx] = s;
    let v = y0 + (x - x0) * dy / dx;
    let v = R::select(x.le(x.lit(table[0][0])), x.lit(table[0][1]), v);
    R::select(x.ge(x.lit(table[n - 1][0])), x.lit(table[n - 1][1]), v)
}

/// Which 2-D coefficient a strip uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CrossFlowModel {
    /// Hoerner's box-section coefficient from B/(2T).
    Hoerner,
    /// DNV cylinder coefficient.
    Cylinder,
}

/// Cross-flow drag [0, Y, Z, 0, M, N] (N, N·m) of a hull of length `l`, beam `b`, draft `t` (m)
/// for relative velocity ν_r, by 20 strips over 21 stations x_k = −L/2 + k L/20 (the source's
/// rectangle rule, integrated length 1.05 L), ρ = 1025 (gnc_blocks.md §9):
/// Y = −Σ ½ρT C_d |v_r + x r|(v_r + x r) dx, N = −Σ ½ρT C_d x |v_r + x r|(v_r + x r) dx, and the
/// same in heave and pitch with w_r + x q (the source's sign, kept). Because the 21 stations are
/// symmetric about midships, substituting x → −x shows this equals the physically correct strip
/// velocity w_r − x q with M = −Σ x Z (tested), so no corrected variant is needed here.
pub fn cross_flow_drag(l: f64, b: f64, t: f64, nu_r: &Vector6<f64>, model: CrossFlowModel) -> Vector6<f64> {
    let cd = match model {
        CrossFlowModel::Hoerner => hoerner(b, t),
        CrossFlowModel::Cylinder => cylinder_drag(l, b, nu_r),
    };
    cross_flow_drag_cd(l, t, cd, nu_r)
}

/// [`cross_flow_drag`] with the 2-D drag coefficient `cd` given (e.g. a Hoerner value computed
/// once for a hull of constant B/T).
#[inline]
pub fn cross_flow_drag_cd(l: f64, t: f64, cd: f64, nu_r: &Vector6<f64>) -> Vector6<f64> {
    let f = cross_flow_drag_cd_real(l, t, cd, [nu_r[1], nu_r[2], nu_r[4], nu_r[5]]);
    Vector6::new(0.0, f[0], f[1], 0.0, f[2], f[3])
}

/// [`cross_flow_drag_cd`] over [`Real`]: [Y, Z, M, N] of the strips from (v_r, w_r, q, r), with
/// length `l` (m), draft `t` (m) and drag coefficient `cd` per lane.
#[inline(always)]
pub fn cross_flow_drag_cd_real<R: Real>(l: R, t: R, cd: R, vwqr: [R; 4]) -> [R; 4] {
    let rho = 1025.0;
    let n = 20;
    let dx = l / n as f64;
    let [vr, wr, q, r] = vwqr;
    let k = t * (0.5 * rho) * cd * dx;
    let zero = vr * 0.0;
    let (mut yh, mut zh, mut mh, mut nh) = (zero, zero, zero, zero);
    for i in 0..=n {
        let xl = -(l * 0.5) + dx * i as f64;
        let vh = vr + xl * r;
        let vv = wr + xl * q;
        let uh = vh.abs() * vh;
        let uv = vv.abs() * vv;
        yh = yh - k * uh;
        zh = zh - k * uv;
        mh = mh - k * xl * uv;
        nh = nh - k * xl * uh;
    }
    [yh, zh, mh, nh]
}

#[cfg(test)]
mod tests {
    use super::*;

    use crate::test_support::rel_err as rel;

    #[test]
    fn source_heave_sign_equals_the_correct_strip_velocity() {
        // correct form: strip heave velocity w - x q, Z_k = -k |.|(.), M = -sum x Z_k
        let nu_r = Vector6::new(1.0, 0.2, 0.3, 0.0, 0.07, 0.04);
        let (l, b, t) = (2.0, 0.25, 0.2);
        let h = cross_flow_drag(l, b, t, &nu_r, CrossFlowModel::Hoerner);
        let k = 0.5 * 1025.0 * t * hoerner(b, t) * l / 20.0;
        let (mut z, mut m) = (0.0, 0.0);
        for i in 0..=20 {
            let x = -l / 2.0 + i as f64 * l / 20.0;
            let w = nu_r[2] - x * nu_r[4];
            let zk = -k * w.abs() * w;
            z += zk;
            m += -x * zk;
        }
        assert!(
            (h[2] - z).abs() < 1e-12 * z.abs() && (h[4] - m).abs() < 1e-12 * m.abs(),
            "{} {z} / {} {m}",
            h[2],
            h[4]
        );
    }

    #[test]
    fn spot_values() {
        assert!(rel(hoerner(0.25, 0.134), 0.84669797627577759) < 1e-12);
        assert!(rel(hoerner(25.0, 2.0), 0.559315) < 1e-15);
        assert!(
            rel(cylinder_drag(1.6, 0.19, &Vector6::new(0.0, 0.1, 0.05, 0.0, 0.0, 0.0)), 0.80092086110573135) < 1e-12
        );
        assert!(
            rel(cylinder_drag(1.6, 0.19, &Vector6::new(0.0, 0.001, 0.0, 0.0, 0.0, 0.0)), 0.79834665263157889) < 1e-12
        );
        assert!(
            rel(cylinder_drag(1.6, 0.19, &Vector6::new(0.0, 0.3, 0.0, 0.0, 0.0, 0.0)), 0.42294874950911054) < 1e-12
        );
        let nu_r = Vector6::new(1.0, 0.1, -0.05, 0.01, 0.02, -0.03);
        let h = cross_flow_drag(2.0, 0.25, 0.2, &nu_r, CrossFlowModel::Hoerner);
        let e = [0.0, -2.266451272022822, 0.58069129073446946, 0.0, -0.16089683118587311, 0.48269049355761912];
        for i in [1, 2, 4, 5] {
            assert!(rel(h[i], e[i]) < 1e-12, "hoerner [{i}] {} vs {}", h[i], e[i]);
        }
        let c = cross_flow_drag(1.6, 0.19, 0.19, &nu_r, CrossFlowModel::Cylinder);
        let e = [0.0, -1.3378984190256082, 0.33985526798971305, 0.0, -0.061493294094982491, 0.18447988228494744];
        for i in [1, 2, 4, 5] {
            assert!(rel(c[i], e[i]) < 1e-12, "cylinder [{i}] {} vs {}", c[i], e[i]);
        }
    }

    /// The lanes' table lookup picks each lane's own segment: the same bits as the scalar
    /// interpolation over the whole table, at every breakpoint, next to it and beyond both ends.
    struct Lookup<'a>(&'a [f64]);
    impl crate::lanes::LaneKernel for Lookup<'_> {
        type Output = ();
        #[inline(always)]
        fn run<I: crate::lanes::Isa>(self, isa: I) {
            for c in self.0.chunks_exact(I::W) {
                let got = clamped_real(&CYL_RE_CD, crate::lanes::Lanes::load(isa, c)).lanes();
                for i in 0..I::W {
                    assert_eq!(got[i].to_bits(), clamped(&CYL_RE_CD, c[i]).to_bits(), "Re {}", c[i]);
                }
            }
        }
    }

    #[test]
    fn per_lane_table_lookup_equals_the_scalar_one() {
        use crate::lanes::{dispatch_at, SimdLevel};
        let mut re: Vec<f64> = (0..4000).map(|k| 10f64.powf(3.5 + 3.5 * k as f64 / 4000.0)).collect();
        for row in CYL_RE_CD {
            re.extend([row[0], f64::from_bits(row[0].to_bits() - 1), f64::from_bits(row[0].to_bits() + 1)]);
        }
        re.extend([0.0, -1.0, 1e12, f64::INFINITY]);
        while !re.len().is_multiple_of(8) {
            re.push(1e5);
        }
        for level in [SimdLevel::Baseline, SimdLevel::Avx2Fma, SimdLevel::Avx512] {
            dispatch_at(level, Lookup(&re));
        }
    }
}
