//! Loads of a flow held over a step on coefficients tabulated by the relative flow's angle — a
//! wind (environment.md §6.5) — as data a disturbance hands to the fleet, which then evaluates
//! them at every integrator stage inside its lanes instead of vessel by vessel.
//!
//! With the flow of speed V towards β, heading ψ and body velocity (u, v):
//! (u_r, v_r) = (u − V cos(β − ψ), v − V sin(β − ψ)), V_r = √(u_r² + v_r²),
//! γ = wrap(−atan2(v_r, u_r)) ∈ (−π, π] (0: from ahead, +π/2: from port), and
//! τ = q [C_X A_X, s C_Y A_Y, 0, 0, 0, s C_N A_N], q = ½ρV_r², s = sign γ (+1 at γ = 0), with
//! (C_X, C_Y, C_N) interpolated linearly in |γ| between nodes every 10° from 0° to 180°.

use crate::lanes::{Isa, Lanes, Real};
use std::f64::consts::PI;

/// Nodes of the coefficient table: |γ| = 0°, 10°, …, 180°.
pub const FLOW_NODES: usize = 19;

/// One vessel's flow load over a step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FlowLoad<'a> {
    /// Flow speed V (m/s).
    pub speed: f64,
    /// Direction the flow moves towards, β (rad, {n}).
    pub direction: f64,
    /// Density ρ (kg/m³).
    pub rho: f64,
    /// A_X, A_Y (m²) and A_N (m³): the areas (and lever) the coefficients multiply.
    pub areas: [f64; 3],
    /// (C_X, C_Y, C_N) at the nodes, C_Y and C_N for a flow from port (γ > 0).
    pub nodes: &'a [[f64; 3]; FLOW_NODES],
}

/// No load: zero density and areas (lanes of a chunk whose vessel has no flow load).
static NO_NODES: [[f64; 3]; FLOW_NODES] = [[0.0; 3]; FLOW_NODES];

impl FlowLoad<'_> {
    /// A flow that loads nothing.
    pub const NONE: FlowLoad<'static> =
        FlowLoad { speed: 0.0, direction: 0.0, rho: 0.0, areas: [0.0; 3], nodes: &NO_NODES };

    /// τ = [X Y Z K M N] (N, N·m) for heading ψ (rad) and body velocity (u, v) (m/s).
    #[inline]
    pub fn loads(&self, psi: f64, u: f64, v: f64) -> [f64; 6] {
        let [x, y, n] = FlowLanes::one(self).loads(psi, u, v);
        [x, y, 0.0, 0.0, 0.0, n]
    }
}

/// The flow loads of W vessels (one per lane; `f64`: one vessel).
#[derive(Clone, Copy, Debug)]
pub struct FlowLanes<'a, R> {
    speed: R,
    direction: R,
    rho: R,
    areas: [R; 3],
    nodes: [&'a [[f64; 3]; FLOW_NODES]; 8],
}

impl<'a> FlowLanes<'a, f64> {
    /// One vessel's.
    #[inline(always)]
    pub fn one(l: &FlowLoad<'a>) -> Self {
        FlowLanes { speed: l.speed, direction: l.direction, rho: l.rho, areas: l.areas, nodes: [l.nodes; 8] }
    }
}

impl<'a, I: Isa> FlowLanes<'a, Lanes<I>> {
    /// Lane i holds `loads[i]` (1 to W of them; the last fills the lanes beyond).
    #[inline(always)]
    pub fn gather(isa: I, loads: &[FlowLoad<'a>]) -> Self {
        let n = loads.len().min(8);
        let mut a = [[0.0; 8]; 6];
        let mut nodes = [loads[n - 1].nodes; 8];
        for (i, l) in loads.iter().take(n).enumerate() {
            let v = [l.speed, l.direction, l.rho, l.areas[0], l.areas[1], l.areas[2]];
            for j in 0..6 {
                a[j][i] = v[j];
            }
            nodes[i] = l.nodes;
        }
        FlowLanes {
            speed: Lanes::gather(isa, &a[0][..n]),
            direction: Lanes::gather(isa, &a[1][..n]),
            rho: Lanes::gather(isa, &a[2][..n]),
            areas: [Lanes::gather(isa, &a[3][..n]), Lanes::gather(isa, &a[4][..n]), Lanes::gather(isa, &a[5][..n])],
            nodes,
        }
    }
}

impl<R: Real> FlowLanes<'_, R> {
    /// [X, Y, N] of every lane (N, N·m) for heading ψ (rad) and body velocity (u, v) (m/s).
    #[inline(always)]
    pub fn loads(&self, psi: R, u: R, v: R) -> [R; 3] {
        let (s, c) = (self.direction - psi).sin_cos();
        let (urw, vrw) = (u - self.speed * c, v - self.speed * s);
        // wrap to (−π, π]: −atan2 is in [−π, π], and −π is +π (from astern)
        let g = -(vrw.atan2(urw));
        let g = R::select(g.le(g.lit(-PI)), g + 2.0 * PI, g);
        let sign = R::select(g.ge(g.lit(0.0)), g.lit(1.0), g.lit(-1.0));
        // |γ| in degrees (as f64::to_degrees), at most 180 (NaN too, as f64::min)
        let deg = g.abs() * 1f64.to_degrees();
        let deg = R::select(deg.le(deg.lit(180.0)), deg, deg.lit(180.0));
        let [cx, cy, cn] = self.coefficients(deg);
        let q = self.rho * 0.5 * (urw * urw + vrw * vrw);
        [q * cx * self.areas[0], q * (sign * cy) * self.areas[1], q * (sign * cn) * self.areas[2]]
    }

    /// (C_X, C_Y, C_N) of each lane's own table at |γ| = `deg` ∈ [0°, 180°], linear between the
    /// 10° nodes: a lookup per lane (each lane's table and node are its own).
    #[inline(always)]
    fn coefficients(&self, deg: R) -> [R; 3] {
        let d = deg.lanes();
        let mut out = [[0.0; 8]; 3];
        for i in 0..R::LANES {
            // d ≥ 0 (NaN reads node 0): truncation is the floor
            let k = ((d[i] / 10.0) as usize).min(FLOW_NODES - 2);
            let t = (d[i] - 10.0 * k as f64) / 10.0;
            let (a, b) = (self.nodes[i][k], self.nodes[i][k + 1]);
            for j in 0..3 {
                out[j][i] = a[j] + t * (b[j] - a[j]);
            }
        }
        [deg.with_lanes(&out[0]), deg.with_lanes(&out[1]), deg.with_lanes(&out[2])]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lanes::{dispatch_at, LaneKernel, SimdLevel};

    fn table(scale: f64) -> [[f64; 3]; FLOW_NODES] {
        std::array::from_fn(|k| {
            let a = (10.0 * k as f64).to_radians();
            [-scale * a.cos(), scale * 0.8 * a.sin(), scale * 0.1 * (2.0 * a).sin()]
        })
    }

    /// The load written out from the definition, in f64 with libm.
    fn direct(l: &FlowLoad, psi: f64, u: f64, v: f64) -> [f64; 3] {
        let (s, c) = (l.direction - psi).sin_cos();
        let (urw, vrw) = (u - l.speed * c, v - l.speed * s);
        let g = crate::angle::wrap(-vrw.atan2(urw));
        let deg = g.abs().to_degrees().min(180.0);
        let k = ((deg / 10.0) as usize).min(17);
        let t = (deg - 10.0 * k as f64) / 10.0;
        let co = |j: usize| l.nodes[k][j] + t * (l.nodes[k + 1][j] - l.nodes[k][j]);
        let sign = if g >= 0.0 { 1.0 } else { -1.0 };
        let q = 0.5 * l.rho * (urw * urw + vrw * vrw);
        [q * co(0) * l.areas[0], q * sign * co(1) * l.areas[1], q * sign * co(2) * l.areas[2]]
    }

    /// Lanes of different tables, flows and headings, on every instruction set: each lane
    /// equals its own vessel's load (round-off of sin/cos and atan2 only), at the nodes, between
    /// them, from ahead, from astern and from either beam.
    struct Check<'a>(&'a [FlowLoad<'a>], &'a [[f64; 3]]);
    impl LaneKernel for Check<'_> {
        type Output = ();
        #[inline(always)]
        fn run<I: Isa>(self, isa: I) {
            for (ls, ps) in self.0.chunks_exact(I::W).zip(self.1.chunks_exact(I::W)) {
                let f = FlowLanes::gather(isa, ls);
                let col = |j: usize| Lanes::from_array(isa, &std::array::from_fn(|i| ps[i.min(ps.len() - 1)][j]));
                let got = f.loads(col(0), col(1), col(2));
                for i in 0..I::W {
                    let want = direct(&ls[i], ps[i][0], ps[i][1], ps[i][2]);
                    let one = ls[i].loads(ps[i][0], ps[i][1], ps[i][2]);
                    for j in 0..3 {
                        let g = got[j].to_array()[i];
                        let scale = want.iter().fold(1.0f64, |m, w| m.max(w.abs()));
                        assert!((g - want[j]).abs() <= 1e-12 * scale, "{i} [{j}]: {g} vs {}", want[j]);
                        assert!((one[[0, 1, 5][j]] - want[j]).abs() <= 1e-12 * scale);
                    }
                }
            }
        }
    }

    #[test]
    fn every_lane_reads_its_own_table() {
        let tables = [table(1.0), table(0.7), table(1.3)];
        let mut loads = Vec::new();
        let mut poses = Vec::new();
        for k in 0..360 {
            let b = (k as f64).to_radians();
            let l = &tables[k % 3];
            loads.push(FlowLoad {
                speed: 5.0 + (k % 7) as f64,
                direction: b,
                rho: 1.224,
                areas: [300.0, 900.0, 9e4],
                nodes: l,
            });
            poses.push([0.3 * (k % 5) as f64, 2.0 + 0.01 * k as f64, 0.1 * ((k % 3) as f64 - 1.0)]);
        }
        // exactly from ahead and from astern at rest (v_r = ±0), and no flow
        loads.push(FlowLoad { speed: 10.0, direction: PI, rho: 1.2, areas: [1.0; 3], nodes: &tables[0] });
        poses.push([0.0, 0.0, 0.0]);
        loads.push(FlowLoad { speed: 10.0, direction: 0.0, rho: 1.2, areas: [1.0; 3], nodes: &tables[0] });
        poses.push([0.0, 0.0, 0.0]);
        loads.push(FlowLoad::NONE);
        poses.push([0.4, 3.0, 0.2]);
        while loads.len() % 8 != 0 {
            loads.push(FlowLoad::NONE);
            poses.push([0.0, 1.0, 0.0]);
        }
        for level in [SimdLevel::Baseline, SimdLevel::Avx2Fma, SimdLevel::Avx512] {
            dispatch_at(level, Check(&loads, &poses));
        }
        assert_eq!(FlowLoad::NONE.loads(0.3, 2.0, 1.0), [0.0; 6]);
    }
}
