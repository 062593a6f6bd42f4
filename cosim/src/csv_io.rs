//! CSV files in the FMI Cross-Check's form: a header `"time","<name>",...`, one row per time, comma
//! separated, numbers as plain decimals (Booleans 0/1, Enumerations by value), Strings quoted
//! where they need it. [`InputTable`] reads an `_in.csv` and gives the value of each column at
//! any time, as FMPy's `Input` does: Reals linearly interpolated, other types held from the
//! last row at or before the time.

use std::path::Path;

use crate::error::RunError;

/// An input file: column names (without `time`), the times and one column of values per name.
#[derive(Debug, Clone, PartialEq)]
pub struct InputTable {
    pub names: Vec<String>,
    pub time: Vec<f64>,
    /// The numbers of each column (NaN in a text column).
    pub columns: Vec<Vec<f64>>,
    /// The fields of the text columns as written (empty for a numeric column).
    pub text: Vec<Vec<String>>,
}

/// One CSV field as a number: a decimal, or `true`/`false` for a Boolean.
fn number(field: &str) -> Option<f64> {
    match field.trim() {
        "true" => Some(1.0),
        "false" => Some(0.0),
        other => other.parse::<f64>().ok(),
    }
}

impl InputTable {
    /// Reads `path`; the first column must be `time` and increase (equal times are allowed:
    /// a step in the input, as the cross-check rules allow).
    pub fn read(path: &Path) -> Result<InputTable, RunError> {
        InputTable::read_with_text(path, &|_| false)
    }

    /// [`InputTable::read`], keeping the columns for which `is_text(name)` holds as text (a
    /// String input, an Enumeration given by item names) instead of requiring numbers.
    pub fn read_with_text(
        path: &Path,
        is_text: &dyn Fn(&str) -> bool,
    ) -> Result<InputTable, RunError> {
        let bad =
            |message: String| RunError::Scenario { file: path.display().to_string(), message };
        let mut reader = csv::ReaderBuilder::new()
            .trim(csv::Trim::All)
            .from_path(path)
            .map_err(|e| bad(e.to_string()))?;
        let header = reader.headers().map_err(|e| bad(e.to_string()))?.clone();
        if header.get(0) != Some("time") {
            return Err(bad(format!(
                "the first column is {:?}, not \"time\"",
                header.get(0).unwrap_or_default()
            )));
        }
        let names: Vec<String> = header.iter().skip(1).map(str::to_string).collect();
        let text_column: Vec<bool> = names.iter().map(|n| is_text(n)).collect();
        let mut table = InputTable {
            names,
            time: Vec::new(),
            columns: vec![Vec::new(); header.len() - 1],
            text: vec![Vec::new(); header.len() - 1],
        };
        for (i, record) in reader.records().enumerate() {
            let line = i + 2;
            let record = record.map_err(|e| bad(format!("line {line}: {e}")))?;
            let mut values = record.iter().map(|f| (f, number(f)));
            let t = match values.next() {
                Some((_, Some(t))) if t.is_finite() => t,
                Some((f, _)) => {
                    return Err(bad(format!("line {line}: time {f:?} is not a number")))
                }
                None => continue,
            };
            if table.time.last().is_some_and(|&last| t < last) {
                return Err(bad(format!("line {line}: time {t} is before the previous row's")));
            }
            table.time.push(t);
            for (c, (field, value)) in values.enumerate() {
                if text_column[c] {
                    table.text[c].push(field.to_string());
                    table.columns[c].push(value.unwrap_or(f64::NAN));
                    continue;
                }
                let value = value.ok_or_else(|| {
                    bad(format!("line {line}: {}: {field:?} is not a number", table.names[c]))
                })?;
                table.columns[c].push(value);
            }
        }
        if table.time.is_empty() {
            return Err(bad("no rows".into()));
        }
        Ok(table)
    }

    /// Column `c` at time `t`: linear between the rows around `t` when `interpolate`, else the
    /// value of the last row at or before `t`; before the first row its value, after the last
    /// the last value. At a time given twice (a step), the later row.
    pub fn value(&self, c: usize, t: f64, interpolate: bool) -> f64 {
        let column = &self.columns[c];
        let after = self.first_row_after(t);
        if after == 0 {
            return column[0];
        }
        if after == self.time.len() || !interpolate {
            return column[after - 1];
        }
        let (t0, t1) = (self.time[after - 1], self.time[after]);
        let (v0, v1) = (column[after - 1], column[after]);
        v0 + (v1 - v0) * (t - t0) / (t1 - t0)
    }

    /// Column `c` just before time `t`, interpolated linearly: at a time given twice (a step),
    /// the earlier row (FMPy's `Input.interpolate` with after_event false, what a Model
    /// Exchange FMU sees up to the step's event).
    pub fn value_before(&self, c: usize, t: f64) -> f64 {
        let column = &self.columns[c];
        let at = self.time.partition_point(|&x| x < t);
        if at == 0 {
            return column[0];
        }
        if at == self.time.len() {
            return column[at - 1];
        }
        let (t0, t1) = (self.time[at - 1], self.time[at]);
        let (v0, v1) = (column[at - 1], column[at]);
        v0 + (v1 - v0) * (t - t0) / (t1 - t0)
    }

    /// The input events of the table (FMPy's `Input.findEvents`): the times given twice (a
    /// step of the continuous columns), and the times at which one of the `held` columns (not
    /// interpolated) changes; sorted, each once.
    pub fn events(&self, held: &[usize]) -> Vec<f64> {
        let mut events: Vec<f64> =
            self.time.windows(2).filter(|w| w[0] == w[1]).map(|w| w[0]).collect();
        for &c in held {
            let column = &self.columns[c];
            let text = &self.text[c];
            for i in 1..self.time.len() {
                let changed = if text.is_empty() {
                    column[i] != column[i - 1]
                } else {
                    text[i] != text[i - 1]
                };
                if changed {
                    events.push(self.time[i]);
                }
            }
        }
        events.sort_by(f64::total_cmp);
        events.dedup();
        events
    }

    /// Text column `c` at time `t`: the field of the last row at or before `t` (the first
    /// row's before it), as [`InputTable::value`] holds a value.
    pub fn text_value(&self, c: usize, t: f64) -> &str {
        let row = self.first_row_after(t).saturating_sub(1);
        self.text[c].get(row).map_or("", String::as_str)
    }

    /// The index of the first row after `t`.
    fn first_row_after(&self, t: f64) -> usize {
        self.time.partition_point(|&x| x <= t)
    }
}

/// The header line: every name in double quotes, as the cross-check's CSV rules ask.
fn header(names: &[String]) -> String {
    let quoted: Vec<String> = std::iter::once("time")
        .chain(names.iter().map(String::as_str))
        .map(|n| format!("\"{}\"", n.replace('"', "\"\"")))
        .collect();
    format!("{}\n", quoted.join(","))
}

/// Writes a result CSV: `time` then `names` (quoted), each row `(time, fields)`.
pub fn write(path: &Path, names: &[String], rows: &[(f64, Vec<String>)]) -> Result<(), RunError> {
    use std::io::Write as _;
    let io = |e: csv::Error| RunError::io(path, e);
    let mut file = std::fs::File::create(path).map_err(|e| RunError::io(path, e))?;
    file.write_all(header(names).as_bytes()).map_err(|e| RunError::io(path, e))?;
    let mut w = csv::Writer::from_writer(file);
    let mut fields: Vec<String> = Vec::with_capacity(names.len() + 1);
    for (t, values) in rows {
        fields.clear();
        fields.push(format!("{t}"));
        fields.extend(values.iter().cloned());
        w.write_record(&fields).map_err(io)?;
    }
    w.flush().map_err(|e| RunError::io(path, e))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table(text: &str) -> Result<InputTable, RunError> {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("in.csv");
        std::fs::write(&path, text).unwrap();
        InputTable::read(&path)
    }

    #[test]
    fn interpolates_holds_and_steps() {
        let t = table("time,u,b\n0,0,false\n1,10,true\n1,20,true\n3,0,0\n").unwrap();
        assert_eq!(t.names, ["u", "b"]);
        assert_eq!(t.value(0, -1.0, true), 0.0);
        assert_eq!(t.value(0, 0.5, true), 5.0);
        assert_eq!(t.value(0, 0.5, false), 0.0);
        // At the step, the later row; after it, from the later row on.
        assert_eq!(t.value(0, 1.0, true), 20.0);
        assert_eq!(t.value(0, 2.0, true), 10.0);
        assert_eq!(t.value(1, 2.0, false), 1.0);
        assert_eq!(t.value(0, 9.0, true), 0.0);
    }

    #[test]
    fn writes_quoted_names_and_reads_them_back() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("out.csv");
        let rows = vec![(0.0, vec!["1".to_string()]), (0.5, vec!["-2.5".to_string()])];
        write(&path, &["x[1]".to_string()], &rows).unwrap();
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "\"time\",\"x[1]\"\n0,1\n0.5,-2.5\n");
        let t = InputTable::read(&path).unwrap();
        assert_eq!(
            (t.names, t.time, t.columns),
            (vec!["x[1]".to_string()], vec![0.0, 0.5], vec![vec![1.0, -2.5]])
        );
    }

    #[test]
    fn refuses_bad_files_with_the_line() {
        let e = table("t,u\n0,1\n").unwrap_err().to_string();
        assert!(e.contains("not \"time\""), "{e}");
        let e = table("time,u\n0,1\n1,x\n").unwrap_err().to_string();
        assert!(e.contains("line 3") && e.contains("\"x\""), "{e}");
        let e = table("time,u\n1,1\n0,1\n").unwrap_err().to_string();
        assert!(e.contains("line 3") && e.contains("before"), "{e}");
    }
}
