//! A unit lower triangle stored for fast forward substitution (the two passes of every K_eff
//! solve): a band of fixed width W (row k holds columns k−W..k−1, zero-padded, so
//! that every row is the same straight-line code) and, apart, the few rows' entries further
//! left (the spill).
//!
//! A substitution is a chain (each unknown waits for the previous ones), and on a catenary's
//! rows of ≈ 10 entries the chain's latency and the instructions per row are the limit while
//! the band stays in a core's cache. So the [`NEAR`] newest unknowns stay in registers: one row
//! waits for the previous one by a single multiply-add, and the rest of the row (a dot product
//! of fixed length with unknowns settled at least [`NEAR`] rows earlier) runs beside the chain.
//!
//! **Segments side by side.** A band small enough to stay in a core's cache
//! ([`MAX_SEGMENTED_BYTES`]: the vertical plane's) is cut into [`SEGMENTS`] consecutive
//! segments of rows, stored interleaved (local row r of every segment in one 256-bit vector per
//! entry), and each segment is first substituted on its own, as if the unknowns before it were
//! zero: four chains in the four lanes of one vector, each a quarter as long as the whole. Then
//! each segment takes the part it owes to the previous segment's last unknowns y_c (the columns
//! its first rows reach): y_s ← y_s − g_c·y_c, with the spike g_c = L_ss⁻¹·L[s, c] computed
//! once when the triangle is built. A catenary's spikes decay by orders of magnitude within a
//! few dozen (vertical plane) to a few hundred rows (3-D: the wires' axial stiffness); they are
//! stored up to the last entry of magnitude at least [`SPIKE_TOLERANCE`], so the result is the
//! whole triangle's substitution to rounding. A 3-D band (1.4–2.5 MB) streams from the shared
//! cache in a run: there four chains read no less of it and gained nothing measurable, so it
//! stays one segment, as does a triangle too short to cut or whose spikes cannot be applied
//! side by side ([`cut`]).
//!
//! On x86-64 CPUs with AVX2 and FMA the multiply-adds are fused (one rounding each, and half the
//! chain's latency); results are bit-identical on one kind of CPU whatever the thread count,
//! and differ in the last bits between the fused and the unfused kernel.

use crate::error::{Error, Result};

/// Newest unknowns kept in registers: the far part of a row must be computed while the chain
/// runs through these rows, and its loads must not wait for the last rows' stores.
const NEAR: usize = 8;

/// Multiply-adds of the chain after the far part joins it.
const LATE: usize = 3;

/// Band widths the kernel is compiled for: narrower than [`NEAR`] (every entry in registers:
/// the vertical plane's rows hold 4 to 7 entries), then [`NEAR`] plus whole groups of four.
const WIDTHS: [usize; 6] = [4, 6, NEAR, NEAR + 4, NEAR + 8, NEAR + 12];

/// Cost of a spill row (its extra dot product and the branches into it) in band entries, and
/// of a row's fixed work, for the choice of the width.
const SPILL_COST: usize = 40;
const ROW_COST: usize = 8;

/// Largest number of stored entries (8 bytes each) accepted for one factor or triangle: far
/// above a catenary's (≈ 10⁵ to 10⁶), it stops a matrix without a narrow profile from
/// exhausting memory.
pub const MAX_ENTRIES: usize = 200_000_000;

/// Segments substituted side by side, one per lane of a 256-bit vector.
pub const SEGMENTS: usize = 4;

/// Largest band (bytes) that is cut into segments: one that stays in a core's cache between
/// solves. The segments take the chain's latency off the critical path; a larger band (a 3-D
/// catenary's 1.4–2.5 MB) streams from the shared cache in a run, where the one chain waits on
/// memory rather than on itself, and four chains read no less of it.
const MAX_SEGMENTED_BYTES: usize = 512 * 1024;

/// Rows of one segment at least; a shorter triangle is one segment.
const MIN_SEGMENT_ROWS: usize = 256;

/// Spike entries of smaller magnitude are dropped: 2⁻⁵⁶ ≈ 1.4·10⁻¹⁷, so that a dropped term
/// g·y_c is below the rounding of the unknowns (the triangle's entries are of order one).
const SPIKE_TOLERANCE: f64 = 1.0 / (1u64 << 56) as f64;

/// One value of every segment (or every lane): one 256-bit vector.
pub type Seg = [f64; SEGMENTS];

/// A unit lower triangular matrix L (diagonal implied) for y ← L⁻¹·y.
#[derive(Clone)]
pub struct Band {
    width: usize,
    /// Segments side by side: [`SEGMENTS`], or 1 (a triangle not cut).
    side: usize,
    /// Rows of the longest segment (the others end in zero rows).
    rows: usize,
    /// First row of each segment, then the number of rows (empty segments at the end).
    starts: [usize; SEGMENTS + 1],
    /// The entries and the unknowns.
    layout: Layout,
    /// Rows with entries left of the band (within their segment), by row, then segment; and
    /// the same by segment, then row (`by_segment[s]` the range of segment s).
    spills: Vec<Spill>,
    segment_spills: Vec<Spill>,
    by_segment: [std::ops::Range<usize>; SEGMENTS],
    spill_values: Vec<f64>,
    /// Each segment's part of the previous segment's unknowns.
    spikes: Spikes,
    /// Where row k's unknown is in [`Self::unknowns`].
    slot: Vec<u32>,
    /// The same for [`LANES`] right-hand sides (allocated at their first use): segment s's W
    /// zero rows and unknowns at `s·(W + rows)..`, one [`Lanes`] each.
    lanes: Vec<Lanes>,
    lane_slot: Vec<u32>,
    fused: bool,
}

/// The rows' entries, and the unknowns after W zero rows (the columns left of the first row).
#[derive(Clone)]
enum Layout {
    /// One segment: entry d of row k, at column k − W + d, is `values[k·W + d]`; the unknown of
    /// row k is `work[W + k]`.
    One { values: Vec<f64>, work: Vec<f64> },
    /// Segments side by side: `values[r·W + d][s]` is the entry of local row r of segment s at
    /// its local column r − W + d (zero where that column is left of the segment); the unknown
    /// of that row is `work[W + r][s]`.
    Segments { values: Vec<Seg>, work: Vec<Seg> },
}

/// A row's entries left of the band: `spill_values[start..end]` at local columns `first..`.
#[derive(Clone, Copy)]
struct Spill {
    row: u32,
    segment: u32,
    first: u32,
    start: u32,
    end: u32,
}

/// The part of segment `segment`'s unknowns owed to local row `column` of the previous
/// segment: y_s ← y_s − g·y_c, g = L_ss⁻¹·L[s, c] (its first rows; zero beyond them).
struct Spike {
    segment: usize,
    column: usize,
    g: Vec<f64>,
}

/// The spikes of all segments side by side: row r of segment s takes
/// y ← y − `g[c·R + r][s]`·y_{s−1}(`source[c][s]`) for c = 0..P in turn (zero entries where a
/// segment has fewer than P spikes, or shorter ones, and in segment 0). No spike reaches a row
/// that a spike reads, so every term reads a final unknown whatever the order of the
/// corrections, and the segments are corrected side by side.
#[derive(Clone, Default)]
struct Spikes {
    /// R: rows of the longest spike.
    rows: usize,
    /// Spike c of every segment, R rows each, one after the other (P of them).
    g: Vec<Seg>,
    /// Local row of the previous segment that spike c of each segment reads (`u32::MAX`: none).
    source: Vec<[u32; SEGMENTS]>,
}

impl Spikes {
    fn side_by_side(spikes: &[Spike]) -> Spikes {
        let count = |s: usize| spikes.iter().filter(|sp| sp.segment == s).count();
        let columns = (0..SEGMENTS).map(count).max().unwrap_or(0);
        let rows = spikes.iter().map(|sp| sp.g.len()).max().unwrap_or(0);
        let mut out = Spikes {
            rows,
            g: vec![[0.0; SEGMENTS]; rows * columns],
            source: vec![[u32::MAX; SEGMENTS]; columns],
        };
        let mut next = [0; SEGMENTS];
        for sp in spikes {
            let c = next[sp.segment];
            next[sp.segment] += 1;
            out.source[c][sp.segment] = sp.column as u32;
            for (r, &g) in sp.g.iter().enumerate() {
                out.g[c * rows + r][sp.segment] = g;
            }
        }
        out
    }
}

/// What one run of the kernel substitutes: the rows of `values[..rows]` (W entries each), their
/// entries read by `entry` for the value type (the one segment's entry, the segments' vector,
/// or one segment's entry for every lane), and the rows' entries left of the band, `spills`
/// (ascending rows), each added to the rest of its row's dot product by `spill`.
struct Sweep<'a, A, F, G> {
    values: &'a [A],
    rows: usize,
    entry: F,
    spills: &'a [Spill],
    spill: G,
}

/// A substitution of a [`Band`], compiled for either multiply-add.
trait Pass<T: ?Sized> {
    fn run<S: SubMul>(band: &Band, x: &mut T);
}

/// [`Band::substitute`]'s pass.
struct Single;

impl Pass<Layout> for Single {
    #[inline(always)]
    fn run<S: SubMul>(band: &Band, x: &mut Layout) {
        band.pass::<S>(x);
    }
}

/// [`Band::substitute_lanes`]' pass.
struct SideBySide;

impl Pass<[Lanes]> for SideBySide {
    #[inline(always)]
    fn run<S: SubMul>(band: &Band, x: &mut [Lanes]) {
        band.lanes_by_segment::<S>(x);
    }
}

impl Layout {
    const EMPTY: Layout = Layout::One {
        values: Vec::new(),
        work: Vec::new(),
    };

    /// The layout of `values` (`side` segments side by side) with unknowns for `rows` rows
    /// (the W zero rows included).
    fn new(values: Vec<f64>, side: usize, rows: usize) -> Layout {
        if side == 1 {
            return Layout::One {
                values,
                work: vec![0.0; rows],
            };
        }
        Layout::Segments {
            values: (values.chunks_exact(SEGMENTS))
                .map(|c| std::array::from_fn(|s| c[s]))
                .collect(),
            work: vec![[0.0; SEGMENTS]; rows],
        }
    }
}

/// The band width of the triangle of rows `first`: the one of [`WIDTHS`] that costs least,
/// counting [`ROW_COST`] per row and [`SPILL_COST`] per spill row.
fn width_for(first: &[u32]) -> usize {
    let m = first.len();
    let len = |k: usize| k - first[k] as usize;
    WIDTHS
        .into_iter()
        .min_by_key(|&w| {
            let spill = (0..m).filter(|&k| len(k) > w).count();
            m * (w + ROW_COST) + spill * SPILL_COST
        })
        .unwrap_or(NEAR)
}

/// `spills` (by row, then segment) ordered by segment, then row, and each segment's range.
fn by_segment(spills: &[Spill]) -> (Vec<Spill>, [std::ops::Range<usize>; SEGMENTS]) {
    let mut out = spills.to_vec();
    out.sort_by_key(|sp| (sp.segment, sp.row));
    let of = |x: u32| out.partition_point(|sp| sp.segment < x);
    let ranges = std::array::from_fn(|s| of(s as u32)..of(s as u32 + 1));
    (out, ranges)
}

impl Band {
    /// The triangle of `first.len()` rows whose row k spans columns `first[k]..k` with entries
    /// `entry(k, j)`.
    pub fn new(first: &[u32], entry: impl Fn(usize, usize) -> f64) -> Result<Band> {
        let m = first.len();
        let width = width_for(first);
        let (starts, spikes) = cut(first, &entry, m * width);
        let spikes = Spikes::side_by_side(&spikes);
        let rows = (0..SEGMENTS)
            .map(|s| starts[s + 1] - starts[s])
            .max()
            .unwrap_or(0);
        let side = if starts[1] < m { SEGMENTS } else { 1 };
        check_size(rows.saturating_mul(width).saturating_mul(side), m)?;
        let mut values = vec![0.0; rows * width * side];
        let mut spills = Vec::new();
        let mut spill_values = Vec::new();
        let mut slot = vec![0; m];
        let mut lane_slot = vec![0; m];
        for s in 0..SEGMENTS {
            let lo = starts[s];
            for k in lo..starts[s + 1] {
                let r = k - lo;
                slot[k] = ((width + r) * side + s) as u32;
                lane_slot[k] = (s * (width + rows) + width + r) as u32;
                let f = (first[k] as usize).max(lo);
                for j in f.max(k.saturating_sub(width))..k {
                    values[(r * width + j + width - k) * side + s] = entry(k, j);
                }
                if f + width < k {
                    check_size(spill_values.len() + k - width - f, m)?;
                    let start = spill_values.len() as u32;
                    spill_values.extend((f..k - width).map(|j| entry(k, j)));
                    spills.push(Spill {
                        row: r as u32,
                        segment: s as u32,
                        first: (f - lo) as u32,
                        start,
                        end: spill_values.len() as u32,
                    });
                }
            }
        }
        spills.sort_by_key(|sp| (sp.row, sp.segment));
        let (segment_spills, by_segment) = by_segment(&spills);
        let layout = Layout::new(values, side, rows + width);
        Ok(Band {
            width,
            side,
            rows,
            starts,
            layout,
            spills,
            segment_spills,
            by_segment,
            spill_values,
            spikes,
            slot,
            lanes: Vec::new(),
            lane_slot,
            fused: fused_available(),
        })
    }

    /// The unknowns y (right-hand side before [`Self::substitute`], solution after): row k's
    /// at `[slot[k]]` of the first slice, `slot` the second.
    pub fn unknowns(&mut self) -> (&mut [f64], &[u32]) {
        let work = match &mut self.layout {
            Layout::One { work, .. } => &mut work[..],
            Layout::Segments { work, .. } => work.as_flattened_mut(),
        };
        (work, &self.slot)
    }

    /// Length of the zero rows that head [`Self::unknowns`] (they stay zero).
    pub fn header_len(&self) -> usize {
        self.width * self.side
    }

    /// The unknowns of [`LANES`] right-hand sides (before and after
    /// [`Self::substitute_lanes`]): lane r of row k at `[slot[k]][r]`.
    pub fn lane_unknowns(&mut self) -> (&mut [Lanes], &[u32]) {
        let len = self.side * (self.width + self.rows);
        if self.lanes.len() != len {
            self.lanes = vec![[0.0; LANES]; len];
        }
        (&mut self.lanes, &self.lane_slot)
    }

    /// y ← L⁻¹·y in place.
    pub fn substitute(&mut self) {
        let mut layout = std::mem::replace(&mut self.layout, Layout::EMPTY);
        self.dispatch::<_, Single>(&mut layout);
        self.layout = layout;
    }

    /// Y ← L⁻¹·Y in place for the [`LANES`] right-hand sides of [`Self::lane_unknowns`]: one
    /// pass over L for all of them, each lane bit-identical to [`Self::substitute`] of its
    /// right-hand side alone (the same operations in the same order, side by side).
    pub fn substitute_lanes(&mut self) {
        self.lane_unknowns();
        let mut y = std::mem::take(&mut self.lanes);
        self.dispatch::<_, SideBySide>(&mut y[..]);
        self.lanes = y;
    }

    /// Pass `P` on `x` with the fused kernel where this CPU has it, else with the plain one.
    fn dispatch<T: ?Sized, P: Pass<T>>(&self, x: &mut T) {
        #[cfg(target_arch = "x86_64")]
        if self.fused {
            // SAFETY: `fused` is true only where the CPU reports AVX2 and FMA.
            unsafe { self.fused_pass::<T, P>(x) };
            return;
        }
        P::run::<Unfused>(self, x);
    }

    /// Pass `P` with fused multiply-adds and 256-bit vectors.
    ///
    /// # Safety
    /// The CPU must support AVX2 and FMA.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    unsafe fn fused_pass<T: ?Sized, P: Pass<T>>(&self, x: &mut T) {
        P::run::<Fused>(self, x);
    }

    /// The one segment; or every segment on its own, side by side (one segment per vector
    /// lane), then the spikes.
    #[inline(always)]
    fn pass<S: SubMul>(&self, layout: &mut Layout) {
        match layout {
            Layout::One { values, work } => {
                let spill = |sp: &Spill, y: &[f64], rest: f64| {
                    rest + self.spill_dot::<S, f64, _>(sp, y, |yj| *yj)
                };
                let sweep = self.sweep(values, self.rows, |e: &f64| *e, &self.spills, spill);
                self.by_width::<S, f64, f64, f64>(work, sweep);
            }
            Layout::Segments { values, work } => {
                let spill = |sp: &Spill, y: &[Seg], mut rest: Seg| {
                    let s = sp.segment as usize;
                    rest[s] += self.spill_dot::<S, f64, _>(sp, y, |yj| yj[s]);
                    rest
                };
                let sweep = self.sweep(values, self.rows, |e: &Seg| *e, &self.spills, spill);
                self.by_width::<S, Seg, Seg, Seg>(work, sweep);
                self.add_spikes(work);
            }
        }
    }

    /// The one segment, or every segment on its own, one after the other, the lanes side by
    /// side; then the spikes.
    #[inline(always)]
    fn lanes_by_segment<S: SubMul>(&self, y: &mut [Lanes]) {
        let stride = self.width + self.rows;
        let spill = |sp: &Spill, y: &[Lanes], rest: Lanes| {
            let acc = self.spill_dot::<S, Lanes, _>(sp, y, |yj| *yj);
            <Lanes as Value<f64>>::add(rest, acc)
        };
        match &self.layout {
            Layout::One { values, .. } => {
                let sweep = self.sweep(values, self.rows, |e: &f64| *e, &self.spills, spill);
                self.by_width::<S, f64, f64, Lanes>(y, sweep);
            }
            Layout::Segments { values, .. } => {
                for s in 0..SEGMENTS {
                    let rows = self.starts[s + 1] - self.starts[s];
                    let y = &mut y[s * stride..s * stride + self.width + rows];
                    let spills = &self.segment_spills[self.by_segment[s].clone()];
                    let sweep = self.sweep(values, rows, |e: &Seg| e[s], spills, spill);
                    self.by_width::<S, Seg, f64, Lanes>(y, sweep);
                }
                self.add_lane_spikes(y);
            }
        }
    }

    /// A [`Sweep`] of `rows` rows of `values`.
    #[inline(always)]
    fn sweep<'a, A, F, G>(
        &self,
        values: &'a [A],
        rows: usize,
        entry: F,
        spills: &'a [Spill],
        spill: G,
    ) -> Sweep<'a, A, F, G> {
        Sweep {
            values,
            rows: rows * self.width,
            entry,
            spills,
            spill,
        }
    }

    /// Σ entries·unknowns of spill `sp`, in order, on the unknowns `value(y)` of its segment.
    #[inline(always)]
    fn spill_dot<S: SubMul, V: Value<f64>, Y>(
        &self,
        sp: &Spill,
        y: &[Y],
        value: impl Fn(&Y) -> V,
    ) -> V {
        let from = sp.first as usize + self.width;
        let entries = &self.spill_values[sp.start as usize..sp.end as usize];
        entries
            .iter()
            .zip(&y[from..])
            .fold(V::ZERO, |acc, (&e, yj)| acc.add_mul::<S>(e, value(yj)))
    }

    /// The kernel for this band's width.
    #[inline(always)]
    fn by_width<S: SubMul, A, E: Copy, V: Value<E>>(
        &self,
        y: &mut [V],
        sweep: Sweep<'_, A, impl Fn(&A) -> E, impl Fn(&Spill, &[V], V) -> V>,
    ) {
        match self.width {
            w if w == WIDTHS[0] => {
                Self::kernel::<S, A, E, V, { WIDTHS[0] }, { WIDTHS[0] }>(y, sweep);
            }
            w if w == WIDTHS[1] => {
                Self::kernel::<S, A, E, V, { WIDTHS[1] }, { WIDTHS[1] }>(y, sweep);
            }
            w if w == WIDTHS[2] => Self::kernel::<S, A, E, V, { WIDTHS[2] }, NEAR>(y, sweep),
            w if w == WIDTHS[3] => Self::kernel::<S, A, E, V, { WIDTHS[3] }, NEAR>(y, sweep),
            w if w == WIDTHS[4] => Self::kernel::<S, A, E, V, { WIDTHS[4] }, NEAR>(y, sweep),
            _ => Self::kernel::<S, A, E, V, { WIDTHS[5] }, NEAR>(y, sweep),
        }
    }

    /// The substitution of a [`Sweep`] for band width W with the N = min(W, [`NEAR`]) newest
    /// unknowns in registers.
    #[inline(always)]
    fn kernel<S: SubMul, A, E: Copy, V: Value<E>, const W: usize, const N: usize>(
        y: &mut [V],
        sweep: Sweep<'_, A, impl Fn(&A) -> E, impl Fn(&Spill, &[V], V) -> V>,
    ) {
        let Sweep {
            values,
            rows,
            entry,
            spills,
            spill,
        } = sweep;
        let mut win = [V::ZERO; N]; // the unknowns of columns k − N..k
        let mut spills = spills.iter().peekable();
        let mut next = spills.peek().map_or(usize::MAX, |sp| sp.row as usize);
        for (k, row) in values[..rows].chunks_exact(W).enumerate() {
            let (far, near) = row.split_at(W - N);
            let mut rest = dot_with::<S, A, E, V>(far, &y[k..k + W - N], &entry);
            if k == next {
                while let Some(sp) = spills.next_if(|sp| sp.row as usize == k) {
                    rest = spill(sp, y, rest);
                }
                next = spills.peek().map_or(usize::MAX, |sp| sp.row as usize);
            }
            let mut t = y[k + W];
            for d in 0..N - LATE {
                t = t.sub_mul::<S>(entry(&near[d]), win[d]);
            }
            t = t.sub(rest);
            for d in N - LATE..N {
                t = t.sub_mul::<S>(entry(&near[d]), win[d]);
            }
            y[k + W] = t;
            win = std::array::from_fn(|d| if d + 1 < N { win[d + 1] } else { t });
        }
    }

    /// The spikes into the segments' unknowns `y` (see [`Spikes`]).
    #[inline(always)]
    fn add_spikes(&self, y: &mut [Seg]) {
        let (rows, w) = (self.spikes.rows, self.width);
        if rows == 0 {
            return;
        }
        for (g, src) in self.spikes.g.chunks_exact(rows).zip(&self.spikes.source) {
            let tc: Seg = std::array::from_fn(|s| match src[s] {
                u32::MAX => 0.0,
                r => y[w + r as usize][s - 1],
            });
            for (yr, gr) in y[w..w + rows].iter_mut().zip(g) {
                *yr = std::array::from_fn(|s| yr[s] - gr[s] * tc[s]);
            }
        }
    }

    /// [`Self::add_spikes`] for the [`LANES`] right-hand sides of [`Self::lane_unknowns`], each
    /// lane with the same operations as its right-hand side alone.
    #[inline(always)]
    fn add_lane_spikes(&self, y: &mut [Lanes]) {
        let (rows, w) = (self.spikes.rows, self.width);
        if rows == 0 {
            return;
        }
        let stride = w + self.rows;
        for s in 1..SEGMENTS {
            let len = rows.min(self.starts[s + 1] - self.starts[s]);
            for (g, src) in self.spikes.g.chunks_exact(rows).zip(&self.spikes.source) {
                let tc = match src[s] {
                    u32::MAX => [0.0; LANES],
                    r => y[(s - 1) * stride + w + r as usize],
                };
                let at = s * stride + w;
                for (yr, gr) in y[at..at + len].iter_mut().zip(g) {
                    *yr = std::array::from_fn(|l| yr[l] - gr[s] * tc[l]);
                }
            }
        }
    }

    /// Segments substituted side by side: [`SEGMENTS`], or 1 for a triangle not cut.
    pub fn segments(&self) -> usize {
        self.side
    }
}

/// The segments' first rows (then m) of the triangle of rows `first` and their spikes:
/// [`SEGMENTS`] of equal length if every one has [`MIN_SEGMENT_ROWS`], its rows reach no
/// further back than the previous segment, no spike reaches a row that a spike reads, and the
/// spikes hold at most `budget` entries; else one segment.
fn cut(
    first: &[u32],
    entry: &impl Fn(usize, usize) -> f64,
    budget: usize,
) -> ([usize; SEGMENTS + 1], Vec<Spike>) {
    let m = first.len();
    let whole = (
        std::array::from_fn(|s| if s == 0 { 0 } else { m }),
        Vec::new(),
    );
    let len = m.div_ceil(SEGMENTS);
    if len < MIN_SEGMENT_ROWS || budget * size_of::<f64>() > MAX_SEGMENTED_BYTES {
        return whole;
    }
    let starts: [usize; SEGMENTS + 1] = std::array::from_fn(|s| (s * len).min(m));
    let mut spikes = Vec::new();
    let mut entries = 0;
    for s in 1..SEGMENTS {
        let (lo, hi) = (starts[s], starts[s + 1]);
        let reach = (lo..hi).map(|k| first[k] as usize).min().unwrap_or(lo);
        if reach < starts[s - 1] {
            return whole;
        }
        for c in reach..lo {
            let g = spike(first, entry, lo..hi, c);
            entries += g.len();
            if entries > budget {
                return whole;
            }
            if !g.is_empty() {
                spikes.push(Spike {
                    segment: s,
                    column: c - starts[s - 1],
                    g,
                });
            }
        }
    }
    let longest = spikes.iter().map(|sp| sp.g.len()).max().unwrap_or(0);
    if spikes.iter().any(|sp| sp.column < longest) {
        return whole;
    }
    (starts, spikes)
}

/// L_ss⁻¹·L[rows, c] for the segment of `rows` and a column c left of it, up to its last entry
/// of magnitude at least [`SPIKE_TOLERANCE`].
fn spike(
    first: &[u32],
    entry: &impl Fn(usize, usize) -> f64,
    rows: std::ops::Range<usize>,
    c: usize,
) -> Vec<f64> {
    let lo = rows.start;
    let mut g = vec![0.0; rows.len()];
    for k in rows {
        let f = first[k] as usize;
        let mut x = if f <= c { entry(k, c) } else { 0.0 };
        for j in f.max(lo)..k {
            x -= entry(k, j) * g[j - lo];
        }
        g[k - lo] = x;
    }
    let keep = g.iter().rposition(|x| x.abs() >= SPIKE_TOLERANCE);
    g.truncate(keep.map_or(0, |r| r + 1));
    g
}

/// Right-hand sides solved side by side by [`Band::substitute_lanes`] (one 256-bit vector).
pub const LANES: usize = 4;

/// One unknown of every lane.
pub type Lanes = [f64; LANES];

/// What the kernel substitutes with entries of type `E`: one unknown (f64, f64 entries), the
/// segments' unknowns ([`Seg`], one entry per segment) or one segment's unknown of every lane
/// ([`Lanes`], one entry for all), with the same operations lane by lane.
pub trait Value<E: Copy>: Copy {
    const ZERO: Self;
    /// self − a·b.
    fn sub_mul<S: SubMul>(self, a: E, b: Self) -> Self;
    /// self + a·b.
    fn add_mul<S: SubMul>(self, a: E, b: Self) -> Self;
    fn add(self, other: Self) -> Self;
    fn sub(self, other: Self) -> Self;
}

impl Value<f64> for f64 {
    const ZERO: f64 = 0.0;
    #[inline(always)]
    fn sub_mul<S: SubMul>(self, a: f64, b: f64) -> f64 {
        S::sub_mul(self, a, b)
    }
    #[inline(always)]
    fn add_mul<S: SubMul>(self, a: f64, b: f64) -> f64 {
        S::add_mul(self, a, b)
    }
    #[inline(always)]
    fn add(self, other: f64) -> f64 {
        self + other
    }
    #[inline(always)]
    fn sub(self, other: f64) -> f64 {
        self - other
    }
}

impl Value<f64> for Lanes {
    const ZERO: Lanes = [0.0; LANES];
    #[inline(always)]
    fn sub_mul<S: SubMul>(self, a: f64, b: Lanes) -> Lanes {
        std::array::from_fn(|r| S::sub_mul(self[r], a, b[r]))
    }
    #[inline(always)]
    fn add_mul<S: SubMul>(self, a: f64, b: Lanes) -> Lanes {
        std::array::from_fn(|r| S::add_mul(self[r], a, b[r]))
    }
    #[inline(always)]
    fn add(self, other: Lanes) -> Lanes {
        std::array::from_fn(|r| self[r] + other[r])
    }
    #[inline(always)]
    fn sub(self, other: Lanes) -> Lanes {
        std::array::from_fn(|r| self[r] - other[r])
    }
}

impl Value<Seg> for Seg {
    const ZERO: Seg = [0.0; SEGMENTS];
    #[inline(always)]
    fn sub_mul<S: SubMul>(self, a: Seg, b: Seg) -> Seg {
        std::array::from_fn(|r| S::sub_mul(self[r], a[r], b[r]))
    }
    #[inline(always)]
    fn add_mul<S: SubMul>(self, a: Seg, b: Seg) -> Seg {
        std::array::from_fn(|r| S::add_mul(self[r], a[r], b[r]))
    }
    #[inline(always)]
    fn add(self, other: Seg) -> Seg {
        std::array::from_fn(|r| self[r] + other[r])
    }
    #[inline(always)]
    fn sub(self, other: Seg) -> Seg {
        std::array::from_fn(|r| self[r] - other[r])
    }
}

/// `entries` stored entries for a matrix of `m` rows, within [`MAX_ENTRIES`].
pub fn check_size(entries: usize, m: usize) -> Result<()> {
    if entries > MAX_ENTRIES {
        return Err(Error::Config {
            path: "assembly".into(),
            message: format!(
                "the Cholesky factor of this {m}-row matrix needs more than {MAX_ENTRIES} \
                 entries (the matrix has no narrow profile)"
            ),
        });
    }
    Ok(())
}

/// t − a·b and t + a·b, fused into one rounding or not.
pub trait SubMul {
    fn sub_mul(t: f64, a: f64, b: f64) -> f64;
    fn add_mul(t: f64, a: f64, b: f64) -> f64;
}

/// A multiplication then a subtraction (two roundings).
pub struct Unfused;

impl SubMul for Unfused {
    #[inline(always)]
    fn sub_mul(t: f64, a: f64, b: f64) -> f64 {
        t - a * b
    }
    #[inline(always)]
    fn add_mul(t: f64, a: f64, b: f64) -> f64 {
        t + a * b
    }
}

/// One fused multiply-add (one rounding); only inside `#[target_feature(enable = "fma")]`
/// code, where it is one instruction.
#[cfg(target_arch = "x86_64")]
struct Fused;

#[cfg(target_arch = "x86_64")]
impl SubMul for Fused {
    #[inline(always)]
    fn sub_mul(t: f64, a: f64, b: f64) -> f64 {
        (-a).mul_add(b, t)
    }
    #[inline(always)]
    fn add_mul(t: f64, a: f64, b: f64) -> f64 {
        a.mul_add(b, t)
    }
}

/// Whether this CPU runs the fused kernel.
fn fused_available() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// a·b with four partial sums (a fixed order: deterministic, and vectorisable).
#[inline(always)]
pub fn dot<S: SubMul, V: Value<f64>>(a: &[f64], b: &[V]) -> V {
    dot_with::<S, f64, f64, V>(a, b, &|x: &f64| *x)
}

/// Σ entry(a_i)·b_i with four partial sums, in the order of [`dot`].
#[inline(always)]
fn dot_with<S: SubMul, A, E: Copy, V: Value<E>>(a: &[A], b: &[V], entry: &impl Fn(&A) -> E) -> V {
    let n = a.len().min(b.len());
    let (a, b) = (&a[..n], &b[..n]);
    let (ca, cb) = (a.chunks_exact(4), b.chunks_exact(4));
    let (ra, rb) = (ca.remainder(), cb.remainder());
    let mut acc = [V::ZERO; 4];
    for (x, y) in ca.zip(cb) {
        for l in 0..4 {
            acc[l] = acc[l].add_mul::<S>(entry(&x[l]), y[l]);
        }
    }
    let mut s = (acc[0].add(acc[2])).add(acc[1].add(acc[3]));
    for (x, y) in ra.iter().zip(rb) {
        s = s.add_mul::<S>(entry(x), *y);
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// Plain row-by-row forward substitution (the reference).
    fn reference(first: &[u32], entry: impl Fn(usize, usize) -> f64, b: &[f64]) -> Vec<f64> {
        let mut y = b.to_vec();
        for k in 0..y.len() {
            let s: f64 = (first[k] as usize..k).map(|j| entry(k, j) * y[j]).sum();
            y[k] -= s;
        }
        y
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]
        /// Both kernels (unfused, and fused where the CPU has FMA) agree with the reference on
        /// triangles of every width class (rows up to `longest` entries; the test below checks
        /// that each class is chosen), spill rows included.
        #[test]
        fn substitution_agrees_with_the_row_by_row_reference(
            lens in prop::collection::vec(0usize..30, 0..80),
            longest in 1usize..30,
            seed in 0u64..1000,
        ) {
            let lens: Vec<usize> = lens.iter().map(|l| l % (longest + 1)).collect();
            let first: Vec<u32> = lens.iter().enumerate().map(|(k, &l)| k.saturating_sub(l) as u32).collect();
            // Entries small enough that L stays well conditioned.
            let entry = |k: usize, j: usize| (((k * 31 + j * 17) as u64 + seed) as f64).sin() * 0.3 / (1.0 + (k - j) as f64);
            let b: Vec<f64> = (0..first.len()).map(|i| ((i as u64 * 7 + seed) as f64).cos()).collect();
            let want = reference(&first, entry, &b);
            let scale = want.iter().fold(1.0f64, |m, v| m.max(v.abs()));
            let mut band = Band::new(&first, entry).unwrap();
            for fused in [false, band.fused] {
                band.fused = fused;
                for (got, want) in substitute(&mut band, &b).iter().zip(&want) {
                    prop_assert!((got - want).abs() <= 1e-12 * scale, "{got} vs {want} (fused {fused})");
                }
            }
        }

        /// Triangles long enough to be cut into segments (rows reaching back up to `longest`
        /// entries, a few far spills, entries whose spikes decay) agree with the row-by-row
        /// reference to rounding, with either kernel; [`LANES`] right-hand sides substituted
        /// side by side are bit-identical to their substitutions one by one.
        #[test]
        fn segments_side_by_side_agree_with_the_reference(
            m in 1024usize..3000,
            longest in 1usize..24,
            spills in prop::collection::vec((0usize..3000, 25usize..60), 0..6),
            seed in 0u64..1000,
        ) {
            let mut first: Vec<u32> = (0..m).map(|k| k.saturating_sub(1 + (k * 7 + seed as usize) % longest) as u32).collect();
            for (k, reach) in spills {
                let k = k % m;
                first[k] = first[k].min(k.saturating_sub(reach) as u32);
            }
            let entry = |k: usize, j: usize| (((k * 31 + j * 17) as u64 + seed) as f64).sin() * 0.05 / (1.0 + (k - j) as f64);
            let b: Vec<f64> = (0..m).map(|i| ((i as u64 * 7 + seed) as f64).cos()).collect();
            let want = reference(&first, entry, &b);
            let scale = want.iter().fold(1.0f64, |m, v| m.max(v.abs()));
            let mut band = Band::new(&first, entry).unwrap();
            prop_assert_eq!(band.segments(), SEGMENTS);
            for fused in [false, band.fused] {
                band.fused = fused;
                let singles: Vec<Vec<f64>> = (0..LANES).map(|r| {
                    let br: Vec<f64> = b.iter().map(|x| x * (1.0 + r as f64)).collect();
                    substitute(&mut band, &br)
                }).collect();
                for (got, want) in singles[0].iter().zip(&want) {
                    prop_assert!((got - want).abs() <= 1e-14 * scale, "{got} vs {want} (fused {fused})");
                }
                let (y, slot) = band.lane_unknowns();
                for (k, &s) in slot.iter().enumerate() {
                    y[s as usize] = std::array::from_fn(|r| b[k] * (1.0 + r as f64));
                }
                band.substitute_lanes();
                let (y, slot) = band.lane_unknowns();
                for (r, single) in singles.iter().enumerate() {
                    for (k, &s) in slot.iter().enumerate() {
                        prop_assert_eq!(y[s as usize][r].to_bits(), single[k].to_bits(), "lane {} row {}", r, k);
                    }
                }
            }
        }
    }

    /// y ← L⁻¹·b through [`Band::substitute`], in row order.
    fn substitute(band: &mut Band, b: &[f64]) -> Vec<f64> {
        let (y, slot) = band.unknowns();
        for (&s, &x) in slot.iter().zip(b) {
            y[s as usize] = x;
        }
        band.substitute();
        let (y, slot) = band.unknowns();
        slot.iter().map(|&s| y[s as usize]).collect()
    }

    /// A triangle whose spikes do not decay (every entry −1: the unknowns are the integers
    /// k + 1, without rounding) would correct the rows that the next segment reads: it is one
    /// segment, and gives them exactly; so is a triangle whose last row reaches back beyond
    /// the previous segment, and one whose band is larger than [`MAX_SEGMENTED_BYTES`].
    #[test]
    fn triangles_that_cannot_be_cut_are_one_segment() {
        let mut first: Vec<u32> = (0..2000u32).map(|k| k.saturating_sub(1)).collect();
        let mut band = Band::new(&first, |_, _| -1.0).unwrap();
        assert_eq!(band.segments(), 1);
        let want: Vec<f64> = (1..=2000).map(f64::from).collect();
        assert_eq!(substitute(&mut band, &vec![1.0; 2000]), want);
        first[1999] = 0;
        assert_eq!(Band::new(&first, |_, _| 0.01).unwrap().segments(), 1);
        first[1999] = 1998;
        assert_eq!(Band::new(&first, |_, _| 0.01).unwrap().segments(), SEGMENTS);
    }

    /// Rows of every length up to w, and a few longer, get the band of width w: each kernel
    /// of [`WIDTHS`] is reached by the test above.
    #[test]
    fn every_width_class_is_chosen() {
        for w in WIDTHS {
            let first: Vec<u32> = (0..400)
                .map(|k: usize| k.saturating_sub(k % (w + 1)) as u32)
                .collect();
            let band = Band::new(&first, |_, _| 1.0).unwrap();
            assert_eq!(band.width, w, "rows up to {w} entries");
        }
    }
}
