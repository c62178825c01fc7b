//! The sweep's table: the columns, a point's fields, the CSV text.

use crate::io::csv::push_f64;
use crate::jobs::sweep::{Point, SweepSpec, Times};
use crate::math::consts::NJ;

/// One field of the table.
#[derive(Clone, Debug, PartialEq)]
pub enum Cell {
    /// A number (NaN: empty).
    Num(f64),
    /// `true` or `false`.
    Bool(bool),
    /// Text (quoted in the CSV when it holds a comma, a quote or a line break).
    Text(String),
}

/// Which optional columns a sweep's table has.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Columns {
    /// The motors' figures (a sweep with drives).
    pub drives: bool,
    /// The shortest reducer life (drives with reducer data).
    pub reducers: bool,
    /// `min_time` (a sweep of `--time min`).
    pub min: bool,
}

impl Columns {
    /// The columns of the sweep `spec`.
    pub fn of(spec: &SweepSpec) -> Columns {
        Columns {
            drives: spec.drives.is_some(),
            reducers: spec.drives.is_some_and(|d| d.reducer.iter().any(|r| r.is_given())),
            min: spec.time == Times::Min,
        }
    }
}

/// The column names of a table with `columns`.
pub fn header(columns: Columns) -> Vec<String> {
    let Columns { drives, reducers, min } = columns;
    let mut h: Vec<String> = ["mass", "height", "time", "feasible", "binding"].map(String::from).into();
    let six = |h: &mut Vec<String>, name: &str| h.extend((1..=NJ).map(|i| format!("{name}{i}")));
    for name in ["peak_tau", "rms_tau", "speed_use"] {
        six(&mut h, name);
    }
    h.push("range_margin_deg".into());
    if drives {
        for name in ["peak_tau_motor", "rms_tau_motor", "peak_speed_motor_rpm"] {
            six(&mut h, name);
        }
    }
    if reducers {
        h.extend(["min_reducer_life_h", "min_reducer_life_joint"].map(String::from));
    }
    if min {
        h.push("min_time".into());
    }
    h.push("reason".into());
    h
}

impl Point {
    /// The row's fields in the order of [`header`].
    pub fn cells(&self, columns: Columns) -> Vec<Cell> {
        let Columns { drives, reducers, min } = columns;
        let nan = [f64::NAN; NJ];
        let f = self.figures.as_ref();
        let mut c = vec![
            Cell::Num(self.mass),
            Cell::Num(self.height),
            Cell::Num(self.time),
            Cell::Bool(self.feasible),
            Cell::Text(self.binding.clone()),
        ];
        let six = |c: &mut Vec<Cell>, v: &[f64; NJ]| c.extend(v.iter().map(|&x| Cell::Num(x)));
        six(&mut c, f.map_or(&nan, |f| &f.peak_tau));
        six(&mut c, f.map_or(&nan, |f| &f.rms_tau));
        six(&mut c, f.map_or(&nan, |f| &f.speed_use));
        c.push(Cell::Num(f.map_or(f64::NAN, |f| f.range_margin_deg)));
        if drives {
            let m = f.and_then(|f| f.motors);
            for k in 0..3 {
                six(&mut c, m.as_ref().map_or(&nan, |m| &m[k]));
            }
        }
        if reducers {
            let life = f.and_then(|f| f.min_reducer_life);
            c.push(Cell::Num(life.map_or(f64::NAN, |l| l.0)));
            c.push(Cell::Num(life.map_or(f64::NAN, |l| l.1 as f64)));
        }
        if min {
            c.push(Cell::Num(self.min_time));
        }
        c.push(Cell::Text(self.reason.clone()));
        c
    }
}

/// The CSV text of `rows` ([`header`], then one line per row; numbers as in `lift.csv`,
/// the shortest decimal that reads back to the same f64).
pub fn to_csv_string(rows: &[Point], columns: Columns) -> String {
    let mut s = header(columns).join(",");
    s.push('\n');
    for row in rows {
        for (k, cell) in row.cells(columns).into_iter().enumerate() {
            if k > 0 {
                s.push(',');
            }
            match cell {
                Cell::Num(x) if x.is_nan() => {}
                Cell::Num(x) => push_f64(&mut s, x),
                Cell::Bool(b) => s.push_str(if b { "true" } else { "false" }),
                Cell::Text(t) if t.contains([',', '"', '\n', '\r']) => {
                    s.push('"');
                    s.push_str(&t.replace('"', "\"\""));
                    s.push('"');
                }
                Cell::Text(t) => s.push_str(&t),
            }
        }
        s.push('\n');
    }
    s
}
