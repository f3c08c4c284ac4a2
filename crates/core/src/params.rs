//! Model parameters as data: every coefficient, mass, dimension, limit and time constant of a
//! model is a named field of its parameter struct, declared once with its unit, default (the
//! source value), allowed range and meaning. The declaration ([`model_params!`]) generates the
//! struct, its `Default` and its [`ParamSet`] table, from which scenario files, Python and
//! `vesselsim list` read and write parameters by name — there is no second list to drift.
//!
//! Parameters are scalars, vectors or matrices (row-major). A vector or matrix parameter is
//! also addressable element by element, `r_g[2]` or `M_A[1,1]` (zero-based, as numpy), so a
//! study can vary one entry per vessel.

use crate::error::{CoreError, CoreResult};
use nalgebra::SMatrix;

/// What values a parameter takes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ParamKind {
    /// Any real number in the range.
    Real,
    /// An option: 0 (false) or 1 (true).
    Flag,
    /// A whole number in the range.
    Integer,
}

/// The shape of a parameter's value.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ParamShape {
    /// One number.
    Scalar,
    /// `n` numbers.
    Vector(usize),
    /// `rows × cols` numbers, row-major.
    Matrix(usize, usize),
}

impl ParamShape {
    /// Number of elements.
    pub const fn len(self) -> usize {
        match self {
            ParamShape::Scalar => 1,
            ParamShape::Vector(n) => n,
            ParamShape::Matrix(r, c) => r * c,
        }
    }

    /// True for no elements (never, for a declared parameter).
    pub const fn is_empty(self) -> bool {
        self.len() == 0
    }

    /// Name of element `e` of parameter `name`: `name`, `name[e]` or `name[i,j]`.
    pub fn element_name(self, name: &str, e: usize) -> String {
        match self {
            ParamShape::Scalar => name.to_string(),
            ParamShape::Vector(_) => format!("{name}[{e}]"),
            ParamShape::Matrix(_, c) => format!("{name}[{},{}]", e / c, e % c),
        }
    }

    /// Human form, e.g. `6x6`.
    pub fn describe(self) -> String {
        match self {
            ParamShape::Scalar => "scalar".into(),
            ParamShape::Vector(n) => format!("{n}"),
            ParamShape::Matrix(r, c) => format!("{r}x{c}"),
        }
    }
}

/// Any finite value.
pub const ANY: [f64; 2] = [f64::NEG_INFINITY, f64::INFINITY];
/// Strictly positive finite values.
pub const POSITIVE: [f64; 2] = [f64::MIN_POSITIVE, f64::INFINITY];
/// Non-negative finite values.
pub const NON_NEGATIVE: [f64; 2] = [0.0, f64::INFINITY];
/// An option: 0 or 1.
pub const FLAG: [f64; 2] = [0.0, 1.0];

/// Declaration of one model parameter: the one place its name, unit, range and meaning are
/// written (its default is the parameter struct's `Default`).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct ParamDecl {
    /// Name, following the spec's symbol (`Xudot`, `Nr`, `m`, `Iz`, `delta_max`).
    pub name: &'static str,
    /// Unit (SI; `-` for prime-system or dimensionless values; `0/1` for options).
    pub unit: &'static str,
    /// Allowed closed range of every element; ±∞ means unbounded (finite values only).
    pub range: [f64; 2],
    /// One line on what it is.
    pub description: &'static str,
    /// Real, option or whole number.
    pub kind: ParamKind,
    /// Scalar, vector or matrix.
    pub shape: ParamShape,
    /// An optional parameter: unset (its elements read as NaN) means "derived", as the
    /// description says (a rigid body's buoyancy defaults to its weight, say).
    pub optional: bool,
}

impl ParamDecl {
    /// Check one element value against the kind and range; `Err` says why, naming the range.
    pub fn check(&self, value: f64) -> Result<(), String> {
        if !value.is_finite() {
            return Err(format!("value {value} must be finite"));
        }
        match self.kind {
            ParamKind::Flag if value != 0.0 && value != 1.0 => {
                return Err(format!("value {value}: allowed 0, 1, true, false"))
            }
            ParamKind::Integer if value.fract() != 0.0 => return Err(format!("value {value}: must be a whole number")),
            _ => {}
        }
        if value < self.range[0] || value > self.range[1] {
            return Err(format!("value {value} out of range {}", format_range(self.range)));
        }
        Ok(())
    }
}

/// A range as users read it: `[lo, hi]`, `> 0`, `>= 0`, `any finite value`.
pub fn format_range(r: [f64; 2]) -> String {
    match (r[0], r[1]) {
        (lo, hi) if lo == f64::NEG_INFINITY && hi == f64::INFINITY => "any finite value".into(),
        (lo, hi) if lo == f64::MIN_POSITIVE && hi == f64::INFINITY => "> 0".into(),
        (lo, f64::INFINITY) => format!(">= {lo}"),
        (f64::NEG_INFINITY, hi) => format!("<= {hi}"),
        (lo, hi) => format!("[{lo}, {hi}]"),
    }
}

/// A parameter problem: which parameter, and what is wrong (with the allowed values).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{key}: {message}")]
pub struct ParamError {
    /// The parameter (or element, `M_A[1,1]`), relative to its model or entry.
    pub key: String,
    /// What is wrong, including the allowed values.
    pub message: String,
}

impl ParamError {
    /// A new error for `key`.
    pub fn new(key: impl Into<String>, message: impl Into<String>) -> Self {
        ParamError { key: key.into(), message: message.into() }
    }
}

impl From<ParamError> for CoreError {
    fn from(e: ParamError) -> Self {
        CoreError::Parameter { key: e.key, message: e.message }
    }
}

/// A value type a parameter field can have: `f64`, `bool`, `u32`, `SMatrix<f64, R, C>`
/// (`SVector` for vectors), and `Option` of any of them (unset writes NaN).
pub trait ParamField {
    /// Kind of every element.
    const KIND: ParamKind;
    /// Shape.
    const SHAPE: ParamShape;
    /// True for `Option<_>`.
    const OPTIONAL: bool = false;
    /// The elements, row-major, appended to `out`.
    fn write(&self, out: &mut Vec<f64>);
    /// Set from exactly `SHAPE.len()` elements, already checked against the declaration.
    fn read(&mut self, v: &[f64]);
}

impl ParamField for f64 {
    const KIND: ParamKind = ParamKind::Real;
    const SHAPE: ParamShape = ParamShape::Scalar;
    fn write(&self, out: &mut Vec<f64>) {
        out.push(*self);
    }
    fn read(&mut self, v: &[f64]) {
        *self = v[0];
    }
}

impl ParamField for bool {
    const KIND: ParamKind = ParamKind::Flag;
    const SHAPE: ParamShape = ParamShape::Scalar;
    fn write(&self, out: &mut Vec<f64>) {
        out.push(if *self { 1.0 } else { 0.0 });
    }
    fn read(&mut self, v: &[f64]) {
        *self = v[0] != 0.0;
    }
}

impl ParamField for u32 {
    const KIND: ParamKind = ParamKind::Integer;
    const SHAPE: ParamShape = ParamShape::Scalar;
    fn write(&self, out: &mut Vec<f64>) {
        out.push(f64::from(*self));
    }
    fn read(&mut self, v: &[f64]) {
        // checked whole and in range (the declared range lies inside u32) by the caller
        *self = v[0] as u32;
    }
}

impl<const R: usize, const C: usize> ParamField for SMatrix<f64, R, C> {
    const KIND: ParamKind = ParamKind::Real;
    const SHAPE: ParamShape = if C == 1 { ParamShape::Vector(R) } else { ParamShape::Matrix(R, C) };
    fn write(&self, out: &mut Vec<f64>) {
        for i in 0..R {
            for j in 0..C {
                out.push(self[(i, j)]);
            }
        }
    }
    fn read(&mut self, v: &[f64]) {
        for i in 0..R {
            for j in 0..C {
                self[(i, j)] = v[i * C + j];
            }
        }
    }
}

impl<T: ParamField + Default> ParamField for Option<T> {
    const KIND: ParamKind = T::KIND;
    const SHAPE: ParamShape = T::SHAPE;
    const OPTIONAL: bool = true;
    fn write(&self, out: &mut Vec<f64>) {
        match self {
            Some(v) => v.write(out),
            None => out.extend(std::iter::repeat_n(f64::NAN, T::SHAPE.len())),
        }
    }
    fn read(&mut self, v: &[f64]) {
        let mut x = T::default();
        x.read(v);
        *self = Some(x);
    }
}

/// A model's parameter struct, generated by [`model_params!`]: the declarations in order and
/// access to each parameter's elements by position.
pub trait ParamSet: Clone + std::fmt::Debug + PartialEq + Default + Send + Sync + 'static {
    /// Every parameter, in declaration order.
    fn decls() -> &'static [ParamDecl];
    /// Elements of parameter `k` (row-major) appended to `out`; nothing for `k` out of range.
    fn write_param(&self, k: usize, out: &mut Vec<f64>);
    /// Set parameter `k` from its elements, already checked (length, kind, range).
    fn read_param(&mut self, k: usize, v: &[f64]);

    /// Position of the parameter called `name`.
    fn index_of(name: &str) -> Option<usize> {
        Self::decls().iter().position(|d| d.name == name)
    }

    /// Elements of parameter `k`.
    fn param(&self, k: usize) -> Vec<f64> {
        let mut out = Vec::new();
        self.write_param(k, &mut out);
        out
    }

    /// Set parameter `name` from `values`: `shape.len()` elements, or for a square matrix its
    /// diagonal (the rest zero). Every element is checked against the declaration.
    fn set(&mut self, name: &str, values: &[f64]) -> Result<(), ParamError> {
        let k = Self::index_of(name).ok_or_else(|| unknown_param::<Self>(name))?;
        let d = Self::decls()[k];
        let full = expand_shape(&d, values)?;
        for (e, v) in full.iter().enumerate() {
            d.check(*v).map_err(|m| ParamError::new(d.shape.element_name(d.name, e), m))?;
        }
        self.read_param(k, &full);
        Ok(())
    }

    /// Set one element by its name (`Nr`, `r_g[2]`, `M_A[1,1]`), checked.
    fn set_element(&mut self, element: &str, value: f64) -> Result<(), ParamError> {
        let (k, e) = element_of::<Self>(element)?;
        let d = Self::decls()[k];
        d.check(value).map_err(|m| ParamError::new(element, m))?;
        let mut v = self.param(k);
        if d.optional && v.iter().any(|x| x.is_nan()) {
            return Err(ParamError::new(element, format!("{} is not set: give all of it first", d.name)));
        }
        v[e] = value;
        self.read_param(k, &v);
        Ok(())
    }

    /// Set element `e` of parameter `k` (as [`element_of`] resolves a name), checked; `buf` is
    /// scratch space, so a loop over many parameter sets allocates nothing per set.
    fn set_element_at(&mut self, k: usize, e: usize, value: f64, buf: &mut Vec<f64>) -> Result<(), ParamError> {
        let d = Self::decls()[k];
        let name = || d.shape.element_name(d.name, e);
        d.check(value).map_err(|m| ParamError::new(name(), m))?;
        buf.clear();
        self.write_param(k, buf);
        if d.optional && buf.iter().any(|x| x.is_nan()) {
            return Err(ParamError::new(name(), format!("{} is not set: give all of it first", d.name)));
        }
        buf[e] = value;
        self.read_param(k, buf);
        Ok(())
    }

    /// The value of one element by its name.
    fn element(&self, element: &str) -> Result<f64, ParamError> {
        let (k, e) = element_of::<Self>(element)?;
        Ok(self.param(k)[e])
    }
}

/// The error for a name that is no parameter of `P`, listing the allowed ones.
pub fn unknown_param<P: ParamSet>(name: &str) -> ParamError {
    let names: Vec<&str> = P::decls().iter().map(|d| d.name).collect();
    ParamError::new(name, format!("unknown parameter; allowed: {}", names.join(", ")))
}

/// `values` as the full element list of `d`: exactly its length, or the diagonal of a square
/// matrix, or a scalar.
pub fn expand_shape(d: &ParamDecl, values: &[f64]) -> Result<Vec<f64>, ParamError> {
    let n = d.shape.len();
    match d.shape {
        _ if values.len() == n => Ok(values.to_vec()),
        ParamShape::Matrix(r, c) if r == c && values.len() == r => {
            let mut full = vec![0.0; n];
            for (i, v) in values.iter().enumerate() {
                full[i * c + i] = *v;
            }
            Ok(full)
        }
        ParamShape::Matrix(r, c) if r == c => Err(ParamError::new(
            d.name,
            format!("expected {r} (diagonal) or {n} (row-major) numbers, found {}", values.len()),
        )),
        ParamShape::Scalar => {
            Err(ParamError::new(d.name, format!("expected a number, found {} numbers", values.len())))
        }
        _ => Err(ParamError::new(d.name, format!("expected {n} numbers, found {}", values.len()))),
    }
}

/// (parameter position, element position) of an element name `Nr`, `r_g[2]`, `M_A[1,1]`.
pub fn element_of<P: ParamSet>(element: &str) -> Result<(usize, usize), ParamError> {
    element_in(P::decls(), element)
}

/// [`element_of`] over a declaration list (for a model known only at run time).
pub fn element_in(decls: &[ParamDecl], element: &str) -> Result<(usize, usize), ParamError> {
    let (name, index) = match element.split_once('[') {
        None => (element, None),
        Some((n, rest)) => match rest.strip_suffix(']') {
            Some(ix) => (n, Some(ix)),
            None => return Err(ParamError::new(element, "expected name[i] or name[i,j]")),
        },
    };
    let k = decls.iter().position(|d| d.name == name).ok_or_else(|| {
        let names: Vec<&str> = decls.iter().map(|d| d.name).collect();
        ParamError::new(name, format!("unknown parameter; allowed: {}", names.join(", ")))
    })?;
    let d = decls[k];
    let parse =
        |s: &str| s.trim().parse::<usize>().map_err(|_| ParamError::new(element, "indices must be whole numbers"));
    let e = match (d.shape, index) {
        (ParamShape::Scalar, None) => 0,
        (ParamShape::Vector(n), Some(ix)) => {
            let i = parse(ix)?;
            if i >= n {
                return Err(ParamError::new(element, format!("index {i} out of range 0..{}", n - 1)));
            }
            i
        }
        (ParamShape::Matrix(r, c), Some(ix)) => {
            let Some((a, b)) = ix.split_once(',') else {
                return Err(ParamError::new(element, format!("a {r}x{c} matrix: give name[i,j]")));
            };
            let (i, j) = (parse(a)?, parse(b)?);
            if i >= r || j >= c {
                return Err(ParamError::new(
                    element,
                    format!("index [{i},{j}] out of range [0..{}, 0..{}]", r - 1, c - 1),
                ));
            }
            i * c + j
        }
        (shape, _) => {
            return Err(ParamError::new(
                element,
                format!("{name} is {}: address it as {}", shape.describe(), shape.element_name(name, 0)),
            ))
        }
    };
    Ok((k, e))
}

/// Every element name of `P`, in declaration order.
pub fn element_names<P: ParamSet>() -> Vec<String> {
    P::decls().iter().flat_map(|d| (0..d.shape.len()).map(move |e| d.shape.element_name(d.name, e))).collect()
}

/// A parameter with its value, for descriptions (`vesselsim list`, `describe`).
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct ParamEntry {
    /// The declaration.
    #[serde(flatten)]
    pub decl: ParamDecl,
    /// The value's elements (row-major).
    pub value: Vec<f64>,
}

/// The table of `p`: every declaration with its value.
pub fn param_table<P: ParamSet>(p: &P) -> Vec<ParamEntry> {
    P::decls().iter().enumerate().map(|(k, d)| ParamEntry { decl: *d, value: p.param(k) }).collect()
}

/// Check every element of every parameter of `p` against its declaration (for parameter sets
/// built in code rather than through [`ParamSet::set`]); an unset optional parameter passes.
pub fn check_all<P: ParamSet>(p: &P) -> CoreResult<()> {
    for (k, d) in P::decls().iter().enumerate() {
        let v = p.param(k);
        if d.optional && v.iter().all(|x| x.is_nan()) {
            continue;
        }
        for (e, x) in v.iter().enumerate() {
            d.check(*x).map_err(|m| ParamError::new(d.shape.element_name(d.name, e), m))?;
        }
    }
    Ok(())
}

/// Declare a model's parameter struct once: each field with its type, default (the source
/// value), unit, allowed range and description. Generates the struct (public fields named as
/// the spec's symbols), `Default`, and its [`ParamSet`] table.
///
/// ```
/// vesselsim_core::model_params! {
///     /// Parameters of a toy craft.
///     pub struct ToyParams {
///         m: f64 = 10.0, "kg", vesselsim_core::params::POSITIVE, "mass";
///         Xu: f64 = -2.0, "N s/m", vesselsim_core::params::ANY, "linear surge damping";
///     }
/// }
/// use vesselsim_core::params::ParamSet;
/// let mut p = ToyParams::default();
/// p.set("Xu", &[-3.0]).unwrap();
/// assert_eq!(p.Xu, -3.0);
/// assert!(p.set("m", &[-1.0]).is_err());
/// assert_eq!(ToyParams::decls()[0].unit, "kg");
/// ```
#[macro_export]
macro_rules! model_params {
    (
        $(#[$meta:meta])*
        $vis:vis struct $Name:ident {
            $( $field:ident : $ty:ty = $default:expr, $unit:expr, $range:expr, $desc:expr; )*
        }
    ) => {
        $(#[$meta])*
        #[derive(Clone, Debug, PartialEq)]
        #[allow(non_snake_case)]
        $vis struct $Name {
            $( #[doc = $desc] pub $field: $ty, )*
        }

        impl Default for $Name {
            fn default() -> Self {
                $Name { $( $field: $default, )* }
            }
        }

        impl $crate::params::ParamSet for $Name {
            fn decls() -> &'static [$crate::params::ParamDecl] {
                const DECLS: &[$crate::params::ParamDecl] = &[
                    $( $crate::params::ParamDecl {
                        name: stringify!($field),
                        unit: $unit,
                        range: $range,
                        description: $desc,
                        kind: <$ty as $crate::params::ParamField>::KIND,
                        shape: <$ty as $crate::params::ParamField>::SHAPE,
                        optional: <$ty as $crate::params::ParamField>::OPTIONAL,
                    }, )*
                ];
                DECLS
            }

            #[allow(unused_assignments)]
            fn write_param(&self, k: usize, out: &mut Vec<f64>) {
                let mut i = 0usize;
                $(
                    if i == k {
                        $crate::params::ParamField::write(&self.$field, out);
                        return;
                    }
                    i += 1;
                )*
            }

            #[allow(unused_assignments)]
            fn read_param(&mut self, k: usize, v: &[f64]) {
                let mut i = 0usize;
                $(
                    if i == k {
                        $crate::params::ParamField::read(&mut self.$field, v);
                        return;
                    }
                    i += 1;
                )*
            }
        }
    };
}

/// A parameter set made of two others (a hull and its rudder machine, say): its table is the
/// first's parameters followed by the second's, each declared once in its own set; names must
/// not repeat (checked by a test of every model).
///
/// ```
/// vesselsim_core::model_params! { pub struct HullP { m: f64 = 1.0, "kg", vesselsim_core::params::POSITIVE, "mass"; } }
/// vesselsim_core::model_params! { pub struct RudderP { delta_max: f64 = 0.6, "rad", vesselsim_core::params::POSITIVE, "limit"; } }
/// vesselsim_core::joined_params! {
///     /// A hull with a rudder.
///     pub struct ShipP { hull: HullP, rudder: RudderP }
/// }
/// use vesselsim_core::params::ParamSet;
/// let names: Vec<_> = ShipP::decls().iter().map(|d| d.name).collect();
/// assert_eq!(names, ["m", "delta_max"]);
/// ```
#[macro_export]
macro_rules! joined_params {
    (
        $(#[$meta:meta])*
        $vis:vis struct $Name:ident { $a:ident : $A:ty, $b:ident : $B:ty $(,)? }
    ) => {
        $(#[$meta])*
        #[derive(Clone, Debug, Default, PartialEq)]
        $vis struct $Name {
            #[doc = "The first part."]
            pub $a: $A,
            #[doc = "The second part."]
            pub $b: $B,
        }

        impl $crate::params::ParamSet for $Name {
            fn decls() -> &'static [$crate::params::ParamDecl] {
                static DECLS: std::sync::OnceLock<Vec<$crate::params::ParamDecl>> = std::sync::OnceLock::new();
                DECLS.get_or_init(|| {
                    let mut v = <$A as $crate::params::ParamSet>::decls().to_vec();
                    v.extend_from_slice(<$B as $crate::params::ParamSet>::decls());
                    v
                })
            }

            fn write_param(&self, k: usize, out: &mut Vec<f64>) {
                let na = <$A as $crate::params::ParamSet>::decls().len();
                if k < na {
                    self.$a.write_param(k, out)
                } else {
                    self.$b.write_param(k - na, out)
                }
            }

            fn read_param(&mut self, k: usize, v: &[f64]) {
                let na = <$A as $crate::params::ParamSet>::decls().len();
                if k < na {
                    self.$a.read_param(k, v)
                } else {
                    self.$b.read_param(k - na, v)
                }
            }
        }
    };
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix3, Vector3};

    crate::model_params! {
        /// A test set.
        struct TestParams {
            m: f64 = 2.0, "kg", POSITIVE, "mass";
            corrected: bool = false, "0/1", FLAG, "an option";
            n: u32 = 3, "-", [1.0, 10.0], "a count";
            r_g: Vector3<f64> = Vector3::new(0.0, 0.0, 0.1), "m", ANY, "CG";
            I_g: Matrix3<f64> = Matrix3::identity(), "kg m^2", ANY, "inertia";
            B: Option<f64> = None, "N", NON_NEGATIVE, "buoyancy (unset: the weight)";
        }
    }

    #[test]
    fn optional_parameters_are_unset_until_given() {
        let mut p = TestParams::default();
        let k = TestParams::index_of("B").unwrap();
        assert!(TestParams::decls()[k].optional && !TestParams::decls()[0].optional);
        assert!(p.param(k)[0].is_nan());
        check_all(&p).unwrap();
        assert!(p.set("B", &[f64::NAN]).is_err(), "NaN is not a way to unset");
        p.set("B", &[3.0]).unwrap();
        assert_eq!(p.B, Some(3.0));
        assert!(p.set("B", &[-1.0]).is_err());
    }

    #[test]
    fn the_declaration_generates_table_defaults_and_access() {
        let d = TestParams::decls();
        assert_eq!(d.iter().map(|d| d.name).collect::<Vec<_>>(), ["m", "corrected", "n", "r_g", "I_g", "B"]);
        assert_eq!(d[1].kind, ParamKind::Flag);
        assert_eq!(d[2].kind, ParamKind::Integer);
        assert_eq!(d[3].shape, ParamShape::Vector(3));
        assert_eq!(d[4].shape, ParamShape::Matrix(3, 3));
        let mut p = TestParams::default();
        assert_eq!(p.param(3), vec![0.0, 0.0, 0.1]);
        p.set("I_g", &[1.0, 2.0, 3.0]).unwrap();
        assert_eq!(p.I_g, Matrix3::from_diagonal(&Vector3::new(1.0, 2.0, 3.0)));
        p.set("I_g", &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0]).unwrap();
        assert_eq!(p.I_g[(0, 1)], 2.0, "row-major");
        assert_eq!(p.element("I_g[2,1]").unwrap(), 8.0);
        p.set_element("I_g[2,1]", -8.0).unwrap();
        assert_eq!(p.I_g[(2, 1)], -8.0);
        p.set_element("r_g[2]", 0.5).unwrap();
        assert_eq!(p.r_g[2], 0.5);
        p.set("corrected", &[1.0]).unwrap();
        assert!(p.corrected);
        p.set("n", &[7.0]).unwrap();
        assert_eq!(p.n, 7);
        assert_eq!(element_names::<TestParams>().len(), 1 + 1 + 1 + 3 + 9 + 1);
        assert_eq!(element_names::<TestParams>()[6], "I_g[0,0]");
    }

    #[test]
    fn bad_values_and_names_give_errors_naming_them() {
        let mut p = TestParams::default();
        let e = p.set("m", &[0.0]).unwrap_err();
        assert!(e.key == "m" && e.message.contains("> 0"), "{e}");
        let e = p.set("m", &[f64::NAN]).unwrap_err();
        assert!(e.message.contains("finite"), "{e}");
        assert!(p.set("corrected", &[0.5]).unwrap_err().message.contains("allowed 0, 1"));
        assert!(p.set("n", &[2.5]).unwrap_err().message.contains("whole"));
        assert!(p.set("n", &[11.0]).unwrap_err().message.contains("[1, 10]"));
        let e = p.set("mass", &[1.0]).unwrap_err();
        assert!(e.message.contains("allowed: m, corrected, n, r_g, I_g, B"), "{e}");
        assert!(p.set("I_g", &[1.0, 2.0]).unwrap_err().message.contains("3 (diagonal) or 9"));
        assert!(p.set("r_g", &[1.0]).unwrap_err().message.contains("expected 3 numbers"));
        assert!(p.set("m", &[1.0, 2.0]).unwrap_err().message.contains("expected a number"));
        assert!(p.set_element("I_g[3,0]", 1.0).unwrap_err().message.contains("out of range"));
        assert!(p.set_element("I_g", 1.0).unwrap_err().message.contains("I_g[0,0]"));
        assert!(p.set_element("m[0]", 1.0).is_err());
        assert_eq!(p, TestParams::default(), "a rejected value changes nothing");
        assert_eq!(format_range(ANY), "any finite value");
        assert_eq!(format_range(NON_NEGATIVE), ">= 0");
    }
}
