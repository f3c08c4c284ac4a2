//! Wind: relative wind, gust spectra, wind-load coefficients of Isherwood (1972) and
//! Blendermann (1994), and a mean-wind disturbance (environment.md §6).

use crate::cosine_sum::{CosineSum, CosineSumTracker};
use std::sync::Arc;
use vesselsim_core::disturbance::Disturbance;
use vesselsim_core::flow_load::FlowLoad;
use vesselsim_core::vessel::Loads;

/// Air density (kg/m³), the value used by MSS.
pub const RHO_AIR: f64 = 1.224;

use vesselsim_core::angle::wrap;

/// Relative wind (§6.2) for wind speed V_w (m/s) towards β_w (rad), heading ψ and body velocity
/// (u, v): returns (u_rw, v_rw, V_rw, γ_rw) with γ_rw = wrap(−atan2(v_rw, u_rw)) (0: from ahead,
/// +π/2: from port).
pub fn relative_wind(v_w: f64, beta_w: f64, psi: f64, u: f64, v: f64) -> (f64, f64, f64, f64) {
    let (s, c) = (beta_w - psi).sin_cos();
    let (urw, vrw) = (u - v_w * c, v - v_w * s);
    (urw, vrw, (urw * urw + vrw * vrw).sqrt(), wrap(-vrw.atan2(urw)))
}

/// Harris gust spectrum S_f(f) ((m/s)²/Hz), L = 1800 m, surface drag κ (default 0.0026).
pub fn harris(f: f64, u10: f64, kappa: f64) -> f64 {
    let l = 1800.0;
    let x = l * f / u10;
    4.0 * kappa * l * u10 / (2.0 + x * x).powf(5.0 / 6.0)
}

/// Davenport gust spectrum S_f(f), L = 1200 m.
pub fn davenport(f: f64, u10: f64, kappa: f64) -> f64 {
    let l = 1200.0;
    let x = l * f / u10;
    4.0 * kappa * l * u10 * x / (1.0 + x * x).powf(4.0 / 3.0)
}

/// NORSOK (Frøya) gust spectrum S_f(f) for the 1-h mean U0 at 10 m and height z (m).
pub fn norsok(f: f64, u0: f64, z: f64) -> f64 {
    let n = 0.468;
    let ft = 172.0 * f * (z / 10.0).powf(2.0 / 3.0) * (u0 / 10.0).powf(-0.75);
    320.0 * (u0 / 10.0).powi(2) * (z / 10.0).powf(0.45) / (1.0 + ft.powf(n)).powf(5.0 / (3.0 * n))
}

/// Log-law wind profile U(z)/U10 with surface drag κ: z0 = 10 exp(−0.4/√κ).
pub fn log_profile(z: f64, kappa: f64) -> f64 {
    let z0 = 10.0 * (-0.4 / kappa.sqrt()).exp();
    (z / z0).ln() / (10.0 / z0).ln()
}

const ISH_DEG: [f64; 19] = [
    0.0, 10.0, 20.0, 30.0, 40.0, 50.0, 60.0, 70.0, 80.0, 90.0, 100.0, 110.0, 120.0, 130.0, 140.0, 150.0, 160.0, 170.0,
    180.0,
];
#[rustfmt::skip]
#[allow(clippy::approx_constant)] // 3.14 is Isherwood's A1 at 150 deg, not pi
const ISH_A: [[f64; 7]; 19] = [
    [2.152, -5.00, 0.243, -0.164, 0.0, 0.0, 0.0], [1.714, -3.33, 0.145, -0.121, 0.0, 0.0, 0.0],
    [1.818, -3.97, 0.211, -0.143, 0.0, 0.0, 0.033], [1.965, -4.81, 0.243, -0.154, 0.0, 0.0, 0.041],
    [2.333, -5.99, 0.247, -0.190, 0.0, 0.0, 0.042], [1.726, -6.54, 0.189, -0.173, 0.348, 0.0, 0.048],
    [0.913, -4.68, 0.0, -0.104, 0.482, 0.0, 0.052], [0.457, -2.88, 0.0, -0.068, 0.346, 0.0, 0.043],
    [0.341, -0.91, 0.0, -0.031, 0.0, 0.0, 0.032], [0.355, 0.0, 0.0, 0.0, -0.247, 0.0, 0.018],
    [0.601, 0.0, 0.0, 0.0, -0.372, 0.0, -0.020], [0.651, 1.29, 0.0, 0.0, -0.582, 0.0, -0.031],
    [0.564, 2.54, 0.0, 0.0, -0.748, 0.0, -0.024], [-0.142, 3.58, 0.0, 0.047, -0.700, 0.0, -0.028],
    [-0.677, 3.64, 0.0, 0.069, -0.529, 0.0, -0.032], [-0.723, 3.14, 0.0, 0.064, -0.475, 0.0, -0.032],
    [-2.148, 2.56, 0.0, 0.081, 0.0, 1.27, -0.027], [-2.707, 3.97, -0.175, 0.126, 0.0, 1.81, 0.0],
    [-2.529, 3.76, -0.174, 0.128, 0.0, 1.55, 0.0],
];
#[rustfmt::skip]
const ISH_B: [[f64; 7]; 19] = [
    [0.0; 7], [0.096, 0.22, 0.0, 0.0, 0.0, 0.0, 0.0], [0.176, 0.71, 0.0, 0.0, 0.0, 0.0, 0.0],
    [0.225, 1.38, 0.0, 0.023, 0.0, -0.29, 0.0], [0.329, 1.82, 0.0, 0.043, 0.0, -0.59, 0.0],
    [1.164, 1.26, 0.121, 0.0, -0.242, -0.95, 0.0], [1.163, 0.96, 0.101, 0.0, -0.177, -0.88, 0.0],
    [0.916, 0.53, 0.069, 0.0, 0.0, -0.65, 0.0], [0.844, 0.55, 0.082, 0.0, 0.0, -0.54, 0.0],
    [0.889, 0.0, 0.138, 0.0, 0.0, -0.66, 0.0], [0.799, 0.0, 0.155, 0.0, 0.0, -0.55, 0.0],
    [0.797, 0.0, 0.151, 0.0, 0.0, -0.55, 0.0], [0.996, 0.0, 0.184, 0.0, -0.212, -0.66, 0.34],
    [1.014, 0.0, 0.191, 0.0, -0.280, -0.69, 0.44], [0.784, 0.0, 0.166, 0.0, -0.209, -0.53, 0.38],
    [0.536, 0.0, 0.176, -0.029, -0.163, 0.0, 0.27], [0.251, 0.0, 0.106, -0.022, 0.0, 0.0, 0.0],
    [0.125, 0.0, 0.046, -0.012, 0.0, 0.0, 0.0], [0.0; 7],
];
#[rustfmt::skip]
const ISH_C: [[f64; 6]; 19] = [
    [0.0; 6], [0.0596, 0.061, 0.0, 0.0, 0.0, -0.074], [0.1106, 0.204, 0.0, 0.0, 0.0, -0.170],
    [0.2258, 0.245, 0.0, 0.0, 0.0, -0.380], [0.2017, 0.457, 0.0, 0.0067, 0.0, -0.472],
    [0.1759, 0.573, 0.0, 0.0118, 0.0, -0.523], [0.1925, 0.480, 0.0, 0.0115, 0.0, -0.546],
    [0.2133, 0.315, 0.0, 0.0081, 0.0, -0.526], [0.1827, 0.254, 0.0, 0.0053, 0.0, -0.443],
    [0.2627, 0.0, 0.0, 0.0, 0.0, -0.508], [0.2102, 0.0, -0.0195, 0.0, 0.0335, -0.492],
    [0.1567, 0.0, -0.0258, 0.0, 0.0497, -0.457], [0.0801, 0.0, -0.0311, 0.0, 0.0740, -0.396],
    [-0.0189, 0.0, -0.0488, 0.0101, 0.1128, -0.420], [0.0256, 0.0, -0.0422, 0.0100, 0.0889, -0.463],
    [0.0552, 0.0, -0.0381, 0.0109, 0.0689, -0.476], [0.0881, 0.0, -0.0306, 0.0091, 0.0366, -0.415],
    [0.0851, 0.0, -0.0122, 0.0025, 0.0, -0.220], [0.0; 6],
];

fn interp_row<const N: usize>(table: &[[f64; N]; 19], deg: f64) -> [f64; N] {
    // deg ≥ 0 (or NaN, giving row 0): truncation is the floor
    let k = ((deg / 10.0) as usize).min(17);
    let t = (deg - ISH_DEG[k]) / 10.0;
    let mut out = [0.0; N];
    for i in 0..N {
        out[i] = table[k][i] + t * (table[k + 1][i] - table[k][i]);
    }
    out
}

/// Ship data for Isherwood's regression (§6.6).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct IsherwoodShip {
    /// Length overall L (m).
    pub loa: f64,
    /// Beam B (m).
    pub beam: f64,
    /// Lateral projected area A_L (m²).
    pub a_lateral: f64,
    /// Transverse projected area A_T (m²).
    pub a_transverse: f64,
    /// Lateral projected area of the superstructure A_SS (m²).
    pub a_superstructure: f64,
    /// Perimeter of the lateral projection S (m).
    pub perimeter: f64,
    /// Distance of the lateral centroid from the bow C (m).
    pub centroid: f64,
    /// Number of mast groups M.
    pub masts: f64,
}

/// Isherwood's coefficients of one ship tabulated at the regression's 10° nodes: the
/// regression is linear in the table rows, so interpolating (C_X, |C_Y|, |C_N|) between nodes
/// equals [`isherwood`] (to round-off) at a fraction of its cost.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct IsherwoodTable {
    ship: IsherwoodShip,
    nodes: [[f64; 3]; 19],
}

impl IsherwoodTable {
    /// The table of `ship`.
    pub fn new(ship: &IsherwoodShip) -> Self {
        let mut nodes = [[0.0; 3]; 19];
        for (k, n) in nodes.iter_mut().enumerate() {
            let (cx, cy, cn) = isherwood(ship, ISH_DEG[k].to_radians());
            *n = [cx, cy, cn];
        }
        IsherwoodTable { ship: *ship, nodes }
    }

    /// (C_X, C_Y, C_N) at γ_rw (rad), as [`isherwood`].
    #[inline]
    pub fn coefficients(&self, gamma_rw: f64) -> (f64, f64, f64) {
        let g = wrap(gamma_rw);
        let sign = if g >= 0.0 { 1.0 } else { -1.0 };
        let deg = g.abs().to_degrees().min(180.0);
        let [cx, cy, cn] = interp_row(&self.nodes, deg);
        (cx, sign * cy, sign * cn)
    }
}

/// Isherwood's (C_X, C_Y, C_N) at relative wind angle γ_rw (rad): interpolated table rows, sign
/// from wrap(γ_rw), C_X forward-positive (§6.6).
pub fn isherwood(ship: &IsherwoodShip, gamma_rw: f64) -> (f64, f64, f64) {
    let g = wrap(gamma_rw);
    let sign = if g >= 0.0 { 1.0 } else { -1.0 };
    let deg = g.abs().to_degrees().min(180.0);
    let (a, b, c) = (interp_row(&ISH_A, deg), interp_row(&ISH_B, deg), interp_row(&ISH_C, deg));
    let IsherwoodShip {
        loa: l,
        beam,
        a_lateral: al,
        a_transverse: at,
        a_superstructure: ass,
        perimeter: s,
        centroid: cc,
        masts: m,
    } = *ship;
    let r = [1.0, 2.0 * al / (l * l), 2.0 * at / (beam * beam), l / beam, s / l, cc / l];
    let cx = -(a[0] + a[1] * r[1] + a[2] * r[2] + a[3] * r[3] + a[4] * r[4] + a[5] * r[5] + a[6] * m);
    let cy = sign * (b[0] + b[1] * r[1] + b[2] * r[2] + b[3] * r[3] + b[4] * r[4] + b[5] * r[5] + b[6] * ass / al);
    let cn = sign * (c[0] + c[1] * r[1] + c[2] * r[2] + c[3] * r[3] + c[4] * r[4] + c[5] * r[5]);
    (cx, cy, cn)
}

/// Blendermann (1994) coefficients per ship type: (CD_t, CD_lAF(0), CD_lAF(π), δ, κ) (§6.7).
pub const BLENDERMANN_TYPES: [(&str, [f64; 5]); 17] = [
    ("car_carrier", [0.95, 0.55, 0.60, 0.80, 1.2]),
    ("cargo_loaded", [0.85, 0.65, 0.55, 0.40, 1.7]),
    ("cargo_container_on_deck", [0.85, 0.55, 0.50, 0.40, 1.4]),
    ("container_loaded", [0.90, 0.55, 0.55, 0.40, 1.4]),
    ("destroyer", [0.85, 0.60, 0.65, 0.65, 1.1]),
    ("diving_support", [0.90, 0.60, 0.80, 0.55, 1.7]),
    ("drilling", [1.00, 0.85, 0.925, 0.10, 1.7]),
    ("ferry", [0.90, 0.45, 0.50, 0.80, 1.1]),
    ("fishing", [0.95, 0.70, 0.70, 0.40, 1.1]),
    ("lng_tanker", [0.70, 0.60, 0.65, 0.50, 1.1]),
    ("offshore_supply", [0.90, 0.55, 0.80, 0.55, 1.2]),
    ("passenger_liner", [0.90, 0.40, 0.40, 0.80, 1.2]),
    ("research", [0.85, 0.55, 0.65, 0.60, 1.4]),
    ("speed_boat", [0.90, 0.55, 0.60, 0.60, 1.1]),
    ("tanker_loaded", [0.70, 0.90, 0.55, 0.40, 3.1]),
    ("tanker_ballast", [0.70, 0.75, 0.55, 0.40, 2.2]),
    ("tender", [0.85, 0.55, 0.55, 0.65, 1.1]),
];

/// Ship data for Blendermann's coefficients.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BlendermannShip {
    /// Ship type row of [`BLENDERMANN_TYPES`] (0-based).
    pub ship_type: usize,
    /// Frontal projected area A_FW (m²).
    pub a_frontal: f64,
    /// Lateral projected area A_LW (m²).
    pub a_lateral: f64,
    /// Length overall (m).
    pub loa: f64,
    /// Centroid of A_LW from midships, positive forward s_L (m).
    pub s_l: f64,
    /// Centroid height above the waterline s_H (m).
    pub s_h: f64,
}

/// Blendermann's (C_X, C_Y, C_K, C_N) at γ_rw (rad), odd in γ for C_Y, C_K, C_N (§6.7).
pub fn blendermann(ship: &BlendermannShip, gamma_rw: f64) -> (f64, f64, f64, f64) {
    let [cdt, cd0, cdpi, delta, kappa] = BLENDERMANN_TYPES[ship.ship_type].1;
    let g = wrap(gamma_rw);
    let half_pi = std::f64::consts::FRAC_PI_2;
    let cd_laf = if g.abs() <= half_pi { cd0 } else { cdpi };
    let cd_l = cd_laf * ship.a_frontal / ship.a_lateral;
    let d = 1.0 - (delta / 2.0) * (1.0 - cd_l / cdt) * (2.0 * g).sin().powi(2);
    let cx = -cd_laf * g.cos() / d;
    let cy = cdt * g.sin() / d;
    let hm = ship.a_lateral / ship.loa;
    let ck = kappa * (ship.s_h / hm) * cy;
    let cn = (ship.s_l / ship.loa - 0.18 * (g.abs() - half_pi)) * cy;
    (cx, cy, ck, cn)
}

/// Which wind-load coefficients a [`Wind`] disturbance uses.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum WindCoefficients {
    /// Isherwood (1972), merchant ships (C_N about midships, taken at the body origin).
    Isherwood(IsherwoodShip),
    /// Blendermann (1994) by ship type.
    Blendermann(BlendermannShip),
}

/// Which gust spectrum a gusting wind uses (§6.3).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum GustSpectrum {
    /// Harris, κ = 0.0026.
    Harris,
    /// Davenport, κ = 0.0026.
    Davenport,
    /// NORSOK at 10 m.
    Norsok,
}

/// Longitudinal gust ũ(t) = Σ a_i cos(2π f_i t + φ_i) on geometric bins between f_lo = 1/3600 Hz
/// and f_hi = 0.5 Hz, f_i uniform within its bin, energy-exact a_i = √(2 ∫_bin S_f df) (§6.4).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Gust {
    /// (amplitude m/s, frequency Hz, phase rad) per component.
    pub components: Vec<(f64, f64, f64)>,
}

impl Gust {
    /// A realisation with `n` components for mean speed `u10` (m/s) from `rng`.
    pub fn realise(
        spectrum: GustSpectrum,
        u10: f64,
        n: usize,
        rng: &mut dyn vesselsim_core::rand_core::RngCore,
    ) -> Gust {
        let uniform = |r: &mut dyn vesselsim_core::rand_core::RngCore| {
            ((r.next_u64() >> 11) as f64) * (1.0 / (1u64 << 53) as f64)
        };
        let s = |f: f64| match spectrum {
            GustSpectrum::Harris => harris(f, u10, 0.0026),
            GustSpectrum::Davenport => davenport(f, u10, 0.0026),
            GustSpectrum::Norsok => norsok(f, u10, 10.0),
        };
        let (lo, hi): (f64, f64) = (1.0 / 3600.0, 0.5);
        let edge = |i: usize| lo * (hi / lo).powf(i as f64 / n as f64);
        let components = (0..n)
            .map(|i| {
                let (a, b) = (edge(i), edge(i + 1));
                let e = crate::quadrature::integrate(&s, a, b, 1e-12 * s(a).max(1e-30) * (b - a));
                let f = a + uniform(rng) * (b - a);
                ((2.0 * e).sqrt(), f, 2.0 * std::f64::consts::PI * uniform(rng))
            })
            .collect();
        Gust { components }
    }

    /// ũ(t) (m/s).
    pub fn value(&self, t: f64) -> f64 {
        self.components.iter().map(|(a, f, p)| a * (2.0 * std::f64::consts::PI * f * t + p).cos()).sum()
    }

    /// Σ a²/2: the realisation's variance ((m/s)²).
    pub fn variance(&self) -> f64 {
        self.components.iter().map(|(a, _, _)| a * a / 2.0).sum()
    }
}

/// Mean wind of speed V_w (m/s, at the reference height) towards β_w (rad), loading the vessel with
/// τ = q [C_X A_FW, C_Y A_LW, 0, C_K A_LW H_m, 0, C_N A_LW L_oa], q = ½ρ_a V_rw² (§6.5), from the
/// relative wind at each integrator stage.
/// With `gust`, V_w(t) = V̄_w + ũ(t) along β_w (longitudinal gust only), the gust realised per
/// vessel from its RNG stream on the first step.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct Wind {
    /// Mean speed (m/s).
    pub speed: f64,
    /// Direction the air moves towards (rad).
    pub direction: f64,
    /// Coefficients and ship data.
    pub coefficients: WindCoefficients,
    /// Gust spectrum and number of components, if gusting.
    pub gust: Option<(GustSpectrum, usize)>,
    realisation: Option<Arc<(Gust, CosineSum)>>,
    /// The gust's phasors, this vessel's own (followed from step to step).
    gust_phasors: CosineSumTracker,
    isherwood: Option<IsherwoodTable>,
    current_speed: f64,
}

impl Wind {
    /// A mean wind (no gust).
    pub fn new(speed: f64, direction: f64, coefficients: WindCoefficients) -> Self {
        let isherwood = match &coefficients {
            WindCoefficients::Isherwood(s) => Some(IsherwoodTable::new(s)),
            WindCoefficients::Blendermann(_) => None,
        };
        Wind {
            speed,
            direction,
            coefficients,
            gust: None,
            realisation: None,
            gust_phasors: CosineSumTracker::default(),
            isherwood,
            current_speed: speed,
        }
    }

    /// A gusting wind.
    pub fn gusting(
        speed: f64,
        direction: f64,
        coefficients: WindCoefficients,
        spectrum: GustSpectrum,
        components: usize,
    ) -> Self {
        Wind { gust: Some((spectrum, components)), ..Self::new(speed, direction, coefficients) }
    }

    /// Wind speed now (m/s): mean plus gust.
    pub fn speed_now(&self) -> f64 {
        self.current_speed
    }

    /// Body loads [X Y Z K M N] for heading ψ and body velocity (u, v) at the current wind speed.
    pub fn loads(&self, psi: f64, u: f64, v: f64) -> [f64; 6] {
        if let Some(f) = self.flow_load() {
            return f.loads(psi, u, v);
        }
        let (_, _, vrw, g) = relative_wind(self.current_speed, self.direction, psi, u, v);
        let q = 0.5 * RHO_AIR * vrw * vrw;
        match self.coefficients {
            // `coefficients` (a public field) changed since the table was built
            WindCoefficients::Isherwood(s) => {
                let (cx, cy, cn) = isherwood(&s, g);
                [q * cx * s.a_transverse, q * cy * s.a_lateral, 0.0, 0.0, 0.0, q * cn * s.a_lateral * s.loa]
            }
            WindCoefficients::Blendermann(s) => {
                let (cx, cy, ck, cn) = blendermann(&s, g);
                let hm = s.a_lateral / s.loa;
                [
                    q * cx * s.a_frontal,
                    q * cy * s.a_lateral,
                    0.0,
                    q * ck * s.a_lateral * hm,
                    0.0,
                    q * cn * s.a_lateral * s.loa,
                ]
            }
        }
    }
}

impl Disturbance for Wind {
    vesselsim_core::saved_as!(Wind);

    fn name(&self) -> &'static str {
        "wind"
    }

    fn advance(&mut self, t: f64, _dt: f64, rng: &mut dyn vesselsim_core::rand_core::RngCore) {
        if let Some((spectrum, n)) = self.gust {
            if self.realisation.is_none() {
                let gust = Gust::realise(spectrum, self.speed, n, rng);
                let two_pi = 2.0 * std::f64::consts::PI;
                let sum = CosineSum::new(gust.components.iter().map(|&(a, f, p)| (a, two_pi * f, p)));
                self.realisation = Some(Arc::new((gust, sum)));
            }
            let g = match &self.realisation {
                Some(r) => self.gust_phasors.value(&r.1, t),
                None => 0.0,
            };
            self.current_speed = (self.speed + g).max(0.0);
        }
    }

    /// Isherwood's coefficients on the table of the ship the wind was built for: a flow load
    /// of the speed now (mean plus gust) along β_w, A = [A_T, A_L, A_L L_oa].
    fn flow_load(&self) -> Option<FlowLoad<'_>> {
        match (&self.coefficients, &self.isherwood) {
            (WindCoefficients::Isherwood(s), Some(table)) if table.ship == *s => Some(FlowLoad {
                speed: self.current_speed,
                direction: self.direction,
                rho: RHO_AIR,
                areas: [s.a_transverse, s.a_lateral, s.a_lateral * s.loa],
                nodes: &table.nodes,
            }),
            _ => None,
        }
    }

    #[inline]
    fn add_loads(&self, _t: f64, eta: &[f64; 6], nu: &[f64; 6], loads: &mut Loads) {
        let l = self.loads(eta[5], nu[0], nu[1]);
        for (t, v) in loads.tau.iter_mut().zip(l) {
            *t += v;
        }
    }

    fn wind_loads(&self, _t: f64, eta: &[f64; 6], nu: &[f64; 6]) -> Option<[f64; 6]> {
        Some(self.loads(eta[5], nu[0], nu[1]))
    }

    fn recorded(&self, _t: f64, _eta: &[f64; 6], out: &mut Vec<(String, f64)>) {
        out.push(("wind.speed".into(), self.current_speed));
        out.push(("wind.direction".into(), self.direction));
    }

    fn boxed_clone(&self) -> Box<dyn Disturbance> {
        Box::new(self.clone())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const D: f64 = std::f64::consts::PI / 180.0;

    fn close(a: f64, b: f64, tol: f64) -> bool {
        vesselsim_core::test_support::close_rel(a, b, tol, 1e-14)
    }

    fn ship() -> IsherwoodShip {
        IsherwoodShip {
            loa: 100.0,
            beam: 30.0,
            a_lateral: 900.0,
            a_transverse: 300.0,
            a_superstructure: 100.0,
            perimeter: 100.0,
            centroid: 50.0,
            masts: 2.0,
        }
    }

    #[test]
    fn relative_wind_spot_values() {
        let (urw, vrw, v, g) = relative_wind(15.0, 210.0 * D, 0.0, 5.0, 0.0);
        assert!(close(urw, 17.9903810567666, 1e-12) && close(vrw, 7.5, 1e-12) && close(v, 19.4911213265852, 1e-12));
        assert!(close(g / D, -22.63074021243, 1e-11));
        let (_, _, _, g) = relative_wind(15.0, 210.0 * D, 90.0 * D, 0.0, 0.0);
        assert!(close(g / D, 60.0, 1e-12));
    }

    #[test]
    fn isherwood_spot_values_and_symmetry() {
        let rows = [
            (0.0, -0.867333333333333, 0.0, 0.0),
            (30.0, -0.829866666666667, 0.405066666666667, 0.0799),
            (45.0, -0.706133333333333, 0.6297, 0.0635833333333333),
            (90.0, -0.144, 0.651, 0.0087),
            (135.0, 0.240866666666667, 0.514055555555556, -0.113383333333333),
            (180.0, 0.766533333333333, 0.0, 0.0),
            (-60.0, -0.309933333333334, -0.786133333333333, -0.0442333333333333),
            (250.0, -0.2392, -0.622666666666667, 0.0393),
        ];
        for (g, cx, cy, cn) in rows {
            let (x, y, n) = isherwood(&ship(), g * D);
            assert!(close(x, cx, 1e-12) && close(y, cy, 1e-12) && close(n, cn, 1e-11), "{g}: {x} {y} {n}");
        }
        for g in [5.0, 33.0, 100.0, 170.0] {
            let (a, b) = (isherwood(&ship(), g * D), isherwood(&ship(), -g * D));
            assert!(a.0 == b.0 && a.1 == -b.1 && a.2 == -b.2);
            let c = isherwood(&ship(), g * D + 2.0 * std::f64::consts::PI);
            assert!(close(c.0, a.0, 1e-12) && close(c.1, a.1, 1e-12));
        }
        // loads at V_rw = 20 m/s (q = 244.8 Pa), gamma = 30 deg
        let w = Wind::new(20.0, 180.0 * D - 30.0 * D, WindCoefficients::Isherwood(ship()));
        // a craft at rest heading north; wind towards 150 deg comes from 330 deg: 30 deg on the port bow
        let l = w.loads(0.0, 0.0, 0.0);
        assert!(
            close(l[0], -60945.408, 1e-11) && close(l[1], 89244.288, 1e-11) && close(l[5], 1760356.8, 1e-11),
            "{l:?}"
        );
        // zero relative wind gives zero load; a port wind pushes to starboard
        let calm = Wind::new(5.0, 0.0, WindCoefficients::Isherwood(ship()));
        assert!(calm.loads(0.0, 5.0, 0.0).iter().all(|v| v.abs() < 1e-9));
        let from_port = Wind::new(10.0, 90.0 * D, WindCoefficients::Isherwood(ship()));
        assert!(from_port.loads(0.0, 0.0, 0.0)[1] > 0.0);
    }

    #[test]
    fn the_isherwood_table_equals_the_regression() {
        // a wind whose public ship data changed after construction loads by the new ship
        let other = IsherwoodShip { loa: 150.0, ..ship() };
        let mut w = Wind::new(15.0, 1.0, WindCoefficients::Isherwood(ship()));
        w.coefficients = WindCoefficients::Isherwood(other);
        let got = w.loads(0.3, 7.0, 0.2);
        let want = Wind::new(15.0, 1.0, WindCoefficients::Isherwood(other)).loads(0.3, 7.0, 0.2);
        let stale = Wind::new(15.0, 1.0, WindCoefficients::Isherwood(ship())).loads(0.3, 7.0, 0.2);
        for i in [0, 1, 5] {
            assert!((got[i] - want[i]).abs() <= 1e-13 * want[i].abs(), "[{i}] {} vs {}", got[i], want[i]);
            assert!((got[i] - stale[i]).abs() > 1e-6 * stale[i].abs(), "[{i}] not the old ship's table");
        }
        let table = IsherwoodTable::new(&ship());
        for i in -3600..=3600 {
            let g = (i as f64 * 0.1 + 0.037).to_radians();
            let (a, b) = (isherwood(&ship(), g), table.coefficients(g));
            for (x, y) in [(a.0, b.0), (a.1, b.1), (a.2, b.2)] {
                assert!((x - y).abs() <= 1e-14 * (1.0 + x.abs()), "gamma {g}: {x} vs {y}");
            }
        }
    }

    #[test]
    fn blendermann_spot_values() {
        let s = BlendermannShip { ship_type: 12, a_frontal: 160.7, a_lateral: 434.8, loa: 55.0, s_l: 1.48, s_h: 5.1 };
        let rows = [
            (0.0, -0.55, 0.0, 0.0, 0.0),
            (30.0, -0.574697108379133, 0.512784183075296, 0.463133276664372, 0.110456097544701),
            (90.0, 0.0, 0.85, 0.767697792088316, 0.0228727272727273),
            (150.0, 0.671263776898742, 0.50680180607119, 0.457730150055557, -0.0818923139742962),
            (180.0, 0.65, 0.0, 0.0, 0.0),
            (-30.0, -0.574697108379133, -0.512784183075296, -0.463133276664372, -0.110456097544701),
        ];
        for (g, cx, cy, ck, cn) in rows {
            let (x, y, k, n) = blendermann(&s, g * D);
            let ok = |a: f64, b: f64| if b == 0.0 { a.abs() < 1e-12 } else { close(a, b, 1e-12) };
            assert!(ok(x, cx) && ok(y, cy) && ok(k, ck) && ok(n, cn), "{g}: {x} {y} {k} {n}");
        }
    }

    #[test]
    fn gust_realisation_carries_the_band_energy() {
        let mut rng = vesselsim_core::rng::vessel_rng(3, 0, 0);
        let g = Gust::realise(GustSpectrum::Harris, 10.0, 200, &mut rng);
        let band = crate::quadrature::integrate(&|f| harris(f, 10.0, 0.0026), 1.0 / 3600.0, 0.5, 1e-12);
        assert!(((g.variance() - band) / band).abs() < 1e-6, "{} vs {band}", g.variance());
        // the band holds most of Harris's total variance 6.67747604713383 κ U10²
        assert!(band / (6.67747604713383 * 0.0026 * 100.0) > 0.9);
    }

    #[test]
    fn gust_spectra_and_profile_spot_values() {
        for (f, h, d, n) in [
            (0.001, 103.66484974296, 14.6932153555127, 87.6018092721696),
            (0.01, 47.0828892175354, 45.5906792700946, 16.7653052613337),
            (0.1, 1.50646083148361, 1.96594710372058, 1.21189006927551),
        ] {
            assert!(close(harris(f, 10.0, 0.0026), h, 1e-12) && close(davenport(f, 10.0, 0.0026), d, 1e-12), "{f}");
            assert!(close(norsok(f, 10.0, 10.0), n, 1e-12), "{f}");
        }
        assert!(close(norsok(0.01, 20.0, 30.0), 89.6744482442804, 1e-12));
        assert!(close(log_profile(20.0, 0.0026), 1.08835927498667, 1e-12));
        // Davenport variance 6 κ U10², Harris 6.67747604713383 κ U10²
        let var_d = crate::quadrature::integrate(&|f| davenport(f, 10.0, 0.0026), 0.0, 50.0, 1e-12)
            + crate::quadrature::integrate(
                &|t: f64| if t <= 0.0 { 0.0 } else { davenport(1.0 / t, 10.0, 0.0026) / (t * t) },
                0.0,
                0.02,
                1e-12,
            );
        assert!(close(var_d, 6.0 * 0.0026 * 100.0, 1e-8), "{var_d}");
    }
}
