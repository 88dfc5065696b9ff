//! From a validated spec to the ordered list of cases.
//!
//! The design turns the axes into combinations in a pinned order (factorial:
//! the first axis varies slowest; sampling designs: the discrete axes'
//! combinations in that order, each with every sample). Each combination is
//! the base case's table with the axes' values set at their paths, resolved
//! by `bearing_case` and named by its [`CaseId`]. Combinations that resolve
//! to a case already in the plan (a healthy bearing swept over defect sizes)
//! are dropped, so a case id appears once; `case_index` is the position in
//! what remains. A combination that does not resolve (a defect too wide for
//! one of the bearings) is not an error here: it stays in the plan and
//! becomes a `failed` row when the sweep runs. Only errors of the spec
//! itself (a field that no case has, a value of the wrong type, an unknown
//! bearing, a plan over the cap) stop the plan, with their line.

use crate::axis::AxisValues;
use crate::case_id::{BuildIdHasher, CaseId};
use crate::checks::check_fields;
use crate::columns::{ColumnUnion, ParamColumn};
use crate::compose::build_case;
use crate::design::{latin_hypercube, random_points};
use crate::error::SweepError;
use crate::series_name::{MIN_ID_DIGITS, id_digits};
use crate::shard::Shard;
use crate::source::SpecSource;
use crate::spec::{DesignKind, SweepSpec};
use bearing_case::FieldError;
use bearing_case::{
    CaseFile, ColumnValue, ResolvedCase, flatten_user_columns, resolve_case_table,
    resolve_case_value, user_columns_signature,
};
use bearing_table::{Metadata, keys};
use rayon::prelude::*;
use serde::Deserialize;
use std::collections::HashSet;
use std::path::{Path, PathBuf};

/// One case of the plan.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PlannedCase {
    /// Position in the plan: the table's `case_index`.
    pub index: u64,
    /// Position among the design's combinations, duplicates included.
    pub combination: u64,
    pub id: CaseId,
}

/// A case made ready to run.
#[derive(Debug, Clone)]
pub struct PreparedCase {
    /// The case table: the base with the axes' values set.
    pub value: toml::Value,
    /// The resolved case, or the message saying why it does not resolve.
    pub resolved: Result<ResolvedCase, String>,
    /// The parameter columns of its row, user units.
    pub params: Vec<(String, ColumnValue)>,
}

/// The ordered cases of a sweep.
#[derive(Debug, Clone)]
pub struct Plan {
    spec: SweepSpec,
    source: SpecSource,
    spec_sha256: String,
    combinations: u64,
    /// The sampling design's points in the unit cube, row-major over the
    /// continuous axes.
    points: Vec<f64>,
    continuous: Vec<usize>,
    cases: Vec<PlannedCase>,
    columns: Vec<ParamColumn>,
    models: Vec<String>,
    /// The velocity bands the cases list, in plan order, once each.
    velocity_bands: Vec<[f64; 2]>,
    /// How many cases have an acquisition chain.
    acquired_cases: u64,
    series_ids: Option<HashSet<CaseId>>,
    series_id_digits: usize,
    /// The cases that do not resolve, by `case_index`, and why.
    unresolved: Vec<(u64, String)>,
}

/// Combinations resolved in parallel per chunk, merged in order.
const CHUNK: u64 = 4096;

/// What laying out the plan keeps of a resolved combination.
struct Inspected {
    combination: u64,
    id: CaseId,
    model: Option<&'static str>,
    velocity_bands: Vec<[f64; 2]>,
    /// Whether the case has an acquisition chain.
    acquired: bool,
    /// Its parameter columns, when its columns' signature was new to the
    /// plan when its chunk began (`None`: the columns are known).
    params: Option<Vec<(String, ColumnValue)>>,
    /// Its columns' signature, if it resolves.
    signature: Option<u64>,
    error: Option<String>,
}

impl Plan {
    /// Parses the spec, checks it, and lays out every case. Resolving the
    /// cases (to name them) runs on the current rayon pool.
    pub fn build(source: &SpecSource) -> Result<Plan, FieldError> {
        let spec = SweepSpec::parse(source)?;
        let combinations = combination_count(&spec)?;
        check_fields(&spec)?;
        let continuous: Vec<usize> = (0..spec.axes.len())
            .filter(|&i| spec.axes[i].values.count().is_none())
            .collect();
        let samples = spec.design.samples as usize;
        let points = match spec.design.kind {
            DesignKind::Lhs => latin_hypercube(samples, continuous.len(), spec.design.seed),
            DesignKind::Random => random_points(samples, continuous.len(), spec.design.seed),
            DesignKind::Factorial | DesignKind::Zip => Vec::new(),
        };
        let mut plan = Plan {
            spec,
            source: source.clone(),
            spec_sha256: source.sha256(),
            combinations,
            points,
            continuous,
            cases: Vec::new(),
            columns: Vec::new(),
            models: Vec::new(),
            velocity_bands: Vec::new(),
            acquired_cases: 0,
            series_ids: None,
            series_id_digits: MIN_ID_DIGITS,
            unresolved: Vec::new(),
        };
        plan.lay_out();
        plan.series_ids = match plan.check_series_ids()? {
            Some(ids) => Some(ids),
            None => plan.spread_series_ids(),
        };
        plan.series_id_digits = id_digits(plan.cases.iter().map(|c| &c.id));
        Ok(plan)
    }

    /// The plan of the sweep that wrote a table, rebuilt from the spec and
    /// base case texts in its metadata (`path` names the table in errors),
    /// and checked against the table's spec hash. A merge and a report's
    /// re-simulated cases both start here.
    pub fn of_table(path: &Path, metadata: &Metadata) -> Result<Plan, SweepError> {
        let source = SpecSource::of_table(path, metadata)?;
        let plan = Plan::build(&source).map_err(|error| {
            SweepError::Refused(format!(
                "{}: cannot rebuild the sweep's plan from the spec in its metadata: {error}",
                path.display()
            ))
        })?;
        if metadata.get(keys::SPEC_SHA256).map(String::as_str) != Some(plan.spec_sha256()) {
            return Err(SweepError::Refused(format!(
                "{}: its metadata does not match its spec hash",
                path.display()
            )));
        }
        Ok(plan)
    }

    /// [`Plan::build`] on a pool of `threads` threads.
    pub fn build_with_threads(source: &SpecSource, threads: usize) -> Result<Plan, SweepError> {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads.max(1))
            .build()
            .map_err(|e| SweepError::Usage(format!("cannot start {threads} threads: {e}")))?;
        pool.install(|| Plan::build(source))
            .map_err(|error| SweepError::Spec(error.in_file(&source.name)))
    }

    fn lay_out(&mut self) {
        let mut seen: HashSet<CaseId, BuildIdHasher> = HashSet::default();
        let mut columns = ColumnUnion::default();
        // The column signatures whose columns are in `columns`.
        let mut shapes: HashSet<u64> = HashSet::new();
        let mut models: Vec<String> = Vec::new();
        let mut bands: Vec<[f64; 2]> = Vec::new();
        let mut cases = Vec::new();
        let mut start = 0;
        while start < self.combinations {
            let end = (start + CHUNK).min(self.combinations);
            let chunk: Vec<Inspected> = (start..end)
                .into_par_iter()
                .map(|combination| self.inspect(combination, &shapes))
                .collect();
            for Inspected {
                combination,
                id,
                model,
                velocity_bands,
                acquired,
                params,
                signature,
                error,
            } in chunk
            {
                if !seen.insert(id) {
                    continue;
                }
                if let Some(params) = params {
                    columns.add(&params);
                    shapes.extend(signature);
                }
                if let Some(model) = model
                    && !models.iter().any(|m| m == model)
                {
                    models.push(model.to_string());
                }
                for band in velocity_bands {
                    if !bands.contains(&band) {
                        bands.push(band);
                    }
                }
                self.acquired_cases += u64::from(acquired);
                if let Some(error) = error {
                    self.unresolved.push((cases.len() as u64, error));
                }
                cases.push(PlannedCase {
                    index: cases.len() as u64,
                    combination,
                    id,
                });
            }
            start = end;
        }
        cases.shrink_to_fit();
        self.cases = cases;
        self.columns = columns.finish();
        self.models = models;
        self.velocity_bands = bands;
    }

    /// What laying out the plan keeps of a combination; its columns only
    /// when their signature is not among `shapes`.
    fn inspect(&self, combination: u64, shapes: &HashSet<u64>) -> Inspected {
        let resolved = resolve_case_table(self.case_value(combination))
            .unwrap_or_else(|| resolve_case_value(&self.case_value(combination)));
        match resolved {
            Ok(r) => {
                let signature = user_columns_signature(&r.user);
                Inspected {
                    combination,
                    id: CaseId::of_resolved(&r.user),
                    model: Some(r.case.model.name()),
                    acquired: r.case.acquisition.is_some(),
                    params: (!shapes.contains(&signature)).then(|| flatten_user_columns(&r.user)),
                    signature: Some(signature),
                    velocity_bands: r.case.velocity_bands,
                    error: None,
                }
            }
            Err(e) => {
                // Built again: resolving took the first.
                let value = self.case_value(combination);
                Inspected {
                    combination,
                    id: CaseId::of_unresolved(&value),
                    model: None,
                    velocity_bands: Vec::new(),
                    acquired: false,
                    params: Some(unresolved_params(value)),
                    signature: None,
                    error: Some(e.to_string()),
                }
            }
        }
    }

    fn check_series_ids(&self) -> Result<Option<HashSet<CaseId>>, FieldError> {
        let Some(ids) = self.spec.series.as_ref().and_then(|s| s.case_ids.as_ref()) else {
            return Ok(None);
        };
        let known: HashSet<CaseId> = self.cases.iter().map(|c| c.id).collect();
        let mut wanted = HashSet::new();
        for (i, text) in ids.iter().enumerate() {
            let field = format!("series.case_ids[{i}]");
            let id = text
                .parse::<CaseId>()
                .map_err(|m| self.spec.locate(FieldError::new(&field, m)))?;
            if !known.contains(&id) {
                return Err(self.spec.locate(FieldError::new(
                    field,
                    format!("`{text}` is not a case of this plan (see --dry-run)"),
                )));
            }
            wanted.insert(id);
        }
        Ok(Some(wanted))
    }

    /// The cases `[series] every` picks: as many as the multiples of
    /// `every` among the case indices (more when an axis has more values),
    /// chosen so that every value of every discrete axis has a series
    /// ([`spread_selection`]).
    fn spread_series_ids(&self) -> Option<HashSet<CaseId>> {
        let every = self.spec.series.as_ref()?.every;
        let indices: Vec<Vec<Option<usize>>> = self
            .cases
            .iter()
            .map(|c| self.value_indices(c.combination))
            .collect();
        let chosen = spread_selection(&indices, every);
        Some(chosen.into_iter().map(|i| self.cases[i].id).collect())
    }

    pub fn spec(&self) -> &SweepSpec {
        &self.spec
    }

    /// The cases that do not resolve (each becomes a `failed` row), by
    /// `case_index` in plan order, with the reason.
    pub fn unresolved(&self) -> &[(u64, String)] {
        &self.unresolved
    }

    /// Why the base case, with no axis applied, does not resolve, if it
    /// does not.
    pub fn base_error(&self) -> Option<String> {
        resolve_case_value(&self.spec.base)
            .err()
            .map(|e| e.to_string())
    }

    /// Where the time series of a table at `out` go, if the spec asks for
    /// them ([`crate::series_name::series_dir`]).
    pub fn series_dir(&self, out: &Path) -> Option<PathBuf> {
        self.spec
            .series
            .as_ref()
            .map(|s| crate::series_name::series_dir(out, s))
    }

    pub fn source(&self) -> &SpecSource {
        &self.source
    }

    /// sha256 of the spec and base texts ([`SpecSource::sha256`]).
    pub fn spec_sha256(&self) -> &str {
        &self.spec_sha256
    }

    /// Number of cases.
    pub fn len(&self) -> usize {
        self.cases.len()
    }

    pub fn is_empty(&self) -> bool {
        self.cases.is_empty()
    }

    /// Number of combinations of the design, before duplicates are dropped.
    pub fn combinations(&self) -> u64 {
        self.combinations
    }

    pub fn cases(&self) -> &[PlannedCase] {
        &self.cases
    }

    /// The parameter columns: the union over all cases, in the order of
    /// `docs/case-format.md`.
    pub fn columns(&self) -> &[ParamColumn] {
        &self.columns
    }

    /// The velocity bands the cases list (docs/model.md section 9), in
    /// plan order, once each: a table column each.
    /// How many of the cases have an acquisition chain (docs/model.md
    /// section 12).
    pub fn acquired_cases(&self) -> u64 {
        self.acquired_cases
    }

    pub fn velocity_bands(&self) -> &[[f64; 2]] {
        &self.velocity_bands
    }

    /// The models the cases use, in plan order.
    pub fn models(&self) -> &[String] {
        &self.models
    }

    /// The cases of one shard, in plan order.
    pub fn shard_cases(&self, shard: Shard) -> impl Iterator<Item = &PlannedCase> {
        self.cases.iter().filter(move |c| shard.contains(c.index))
    }

    /// Whether the `[series]` option asks for this case's time series.
    pub fn wants_series(&self, case: &PlannedCase) -> bool {
        self.series_ids
            .as_ref()
            .is_some_and(|ids| ids.contains(&case.id))
    }

    /// How many hex digits of its case id a series file name carries
    /// ([`crate::series_name::series_file_name`]): enough to tell every
    /// case of the plan apart.
    pub fn series_id_digits(&self) -> usize {
        self.series_id_digits
    }

    /// The value of every axis for a combination, in axis order.
    pub fn assignment(&self, combination: u64) -> Vec<toml::Value> {
        let axes = &self.spec.axes;
        let mut values: Vec<Option<toml::Value>> = axes
            .iter()
            .zip(self.value_indices(combination))
            .map(|(axis, index)| match (&axis.values, index) {
                (AxisValues::Discrete(list), Some(i)) => Some(list[i].clone()),
                _ => None,
            })
            .collect();
        if matches!(self.spec.design.kind, DesignKind::Lhs | DesignKind::Random) {
            let s = (combination % self.spec.design.samples) as usize;
            let dims = self.continuous.len();
            for (k, &a) in self.continuous.iter().enumerate() {
                let u = self.points[s * dims + k];
                values[a] = axes[a].values.at_fraction(u).map(toml::Value::Float);
            }
        }
        values.into_iter().flatten().collect()
    }

    /// The position of each discrete axis's value in its list for a
    /// combination, in axis order; `None` for a continuous axis.
    fn value_indices(&self, combination: u64) -> Vec<Option<usize>> {
        let axes = &self.spec.axes;
        let discrete = |axis: &crate::spec::Axis| matches!(axis.values, AxisValues::Discrete(_));
        let mut rest = match self.spec.design.kind {
            DesignKind::Zip => {
                return axes
                    .iter()
                    .map(|a| discrete(a).then_some(combination as usize))
                    .collect();
            }
            DesignKind::Factorial => combination,
            DesignKind::Lhs | DesignKind::Random => combination / self.spec.design.samples,
        };
        // Mixed radix over the discrete axes, the last one fastest.
        let mut indices = vec![None; axes.len()];
        for (axis, slot) in axes.iter().zip(indices.iter_mut()).rev() {
            if let AxisValues::Discrete(list) = &axis.values {
                let n = list.len() as u64;
                *slot = Some((rest % n) as usize);
                rest /= n;
            }
        }
        indices
    }

    /// The case table of a combination.
    pub fn case_value(&self, combination: u64) -> toml::Value {
        build_case(&self.spec, &self.assignment(combination))
            .expect("axis paths were checked when the plan was built")
    }

    /// Resolves a case and lays out its parameter columns.
    pub fn prepare(&self, case: &PlannedCase) -> PreparedCase {
        self.prepare_combination(case.combination)
    }

    fn prepare_combination(&self, combination: u64) -> PreparedCase {
        let value = self.case_value(combination);
        match resolve_case_value(&value) {
            Ok(resolved) => PreparedCase {
                params: flatten_user_columns(&resolved.user),
                value,
                resolved: Ok(resolved),
            },
            Err(e) => PreparedCase {
                params: unresolved_params(value.clone()),
                value,
                resolved: Err(e.to_string()),
            },
        }
    }

    /// `path = value` of every axis of a case, for `--dry-run`; a value
    /// that the case does not use (an angle on a ball defect) is shown as
    /// `(dropped)`.
    pub fn describe(&self, case: &PlannedCase) -> Vec<(String, String)> {
        let value = self.case_value(case.combination);
        self.spec
            .axes
            .iter()
            .zip(self.assignment(case.combination))
            .map(|(axis, v)| {
                let shown = match axis.path.get(&value) {
                    Some(_) => v.to_string(),
                    None => "(dropped)".to_string(),
                };
                (axis.path.to_string(), shown)
            })
            .collect()
    }
}

/// The parameter columns of a case that does not resolve: the fields as
/// given, which still identify the row.
fn unresolved_params(value: toml::Value) -> Vec<(String, ColumnValue)> {
    let mut params = CaseFile::deserialize(value)
        .map(|file| flatten_user_columns(&file))
        .unwrap_or_default();
    params.retain(|(name, v)| !(name == "model" && v == &ColumnValue::Str(String::new())));
    params
}

/// The positions of the cases `every` picks, sorted. `indices[i]` holds,
/// for case `i`, the value index of each discrete axis (`None`:
/// continuous). First, greedily, the case (the earliest of the best) that
/// gives a series to the most axis values still without one, until every
/// value of every axis present has one; then the cases at multiples of
/// `every`, in order, until as many are chosen as there are such
/// multiples. Deterministic: the same plan picks the same cases.
pub(crate) fn spread_selection(indices: &[Vec<Option<usize>>], every: u64) -> Vec<usize> {
    let n = indices.len();
    let every = every.max(1) as usize;
    if every == 1 {
        return (0..n).collect();
    }
    let target = n.div_ceil(every);
    let mut chosen = vec![false; n];
    let mut count = 0;
    // uncovered[axis][value]: no chosen case has that value yet.
    let mut uncovered: Vec<Vec<bool>> = Vec::new();
    for case in indices {
        uncovered.resize(uncovered.len().max(case.len()), Vec::new());
        for (axis, v) in case.iter().enumerate() {
            if let Some(v) = *v {
                let values = &mut uncovered[axis];
                values.resize(values.len().max(v + 1), false);
                values[v] = true;
            }
        }
    }
    let gain = |case: &[Option<usize>], uncovered: &[Vec<bool>]| {
        case.iter()
            .enumerate()
            .filter(|(axis, v)| v.is_some_and(|v| uncovered[*axis][v]))
            .count()
    };
    loop {
        // The earliest case of the largest gain.
        let best = (0..n)
            .into_par_iter()
            .filter(|&i| !chosen[i])
            .map(|i| (gain(&indices[i], &uncovered), std::cmp::Reverse(i)))
            .max();
        let Some((_, std::cmp::Reverse(i))) = best.filter(|(g, _)| *g > 0) else {
            break;
        };
        chosen[i] = true;
        count += 1;
        for (axis, v) in indices[i].iter().enumerate() {
            if let Some(v) = *v {
                uncovered[axis][v] = false;
            }
        }
    }
    for i in (0..n).step_by(every) {
        if count >= target {
            break;
        }
        if !chosen[i] {
            chosen[i] = true;
            count += 1;
        }
    }
    (0..n).filter(|&i| chosen[i]).collect()
}

/// The number of combinations of a spec's design (duplicates included),
/// refused over its cap: what [`Plan::build`] checks before any work.
pub fn combination_count(spec: &SweepSpec) -> Result<u64, FieldError> {
    let lengths: Vec<u64> = spec
        .axes
        .iter()
        .filter_map(|a| a.values.count().map(|n| n as u64))
        .collect();
    let mut factors: Vec<u64> = match spec.design.kind {
        DesignKind::Zip => lengths.first().copied().into_iter().collect(),
        DesignKind::Factorial => lengths,
        DesignKind::Lhs | DesignKind::Random => {
            let mut f = lengths;
            f.push(spec.design.samples);
            f
        }
    };
    if factors.is_empty() {
        factors.push(1);
    }
    let count = factors.iter().try_fold(1u64, |acc, &n| acc.checked_mul(n));
    let shown = factors
        .iter()
        .map(|n| n.to_string())
        .collect::<Vec<_>>()
        .join(" x ");
    let over = match count {
        Some(n) if n <= spec.max_cases => return Ok(n),
        Some(n) => format!("the plan has {n} cases ({shown})"),
        None => format!("the plan has more than 2^64 cases ({shown})"),
    };
    let (field, hint) = if spec.max_cases_given {
        ("max_cases", "raise max_cases to allow it")
    } else {
        ("axes", "set max_cases to allow it")
    };
    Err(spec.locate(FieldError::new(
        field,
        format!(
            "{over}, more than the cap of {} cases; {hint}",
            spec.max_cases
        ),
    )))
}

#[cfg(test)]
mod tests {
    use super::spread_selection;

    /// Cases of a 2 x 5 factorial, the second axis fastest.
    fn grid() -> Vec<Vec<Option<usize>>> {
        (0..10).map(|i| vec![Some(i / 5), Some(i % 5)]).collect()
    }

    #[test]
    fn an_axis_with_more_values_than_the_count_gets_one_series_each() {
        // every = 10 asks for one case; the second axis needs five.
        let chosen = spread_selection(&grid(), 10);
        assert_eq!(chosen, [0, 2, 3, 4, 6]);
        assert_eq!(spread_selection(&grid(), 1), (0..10).collect::<Vec<_>>());
    }

    #[test]
    fn continuous_axes_are_spread_by_the_multiples() {
        let cases: Vec<Vec<Option<usize>>> = (0..9).map(|_| vec![None]).collect();
        assert_eq!(spread_selection(&cases, 3), [0, 3, 6]);
    }
}
