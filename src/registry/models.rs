//! The model library by name. Each entry is generated from its model's parameter table
//! ([`vesselsim_core::params::ParamSet`]): the names, units, ranges and defaults that scenario
//! files, Python and `vesselsim list` see are the model's own declarations, read by name.

use crate::params::{ParamError, ParamMap, ParamValue, DEG};
use vesselsim_core::error::{CoreError, CoreResult};
use vesselsim_core::fleet::{AnyFleet, Fleet, StepConfig};
use vesselsim_core::params::{param_table, ParamDecl, ParamEntry, ParamSet, ParamShape};
use vesselsim_core::vessel::{Vessel, VesselInfo};
use vesselsim_core::vessels::{
    Abkowitz, ActuatedRigidBody, Bech, Clarke83, Container, Dsrv, EssoOsaka, FoilCraft, Frigate, Lcontainer,
    LinearNomoto1, LinearNomoto2, Mariner, NavalVessel, NavalVesselRudder, Norrbin, NpsAuv, Osv, Otter, Remus100,
    Remus100Quat, RigidBodyCraft, Semisub, Ses, Supply, Tanker, Zeefakkel,
};

/// One parameter given per vessel: a parameter or element name (`Nr`, `M_A[1,1]`) and its
/// values, `width` numbers per vessel (vessel-major).
#[derive(Clone, Debug, PartialEq)]
pub struct PerVessel {
    /// Parameter (or element) name, in SI (a `_deg` key is converted on the way in).
    pub key: String,
    /// Numbers per vessel (1 for a scalar or an element).
    pub width: usize,
    /// n × width values.
    pub values: Vec<f64>,
}

/// A configured model that can make fleets and describe itself.
pub trait ModelFactory: Send + Sync {
    /// The model's self-description (with the configured parameter values).
    fn info(&self) -> VesselInfo;
    /// The model's parameter declarations.
    fn decls(&self) -> &'static [ParamDecl];
    /// A fleet of `n` vessels at the nominal state sharing the configured model.
    fn fleet(&self, n: usize, config: StepConfig, seed: u64) -> CoreResult<Box<dyn AnyFleet>> {
        self.fleet_with(n, config, seed, &[])
    }
    /// A fleet of `n` vessels whose parameters in `per_vessel` differ (vessel i gets row i);
    /// each vessel starts at its own model's nominal state with its nominal commands.
    fn fleet_with(
        &self,
        n: usize,
        config: StepConfig,
        seed: u64,
        per_vessel: &[PerVessel],
    ) -> CoreResult<Box<dyn AnyFleet>>;
}

struct Factory<V: Vessel> {
    model: V,
}

fn to_param_error(e: CoreError) -> ParamError {
    match e {
        CoreError::Parameter { key, message } => ParamError::new(key, message),
        other => ParamError::new("vessel", other.to_string()),
    }
}

impl<V: Vessel> ModelFactory for Factory<V> {
    fn info(&self) -> VesselInfo {
        self.model.info()
    }
    fn decls(&self) -> &'static [ParamDecl] {
        V::Params::decls()
    }
    fn fleet_with(
        &self,
        n: usize,
        config: StepConfig,
        seed: u64,
        per_vessel: &[PerVessel],
    ) -> CoreResult<Box<dyn AnyFleet>> {
        if per_vessel.is_empty() {
            return Ok(Box::new(Fleet::new(self.model.clone(), n, config, seed)?));
        }
        for pv in per_vessel {
            if pv.values.len() != n * pv.width {
                return Err(CoreError::ShapeMismatch {
                    what: format!("per-vessel values of {} ({} per vessel)", pv.key, pv.width),
                    expected: n * pv.width,
                    found: pv.values.len(),
                });
            }
        }
        let mut models = Vec::new();
        models.try_reserve_exact(n).map_err(|_| CoreError::OutOfMemory { what: format!("{n} per-vessel models") })?;
        for i in 0..n {
            let mut p = self.model.params().clone();
            for pv in per_vessel {
                let row = &pv.values[i * pv.width..(i + 1) * pv.width];
                let r = if pv.key.contains('[') { p.set_element(&pv.key, row[0]) } else { p.set(&pv.key, row) };
                r.map_err(|e| CoreError::Parameter { key: format!("{}[vessel {i}]", e.key), message: e.message })?;
            }
            models.push(V::from_params(&p).map_err(|e| match e {
                CoreError::Parameter { key, message } => {
                    CoreError::Parameter { key: format!("{key}[vessel {i}]"), message }
                }
                other => other,
            })?);
        }
        Ok(Box::new(Fleet::from_models(models, config, seed)?))
    }
}

/// A model of the library.
pub struct ModelEntry {
    /// Registry name.
    pub name: &'static str,
    /// The model's parameter declarations.
    pub decls: fn() -> &'static [ParamDecl],
    /// The default parameter table (declarations with the source values).
    pub defaults: fn() -> Vec<ParamEntry>,
    configure: fn(&ParamMap) -> Result<Box<dyn ModelFactory>, ParamError>,
}

const fn entry<V: Vessel>(name: &'static str) -> ModelEntry {
    ModelEntry { name, decls: V::Params::decls, defaults: defaults::<V>, configure: configure::<V> }
}

fn defaults<V: Vessel>() -> Vec<ParamEntry> {
    param_table(&V::Params::default())
}

/// A key of a parameter map as (SI key, scale): `name_deg` for a parameter in rad or rad/s is
/// given in degrees; any other key is a parameter or element name (checked when it is set).
fn resolve<P: ParamSet>(key: &str) -> (String, f64) {
    if let Some(base) = key.strip_suffix("_deg") {
        if let Some(k) = P::index_of(base) {
            if matches!(P::decls()[k].unit, "rad" | "rad/s") {
                return (base.to_string(), DEG);
            }
        }
    }
    (key.to_string(), 1.0)
}

/// The numbers of a parameter value (a flag may be a boolean).
fn numbers(key: &str, v: &ParamValue) -> Result<Vec<f64>, ParamError> {
    match v {
        ParamValue::Number(x) => Ok(vec![*x]),
        ParamValue::Bool(b) => Ok(vec![if *b { 1.0 } else { 0.0 }]),
        ParamValue::List(l) => Ok(l.clone()),
        ParamValue::Text(_) => Err(ParamError::new(key, "expected a number or a list of numbers, found a string")),
    }
}

/// The default parameters of `V` with `params` applied, checked.
fn params_of<V: Vessel>(params: &ParamMap) -> Result<V::Params, ParamError> {
    let mut p = V::Params::default();
    for (key, value) in params {
        let (name, scale) = resolve::<V::Params>(key);
        let v: Vec<f64> = numbers(key, value)?.into_iter().map(|x| x * scale).collect();
        let r = if name.contains('[') {
            match v.as_slice() {
                [x] => p.set_element(&name, *x),
                _ => Err(ParamError::new(key, format!("expected one number, found {}", v.len()))),
            }
        } else {
            p.set(&name, &v)
        };
        r.map_err(|e| ParamError::new(if scale != 1.0 { key.clone() } else { e.key }, e.message))?;
    }
    Ok(p)
}

fn configure<V: Vessel>(params: &ParamMap) -> Result<Box<dyn ModelFactory>, ParamError> {
    let p = params_of::<V>(params)?;
    let model = V::from_params(&p).map_err(to_param_error)?;
    Ok(Box::new(Factory { model }))
}

/// Every model, by name.
pub static MODELS: &[ModelEntry] = &[
    entry::<Mariner>("mariner"),
    entry::<Abkowitz>("abkowitz"),
    entry::<Clarke83>("clarke83"),
    entry::<Container>("container"),
    entry::<Lcontainer>("container_linear"),
    entry::<Dsrv>("dsrv"),
    entry::<EssoOsaka>("esso_osaka"),
    entry::<FoilCraft>("foil_craft"),
    entry::<Frigate>("frigate"),
    entry::<Bech>("bech"),
    entry::<LinearNomoto1>("nomoto1"),
    entry::<LinearNomoto2>("nomoto2"),
    entry::<Norrbin>("norrbin"),
    entry::<NavalVessel>("naval_vessel"),
    entry::<NavalVesselRudder>("naval_vessel_rudder"),
    entry::<NpsAuv>("nps_auv"),
    entry::<Osv>("osv"),
    entry::<Otter>("otter"),
    entry::<Remus100>("remus100"),
    entry::<Remus100Quat>("remus100_quat"),
    entry::<RigidBodyCraft>("rigid_body"),
    entry::<ActuatedRigidBody>("rigid_body_actuated"),
    entry::<Semisub>("semisub"),
    entry::<Ses>("ses"),
    entry::<Supply>("supply"),
    entry::<Tanker>("tanker"),
    entry::<Zeefakkel>("zeefakkel"),
];

/// Names of the models.
pub fn model_names() -> Vec<&'static str> {
    MODELS.iter().map(|m| m.name).collect()
}

/// The entry called `name`.
pub fn model_entry(name: &str) -> Result<&'static ModelEntry, ParamError> {
    MODELS.iter().find(|m| m.name == name).ok_or_else(|| {
        ParamError::new("vessel", format!("unknown vessel '{name}'; allowed: {}", model_names().join(", ")))
    })
}

/// The configured model `name` with parameters `params` (keys: parameter names, elements
/// `name[i,j]`, or `name_deg` for angles).
pub fn model(name: &str, params: &ParamMap) -> Result<Box<dyn ModelFactory>, ParamError> {
    (model_entry(name)?.configure)(params)
}

/// Split `params` for a fleet of `n` vessels into the values all vessels share and those given
/// per vessel: a list of n numbers for a scalar parameter (or an element), or n × len numbers
/// for a vector or matrix parameter, is per vessel (with n = 1 everything is shared). Lists of
/// the parameter's own length (or a square matrix's diagonal) are shared.
pub fn split_per_vessel(model: &str, params: &ParamMap, n: usize) -> Result<(ParamMap, Vec<PerVessel>), ParamError> {
    let decls = (model_entry(model)?.decls)();
    let mut shared = ParamMap::new();
    let mut per_vessel = Vec::new();
    for (key, value) in params {
        let ParamValue::List(l) = value else {
            shared.insert(key.clone(), value.clone());
            continue;
        };
        let base = key
            .strip_suffix("_deg")
            .filter(|b| decls.iter().any(|d| d.name == *b && matches!(d.unit, "rad" | "rad/s")));
        let (name, scale) = match base {
            Some(b) => (b.to_string(), DEG),
            None => (key.clone(), 1.0),
        };
        let stem = name.split('[').next().unwrap_or(&name);
        let Some(d) = decls.iter().find(|d| d.name == stem) else {
            shared.insert(key.clone(), value.clone());
            continue;
        };
        let width = if name.contains('[') { 1 } else { d.shape.len() };
        let own = l.len() == width
            || matches!(d.shape, ParamShape::Matrix(r, c) if r == c && l.len() == r && !name.contains('['));
        if n > 1 && !own && l.len() == n * width {
            per_vessel.push(PerVessel { key: name, width, values: l.iter().map(|x| x * scale).collect() });
        } else if n > 1 && !own && width == 1 {
            return Err(ParamError::new(key.clone(), format!("{} values: give one, or one per vessel ({n})", l.len())));
        } else {
            shared.insert(key.clone(), value.clone());
        }
    }
    Ok((shared, per_vessel))
}

/// A fleet of `n` vessels of model `name`, with `params` shared or per vessel (see
/// [`split_per_vessel`]), and the model's description (of vessel 0).
pub fn fleet(
    name: &str,
    params: &ParamMap,
    n: usize,
    config: StepConfig,
    seed: u64,
) -> crate::Result<(Box<dyn AnyFleet>, VesselInfo)> {
    let (shared, per_vessel) = split_per_vessel(name, params, n)?;
    let factory = model(name, &shared)?;
    let fleet = factory.fleet_with(n, config, seed, &per_vessel)?;
    let info = fleet.info();
    Ok((fleet, info))
}
