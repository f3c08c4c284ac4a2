//! The results table of a campaign — one row per vessel: `fleet`, `index`, one column per
//! dispersed target (named as its key), one per metric, one bool per criterion, `status`,
//! `diverged_t`, `diverged_reason` — its statistics, and writing it to Parquet or CSV
//! atomically (a temporary file renamed into place).

use crate::error::{Error, Result};
use arrow_array::{ArrayRef, BooleanArray, Float64Array, RecordBatch, StringArray, UInt64Array};
use arrow_schema::{DataType, Field, Schema};
use std::collections::HashMap;
use std::path::Path;
use std::sync::Arc;

/// One column's values.
#[derive(Clone, Debug, PartialEq)]
pub enum ColumnData {
    /// Numbers (NaN: none).
    F64(Vec<f64>),
    /// Whole numbers.
    U64(Vec<u64>),
    /// Booleans.
    Bool(Vec<bool>),
    /// Text.
    Str(Vec<String>),
}

impl ColumnData {
    fn len(&self) -> usize {
        match self {
            ColumnData::F64(v) => v.len(),
            ColumnData::U64(v) => v.len(),
            ColumnData::Bool(v) => v.len(),
            ColumnData::Str(v) => v.len(),
        }
    }

    fn extend(&mut self, other: &ColumnData) {
        match (self, other) {
            (ColumnData::F64(a), ColumnData::F64(b)) => a.extend_from_slice(b),
            (ColumnData::U64(a), ColumnData::U64(b)) => a.extend_from_slice(b),
            (ColumnData::Bool(a), ColumnData::Bool(b)) => a.extend_from_slice(b),
            (ColumnData::Str(a), ColumnData::Str(b)) => a.extend_from_slice(b),
            _ => {}
        }
    }
}

/// What a column holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ColumnRole {
    /// Which vessel (`fleet`, `index`).
    Id,
    /// A dispersed target's drawn value.
    Sample,
    /// A metric.
    Metric,
    /// A criterion (true: passed).
    Criterion,
    /// The vessel's status (`status`, `diverged_t`, `diverged_reason`).
    Status,
}

/// A column.
#[derive(Clone, Debug, PartialEq)]
pub struct Column {
    /// Name.
    pub name: String,
    /// Unit (Arrow field metadata `unit`).
    pub unit: String,
    /// Role.
    pub role: ColumnRole,
    /// Values.
    pub data: ColumnData,
}

/// The results of a campaign.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct ResultsTable {
    /// The columns, all of one length.
    pub columns: Vec<Column>,
}

impl ResultsTable {
    /// Number of rows.
    pub fn rows(&self) -> usize {
        self.columns.first().map(|c| c.data.len()).unwrap_or(0)
    }

    /// The column called `name`.
    pub fn column(&self, name: &str) -> Option<&Column> {
        self.columns.iter().find(|c| c.name == name)
    }

    /// Append `other`'s rows; columns missing on either side are filled (NaN, false, "").
    pub fn append(&mut self, other: &ResultsTable) {
        let (n0, n1) = (self.rows(), other.rows());
        for c in &other.columns {
            if self.column(&c.name).is_none() {
                let blank = match &c.data {
                    ColumnData::F64(_) => ColumnData::F64(vec![f64::NAN; n0]),
                    ColumnData::U64(_) => ColumnData::U64(vec![0; n0]),
                    ColumnData::Bool(_) => ColumnData::Bool(vec![false; n0]),
                    ColumnData::Str(_) => ColumnData::Str(vec![String::new(); n0]),
                };
                self.columns.push(Column { name: c.name.clone(), unit: c.unit.clone(), role: c.role, data: blank });
            }
        }
        for mine in self.columns.iter_mut() {
            match other.columns.iter().find(|c| c.name == mine.name) {
                Some(c) => mine.data.extend(&c.data),
                None => mine.data.extend(&match &mine.data {
                    ColumnData::F64(_) => ColumnData::F64(vec![f64::NAN; n1]),
                    ColumnData::U64(_) => ColumnData::U64(vec![0; n1]),
                    ColumnData::Bool(_) => ColumnData::Bool(vec![false; n1]),
                    ColumnData::Str(_) => ColumnData::Str(vec![String::new(); n1]),
                }),
            }
        }
    }

    /// Write to `path`: Parquet for `.parquet`, CSV for `.csv`; through a temporary file renamed
    /// into place, so a failed or interrupted write leaves nothing under `path`.
    pub fn write(&self, path: &Path, overwrite: bool) -> Result<()> {
        if path.exists() && !overwrite {
            return Err(vesselsim_core::error::CoreError::OutputExists { path: path.display().to_string() }.into());
        }
        let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("");
        if ext != "parquet" && ext != "csv" {
            return Err(Error::Param(crate::params::ParamError::new(
                "results.path",
                format!("'{}': the extension must be .parquet or .csv", path.display()),
            )));
        }
        let tmp = path.with_file_name(format!(
            "{}.tmp-{}",
            path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default(),
            std::process::id()
        ));
        let io = |e: String| {
            let _ = std::fs::remove_file(&tmp);
            Error::Core(vesselsim_core::error::CoreError::Io {
                context: format!("writing {}", path.display()),
                message: e,
            })
        };
        match ext {
            "csv" => std::fs::write(&tmp, self.to_csv()).map_err(|e| io(e.to_string()))?,
            _ => {
                let batch = self.to_record_batch().map_err(&io)?;
                let file = std::fs::File::create(&tmp).map_err(|e| io(e.to_string()))?;
                let mut w =
                    parquet::arrow::ArrowWriter::try_new(file, batch.schema(), None).map_err(|e| io(e.to_string()))?;
                w.write(&batch).map_err(|e| io(e.to_string()))?;
                w.close().map_err(|e| io(e.to_string()))?;
            }
        }
        std::fs::rename(&tmp, path).map_err(|e| io(e.to_string()))
    }

    /// The table as CSV (a header, then one line per row; NaN as empty).
    pub fn to_csv(&self) -> String {
        let mut s = self.columns.iter().map(|c| c.name.as_str()).collect::<Vec<_>>().join(",");
        s.push('\n');
        for r in 0..self.rows() {
            let cells: Vec<String> = self
                .columns
                .iter()
                .map(|c| match &c.data {
                    ColumnData::F64(v) if v[r].is_nan() => String::new(),
                    ColumnData::F64(v) => format!("{:?}", v[r]),
                    ColumnData::U64(v) => v[r].to_string(),
                    ColumnData::Bool(v) => v[r].to_string(),
                    ColumnData::Str(v) if v[r].contains([',', '"', '\n']) => {
                        format!("\"{}\"", v[r].replace('"', "\"\""))
                    }
                    ColumnData::Str(v) => v[r].clone(),
                })
                .collect();
            s.push_str(&cells.join(","));
            s.push('\n');
        }
        s
    }

    /// The table as an Arrow record batch, units and roles in the field metadata.
    pub fn to_record_batch(&self) -> std::result::Result<RecordBatch, String> {
        let mut fields = Vec::new();
        let mut arrays: Vec<ArrayRef> = Vec::new();
        for c in &self.columns {
            let (dt, a): (DataType, ArrayRef) = match &c.data {
                ColumnData::F64(v) => (DataType::Float64, Arc::new(Float64Array::from(v.clone()))),
                ColumnData::U64(v) => (DataType::UInt64, Arc::new(UInt64Array::from(v.clone()))),
                ColumnData::Bool(v) => (DataType::Boolean, Arc::new(BooleanArray::from(v.clone()))),
                ColumnData::Str(v) => (DataType::Utf8, Arc::new(StringArray::from(v.clone()))),
            };
            let role = serde_json::to_value(c.role).ok().and_then(|v| v.as_str().map(String::from)).unwrap_or_default();
            let meta: HashMap<String, String> =
                [("unit".to_string(), c.unit.clone()), ("role".to_string(), role)].into();
            fields.push(Field::new(&c.name, dt, false).with_metadata(meta));
            arrays.push(a);
        }
        RecordBatch::try_new(Arc::new(Schema::new(fields)), arrays).map_err(|e| e.to_string())
    }

    /// Statistics of every metric and criterion.
    pub fn statistics(&self) -> Statistics {
        let failed_status: Vec<bool> = match self.column("status").map(|c| &c.data) {
            Some(ColumnData::Str(s)) => s.iter().map(|v| v != "ok").collect(),
            _ => vec![false; self.rows()],
        };
        let metrics = self
            .columns
            .iter()
            .filter(|c| c.role == ColumnRole::Metric)
            .filter_map(|c| match &c.data {
                ColumnData::F64(v) => Some(MetricStats::of(&c.name, &c.unit, v)),
                _ => None,
            })
            .collect();
        let criteria = self
            .columns
            .iter()
            .filter(|c| c.role == ColumnRole::Criterion)
            .filter_map(|c| match &c.data {
                ColumnData::Bool(v) => {
                    let n = v.len() as u64;
                    let failures = v.iter().zip(&failed_status).filter(|(p, d)| !**p || **d).count() as u64;
                    let (lo, hi) = clopper_pearson(failures, n, 0.95);
                    Some(CriterionStats {
                        name: c.name.clone(),
                        n,
                        failures,
                        probability: if n > 0 { failures as f64 / n as f64 } else { f64::NAN },
                        ci95: [lo, hi],
                    })
                }
                _ => None,
            })
            .collect();
        Statistics { vessels: self.rows(), diverged: failed_status.iter().filter(|d| **d).count(), metrics, criteria }
    }
}

/// Summary statistics of one metric over the vessels where it has a value.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct MetricStats {
    /// Metric.
    pub name: String,
    /// Unit.
    pub unit: String,
    /// Vessels with a value (NaN left out).
    pub n: usize,
    /// Mean.
    pub mean: f64,
    /// Sample standard deviation.
    pub std: f64,
    /// Percentiles 5, 50, 95, 99 (linear interpolation between order statistics).
    pub p5: f64,
    /// Median.
    pub p50: f64,
    /// 95th percentile.
    pub p95: f64,
    /// 99th percentile.
    pub p99: f64,
    /// Smallest value.
    pub min: f64,
    /// Largest value.
    pub max: f64,
}

impl MetricStats {
    fn of(name: &str, unit: &str, v: &[f64]) -> Self {
        let mut s: Vec<f64> = v.iter().copied().filter(|x| !x.is_nan()).collect();
        s.sort_by(f64::total_cmp);
        let n = s.len();
        let mean = s.iter().sum::<f64>() / n as f64;
        let std = if n > 1 {
            (s.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / (n - 1) as f64).sqrt()
        } else {
            f64::NAN
        };
        let q = |p: f64| -> f64 {
            if n == 0 {
                return f64::NAN;
            }
            let h = p * (n - 1) as f64;
            let (k, f) = (h.floor() as usize, h - h.floor());
            if k + 1 < n {
                s[k] + f * (s[k + 1] - s[k])
            } else {
                s[n - 1]
            }
        };
        MetricStats {
            name: name.into(),
            unit: unit.into(),
            n,
            mean,
            std,
            p5: q(0.05),
            p50: q(0.5),
            p95: q(0.95),
            p99: q(0.99),
            min: s.first().copied().unwrap_or(f64::NAN),
            max: s.last().copied().unwrap_or(f64::NAN),
        }
    }
}

/// A criterion's failures (a diverged vessel fails every criterion).
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct CriterionStats {
    /// Criterion.
    pub name: String,
    /// Vessels.
    pub n: u64,
    /// Vessels that failed it.
    pub failures: u64,
    /// failures / n.
    pub probability: f64,
    /// 95 % Clopper–Pearson interval of the failure probability.
    pub ci95: [f64; 2],
}

/// The campaign's statistics.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Statistics {
    /// Rows.
    pub vessels: usize,
    /// Diverged vessels.
    pub diverged: usize,
    /// Per metric.
    pub metrics: Vec<MetricStats>,
    /// Per criterion.
    pub criteria: Vec<CriterionStats>,
}

/// The exact (Clopper–Pearson) two-sided `level` interval of a binomial probability from `k`
/// successes in `n` trials: the α/2 and 1 − α/2 quantiles of Beta(k, n − k + 1) and
/// Beta(k + 1, n − k).
pub fn clopper_pearson(k: u64, n: u64, level: f64) -> (f64, f64) {
    use statrs::distribution::{Beta, ContinuousCDF};
    if n == 0 {
        return (0.0, 1.0);
    }
    let a = (1.0 - level) / 2.0;
    let (k, n) = (k as f64, n as f64);
    let lo = if k == 0.0 { 0.0 } else { Beta::new(k, n - k + 1.0).map(|b| b.inverse_cdf(a)).unwrap_or(0.0) };
    let hi = if k == n { 1.0 } else { Beta::new(k + 1.0, n - k).map(|b| b.inverse_cdf(1.0 - a)).unwrap_or(1.0) };
    (lo, hi)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clopper_pearson_matches_known_intervals() {
        // k = 0 of n = 10: (0, 1 - 0.025^(1/10)) = (0, 0.308497); k = 5 of 10: (0.187086, 0.812914)
        let (lo, hi) = clopper_pearson(0, 10, 0.95);
        assert_eq!(lo, 0.0);
        assert!((hi - (1.0 - 0.025f64.powf(0.1))).abs() < 1e-9, "{hi}");
        let (lo, hi) = clopper_pearson(5, 10, 0.95);
        assert!((lo - 0.187086).abs() < 1e-6 && (hi - 0.812914).abs() < 1e-6, "{lo} {hi}");
        let (lo, hi) = clopper_pearson(10, 10, 0.95);
        assert!((lo - 0.025f64.powf(0.1)).abs() < 1e-9 && hi == 1.0);
    }

    #[test]
    fn statistics_of_a_table() {
        let t = ResultsTable {
            columns: vec![
                Column {
                    name: "m".into(),
                    unit: "deg".into(),
                    role: ColumnRole::Metric,
                    data: ColumnData::F64(vec![1.0, 2.0, 3.0, 4.0, f64::NAN]),
                },
                Column {
                    name: "ok".into(),
                    unit: "".into(),
                    role: ColumnRole::Criterion,
                    data: ColumnData::Bool(vec![true, true, false, true, true]),
                },
                Column {
                    name: "status".into(),
                    unit: "".into(),
                    role: ColumnRole::Status,
                    data: ColumnData::Str(vec!["ok".into(), "ok".into(), "ok".into(), "ok".into(), "diverged".into()]),
                },
            ],
        };
        let s = t.statistics();
        let m = &s.metrics[0];
        assert_eq!((m.n, m.mean, m.p50, m.min, m.max), (4, 2.5, 2.5, 1.0, 4.0));
        assert!((m.std - (5.0f64 / 3.0).sqrt()).abs() < 1e-15 && (m.p95 - 3.85).abs() < 1e-12);
        assert_eq!((s.criteria[0].failures, s.criteria[0].n), (2, 5), "a false and a diverged row");
        assert_eq!(s.diverged, 1);
        assert_eq!(t.to_csv().lines().nth(5).unwrap(), ",true,diverged");
    }
}
