//! `file`: timed waypoints from a CSV file, joined by an interpolating quintic spline.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use crate::control::reference::{RefPoint, Reference};
use crate::control::Field::{File, Loop, TrajectoryKind};
use crate::control::Invalid;

/// The header a waypoint file must start with (s, m, m, m; altitude = −down).
pub const HEADER: &str = "time,north,east,altitude";
/// Most data rows accepted (a 1 s file of 5000 rows is 83 min of flight); bounds the FMU
/// state, which carries the spline.
pub const MAX_ROWS: usize = 5000;
/// Largest waypoint file read, bytes: the limit for every file a parameter names.
pub const MAX_FILE_BYTES: u64 = crate::param_file::MAX_PARAMETER_FILE_BYTES;
/// With `trajectory.loop`, how far the last row may be from the first, m.
pub const LOOP_CLOSURE: f64 = 1e-3;
/// Largest |north| and |east| of a row, m (the range of `trajectory.centerNorth`/`centerEast`).
pub const MAX_HORIZONTAL: f64 = 1e7;
/// Largest |altitude| of a row, m (the range of `trajectory.altitude`).
pub const MAX_ALTITUDE: f64 = 1e5;
/// Largest |time| of a row, s (about 32 years).
pub const MAX_TIME: f64 = 1e9;
/// Least time between consecutive rows, s (1 µs: far below any real waypoint spacing, so the
/// rounding of a file written in ms never meets it).
///
/// Why bounds at all: finite numbers alone do not make a finite spline. Fuzzing found rows
/// 1e306 m apart whose knots were finite but whose values between them overflowed to NaN.
/// Within these bounds the spline and its derivatives stay finite (`fuzz.rs` checks it with
/// rows at the bounds and 1.5 µs apart).
pub const MIN_SPACING: f64 = 1e-6;

/// Why a row is outside the bounds above (None when it is inside).
fn out_of_bounds(row: &[f64; 4]) -> Option<String> {
    // The columns of the header, in its order.
    let limits = [
        (MAX_TIME, "s"),
        (MAX_HORIZONTAL, "m"),
        (MAX_HORIZONTAL, "m"),
        (MAX_ALTITUDE, "m"),
    ];
    row.iter()
        .zip(HEADER.split(',').zip(limits))
        .find(|(x, (_, (limit, _)))| x.abs() > *limit)
        .map(|(x, (name, (limit, unit)))| {
            format!("{name} = {x:e} is outside [-{limit:e}, {limit:e}] {unit}")
        })
}

/// Why a row at time `t` cannot follow one at `last` (None when it can): times increase
/// strictly, by at least [`MIN_SPACING`].
fn spacing_problem(last: f64, t: f64) -> Option<String> {
    if t <= last {
        Some(format!(
            "time {t} s is not after {last} s: times must increase strictly"
        ))
    } else if t - last < MIN_SPACING {
        Some(format!(
            "time {t} s is only {:e} s after {last} s: rows must be at least {MIN_SPACING} s \
             apart",
            t - last
        ))
    } else {
        None
    }
}

/// One knot of the spline: time, and η, η', η'' there (NED).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Knot {
    pub t: f64,
    pub p: [f64; 3],
    pub v: [f64; 3],
    pub a: [f64; 3],
}

/// Timed waypoints joined by the C⁴ quintic spline that interpolates them.
///
/// Why this spline: the law needs η_d, η_d', η_d'' and η_d''' (eq. (4), α̂₃' of eq. (7)), so the
/// curve must have bounded derivatives to third order and should keep η_d''' continuous (a
/// cubic spline's η''' jumps at every waypoint, which shows up as a step in the roll-rate
/// command). On each interval [t_i, t_{i+1}] η_d is the quintic with η, η', η'' of its ends
/// (Hermite form); the knot values η'_i, η''_i are the unique ones that make η''' and η''''
/// continuous at every interior waypoint — a block-tridiagonal linear system (2 × 2 blocks per
/// coordinate) solved once when the file is read. The spline passes exactly through every
/// point, its curvature and η''' are continuous, and between the points it is the smoothest
/// such quintic.
///
/// Ends: η'' = η''' = 0 at the first and last rows, so that before the first row and after the
/// last the trajectory continues as the straight line at the end velocity, joined C³. With
/// `loop`, the last row must return to the first point (within [`LOOP_CLOSURE`]); the
/// waypoints then repeat with period T = t_last − t_first and the spline is periodic (C⁴ across
/// the join: it is solved over enough repeated laps either side that the end conditions'
/// influence, which decays by a factor ≈ 0.43 per waypoint, is below rounding).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Waypoints {
    /// The file as named by `trajectory.file`, for messages.
    pub name: String,
    /// Repeat with period t_last − t_first.
    pub looped: bool,
    /// Shared, so that cloning the controller (every step, for rollback) allocates nothing.
    #[serde(with = "shared_knots")]
    knots: Arc<[Knot]>,
}

impl Waypoints {
    /// Reads `name` (looked up as [`resolve`] says) and builds the spline.
    pub fn load(name: &str, resources: Option<&Path>, looped: bool) -> Result<Self, Invalid> {
        let path = resolve(name, resources)?;
        let text = read_text(&path)?;
        let shown = path.display().to_string();
        let rows = parse(&text, &shown)?;
        Self::from_rows(&rows, looped, &shown)
    }

    /// The spline through `rows` = (t, north, east, altitude); `what` names them in messages.
    pub fn from_rows(rows: &[[f64; 4]], looped: bool, what: &str) -> Result<Self, Invalid> {
        let need = if looped { 3 } else { 2 };
        if rows.len() < need {
            let e = Invalid::new(
                File,
                format!(
                    " {what}: {} data row{}; at least {need} are needed",
                    rows.len(),
                    if rows.len() == 1 { "" } else { "s" },
                ),
            );
            return Err(if looped {
                e.text(" with ")
                    .field(Loop)
                    .text(" = true (the last returns to the first)")
            } else {
                e
            });
        }
        for (i, row) in rows.iter().enumerate() {
            let problem = if row.iter().any(|x| !x.is_finite()) {
                Some("a value is not finite".to_string())
            } else {
                out_of_bounds(row).or_else(|| {
                    i.checked_sub(1)
                        .and_then(|j| spacing_problem(rows[j][0], row[0]))
                })
            };
            if let Some(problem) = problem {
                return Err(Invalid::new(
                    File,
                    format!(" {what}: data row {}: {problem}", i + 1),
                ));
            }
        }
        let points: Vec<(f64, Vector3<f64>)> = rows
            .iter()
            .map(|r| (r[0], Vector3::new(r[1], r[2], -r[3])))
            .collect();
        if looped {
            let gap = (points[points.len() - 1].1 - points[0].1).norm();
            if gap > LOOP_CLOSURE {
                return Err(Invalid::new(File, format!(" {what}: with "))
                    .field(Loop)
                    .text(format!(
                        " = true the last row must return to the first point, but it is \
                         {gap:.3} m away from it"
                    )));
            }
        }
        let knots = if looped {
            periodic_spline(&points)
        } else {
            spline(&points)
        };
        if knots
            .iter()
            .any(|k| k.p.iter().chain(&k.v).chain(&k.a).any(|x| !x.is_finite()))
        {
            return Err(Invalid::new(
                File,
                format!(
                    " {what}: the spline through the points is not finite (times too close \
                     together for the distances?)"
                ),
            ));
        }
        Ok(Waypoints {
            name: what.to_string(),
            looped,
            knots: knots.into(),
        })
    }

    /// First and last waypoint time, s.
    pub fn span(&self) -> (f64, f64) {
        (self.knots[0].t, self.knots[self.knots.len() - 1].t)
    }

    /// The knots (times, positions and the spline's η', η'' there).
    pub fn knots(&self) -> &[Knot] {
        &self.knots
    }

    /// Checks a spline that did not come from [`Self::load`] (a deserialized FMU state).
    pub fn validate(&self) -> Result<(), Invalid> {
        // The bounds of a file's rows too: a restored state is no more trusted than a file.
        let ok = self.knots.len() >= 2
            && self
                .knots
                .windows(2)
                .all(|w| spacing_problem(w[0].t, w[1].t).is_none())
            && self.knots.iter().all(|k| {
                k.t.is_finite()
                    && k.p.iter().chain(&k.v).chain(&k.a).all(|x| x.is_finite())
                    && out_of_bounds(&[k.t, k.p[0], k.p[1], -k.p[2]]).is_none()
            });
        if ok {
            Ok(())
        } else {
            Err(Invalid::new(
                File,
                format!(" {}: the waypoint spline is not valid", self.name),
            ))
        }
    }
}

/// Serialized as a plain sequence (serde's `Arc` support needs its `rc` feature).
mod shared_knots {
    use super::Knot;
    use serde::{Deserialize, Deserializer, Serialize, Serializer};
    use std::sync::Arc;

    pub fn serialize<S: Serializer>(knots: &Arc<[Knot]>, s: S) -> Result<S::Ok, S::Error> {
        knots.as_ref().serialize(s)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Arc<[Knot]>, D::Error> {
        Vec::<Knot>::deserialize(d).map(Into::into)
    }
}

/// Where `trajectory.file` = `name` is read from: a `file:` URI names its file; an absolute path
/// is taken as it is; a relative path is looked up in the FMU's `resources/` folder first,
/// then in the working directory ([`crate::param_file::resolve`]).
pub fn resolve(name: &str, resources: Option<&Path>) -> Result<PathBuf, Invalid> {
    if name.trim().is_empty() {
        return Err(Invalid::new(File, " is empty: with ")
            .field(TrajectoryKind)
            .text(format!(
                " = \"file\" it must name a CSV file (header {HEADER})"
            )));
    }
    crate::param_file::resolve(File, name, resources)
}

/// The file's text, read with the bounds of every parameter file ([`crate::param_file`]):
/// a regular file only, opened without blocking, at most [`MAX_FILE_BYTES`].
fn read_text(path: &Path) -> Result<String, Invalid> {
    crate::param_file::read_text(File, path, MAX_FILE_BYTES)
}

/// The data rows of a waypoint CSV, every problem named with its line: header, column count,
/// numbers, finiteness, strictly increasing time, row count. Blank lines are skipped.
pub fn parse(text: &str, shown: &str) -> Result<Vec<[f64; 4]>, Invalid> {
    let at = |line: usize, problem: String| {
        Invalid::new(File, format!(" {shown}: line {line}: {problem}"))
    };
    let mut lines = text
        .strip_prefix('\u{feff}')
        .unwrap_or(text)
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim()))
        .filter(|(_, l)| !l.is_empty());
    let Some((n, header)) = lines.next() else {
        return Err(Invalid::new(
            File,
            format!(" {shown}: is empty; expected the header {HEADER} and at least 2 rows"),
        ));
    };
    let fields: Vec<&str> = header.split(',').map(str::trim).collect();
    if fields != HEADER.split(',').collect::<Vec<_>>() {
        return Err(at(
            n,
            format!("the header is {header:?}, expected {HEADER:?}"),
        ));
    }
    let names: Vec<&str> = HEADER.split(',').collect();
    let mut rows: Vec<[f64; 4]> = Vec::new();
    let mut previous_line = 0;
    for (n, line) in lines {
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        if fields.len() != 4 {
            return Err(at(
                n,
                format!(
                    "{} value{}, expected 4 ({HEADER})",
                    fields.len(),
                    if fields.len() == 1 { "" } else { "s" }
                ),
            ));
        }
        let mut row = [0.0; 4];
        for (k, text) in fields.iter().enumerate() {
            let x: f64 = text
                .parse()
                .map_err(|_| at(n, format!("{} = {text:?} is not a number", names[k])))?;
            if !x.is_finite() {
                return Err(at(n, format!("{} = {text} is not finite", names[k])));
            }
            row[k] = x;
        }
        if let Some(problem) = out_of_bounds(&row) {
            return Err(at(n, problem));
        }
        if let Some(last) = rows.last() {
            if row[0] <= last[0] {
                return Err(at(
                    n,
                    format!(
                        "time {} s is not after {} s (line {previous_line}): times must \
                         increase strictly",
                        row[0], last[0]
                    ),
                ));
            }
            if let Some(problem) = spacing_problem(last[0], row[0]) {
                return Err(at(n, format!("{problem} (line {previous_line})")));
            }
        }
        if rows.len() == MAX_ROWS {
            return Err(at(n, format!("more than {MAX_ROWS} data rows")));
        }
        rows.push(row);
        previous_line = n;
    }
    if rows.len() < 2 {
        return Err(Invalid::new(
            File,
            format!(
                " {shown}: {} data row{}; at least 2 are needed",
                rows.len(),
                if rows.len() == 1 { "" } else { "s" }
            ),
        ));
    }
    Ok(rows)
}

/// A linear form in the knot unknowns (v0, a0, v1, a1) of one interval, plus a constant.
type Form = [f64; 5];

fn combine(terms: &[(f64, &Form)]) -> Form {
    let mut out = [0.0; 5];
    for (c, f) in terms {
        for k in 0..5 {
            out[k] += c * f[k];
        }
    }
    out
}

/// c3, c4, c5 of the Hermite quintic on an interval of length h from p0 to p1 (in u = τ/h), as
/// forms in (v0, a0, v1, a1): with A = p1 − p0 − v0 h − a0 h²/2, B = (v1 − v0) h − a0 h²,
/// C = (a1 − a0) h², c3 = 10A − 4B + C/2, c4 = −15A + 7B − C, c5 = 6A − 3B + C/2.
fn high_coefficients(h: f64, p0: f64, p1: f64) -> [Form; 3] {
    let a: Form = [-h, -0.5 * h * h, 0.0, 0.0, p1 - p0];
    let b: Form = [-h, -h * h, h, 0.0, 0.0];
    let c: Form = [0.0, -h * h, 0.0, h * h, 0.0];
    [
        combine(&[(10.0, &a), (-4.0, &b), (0.5, &c)]),
        combine(&[(-15.0, &a), (7.0, &b), (-1.0, &c)]),
        combine(&[(6.0, &a), (-3.0, &b), (0.5, &c)]),
    ]
}

/// η''' and η'''' at the start (u = 0) and end (u = 1) of an interval, as forms.
fn end_derivatives(h: f64, p0: f64, p1: f64) -> ([Form; 2], [Form; 2]) {
    let [c3, c4, c5] = high_coefficients(h, p0, p1);
    let (h3, h4) = (h * h * h, h * h * h * h);
    let start = [combine(&[(6.0 / h3, &c3)]), combine(&[(24.0 / h4, &c4)])];
    let end = [
        combine(&[(6.0 / h3, &c3), (24.0 / h3, &c4), (60.0 / h3, &c5)]),
        combine(&[(24.0 / h4, &c4), (120.0 / h4, &c5)]),
    ];
    (start, end)
}

type M2 = [[f64; 2]; 2];

fn inv2(m: &M2) -> M2 {
    let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
    [
        [m[1][1] / det, -m[0][1] / det],
        [-m[1][0] / det, m[0][0] / det],
    ]
}

fn mul2(a: &M2, b: &M2) -> M2 {
    let mut out = [[0.0; 2]; 2];
    for i in 0..2 {
        for j in 0..2 {
            out[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j];
        }
    }
    out
}

fn mulv(a: &M2, x: [f64; 2]) -> [f64; 2] {
    [
        a[0][0] * x[0] + a[0][1] * x[1],
        a[1][0] * x[0] + a[1][1] * x[1],
    ]
}

/// (v_i, a_i) of the C⁴ quintic through (t_i, y_i) with y'' = y''' = 0 at both ends.
fn solve_1d(t: &[f64], y: &[f64]) -> Vec<[f64; 2]> {
    let n = t.len();
    // Block rows: lower[i] x_{i-1} + diag[i] x_i + upper[i] x_{i+1} = rhs[i].
    let mut lower = vec![[[0.0; 2]; 2]; n];
    let mut diag = vec![[[0.0; 2]; 2]; n];
    let mut upper = vec![[[0.0; 2]; 2]; n];
    let mut rhs = vec![[0.0; 2]; n];
    let first = end_derivatives(t[1] - t[0], y[0], y[1]).0[0];
    diag[0] = [[0.0, 1.0], [first[0], first[1]]];
    upper[0] = [[0.0, 0.0], [first[2], first[3]]];
    rhs[0] = [0.0, -first[4]];
    for i in 1..n - 1 {
        let (_, left_end) = end_derivatives(t[i] - t[i - 1], y[i - 1], y[i]);
        let (right_start, _) = end_derivatives(t[i + 1] - t[i], y[i], y[i + 1]);
        for r in 0..2 {
            let (l, s) = (&left_end[r], &right_start[r]);
            lower[i][r] = [l[0], l[1]];
            diag[i][r] = [l[2] - s[0], l[3] - s[1]];
            upper[i][r] = [-s[2], -s[3]];
            rhs[i][r] = s[4] - l[4];
        }
    }
    let last = end_derivatives(t[n - 1] - t[n - 2], y[n - 2], y[n - 1]).1[0];
    lower[n - 1] = [[0.0, 0.0], [last[0], last[1]]];
    diag[n - 1] = [[0.0, 1.0], [last[2], last[3]]];
    rhs[n - 1] = [0.0, -last[4]];
    // Block Thomas elimination.
    for i in 1..n {
        let m = mul2(&lower[i], &inv2(&diag[i - 1]));
        let mu = mul2(&m, &upper[i - 1]);
        let mr = mulv(&m, rhs[i - 1]);
        for r in 0..2 {
            for c in 0..2 {
                diag[i][r][c] -= mu[r][c];
            }
            rhs[i][r] -= mr[r];
        }
    }
    let mut x = vec![[0.0; 2]; n];
    x[n - 1] = mulv(&inv2(&diag[n - 1]), rhs[n - 1]);
    for i in (0..n - 1).rev() {
        let ux = mulv(&upper[i], x[i + 1]);
        x[i] = mulv(&inv2(&diag[i]), [rhs[i][0] - ux[0], rhs[i][1] - ux[1]]);
    }
    x
}

fn knots_from(
    points: &[(f64, Vector3<f64>)],
    solved: [Vec<[f64; 2]>; 3],
    offset: usize,
) -> Vec<Knot> {
    points
        .iter()
        .enumerate()
        .map(|(i, (t, p))| Knot {
            t: *t,
            p: [p.x, p.y, p.z],
            v: [0, 1, 2].map(|c| solved[c][offset + i][0]),
            a: [0, 1, 2].map(|c| solved[c][offset + i][1]),
        })
        .collect()
}

fn spline(points: &[(f64, Vector3<f64>)]) -> Vec<Knot> {
    let t: Vec<f64> = points.iter().map(|p| p.0).collect();
    let solved = [0, 1, 2].map(|c| {
        let y: Vec<f64> = points.iter().map(|p| p.1[c]).collect();
        solve_1d(&t, &y)
    });
    knots_from(points, solved, 0)
}

/// The periodic spline, solved on `laps` repetitions either side (see [`Waypoints`]).
fn periodic_spline(points: &[(f64, Vector3<f64>)]) -> Vec<Knot> {
    let n = points.len();
    let period = points[n - 1].0 - points[0].0;
    let laps = 60usize.div_ceil(n - 1);
    let mut t = Vec::new();
    let mut y: [Vec<f64>; 3] = Default::default();
    for lap in -(laps as i64)..=(laps as i64) {
        for (i, (ti, p)) in points.iter().enumerate() {
            if i == n - 1 && lap != laps as i64 {
                continue; // the closing point is the next lap's first
            }
            t.push(ti + lap as f64 * period);
            for c in 0..3 {
                y[c].push(p[c]);
            }
        }
    }
    let solved = [0, 1, 2].map(|c| solve_1d(&t, &y[c]));
    let mut knots = knots_from(points, solved, laps * (n - 1));
    // The closing point carries exactly the first point's state.
    let first = knots[0];
    let last = knots.last_mut().expect("n >= 3");
    last.p = first.p;
    last.v = first.v;
    last.a = first.a;
    knots
}

impl Reference for Waypoints {
    fn at(&self, t: f64) -> RefPoint {
        let k = &self.knots;
        let (t0, t1) = self.span();
        let line = |knot: &Knot, dt: f64| RefPoint {
            position: Vector3::from(knot.p) + Vector3::from(knot.v) * dt,
            velocity: Vector3::from(knot.v),
            acceleration: Vector3::zeros(),
            jerk: Vector3::zeros(),
        };
        let t = if self.looped {
            t0 + (t - t0).rem_euclid(t1 - t0)
        } else if t <= t0 {
            return line(&k[0], t - t0);
        } else if t >= t1 {
            return line(&k[k.len() - 1], t - t1);
        } else {
            t
        };
        let i = k.partition_point(|knot| knot.t <= t).clamp(1, k.len() - 1) - 1;
        let (a, b) = (&k[i], &k[i + 1]);
        let h = b.t - a.t;
        let u = (t - a.t) / h;
        let mut out = RefPoint::default();
        for c in 0..3 {
            let [c3, c4, c5] = high_coefficients(h, a.p[c], b.p[c]);
            let x = [a.v[c], a.a[c], b.v[c], b.a[c]];
            let eval = |f: &Form| f[0] * x[0] + f[1] * x[1] + f[2] * x[2] + f[3] * x[3] + f[4];
            let co = [
                a.p[c],
                a.v[c] * h,
                0.5 * a.a[c] * h * h,
                eval(&c3),
                eval(&c4),
                eval(&c5),
            ];
            let p = co[0] + u * (co[1] + u * (co[2] + u * (co[3] + u * (co[4] + u * co[5]))));
            let d1 =
                co[1] + u * (2.0 * co[2] + u * (3.0 * co[3] + u * (4.0 * co[4] + u * 5.0 * co[5])));
            let d2 = 2.0 * co[2] + u * (6.0 * co[3] + u * (12.0 * co[4] + u * 20.0 * co[5]));
            let d3 = 6.0 * co[3] + u * (24.0 * co[4] + u * 60.0 * co[5]);
            out.position[c] = p;
            out.velocity[c] = d1 / h;
            out.acceleration[c] = d2 / (h * h);
            out.jerk[c] = d3 / (h * h * h);
        }
        out
    }
}

#[cfg(test)]
mod bounds_tests {
    use super::*;
    use crate::test_names::Named;

    #[test]
    fn a_restored_spline_is_held_to_the_bounds_of_a_file() {
        let rows = [[0.0, 0.0, 0.0, 100.0], [10.0, 150.0, 0.0, 100.0]];
        let good = Waypoints::from_rows(&rows, false, "f.csv").unwrap();
        assert!(good.validate().is_ok());
        let with = |edit: fn(&mut Knot)| {
            let mut knots = good.knots().to_vec();
            edit(&mut knots[1]);
            Waypoints {
                knots: knots.into(),
                ..good.clone()
            }
        };
        // Finite, but beyond what a file may hold: refused like a file would be.
        assert!(with(|k| k.p[0] = 1e306).validate().is_err());
        assert!(with(|k| k.p[2] = -2e5).validate().is_err());
        assert!(with(|k| k.t = 1e-9).validate().is_err());
        assert!(with(|k| k.t = 2e9).validate().is_err());
        // A file with the same rows is refused with the row and the bound.
        let e = Waypoints::from_rows(&[rows[0], [10.0, 1e306, 0.0, 100.0]], false, "f.csv")
            .unwrap_err()
            .n();
        assert!(
            e.contains("data row 2: north = 1e306 is outside [-1e7, 1e7] m"),
            "{e}"
        );
        let e = parse(
            "time,north,east,altitude\n0,0,0,100\n0.0000001,1,0,100\n",
            "f.csv",
        )
        .unwrap_err()
        .n();
        assert!(
            e.contains("line 3: time 0.0000001 s is only 1e-7 s after 0 s"),
            "{e}"
        );
    }
}
