//! Generic comparison of a registry model against an MSS reference CSV run with constant inputs.

use vesselsim::core::fleet::{AnyFleet, StepConfig};
use vesselsim::core::integrator::Method;
use vesselsim::params::ParamMap;
use vesselsim::registry;

/// A reference run: model, conversion from the file's native columns to public state and inputs.
pub struct RefRun<'a> {
    /// Registry name.
    pub vessel: &'a str,
    /// Model parameters.
    pub params: ParamMap,
    /// Integrator and step.
    pub method: Method,
    /// Step (s).
    pub dt: f64,
    /// Number of native state columns after `t`.
    pub n_states: usize,
    /// Native state row → public state.
    pub to_public: fn(&[f64]) -> Vec<f64>,
    /// Native input columns → public inputs (constant over the run).
    pub inputs: fn(&[f64]) -> Vec<f64>,
    /// Relative tolerance (absolute near zero).
    pub tol: f64,
    /// A constant current [speed m/s, direction deg (towards)], if the run has one.
    pub current: Option<[f64; 2]>,
}

impl RefRun<'_> {
    fn fleet(&self) -> Box<dyn AnyFleet> {
        let f = registry::model(self.vessel, &self.params).expect("model");
        let mut fleet = f.fleet(1, StepConfig { dt: self.dt, method: self.method }, 0).expect("fleet");
        if let Some([speed, dir]) = self.current {
            let mut p = ParamMap::new();
            p.insert("speed".into(), vesselsim::params::ParamValue::Number(speed));
            p.insert("direction_deg".into(), vesselsim::params::ParamValue::Number(dir));
            fleet.add_disturbance(0, registry::disturbance("current", &p).expect("current")).unwrap();
        }
        fleet
    }

    /// Compare at rows [t, native states..., native inputs...]; returns the worst relative error.
    pub fn compare_rows(&self, rows: &[Vec<f64>], label: &str) -> f64 {
        let mut fleet = self.fleet();
        let first = &rows[0];
        fleet.set_states(&(self.to_public)(&first[1..1 + self.n_states])).expect("initial state");
        fleet.set_inputs(&(self.inputs)(&first[1 + self.n_states..])).expect("inputs");
        let nx = fleet.nx();
        let mut x = vec![0.0; nx];
        let mut steps_done = 0u64;
        let mut worst = 0.0f64;
        for row in rows {
            let k = (row[0] / self.dt).round() as u64;
            fleet.step(k - steps_done);
            steps_done = k;
            fleet.states_into(&mut x).unwrap();
            let expect = (self.to_public)(&row[1..1 + self.n_states]);
            for i in 0..nx {
                let err = (x[i] - expect[i]).abs() / expect[i].abs().max(1.0);
                worst = worst.max(err);
                assert!(
                    err <= self.tol,
                    "{label} t = {}: state {i} = {:.15e}, reference {:.15e}",
                    row[0],
                    x[i],
                    expect[i]
                );
            }
        }
        worst
    }

    /// Compare every row of `file` in the reference directory (None if the directory is absent).
    pub fn compare_file(&self, file: &str) -> Option<f64> {
        let dir = super::reference_dir()?;
        let text = std::fs::read_to_string(dir.join("mss").join(file)).unwrap_or_else(|e| panic!("{file}: {e}"));
        let rows: Vec<Vec<f64>> =
            text.lines().skip(1).map(|l| l.split(',').map(|v| v.parse().unwrap()).collect()).collect();
        Some(self.compare_rows(&rows, file))
    }
}
