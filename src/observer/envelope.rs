//! A bounded record of a long series that keeps every extreme: the rows (time and columns) are
//! grouped into consecutive buckets, and each bucket keeps only its first and last row and,
//! for every column, the row where that column is smallest and the row where it is largest.
//! When there are more than [`MAX_BUCKETS`] buckets, neighbours merge pairwise (the extremes of
//! a union are among the extremes of its parts), so memory stays below MAX_BUCKETS × (2 +
//! 2·columns) rows however long the run, while every bucket — narrower than a pixel column of
//! the figures as long as there are more buckets than pixels — keeps its minimum and maximum
//! of every column, with the other columns of that row (so a figure against position still has
//! the position of each peak).

/// Buckets kept at most; after a merge there are at least half as many (more than the ≈ 1070
/// pixel columns of a figure).
pub const MAX_BUCKETS: usize = 4096;

type Row = Vec<f64>;

/// The rows of one bucket worth keeping, in time order, distinct.
fn extremes(rows: Vec<Row>) -> Vec<Row> {
    let Some(first) = rows.first() else { return rows };
    let width = first.len();
    let mut keep: Vec<usize> = vec![0, rows.len() - 1];
    for c in 1..width {
        let (mut lo, mut hi) = (0usize, 0usize);
        for (i, r) in rows.iter().enumerate() {
            if r[c] < rows[lo][c] || rows[lo][c].is_nan() {
                lo = i;
            }
            if r[c] > rows[hi][c] || rows[hi][c].is_nan() {
                hi = i;
            }
        }
        keep.push(lo);
        keep.push(hi);
    }
    keep.sort_unstable();
    keep.dedup();
    let mut rows: Vec<Option<Row>> = rows.into_iter().map(Some).collect();
    keep.into_iter().filter_map(|i| rows[i].take()).collect()
}

/// The envelope of a series of rows `[t, column values…]` pushed in time order.
#[derive(Debug, Clone)]
pub struct Envelope {
    width: usize,
    /// Rows per bucket (a power of two).
    bucket_rows: u64,
    buckets: Vec<Vec<Row>>,
    /// The bucket being filled: its rows so far, reduced to its extremes whenever it holds
    /// more than a few times the rows a closed bucket keeps.
    open: Vec<Row>,
    open_count: u64,
}

impl Envelope {
    /// For rows of `width` values (time first), starting with `bucket_rows` rows per bucket.
    pub fn new(width: usize, bucket_rows: u64) -> Envelope {
        Envelope {
            width,
            bucket_rows: bucket_rows.max(1).next_power_of_two(),
            buckets: Vec::new(),
            open: Vec::new(),
            open_count: 0,
        }
    }

    pub fn push(&mut self, row: &[f64]) {
        debug_assert_eq!(row.len(), self.width);
        self.open.push(row.to_vec());
        self.open_count += 1;
        if self.open.len() > 4 * (2 + 2 * self.width) {
            let rows = std::mem::take(&mut self.open);
            self.open = extremes(rows);
        }
        if self.open_count == self.bucket_rows {
            let rows = std::mem::take(&mut self.open);
            self.buckets.push(extremes(rows));
            self.open_count = 0;
            if self.buckets.len() > MAX_BUCKETS {
                self.merge_pairs();
            }
        }
    }

    fn merge_pairs(&mut self) {
        let old = std::mem::take(&mut self.buckets);
        let mut it = old.into_iter();
        while let Some(mut a) = it.next() {
            if let Some(b) = it.next() {
                a.extend(b);
            }
            self.buckets.push(extremes(a));
        }
        self.bucket_rows *= 2;
    }

    /// The kept rows in time order.
    pub fn rows(&self) -> impl Iterator<Item = &Row> {
        self.buckets.iter().flatten().chain(self.open.iter())
    }

    /// How many rows are kept.
    pub fn len(&self) -> usize {
        self.buckets.iter().map(Vec::len).sum::<usize>() + self.open.len()
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_extreme_survives_and_memory_is_bounded() {
        // 3 columns of 2 million rows: a slow sine, a spike train, a ramp.
        let n = 2_000_000u64;
        let mut env = Envelope::new(4, 1);
        let (mut spikes, mut max_sine, mut min_sine) = (Vec::new(), f64::MIN, f64::MAX);
        for i in 0..n {
            let t = i as f64 * 1e-3;
            let sine = (t * 0.05).sin();
            let spike = if i % 123_457 == 17 { 1000.0 + i as f64 } else { 0.0 };
            if spike > 0.0 {
                spikes.push((t, spike));
            }
            max_sine = max_sine.max(sine);
            min_sine = min_sine.min(sine);
            env.push(&[t, sine, spike, t * 2.0]);
        }
        let rows: Vec<&Row> = env.rows().collect();
        assert!(rows.len() <= MAX_BUCKETS * 8 + 64, "{} rows kept", rows.len());
        assert!(rows.windows(2).all(|w| w[0][0] < w[1][0]), "time order, distinct");
        for (t, s) in &spikes {
            assert!(rows.iter().any(|r| r[0] == *t && r[2] == *s), "spike at t = {t} kept");
        }
        let kept_max = rows.iter().map(|r| r[1]).fold(f64::MIN, f64::max);
        let kept_min = rows.iter().map(|r| r[1]).fold(f64::MAX, f64::min);
        assert_eq!((kept_max, kept_min), (max_sine, min_sine));
        // Each kept row is a real row: its columns belong together.
        assert!(rows.iter().all(|r| r[3] == r[0] * 2.0));
        assert_eq!(rows[0][0], 0.0);
        assert_eq!(rows.last().unwrap()[0], (n - 1) as f64 * 1e-3);
        // Buckets narrower than a pixel: at least MAX_BUCKETS / 2 of them over the run.
        assert!(env.buckets.len() >= MAX_BUCKETS / 2, "{}", env.buckets.len());
    }
}
