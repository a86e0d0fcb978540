//! A uniform grid over the arena's bounding square, rebuilt each step by a
//! counting sort: linear in the number of points, no allocation once warm.

use crate::geometry::{larger, smaller};

/// On a grid of at most [`LINEAR_MAX_CELLS`] cells holding at most this
/// many points, [`Grid::nearest`] reads them all rather than cell by cell:
/// the paper's 5 m arena (7 x 7 item cells, 20 to 60 items a ring). There
/// the 3x3 block is a fifth of the grid anyway, and reading all of it
/// without a branch was 5-13 % faster at 50 robots (12 interleaved runs),
/// while on larger grids (arena-15: 441 cells) it was 4-8 % slower.
const LINEAR_MAX: usize = 64;
/// See [`LINEAR_MAX`].
const LINEAR_MAX_CELLS: usize = 64;

/// A grid whose points come in no spatial order ([`Grid::scattered`]) and
/// has at least this many cells is sorted in two passes
/// ([`Grid::place_in_buckets`]).
const BUCKETED_MIN: usize = 1 << 16;
/// About this many points to a bucket of the two-pass placement: a
/// bucket's slots (24 bytes a point) then sit well inside a core's L2.
const BUCKET_POINTS: usize = 4096;

/// A counting sort's prefix sums: each count in `counts` becomes `from`
/// plus the sum of it and the counts before it; returns the last sum
/// (`from` for none).
#[inline]
pub(crate) fn running_sums(counts: &mut [u32], from: u32) -> u32 {
    let mut acc = from;
    for v in counts {
        acc += *v;
        *v = acc;
    }
    acc
}

/// Lengthens [`Grid::close_pairs`]' output to `len`, out of its loop's
/// way: inline, the rare growth's code took registers the loop needed.
#[cold]
#[inline(never)]
fn grow(out: &mut Vec<(u32, u32)>, len: usize) {
    out.resize(len, (0, 0));
}

/// Points bucketed by square cells of side `cell`.
#[derive(Debug, Clone)]
pub struct Grid {
    cell: f64,
    inv_cell: f64,
    half_extent: f64,
    dim: usize,
    /// `start[c]..start[c+1]` indexes `ids` and `pos` for cell c (two more
    /// entries than cells: the counting sort's cursors, see [`Grid::finish`]).
    start: Vec<u32>,
    ids: Vec<u32>,
    /// The cell of each slot, beside `ids` (for [`Grid::close_pairs`] and
    /// [`Grid::order_visits`]; not kept for a flat grid, all "cell 0").
    cells: Vec<u32>,
    /// ceil(2^64 / dim) (0 for one cell a side): a cell's row is its index
    /// times this, the high word (Lemire, Kaser and Kurz 2019: exact for
    /// 32-bit indices), without a division.
    row_of: u64,
    /// Positions in cell order, beside `ids`, so a query reads them contiguously.
    pos: Vec<[f64; 2]>,
    staged: Vec<Staged>,
    /// Set by [`Grid::unordered`]: its points' cells are found only when it
    /// must be sorted (it holds more than [`LINEAR_MAX`] points).
    defer_cells: bool,
    /// As of the last [`Grid::finish`]: the points were left in push order,
    /// unsorted (`start` is then stale), and every query reads them all.
    flat: bool,
    /// As of the last [`Grid::finish`]: flat, and the ids rise with the
    /// slot (the item grids: items are pushed in index order).
    ascending: bool,
    /// Set by [`Grid::scattered`] on a grid of at least [`BUCKETED_MIN`]
    /// cells: its points are counted in their cells and placed in two passes
    /// ([`Grid::place_in_buckets`]), not counted as they are pushed.
    bucketed: bool,
    /// About this many points to a bucket ([`BUCKET_POINTS`]; the tests
    /// make buckets of a few points).
    bucket_points: usize,
    /// [`Grid::place_in_buckets`]' cursors, one a bucket.
    bucket_next: Vec<u32>,
    /// [`Grid::place_in_buckets`]' copy of one bucket's points.
    bucket: Vec<(Staged, [f64; 2])>,
}

/// A point pushed since the last [`Grid::clear`], with its cell (its
/// position is read again in [`Grid::finish`]).
#[derive(Debug, Clone, Copy)]
struct Staged {
    cell: u32,
    id: u32,
}

/// The cell, along one axis, of coordinate `v` on a grid of `dim` cells a
/// side over [-half, half], `inv` cells a unit: (v + half) inv truncated
/// towards zero, clamped to 0..dim (NaN to 0), which is floor for every
/// coordinate that can land in a cell.
#[inline(always)]
fn coord(v: f64, half: f64, inv: f64, dim: usize) -> usize {
    let t = (v + half) * inv;
    // Clamped as a float first (maxsd, minsd: a NaN gives 0), so the
    // truncation (cvttsd2si) cannot overflow: 6 instructions, where `as`'s
    // saturating conversion and an integer clamp took 12. The grid's side
    // is far below i32::MAX cells (validation caps the cell count). The
    // cells are those of the portable form below, which other targets use.
    // (Clamping with `f64::clamp` cost 40% more: it checks its bounds on
    // every call.)
    #[cfg(target_arch = "x86_64")]
    {
        use safe_arch::{max_m128d_s, min_m128d_s, set_m128d_s, truncate_to_i32_m128d_s};
        let top = set_m128d_s((dim - 1) as u32 as f64);
        let t = min_m128d_s(max_m128d_s(set_m128d_s(t), set_m128d_s(0.0)), top);
        truncate_to_i32_m128d_s(t) as usize
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        coord_portable(t, dim)
    }
}

/// [`coord`] from `t` = (v + half) inv, in portable form: `as` truncates
/// towards zero and saturates (NaN to 0), then an integer clamp.
#[cfg_attr(target_arch = "x86_64", allow(dead_code))]
#[inline(always)]
fn coord_portable(t: f64, dim: usize) -> usize {
    ((t as i32).max(0) as usize).min(dim - 1)
}

/// [`Grid`]'s `row_of` for `dim` cells a side: ceil(2^64 / dim), or 0 for
/// one cell (whose index is always 0).
fn row_of(dim: usize) -> u64 {
    if dim > 1 {
        u64::MAX / dim as u64 + 1
    } else {
        0
    }
}

/// Cell c's column and row on a grid of `dim` cells a side, `row_of` its
/// [`row_of`]: the row is the high word of c times it, exact for indices
/// below 2^32 (Lemire, Kaser and Kurz 2019), with no division.
#[inline(always)]
fn column_row(c: usize, dim: usize, row_of: u64) -> (usize, usize) {
    let cy = ((c as u128 * u128::from(row_of)) >> 64) as usize;
    (c - cy * dim, cy)
}

/// The cell (row-major) of point (x, y) on the grid of [`coord`].
#[inline(always)]
fn cell(x: f64, y: f64, half: f64, inv: f64, dim: usize) -> u32 {
    (coord(y, half, inv, dim) * dim + coord(x, half, inv, dim)) as u32
}

impl Grid {
    /// A grid covering [-half_extent, half_extent]^2 with cells of side `cell`.
    pub fn new(half_extent: f64, cell: f64) -> Self {
        let dim = ((2.0 * half_extent / cell).ceil() as usize).max(1);
        Self {
            cell,
            inv_cell: 1.0 / cell,
            half_extent,
            dim,
            start: vec![0; dim * dim + 2],
            ids: Vec::new(),
            cells: Vec::new(),
            row_of: row_of(dim),
            pos: Vec::new(),
            staged: Vec::new(),
            defer_cells: false,
            flat: false,
            ascending: false,
            bucketed: false,
            bucket_points: BUCKET_POINTS,
            bucket_next: Vec::new(),
            bucket: Vec::new(),
        }
    }

    /// The same grid, for queries whose answers do not depend on the order
    /// in which points are visited ([`Grid::nearest`], [`Grid::count_within`]):
    /// with at most 64 cells, while it holds at most
    /// 64 points they are not sorted into cells at all, since
    /// every query then reads them all anyway (the paper's item grids: the
    /// counting sort and the cells' coordinates were about 45 of a
    /// robot-step's 1685 instructions). [`Grid::for_each_within`] then
    /// visits the points in push order.
    pub fn unordered(mut self) -> Self {
        self.defer_cells = self.dim * self.dim <= LINEAR_MAX_CELLS;
        self
    }

    /// The same grid, for points pushed in no spatial order (the item
    /// grids, in index order): from 2^16 cells up, [`Grid::finish`]'s
    /// counting sort counts and places them in two passes, first into
    /// buckets of runs of cells, then bucket by bucket, with the same
    /// result.
    pub fn scattered(mut self) -> Self {
        self.bucketed = self.dim * self.dim >= BUCKETED_MIN;
        self
    }

    /// Side of a cell.
    pub fn cell(&self) -> f64 {
        self.cell
    }

    /// The ids of the points in cell order (row by row, each cell's in push
    /// order), as of the last [`Grid::finish`].
    pub fn ids(&self) -> &[u32] {
        &self.ids
    }

    #[inline]
    fn coord(&self, v: f64) -> usize {
        coord(v, self.half_extent, self.inv_cell, self.dim)
    }

    /// The cells (x0, x1, y0, y1) of the square of side 2 `radius` around
    /// (x, y), clamped to the grid: every point within `radius` lies in them.
    #[inline(always)]
    fn square(&self, x: f64, y: f64, radius: f64) -> (usize, usize, usize, usize) {
        // A flat grid's points are all in "cell 0" (see `finish`).
        if self.flat {
            return (0, 0, 0, 0);
        }
        (self.coord(x - radius), self.coord(x + radius), self.coord(y - radius), self.coord(y + radius))
    }

    /// Empties the grid before a rebuild.
    pub fn clear(&mut self) {
        self.staged.clear();
        // The points' counts go to `start` as they are pushed (see `finish`).
        if !self.defer_cells && !self.bucketed {
            self.start.fill(0);
        }
    }

    /// Stages point `id` at (x, y); call [`Grid::finish`] after the last one,
    /// with arrays that hold the point at (`x[id]`, `y[id]`).
    #[inline]
    pub fn push(&mut self, id: u32, x: f64, y: f64) {
        let cell = if self.defer_cells {
            0
        } else {
            let cell = self.cell_of(x, y);
            if !self.bucketed {
                self.start[cell as usize + 2] += 1;
            }
            cell
        };
        self.staged.push(Staged { cell, id });
    }

    /// Stages the points of `alive` among (`x`, `y`), their indices as ids,
    /// as [`Grid::push`] would one by one, with the grid's layout read once
    /// (pushed one by one, the grid's fields were read again for every
    /// point, as the staging buffer might have been them).
    #[inline]
    pub fn push_alive(&mut self, x: &[f64], y: &[f64], alive: &[bool]) {
        let (half, inv, dim) = (self.half_extent, self.inv_cell, self.dim);
        let (defer, count) = (self.defer_cells, !self.bucketed);
        let (staged, start) = (&mut self.staged, &mut self.start[..]);
        staged.reserve(x.len());
        for (i, ((&x, &y), &alive)) in x.iter().zip(y).zip(alive).enumerate() {
            if alive {
                let cell = if defer {
                    0
                } else {
                    let cell = cell(x, y, half, inv, dim);
                    if count {
                        start[cell as usize + 2] += 1;
                    }
                    cell
                };
                staged.push(Staged { cell, id: i as u32 });
            }
        }
    }

    #[inline]
    fn cell_of(&self, x: f64, y: f64) -> u32 {
        cell(x, y, self.half_extent, self.inv_cell, self.dim)
    }

    /// Sorts the staged points into their cells (stable: ids keep their
    /// push order within a cell), point `id` at (`x[id]`, `y[id]`), where
    /// it was pushed.
    ///
    /// A counting sort with the cell starts as its own cursors: cell c's
    /// count goes to `start[c + 2]` (as the point is pushed), the prefix
    /// sum makes `start[c + 1]` the first slot of cell c, and placing the
    /// points advances it to the first slot of cell c + 1. No second cursor
    /// array, no allocation once the buffers have grown. The staged points
    /// are their cells and ids alone, the positions read again from the
    /// arrays as the points are placed: 8 bytes a point staged, not 24,
    /// where the grids of 10^5-10^6 points are rebuilt from memory, not
    /// the caches.
    pub fn finish(&mut self, (x, y): (&[f64], &[f64])) {
        // Of the same length, so that one bounds check serves both.
        let y = &y[..x.len()];
        let n = self.staged.len();
        self.flat = self.defer_cells && n <= LINEAR_MAX;
        self.ascending = false;
        if self.flat {
            self.ids.clear();
            self.ids.extend(self.staged.iter().map(|s| s.id));
            self.ascending = self.ids.windows(2).all(|w| w[0] < w[1]);
            self.pos.clear();
            self.pos.extend(self.ids.iter().map(|&id| [x[id as usize], y[id as usize]]));
            // Every query's square is then cell 0 (`Grid::square`), which
            // these starts make the whole list.
            self.start[0] = 0;
            self.start[1] = n as u32;
            return;
        }
        if self.bucketed {
            self.place_in_buckets((x, y));
            return;
        }
        let start = &mut self.start[..];
        if self.defer_cells {
            start.fill(0);
            let (half, inv, dim) = (self.half_extent, self.inv_cell, self.dim);
            for s in &mut self.staged {
                s.cell = cell(x[s.id as usize], y[s.id as usize], half, inv, dim);
                start[s.cell as usize + 2] += 1;
            }
        }
        running_sums(&mut start[2..], 0);
        self.ids.resize(n, 0);
        self.cells.resize(n, 0);
        self.pos.resize(n, [0.0; 2]);
        for s in &self.staged {
            let cursor = &mut start[s.cell as usize + 1];
            let slot = *cursor as usize;
            *cursor += 1;
            let id = s.id as usize;
            debug_assert_eq!(
                s.cell,
                cell(x[id], y[id], self.half_extent, self.inv_cell, self.dim),
                "point {id} moved"
            );
            self.ids[slot] = s.id;
            self.cells[slot] = s.cell;
            self.pos[slot] = [x[id], y[id]];
        }
    }

    /// [`Grid::finish`] for a bucketed grid ([`Grid::scattered`]): the same
    /// counting sort, with the same result, in two passes. A bucket is a
    /// run of cells, so its points' slots are a run too. The first pass
    /// places each point in its bucket's run, in push order; the second,
    /// bucket by bucket, counts the bucket's cells and places each point
    /// of a copy of the bucket in its slot. Placed in one pass, points that
    /// come in no spatial order (the item grids) are counted in cells and
    /// written to slots all over the arrays, each from 10^5 points up a
    /// line from memory; in two, the first pass writes to a few hundred
    /// runs, each in order, and the second counts and writes within one
    /// bucket's cells and slots, which the cache holds.
    ///
    /// Leaves the arrays as the one pass does: each cell's points in push
    /// order (both passes keep it), `start[c]` the first slot of cell c,
    /// `start[cells + 1]` the number of points.
    fn place_in_buckets(&mut self, (x, y): (&[f64], &[f64])) {
        let n = self.staged.len();
        let cells = self.dim * self.dim;
        // 2^shift cells a bucket, about `bucket_points` points.
        let shift = (cells * self.bucket_points / n.max(1)).max(1).ilog2();
        let buckets = (cells >> shift) + 1;
        self.ids.resize(n, 0);
        self.cells.resize(n, 0);
        self.pos.resize(n, [0.0; 2]);
        // Bucket b's count goes to next[b + 1]; the prefix sum makes next[b]
        // its first slot, and the first pass advances that to bucket b + 1's.
        let next = &mut self.bucket_next;
        next.clear();
        next.resize(buckets + 1, 0);
        for s in &self.staged {
            next[(s.cell >> shift) as usize + 1] += 1;
        }
        running_sums(next, 0);
        let (ids, kept, pos) = (&mut self.ids[..n], &mut self.cells[..n], &mut self.pos[..n]);
        for s in &self.staged {
            let cursor = &mut next[(s.cell >> shift) as usize];
            let slot = *cursor as usize;
            *cursor += 1;
            let id = s.id as usize;
            (ids[slot], kept[slot], pos[slot]) = (s.id, s.cell, [x[id], y[id]]);
        }
        // As `Grid::finish`'s counting sort, bucket by bucket: cell c's count
        // to start[c + 2], the prefix sum (from the bucket's first slot) making
        // start[c + 1] the first slot of cell c, the placement advancing it.
        let start = &mut self.start[..];
        start[..2].fill(0);
        let mut from = 0;
        for (b, &end) in next[..buckets].iter().enumerate() {
            let end = end as usize;
            let (c0, c1) = (b << shift, ((b + 1) << shift).min(cells));
            start[c0 + 2..c1 + 2].fill(0);
            for &cell in &kept[from..end] {
                start[cell as usize + 2] += 1;
            }
            running_sums(&mut start[c0 + 2..c1 + 2], from as u32);
            let copy = &mut self.bucket;
            copy.clear();
            copy.extend((from..end).map(|slot| (Staged { cell: kept[slot], id: ids[slot] }, pos[slot])));
            for &(s, p) in copy.iter() {
                let cursor = &mut start[s.cell as usize + 1];
                let slot = *cursor as usize;
                *cursor += 1;
                (ids[slot], kept[slot], pos[slot]) = (s.id, s.cell, p);
            }
            from = end;
        }
    }

    /// The points of cells `x0..=x1` of row `cy`: the slot of the first,
    /// their ids and their positions.
    #[inline(always)]
    fn run(&self, cy: usize, x0: usize, x1: usize) -> (usize, &[u32], &[[f64; 2]]) {
        let row = cy * self.dim;
        let (a, b) = (self.start[row + x0] as usize, self.start[row + x1 + 1] as usize);
        (a, &self.ids[a..b], &self.pos[a..b])
    }

    /// Calls `f(id, dx, dy, dist2)` for every point within `radius` of
    /// (x, y), where (dx, dy) is the point minus (x, y).
    #[inline]
    pub fn for_each_within(&self, x: f64, y: f64, radius: f64, mut f: impl FnMut(u32, f64, f64, f64)) {
        self.visit_within(x, y, radius, |_, id, dx, dy, d2| f(id, dx, dy, d2));
    }

    /// [`Grid::for_each_within`], the point's slot first.
    #[inline]
    fn visit_within(&self, x: f64, y: f64, radius: f64, mut f: impl FnMut(usize, u32, f64, f64, f64)) {
        let r2 = radius * radius;
        let (x0, x1, y0, y1) = self.square(x, y, radius);
        for cy in y0..=y1 {
            let (a, ids, pos) = self.run(cy, x0, x1);
            for (k, (&id, p)) in ids.iter().zip(pos).enumerate() {
                let dx = p[0] - x;
                let dy = p[1] - y;
                let d2 = dx * dx + dy * dy;
                if d2 <= r2 {
                    f(a + k, id, dx, dy, d2);
                }
            }
        }
    }

    /// The number of points within `radius` of (x, y) for which
    /// `keep(slot, id)` holds (see [`Grid::slot`]): [`Grid::for_each_within`]'s
    /// points, counted without a branch per point (a camera's count meets
    /// the in-range test as a coin toss).
    #[inline]
    pub fn count_within(&self, x: f64, y: f64, radius: f64, keep: impl Fn(usize, u32) -> bool) -> u32 {
        let r2 = radius * radius;
        let (x0, x1, y0, y1) = self.square(x, y, radius);
        let mut n = 0;
        for cy in y0..=y1 {
            let (a, ids, pos) = self.run(cy, x0, x1);
            for (k, (&id, p)) in ids.iter().zip(pos).enumerate() {
                let dx = p[0] - x;
                let dy = p[1] - y;
                n += u32::from((dx * dx + dy * dy <= r2) & keep(a + k, id));
            }
        }
        n
    }

    /// Cell c's column and row.
    #[inline(always)]
    fn column_row(&self, c: usize) -> (usize, usize) {
        column_row(c, self.dim, self.row_of)
    }

    /// The number of rows of cells (and of cells a row).
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// Writes to `out[from..]` every pair (a, b) of slots (see
    /// [`Grid::slot`]), a < b, whose points are within `radius` of each
    /// other (the test of [`Grid::for_each_within`], which gives the same
    /// bits from either point), for the points a of the cells of rows
    /// `rows`, by a, then by b, and returns where they end. `out` grows as
    /// needed and keeps its length (its tail past the end is scratch), so
    /// that a warm caller neither allocates nor clears it.
    ///
    /// Each pair is tested once, from the point of the two that comes
    /// first in cell order, against the points that follow it within
    /// `radius` of its cell: the rest of its own cell and of the cells to
    /// its right, and the cells of the rows below. A robot's neighbours are
    /// then found once a step for the whole swarm, not by a query of each
    /// robot's own (see `Stepper`'s IR scan).
    pub fn close_pairs(
        &self,
        radius: f64,
        rows: std::ops::Range<usize>,
        out: &mut Vec<(u32, u32)>,
        from: usize,
    ) -> usize {
        let r2 = radius * radius;
        let pos = &self.pos[..];
        let mut n = from;
        let test = |a: usize, run: std::ops::Range<usize>, out: &mut Vec<(u32, u32)>, n: &mut usize| {
            let [x, y] = pos[a];
            for (b, p) in pos[run.clone()].iter().enumerate() {
                let (dx, dy) = (p[0] - x, p[1] - y);
                if dx * dx + dy * dy <= r2 {
                    if out.len() <= *n {
                        grow(out, 2 * *n + 1);
                    }
                    out[*n] = (a as u32, (run.start + b) as u32);
                    *n += 1;
                }
            }
        };
        if self.flat {
            // Every point is in "cell 0" (see `finish`).
            if rows.contains(&0) {
                (0..pos.len()).for_each(|a| test(a, a + 1..pos.len(), out, &mut n));
            }
            return n;
        }
        let dim = self.dim;
        let rows = rows.start.min(dim)..rows.end.min(dim);
        // The band's points, in slot order.
        let band = self.start[rows.start * dim] as usize..self.start[rows.end * dim] as usize;
        // The cells a point's neighbours can be in, along each axis: up to
        // radius / cell away, and one more for a coordinate that rounds
        // into the next cell (a radius of a whole number of cells, 1 when
        // the IR reach is the robot grid's cell, would otherwise miss a
        // neighbour one rounding across the far edge).
        let reach = (((radius * self.inv_cell) * (1.0 + 1e-9)).floor() as usize + 1).min(dim);
        if reach > 1 {
            // Neighbours up to `reach` cells away, row by row.
            for a in band {
                let c = self.cells[a] as usize;
                let (cx, cy) = self.column_row(c);
                let (x0, x1) = (cx.saturating_sub(reach), (cx + reach).min(dim - 1));
                test(a, a + 1..self.start[cy * dim + x1 + 1] as usize, out, &mut n);
                for gy in cy + 1..(cy + 1 + reach).min(dim) {
                    let run = self.start[gy * dim + x0] as usize..self.start[gy * dim + x1 + 1] as usize;
                    test(a, run, out, &mut n);
                }
            }
            return n;
        }
        // Within one cell: the rest of a's cell and the next one in its
        // row, and the three cells below, read as one loop (a loop a run
        // mispredicted at each run's end). (Only the cells of a's square
        // of side 2 `radius`, as a query from a reads, took 1440 instead of
        // 1471 instructions a robot-step in the paper's arena, but 2 %
        // more time at 50 and 10^3 robots: the square's bounds are a chain
        // of dependent reads, the candidates' tests are not.)
        let cells = &self.cells[..pos.len()];
        let below_last = (dim - 1) * dim;
        for a in band {
            let c = cells[a] as usize;
            let (cx, _) = self.column_row(c);
            let right = self.start[c + 1 + usize::from(cx + 1 < dim)] as usize;
            let (b0, b1) = if c < below_last {
                let below = c + dim;
                (
                    self.start[below - usize::from(cx > 0)] as usize,
                    self.start[below + usize::from(cx + 1 < dim) + 1] as usize,
                )
            } else {
                (right, right)
            };
            let len0 = right - (a + 1);
            let total = len0 + (b1 - b0);
            let (off0, off1) = (a + 1, b0.wrapping_sub(len0));
            let [x, y] = pos[a];
            // Every candidate is written and only a pair kept (`n` advances
            // past it): a branch a pair mispredicted 0.4 times a robot-step
            // in the paper's arena (callgrind --branch-sim). `out` is kept
            // long enough for all of a's candidates, its tail unused.
            if out.len() < n + total {
                grow(out, 2 * (n + total));
            }
            for k in 0..total {
                let b = k.wrapping_add(if k < len0 { off0 } else { off1 });
                let [px, py] = pos[b];
                let (dx, dy) = (px - x, py - y);
                out[n] = (a as u32, b as u32);
                n += usize::from(dx * dx + dy * dy <= r2);
            }
        }
        n
    }

    /// Renames the points by their slots: the point in slot s gets id s
    /// (the robots have just been moved into the grid's order, see
    /// `Stepper`).
    pub fn rename_by_slot(&mut self) {
        for (s, id) in self.ids.iter_mut().enumerate() {
            *id = s as u32;
        }
        self.ascending = self.flat;
    }

    /// Puts the slots `hits` of one query's points, in the order in which
    /// it visits them (cell by cell), in the order in which it would visit
    /// them had the points been pushed in the order of `key[id]`: by cell,
    /// then by key (robots kept in spatial order, `key` their indices).
    pub fn order_visits(&self, hits: &mut [u32], key: &[u32]) {
        let rank = |slot: u32| {
            let s = slot as usize;
            let cell = if self.flat { 0 } else { self.cells[s] };
            (u64::from(cell) << 32) | u64::from(key[self.ids[s] as usize])
        };
        // An IR scan's hits are few (two or three): an insertion sort, each
        // rank found once; the rare crowd sorts its own way.
        const FEW: usize = 8;
        if hits.len() > FEW {
            hits.sort_unstable_by_key(|&slot| rank(slot));
            return;
        }
        let mut ranked = [(0u64, 0u32); FEW];
        for (k, &slot) in hits.iter().enumerate() {
            let r = rank(slot);
            let mut j = k;
            while j > 0 && ranked[j - 1].0 > r {
                ranked[j] = ranked[j - 1];
                j -= 1;
            }
            ranked[j] = (r, slot);
        }
        for (hit, &(_, slot)) in hits.iter_mut().zip(&ranked) {
            *hit = slot;
        }
    }

    /// The id and position of the point in `slot` (from [`Grid::close_pairs`]).
    #[inline]
    pub fn slot(&self, slot: u32) -> (u32, f64, f64) {
        let s = slot as usize;
        (self.ids[s], self.pos[s][0], self.pos[s][1])
    }

    /// The closest point within `radius` of (x, y), as (id, dx, dy, dist).
    /// Ties go to the smaller id, so the answer does not depend on the order
    /// in which cells are read.
    ///
    /// Reads the 3x3 block of cells around (x, y) first: every point outside
    /// it lies at least one cell plus the distance to the own cell's edge
    /// away, so a hit closer than that is final. Only otherwise does it read
    /// the whole square of side 2 `radius` (row by row, each row one
    /// contiguous run of the cell-ordered arrays).
    pub fn nearest(&self, x: f64, y: f64, radius: f64) -> Option<(u32, f64, f64, f64)> {
        let r2 = radius * radius;
        // (d2, id, slot) of the best so far; starting at (r2, MAX) admits
        // exactly the points within `radius` (ids are below u32::MAX).
        let mut best = (r2, u32::MAX, usize::MAX);
        if self.flat || (self.ids.len() <= LINEAR_MAX && self.dim * self.dim <= LINEAR_MAX_CELLS) {
            self.scan_all(x, y, &mut best);
            return self.answer(x, y, best);
        }
        let (cx, cy) = (self.coord(x), self.coord(y));
        let last = self.dim - 1;
        let block = (cx.saturating_sub(1), (cx + 1).min(last), cy.saturating_sub(1), (cy + 1).min(last));
        self.scan_nearest(x, y, block, &mut best);
        // Distance from (x, y) to the edge of its own cell (0 if outside it).
        let fx = x + self.half_extent - cx as f64 * self.cell;
        let fy = y + self.half_extent - cy as f64 * self.cell;
        let margin = larger(smaller(smaller(fx, self.cell - fx), smaller(fy, self.cell - fy)), 0.0);
        let sure = self.cell + margin;
        let sure2 = sure * sure;
        let found = best.2 != usize::MAX;
        if !(r2 <= sure2 || (found && best.0 <= sure2)) {
            // The block's best stays a candidate; re-reading its points
            // cannot replace it by an equal one.
            self.scan_nearest(x, y, self.square(x, y, radius), &mut best);
        }
        self.answer(x, y, best)
    }

    /// [`Grid::nearest`]'s answer from its best (d2, id, slot).
    #[inline]
    fn answer(&self, x: f64, y: f64, best: (f64, u32, usize)) -> Option<(u32, f64, f64, f64)> {
        (best.2 != usize::MAX).then(|| {
            let [px, py] = self.pos[best.2];
            (self.ids[best.2], px - x, py - y, best.0.sqrt())
        })
    }

    /// Offers every point of the grid to `best`, by selects: a loop of the
    /// same length for every query and no branch on the data, where the
    /// cell-by-cell scan of a small grid mispredicted six times a query
    /// (callgrind --branch-sim, the paper's arena).
    #[inline]
    fn scan_all(&self, x: f64, y: f64, best: &mut (f64, u32, usize)) {
        debug_assert_eq!(best.1, u32::MAX, "scan_all starts from no point");
        if self.ascending {
            // The ids rise with the slot, so the least (d2, id) is the first
            // point at the least d2: one 64-bit key a point (d2 >= 0, whose
            // bits order as its values do) and a strict compare, two
            // conditional moves (about 12 instructions a point against the
            // 19 of the 128-bit keys below). Admitted: d2 <= r2, i.e. bits
            // below those of r2's successor.
            let mut least = best.0.to_bits() + 1;
            let mut slot = usize::MAX;
            for (k, p) in self.pos.iter().enumerate() {
                let dx = p[0] - x;
                let dy = p[1] - y;
                let d = (dx * dx + dy * dy).to_bits();
                let closer = d < least;
                least = if closer { d } else { least };
                slot = if closer { k } else { slot };
            }
            if slot != usize::MAX {
                *best = (f64::from_bits(least), self.ids[slot], slot);
            }
            return;
        }
        // Each point as one integer key ([`nearest_key`]): an integer min
        // is a pair of conditional moves, where the float compare-and-select
        // became a branch that mispredicted twice a query (callgrind
        // --branch-sim), at the few random points where a closer item
        // turns up.
        let mut least = start_key(best);
        for (k, (&id, p)) in self.ids().iter().zip(&self.pos).enumerate() {
            let dx = p[0] - x;
            let dy = p[1] - y;
            least = least.min(nearest_key(dx * dx + dy * dy, id, k));
        }
        offer_least(least, best);
    }

    /// Offers every point of the cells (x0..=x1, y0..=y1) to `best`.
    #[inline(always)]
    fn scan_nearest(
        &self,
        x: f64,
        y: f64,
        (x0, x1, y0, y1): (usize, usize, usize, usize),
        best: &mut (f64, u32, usize),
    ) {
        // As `scan_all`: the least key ([`nearest_key`]) kept by an integer
        // min (conditional moves). A branch on
        // "closer" mispredicted at each new best, about ln k times a query
        // of k points in no order. That showed in the early steps of a large
        // swarm, with every item still lying in the harvest ring (20 and more
        // in the block): the keys took 10^6 robots from 182.6 to 162.6 ns a
        // robot-step, 10^5 from 136.0 to 129.4 (1 thread, 3-4 interleaved
        // runs). Where a query meets two or three points the branch was as
        // fast: 10^4 105.8 against 103.4 now, arena-15 100.3 against 104.4
        // (p25 103.4, 105.3; 10 runs), `bench --paper` 1.395 against 1.401 s.
        // (Rows of six points or more by keys, the rest by the branch, was
        // slower at 10^6: 172.8 against 165.1.)
        let mut least = start_key(best);
        for gy in y0..=y1 {
            let (a, ids, pos) = self.run(gy, x0, x1);
            for (k, (&id, p)) in ids.iter().zip(pos).enumerate() {
                let dx = p[0] - x;
                let dy = p[1] - y;
                least = least.min(nearest_key(dx * dx + dy * dy, id, a + k));
            }
        }
        offer_least(least, best);
    }
}

/// A point offered to a nearest-point scan as one integer key, (d2, id,
/// slot) from the high bits down: d2 >= 0, whose bits order as its values
/// do, then the id (unique, so the slot never decides). The least key is
/// the least (d2, id).
#[inline(always)]
fn nearest_key(d2: f64, id: u32, slot: usize) -> u128 {
    (u128::from(d2.to_bits()) << 64) | (u128::from(id) << 32) | u128::from(slot as u32)
}

/// The key a scan starts from: the best point so far, or with none (slot
/// `usize::MAX`) the key that admits exactly the points with (d2, id)
/// below (r2, MAX).
#[inline(always)]
fn start_key(&(d2, id, slot): &(f64, u32, usize)) -> u128 {
    if slot == usize::MAX {
        nearest_key(d2, id, 0) | u128::from(u32::MAX)
    } else {
        nearest_key(d2, id, slot)
    }
}

/// Makes the point of the scan's `least` key `best`, unless it is the one
/// `best` already holds (or the start that admits none).
#[inline(always)]
fn offer_least(least: u128, best: &mut (f64, u32, usize)) {
    let (d2, id, slot) = (f64::from_bits((least >> 64) as u64), (least >> 32) as u32, least as u32 as usize);
    if (d2, id) != (best.0, best.1) {
        *best = (d2, id, slot);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// The points' coordinates as arrays, point i at (x[i], y[i]).
    fn xy(points: &[(f64, f64)]) -> (Vec<f64>, Vec<f64>) {
        points.iter().copied().unzip()
    }

    fn build(points: &[(f64, f64)], cell: f64) -> Grid {
        let mut g = Grid::new(10.0, cell);
        g.clear();
        for (i, &(x, y)) in points.iter().enumerate() {
            g.push(i as u32, x, y);
        }
        let (x, y) = xy(points);
        g.finish((&x, &y));
        g
    }

    proptest! {
        #[test]
        fn nearest_and_within_agree_with_brute_force(
            points in proptest::collection::vec((-9.9f64..9.9, -9.9f64..9.9), 0..80),
            qx in -9.9f64..9.9, qy in -9.9f64..9.9, radius in 0.1f64..6.0, cell in 0.3f64..3.0,
        ) {
            let g = build(&points, cell);
            let mut brute: Vec<u32> = points.iter().enumerate()
                .filter(|(_, p)| (p.0 - qx).powi(2) + (p.1 - qy).powi(2) <= radius * radius)
                .map(|(i, _)| i as u32).collect();
            let mut seen = Vec::new();
            g.for_each_within(qx, qy, radius, |id, _, _, _| seen.push(id));
            seen.sort();
            brute.sort();
            prop_assert_eq!(&seen, &brute);
            prop_assert_eq!(g.count_within(qx, qy, radius, |_, _| true) as usize, brute.len());
            let even = brute.iter().filter(|&&id| id % 2 == 0).count();
            prop_assert_eq!(g.count_within(qx, qy, radius, |_, id| id % 2 == 0) as usize, even);
            // The slot handed to `keep` holds that id.
            prop_assert_eq!(g.count_within(qx, qy, radius, |slot, id| g.slot(slot as u32).0 == id) as usize, brute.len());
            let best = brute.iter().copied().min_by(|&a, &b| {
                let da = (points[a as usize].0 - qx).powi(2) + (points[a as usize].1 - qy).powi(2);
                let db = (points[b as usize].0 - qx).powi(2) + (points[b as usize].1 - qy).powi(2);
                da.partial_cmp(&db).unwrap().then(a.cmp(&b))
            });
            prop_assert_eq!(g.nearest(qx, qy, radius).map(|b| b.0), best);
        }

        /// An unordered grid answers as an ordered one, whether it is left
        /// flat (at most 64 points and 64 cells) or sorted, its ids pushed
        /// rising or falling; points are drawn from a few places so that
        /// ties of distance (and ids) decide.
        #[test]
        fn an_unordered_grid_answers_as_brute_force(
            picks in proptest::collection::vec(0usize..12, 0..100),
            places in proptest::collection::vec((-9.9f64..9.9, -9.9f64..9.9), 12),
            rounds in 1usize..3, reversed: bool,
            qx in -9.9f64..9.9, qy in -9.9f64..9.9, radius in 0.1f64..12.0, cell in 0.5f64..4.0,
        ) {
            let points: Vec<_> = picks.iter().map(|&k| places[k]).collect();
            let mut g = Grid::new(10.0, cell).unordered();
            // Rebuilt more than once: a flat grid after a sorted one (and
            // back) answers from the right arrays.
            for r in 0..rounds {
                let n = if r + 1 == rounds { points.len() } else { points.len() / 2 + 70 };
                g.clear();
                let at: Vec<_> = (0..n).map(|i| points.get(i).copied().unwrap_or((0.5, -0.5))).collect();
                // Ids rising with the push order (the item grids) or not.
                for k in 0..n {
                    let i = if reversed { n - 1 - k } else { k };
                    g.push(i as u32, at[i].0, at[i].1);
                }
                let (x, y) = xy(&at);
                g.finish((&x, &y));
            }
            let dist2 = |i: u32| (points[i as usize].0 - qx).powi(2) + (points[i as usize].1 - qy).powi(2);
            let within: Vec<u32> = (0..points.len() as u32).filter(|&i| dist2(i) <= radius * radius).collect();
            let best = within.iter().copied()
                .min_by(|&a, &b| dist2(a).partial_cmp(&dist2(b)).unwrap().then(a.cmp(&b)));
            prop_assert_eq!(g.nearest(qx, qy, radius).map(|b| b.0), best);
            prop_assert_eq!(g.count_within(qx, qy, radius, |_, _| true) as usize, within.len());
            prop_assert_eq!(g.count_within(qx, qy, radius, |_, id| id % 3 == 0) as usize,
                within.iter().filter(|&&id| id % 3 == 0).count());
            let mut seen = Vec::new();
            g.for_each_within(qx, qy, radius, |id, _, _, _| seen.push(id));
            seen.sort_unstable();
            prop_assert_eq!(&seen, &within);
        }

        /// A bucketed grid (two passes) holds what an ordinary one (one
        /// pass) does, array by array: the cell starts, and each cell's ids,
        /// cells and positions in push order. Buckets of a few points, so
        /// that there are many; points clustered (many to a cell), spread,
        /// or off the grid (clamped to its edge cells); rebuilt with fewer
        /// or more points than before, and with none.
        #[test]
        fn a_bucketed_grid_holds_what_a_one_pass_grid_does(
            rounds in proptest::collection::vec(
                (proptest::collection::vec((-12.0f64..12.0, -12.0f64..12.0), 0..600), 0.0f64..1.0), 1..4),
            per in 1usize..40, cell in 0.03f64..0.075,
        ) {
            let mut bucketed = Grid::new(10.0, cell).unordered().scattered();
            prop_assert!(bucketed.bucketed, "{} cells", bucketed.dim * bucketed.dim);
            bucketed.bucket_points = per;
            let mut one = Grid::new(10.0, cell).unordered();
            for (points, squeeze) in &rounds {
                // Squeezed towards (1, 1): many points to a cell.
                let at: Vec<_> = points.iter().map(|&(x, y)| (1.0 + (x - 1.0) * squeeze, 1.0 + (y - 1.0) * squeeze)).collect();
                let (x, y) = xy(&at);
                for g in [&mut bucketed, &mut one] {
                    g.clear();
                    // Pushed in no spatial order, ids not rising.
                    for k in 0..at.len() {
                        let i = (k * 7919) % at.len();
                        if i % 5 != 3 {
                            g.push(i as u32, x[i], y[i]);
                        }
                    }
                    g.finish((&x, &y));
                }
                prop_assert_eq!(&bucketed.start, &one.start);
                prop_assert_eq!(&bucketed.ids, &one.ids);
                prop_assert_eq!(&bucketed.cells, &one.cells);
                prop_assert_eq!(&bucketed.pos, &one.pos);
            }
        }

        /// Points pushed in any order (`slot_order`: robots kept in spatial
        /// order), their visits put in key order (`order_visits`), are met
        /// as pushed in key order: cell by cell (row by row), each cell's
        /// by key.
        #[test]
        fn visits_in_key_order_are_those_of_points_pushed_by_key(
            points in proptest::collection::vec((-2.9f64..2.9, -2.9f64..2.9), 1..90),
            shuffle in proptest::collection::vec(0u32..1000, 90),
            qx in -2.9f64..2.9, qy in -2.9f64..2.9, radius in 0.1f64..1.0, cell in 1.0f64..2.0,
        ) {
            // Point p is pushed as the k-th, id k, where slot_order[k] = p;
            // key[k] = p.
            let mut slot_order: Vec<u32> = (0..points.len() as u32).collect();
            slot_order.sort_by_key(|&p| shuffle[p as usize]);
            let key = slot_order.clone();
            let mut g = Grid::new(3.0, cell);
            let pushed: Vec<_> = slot_order.iter().map(|&p| points[p as usize]).collect();
            for (k, &(x, y)) in pushed.iter().enumerate() {
                g.push(k as u32, x, y);
            }
            let (x, y) = xy(&pushed);
            g.finish((&x, &y));
            // Pushed by key: point p as id p, on the same cells.
            let mut by_key = Grid::new(3.0, cell);
            for (p, &(x, y)) in points.iter().enumerate() {
                by_key.push(p as u32, x, y);
            }
            let (x, y) = xy(&points);
            by_key.finish((&x, &y));
            let skip = 0;
            let mut expected = Vec::new();
            by_key.for_each_within(qx, qy, radius, |p, _, _, _| if p != key[skip as usize] { expected.push(p) });
            let mut crowd = Vec::new();
            g.visit_within(qx, qy, radius, |slot, id, _, _, _| if id != skip { crowd.push(slot as u32) });
            g.order_visits(&mut crowd, &key);
            let met = |slots: &[u32]| slots.iter().map(|&s| key[g.slot(s).0 as usize]).collect::<Vec<u32>>();
            prop_assert_eq!(met(&crowd), expected);
        }

        /// The close pairs of a radius of a whole number of cells, among
        /// points one rounding either side of the cells' edges, are all
        /// the pairs within the radius (by brute force).
        #[test]
        fn close_pairs_at_a_radius_of_whole_cells_miss_none(
            points in proptest::collection::vec((0i32..8, 0i32..8, -3i32..=3, -3i32..=3), 0..60),
            cells in 1u32..3, cell in prop_oneof![Just(1.0), Just(0.1), Just(1.0 / 3.0)],
        ) {
            // Grid edges at k cell - 4: points at them and 1-3 ulps off.
            let half = 4.0;
            let at = |k: i32, ulps: i32| {
                let mut v = f64::from(k) * cell - half;
                for _ in 0..ulps.abs() {
                    v = if ulps > 0 { v.next_up() } else { v.next_down() };
                }
                v
            };
            let pts: Vec<(f64, f64)> = points.iter().map(|&(i, j, u, w)| (at(i, u), at(j, w))).collect();
            let radius = f64::from(cells) * cell;
            let mut g = Grid::new(half, cell);
            pts.iter().enumerate().for_each(|(i, &(x, y))| g.push(i as u32, x, y));
            let (x, y) = xy(&pts);
            g.finish((&x, &y));
            let mut expected = Vec::new();
            for a in 0..pts.len() {
                for b in a + 1..pts.len() {
                    let (_, xa, ya) = g.slot(a as u32);
                    let (_, xb, yb) = g.slot(b as u32);
                    let (dx, dy) = (xb - xa, yb - ya);
                    if dx * dx + dy * dy <= radius * radius {
                        expected.push((a as u32, b as u32));
                    }
                }
            }
            let mut pairs = Vec::new();
            let end = g.close_pairs(radius, 0..g.dim(), &mut pairs, 0);
            let mut found = pairs[..end].to_vec();
            found.sort_unstable();
            prop_assert_eq!(found, expected);
        }

        /// The close pairs of the grid, row band by row band, are the pairs
        /// that `for_each_within` finds from each point, once each, in the
        /// order of their first point's slot, then their second's.
        #[test]
        fn close_pairs_are_the_pairs_for_each_within_finds(
            points in proptest::collection::vec((-9.9f64..9.9, -9.9f64..9.9), 0..120),
            radius in 0.05f64..4.0, cell in 0.3f64..3.0, split in 0usize..40, flat in proptest::bool::ANY,
        ) {
            let g = if flat {
                let mut g = Grid::new(10.0, 4.0).unordered();
                points.iter().take(LINEAR_MAX).enumerate().for_each(|(i, &(x, y))| g.push(i as u32, x, y));
                let (x, y) = xy(&points);
                g.finish((&x, &y));
                prop_assert!(g.flat);
                g
            } else {
                build(&points, cell)
            };
            let mut expected = Vec::new();
            for a in 0..g.ids().len() {
                let (_, x, y) = g.slot(a as u32);
                g.visit_within(x, y, radius, |b, _, _, _, _| if b > a { expected.push((a as u32, b as u32)) });
            }
            expected.sort_unstable();
            let split = split.min(g.dim());
            let mut pairs = Vec::new();
            let mid = g.close_pairs(radius, 0..split, &mut pairs, 0);
            let end = g.close_pairs(radius, split..g.dim(), &mut pairs, mid);
            prop_assert_eq!(&pairs[..end], &expected[..]);
        }

        /// Staging the alive ones of arrays of points is pushing them one by one.
        #[test]
        fn pushing_the_alive_is_pushing_them_one_by_one(
            points in proptest::collection::vec((-9.9f64..9.9, -9.9f64..9.9, proptest::bool::weighted(0.8)), 0..120),
            cell in 0.3f64..3.0,
        ) {
            let (x, y): (Vec<f64>, Vec<f64>) = points.iter().map(|p| (p.0, p.1)).unzip();
            let alive: Vec<bool> = points.iter().map(|p| p.2).collect();
            let mut one_by_one = Grid::new(10.0, cell);
            for i in (0..x.len()).filter(|&i| alive[i]) {
                one_by_one.push(i as u32, x[i], y[i]);
            }
            one_by_one.finish((&x, &y));
            let mut at_once = Grid::new(10.0, cell);
            at_once.push_alive(&x, &y, &alive);
            at_once.finish((&x, &y));
            prop_assert_eq!(at_once.ids(), one_by_one.ids());
            prop_assert_eq!(&at_once.pos, &one_by_one.pos);
            prop_assert_eq!(&at_once.start, &one_by_one.start);
        }

        #[test]
        fn a_small_grid_read_whole_finds_the_nearest_as_brute_force(
            points in proptest::collection::vec((-9.9f64..9.9, -9.9f64..9.9), 0..70),
            qx in -9.9f64..9.9, qy in -9.9f64..9.9, radius in 0.1f64..12.0, cell in 2.5f64..4.0,
        ) {
            // 20 m across in cells of 2.5 m or more: at most 64 cells, so
            // up to 64 points `nearest` reads them all.
            let g = build(&points, cell);
            let dist2 = |i: u32| (points[i as usize].0 - qx).powi(2) + (points[i as usize].1 - qy).powi(2);
            let best = (0..points.len() as u32)
                .filter(|&i| dist2(i) <= radius * radius)
                .min_by(|&a, &b| dist2(a).partial_cmp(&dist2(b)).unwrap().then(a.cmp(&b)));
            prop_assert_eq!(g.nearest(qx, qy, radius).map(|b| b.0), best);
        }

    }

    /// The cell of a coordinate is the portable form's (`as`, saturating,
    /// then an integer clamp) on every target: at cell edges, outside the
    /// grid, far outside it, at infinities and NaN.
    #[test]
    fn coord_is_truncation_clamped_to_the_grid() {
        for (half, cell) in [(5.2, 1.0), (5.2, 1.0 / 3.0), (707.3, 1.5), (0.5, 2.0)] {
            let g = Grid::new(half, cell);
            let (inv, dim) = (g.inv_cell, g.dim);
            let edges = (0..=dim + 1).map(|k| k as f64 * cell - half);
            let near_edges = edges.flat_map(|e| [e, e.next_up(), e.next_down(), e + 0.5 * cell]);
            let special = [
                0.0,
                -0.0,
                -half,
                half,
                1e300,
                -1e300,
                3e9,
                -3e9,
                f64::INFINITY,
                f64::NEG_INFINITY,
                f64::NAN,
            ];
            for v in near_edges.chain(special) {
                assert_eq!(
                    coord(v, half, inv, dim),
                    coord_portable((v + half) * inv, dim),
                    "v {v}, half {half}, cell {cell}"
                );
            }
        }
    }

    /// A cell's column and row by the multiply are its remainder and
    /// quotient, for grids of 1 to 600 cells a side and up to the largest
    /// that validation allows (25 million cells: 5000 a side), and beyond.
    #[test]
    fn column_and_row_are_remainder_and_quotient() {
        for dim in (1..=600).chain([4095, 4999, 5000, 65_535, 1 << 16]) {
            let cells = dim * dim;
            let every = (cells / 5000).max(1);
            for c in (0..cells).step_by(every).chain([cells - 1]) {
                assert_eq!(column_row(c, dim, row_of(dim)), (c % dim, c / dim), "dim {dim}, cell {c}");
            }
        }
        assert_eq!(Grid::new(5.2, 1.0).row_of, row_of(11));
    }

    #[test]
    fn nearest_by_hand() {
        let g = build(&[(0.0, 0.0), (1.0, 0.0), (2.0, 0.0), (-1.0, 0.0)], 1.0);
        assert_eq!(g.nearest(0.1, 0.0, 5.0).map(|b| b.0), Some(0));
        let (id, dx, dy, d) = g.nearest(0.0, 0.5, 5.0).unwrap();
        assert_eq!(id, 0);
        assert!(dx == 0.0 && dy == -0.5 && d == 0.5);
        // A tie: id 1 at (-1, 0) is read first (lower cell), id 0 at (1, 0)
        // is as far and wins as the smaller id.
        let g = build(&[(1.0, 0.0), (-1.0, 0.0), (3.0, 0.0)], 1.0);
        assert_eq!(g.nearest(0.0, 0.0, 5.0).map(|b| b.0), Some(0));
        // Exactly at the radius counts; beyond it does not.
        assert_eq!(g.nearest(2.0, 0.0, 1.0).map(|b| b.0), Some(0));
        assert_eq!(g.nearest(2.0, 0.0, 0.99), None);
        // Far outside the 3x3 block (cell 1, radius 5): found by the full scan.
        let (_, dx, dy, d) = g.nearest(-4.5, 0.0, 5.0).unwrap();
        assert!((dx - 3.5).abs() < 1e-12 && dy == 0.0 && (d - 3.5).abs() < 1e-12);
    }
}
